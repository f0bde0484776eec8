// SPDX-License-Identifier: MIT
// gapless — command-line front end of the gapless library. The one file of the tool that
// compiles CLI11 (docs/design/build_time.md): it declares every subcommand's options and
// flags, checks their values, reads them into the structs of commands.hpp and calls the
// subcommand's run_* function.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <system_error>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <gapless/skeleton/template.hpp>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "rotation_transitions.hpp"
#include "transitions.hpp"

namespace gapless::cli {

namespace {

/// "-5", or the first 40 characters of a long value.
std::string shown(const std::string& value) {
  return value.size() <= 40 ? "\"" + value + "\"" : "\"" + value.substr(0, 40) + "...\"";
}

/// A CLI11 check of a whole number in [min, max], in words: "must be a whole number of
/// frames ≥ 0, got -5". `unit` ("frames", "" for none) goes after "whole number of".
CLI::Validator whole_number(const std::string& unit, long long min,
                            long long max = std::numeric_limits<long long>::max()) {
  std::string range;
  if (max == std::numeric_limits<long long>::max()) range = "≥ " + std::to_string(min);
  else range = "from " + std::to_string(min) + " to " + std::to_string(max);
  const std::string what = "must be a whole number" + (unit.empty() ? std::string() : " of " + unit) + " " + range;
  return CLI::Validator(
      [what, min, max](std::string& value) -> std::string {
        long long v = 0;
        const char* begin = value.data();
        const char* end = value.data() + value.size();
        if (begin != end && *begin == '+') ++begin;
        const auto [ptr, error] = std::from_chars(begin, end, v);
        if (error == std::errc::result_out_of_range) return what + ", got " + shown(value) + " (too large)";
        if (error != std::errc() || ptr != end || begin == end) return what + ", got " + shown(value);
        if (v < min || v > max) return what + ", got " + value;
        return std::string();
      },
      range);
}

/// A CLI11 check of a finite number in [min, max] (the ends excluded when `open`): NaN,
/// infinities and text are refused in words ("must be a finite number from -1 to 1, got
/// \"nan\""). With min = −∞ and max = +∞, any finite number.
CLI::Validator finite_number(const std::string& unit, double min, double max, bool open_min = false,
                             bool open_max = false) {
  const std::string u = unit.empty() ? std::string() : " " + unit;
  std::string range;
  const bool no_max = max == std::numeric_limits<double>::infinity();
  if (no_max && min == -max) range = unit.empty() ? std::string() : "in" + u;
  else if (no_max) range = (open_min ? "above " : "≥ ") + number_text(min) + u;
  else if (!open_min && !open_max) range = "from " + number_text(min) + " to " + number_text(max) + u;
  else range = (open_min ? "above " : "≥ ") + number_text(min) + (open_max ? " and below " : " and ≤ ") + number_text(max) + u;
  const std::string what = "must be a finite number" + (range.empty() ? std::string() : " " + range);
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(v)) return what + ", got " + shown(value);
        if ((open_min ? !(v > min) : !(v >= min)) || (open_max ? !(v < max) : !(v <= max))) return what + ", got " + value;
        return std::string();
      },
      range);
}

// --- the subcommands: their options and flags, in the order --help lists them ---------

void add_info(CLI::App& app) {
  auto o = std::make_shared<info_args>();
  auto* sub = app.add_subcommand("info", "Markers, frames, rate, units and the gap report of a C3D file");
  sub->add_option("FILE", o->file, "C3D file to describe (FILE@FIRST:LAST: only those frames)")->required();
  sub->add_flag("--json", o->json, "Print JSON instead of a table");
  sub->add_flag("--gaps", o->gaps, "Also list every gap with its first and last frame");
  sub->add_option("--report", o->report, "Also write the JSON report to this file (docs/reference/reports.md)");
  sub->footer("Example: gapless info take.c3d@100:400 --gaps");
  sub->callback([o] { run_info(*o); });
}

void add_convert(CLI::App& app) {
  auto o = std::make_shared<convert_args>();
  auto* sub = app.add_subcommand("convert", "Read a C3D file and write it again as Intel float C3D");
  sub->add_option("IN", o->in, "C3D file to read")->required();
  sub->add_option("OUT", o->out, "C3D file to write (never the input)")->required();
  sub->callback([o] { run_convert(*o); });
}

void add_boundary_options(CLI::App& sub, boundary_settings& s);

/// Registers -o/--output, --jobs and --overwrite, the folder form (clean, fill, filter), and
/// --report and --json.
void add_batch_options(CLI::App& sub, batch_settings& b) {
  sub.add_option("-o,--output", b.output_dir,
                 "With a folder IN: the folder that gets one output per take, of the same name, and its log NAME.log "
                 "(created if missing; not IN)");
  sub.add_option("--jobs", b.jobs, "With a folder IN: files processed at once, on their own threads (0: the machine's "
                                   "cores; default 1)")
      ->check(whole_number("", 0, 1024));
  sub.add_option("--report", b.report, "Also write the JSON report to this file: the take's (docs/reference/reports.md), "
                                       "or with a folder IN the batch's summary");
  sub.add_flag("--json", b.json, "With one file: print the JSON report on stdout (the log goes to stderr)");
  sub.add_flag("--overwrite", b.overwrite, "With a folder IN: replace outputs and logs already in OUTDIR (else refused)");
}

void add_trim(CLI::App& app) {
  auto o = std::make_shared<trim_args>();
  auto* sub = app.add_subcommand("trim", "Cut a take to a range of its frames, or to its sign; analog data and events go with "
                                         "their frames");
  sub->add_option("IN", o->in, "C3D file to read (IN@FIRST:LAST: keep those frames)")->required();
  sub->add_option("OUT", o->out, "C3D file to write (never the input)")->required();
  auto* range = sub->add_option("--range", o->bounds.range, "The frames to keep, FIRST:LAST (the file's frame numbers, both kept)");
  sub->add_flag("--sign", o->sign, "Keep the sign gapless segment finds (with --context frames each side)")->excludes(range);
  sub->add_option("--context", o->context, "With --sign: frames kept before and after the sign")
      ->check(whole_number("frames", 0))
      ->capture_default_str();
  add_boundary_options(*sub, o->bounds);
  sub->footer("Examples:\n  gapless trim take.c3d cut.c3d --range 120:480\n  gapless trim take.c3d@120:480 cut.c3d\n"
              "  gapless trim take.c3d sign.c3d --sign --context 20");
  sub->callback([o] { run_trim(*o); });
}

void add_resample(CLI::App& app) {
  auto o = std::make_shared<resample_args>();
  auto* sub = app.add_subcommand("resample", "Resample every point to another frame rate (anti-aliased going down); gaps "
                                             "bridged only where gapless fill would fill them");
  sub->add_option("IN", o->in, "C3D file to read (IN@FIRST:LAST: only those frames)")->required();
  sub->add_option("OUT", o->out, "C3D file to write (never the input)")->required();
  sub->add_option("--rate", o->rate, "The new frame rate in Hz")
      ->required()
      ->check(finite_number("Hz", 0.0, 100000.0, true));
  sub->add_option("--cutoff", o->cutoff, "Going down: the zero-phase Butterworth low-pass in Hz (default 0.4 x the new rate)")
      ->check(finite_number("Hz", 0.0, std::numeric_limits<double>::infinity(), true));
  sub->add_option("--max-gap", o->max_gap, "Longest gap the spline bridges, in frames (as gapless fill; longer gaps stay)")
      ->check(whole_number("frames", 0))
      ->capture_default_str();
  sub->footer("Examples:\n  gapless resample walk_250Hz.c3d walk_100Hz.c3d --rate 100\n"
              "  gapless resample sign_120Hz.c3d sign_100Hz.c3d --rate 100 --cutoff 12");
  sub->callback([o] { run_resample(*o); });
}

void add_edit(CLI::App& app) {
  auto o = std::make_shared<edit_args>();
  auto* sub = app.add_subcommand("edit", "Merge, drop, keep or rename markers; everything else as read");
  sub->add_option("IN", o->in, "C3D file to read (IN@FIRST:LAST: only those frames)")->required();
  sub->add_option("OUT", o->out, "C3D file to write (never the input)")->required();
  sub->add_option("--merge", o->merge,
                  "A+B: one marker recorded under two labels; A's gaps filled from B, B dropped (A+B=NEW also renames), "
                  "comma-separated");
  sub->add_option("--drop", o->drop, "Points to leave out, comma-separated");
  sub->add_option("--keep", o->keep, "Only these points, comma-separated (the rest left out)");
  sub->add_option("--rename", o->rename, "OLD=NEW, comma-separated");
  sub->footer("Examples:\n  gapless edit take.c3d fixed.c3d --merge RFIN+RFIN2 --drop Unlabeled1\n"
              "  gapless edit take.c3d renamed.c3d --rename Daphnee:WRIST=RWRA");
  sub->callback([o] { run_edit(*o); });
}

void add_fill(CLI::App& app) {
  auto o = std::make_shared<fill_args>();
  auto* sub = app.add_subcommand("fill", "Fill marker gaps: channel by channel with a 1-D interpolant, or from other markers");
  sub->add_option("--method", o->method,
                  "Interpolant (linear, pchip, spline, natural-spline, akima, makima, catmull-rom, quintic) or "
                  "multi-marker method (pattern, rigid, pca, affine, auto, kinematic)")
      ->check(CLI::IsMember({"linear", "pchip", "spline", "natural-spline", "akima", "makima", "catmull-rom", "quintic",
                             "pattern", "rigid", "pca", "affine", "auto", "kinematic"}))
      ->capture_default_str();
  sub->add_option("--donors", o->donors, "Donor markers: one for pattern, three or more for rigid, two or more for affine (default: chosen per gap)");
  sub->add_option("--markers", o->markers, "Fill only these markers, comma-separated (default: all)");
  sub->add_flag("--list", o->list, "List every gap filled and what filled it");
  sub->add_option("--template", o->template_name,
                  "Skeleton template (built-in name or JSON file), calibrated to the take: every fill is checked against its bone "
                  "lengths; --method auto adds the kinematic fill as a candidate, --method kinematic uses it alone");
  sub->add_option("--max-gap", o->max_gap, "Longest gap to fill, in frames (longer gaps stay and are reported)")
      ->check(whole_number("frames", 0))
      ->capture_default_str();
  sub->add_flag("--keep-implausible", o->keep_implausible,
                "Keep fills that fail the plausibility check (speed, acceleration, reach, rigid neighbours) and flag them, "
                "instead of leaving those gaps");
  sub->add_option("--edges", o->edges, "Gaps at the start or end: leave, hold or extrapolate")
      ->check(CLI::IsMember({"leave", "hold", "extrapolate"}))
      ->capture_default_str();
  sub->add_option("--min-valid", o->min_valid, "Leave markers with fewer valid frames than this")
      ->check(whole_number("frames", 0))
      ->capture_default_str();
  sub->add_flag("--dry-run", o->dry_run, "Say what would be filled (with --list: every gap) and write nothing; OUT may be left out");
  sub->add_option("IN", o->in, "C3D file to read (IN@FIRST:LAST: only those frames), or a folder: every *.c3d in it, with -o OUTDIR")
      ->required();
  sub->add_option("OUT", o->out, "C3D file to write (never the input)");
  add_batch_options(*sub, o->batch);
  sub->footer("Examples:\n  gapless fill --method pchip raw.c3d filled.c3d\n  gapless fill --method auto --dry-run --list raw.c3d\n"
              "  gapless fill --method auto takes -o filled --jobs 2     # every takes/*.c3d into filled/ (docs/howto/batch.md)");
  sub->callback([o] { run_fill(*o); });
}

void add_filter(CLI::App& app) {
  auto o = std::make_shared<filter_args>();
  auto* sub = app.add_subcommand("filter", "Remove spikes and jitter: Hampel, zero-phase Butterworth, smoothing spline");
  sub->add_flag("--despike", o->despike,
                "Remove spikes: samples far from the cubic through their neighbours (robust on real movement)");
  sub->add_option("--hampel", o->hampel, "Hampel despiking with half-window K (and NSIGMA, default 3): K[,NSIGMA]");
  sub->add_option("--lowpass", o->lowpass, "Zero-phase Butterworth low-pass cutoff in Hz (above 0, below Nyquist)")
      ->check(finite_number("Hz", -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()));
  sub->add_option("--order", o->order, "Butterworth order (1-10)")->check(whole_number("", 1, 10))->capture_default_str();
  sub->add_option("--padding", o->padding, "filtfilt padding: matlab (3*order samples) or scipy (3*(order+1))")
      ->check(CLI::IsMember({"matlab", "scipy"}))
      ->capture_default_str();
  sub->add_option("--smooth", o->smooth, "Smoothing spline: gcv, mse, or a given error variance in mm^2");
  sub->add_flag("--auto-cutoff", o->auto_cutoff, "Choose the low-pass cutoff per marker by residual analysis (Winter)");
  sub->add_flag("--bridge", o->bridge, "Fill gaps of up to 60 frames before filtering and put them back after");
  sub->add_option("--threads", o->threads, "Threads to share the markers among")->check(whole_number("threads", 1, 64))->capture_default_str();
  sub->add_option("IN", o->in, "C3D file to read, or a folder: every *.c3d in it, with -o OUTDIR")->required();
  sub->add_option("OUT", o->out, "C3D file to write (never the input)");
  add_batch_options(*sub, o->batch);
  sub->footer("Examples:\n  gapless filter --despike --lowpass 6 raw.c3d smooth.c3d\n"
              "  gapless filter --despike --lowpass 6 takes -o smooth --jobs 0   # every takes/*.c3d, on every core");
  sub->callback([o] { run_filter(*o); });
}

void add_clean(CLI::App& app) {
  auto o = std::make_shared<clean_args>();
  auto* sub = app.add_subcommand(
      "clean", "Repair a raw recording: relabel, fill, despike, low-pass, virtual markers, floor and heading");
  sub->add_option("--config", o->config, "JSON file of options (see --print-config for every option and its default)");
  sub->add_flag("--print-config", o->print_config, "Print the default configuration and exit");
  sub->add_option("IN", o->in, "C3D file to read, or a folder: every *.c3d in it, with -o OUTDIR");
  sub->add_option("OUT", o->out, "C3D file to write (never the input)");
  add_batch_options(*sub, o->batch);
  sub->footer("Examples:\n  gapless clean --config repair.json raw.c3d clean.c3d\n"
              "  gapless clean --config repair.json takes -o clean --jobs 2 --report clean/report.json");
  sub->callback([o] { run_clean(*o); });
}

/// Registers --rule, --hands, --space-fraction and --vertical on `sub` (segment and splice).
void add_boundary_options(CLI::App& sub, boundary_settings& s) {
  sub.add_option("--rule", s.rule, "speed: hand speed with hysteresis; space: the signing-space rule of the thesis")
      ->check(CLI::IsMember({"speed", "space"}))
      ->capture_default_str();
  sub.add_option("--hands", s.hands, "Hand markers, comma-separated (default: names with HAND, else WR)");
  sub.add_option("--space-fraction", s.space_fraction,
                 "The hands are in signing space when lifted this fraction of their highest lift above rest")
      ->check(finite_number("", 0.0, 1.0))
      ->capture_default_str();
  sub.add_option("--vertical", s.vertical, "Vertical axis of the recording")
      ->check(CLI::IsMember({"x", "y", "z"}))
      ->capture_default_str();
}

void add_segment(CLI::App& app) {
  auto o = std::make_shared<segment_args>();
  auto* sub = app.add_subcommand("segment", "Find where the sign starts and ends in a take that rests before and after it");
  sub->add_option("FILE", o->file, "C3D take to segment")->required();
  add_boundary_options(*sub, o->bounds);
  sub->add_option("--range", o->bounds.range, "The sign's frames FIRST:LAST given by hand (overrides the rule)");
  sub->add_flag("--all", o->all, "Every sign of the take (signs separated by rests, or flowing into each other), with a "
                                 "confidence each");
  sub->add_option("--signs", o->signs,
                  "The sentence's glosses in order, an isolated take of each (FILE or FILE@FIRST:LAST, comma-separated): "
                  "every sign is found by matching its take along the sentence (implies --all)")
      ->delimiter(',');
  sub->add_option("--min-confidence", o->min_confidence, "With --all or --signs: leave out signs cut less clearly than this (0 to 1)")
      ->check(finite_number("", 0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--events", o->events, "Write a copy of the take with the signs as C3D events (Sign start, Sign end)");
  sub->add_flag("--json", o->json, "Print JSON instead of text");
  sub->add_option("--report", o->report, "Also write the JSON report to this file (docs/reference/reports.md)");
  sub->footer("Examples:\n  gapless segment sign.c3d\n  gapless segment --all session.c3d --events session.signs.c3d\n"
              "  gapless segment sentence.c3d --signs cat.c3d,black.c3d");
  sub->callback([o] { run_segment(*o); });
}

void add_split(CLI::App& app) {
  auto o = std::make_shared<split_args>();
  auto* sub = app.add_subcommand("split", "Write one take per sign of a take holding several (the signs gapless segment --all finds)");
  sub->add_option("IN", o->in, "C3D take of several signs (IN@FIRST:LAST: only those frames)")->required();
  sub->add_option("-o,--output", o->dir, "Folder to write IN.01.c3d, IN.02.c3d, ... into (created if missing)")->required();
  sub->add_option("--context", o->context, "Frames kept before and after every sign")
      ->check(whole_number("frames", 0))
      ->capture_default_str();
  sub->add_option("--min-confidence", o->min_confidence, "Leave out signs cut less clearly than this (0 to 1)")
      ->check(finite_number("", 0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--signs", o->signs,
                  "The glosses in order, an isolated take of each (FILE or FILE@FIRST:LAST, comma-separated): every sign "
                  "found by matching its take (files IN.01.GLOSS.c3d, ...)")
      ->delimiter(',');
  add_boundary_options(*sub, o->bounds);
  sub->footer("Examples:\n  gapless split session.c3d -o signs --context 30\n  gapless split sentence.c3d -o signs --signs cat.c3d,black.c3d");
  sub->callback([o] { run_split(*o); });
}

void add_splice(CLI::App& app) {
  auto o = std::make_shared<splice_args>();
  auto* sub = app.add_subcommand("splice", "Splice signs recorded one by one into a sentence, with transitions between them");
  sub->add_option("IN", o->in, "C3D takes, one sign each, in sentence order (at least two)")->required()->expected(2, -1);
  sub->add_option("-o,--output", o->out, "C3D file to write (never one of the inputs)")->required();
  std::vector<std::string> methods = transition_names;
  for (const auto& m : rotation_transition_names())
    if (std::find(methods.begin(), methods.end(), m) == methods.end()) methods.push_back(m);
  sub->add_option("--method", o->method,
                  "Transition policy: in marker space " + joined(transition_names) + "; with --space rotation " +
                      joined(rotation_transition_names()))
      ->check(CLI::IsMember(methods))
      ->capture_default_str();
  sub->add_option("--space", o->space,
                  "markers: interpolate every marker; rotation: calibrate a skeleton to the first take and interpolate "
                  "its joint rotations (markers by forward kinematics)")
      ->check(CLI::IsMember({"markers", "rotation"}))
      ->capture_default_str();
  sub->add_option("--template", o->template_name,
                  "With --space rotation: the skeleton template (built-in name, \"proposed\", or a JSON file); default: "
                  "the built-in one whose markers the first take has, else one proposed from it");
  auto* frames = sub->add_option("--frames", o->frames, "Transition length in frames (a fixed duration)")
                     ->check(whole_number("frames", 0));
  sub->add_option("--duration", o->duration,
                  "Duration model: fixed (30 frames), distance (30 frames per 200 mm at 100 Hz), fitts (fitted to the takes)")
      ->check(CLI::IsMember({"fixed", "distance", "fitts"}))
      ->capture_default_str()
      ->excludes(frames);
  sub->add_option("--max-transition", o->max_transition,
                  "Longest transition in seconds; a longer --frames or duration is refused before any work")
      ->check(CLI::Range(0.001, 60.0))
      ->capture_default_str();
  sub->add_option("--context", o->context, "Sign frames each side the interpolants see (0: the whole sign)")
      ->check(whole_number("frames", 0))
      ->capture_default_str();
  auto* arch = sub->add_option("--arch", o->arch,
                               "Arch ratio of arched and minimum-jerk-via (default: fitted to the takes' movements)")
                   ->check(finite_number("", -1.0, 1.0));
  auto* no_trim = sub->add_flag("--no-trim", o->no_trim, "Keep every frame of every take (no sign boundaries)");
  sub->add_option("--range", o->ranges,
                  "The sign's frames FIRST:LAST given by hand, once for every take or once per take in order "
                  "(two ranges of one take splice it with itself)")
      ->allow_extra_args(false)
      ->excludes(no_trim);
  sub->add_flag("--no-align", o->no_align, "Do not move each take onto the previous one");
  sub->add_flag("--rotate", o->rotate, "Also turn each take about the vertical to face as the previous one");
  sub->add_flag("--rigid", o->rigid, "Keep the lengths of marker pairs that are rigid in the signs");
  sub->add_flag("--own-timing", o->own_timing,
                "A hand that leaves or joins the sentence (resting at one end) moves on the duration of its own travel, "
                "into the next sign or from the previous one");
  add_boundary_options(*sub, o->bounds);
  sub->add_option("--annotations", o->annotations,
                  "Write JSON: the sentence's parts (sign / transition) and every frame's source");
  sub->add_flag("--json", o->json, "Print the JSON report on stdout (the log goes to stderr)");
  sub->add_option("--report", o->report, "Also write the JSON report to this file (docs/reference/reports.md)");
  sub->callback([o, arch] {
    o->arch_given = arch->count() > 0;
    run_splice(*o);
  });
}

void add_compare(CLI::App& app) {
  auto o = std::make_shared<compare_args>();
  auto* sub = app.add_subcommand("compare", "Compare a spliced sentence with the same sentence signed naturally");
  sub->add_option("SPLICED", o->spliced, "The spliced sentence (C3D)")->required();
  sub->add_option("NATURAL", o->natural,
                  "The natural take of the same sentence (C3D): cut to its signing as gapless segment finds it, or "
                  "NATURAL@FIRST:LAST")
      ->required();
  sub->add_flag("--whole-natural", o->whole_natural, "Compare with every frame of the natural take");
  sub->add_option("--report", o->report, "Also write the JSON report to this file (docs/reference/reports.md)");
  sub->add_option("--speed-markers", o->speed_markers,
                  "Markers whose speed gives peak speed, SPARC and LDLJ (default: the natural take's hand markers)");
  sub->add_option("--dtw-band", o->band, "Sakoe-Chiba band of the DTW in frames (0: none)")
      ->check(whole_number("frames", 0))
      ->capture_default_str();
  sub->add_flag("--per-marker", o->per_marker, "Also print the error of every marker");
  sub->add_flag("--json", o->json, "Print JSON instead of a table");
  sub->footer("Examples:\n  gapless compare cat-black.spliced.c3d cat-black.c3d\n"
              "  gapless compare cat-black.spliced.c3d cat-black.c3d@140:372 --per-marker");
  sub->callback([o] { run_compare(*o); });
}

void add_synth(CLI::App& app) {
  auto o = std::make_shared<synth_args>();
  auto* sub = app.add_subcommand(
      "synth", "Write the synthetic signer's takes (every sign alone, every noun + adjective pair) with their ground truth");
  sub->add_option("OUTDIR", o->dir, "Folder to write into (created if missing)")->required();
  sub->add_option("--seed", o->seed, "Seed of the performances and artefacts")
      ->check(whole_number("", 0))
      ->capture_default_str();
  sub->callback([o] { run_synth(*o); });
}

void add_demo(CLI::App& app) {
  auto o = std::make_shared<demo_args>();
  auto* sub = app.add_subcommand("demo", "Run the whole pipeline on the synthetic signer: synth, clean, segment, "
                                         "splice every pair with several methods, compare with the natural takes");
  sub->add_option("OUTDIR", o->dir, "Folder for every output (created if missing)")->required();
  sub->add_option("--seed", o->seed, "Seed of the synthetic session")->check(whole_number("", 0))->capture_default_str();
  sub->add_option("--methods", o->methods,
                  "Transition methods to compare, comma-separated: those of gapless splice, and rotation-space ones as "
                  "rotation-NAME (rotation-slerp, rotation-c2, ...)")
      ->capture_default_str();
  sub->add_flag("--own-timing", o->own_timing,
                "Splice as gapless splice --own-timing does: a leaving or joining hand on the duration of its own travel");
  sub->callback([o] { run_demo(*o); });
}

void add_plot(CLI::App& app) {
  auto o = std::make_shared<plot_request>();
  auto* sub = app.add_subcommand("plot", "Draw marker trajectories or 3D hand paths as an SVG figure");
  sub->add_option("IN", o->in, "C3D takes to draw (one, or two overlaid: the first solid, the second dashed)")
      ->required()
      ->expected(1, 2);
  sub->add_option("-o,--output", o->out, "SVG file to write (never one of the inputs)")->required();
  sub->add_option("--kind", o->kind, "trajectories: x, y, z against time; paths: front, side and top projections")
      ->check(CLI::IsMember({"trajectories", "paths"}))
      ->capture_default_str();
  sub->add_option("--markers", o->markers, "Markers to draw, comma-separated (default: the first take's hand markers)");
  sub->add_option("--raw", o->raw, "The first take before filling: its gaps that the first take has filled are marked");
  sub->add_option("--annotations", o->annotations, "JSON of gapless splice --annotations: its transitions are marked");
  sub->add_option("--labels", o->labels, "Legend labels of the takes, comma-separated (default: the file names)");
  sub->add_option("--range", o->range, "Only the frames FIRST:LAST of the first take (its frame numbers)");
  sub->add_option("--title", o->title, "Title of the figure (default: the file names)");
  sub->add_option("--time", o->time, "The time axis of trajectories: seconds from the first frame, frame numbers, or both")
      ->check(CLI::IsMember({"seconds", "frames", "both"}))
      ->capture_default_str();
  sub->add_option("--vertical", o->vertical,
                  "The up of the paths' front and side projections (auto: the axis the head is above the trunk along, else "
                  "POINT:Y_SCREEN, else z)")
      ->check(CLI::IsMember({"auto", "x", "y", "z"}))
      ->capture_default_str();
  sub->callback([o] { run_plot(*o); });
}

void add_view(CLI::App& app) {
  auto o = std::make_shared<view_request>();
  auto* sub = app.add_subcommand("view", "Write a self-contained HTML page that plays one or two takes as stick figures, "
                                             "with their events, a floor grid and axes");
  sub->add_option("IN", o->in, "C3D take to play (the spliced sentence, with --annotations)")->required();
  sub->add_option("IN2", o->in2, "A second take to play beside it, in step (say the natural sentence)");
  sub->add_option("-o,--output", o->out, "HTML file to write (never one of the inputs)")->required();
  sub->add_option("--labels", o->labels, "Names of the takes on the page, comma-separated (default: the file names)");
  sub->add_option("--annotations", o->annotations,
                  "gapless splice --annotations JSON of the first take: its transitions are marked on the timeline");
  sub->add_option("--links", o->links,
                  "More segment lines to draw, as A-B pairs, comma-separated (beside the known marker sets' lines and the "
                  "rigid pairs of markers no set names)");
  sub->add_option("--trail", o->trail, "Seconds of trail behind the hand markers (0: trails off)")
      ->check(finite_number("seconds", 0.0, 60.0))
      ->capture_default_str();
  sub->add_option("--title", o->title, "Title of the page (default: the labels)");
  sub->add_option("--vertical", o->vertical, "The vertical axis (auto: the axis the head is above the trunk along, else POINT:Y_SCREEN, else z)")
      ->check(CLI::IsMember({"auto", "x", "y", "z"}))
      ->capture_default_str();
  sub->add_option("--skeleton", o->skeleton,
                  "Draw a skeleton's bones beside the markers: a file gapless skeleton wrote, or a template (built-in name or "
                  "FILE.json) calibrated to each take");
  sub->callback([o] { write_view(*o, std::cout); });
}

/// The built-in skeleton templates, for --help: "thesis-41, full-body-fingers-83, ...".
std::string template_names() {
  std::string out;
  for (const auto& n : skeleton::templates::names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void add_skeleton(CLI::App& app) {
  auto o = std::make_shared<skeleton_args>();
  auto* sub = app.add_subcommand("skeleton", "Calibrate a skeleton template to a take: joint centres, axes, bone and marker "
                                             "offsets, with a report of what decided each");
  sub->add_option("IN", o->in, "C3D take to calibrate to (the joints moving through their range)");
  sub->add_option("-o,--output", o->out, "JSON file to write: the calibrated skeleton and the calibration report (never the input)");
  sub->add_option("--template", o->template_name,
                  "Built-in template (" + template_names() + ") or a template file (JSON); default: the built-in one "
                  "whose markers the take has");
  sub->add_option("--write-template", o->write_template, "Write the template as an editable JSON file (no calibration needed)");
  sub->add_option("--reference-frame", o->reference_frame,
                  "The frame (the file's numbering) of the reference pose (default: the earliest seeing the most markers)")
      ->check(whole_number("", 0));
  sub->callback([o] { run_skeleton(*o); });
}

void add_bvh(CLI::App& app) {
  auto o = std::make_shared<bvh_args>();
  auto* sub = app.add_subcommand("bvh", "Calibrate (or read a calibrated skeleton), solve inverse kinematics over every frame "
                                        "and write the motion as BVH (Blender, MotionBuilder)");
  sub->add_option("IN", o->in, "C3D take to convert")->required();
  sub->add_option("-o,--output", o->out, "BVH file to write (never the input)")->required();
  auto* tmpl = sub->add_option("--template", o->template_name,
                               "Built-in template or template file (JSON) to calibrate with; default: the built-in one whose markers "
                               "the take has");
  sub->add_option("--skeleton", o->skeleton, "A skeleton gapless skeleton wrote (JSON): use it instead of calibrating")->excludes(tmpl);
  sub->add_option("--units", o->units, "Units of the file: mm (import into Blender at scale 0.001), cm (MotionBuilder), m")
      ->check(CLI::IsMember({"mm", "cm", "m"}))
      ->capture_default_str();
  sub->add_option("--print-joints", o->print_joints,
                  "Print the world position of every joint at these frames (the file's numbering), comma-separated");
  sub->callback([o] { run_bvh(*o); });
}

} // namespace

} // namespace gapless::cli

namespace {

/// One line: newlines and tabs of a message become spaces.
std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r' || ch == '\t') ch = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

int error(const std::string& message) {
  std::cerr << "gapless: error: " << one_line(message) << '\n';
  return 1;
}

/// True for "--max-gap: must ..." or "MARKER: must ...": an option (or a positional name in
/// capitals), a colon, and a sentence that starts with "must".
bool is_our_check(const std::string& what) {
  const auto colon = what.find(": ");
  if (colon == std::string::npos || colon == 0 || what.compare(colon + 2, 5, "must ") != 0) return false;
  const std::string_view name(what.data(), colon);
  const auto in = [](char c, bool option) {
    return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || (option && (c == '-' || (c >= 'a' && c <= 'z')));
  };
  const bool option = name.size() >= 2 && name[0] == '-';
  for (std::size_t i = option ? 1 : 0; i < name.size(); ++i)
    if (!in(name[i], option)) return false;
  return true;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"gapless: repair optical motion-capture recordings and splice signs into sentences (C3D in, C3D out)", "gapless"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gapless 0.1.0");
  gapless::cli::add_info(app);
  gapless::cli::add_convert(app);
  gapless::cli::add_trim(app);
  gapless::cli::add_edit(app);
  gapless::cli::add_resample(app);
  gapless::cli::add_fill(app);
  gapless::cli::add_filter(app);
  gapless::cli::add_clean(app);
  gapless::cli::add_segment(app);
  gapless::cli::add_split(app);
  gapless::cli::add_splice(app);
  gapless::cli::add_compare(app);
  gapless::cli::add_synth(app);
  gapless::cli::add_demo(app);
  gapless::cli::add_plot(app);
  gapless::cli::add_view(app);
  gapless::cli::add_skeleton(app);
  gapless::cli::add_bvh(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ValidationError& e) {
    // "--max-gap: must be a whole number ..." (the checks of checks.hpp) reads as a sentence.
    // Plain string tests, not <regex>: GCC 12's regex compiler trips -Wmaybe-uninitialized
    // under the sanitizer build.
    if (const std::string what = e.what(); is_our_check(what)) {
      const auto colon = what.find(": ");
      return error(what.substr(0, colon) + " " + what.substr(colon + 2));
    }
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 1;
  } catch (const gapless::cli::usage_error& e) {
    return error(e.what());
  } catch (const nlohmann::json::exception& e) {
    // "[json.exception.type_error.302] type must be number, but is string": the words only.
    std::string what = e.what();
    if (const auto close = what.find("] "); what.starts_with("[json.exception.") && close != std::string::npos)
      what = what.substr(close + 2);
    return error("unexpected JSON content: " + what);
  } catch (const std::filesystem::filesystem_error& e) {
    std::string what = "cannot access \"" + e.path1().string() + "\"";
    if (!e.path2().empty()) what += " or \"" + e.path2().string() + "\"";
    return error(what + ": " + e.code().message());
  } catch (const std::bad_alloc&) {
    return error("out of memory: the input asks for more memory than this machine has");
  } catch (const std::exception& e) {
    return error(e.what());
  } catch (...) {
    return error("unexpected failure (not a standard exception); please report how to reproduce it");
  }
  return 0;
}
