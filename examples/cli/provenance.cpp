// SPDX-License-Identifier: MIT
// What the written file says about its samples and its lab frame: residual words after a
// repair (the C3D convention: measured samples keep theirs, computed ones are 0, gaps invalid)
// and the force plates moved with the markers when the lab frame moves.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cli.hpp"

namespace gapless::cli {

changed_samples::changed_samples(const clip<double>& as_read)
    : changed_(flags::Zero(as_read.frames(), as_read.markers())), seen_(as_read.frames(), as_read.markers()) {
  for (index_type m = 0; m < as_read.markers(); ++m)
    for (index_type r = 0; r < as_read.frames(); ++r) seen_(r, m) = as_read.is_gap(r, m) ? 0 : 1;
}

void changed_samples::note(const clip<double>& before, const clip<double>& after, index_type first) {
  const index_type frames = before.frames(), markers = before.markers();
  const bool adds = after.markers() > markers;
  const bool same_shape = after.frames() == frames && changed_.rows() == frames && first >= 0 &&
                          first + markers <= changed_.cols() && after.markers() >= markers &&
                          (!adds || first + markers == changed_.cols()) &&
                          std::equal(before.marker_names().begin(), before.marker_names().end(), after.marker_names().begin());
  if (!same_shape)
    throw std::logic_error("changed_samples::note: a stage changed the frames or the order of the markers");
  const auto& a = before.data();
  const auto& b = after.data();
  for (index_type m = 0; m < markers; ++m)
    for (index_type r = 0; r < frames; ++r) {
      if (changed_(r, first + m)) continue;
      for (index_type k = 3 * m; k < 3 * m + 3; ++k)
        if (!(a(r, k) == b(r, k) || (std::isnan(a(r, k)) && std::isnan(b(r, k))))) changed_(r, first + m) = 1;
    }
  if (adds) {
    const index_type now = changed_.cols() + after.markers() - markers;
    changed_.conservativeResize(Eigen::NoChange, now);
    changed_.rightCols(after.markers() - markers).setOnes();
  }
}

void changed_samples::mark(c3d::recording& rec) const {
  const clip<double>& c = rec.points;
  const index_type frames = c.frames(), markers = c.markers();
  if (changed_.rows() != frames || changed_.cols() != markers)
    throw std::logic_error("changed_samples::mark: the recording's points are not the last stage noted");
  if (rec.residuals.rows() != frames || rec.residuals.cols() != markers)
    rec.residuals = Eigen::MatrixXf::Zero(frames, markers);
  if (rec.camera_masks.rows() != frames || rec.camera_masks.cols() != markers)
    rec.camera_masks = c3d::camera_mask_matrix::Zero(frames, markers);
  for (index_type m = 0; m < markers; ++m)
    for (index_type r = 0; r < frames; ++r) {
      if (c.is_gap(r, m)) {
        rec.residuals(r, m) = -1.0f;
        rec.camera_masks(r, m) = 0;
        continue;
      }
      if (!changed_(r, m)) continue; // measured: its word as read
      rec.residuals(r, m) = 0.0f;    // computed: filled, filtered or made
      if (m >= seen_.cols() || !seen_(r, m)) rec.camera_masks(r, m) = 0; // no camera saw this sample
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
