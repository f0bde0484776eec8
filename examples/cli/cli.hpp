// SPDX-License-Identifier: MIT
#pragma once
// Shared pieces of the `gapless` command-line tool: one file per subcommand does its work
// (commands.hpp); main.cpp reads the command line.

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "c3d/c3d.hpp"
#include <gapless/core.hpp>

namespace gapless::cli {

/// A user error (bad usage or bad input): printed as "gapless: error: ..." with exit status 1.
struct usage_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A take as a command line names it: FILE, or FILE@FIRST:LAST, the frames FIRST to LAST of
/// the file (its own frame numbers, both included; FILE@FIRST: to the end, FILE@:LAST from the
/// start). An argument that names an existing file is that file, '@' and all.
struct take_path {
  std::string file;
  std::optional<long> first, last; ///< the range's ends as given (none: the file's own)
  bool ranged() const noexcept { return first || last; }
};

/// The ends of a range FIRST:LAST of frame numbers, either left out (none: the take's own).
struct frame_range {
  std::optional<long> first, last;
};

/// Parses [FIRST]:[LAST] (whole numbers ≥ 0); a usage_error starting with `what` for anything
/// else, or FIRST after LAST. The one parser of `FILE@FIRST:LAST` and of `--range`.
frame_range parse_frame_range(std::string_view range, const std::string& what);

/// Splits a command-line take into its file and range; a usage_error for a range that is not
/// [FIRST]:[LAST] of whole numbers ≥ 0, or FIRST after LAST.
take_path parse_take_path(const std::string& argument);

/// The file of a command-line take (FILE@FIRST:LAST gives FILE).
std::string file_of(const std::string& argument);

/// Rows [begin, end) of `c` that the range of `take` names; a usage_error, naming the frames
/// `c` has, when they are not inside it.
std::pair<index_type, index_type> rows_of(const take_path& take, const clip<double>& c);

/// Reads the whole C3D file of a command-line take (its range, if any, not applied).
c3d::recording load_whole(const std::string& argument);

/// Reads a C3D file, cut to the range of FILE@FIRST:LAST (`c3d::cut`: analog and events go
/// with their frames; one line on stderr says what was kept); errors name the file, and a
/// range outside its frames says which frames it has.
c3d::recording load(const std::string& argument);
/// Throws usage_error when `out` is the file `in` (checked before any work is done, and again
/// by `save`).
void refuse_to_overwrite(const std::filesystem::path& in, const std::filesystem::path& out);
/// A recording of `points` alone: residuals 0 (−1 at gaps), no camera masks, no analog data.
c3d::recording recording_of(clip<double> points);
/// Writes `rec` to `out`, refusing to overwrite `in` (the input is never overwritten).
void save(const c3d::recording& rec, const std::filesystem::path& in, const std::filesystem::path& out);

/// The samples a command has changed, noted stage by stage (a byte per marker-frame), so that
/// the residual words can be set at the end without a copy of the clip as read beside the
/// working one (peak memory: docs/benchmarks.md).
class changed_samples {
public:
  /// Nothing changed yet in `as_read`, the points as the file gave them.
  explicit changed_samples(const clip<double>& as_read);
  /// Notes every sample where `after` (a stage's output) differs from `before` (its input):
  /// a gap on one side only, or another position. `before` holds markers `first`, `first` + 1,
  /// ... of the points noted so far (all of them by default); `after` has its frames and
  /// markers, in the same order, and may add markers after the last one (virtual markers):
  /// those are new everywhere.
  void note(const clip<double>& before, const clip<double>& after, index_type first = 0);
  /// Sets the residual words of `rec` (whose points are the last stage's output), as the C3D
  /// convention has them: unchanged samples keep their residual and camera mask; samples that
  /// are new or changed (filled, filtered, computed) get residual 0 and, where the cameras
  /// never saw them, mask 0; gaps are invalid (−1).
  void mark(c3d::recording& rec) const;

private:
  using flags = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>;
  flags changed_; ///< frames × markers: 1 where a stage changed the sample
  flags seen_;    ///< frames × markers as read: 1 where the file had a sample
};
/// Moves FORCE_PLATFORM:CORNERS (lab coordinates, in the file's unit) by x ↦ R x + t (t in
/// mm), as the markers were moved, so that plates and markers still line up. ORIGIN is in the
/// plate's own frame and does not change; the analog forces are in the plate's frame too.
void move_force_plates(c3d::recording& rec, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_mm);

/// The names of the points of `c` that are model outputs (angles, forces, ...).
inline std::vector<std::string> model_outputs(const clip<double>& c) {
  std::vector<std::string> out;
  for (index_type m = 0; m < c.markers(); ++m)
    if (!c.is_position(m)) out.push_back(c.marker_name(m));
  return out;
}

/// The gap report as a fixed-width table (like Vicon Nexus's quality tab).
void print_gap_table(std::ostream& os, const gap_report& report, bool only_markers_with_gaps = false);

} // namespace gapless::cli
