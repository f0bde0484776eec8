// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Aligning a sign to the one before it: the signer stands a little elsewhere in every take.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <concepts>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/geometry/frame.hpp"
#include "gapless/geometry/rigid.hpp"
#include "gapless/markers/hands.hpp"
#include "gapless/splice/sign.hpp"

namespace gapless::splice {

struct align_options {
  /// Markers that carry the body, not the hands; empty = `markers::trunk_markers`' rule.
  std::vector<std::string> trunk = {};
  /// Also turn the next sign about the vertical axis (through its trunk centroid) so that its
  /// trunk faces as the previous one does.
  bool rotate_about_vertical = false;
  /// Rows at each side of the junction whose trunk positions are averaged.
  index_type frames = 10;
  axis vertical_axis = axis::z; ///< up (C3D labs: +z)
};

namespace detail {

/// Mean position of each trunk marker over rows [begin, end) (NaN rows skipped): 3 × markers.
template <std::floating_point Real>
Eigen::Matrix3Xd mean_positions(const clip<Real>& c, const std::vector<index_type>& markers, index_type begin,
                                index_type end) {
  Eigen::Matrix3Xd out(3, static_cast<index_type>(markers.size()));
  for (std::size_t i = 0; i < markers.size(); ++i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (index_type r = begin; r < end; ++r) {
      const Eigen::Vector3d p = c.position(r, markers[i]).template cast<double>();
      if (p.allFinite()) sum += p, ++count;
    }
    out.col(static_cast<index_type>(i)) = count ? Eigen::Vector3d(sum / count) : Eigen::Vector3d::Constant(std::nan(""));
  }
  return out;
}

/// The least-squares turn about the vertical of the points `from` onto the points `to`
/// (columns paired, every one finite, at least one): the 2-D Kabsch fit of their horizontal
/// positions about their centroids, and those centroids. `angle` is 0 for a single point.
struct vertical_turn_fit {
  double angle = 0; ///< radians, right-handed about `vertical`
  Eigen::Vector3d from_centre = Eigen::Vector3d::Zero(), to_centre = Eigen::Vector3d::Zero();
};
inline vertical_turn_fit vertical_turn(const Eigen::Matrix3Xd& to, const Eigen::Matrix3Xd& from, int vertical) {
  vertical_turn_fit out;
  out.to_centre = to.rowwise().mean();
  out.from_centre = from.rowwise().mean();
  if (to.cols() < 2) return out;
  const int u = (vertical + 1) % 3, w = (vertical + 2) % 3; // horizontal plane, right-handed
  double dot = 0, cross = 0;
  for (Eigen::Index i = 0; i < to.cols(); ++i) {
    const Eigen::Vector3d p = from.col(i) - out.from_centre, q = to.col(i) - out.to_centre;
    dot += p(u) * q(u) + p(w) * q(w);
    cross += p(u) * q(w) - p(w) * q(u);
  }
  out.angle = std::atan2(cross, dot);
  return out;
}

} // namespace detail

/// The rigid transform that carries `next` onto `previous` at their junction: its trunk
/// markers' centroid over the first `frames` rows of the next sign goes to the centroid over
/// the last `frames` rows of the previous sign, turned about the vertical when asked (the
/// angle of the 2-D Kabsch fit of the trunk markers' horizontal positions). Trunk markers
/// are chosen in `previous` and found by name in `next`; a marker invalid on either side is
/// left out. Throws when no trunk marker is valid on both sides.
template <std::floating_point Real>
geometry::rigid_transform<Real> alignment(const sign<Real>& previous, const sign<Real>& next,
                                          const align_options& o = {}) {
  using gapless::detail::expects;
  expects(o.frames >= 1, [&] { return "alignment: frames = " + std::to_string(o.frames) + "; expected at least 1"; });
  const int vertical = static_cast<int>(o.vertical_axis);
  expects(vertical >= 0 && vertical <= 2,
          [&] { return "alignment: vertical_axis " + std::to_string(vertical) + " is not x, y or z"; });
  const auto trunk = markers::trunk_markers(previous.take, o.trunk);
  std::vector<index_type> in_next;
  std::vector<std::string> names;
  for (index_type m : trunk) {
    names.push_back(previous.take.marker_name(m));
    in_next.push_back(next.take.marker_index(names.back()));
  }
  const Eigen::Matrix3Xd a = detail::mean_positions(previous.take, trunk, std::max<index_type>(previous.begin, previous.end - o.frames), previous.end);
  const Eigen::Matrix3Xd b = detail::mean_positions(next.take, in_next, next.begin, std::min(next.end, next.begin + o.frames));
  std::vector<index_type> valid;
  for (index_type i = 0; i < a.cols(); ++i)
    if (a.col(i).allFinite() && b.col(i).allFinite()) valid.push_back(i);
  expects(!valid.empty(), [&] {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    return "alignment: no trunk marker (" + list + ") is valid at the junction of both signs";
  });
  const auto fit = detail::vertical_turn(a(Eigen::all, valid), b(Eigen::all, valid), vertical);
  const Eigen::Vector3d ca = fit.to_centre, cb = fit.from_centre;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  if (o.rotate_about_vertical && valid.size() >= 2) {
    Eigen::Vector3d up = Eigen::Vector3d::Zero();
    up(vertical) = 1;
    rotation = Eigen::AngleAxisd(fit.angle, up).toRotationMatrix();
  }
  geometry::rigid_transform<Real> t;
  t.rotation = rotation.template cast<Real>();
  t.translation = (ca - rotation * cb).template cast<Real>();
  return t;
}

/// `next` carried onto `previous` by `alignment`.
template <std::floating_point Real>
sign<Real> aligned(const sign<Real>& previous, const sign<Real>& next, const align_options& o = {}) {
  return {geometry::transformed(next.take, alignment(previous, next, o)), next.begin, next.end};
}

} // namespace gapless::splice
