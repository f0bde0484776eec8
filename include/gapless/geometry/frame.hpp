// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Whole-clip rigid transforms, the floor and the heading of a recording, and length units.
/// The vertical axis is +z (the C3D convention of Vicon, Qualisys and most labs).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <numbers>
#include <cctype>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/core/units.hpp"
#include "gapless/geometry/rigid.hpp"

namespace gapless::geometry {

/// `c` with every valid position p replaced by T(p); gaps stay gaps. Model outputs (angles,
/// forces, moments, powers: points that are not positions, see `point_role`) are left as they
/// are: they are not points in the lab's frame (a joint angle is relative to its segments; the
/// models express forces and moments in segment frames).
template <std::floating_point Real>
clip<Real> transformed(const clip<Real>& c, const rigid_transform<Real>& t) {
  clip<Real> out = c;
  for (index_type m = 0; m < c.markers(); ++m)
    if (c.is_position(m))
      for (index_type r = 0; r < c.frames(); ++r)
      if (!c.is_gap(r, m)) out.set_position(r, m, t(c.position(r, m)));
  return out;
}

/// `c` read as being in `unit` (a file that said mm but holds metres, say), in millimetres.
template <std::floating_point Real>
clip<Real> to_millimetres(const clip<Real>& c, length_unit unit) {
  clip<Real> out = c;
  out.data() *= static_cast<Real>(millimetres_per(unit));
  return out;
}

/// `c` (millimetres) expressed in `unit`, for a writer or a tool that wants cm or m.
template <std::floating_point Real>
clip<Real> from_millimetres(const clip<Real>& c, length_unit unit) {
  clip<Real> out = c;
  out.data() /= static_cast<Real>(millimetres_per(unit));
  return out;
}

/// Where the floor is.
struct floor_options {
  /// The floor's height (mm); when absent it is estimated from the markers that touch it.
  std::optional<double> height_mm{};
  /// Markers to estimate from, e.g. the heel and toe markers. Empty: the foot markers found
  /// by name (`is_foot_marker`); a clip without any is refused, since the lowest of other
  /// markers (hands, hips) is not where the floor is.
  std::vector<std::string> markers{};
  /// A marker's low point: this percentile of its valid heights (robust to a stray sample).
  double percentile = 1.0;
  /// Height of a marker's centre above the floor when it rests on it (marker radius, sole).
  double clearance_mm = 0.0;
};

/// True when `name` (after any "Subject:" prefix) names a marker on the foot, one that
/// touches the floor when the subject stands or walks: it contains TOE, HEE (heel), ANK
/// (ankle), FOO (foot, as in ART's LFOO), FCC (calcaneus), FM1/FM2/FM5 or MT1/MT2/MT5/MTH (metatarsal heads), in any
/// case. These are the names of Plug-in-Gait, the ISB / CAST sets and Qualisys's and Vicon's
/// gait templates.
inline bool is_foot_marker(std::string_view name) {
  if (const auto colon = name.rfind(':'); colon != std::string_view::npos) name.remove_prefix(colon + 1);
  std::string upper(name);
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  for (const char* part : {"TOE", "HEE", "ANK", "FOO", "FCC", "FM1", "FM2", "FM5", "MT1", "MT2", "MT5", "MTH"})
    if (upper.find(part) != std::string::npos) return true;
  return false;
}

/// The floor height: the given one, or the lowest of the markers' low points (the
/// `percentile` of each marker's valid z values) less `clearance_mm`, over the markers named
/// in the options or else the foot markers (`is_foot_marker`, positions only). Throws when
/// none of them has a valid sample, a named marker is unknown or is not a position, or no
/// marker is named and the clip has no foot marker.
template <std::floating_point Real>
double floor_height(const clip<Real>& c, const floor_options& o = {}) {
  if (o.height_mm) return *o.height_mm;
  gapless::detail::expects(o.percentile >= 0 && o.percentile <= 100, [&] {
    return "floor_height: percentile " + std::to_string(o.percentile) + " is outside [0, 100]";
  });
  std::vector<index_type> markers;
  for (const auto& n : o.markers) {
    markers.push_back(c.marker_index(n));
    gapless::detail::expects(c.is_position(markers.back()), [&] {
      return "floor_height: " + n + " is a model output (" + std::string(to_string(c.role(markers.back()))) +
             "), not a marker; name markers that touch the floor";
    });
  }
  if (o.markers.empty())
    for (index_type m = 0; m < c.markers(); ++m)
      if (c.is_position(m) && is_foot_marker(c.marker_name(m))) markers.push_back(m);
  gapless::detail::expects(!markers.empty(), [] {
    return std::string("floor_height: no foot marker (toe, heel, ankle, metatarsal) to estimate the floor from; "
                       "give the floor's height or the markers that touch the floor");
  });
  std::optional<double> lowest;
  for (const index_type m : markers) {
    std::vector<double> z;
    for (index_type r = 0; r < c.frames(); ++r)
      if (!c.is_gap(r, m)) z.push_back(double(c.data()(r, 3 * m + 2)));
    if (z.empty()) continue;
    const auto k = static_cast<std::size_t>(std::floor(o.percentile / 100.0 * double(z.size() - 1)));
    std::nth_element(z.begin(), z.begin() + std::ptrdiff_t(k), z.end());
    lowest = lowest ? std::min(*lowest, z[k]) : z[k];
  }
  gapless::detail::expects(lowest.has_value(), [] { return std::string("floor_height: no valid sample to estimate the floor from"); });
  return *lowest - o.clearance_mm;
}

/// Which way the subject faces.
struct heading_options {
  /// The facing direction's angle from +y, counter-clockwise seen from above (radians); when
  /// absent it is estimated from the `left` → `right` marker pair (e.g. LSHO, RSHO).
  std::optional<double> angle_rad{};
  std::string left{}, right{};
};

/// The angle (radians, counter-clockwise from +y seen from above) the subject faces: the
/// facing direction is perpendicular to the mean horizontal left → right vector, pointing
/// to its left (facing +y, the right side is +x). Throws when the pair is never valid
/// together or coincides.
template <std::floating_point Real>
double heading_angle(const clip<Real>& c, const heading_options& o) {
  if (o.angle_rad) return *o.angle_rad;
  gapless::detail::expects(!o.left.empty() && !o.right.empty(), [] {
    return std::string("heading_angle: give an angle or a left and a right marker (e.g. LSHO and RSHO)");
  });
  const index_type l = c.marker_index(o.left), r = c.marker_index(o.right);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (index_type row = 0; row < c.frames(); ++row)
    if (!c.is_gap(row, l) && !c.is_gap(row, r)) {
      const Eigen::Vector3d d = (c.position(row, r) - c.position(row, l)).template cast<double>();
      sum += Eigen::Vector2d(d.x(), d.y());
    }
  gapless::detail::expects(sum.norm() > 0, [&] {
    return "heading_angle: " + o.left + " and " + o.right + " are never valid together, or never apart horizontally";
  });
  // Facing +y, left → right is +x (angle 0); in general the facing angle is that of the pair's
  // direction measured from +x.
  return std::atan2(sum.y(), sum.x());
}

/// The rigid transform that puts the floor at z = 0 and turns the subject to face +y (a
/// rotation about the vertical axis through the origin, then the vertical shift).
template <std::floating_point Real>
rigid_transform<Real> floor_and_heading(const clip<Real>& c, const floor_options& floor,
                                        const std::optional<heading_options>& heading) {
  rigid_transform<Real> t;
  if (heading) t.rotation = Eigen::AngleAxis<Real>(static_cast<Real>(-heading_angle(c, *heading)),
                                                   Eigen::Matrix<Real, 3, 1>::UnitZ())
                                .toRotationMatrix();
  t.translation.z() = static_cast<Real>(-floor_height(c, floor));
  return t;
}

} // namespace gapless::geometry
