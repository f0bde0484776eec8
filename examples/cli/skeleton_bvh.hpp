// SPDX-License-Identifier: MIT
#pragma once
// A calibrated body and its motion as a BVH document (examples/bvh), for `gapless bvh`
// (docs/howto/bvh.md): Y up, the root's OFFSET 0, channels in Biovision's order (root
// Xposition Yposition Zposition Zrotation Xrotation Yrotation, every other joint Zrotation
// Xrotation Yrotation), one End Site per segment without children.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "bvh/bvh.hpp"
#include <gapless/skeleton/ik.hpp>
#include <gapless/skeleton/skeleton.hpp>

namespace gapless::cli {

/// The document and how it maps onto the body.
struct bvh_export {
  bvh::document document;
  /// Lab (the take's axes) → BVH axes: the lab axis nearest the body's up becomes +Y.
  Eigen::Matrix3d lab_to_bvh = Eigen::Matrix3d::Identity();
  std::string vertical = "+z";       ///< that lab axis ("+z", "-y", ...)
  double units_per_mm = 1;           ///< file units per millimetre
  /// For every joint of the document: the body joint it is (an end site: the segment it ends).
  std::vector<index_type> body_joint;
  /// For every joint of the document: the end site's offset in its segment's frame (mm), zero
  /// for a joint.
  std::vector<Eigen::Vector3d> end_offset_mm;
  /// For every frame: the frame whose pose it holds (itself when solved; a frame without a
  /// solved pose holds the nearest solved one before it, else after it).
  std::vector<index_type> pose_row;
  index_type held_frames = 0;        ///< frames that hold another's pose
};

/// The BVH document of `b` moving as `m` (one row per frame of `m`), `frame_time_s` seconds
/// per frame, `units_per_mm` file units per millimetre (1: mm, 0.1: cm, 0.001: m). Throws
/// usage_error when a segment's name cannot be a BVH name or no frame was solved.
bvh_export to_bvh(const skeleton::body<double>& b, const skeleton::motion<double>& m, double frame_time_s, double units_per_mm);

/// Where the body's forward kinematics puts every joint of `e.document` (joint centres, and
/// end sites at their offsets) in pose `p`: BVH axes, file units.
std::vector<Eigen::Vector3d> body_positions_in_bvh(const bvh_export& e, const skeleton::body<double>& b,
                                                   const skeleton::pose<double>& p);

/// R = Rz(a) · Rx(b) · Ry(c) (BVH's Zrotation Xrotation Yrotation): (a, b, c) in degrees, the
/// solution nearest `previous` (each angle within 180° of it, b's two branches compared).
Eigen::Vector3d zxy_degrees(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& previous);

} // namespace gapless::cli
