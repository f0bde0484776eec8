// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Kinematic fill: a missing marker is put where a calibrated skeleton, posed by inverse
/// kinematics on the markers that are seen, carries it. Bone lengths and marker offsets are
/// the body's, so a gap of every marker of a segment is rebuilt from the segments around it
/// (the forearm from the upper arm and the hand), which no method that relates markers to
/// markers can do once the segment's own markers are all gone.
///
/// Sources: the pose of every row is the global optimisation of T.-W. Lu & J. J. O'Connor,
/// "Bone position estimation from skin marker co-ordinates using global optimisation with
/// joint constraints", J. Biomech. 32(2) (1999) 129–134 — all joints at once, weighted least
/// squares of the marker residuals (skeleton/ik.hpp, which cites it); the body is
/// `skeleton::calibrate`'s (calibrate.hpp). Filling gaps through a fitted skeleton is what
/// Vicon's and Qualisys's skeleton-based gap fills do; the decision of when not to fill is
/// gapless's own (below).
///
/// Inside `automatic`. The automatic fill gives its candidates a local clip: the rows around
/// the gap and the marker's nearest `neighbours`. A skeleton needs the markers of the whole
/// segment chain, which are rarely all among the nearest, so `kinematic` declares
/// `reads_every_marker`: `automatic` then gives it the same rows with every marker of the take
/// (the marker first), with exactly the cuts the other candidates see — the trial gap of the
/// marker and, over every trial, each marker that is missing during the real gap. A marker cut
/// for a trial is NaN in the clip the inverse kinematics reads, so it is not seen, and the
/// trial is as fair as the others' (docs/reference/fill_kinematic.md).

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/core/gaps.hpp"
#include "gapless/fill/common.hpp"
#include "gapless/fill/predicted.hpp"
#include "gapless/geometry/rigid.hpp"
#include "gapless/skeleton/ik.hpp"
#include "gapless/skeleton/skeleton.hpp"

namespace gapless::fill {

/// Kinematic fill from the calibrated skeleton `body` (`skeleton::calibrate(template, take)
/// .skeleton`), a `predicting_method` (predicted.hpp): `fill_gaps(raw, kinematic{body})`
/// alone, or a candidate of the automatic fill, `automatic{}.with(kinematic{body})`.
///
/// For a gap of marker m it solves inverse kinematics (`skeleton::ik_solver`, options `ik`) on
/// the gap's rows and its boundary rows from the skeleton's markers seen in each row — m
/// itself is left out of every row, the boundary rows included, so that the model's offset
/// from the marker there is what the driver blends out — warm-started row to row (a row
/// whose warm start ends more than three robust scales off is solved again from a cold start
/// and the better kept, as `solve_motion` does), and puts m where forward kinematics carries
/// it.
///
/// It declines (NaN, `method_declined`, the note saying why) when m is not a marker of the
/// skeleton, when no marker of the skeleton is seen in a row, and when the seen markers do
/// not decide m's place: a freedom of m's segment chain that no seen marker decides (a finger
/// whose only marker is m, the twist of a segment seen through one marker) would leave m
/// where the warm start put it, an invented pose. The test is the pose's sensitivity: with
/// independent noise of 1 mm on every seen marker, the least-squares pose (damped by
/// `ik.damping` as the solver is) would move m by `noise_gain` mm RMS,
/// √trace(J_m (JᵀWJ + damping·I)⁻¹ J_mᵀ); above `max_noise_gain` the gap is declined. It is
/// computed at the first row and again whenever the set of seen markers changes, and every
/// 10 rows.
///
/// Cost per gap: building the solver (a copy of the body, its work space) and, per row, one
/// `ik_solver::solve` (a few Levenberg–Marquardt iterations of O(markers × chain freedoms +
/// freedoms³)); the per-row work allocates nothing. The body is shared (a pointer to const),
/// so copies of the method are cheap.
template <std::floating_point Real>
struct kinematic {
  /// The calibrated skeleton (never null after construction from a body).
  std::shared_ptr<const skeleton::body<Real>> body{};
  skeleton::ik_options ik{};
  /// The most m's place may move per mm of noise on the seen markers (see above).
  double max_noise_gain = 30;
  static constexpr const char* name = "kinematic";
  /// `automatic` gives this candidate every marker of the take (see the file's comment).
  static constexpr bool reads_every_marker = true;

  kinematic() = default;
  explicit kinematic(skeleton::body<Real> b, skeleton::ik_options options = {}, double noise_gain = 30)
      : body(std::make_shared<const skeleton::body<Real>>(std::move(b))), ik(options), max_noise_gain(noise_gain) {}
};

namespace detail {

/// The kinematic rebuild of a gap of `raw` (see `kinematic`), as the callable of a predictor.
/// It reads `raw` as it is at each call (`automatic` cuts trial gaps after building it).
template <std::floating_point Real>
class kinematic_predictor {
public:
  using points = Eigen::Matrix<Real, 3, Eigen::Dynamic>;
  using matrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;

  kinematic_predictor(const clip<Real>& raw, const kinematic<Real>& method)
      : raw_(&raw), body_(method.body), ik_(method.ik), scale_mm_(Real(method.ik.scale_mm)), max_gain_(method.max_noise_gain) {
    const auto& b = *body_;
    columns_ = skeleton::marker_columns(b, raw);
    column_.resize(b.joints.size());
    int c = 0;
    for (std::size_t j = 0; j < b.joints.size(); ++j) {
      column_[j] = c;
      c += skeleton::degrees_of_freedom(b.joints[j].kind);
    }
    freedom_ = c;
    chain_.resize(b.markers.size());
    for (std::size_t i = 0; i < b.markers.size(); ++i) {
      for (index_type j = b.markers[i].segment; j >= 0; j = b.joints[static_cast<std::size_t>(j)].parent)
        for (int k = 0; k < skeleton::degrees_of_freedom(b.joints[static_cast<std::size_t>(j)].kind); ++k)
          chain_[i].push_back(column_[static_cast<std::size_t>(j)] + k);
      std::sort(chain_[i].begin(), chain_[i].end());
    }
    const auto n = static_cast<Eigen::Index>(b.markers.size());
    targets_.setZero(3, n);
    residual_.resize(b.markers.size());
    other_.resize(b.markers.size());
    seen_.assign(b.markers.size(), 0);
    checked_seen_.assign(b.markers.size(), 0);
    jacobian_.setZero(3, freedom_);
    own_jacobian_.setZero(3, freedom_);
    normal_.setZero(freedom_, freedom_);
    solved_.setZero(freedom_, 3);
    rhs_.setZero(freedom_, 3);
    frames_.resize(b.joints.size());
    ldlt_.compute(matrix::Identity(freedom_, freedom_)); // sets its status, which a copy reads
  }

  std::optional<prediction<Real>> operator()(index_type m, const gap&, const gap_rows& rows) {
    const auto& b = *body_;
    const auto on_body = std::find(columns_.begin(), columns_.end(), m);
    if (on_body == columns_.end())
      return declined("kinematic: " + raw_->marker_name(m) + " is not a marker of skeleton '" + b.name + "'");
    const auto own = static_cast<std::size_t>(on_body - columns_.begin());
    if (!solver_) solver_.emplace(b, ik_), cold_solver_.emplace(b, least_squares(ik_)); // see the members
    prediction<Real> out;
    out.positions.reserve(static_cast<std::size_t>(rows.size()));
    skeleton::pose<Real> current, cold;
    Real worst_rms = 0;
    double worst_gain = 0;
    index_type fewest_seen = static_cast<index_type>(b.markers.size()), last_check = -1;
    for (index_type r = rows.lo; r <= rows.hi; ++r) {
      const index_type seen = load_targets(r, own);
      bool same_seen = true;
      for (std::size_t i = 0; i < b.markers.size(); ++i) same_seen = same_seen && seen_[i] == checked_seen_[i];
      if (seen == 0)
        return declined("kinematic: no marker of skeleton '" + b.name + "' is seen at frame " +
                        std::to_string(raw_->frame_number(r)));
      fewest_seen = std::min(fewest_seen, seen);
      if (r == rows.lo) first_pose(r, own, current);
      Real rms = solver_->solve(targets_, current, residual_);
      if (r > rows.lo && std::isfinite(rms) && rms > 3 * scale_mm_) {
        cold_start(cold);
        const Real cold_rms = solver_->solve(targets_, cold, other_);
        if (cold_rms < rms) {
          std::swap(current, cold);
          rms = cold_rms;
        }
      }
      if (!std::isfinite(rms))
        return declined("kinematic: inverse kinematics found no pose at frame " + std::to_string(raw_->frame_number(r)));
      worst_rms = std::max(worst_rms, rms);
      skeleton::segment_frames(b, current, frames_);
      if (last_check < 0 || !same_seen || r - last_check >= 10) {
        const double gain = noise_gain(current, own);
        worst_gain = std::max(worst_gain, gain);
        if (!(gain <= max_gain_)) {
          char buffer[64];
          std::snprintf(buffer, sizeof buffer, "%.3g", gain);
          return declined("kinematic: the markers seen at frame " + std::to_string(raw_->frame_number(r)) +
                          " do not decide where " + raw_->marker_name(m) + " is on skeleton '" + b.name +
                          "' (noise gain " + buffer + ", limit " + std::to_string(static_cast<int>(max_gain_)) + ")");
        }
        checked_seen_ = seen_;
        last_check = r;
      }
      const auto& mk = b.markers[own];
      out.positions.push_back(frames_[static_cast<std::size_t>(mk.segment)](mk.offset));
    }
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "kinematic: skeleton '%s', at least %ld markers seen, IK RMS up to %.2f mm, noise gain %.2f",
                  b.name.c_str(), static_cast<long>(fewest_seen), static_cast<double>(worst_rms), worst_gain);
    out.note = buffer;
    return out;
  }

private:
  using vec = skeleton::vec3<Real>;

  /// a × b, written out: Eigen's vectorised cross product of 3-vectors of float reads 16 bytes
  /// of a 12-byte temporary, which GCC 12's -Warray-bounds rejects.
  static vec cross(const vec& a, const vec& b) {
    return vec(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(), a.x() * b.y() - a.y() * b.x());
  }

  /// Column c of `out` = v, element by element (for the same reason).
  static void put(matrix& out, int c, const vec& v) {
    for (int a = 0; a < 3; ++a) out(a, c) = v(a);
  }

  /// The solver's options with the squared loss and more iterations: a cold start is far from
  /// the pose, where a robust loss counts every marker almost nothing and stalls.
  static skeleton::ik_options least_squares(skeleton::ik_options o) {
    o.robust = skeleton::loss::squared;
    o.max_iterations = std::max(o.max_iterations, 200);
    return o;
  }

  /// Loads row r's targets (marker `own` left out; none with `own` = the marker count) into
  /// `targets_` and `seen_`; returns how many markers are seen.
  index_type load_targets(index_type r, std::size_t own) {
    const auto& b = *body_;
    index_type seen = 0;
    for (std::size_t i = 0; i < b.markers.size(); ++i) {
      const index_type col = columns_[i];
      const bool visible = col >= 0 && i != own && b.markers[i].weight > 0 && !raw_->is_gap(r, col);
      targets_.col(static_cast<Eigen::Index>(i)) =
          visible ? vec(raw_->position(r, col)) : vec::Constant(std::numeric_limits<Real>::quiet_NaN());
      seen_[i] = visible ? 1 : 0;
      seen += visible ? 1 : 0;
    }
    return seen;
  }

  /// The pose to start row `first` from. A cold start can end in a wrong local minimum (an
  /// arm turned half round about its elbow marker, where no segment of the chain carries
  /// three markers), so it is tried from `first` itself and from rows up to 240 before it,
  /// each carried to `first` warm (every third row, with marker `own` where it is seen), and
  /// the start that fits row `first` best is kept. Leaves row `first`'s targets loaded.
  void first_pose(index_type first, std::size_t own, skeleton::pose<Real>& p) {
    Real best = std::numeric_limits<Real>::infinity();
    for (const index_type back : {index_type(0), index_type(60), index_type(120), index_type(240)}) {
      const index_type start = first - back;
      if (start < 0) break;
      bool started = false;
      for (index_type r = start; r < first; r += 3) {
        if (load_targets(r, body_->markers.size()) == 0) continue;
        if (!started) cold_start(trial_), started = true;
        solver_->solve(targets_, trial_, other_);
      }
      load_targets(first, own);
      if (!started) cold_start(trial_);
      const Real rms = solver_->solve(targets_, trial_, other_);
      if (std::isfinite(rms) && rms < best) best = rms, p = trial_;
    }
    if (!std::isfinite(best)) cold_start(p);
  }

  /// `p` = a pose of the targets from no previous row: the solver's initial pose (rigid fits
  /// of the segments with three seen markers), refined by least squares.
  void cold_start(skeleton::pose<Real>& p) {
    p = cold_solver_->initial_pose(targets_);
    cold_solver_->solve(targets_, p, other_);
  }

  static std::optional<prediction<Real>> declined(std::string why) {
    prediction<Real> p;
    p.note = std::move(why);
    return p;
  }

  /// The 3 × freedom Jacobian of body marker i's model position at the pose whose segment
  /// frames are `frames_` (increments as ik_solver's: local rotations, the root's position).
  void marker_jacobian(const skeleton::pose<Real>& p, std::size_t i, matrix& out) const {
    const auto& b = *body_;
    const auto& mk = b.markers[i];
    const vec x = frames_[static_cast<std::size_t>(mk.segment)](mk.offset);
    for (const int c : chain_[i]) out.col(c).setZero();
    for (index_type j = mk.segment; j >= 0; j = b.joints[static_cast<std::size_t>(j)].parent) {
      const auto ju = static_cast<std::size_t>(j);
      const auto& jt = b.joints[ju];
      const int c = column_[ju];
      const auto& here = frames_[ju];
      const vec lever = x - here.translation;
      const skeleton::mat3<Real> parent =
          jt.parent < 0 ? skeleton::mat3<Real>::Identity() : frames_[static_cast<std::size_t>(jt.parent)].rotation;
      switch (jt.kind) {
      case skeleton::joint_kind::free:
        for (int a = 0; a < 3; ++a) put(out, c + a, vec::Unit(a));
        for (int k = 0; k < 3; ++k) put(out, c + 3 + k, cross(here.rotation.col(k), lever));
        break;
      case skeleton::joint_kind::ball:
        for (int k = 0; k < 3; ++k) put(out, c + k, cross(here.rotation.col(k), lever));
        break;
      case skeleton::joint_kind::hinge: put(out, c, cross(parent * jt.axes[0], lever)); break;
      case skeleton::joint_kind::saddle: {
        const auto a = skeleton::detail::saddle_angles(p.rotations[ju], jt.axes[0], jt.axes[1]);
        put(out, c, cross(parent * jt.axes[0], lever));
        put(out, c + 1, cross(parent * (skeleton::detail::about<Real>(jt.axes[0], a[0]) * jt.axes[1]), lever));
        break;
      }
      case skeleton::joint_kind::fixed: break;
      }
    }
  }

  /// √trace(J_m (JᵀWJ + damping·I)⁻¹ J_mᵀ) at pose p (segment frames in `frames_`): how far
  /// marker `own` moves, RMS, per mm of independent noise on every seen marker.
  double noise_gain(const skeleton::pose<Real>& p, std::size_t own) {
    const auto& b = *body_;
    normal_.setZero();
    for (std::size_t i = 0; i < b.markers.size(); ++i) {
      if (!seen_[i]) continue;
      marker_jacobian(p, i, jacobian_);
      const Real w = b.markers[i].weight;
      const auto& chain = chain_[i];
      for (std::size_t a = 0; a < chain.size(); ++a)
        for (std::size_t c = 0; c <= a; ++c) normal_(chain[a], chain[c]) += w * jacobian_.col(chain[a]).dot(jacobian_.col(chain[c]));
    }
    for (int d = 0; d < freedom_; ++d) normal_(d, d) += gain_prior;
    normal_.template triangularView<Eigen::StrictlyUpper>() = normal_.transpose();
    ldlt_.compute(normal_);
    own_jacobian_.setZero();
    marker_jacobian(p, own, own_jacobian_);
    rhs_ = own_jacobian_.transpose();
    solved_ = ldlt_.solve(rhs_);
    Real trace = 0;
    for (int a = 0; a < 3; ++a) trace += own_jacobian_.row(a).dot(solved_.col(a));
    return std::sqrt(std::max(0.0, static_cast<double>(trace)));
  }

  const clip<Real>* raw_ = nullptr;
  std::shared_ptr<const skeleton::body<Real>> body_{};
  /// The prior of the noise gain's normal equations (mm² per radian², mm² per mm): a freedom
  /// no seen marker decides moves m by 10 mm per mm of its lever arm on m.
  static constexpr Real gain_prior = Real(0.01);
  skeleton::ik_options ik_{};
  /// Made at the first call: a predictor that declines before solving never pays for them.
  std::optional<skeleton::ik_solver<Real>> solver_{}, cold_solver_{};
  Real scale_mm_ = 10;
  double max_gain_ = 30;
  std::vector<index_type> columns_{};
  std::vector<int> column_{};
  std::vector<std::vector<int>> chain_{};
  int freedom_ = 0;
  points targets_{};
  skeleton::pose<Real> trial_{};
  std::vector<Real> residual_{}, other_{};
  std::vector<char> seen_{}, checked_seen_{};
  matrix jacobian_{}, own_jacobian_{}, normal_{}, solved_{}, rhs_{};
  Eigen::LDLT<matrix> ldlt_{};
  std::vector<geometry::rigid_transform<Real>> frames_{};
};

} // namespace detail

/// The kinematic rebuild of a gap, as a predictor (predicted.hpp). Throws
/// `gapless::invalid_argument` for a method without a skeleton.
template <std::floating_point Real>
detail::kinematic_predictor<Real> predictor(const clip<Real>& raw, const kinematic<Real>& method, const fill_options& = {}) {
  gapless::detail::expects(method.body != nullptr, [] {
    return std::string("kinematic fill: no skeleton; construct it from a calibrated body, kinematic{calibrate(template, take).skeleton}");
  });
  gapless::detail::expects(method.max_noise_gain > 0, [&] {
    return "kinematic fill: max_noise_gain = " + std::to_string(method.max_noise_gain) + "; expected a positive number";
  });
  return detail::kinematic_predictor<Real>(raw, method);
}

} // namespace gapless::fill
