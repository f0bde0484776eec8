// SPDX-License-Identifier: MIT
// What the written file says about its samples and its lab frame: residual words after a
// repair (the C3D convention: measured samples keep theirs, computed ones are 0, gaps invalid)
// and the force plates moved with the markers when the lab frame moves.
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "cli.hpp"

namespace gapless::cli {

void mark_computed(c3d::recording& rec, const clip<double>& original) {
  const clip<double>& c = rec.points;
  const index_type frames = c.frames(), markers = c.markers();
  if (rec.residuals.rows() != frames || rec.residuals.cols() != markers)
    rec.residuals = Eigen::MatrixXf::Zero(frames, markers);
  if (rec.camera_masks.rows() != frames || rec.camera_masks.cols() != markers)
    rec.camera_masks = c3d::camera_mask_matrix::Zero(frames, markers);
  const bool comparable = original.frames() == frames;
  for (index_type m = 0; m < markers; ++m) {
    const auto found = comparable ? original.find_marker(c.marker_name(m)) : std::nullopt;
    const index_type before = found.value_or(-1); // the point in `original`, or -1
    for (index_type r = 0; r < frames; ++r) {
      if (c.is_gap(r, m)) {
        rec.residuals(r, m) = -1.0f;
        rec.camera_masks(r, m) = 0;
        continue;
      }
      const bool seen = before >= 0 && !original.is_gap(r, before);
      if (seen && (original.position(r, before).array() == c.position(r, m).array()).all()) continue; // measured
      rec.residuals(r, m) = 0.0f; // computed: filled, filtered or made
      if (!seen) rec.camera_masks(r, m) = 0; // no camera saw this sample
    }
  }
}

void move_force_plates(c3d::recording& rec, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_mm) {
  c3d::parameter* corners = rec.find_parameter("FORCE_PLATFORM", "CORNERS");
  if (!corners || corners->type != c3d::parameter_type::real) return;
  std::vector<float> values = corners->as_floats();
  const double mm = millimetres_per(rec.units); // CORNERS are in the file's length unit
  for (std::size_t k = 0; k + 2 < values.size(); k += 3) {
    const Eigen::Vector3d p = (rotation * (Eigen::Vector3d(values[k], values[k + 1], values[k + 2]) * mm) + translation_mm) / mm;
    for (int a = 0; a < 3; ++a) values[k + static_cast<std::size_t>(a)] = static_cast<float>(p[a]);
  }
  // The same parameter (group id, description, lock) with the moved values.
  corners->data = c3d::parameter::from_floats("FORCE_PLATFORM", "CORNERS", std::move(values), corners->dimensions).data;
}

} // namespace gapless::cli
