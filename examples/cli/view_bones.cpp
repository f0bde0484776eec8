// SPDX-License-Identifier: MIT
#include "view_bones.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "skeleton_json.hpp"
#include "skeleton_solve.hpp"

namespace gapless::cli {

namespace {

/// The JSON of `path` when it is a file `gapless skeleton` wrote (a calibration), parsed once;
/// nothing for a template file or a built-in name.
std::optional<nlohmann::json> skeleton_file_json(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) return std::nullopt;
  std::ifstream in(path);
  auto j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("format") || !j.contains("skeleton")) return std::nullopt;
  return j;
}

} // namespace

bone_tracks track_bones(const std::string& option, const clip<double>& take, const std::string& file) {
  bone_tracks out;
  skeleton::body<double> body;
  if (const auto j = skeleton_file_json(option)) {
    body = skeleton_file_body(*j, option);
    out.source = option;
  } else {
    const auto t = choose_template(option, &take, file);
    body = calibrate_take(t, take, -1).skeleton;
    out.source = "template " + t.name + " calibrated to " + std::filesystem::path(file).filename().string();
  }
  out.skeleton = body.name;
  const auto motion = solve_take(body, take);
  const auto joints = static_cast<std::size_t>(body.joint_count());
  for (std::size_t j = 0; j < joints; ++j) {
    out.joints.push_back(body.joints[j].name);
    if (body.joints[j].parent >= 0) out.bones.push_back({static_cast<int>(body.joints[j].parent), static_cast<int>(j)});
  }
  out.positions.assign(motion.poses.size() * joints * 3, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> rms;
  for (std::size_t f = 0; f < motion.poses.size(); ++f) {
    if (!std::isfinite(motion.rms_mm[f])) continue; // no marker seen: no pose
    rms.push_back(motion.rms_mm[f]);
    const auto p = skeleton::joint_positions(body, motion.poses[f]);
    for (std::size_t j = 0; j < joints; ++j)
      for (int a = 0; a < 3; ++a) out.positions[(f * joints + j) * 3 + static_cast<std::size_t>(a)] = p(a, static_cast<Eigen::Index>(j));
  }
  if (!rms.empty()) {
    std::nth_element(rms.begin(), rms.begin() + static_cast<std::ptrdiff_t>(rms.size() / 2), rms.end());
    out.median_rms_mm = rms[rms.size() / 2];
  }
  return out;
}

} // namespace gapless::cli
