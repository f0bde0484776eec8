// SPDX-License-Identifier: MIT
// Template choice, calibration and inverse kinematics for the tool (skeleton_solve.hpp).
#include "skeleton_solve.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gapless/markers/names.hpp>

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

sk::skeleton_template choose_template(const std::string& option, const clip<double>* take, const std::string& file) {
  const auto builtins = sk::templates::names();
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
    if (missing.empty()) return t;
    std::size_t total = 0;
    for (const auto& s : t.segments) total += s.markers.size();
    std::vector<std::string> shown(missing.begin(), missing.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(missing.size(), 8)));
    if (missing.size() == total) {
      lacks += "; " + n + ": the take has none of its " + std::to_string(total) + " markers";
      continue;
    }
    lacks += "; " + n + " lacks " + std::to_string(missing.size()) + " of its " + std::to_string(total) + " markers (" + joined(shown) +
             (missing.size() > shown.size() ? ", and " + std::to_string(missing.size() - shown.size()) + " more" : std::string()) + ")";
  }
  throw usage_error("\"" + file + "\" has the markers of no built-in skeleton template" + lacks +
                    ". Give --template FILE.json for this marker set: gapless skeleton --template NAME --write-template FILE.json "
                    "writes a built-in one to start from (docs/howto/skeleton.md)");
}

sk::calibration<double> calibrate_take(const sk::skeleton_template& t, const clip<double>& take, index_type reference_row) {
  sk::calibration_options options;
  options.reference_row = reference_row;
  try {
    return sk::calibrate(t, take, options);
  } catch (const gapless::invalid_argument& e) {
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
