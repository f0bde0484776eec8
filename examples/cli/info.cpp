// SPDX-License-Identifier: MIT
// gapless info FILE.c3d[@FIRST:LAST] [--json] [--gaps] — markers, frames, rate, units, events and
// the gap report (with --gaps every gap, with its frames).
#include <iomanip>
#include <iostream>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "json_text.hpp"

namespace gapless::cli {

namespace {

/// Every gap of every point: its kind and frames (the file's numbering).
nlohmann::json gaps_json(const clip<double>& c) {
  nlohmann::json out = nlohmann::json::array();
  for (index_type m = 0; m < c.markers(); ++m)
    for (const auto& g : find_gaps(c, m))
      out.push_back({{"marker", c.marker_name(m)},
                     {"kind", to_string(g.kind)},
                     {"first_frame", c.frame_number(g.begin)},
                     {"last_frame", c.frame_number(g.end - 1)},
                     {"frames", g.size()}});
  return out;
}

/// The longest interior gap of the take: its marker and frames, or none.
struct longest {
  std::string marker;
  gap where;
};
std::optional<longest> longest_interior_gap(const clip<double>& c) {
  std::optional<longest> best;
  for (index_type m = 0; m < c.markers(); ++m)
    for (const auto& g : find_gaps(c, m))
      if (g.kind == gap_kind::interior && (!best || g.size() > best->where.size())) best = longest{c.marker_name(m), g};
  return best;
}

nlohmann::json to_json(const std::string& file, const c3d::recording& rec, const gap_report& report, bool every_gap) {
  const auto& c = rec.points;
  nlohmann::json markers = nlohmann::json::array();
  index_type positions = 0;
  nlohmann::json outputs = nlohmann::json::object();
  for (const auto& m : report.markers) {
    if (is_position(m.role)) {
      ++positions;
    } else {
      auto& kind = outputs[std::string(to_string(m.role))];
      if (kind.is_null()) kind = {{"count", 0}, {"unit", c3d::unit_of(rec, m.role)}};
      kind["count"] = kind["count"].get<int>() + 1;
    }
    // The box the point's valid samples span (null when it has none).
    const index_type k = c.marker_index(m.marker);
    nlohmann::json low = nullptr, high = nullptr;
    if (m.valid_frames > 0) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (index_type r = 0; r < c.frames(); ++r)
        if (!c.is_gap(r, k)) lo = lo.cwiseMin(c.position(r, k)), hi = hi.cwiseMax(c.position(r, k));
      low = {lo.x(), lo.y(), lo.z()};
      high = {hi.x(), hi.y(), hi.z()};
    }
    // Valid samples the file marks as computed (residual 0: filled, filtered, made by a model).
    index_type computed = 0;
    if (rec.residuals.rows() == c.frames() && rec.residuals.cols() == c.markers())
      for (index_type r = 0; r < c.frames(); ++r) computed += !c.is_gap(r, k) && rec.residuals(r, k) == 0.0f;
    markers.push_back({{"name", m.marker},
                       {"computed_frames", computed},
                       {"min", low},
                       {"max", high},
                       {"role", std::string(to_string(m.role))},
                       {"unit", c3d::unit_of(rec, m.role)},
                       {"gaps", m.gaps},
                       {"interior_gaps", m.interior_gaps},
                       {"missing_frames", m.missing_frames},
                       {"longest_gap", m.longest_gap},
                       {"valid_frames", m.valid_frames}});
  }
  nlohmann::json events = nlohmann::json::array();
  for (const auto& [frame, e, from_header] : c3d::events_with_frames(rec))
    events.push_back({{"frame", frame},
                      {"time_s", e.seconds},
                      {"context", e.context},
                      {"label", e.label},
                      {"description", e.description},
                      {"source", from_header ? "header" : "EVENT"}});
  nlohmann::json longest_gap = nullptr;
  if (const auto g = longest_interior_gap(c))
    longest_gap = {{"marker", g->marker},
                   {"first_frame", c.frame_number(g->where.begin)},
                   {"last_frame", c.frame_number(g->where.end - 1)},
                   {"frames", g->where.size()}};
  nlohmann::json out = {{"file", file},
          {"points", c.markers()},
          {"markers", positions},
          {"model_outputs", outputs},
          {"frames", c.frames()},
          {"first_frame", c.first_frame()},
          {"rate_hz", c.rate()},
          {"duration_s", double(c.frames()) / c.rate()},
          {"units", "mm"},
          {"file_units", std::string(to_string(rec.units))},
          {"analog_channels", rec.analog.cols()},
          {"analog_rate_hz", rec.analog_rate()},
          {"missing_fraction", report.missing_fraction()},
          {"total_gaps", report.total_gaps()},
          {"total_missing_frames", report.total_missing()},
          {"longest_interior_gap", longest_gap},
          {"events", events},
          {"gap_report", markers}};
  if (every_gap) out["gaps"] = gaps_json(c);
  return out;
}

} // namespace

void run_info(const info_args& o) {
  check_files({o.file}, {o.report});
  const auto rec = load(o.file);
  const auto& c = rec.points;
  const auto report = report_gaps(c);
  if (o.json || !o.report.empty()) emit_report(to_json(o.file, rec, report, o.gaps), "info", o.json, o.report);
  if (o.json) return;
  const auto outputs = model_outputs(c);
  std::cout << "file:     " << o.file << '\n'
            << "markers:  " << c.markers() - static_cast<index_type>(outputs.size()) << '\n';
  if (!outputs.empty()) {
    std::cout << "model outputs: " << outputs.size() << " (";
    bool first = true;
    for (const point_role role : all_point_roles) {
      index_type n = 0;
      for (index_type m = 0; m < c.markers(); ++m) n += c.role(m) == role;
      if (n == 0 || is_position(role)) continue;
      const auto unit = c3d::unit_of(rec, role);
      std::cout << (first ? "" : ", ") << n << ' ' << to_string(role) << (n == 1 ? "" : "s")
                << (unit.empty() ? "" : " in " + unit);
      first = false;
    }
    std::cout << "; kept as they are by every command)\n";
  }
  std::cout
            << "frames:   " << c.frames() << " (first frame " << c.first_frame() << ")\n"
            << "rate:     " << c.rate() << " Hz (" << std::fixed << std::setprecision(2)
            << double(c.frames()) / c.rate() << " s)\n"
            << "units:    mm (file: " << to_string(rec.units) << ")\n"
            << "analog:   " << rec.analog.cols() << " channels";
  if (rec.analog.cols() > 0) std::cout << " at " << rec.analog_rate() << " Hz";
  std::cout << '\n';
  const auto events = c3d::events_with_frames(rec);
  std::cout << "events:   " << events.size() << '\n';
  for (const auto& [frame, e, from_header] : events)
    std::cout << "  frame " << frame << " (" << std::setprecision(3) << e.seconds << " s)  "
              << (e.context.empty() ? std::string() : e.context + "  ") << e.label
              << (e.description.empty() ? std::string() : "  — " + e.description) << (from_header ? "  [header]" : "") << '\n';
  std::cout << '\n';
  print_gap_table(std::cout, report);
  if (const auto g = longest_interior_gap(c))
    std::cout << "\nlongest interior gap: " << g->marker << ", frames " << c.frame_number(g->where.begin) << " to "
              << c.frame_number(g->where.end - 1) << " (" << g->where.size() << " frames)\n";
  if (!o.gaps) return;
  std::cout << "\nevery gap (frames of the file, both included):\n"
            << std::left << std::setw(24) << "marker" << std::setw(10) << "kind" << std::right << std::setw(9) << "first"
            << std::setw(9) << "last" << std::setw(9) << "frames" << '\n';
  for (index_type m = 0; m < c.markers(); ++m)
    for (const auto& g : find_gaps(c, m))
      std::cout << std::left << std::setw(24) << c.marker_name(m) << std::setw(10) << to_string(g.kind) << std::right
                << std::setw(9) << c.frame_number(g.begin) << std::setw(9) << c.frame_number(g.end - 1) << std::setw(9)
                << g.size() << '\n';
}

} // namespace gapless::cli
