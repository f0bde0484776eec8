// SPDX-License-Identifier: MIT
#pragma once
// The skeleton `gapless view --skeleton` draws beside the markers: its joints' world positions
// in every frame, solved by inverse kinematics. Only declarations here; view_bones.cpp
// compiles the skeleton room (docs/design/build_time.md).

#include <array>
#include <string>
#include <vector>

#include <gapless/core/clip.hpp>

namespace gapless::cli {

struct bone_tracks {
  std::string skeleton;                 ///< the body's name
  std::string source;                   ///< what it came from, for the log
  std::vector<std::string> joints;      ///< joint names
  std::vector<std::array<int, 2>> bones; ///< (parent, child) joint indices
  std::vector<double> positions;        ///< frame-major x, y, z of every joint, mm; NaN where no marker decides the pose
  double median_rms_mm = 0;             ///< the inverse kinematics' median marker residual
};

/// The joints of the skeleton `option` names, posed in every frame of `take` (read from
/// `file`): a file `gapless skeleton` wrote (its calibrated body), else a template — a
/// built-in name or a template file — calibrated to the take. Errors are usage_error.
bone_tracks track_bones(const std::string& option, const clip<double>& take, const std::string& file);

} // namespace gapless::cli
