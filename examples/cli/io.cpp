// SPDX-License-Identifier: MIT
// Loading and saving C3D files for every subcommand.
#include <charconv>
#include <filesystem>
#include <optional>
#include <string_view>
#include <iostream>
#include <system_error>
#include <utility>

#include "checks.hpp"
#include "cli.hpp"

namespace gapless::cli {

frame_range parse_frame_range(std::string_view range, const std::string& what) {
  const auto end_of = [&](std::string_view text) -> std::optional<long> {
    if (text.empty()) return std::nullopt;
    long v = 0;
    const auto [ptr, error] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (error != std::errc() || ptr != text.data() + text.size() || v < 0)
      throw usage_error(what + " is not FIRST:LAST (the file's frame numbers, whole numbers ≥ 0, either may be left out, "
                               "e.g. 100:250 or 100:), got \"" + std::string(text) + "\"");
    return v;
  };
  const auto colon = range.find(':');
  if (colon == std::string_view::npos)
    throw usage_error(what + " is not FIRST:LAST (the file's frame numbers, either may be left out, e.g. 100:250 or 100:)");
  frame_range out{end_of(range.substr(0, colon)), end_of(range.substr(colon + 1))};
  if (out.first && out.last && *out.first > *out.last)
    throw usage_error(what + " is reversed: the first frame " + std::to_string(*out.first) + " is after the last " +
                      std::to_string(*out.last) + " (write " + std::to_string(*out.last) + ":" +
                      std::to_string(*out.first) + ")");
  return out;
}

take_path parse_take_path(const std::string& argument) {
  std::error_code ec;
  const auto at = argument.rfind('@');
  if (at == std::string::npos || std::filesystem::exists(argument, ec)) return {argument, {}, {}};
  const std::string_view range = std::string_view(argument).substr(at + 1);
  // "take@home.c3d" that does not exist is a missing file, not a range.
  if (range.find(':') == std::string_view::npos &&
      (range.empty() || range.find_first_not_of("0123456789") != std::string_view::npos))
    return {argument, {}, {}};
  const frame_range r = parse_frame_range(range, "\"" + argument + "\": the range after '@'");
  return {argument.substr(0, at), r.first, r.last};
}

std::string file_of(const std::string& argument) { return argument.empty() ? argument : parse_take_path(argument).file; }

std::pair<index_type, index_type> rows_of(const take_path& take, const clip<double>& c) {
  const long first = c.first_frame(), last = c.frame_number(c.frames() - 1);
  const long from = take.first.value_or(first), to = take.last.value_or(last);
  if (c.frames() == 0 || from < first || to > last || from > to)
    throw usage_error("\"" + take.file + "@" + (take.first ? std::to_string(*take.first) : "") + ":" +
                      (take.last ? std::to_string(*take.last) : "") + "\": frames " + std::to_string(from) + ":" +
                      std::to_string(to) + " are not inside " + take.file + "'s frames " + std::to_string(first) + ":" +
                      std::to_string(last));
  return {index_type(from - first), index_type(to - first + 1)};
}

c3d::recording load_whole(const std::string& argument) {
  const std::string file = file_of(argument);
  check_files({file}, {});
  auto rec = c3d::read(file);
  note_renamed_labels(rec, file, std::cerr);
  return rec;
}

c3d::recording load(const std::string& argument) {
  const take_path take = parse_take_path(argument);
  auto rec = load_whole(argument);
  if (!take.ranged()) return rec;
  const auto [begin, end] = rows_of(take, rec.points);
  c3d::cut_report report;
  auto out = c3d::cut(rec, begin, end, &report);
  std::cerr << argument << ": frames " << report.first_frame << " to " << report.last_frame << " (" << (end - begin) << " of "
            << report.frames_before << ")";
  const std::size_t dropped = report.events_dropped + report.header_events_dropped;
  if (dropped) std::cerr << "; " << dropped << (dropped == 1 ? " event" : " events") << " outside the range left out";
  std::cerr << '\n';
  return out;
}

void refuse_to_overwrite(const std::filesystem::path& in, const std::filesystem::path& out) {
  std::error_code ec;
  const std::filesystem::path file = file_of(in.string());
  if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(file, out, ec))
    throw usage_error("refusing to overwrite the input file \"" + file.string() + "\"; give another output path");
}

c3d::recording recording_of(clip<double> points) {
  c3d::recording rec;
  rec.points = std::move(points);
  rec.residuals = Eigen::MatrixXf::Zero(rec.points.frames(), rec.points.markers());
  rec.camera_masks = c3d::camera_mask_matrix::Zero(rec.points.frames(), rec.points.markers());
  for (index_type m = 0; m < rec.points.markers(); ++m)
    for (index_type r = 0; r < rec.points.frames(); ++r)
      if (rec.points.is_gap(r, m)) rec.residuals(r, m) = -1.0f;
  rec.labels = rec.points.marker_names();
  rec.descriptions.assign(rec.labels.size(), "");
  return rec;
}

void save(const c3d::recording& rec, const std::filesystem::path& in, const std::filesystem::path& out) {
  refuse_to_overwrite(in, out);
  c3d::write(rec, out);
}

} // namespace gapless::cli
