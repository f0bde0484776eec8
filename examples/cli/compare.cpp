// SPDX-License-Identifier: MIT
// gapless compare SPLICED.c3d NATURAL.c3d[@FIRST:LAST] [--whole-natural] [--speed-markers A,B] [--dtw-band N]
//                 [--per-marker] [--json]
// — a spliced sentence against the same sentence signed naturally: error, timing,
// smoothness, rigidity.
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include <gapless/metrics.hpp>
#include <gapless/splice.hpp>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "json_text.hpp"
#include "methods.hpp"
#include "segment.hpp"

namespace gapless::cli {

namespace {

/// Rows [begin, end) of `take` from its first "Sign start" event to its last "Sign end" (as
/// `gapless segment --events` writes them), or none when it lacks either or they are reversed.
std::optional<std::pair<index_type, index_type>> signs_from_events(const c3d::recording& rec) {
  std::optional<long> first, last;
  for (const auto& e : c3d::events_with_frames(rec)) {
    if (e.event.label == "Sign start" && !first) first = e.frame;
    if (e.event.label == "Sign end") last = e.frame;
  }
  const clip<double>& c = rec.points;
  if (!first || !last || *first > *last || *first < c.first_frame() || *last > c.frame_number(c.frames() - 1))
    return std::nullopt;
  return std::pair{index_type(*first - c.first_frame()), index_type(*last - c.first_frame() + 1)};
}

nlohmann::json to_json(const metrics::compare_report& r) {
  nlohmann::json markers = nlohmann::json::array();
  for (const auto& m : r.markers)
    markers.push_back({{"marker", m.marker},
                       {"mean_mm", m.mean_mm},
                       {"max_mm", m.max_mm},
                       {"dtw_mean_mm", m.dtw_mean_mm},
                       {"path_length_spliced_mm", m.path_length_spliced_mm},
                       {"path_length_natural_mm", m.path_length_natural_mm}});
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"mean_mm", number(r.mean_mm)},
          {"max_mm", number(r.max_mm)},
          {"dtw_mean_mm", number(r.dtw_mean_mm)},
          {"duration_spliced_s", r.duration_spliced_s},
          {"duration_natural_s", r.duration_natural_s},
          {"duration_error_s", r.duration_error_s},
          {"peak_speed_spliced_mm_s", number(r.peak_speed_spliced)},
          {"peak_speed_natural_mm_s", number(r.peak_speed_natural)},
          {"peak_speed_ratio", number(r.peak_speed_ratio)},
          {"sparc_spliced", number(r.sparc_spliced)},
          {"sparc_natural", number(r.sparc_natural)},
          {"ldlj_spliced", number(r.ldlj_spliced)},
          {"ldlj_natural", number(r.ldlj_natural)},
          {"rigidity_drift_mm", number(r.rigidity_drift_mm)},
          {"rigid_pairs", r.rigid_pairs_used.size()},
          {"speed_markers", r.speed_markers_used},
          {"only_in_spliced", r.only_in_spliced},
          {"only_in_natural", r.only_in_natural},
          {"markers", markers}};
}

} // namespace

void run_compare(const compare_args& o) {
  check_files({o.spliced, o.natural}, {o.report});
  const auto spliced = load(o.spliced).points;
  const auto natural_recording = load(o.natural);
  const auto& natural_take = natural_recording.points;
  // The spliced sentence runs from its first sign's start to its last sign's end; the natural
  // take, recorded from rest to rest, is cut alike: from its first "Sign start" event to its
  // last "Sign end" when it has them (gapless segment --events, or a person in Mokka or
  // Nexus), else to its signing as gapless segment finds it, unless a range
  // (NATURAL@FIRST:LAST) or --whole-natural says otherwise.
  std::string natural_part;
  clip<double> natural;
  if (o.whole_natural || parse_take_path(o.natural).ranged()) {
    natural = natural_take;
    natural_part = o.whole_natural ? "the whole take (--whole-natural)" : "the range given";
  } else if (const auto rows = signs_from_events(natural_recording)) {
    natural = natural_take.sub_clip(rows->first, rows->second);
    natural_part = "its signing, from its first Sign start event to its last Sign end (NATURAL@FIRST:LAST or "
                   "--whole-natural to choose)";
  } else {
    const auto choice = guess_hands(natural_take);
    if (!choice.refused.empty()) {
      natural = natural_take;
      natural_part = "the whole take: no hands to find its signing by (" + choice.refused + "; NATURAL@FIRST:LAST to choose)";
    } else {
      const auto b = find_sign_boundaries(natural_take);
      natural = natural_take.sub_clip(b.begin, b.end);
      natural_part = "its signing, as gapless segment finds it (rule " + b.rule + "; NATURAL@FIRST:LAST or --whole-natural to choose)";
    }
  }
  const std::string compared = o.spliced + " frames " + std::to_string(spliced.first_frame()) + " to " +
                               std::to_string(spliced.frame_number(spliced.frames() - 1)) + " with " + o.natural + " frames " +
                               std::to_string(natural.first_frame()) + " to " +
                               std::to_string(natural.frame_number(natural.frames() - 1)) + ": " + natural_part;
  // The time warping keeps a step for every pair of frames (a byte each, with or without a
  // band) and its time grows with pairs × markers: bounded before the work.
  constexpr double max_pairs = 1e8;
  if (const double pairs = double(spliced.frames()) * double(natural.frames()); pairs > max_pairs) {
    std::ostringstream why;
    why << "compare aligns every frame of one take with every frame of the other: " << spliced.frames() << " x "
        << natural.frames() << " frames would need " << std::setprecision(3) << pairs / 1e9
        << " GB; compare takes of at most 1e8 frame pairs (two takes of 10000 frames, 100 s at 100 Hz): it is for sentences, not whole sessions";
    throw usage_error(why.str());
  }
  metrics::compare_options co;
  co.dtw_band = o.band;
  co.speed_markers = resolve_markers(natural, split_names(o.speed_markers), "--speed-markers", o.natural);
  for (const auto& name : co.speed_markers) resolve_marker(spliced, name, "--speed-markers", o.spliced);
  std::string speed_rule = "given";
  if (co.speed_markers.empty()) {
    const auto choice = guess_hands(natural);
    if (!choice.refused.empty())
      throw usage_error(o.natural + ": " + choice.refused + "; name the speed markers with --speed-markers");
    speed_rule = "hands of the natural take, " + hands_rule_name(choice.rule);
    for (index_type m : choice.markers)
      if (spliced.find_marker(natural.marker_name(m))) co.speed_markers.push_back(natural.marker_name(m));
    if (co.speed_markers.empty())
      throw usage_error("the natural take's hands (" + choice.describe(natural) + ") are not in " + o.spliced +
                        "; name the speed markers with --speed-markers");
  }
  const auto r = metrics::compare(spliced, natural, co);
  if (o.json || !o.report.empty()) {
    auto j = to_json(r);
    j["speed_markers_rule"] = speed_rule;
    j["spliced"] = o.spliced;
    j["natural"] = o.natural;
    j["natural_first_frame"] = natural.first_frame();
    j["natural_last_frame"] = natural.frame_number(natural.frames() - 1);
    j["compared"] = compared;
    emit_report(std::move(j), "compare", o.json, o.report);
  }
  if (o.json) return;
  auto row = [](const std::string& what, double spliced_value, double natural_value, const std::string& unit) {
    std::cout << std::left << std::setw(22) << what << std::right << std::setw(12) << spliced_value << std::setw(12)
              << natural_value << "  " << unit << '\n';
  };
  std::cout << std::fixed << std::setprecision(2);
  std::cout << "compared " << compared << '\n'
            << "error after time normalisation: mean " << r.mean_mm << " mm, max " << r.max_mm << " mm\n"
            << "error along the DTW path:       mean " << r.dtw_mean_mm << " mm\n\n"
            << std::left << std::setw(22) << "" << std::right << std::setw(12) << "spliced" << std::setw(12)
            << "natural" << '\n';
  row("duration", r.duration_spliced_s, r.duration_natural_s, "s");
  row("peak speed", r.peak_speed_spliced, r.peak_speed_natural, "mm/s (of the speed markers)");
  std::cout << std::setprecision(3);
  row("SPARC", r.sparc_spliced, r.sparc_natural, "(closer to 0 is smoother)");
  row("LDLJ", r.ldlj_spliced, r.ldlj_natural, "(closer to 0 is smoother)");
  std::cout << std::setprecision(2) << "\nduration error " << r.duration_error_s << " s; peak-speed ratio "
            << r.peak_speed_ratio << "; rigidity drift " << r.rigidity_drift_mm << " mm over "
            << r.rigid_pairs_used.size() << " rigid pairs\nspeed markers (peak speed, SPARC, LDLJ):";
  for (const auto& m : r.speed_markers_used) std::cout << ' ' << m;
  std::cout << " (" << speed_rule << ")\n";
  if (!r.only_in_spliced.empty() || !r.only_in_natural.empty())
    std::cout << "markers only in the spliced take: " << r.only_in_spliced.size() << ", only in the natural take: "
              << r.only_in_natural.size() << '\n';
  if (o.per_marker) {
    std::cout << '\n' << std::left << std::setw(16) << "marker" << std::right << std::setw(10) << "mean mm"
              << std::setw(10) << "max mm" << std::setw(10) << "DTW mm" << '\n';
    for (const auto& m : r.markers)
      std::cout << std::left << std::setw(16) << m.marker << std::right << std::setw(10) << m.mean_mm << std::setw(10)
                << m.max_mm << std::setw(10) << m.dtw_mean_mm << '\n';
  }
}

} // namespace gapless::cli
