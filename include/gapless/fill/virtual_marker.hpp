// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Virtual markers: a marker the recording lacks (the thesis's LASI, RASI and T10), moving
/// rigidly with named donors, placed by an offset in the donors' frame or by its position at
/// a reference row.
///
/// Sources: the thesis (§3.2.6) added LASI, RASI and T10 by hand as stationary points
/// (C3Deditor, New > 3D Marker); here they move with their donors. Placing a point by its
/// position at one reference row and carrying it with a marker cluster is the anatomical
/// landmark calibration of A. Cappozzo et al., "Position and orientation in space of bones
/// during movement: anatomical frame definition and determination", Clin. Biomech. 10(4)
/// (1995) 171–178; the cluster's pose is the least-squares fit of Söderkvist & Wedin (1993) /
/// Kabsch (1976), see rigid.hpp and geometry/rigid.hpp. The offset frame has the axes of Vicon
/// Shōgun Post's `rigidBody` (origin at the first marker, X toward the second, Y toward the
/// third). The nearest tool in Qualisys Track Manager is its "Virtual" gap fill (a trajectory
/// from the movement of chosen markers plus an optional offset).

#include <Eigen/Core>

#include <concepts>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/core/result.hpp"
#include "gapless/fill/detail/across_markers.hpp"
#include "gapless/geometry/rigid.hpp"

namespace gapless::fill {

/// A marker to add. With one donor it moves with that donor by translation (T10 with CLAV);
/// with three or more it moves with them as one rigid body.
struct virtual_marker {
  std::string name = {};
  std::vector<std::string> donors = {};
  /// Where it sits, given one of the two:
  /// - `offset`: in the donors' frame — for one donor, the offset from it in room axes; for
  ///   three or more, in the frame with origin at donor 0, x toward donor 1, z normal to the
  ///   plane of donors 0, 1, 2 (right-handed: x × (donor 2 − donor 0)), y = z × x.
  std::optional<Eigen::Vector3d> offset{};
  /// - `reference_row` and `reference_position`: the marker's room position (mm) at that row,
  ///   where all donors are valid (a static pose, or a frame placed by hand).
  std::optional<index_type> reference_row{};
  std::optional<Eigen::Vector3d> reference_position{};
};

/// What `add_virtual_marker` reports: the rows it could not place.
struct virtual_marker_report {
  index_type missing_rows = 0; ///< rows where a donor was missing: the new marker is a gap there
};

/// The clip with the virtual marker (`.clip`) and its report (`.report`): the shape every clip
/// stage returns (core/result.hpp).
template <std::floating_point Real>
using virtual_marker_result = gapless::result<Real, virtual_marker_report>;

namespace detail {

/// The donors' frame at row r (local → room) from donors 0, 1, 2; nullopt when they are
/// (nearly) collinear or coincide.
template <class Real>
std::optional<geometry::rigid_transform<Real>> donor_frame(const clip<Real>& c, const std::vector<index_type>& d, index_type r) {
  using vec = Eigen::Matrix<Real, 3, 1>;
  const vec o = c.position(r, d[0]);
  vec x = c.position(r, d[1]) - o;
  vec z = x.cross(vec(c.position(r, d[2]) - o));
  if (!(x.norm() > Real(1e-6)) || !(z.norm() > Real(1e-6) * x.norm())) return std::nullopt;
  x.normalize();
  z.normalize();
  geometry::rigid_transform<Real> t;
  t.rotation.col(0) = x;
  t.rotation.col(1) = z.cross(x);
  t.rotation.col(2) = z;
  t.translation = o;
  return t;
}

} // namespace detail

/// Adds `marker` to `c` (as its last marker) and returns the clip with it. At every row where
/// all donors are valid its position follows them (see `virtual_marker`); elsewhere it is a
/// gap, counted in `report.missing_rows`. With three or more donors and a reference row, the
/// donors' pose at each row is the least-squares rigid fit (Kabsch) of all of them to their
/// reference positions; with an offset, the frame of the first three.
///
/// Throws `gapless::invalid_argument` when the name is already a marker, a donor is unknown,
/// there are two donors or none, neither or both of offset and reference are given, the
/// reference row is outside the clip or a donor is missing there, or the first three donors
/// are collinear at the reference row. (With an offset, rows where they are collinear are
/// gaps.)
template <std::floating_point Real>
virtual_marker_result<Real> add_virtual_marker(const clip<Real>& c, const virtual_marker& marker) {
  using vec = Eigen::Matrix<Real, 3, 1>;
  const std::string what = "virtual marker \"" + marker.name + "\"";
  gapless::detail::expects(!marker.name.empty() && !c.find_marker(marker.name), [&] {
    return what + ": the name is empty or already a marker of the clip";
  });
  const auto donors = detail::marker_indices(c, marker.donors, what.c_str());
  gapless::detail::expects(donors.size() == 1 || donors.size() >= 3, [&] {
    return what + ": " + std::to_string(donors.size()) + " donors; expected 1 (moves with it) or at least 3 (a rigid body)";
  });
  const bool by_offset = marker.offset.has_value(), by_reference = marker.reference_row && marker.reference_position;
  gapless::detail::expects(by_offset != by_reference, [&] {
    return what + ": give either an offset or a reference row and position, not both or neither";
  });
  std::optional<index_type> ref = marker.reference_row;
  if (by_reference) {
    gapless::detail::expects(*ref >= 0 && *ref < c.frames(), [&] {
      return what + ": reference row " + std::to_string(*ref) + " is outside the clip's " + std::to_string(c.frames()) + " rows";
    });
    for (std::size_t i = 0; i < donors.size(); ++i)
      gapless::detail::expects(!c.is_gap(*ref, donors[i]), [&] {
        return what + ": donor " + marker.donors[i] + " is missing at the reference row " + std::to_string(*ref);
      });
  }
  // The marker in the donors' terms: an offset from donor 0 (one donor), local coordinates in
  // the three-donor frame (offset), or the reference pose of all donors and the position.
  Eigen::Matrix<Real, 3, Eigen::Dynamic> reference_cloud;
  vec local = by_offset ? vec(marker.offset->template cast<Real>()) : vec(marker.reference_position->template cast<Real>());
  if (by_reference) {
    if (donors.size() == 1) {
      local -= c.position(*ref, donors[0]);
    } else {
      reference_cloud.resize(3, static_cast<index_type>(donors.size()));
      for (std::size_t i = 0; i < donors.size(); ++i) reference_cloud.col(index_type(i)) = c.position(*ref, donors[i]);
    }
  }
  if (by_reference && donors.size() >= 3)
    gapless::detail::expects(detail::donor_frame(c, donors, *ref).has_value(), [&] {
      return what + ": donors " + marker.donors[0] + ", " + marker.donors[1] + " and " + marker.donors[2] +
             " are collinear at the reference row " + std::to_string(*ref);
    });
  std::vector<std::string> names = c.marker_names();
  names.push_back(marker.name);
  typename clip<Real>::matrix data(c.frames(), c.data().cols() + 3);
  data.leftCols(c.data().cols()) = c.data();
  virtual_marker_result<Real> result{clip<Real>(std::move(names), std::move(data), c.time()), {}};
  {
    std::vector<point_role> roles = c.roles();
    roles.push_back(point_role::virtual_marker);
    result.clip.set_roles(std::move(roles));
  }
  const index_type m = c.markers();
  for (index_type r = 0; r < c.frames(); ++r) {
    bool valid = true;
    for (const index_type d : donors) valid = valid && !c.is_gap(r, d);
    std::optional<vec> p;
    if (valid && donors.size() == 1) {
      p = c.position(r, donors[0]) + local;
    } else if (valid && by_reference) {
      Eigen::Matrix<Real, 3, Eigen::Dynamic> now(3, static_cast<index_type>(donors.size()));
      for (std::size_t i = 0; i < donors.size(); ++i) now.col(index_type(i)) = c.position(r, donors[i]);
      p = geometry::fit_rigid<Real>(reference_cloud, now)(local);
    } else if (valid) {
      if (const auto frame = detail::donor_frame(c, donors, r)) p = (*frame)(local);
    }
    if (p) {
      result.clip.set_position(r, m, *p);
    } else {
      result.clip.set_gap(r, m);
      ++result.report.missing_rows;
    }
  }
  return result;
}

} // namespace gapless::fill
