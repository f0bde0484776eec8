// SPDX-License-Identifier: MIT
#pragma once
// What each subcommand is asked, as a plain struct of its options with their defaults, and
// the function that does its work. main.cpp, the one file of the tool that compiles CLI11,
// reads the command line into these structs and calls the run_* functions
// (docs/design/build_time.md); `gapless plot` and `gapless view` take plot_request and
// view_request (plot.hpp, view.hpp), which the demo uses too.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "plot.hpp"
#include "view.hpp"

namespace gapless::splice {
struct boundary_options;
} // namespace gapless::splice

namespace gapless::cli {

/// The sign-boundary options shared by `gapless segment` and `gapless splice` (segment.cpp).
struct boundary_settings {
  std::string rule = "speed", hands, vertical = "z", range;
  double space_fraction = 0.3;
  /// The library's options for `take` (--range is in the file's frame numbers).
  splice::boundary_options options(const clip<double>& take) const;
};

/// The folder form of clean, fill and filter (batch.hpp, docs/howto/batch.md).
struct batch_settings {
  std::string output_dir, report; ///< -o/--output OUTDIR, --report FILE.json (a folder's summary, or one take's report)
  bool json = false;              ///< --json: one take's report on stdout, its log on stderr (reports.md)
  std::optional<unsigned> jobs;   ///< --jobs N (0: the machine's cores; not given: 1)
  bool overwrite = false;         ///< --overwrite: replace outputs and logs already in OUTDIR
};

struct info_args {
  std::string file;
  bool json = false, gaps = false; ///< --gaps: every gap with its frames
  std::string report;              ///< --report FILE.json (reports.md)
};
void run_info(const info_args& o);

struct convert_args {
  std::string in, out;
};
void run_convert(const convert_args& o);

struct trim_args {
  std::string in, out;
  bool sign = false;        ///< --sign: keep the sign segment finds (with --context frames each side)
  index_type context = 0;
  boundary_settings bounds; ///< --range and the boundary options of --sign
};
void run_trim(const trim_args& o);

struct resample_args {
  std::string in, out;
  double rate = 0;                ///< --rate: the new frame rate (Hz)
  std::optional<double> cutoff;   ///< --cutoff: the anti-aliasing low-pass going down (default 0.4 × the new rate)
  index_type max_gap = 200;       ///< gaps bridged by the spline, as gapless fill --max-gap
};
void run_resample(const resample_args& o);

struct edit_args {
  std::string in, out;
  std::string merge, drop, keep, rename; ///< comma-separated: A+B[=C], names, names, OLD=NEW
};
void run_edit(const edit_args& o);

struct fill_args {
  std::string in, out, method = "spline", edges = "leave", donors, markers;
  std::string template_name; ///< --template: calibrated to the take, the kinematic fill's skeleton
  index_type max_gap = 200; // as gapless clean; see docs/howto/fill.md for Nexus's and QTM's
  index_type min_valid = 2;
  bool list = false, keep_implausible = false;
  bool dry_run = false; ///< --dry-run: say what would be filled, write nothing (OUT may be left out)
  batch_settings batch; ///< the folder form, IN a folder (batch.hpp, docs/howto/batch.md)
};
void run_fill(const fill_args& o);

struct filter_args {
  std::string in, out, hampel, smooth, padding = "matlab";
  std::optional<double> lowpass;
  int order = 4;
  bool auto_cutoff = false, bridge = false, despike = false;
  unsigned threads = 1;
  batch_settings batch; ///< the folder form, IN a folder (batch.hpp, docs/howto/batch.md)
};
void run_filter(const filter_args& o);

struct clean_args {
  std::string in, out, config;
  bool print_config = false;
  batch_settings batch; ///< the folder form, IN a folder (batch.hpp, docs/howto/batch.md)
};
void run_clean(const clean_args& o);

struct segment_args {
  std::string file;
  boundary_settings bounds;
  bool json = false;
  bool all = false;    ///< --all: every sign of the take (splice::find_all_signs)
  std::vector<std::string> signs; ///< --signs: the sentence's glosses as isolated takes, in order (splice::match_signs)
  std::string events;  ///< --events OUT.c3d: a copy of the take with the signs as C3D events
  double min_confidence = 0; ///< --min-confidence: with --all, only signs at least this clearly cut
  std::string report;        ///< --report FILE.json (reports.md)
};
void run_segment(const segment_args& o);

struct split_args {
  std::string in, dir;
  boundary_settings bounds;
  index_type context = 0;    ///< frames kept each side of every sign
  double min_confidence = 0; ///< only signs at least this clearly cut
  std::vector<std::string> signs; ///< --signs: the glosses' isolated takes, in order (splice::match_signs)
};
void run_split(const split_args& o);

/// splice::concatenate_options{}.max_transition_seconds (splice.cpp), the default of
/// `gapless splice --max-transition`.
double default_max_transition_seconds();

struct splice_args {
  std::vector<std::string> in, ranges;
  std::string out, method = "auto", duration = "distance", annotations;
  std::string space = "markers";  ///< markers, or rotation (a skeleton's joint rotations)
  std::string template_name;      ///< --space rotation: the skeleton template (empty: chosen for the first take)
  boundary_settings bounds;
  index_type frames = -1, context = 0;
  double arch = 0.1, max_transition = default_max_transition_seconds();
  bool no_trim = false, no_align = false, rotate = false, rigid = false;
  bool own_timing = false; ///< a leaving or joining hand moves on its own duration
  bool arch_given = false; ///< --arch was on the command line (else it is fitted to the takes)
  bool json = false;       ///< --json: the report on stdout, the log on stderr
  std::string report;      ///< --report FILE.json (reports.md)
};
void run_splice(const splice_args& o);

struct compare_args {
  std::string spliced, natural, speed_markers;
  index_type band = 0;
  bool json = false, per_marker = false;
  bool whole_natural = false; ///< compare the whole natural take, not only its signing
  std::string report;         ///< --report FILE.json (reports.md)
};
void run_compare(const compare_args& o);

struct synth_args {
  std::string dir;
  std::uint64_t seed = 1;
};
void run_synth(const synth_args& o);

struct demo_args {
  std::string dir;
  std::uint64_t seed = 1;
  /// Marker-space methods by name, rotation-space ones as "rotation-" + name (rotation_transitions.hpp).
  std::string methods = "linear,spline,makima,minimum-jerk,cross-fade,auto,rotation-slerp,rotation-squad,rotation-c2,rotation-minimum-jerk";
  bool own_timing = false; ///< splice with concatenate_options::resting_hands_own_timing
};
void run_demo(const demo_args& o);

struct skeleton_args {
  std::string in, out, template_name, write_template;
  std::optional<index_type> reference_frame; ///< the file's frame number (not the row)
};
void run_skeleton(const skeleton_args& o);

struct bvh_args {
  std::string in, out, template_name, skeleton, print_joints, units = "mm";
};
void run_bvh(const bvh_args& o);

/// `gapless plot`: write_plot, then "wrote OUT: what it drew".
void run_plot(const plot_request& o);

} // namespace gapless::cli
