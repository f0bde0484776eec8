// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A transition made in rotation space (the thesis's "3D approach", ch. 2.4.2 and 3.3.2):
/// inverse kinematics turns the signs' context rows into poses, every joint's rotation is
/// interpolated on SO(3) and the root's position per coordinate, and forward kinematics turns
/// the interpolated poses back into markers. Bone lengths, and the distances between markers on
/// one segment, are constant by construction. docs/reference/splice_rotation.md.

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/geometry/rigid.hpp"
#include "gapless/interp/concepts.hpp"
#include "gapless/interp/cubic_spline.hpp"
#include "gapless/rotation/concepts.hpp"
#include "gapless/rotation/minimum_jerk_interpolant.hpp"
#include "gapless/rotation/slerp_interpolant.hpp"
#include "gapless/rotation/squad_interpolant.hpp"
#include "gapless/skeleton/ik.hpp"
#include "gapless/skeleton/skeleton.hpp"
#include "gapless/splice/sign.hpp"
#include "gapless/splice/transition.hpp"

namespace gapless::splice {

/// Sign rows per side that `in_rotation_space<R>` reads by default (0: every sign row).
/// Measured on the synthetic signer's natural pairs (tests/splice_rotation_test.cpp,
/// docs/reference/splice_rotation.md): piecewise slerp uses only the two rows next to the
/// junction, so more rows only cost inverse kinematics; squad also reads one neighbour on each
/// side (its intermediate quaternions); 2 rows also give the default root interpolant (a
/// not-a-knot cubic spline, 4 knots) its minimum. The splines (C² rotation spline, cumulative
/// B-spline) are global: 0, every sign row, as `interpolated` does in marker space. Minimum
/// jerk's junction piece reads `derivative_knots` rows a side (9 by default): 9, so that the
/// window is the interpolant's own (more rows measured identical; fewer cut the window short,
/// and a `derivative_knots` above 9 needs `context_frames` raised with it).
template <class R>
inline constexpr index_type default_rotation_context = 0;
template <std::floating_point Real>
inline constexpr index_type default_rotation_context<rotation::slerp_interpolant<Real>> = 2;
template <std::floating_point Real>
inline constexpr index_type default_rotation_context<rotation::squad_interpolant<Real>> = 2;
template <std::floating_point Real>
inline constexpr index_type default_rotation_context<rotation::minimum_jerk_interpolant<Real>> =
    rotation::minimum_jerk_options{}.derivative_knots;

namespace detail {

/// "<R::name> in rotation space", as a constant.
template <class R>
constexpr auto rotation_space_name() {
  constexpr std::string_view head = R::name, tail = " in rotation space";
  std::array<char, head.size() + tail.size() + 1> out{};
  for (std::size_t i = 0; i < head.size(); ++i) out[i] = head[i];
  for (std::size_t i = 0; i < tail.size(); ++i) out[head.size() + i] = tail[i];
  return out;
}
template <class R>
inline constexpr auto rotation_space_name_v = rotation_space_name<R>();

} // namespace detail

/// Where `in_rotation_space` starts inverse kinematics.
enum class ik_start {
  /// Cold at a's first context row; a's context rows and b's solved as one warm-started run.
  context_rows,
  /// a's take forward from its first row, b's take backward from its last (both usually at
  /// rest, where a cold start finds the pose the markers cannot decide alone: the turn of a
  /// forearm without markers, a thumb with two markers on a line), so a cold start in the
  /// middle of a sign cannot land on a mirror pose. Solves every row of a before its sign's
  /// end and of b from its sign's start.
  take_ends,
};

/// The inverse-kinematics side of a rotation-space junction, for reports and tests.
struct rotation_junction {
  std::vector<double> knot_times;                  ///< the context rows' times (a: −k … −1; b: frames …)
  std::vector<skeleton::pose<double>> knot_poses;  ///< their poses (rows where some marker is seen)
  std::vector<double> knot_rms_mm;                 ///< their inverse-kinematics marker RMS
  std::vector<skeleton::pose<double>> poses;       ///< the interpolated poses at the times asked for
  std::vector<index_type> columns;                 ///< each body marker's column in a's take (−1: absent)
  bool made = false;                               ///< false: too few context rows (`poses` empty)
};

/// A transition in rotation space. Inverse kinematics (`skeleton::solve_motion` with `ik`, on
/// one thread, started as `start` says) solves a's last `context_frames` sign rows and b's
/// first `context_frames` (0: every sign row). By default (`ik_start::take_ends`) a's take is
/// solved forward from its first row and b's backward from its last, so that where the markers
/// cannot tell two poses apart each side is in the minimum its rest pose leads to; with
/// `ik_start::context_rows` only the context rows are solved, as one run, b's first row
/// warm-started from a's last pose. The solved poses are knots (t, q) per joint, with a's
/// rows at t = −k … −1 and b's at t = frames … frames + k − 1, made sign-continuous; the
/// rotation interpolant `R` (slerp, squad, Euler lerp, cumulative B-spline, C² rotation
/// spline, minimum jerk: any `rotation::rotation_interpolant` of double) interpolates every joint's rotation
/// and `F` each coordinate of the root's position, at t = 0 … frames − 1. Hinge and saddle
/// rotations are projected back on their axes (an SO(3) curve between two rotations of a
/// saddle may leave its two-parameter set); joint limits are not enforced (a spline can
/// overshoot them, as it can overshoot a marker's range in marker space). Forward kinematics
/// of `body` makes every body marker, written to its column of a's take (matched by label as
/// `skeleton::marker_columns` does); columns of markers the body does not carry stay NaN.
///
/// Everything is NaN when a or b has no sign rows, when a side has no row where inverse
/// kinematics sees a marker, or when there are fewer such rows in all than `R::minimum_points`
/// or `F::minimum_points` (2 for the cubic spline, which is a line through 2 knots; 6 for the
/// quintic spline). Throws (through
/// `solve_motion`) when none of the body's markers is in the take. The body is double, so
/// signs of `float` are solved in double and the result rounded to float once.
///
/// Cost: inverse kinematics of the context rows dominates (O(context × markers × freedom²));
/// then O(knots) per joint to build the interpolants and, per frame, one evaluation per joint
/// and one forward kinematics pass, without allocation.
template <rotation::rotation_interpolant R = rotation::slerp_interpolant<double>,
          interp::buildable_interpolant F = interp::cubic_spline<double>>
  requires std::same_as<typename R::value_type, double> && std::same_as<typename F::value_type, double>
struct in_rotation_space {
  static constexpr const char* name = detail::rotation_space_name_v<R>.data();
  skeleton::body<double> body;
  index_type context_frames = default_rotation_context<R>;
  skeleton::ik_options ik{};
  ik_start start = ik_start::take_ends;
  typename R::options rotation_options{};
  typename F::options root_options{};

  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    auto out = detail::unmade(a, frames);
    if (frames <= 0) return out;
    std::vector<double> times(static_cast<std::size_t>(frames));
    for (index_type i = 0; i < frames; ++i) times[static_cast<std::size_t>(i)] = double(i);
    std::vector<geometry::rigid_transform<double>> world;
    std::vector<index_type> columns;
    interpolate(a, b, frames, times, columns, [&](std::size_t i, const skeleton::pose<double>& p) {
      skeleton::segment_frames(body, p, world);
      for (std::size_t m = 0; m < body.markers.size(); ++m) {
        if (columns[m] < 0) continue;
        const auto& mk = body.markers[m];
        const Eigen::Vector3d x = world[static_cast<std::size_t>(mk.segment)](mk.offset);
        for (int axis = 0; axis < 3; ++axis) out(static_cast<index_type>(i), 3 * columns[m] + axis) = Real(x(axis));
      }
    });
    return out;
  }

  /// The knots and the interpolated poses at `times` (any times: −1 and `frames` give the
  /// poses of a's last and b's first sign row when `R` passes through its knots).
  template <std::floating_point Real>
  rotation_junction junction(const sign<Real>& a, const sign<Real>& b, index_type frames, std::span<const double> times) const {
    rotation_junction out;
    out.made = interpolate(a, b, frames, times, out.columns,
                           [&](std::size_t, const skeleton::pose<double>& p) { out.poses.push_back(p); }, &out);
    return out;
  }

private:
  /// Solves the context, builds the interpolants and calls `visit(i, pose)` for each of `times`
  /// (one pose object reused). Returns false (visiting nothing) when too few rows are solved.
  template <std::floating_point Real, class Visit>
  bool interpolate(const sign<Real>& a, const sign<Real>& b, index_type frames, std::span<const double> times,
                   std::vector<index_type>& columns, Visit visit, rotation_junction* report = nullptr) const {
    columns.assign(body.markers.size(), -1);
    if (a.frames() <= 0 || b.frames() <= 0 || times.empty()) return false;
    const index_type ka = context_frames > 0 ? std::min(context_frames, a.frames()) : a.frames();
    const index_type kb = context_frames > 0 ? std::min(context_frames, b.frames()) : b.frames();
    // The poses of the context rows, a's then b's.
    std::vector<const skeleton::pose<double>*> pose_of(static_cast<std::size_t>(ka + kb));
    std::vector<double> rms(static_cast<std::size_t>(ka + kb));
    skeleton::ik_options options = ik;
    options.threads = 1;
    skeleton::motion<double> solved_a, solved_b;
    if (start == ik_start::context_rows) {
      clip<double> context(a.take.marker_names(), ka + kb, a.take.time());
      context.set_roles(a.take.roles());
      context.data().topRows(ka) = a.take.data().middleRows(a.end - ka, ka).template cast<double>();
      context.data().bottomRows(kb) = b.take.data().middleRows(b.begin, kb).template cast<double>();
      solved_a = skeleton::solve_motion(body, context, options);
      for (index_type r = 0; r < ka + kb; ++r) {
        pose_of[static_cast<std::size_t>(r)] = &solved_a.poses[static_cast<std::size_t>(r)];
        rms[static_cast<std::size_t>(r)] = solved_a.rms_mm[static_cast<std::size_t>(r)];
      }
    } else {
      // a forward from its take's first row; b backward from its take's last row.
      clip<double> before(a.take.marker_names(), a.end, a.take.time());
      before.set_roles(a.take.roles());
      before.data() = a.take.data().topRows(a.end).template cast<double>();
      const index_type nb = b.take.frames() - b.begin;
      clip<double> after(b.take.marker_names(), nb, b.take.time());
      after.set_roles(b.take.roles());
      after.data() = b.take.data().bottomRows(nb).colwise().reverse().template cast<double>();
      solved_a = skeleton::solve_motion(body, before, options);
      solved_b = skeleton::solve_motion(body, after, options);
      for (index_type r = 0; r < ka; ++r) {
        const auto row = static_cast<std::size_t>(a.end - ka + r);
        pose_of[static_cast<std::size_t>(r)] = &solved_a.poses[row];
        rms[static_cast<std::size_t>(r)] = solved_a.rms_mm[row];
      }
      for (index_type r = 0; r < kb; ++r) {
        const auto row = static_cast<std::size_t>(nb - 1 - r);
        pose_of[static_cast<std::size_t>(ka + r)] = &solved_b.poses[row];
        rms[static_cast<std::size_t>(ka + r)] = solved_b.rms_mm[row];
      }
    }
    columns = solved_a.columns;

    std::vector<double> t;
    std::vector<std::size_t> rows;
    index_type on_a = 0, on_b = 0;
    for (index_type r = 0; r < ka + kb; ++r) {
      if (!std::isfinite(rms[static_cast<std::size_t>(r)])) continue;
      t.push_back(r < ka ? double(r - ka) : double(frames + r - ka));
      rows.push_back(static_cast<std::size_t>(r));
      ++(r < ka ? on_a : on_b);
    }
    if (report)
      for (std::size_t k = 0; k < rows.size(); ++k) {
        report->knot_times.push_back(t[k]);
        report->knot_poses.push_back(*pose_of[rows[k]]);
        report->knot_rms_mm.push_back(rms[rows[k]]);
      }
    if (on_a == 0 || on_b == 0 || t.size() < std::max<std::size_t>(R::minimum_points, F::minimum_points)) return false;

    // Per joint, the rotation interpolant (none for a fixed joint); the root's position per coordinate.
    std::vector<std::optional<R>> turn(body.joints.size());
    std::vector<Eigen::Quaterniond> q(rows.size());
    for (std::size_t j = 0; j < body.joints.size(); ++j) {
      if (body.joints[j].kind == skeleton::joint_kind::fixed) continue;
      for (std::size_t k = 0; k < rows.size(); ++k) {
        q[k] = pose_of[rows[k]]->rotations[j];
        if (k > 0 && q[k].dot(q[k - 1]) < 0) q[k].coeffs() = -q[k].coeffs();
      }
      turn[j].emplace(t, q, rotation_options);
    }
    std::array<std::vector<double>, 3> root;
    std::vector<double> x(rows.size());
    for (int axis = 0; axis < 3; ++axis) {
      for (std::size_t k = 0; k < rows.size(); ++k) x[k] = pose_of[rows[k]]->root_position(axis);
      root[static_cast<std::size_t>(axis)].resize(times.size());
      // Batch evaluation wants sorted points: evaluate one by one when they are not.
      const F f(t, x, root_options);
      if (std::is_sorted(times.begin(), times.end())) {
        f.evaluate(times, root[static_cast<std::size_t>(axis)], interp::derivative::value);
      } else {
        for (std::size_t i = 0; i < times.size(); ++i) root[static_cast<std::size_t>(axis)][i] = f(times[i]);
      }
    }

    skeleton::pose<double> p = skeleton::reference_pose(body);
    for (std::size_t i = 0; i < times.size(); ++i) {
      p.root_position = Eigen::Vector3d(root[0][i], root[1][i], root[2][i]);
      for (std::size_t j = 0; j < body.joints.size(); ++j) {
        if (!turn[j]) continue;
        const auto& jt = body.joints[j];
        const Eigen::Quaterniond r = (*turn[j])(times[i]).normalized();
        switch (jt.kind) {
        case skeleton::joint_kind::hinge:
          p.rotations[j] = skeleton::detail::about<double>(jt.axes[0], skeleton::detail::twist_angle(r, jt.axes[0]));
          break;
        case skeleton::joint_kind::saddle: {
          const auto angles = skeleton::detail::saddle_angles(r, jt.axes[0], jt.axes[1]);
          p.rotations[j] = skeleton::detail::about<double>(jt.axes[0], angles[0]) *
                           skeleton::detail::about<double>(jt.axes[1], angles[1]);
          break;
        }
        default: p.rotations[j] = r; break;
        }
      }
      visit(i, p);
    }
    return true;
  }
};

} // namespace gapless::splice
