// SPDX-License-Identifier: MIT
// Template choice, calibration and inverse kinematics for the tool (skeleton_solve.hpp).
#include "skeleton_solve.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include <gapless/markers/names.hpp>
#include <gapless/skeleton/propose.hpp>

#include "checks.hpp"
#include "cli.hpp"
#include "skeleton_json.hpp"

namespace gapless::cli {

namespace sk = skeleton;

std::vector<std::string> missing_markers(const sk::skeleton_template& t, const clip<double>& take) {
  std::set<std::string> have;
  for (index_type m = 0; m < take.markers(); ++m)
    if (take.is_position(m)) have.insert(markers::marker_label(take.marker_name(m)));
  std::vector<std::string> out;
  for (const auto& s : t.segments)
    for (const auto& m : s.markers)
      if (!have.contains(markers::marker_label(m))) out.push_back(m);
  return out;
}

namespace {

/// The proposal for `take`, its report on stderr.
sk::skeleton_template propose_for(const clip<double>& take, const std::string& file) {
  try {
    auto p = sk::propose_template(take);
    std::cerr << p.report;
    return std::move(p.proposed);
  } catch (const gapless::invalid_argument& e) {
    throw usage_error("cannot propose a skeleton template for \"" + file + "\": " + e.what());
  }
}

bool is_proposed(const sk::skeleton_template& t) { return t.name == proposed_template_name; }

/// The markers of `t` that `take` has but never sees (a gap in every frame).
std::vector<std::string> unseen_markers(const sk::skeleton_template& t, const clip<double>& take) {
  std::set<std::string> seen;
  for (index_type m = 0; m < take.markers(); ++m)
    for (index_type r = 0; r < take.frames() && take.is_position(m); ++r)
      if (!take.is_gap(r, m)) {
        seen.insert(markers::marker_label(take.marker_name(m)));
        break;
      }
  std::vector<std::string> out;
  for (const auto& s : t.segments)
    for (const auto& m : s.markers)
      if (!seen.contains(markers::marker_label(m))) out.push_back(m);
  return out;
}

/// "A, B, C, and 5 more": the first eight of `names`.
std::string first_few(const std::vector<std::string>& names) {
  std::vector<std::string> shown(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(names.size(), 8)));
  return joined(shown) + (names.size() > shown.size() ? ", and " + std::to_string(names.size() - shown.size()) + " more" : std::string());
}

} // namespace

sk::skeleton_template choose_template(const std::string& option, const clip<double>* take, const std::string& file) {
  const auto builtins = sk::templates::names();
  if (option == proposed_template_name) {
    if (take == nullptr) throw usage_error("--template proposed needs IN.c3d, the take to propose a template from");
    return propose_for(*take, file);
  }
  if (!option.empty()) {
    for (const auto& n : builtins)
      if (n == option) return sk::templates::by_name(n);
    std::error_code ec;
    if (std::filesystem::exists(option, ec)) {
      check_files({option}, {});
      return read_template_file(option);
    }
    if (option.ends_with(".json")) throw usage_error("cannot read the template \"" + option + "\": no such file");
    throw usage_error("--template \"" + option + "\" is neither a built-in template (" + joined(builtins) +
                      ") nor a template file; write one to edit with gapless skeleton --template " + builtins.front() +
                      " --write-template FILE.json");
  }
  if (take == nullptr) throw usage_error("give --template NAME|FILE.json (the built-in templates are " + joined(builtins) + "), or IN.c3d to choose one for");
  std::string lacks;
  for (const auto& n : builtins) {
    const auto t = sk::templates::by_name(n);
    const auto missing = missing_markers(t, *take);
    std::size_t total = 0;
    for (const auto& s : t.segments) total += s.markers.size();
    if (missing.empty()) {
      const auto unseen = unseen_markers(t, *take);
      if (unseen.empty()) return t;
      lacks += "; " + n + ": the take has its markers but never sees " + std::to_string(unseen.size()) + " of them (" + first_few(unseen) + ")";
      continue;
    }
    if (missing.size() == total) {
      lacks += "; " + n + ": the take has none of its " + std::to_string(total) + " markers";
      continue;
    }
    lacks += "; " + n + " lacks " + std::to_string(missing.size()) + " of its " + std::to_string(total) + " markers (" + first_few(missing) + ")";
  }
  // No built-in template fits: propose one from the take's rigid clusters rather than fail.
  auto t = propose_for(*take, file);
  const auto clusters = std::count_if(t.segments.begin(), t.segments.end(), [](const auto& s) { return !s.markers.empty(); });
  std::cerr << "note: no built-in template fits \"" << file << "\" (" << lacks.substr(2) << "); proposed a template from "
            << clusters << " rigid clusters of its markers (docs/reference/skeleton_propose.md) — check it, edit it: "
            << "gapless skeleton " << file << " --template proposed --write-template FILE.json, then --template FILE.json\n";
  return t;
}

sk::calibration<double> calibrate_take(const sk::skeleton_template& t, const clip<double>& take, index_type reference_row) {
  sk::calibration_options options;
  options.reference_row = reference_row;
  try {
    return sk::calibrate(t, take, options);
  } catch (const gapless::invalid_argument& e) {
    if (is_proposed(t))
      throw usage_error(std::string("the template proposed from the take's rigid clusters cannot be calibrated to it: ") + e.what() +
                        ". Write the proposal out with --template proposed --write-template FILE.json, edit it (docs/howto/skeleton.md) "
                        "and give --template FILE.json");
    throw usage_error(e.what());
  }
}

sk::motion<double> solve_take(const sk::body<double>& b, const clip<double>& take) {
  try {
    return sk::solve_motion(b, take);
  } catch (const gapless::invalid_argument& e) {
    throw usage_error(e.what());
  }
}

} // namespace gapless::cli
