// SPDX-License-Identifier: MIT
// A calibrated body and its motion as a BVH document (skeleton_bvh.hpp).
#include "skeleton_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "cli.hpp"

namespace gapless::cli {

namespace {

namespace sk = skeleton;

/// Body axes (x right, y forward, z up) → BVH rest axes: up is +Y and the subject faces +Z,
/// so the right is −X (the usual BVH rest pose: a character facing +Z, its left side on +X).
Eigen::Matrix3d body_to_bvh() {
  Eigen::Matrix3d b;
  b << -1, 0, 0, //
      0, 0, 1,   //
      0, 1, 0;
  return b;
}

/// The proper rotation (a signed permutation, rows as written) that takes lab axis `axis`
/// with `sign` to +Y.
Eigen::Matrix3d lab_up_to_y(int axis, double sign) {
  Eigen::Matrix3d w;
  if (axis == 2 && sign > 0) w << 1, 0, 0, 0, 0, 1, 0, -1, 0;       // (x, y, z) → (x, z, −y)
  else if (axis == 2) w << 1, 0, 0, 0, 0, -1, 0, 1, 0;              // (x, y, z) → (x, −z, y)
  else if (axis == 1 && sign > 0) w.setIdentity();                  // already Y up
  else if (axis == 1) w << 1, 0, 0, 0, -1, 0, 0, 0, -1;             // half a turn about x
  else if (sign > 0) w << 0, -1, 0, 1, 0, 0, 0, 0, 1;               // +x → +Y: a quarter turn about z
  else w << 0, 1, 0, -1, 0, 0, 0, 0, 1;                             // −x → +Y: a quarter turn back
  return w;
}

bool bvh_name(const std::string& name) {
  if (name.empty()) return false;
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (c <= ' ' || c == '{' || c == '}' || c == 127) return false;
  }
  return true;
}

double nearest_turn(double angle, double previous) { return angle + 360 * std::round((previous - angle) / 360); }

bool finite_pose(const sk::pose<double>& p) {
  if (!p.root_position.allFinite()) return false;
  for (const auto& q : p.rotations)
    if (!q.coeffs().allFinite()) return false;
  return true;
}

} // namespace

Eigen::Vector3d zxy_degrees(const Eigen::Matrix3d& r, const Eigen::Vector3d& previous) {
  constexpr double degree = 180 / std::numbers::pi;
  // R = Rz(a)·Rx(b)·Ry(c): R(2,1) = sin b, R(2,0) = −cos b sin c, R(2,2) = cos b cos c,
  // R(0,1) = −sin a cos b, R(1,1) = cos a cos b.
  const double sb = std::clamp(r(2, 1), -1.0, 1.0);
  const double b = std::asin(sb) * degree;
  double a = 0, c = 0;
  if (std::sqrt(r(2, 0) * r(2, 0) + r(2, 2) * r(2, 2)) < 1e-9) { // b = ±90°: only a ± c is decided; keep c
    c = previous.z();
    const double sum = std::atan2(r(1, 0), r(0, 0)) * degree; // a + c (b = +90°) or a − c (b = −90°)
    a = sb > 0 ? sum - c : sum + c;
  } else {
    a = std::atan2(-r(0, 1), r(1, 1)) * degree;
    c = std::atan2(-r(2, 0), r(2, 2)) * degree;
  }
  // The two branches: (a, b, c) and (a + 180, 180 − b, c + 180); each angle to within 180° of
  // the previous frame's.
  Eigen::Vector3d one(nearest_turn(a, previous.x()), nearest_turn(b, previous.y()), nearest_turn(c, previous.z()));
  Eigen::Vector3d two(nearest_turn(a + 180, previous.x()), nearest_turn(180 - b, previous.y()), nearest_turn(c + 180, previous.z()));
  return (two - previous).cwiseAbs().sum() < (one - previous).cwiseAbs().sum() ? two : one;
}

bvh_export to_bvh(const sk::body<double>& b, const sk::motion<double>& m, double frame_time_s, double units_per_mm) {
  bvh_export out;
  out.units_per_mm = units_per_mm;
  const Eigen::Matrix3d B = body_to_bvh();
  for (const auto& j : b.joints)
    if (!bvh_name(j.name))
      throw usage_error("segment \"" + j.name + "\" cannot be a BVH joint name (no spaces, braces or control characters); rename it in the template");

  // Frames without a solved pose take the nearest solved one before, else after.
  const auto frames = static_cast<index_type>(m.poses.size());
  std::vector<index_type> source(static_cast<std::size_t>(frames), -1);
  index_type last = -1;
  for (index_type r = 0; r < frames; ++r) {
    const bool solved = std::isfinite(m.rms_mm[static_cast<std::size_t>(r)]) && finite_pose(m.poses[static_cast<std::size_t>(r)]);
    if (solved) last = r;
    source[static_cast<std::size_t>(r)] = last;
  }
  if (last < 0) throw usage_error("no frame of the take sees a marker of the skeleton; there is no motion to write");
  index_type next = -1;
  for (index_type r = frames; r-- > 0;) {
    if (source[static_cast<std::size_t>(r)] == r) next = r;
    if (source[static_cast<std::size_t>(r)] < 0) source[static_cast<std::size_t>(r)] = next;
    if (source[static_cast<std::size_t>(r)] != r) ++out.held_frames;
  }
  out.pose_row = source;

  // The lab's vertical: the lab axis nearest the body's up (its root's z), summed over frames.
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  for (index_type r = 0; r < frames; ++r)
    if (source[static_cast<std::size_t>(r)] == r) up += m.poses[static_cast<std::size_t>(r)].rotations[0] * Eigen::Vector3d::UnitZ();
  Eigen::Index axis = 0;
  up.cwiseAbs().maxCoeff(&axis);
  const double sign = up(axis) >= 0 ? 1 : -1;
  out.lab_to_bvh = lab_up_to_y(static_cast<int>(axis), sign);
  out.vertical = std::string(sign > 0 ? "+" : "-") + "xyz"[axis];
  const Eigen::Matrix3d& W = out.lab_to_bvh;

  // The hierarchy, depth first (children in the body's order), an End Site after each leaf at
  // the mean of its markers (none when they sit at the joint).
  std::vector<std::vector<index_type>> children(b.joints.size());
  for (std::size_t j = 1; j < b.joints.size(); ++j) children[static_cast<std::size_t>(b.joints[j].parent)].push_back(static_cast<index_type>(j));
  std::vector<int> bvh_index(b.joints.size(), -1);
  std::vector<std::pair<index_type, int>> stack{{0, -1}};
  auto& doc = out.document;
  while (!stack.empty()) {
    const auto [j, parent] = stack.back();
    stack.pop_back();
    const auto& jt = b.joints[static_cast<std::size_t>(j)];
    bvh::joint bj;
    bj.name = jt.name;
    bj.parent = parent;
    bj.offset = j == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(B * jt.offset * units_per_mm);
    if (j == 0) bj.channels.assign(bvh::root_channels.begin(), bvh::root_channels.end());
    else bj.channels.assign(bvh::joint_channels.begin(), bvh::joint_channels.end());
    const int here = static_cast<int>(doc.joints.size());
    bvh_index[static_cast<std::size_t>(j)] = here;
    doc.joints.push_back(bj);
    out.body_joint.push_back(j);
    out.end_offset_mm.push_back(Eigen::Vector3d::Zero());
    const auto& kids = children[static_cast<std::size_t>(j)];
    if (kids.empty()) {
      Eigen::Vector3d tip = Eigen::Vector3d::Zero();
      int n = 0;
      for (const auto& mk : b.markers)
        if (mk.segment == j) tip += mk.offset, ++n;
      if (n > 0) tip /= double(n);
      if (n > 0 && tip.norm() >= 1) {
        bvh::joint end;
        end.name = jt.name + "_end";
        end.parent = here;
        end.offset = B * tip * units_per_mm;
        end.end_site = true;
        doc.joints.push_back(end);
        out.body_joint.push_back(j);
        out.end_offset_mm.push_back(tip);
      }
    }
    for (auto k = kids.size(); k-- > 0;) stack.emplace_back(kids[k], here);
  }

  // The motion: the root's position and rotation in BVH axes, every other joint's rotation
  // relative to its parent, as B·R·Bᵀ (the rest frames are the body axes turned by B).
  doc.frame_time_s = frame_time_s;
  doc.motion.resize(frames, bvh::channel_count(doc));
  std::vector<Eigen::Vector3d> previous(b.joints.size(), Eigen::Vector3d::Zero());
  for (index_type r = 0; r < frames; ++r) {
    const auto& p = m.poses[static_cast<std::size_t>(source[static_cast<std::size_t>(r)])];
    Eigen::Index col = 0;
    for (std::size_t k = 0; k < doc.joints.size(); ++k) {
      if (doc.joints[k].end_site) continue;
      const auto j = static_cast<std::size_t>(out.body_joint[k]);
      const Eigen::Matrix3d R = p.rotations[j].normalized().toRotationMatrix();
      if (j == 0) {
        doc.motion.row(r).segment<3>(col) = (W * p.root_position * units_per_mm).transpose();
        col += 3;
      }
      const Eigen::Matrix3d local = j == 0 ? Eigen::Matrix3d(W * R * B.transpose()) : Eigen::Matrix3d(B * R * B.transpose());
      previous[j] = zxy_degrees(local, previous[j]);
      doc.motion.row(r).segment<3>(col) = previous[j].transpose();
      col += 3;
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> body_positions_in_bvh(const bvh_export& e, const sk::body<double>& b, const sk::pose<double>& p) {
  std::vector<geometry::rigid_transform<double>> frames;
  sk::segment_frames(b, p, frames);
  std::vector<Eigen::Vector3d> out;
  for (std::size_t k = 0; k < e.document.joints.size(); ++k) {
    const auto& f = frames[static_cast<std::size_t>(e.body_joint[k])];
    const Eigen::Vector3d world = e.document.joints[k].end_site ? Eigen::Vector3d(f(e.end_offset_mm[k])) : f.translation;
    out.push_back(e.lab_to_bvh * world * e.units_per_mm);
  }
  return out;
}

} // namespace gapless::cli
