// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Inverse kinematics per frame: the pose whose markers are nearest the observed ones, all
/// joints at once (global optimisation, Lu & O'Connor 1999, as OpenSim's inverse kinematics
/// does): weighted least squares of the marker residuals, solved by Levenberg–Marquardt with
/// an analytic Jacobian, warm-started from the previous frame, within the joints' limits,
/// under a robust loss so that one swapped or jumping marker cannot drag the pose; markers
/// that are not seen are simply absent from the sum.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <concepts>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/detail/threads.hpp"
#include "gapless/core/error.hpp"
#include "gapless/geometry/rigid.hpp"
#include "gapless/markers/names.hpp"
#include "gapless/skeleton/skeleton.hpp"

namespace gapless::skeleton {

/// How a marker's residual r (mm) counts: squared (r²/2), Huber (quadratic up to the scale,
/// linear beyond), or Cauchy (s²/2·log(1 + r²/s²): a marker far off counts almost nothing).
enum class loss { squared, huber, cauchy };

struct ik_options {
  loss robust = loss::cauchy;
  double scale_mm = 10;       ///< the robust loss's scale: residuals well below it count as squares
  int max_iterations = 50;    ///< Levenberg–Marquardt iterations per frame at most
  double tolerance_mm = 1e-3; ///< stop when no marker moves more than this in an iteration
  bool limits = true;         ///< keep every joint within its limits
  /// The least damping of a step (mm² per radian², mm² per mm for the root's position): a
  /// degree of freedom no seen marker decides (a hinge whose only marker lies on its axis, a
  /// twist of a segment without markers) then stays where the previous frame left it instead
  /// of following the noise.
  double damping = 1;
  /// `solve_motion`: threads, each solving its own block of rows (1: one warm-started pass).
  unsigned threads = 1;
};

namespace detail {

template <std::floating_point Real>
quaternion<Real> about(const vec3<Real>& axis, Real angle) {
  return quaternion<Real>(Eigen::AngleAxis<Real>(angle, axis));
}

/// The angle of a rotation about `axis` nearest to `q` (its twist about the axis).
template <std::floating_point Real>
Real twist_angle(const quaternion<Real>& q, const vec3<Real>& axis) {
  return Real(2) * std::atan2(q.vec().dot(axis), q.w());
}

/// Angles (θ₀, θ₁) of a saddle with rotation Rot(a₀, θ₀)·Rot(a₁, θ₁) nearest to `q`.
template <std::floating_point Real>
std::array<Real, 2> saddle_angles(const quaternion<Real>& q, const vec3<Real>& a0, const vec3<Real>& a1) {
  // q·a₁ = Rot(a₀, θ₀)·a₁: θ₀ turns a₁ about a₀ to q·a₁ (projected on the plane normal to a₀).
  const vec3<Real> moved = q * a1;
  const vec3<Real> from = a1 - a0 * a0.dot(a1), to = moved - a0 * a0.dot(moved);
  const Real t0 = (from.norm() > Real(1e-6) && to.norm() > Real(1e-6)) ? std::atan2(a0.dot(from.cross(to)), from.dot(to)) : Real(0);
  const Real t1 = twist_angle<Real>(about<Real>(a0, -t0) * q, a1);
  return {t0, t1};
}

template <std::floating_point Real>
Real wrap(Real a) {
  const Real pi = Real(3.14159265358979323846);
  return std::remainder(a, 2 * pi);
}

} // namespace detail

/// Columns of the clip that hold each marker of `b` (matched by label, without case or
/// "Subject:" prefix), -1 for a marker the clip does not have.
template <std::floating_point Real>
std::vector<index_type> marker_columns(const body<Real>& b, const clip<Real>& take) {
  std::vector<index_type> out(b.markers.size(), -1);
  std::vector<std::string> labels;
  labels.reserve(static_cast<std::size_t>(take.markers()));
  for (index_type m = 0; m < take.markers(); ++m) labels.push_back(markers::marker_label(take.marker_name(m)));
  for (std::size_t i = 0; i < b.markers.size(); ++i) {
    const auto want = markers::marker_label(b.markers[i].name);
    for (std::size_t m = 0; m < labels.size(); ++m)
      if (labels[m] == want && take.is_position(static_cast<index_type>(m))) {
        out[i] = static_cast<index_type>(m);
        break;
      }
  }
  return out;
}

/// The solver of one skeleton, holding its work space: `solve` allocates nothing.
template <std::floating_point Real>
class ik_solver {
public:
  using points = Eigen::Matrix<Real, 3, Eigen::Dynamic>;

  explicit ik_solver(const body<Real>& b, ik_options options = {}) : body_(b), options_(options) {
    validate(body_);
    gapless::detail::expects(options_.scale_mm > 0 && options_.max_iterations > 0 && options_.tolerance_mm > 0 && options_.damping > 0, [&] {
      return "ik_solver: scale " + std::to_string(options_.scale_mm) + " mm, " + std::to_string(options_.max_iterations) +
             " iterations, tolerance " + std::to_string(options_.tolerance_mm) + " mm, damping " +
             std::to_string(options_.damping) + "; expected all positive";
    });
    column_.resize(body_.joints.size());
    int c = 0;
    for (std::size_t j = 0; j < body_.joints.size(); ++j) {
      column_[j] = c;
      c += degrees_of_freedom(body_.joints[j].kind);
    }
    freedom_ = c;
    // Each marker moves with the degrees of freedom of its segment and the segments above it
    // only: the normal equations are accumulated over those columns.
    active_.resize(body_.markers.size());
    for (std::size_t m = 0; m < body_.markers.size(); ++m) {
      for (index_type j = body_.markers[m].segment; j >= 0; j = body_.joints[static_cast<std::size_t>(j)].parent)
        for (int k = 0; k < degrees_of_freedom(body_.joints[static_cast<std::size_t>(j)].kind); ++k)
          active_[m].push_back(column_[static_cast<std::size_t>(j)] + k);
      std::sort(active_[m].begin(), active_[m].end());
    }
    const auto m = static_cast<Eigen::Index>(body_.markers.size());
    jacobian_.setZero(3 * m, freedom_);
    residual_.setZero(3 * m);
    normal_.setZero(freedom_, freedom_);
    damped_.setZero(freedom_, freedom_);
    gradient_.setZero(freedom_);
    step_.setZero(freedom_);
    model_.setZero(3, m);
    weights_.setZero(m);
    trial_.rotations.resize(body_.joints.size());
    frames_.resize(body_.joints.size());
    // Eigen's LDLT leaves its status uninitialised until the first compute, and copying or
    // moving a solver would read it (UBSan): factor the identity once here, which also sizes it.
    ldlt_.compute(Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>::Identity(freedom_, freedom_));
  }

  const body<Real>& skeleton() const { return body_; }
  int freedom() const { return freedom_; }

  /// A pose to start from without a previous frame: the root and every segment with three
  /// seen markers placed by a rigid fit of its markers (projected on the joint's freedom),
  /// the others in the reference pose. `targets`: 3 × markers of the body, NaN = not seen.
  pose<Real> initial_pose(const points& targets) const {
    check_targets(targets);
    pose<Real> p = reference_pose(body_);
    std::vector<geometry::rigid_transform<Real>> world(body_.joints.size());
    for (std::size_t j = 0; j < body_.joints.size(); ++j) {
      const auto& jt = body_.joints[j];
      geometry::rigid_transform<Real> parent;
      if (j > 0) parent = world[static_cast<std::size_t>(jt.parent)];
      const vec3<Real> origin = j == 0 ? vec3<Real>::Zero() : vec3<Real>(parent(jt.offset));
      // The segment's seen markers, in its frame and in the world.
      std::vector<Eigen::Index> seen;
      for (std::size_t m = 0; m < body_.markers.size(); ++m)
        if (body_.markers[m].segment == static_cast<index_type>(j) && targets.col(static_cast<Eigen::Index>(m)).allFinite())
          seen.push_back(static_cast<Eigen::Index>(m));
      quaternion<Real> local = quaternion<Real>::Identity();
      vec3<Real> root_position = vec3<Real>::Zero();
      if (seen.size() >= 3) {
        points from(3, static_cast<Eigen::Index>(seen.size())), to(3, static_cast<Eigen::Index>(seen.size()));
        for (std::size_t i = 0; i < seen.size(); ++i) {
          from.col(static_cast<Eigen::Index>(i)) = body_.markers[static_cast<std::size_t>(seen[i])].offset;
          to.col(static_cast<Eigen::Index>(i)) = targets.col(seen[i]);
        }
        auto fit = geometry::fit_rigid<Real>(from, to);
        if (fit.rotation.allFinite()) {
          if (j == 0) {
            local = quaternion<Real>(fit.rotation);
            root_position = fit.translation;
          } else {
            local = quaternion<Real>(parent.rotation.transpose() * fit.rotation);
          }
        }
      } else if (j == 0) {
        // Fewer than three root markers: place the root by the mean of what is seen.
        Real n = 0;
        for (Eigen::Index m = 0; m < targets.cols(); ++m)
          if (targets.col(m).allFinite()) {
            root_position += targets.col(m);
            n += 1;
          }
        if (n > 0) root_position /= n;
      }
      local.normalize();
      p.rotations[j] = project(j, local);
      if (j == 0) p.root_position = root_position;
      world[j].rotation = (j == 0 ? mat3<Real>::Identity() : parent.rotation) * p.rotations[j].toRotationMatrix();
      world[j].translation = j == 0 ? root_position : origin;
    }
    return p;
  }

  /// Solves one frame: `p` is the start (the previous frame's pose, or `initial_pose`) and
  /// receives the solution; `residual_mm` (one per body marker) receives each marker's
  /// distance from its model position, NaN where not seen. Returns the RMS of the seen
  /// markers' residuals (NaN when none is seen; `p` is then left as it was).
  Real solve(const points& targets, pose<Real>& p, std::span<Real> residual_mm) {
    check_targets(targets);
    gapless::detail::expects(residual_mm.size() == body_.markers.size() && p.rotations.size() == body_.joints.size(), [&] {
      return "ik_solver::solve: " + std::to_string(residual_mm.size()) + " residual slots and a pose of " +
             std::to_string(p.rotations.size()) + " rotations for " + std::to_string(body_.markers.size()) +
             " markers and " + std::to_string(body_.joints.size()) + " joints";
    });
    iterations_ = 0;
    Real cost = evaluate(p, targets);
    if (seen_ == 0) {
      std::fill(residual_mm.begin(), residual_mm.end(), std::numeric_limits<Real>::quiet_NaN());
      return std::numeric_limits<Real>::quiet_NaN();
    }
    Real lambda = Real(1e-3);
    for (; iterations_ < options_.max_iterations; ++iterations_) {
      build_normal_equations(p);
      bool accepted = false;
      Real moved = 0;
      for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
        damped_ = normal_;
        for (int d = 0; d < freedom_; ++d) damped_(d, d) += lambda * normal_(d, d) + Real(options_.damping);
        ldlt_.compute(damped_);
        step_ = ldlt_.solve(gradient_);
        step_ = -step_;
        if (!step_.allFinite()) break;
        apply(p, step_, trial_);
        const Real trial_cost = evaluate(trial_, targets);
        if (trial_cost <= cost) {
          moved = 0;
          for (std::size_t m = 0; m < body_.markers.size(); ++m) {
            vec3<Real> d = vec3<Real>::Zero();
            for (const int c : active_[m]) d += jacobian_.template middleRows<3>(3 * static_cast<Eigen::Index>(m)).col(c) * step_(c);
            moved = std::max(moved, d.cwiseAbs().maxCoeff());
          }
          p.root_position = trial_.root_position;
          std::copy(trial_.rotations.begin(), trial_.rotations.end(), p.rotations.begin());
          cost = trial_cost;
          lambda = std::max(lambda / 3, Real(1e-7));
          accepted = true;
        } else {
          lambda *= 4;
        }
      }
      if (!accepted || moved < Real(options_.tolerance_mm)) {
        ++iterations_;
        break;
      }
    }
    evaluate(p, targets);
    Real sum = 0;
    for (std::size_t m = 0; m < body_.markers.size(); ++m) {
      const auto mi = static_cast<Eigen::Index>(m);
      if (targets.col(mi).allFinite()) {
        residual_mm[m] = (model_.col(mi) - targets.col(mi)).norm();
        sum += residual_mm[m] * residual_mm[m];
      } else {
        residual_mm[m] = std::numeric_limits<Real>::quiet_NaN();
      }
    }
    return std::sqrt(sum / Real(seen_));
  }

  /// Iterations the last `solve` took.
  int iterations() const { return iterations_; }
  /// Markers seen in the last `solve`.
  index_type seen() const { return seen_; }

private:
  index_type markers() const { return static_cast<index_type>(body_.markers.size()); }

  void check_targets(const points& targets) const {
    gapless::detail::expects(targets.cols() == markers(), [&] {
      return "ik_solver: " + std::to_string(targets.cols()) + " target points for the " + std::to_string(markers()) +
             " markers of skeleton '" + body_.name + "'";
    });
  }

  /// `local` projected on joint j's freedom (and limits).
  quaternion<Real> project(std::size_t j, const quaternion<Real>& local) const {
    const auto& jt = body_.joints[j];
    switch (jt.kind) {
    case joint_kind::free: return local;
    case joint_kind::fixed: return quaternion<Real>::Identity();
    case joint_kind::hinge: return detail::about<Real>(jt.axes[0], limit(jt, 0, detail::twist_angle(local, jt.axes[0])));
    case joint_kind::saddle: {
      const auto a = detail::saddle_angles(local, jt.axes[0], jt.axes[1]);
      return detail::about<Real>(jt.axes[0], limit(jt, 0, a[0])) * detail::about<Real>(jt.axes[1], limit(jt, 1, a[1]));
    }
    case joint_kind::ball: {
      if (!options_.limits || !std::isfinite(jt.upper[0])) return local;
      Eigen::AngleAxis<Real> aa(local);
      if (aa.angle() > Real(3.14159265358979323846)) aa.angle() -= Real(2 * 3.14159265358979323846);
      if (std::abs(aa.angle()) <= jt.upper[0]) return local;
      return quaternion<Real>(Eigen::AngleAxis<Real>(std::copysign(jt.upper[0], aa.angle()), aa.axis()));
    }
    }
    return local;
  }

  Real limit(const joint<Real>& jt, int i, Real angle) const {
    angle = detail::wrap(angle);
    if (!options_.limits) return angle;
    return std::clamp(angle, jt.lower[static_cast<std::size_t>(i)], jt.upper[static_cast<std::size_t>(i)]);
  }

  /// The robust cost of pose `p`; leaves the segment frames, model markers and IRLS weights.
  Real evaluate(const pose<Real>& p, const points& targets) {
    segment_frames(body_, p, frames_);
    const Real s = Real(options_.scale_mm);
    Real cost = 0;
    seen_ = 0;
    for (std::size_t m = 0; m < body_.markers.size(); ++m) {
      const auto& mk = body_.markers[m];
      const auto mi = static_cast<Eigen::Index>(m);
      model_.col(mi) = frames_[static_cast<std::size_t>(mk.segment)](mk.offset);
      if (!targets.col(mi).allFinite() || mk.weight <= 0) {
        weights_(mi) = 0;
        residual_.template segment<3>(3 * mi).setZero();
        continue;
      }
      ++seen_;
      const vec3<Real> r = model_.col(mi) - targets.col(mi);
      residual_.template segment<3>(3 * mi) = r;
      const Real d2 = r.squaredNorm(), d = std::sqrt(d2);
      switch (options_.robust) {
      case loss::squared:
        cost += mk.weight * d2 / 2;
        weights_(mi) = mk.weight;
        break;
      case loss::huber:
        cost += mk.weight * (d <= s ? d2 / 2 : s * (d - s / 2));
        weights_(mi) = mk.weight * (d <= s ? Real(1) : s / d);
        break;
      case loss::cauchy:
        cost += mk.weight * s * s / 2 * std::log1p(d2 / (s * s));
        weights_(mi) = mk.weight / (1 + d2 / (s * s));
        break;
      }
    }
    return cost;
  }

  /// Jacobian of every marker's model position in the pose's local increments, and the
  /// weighted normal equations (IRLS weights of the last `evaluate`).
  void build_normal_equations(const pose<Real>& p) {
    jacobian_.setZero();
    for (std::size_t m = 0; m < body_.markers.size(); ++m) {
      const auto mi = static_cast<Eigen::Index>(m);
      if (weights_(mi) == 0) continue;
      const vec3<Real> x = model_.col(mi);
      auto rows = jacobian_.template middleRows<3>(3 * mi);
      for (index_type j = body_.markers[m].segment; j >= 0; j = body_.joints[static_cast<std::size_t>(j)].parent) {
        const auto ju = static_cast<std::size_t>(j);
        const auto& jt = body_.joints[ju];
        const int c = column_[ju];
        const auto& here = frames_[ju];
        const vec3<Real> lever = x - here.translation;
        const mat3<Real> parent_rotation =
            jt.parent < 0 ? mat3<Real>::Identity() : frames_[static_cast<std::size_t>(jt.parent)].rotation;
        switch (jt.kind) {
        case joint_kind::free:
          rows.template middleCols<3>(c).setIdentity();
          for (int k = 0; k < 3; ++k) rows.col(c + 3 + k) = vec3<Real>(here.rotation.col(k)).cross(lever);
          break;
        case joint_kind::ball:
          for (int k = 0; k < 3; ++k) rows.col(c + k) = vec3<Real>(here.rotation.col(k)).cross(lever);
          break;
        case joint_kind::hinge: rows.col(c) = vec3<Real>(parent_rotation * jt.axes[0]).cross(lever); break;
        case joint_kind::saddle: {
          const auto a = detail::saddle_angles(p.rotations[ju], jt.axes[0], jt.axes[1]);
          rows.col(c) = vec3<Real>(parent_rotation * jt.axes[0]).cross(lever);
          rows.col(c + 1) = vec3<Real>(parent_rotation * (detail::about<Real>(jt.axes[0], a[0]) * jt.axes[1])).cross(lever);
          break;
        }
        case joint_kind::fixed: break;
        }
      }
    }
    normal_.setZero();
    gradient_.setZero();
    for (std::size_t m = 0; m < body_.markers.size(); ++m) {
      const auto mi = static_cast<Eigen::Index>(m);
      const Real w = weights_(mi);
      if (w == 0) continue;
      const auto rows = jacobian_.template middleRows<3>(3 * mi);
      const vec3<Real> r = residual_.template segment<3>(3 * mi);
      const auto& active = active_[m];
      for (std::size_t a = 0; a < active.size(); ++a) {
        const vec3<Real> ja = w * rows.col(active[a]);
        gradient_(active[a]) += ja.dot(r);
        for (std::size_t b = 0; b <= a; ++b) normal_(active[a], active[b]) += ja.dot(rows.col(active[b]));
      }
    }
    normal_.template triangularView<Eigen::StrictlyUpper>() = normal_.transpose();
  }

  /// `out` = `p` moved by `step` (local increments), projected on the limits.
  void apply(const pose<Real>& p, const Eigen::Matrix<Real, Eigen::Dynamic, 1>& step, pose<Real>& out) const {
    out.root_position = p.root_position;
    for (std::size_t j = 0; j < body_.joints.size(); ++j) {
      const auto& jt = body_.joints[j];
      const int c = column_[j];
      const quaternion<Real>& q = p.rotations[j];
      switch (jt.kind) {
      case joint_kind::free:
        out.root_position = p.root_position + step.template segment<3>(c);
        out.rotations[j] = (q * exp_map(step.template segment<3>(c + 3))).normalized();
        break;
      case joint_kind::ball: out.rotations[j] = project(j, (q * exp_map(step.template segment<3>(c))).normalized()); break;
      case joint_kind::hinge:
        out.rotations[j] = detail::about<Real>(jt.axes[0], limit(jt, 0, detail::twist_angle(q, jt.axes[0]) + step(c)));
        break;
      case joint_kind::saddle: {
        const auto a = detail::saddle_angles(q, jt.axes[0], jt.axes[1]);
        out.rotations[j] = detail::about<Real>(jt.axes[0], limit(jt, 0, a[0] + step(c))) *
                           detail::about<Real>(jt.axes[1], limit(jt, 1, a[1] + step(c + 1)));
        break;
      }
      case joint_kind::fixed: out.rotations[j] = quaternion<Real>::Identity(); break;
      }
    }
  }

  static quaternion<Real> exp_map(const vec3<Real>& v) {
    const Real angle = v.norm();
    if (angle < Real(1e-12)) return quaternion<Real>(1, v.x() / 2, v.y() / 2, v.z() / 2).normalized();
    return quaternion<Real>(Eigen::AngleAxis<Real>(angle, v / angle));
  }

  body<Real> body_;
  ik_options options_;
  std::vector<int> column_;
  std::vector<std::vector<int>> active_;
  int freedom_ = 0;
  Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic> jacobian_, normal_, damped_;
  Eigen::LDLT<Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>> ldlt_;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> residual_, gradient_, step_, weights_;
  points model_;
  pose<Real> trial_;
  std::vector<geometry::rigid_transform<Real>> frames_;
  index_type seen_ = 0;
  int iterations_ = 0;
};

/// A take's motion: a pose per frame and every marker's residual.
template <std::floating_point Real>
struct motion {
  time_base time;
  std::vector<pose<Real>> poses;            ///< one per frame
  Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic> residual_mm; ///< frames × body markers, NaN where not seen
  std::vector<Real> rms_mm;                 ///< per frame, NaN where no marker is seen
  std::vector<index_type> columns;          ///< each body marker's column in the take (-1: absent)
  index_type iterations = 0;                ///< Levenberg–Marquardt iterations, all frames
};

/// The body marker positions of row `row` of `take` (3 × markers, NaN where not seen).
template <std::floating_point Real>
void marker_targets(const clip<Real>& take, std::span<const index_type> columns, index_type row,
                    Eigen::Matrix<Real, 3, Eigen::Dynamic>& out) {
  out.resize(3, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t i = 0; i < columns.size(); ++i)
    out.col(static_cast<Eigen::Index>(i)) =
        columns[i] < 0 ? vec3<Real>::Constant(std::numeric_limits<Real>::quiet_NaN()) : vec3<Real>(take.position(row, columns[i]));
}

/// Where no marker of a joint's segment or of the segments below it is seen, no marker decides
/// that joint: inverse kinematics leaves it where the last frame that saw one put it. Over
/// such a run of frames with decided frames on both sides, the joint's rotation is instead
/// interpolated (slerp) from the frame before to the frame after: the run's markers are
/// absent, so no residual changes.
template <std::floating_point Real>
void interpolate_undecided(const body<Real>& b, motion<Real>& m) {
  const auto frames = static_cast<index_type>(m.poses.size());
  std::vector<char> decided(static_cast<std::size_t>(frames));
  for (std::size_t j = 1; j < b.joints.size(); ++j) {
    // The markers on j's segment and below it.
    std::vector<Eigen::Index> below;
    for (std::size_t i = 0; i < b.markers.size(); ++i)
      for (index_type s = b.markers[i].segment; s > 0; s = b.joints[static_cast<std::size_t>(s)].parent)
        if (s == static_cast<index_type>(j)) {
          below.push_back(static_cast<Eigen::Index>(i));
          break;
        }
    if (below.empty()) continue;
    for (index_type r = 0; r < frames; ++r) {
      decided[static_cast<std::size_t>(r)] = 0;
      for (auto i : below)
        if (std::isfinite(m.residual_mm(r, i))) decided[static_cast<std::size_t>(r)] = 1;
    }
    for (index_type r = 0; r < frames;) {
      if (decided[static_cast<std::size_t>(r)]) {
        ++r;
        continue;
      }
      index_type end = r;
      while (end < frames && !decided[static_cast<std::size_t>(end)]) ++end;
      if (r > 0 && end < frames) {
        const auto& from = m.poses[static_cast<std::size_t>(r - 1)].rotations[j];
        const auto& to = m.poses[static_cast<std::size_t>(end)].rotations[j];
        for (index_type k = r; k < end; ++k)
          m.poses[static_cast<std::size_t>(k)].rotations[j] = from.slerp(Real(k - r + 1) / Real(end - r + 1), to);
      }
      r = end;
    }
  }
}

/// Inverse kinematics of every frame of `take`: each frame starts from the one before (the
/// first, and any frame after one where nothing was seen, from `initial_pose`); a frame whose
/// warm start ends more than three robust scales off is solved again from `initial_pose` and
/// the better kept. A joint no seen marker decides over a run of frames is interpolated across
/// it (`interpolate_undecided`). With `options.threads` > 1 the take is cut into that many
/// blocks of rows, each solved by its own thread and started from `initial_pose` at its first
/// row. The markers come out as from one thread, but where a cold start lands on another
/// minimum the markers cannot tell apart (the thesis-41 forearm, which carries no marker, and
/// the hand below it turned 180° each way), the joint angles differ through that block: for
/// joint angles, use one thread (tests/skeleton_synth_test.cpp). Throws when none of the body's
/// markers is in the take.
template <std::floating_point Real>
motion<Real> solve_motion(const body<Real>& b, const clip<Real>& take, const ik_options& options = {}) {
  motion<Real> out;
  out.time = take.time();
  out.columns = marker_columns(b, take);
  gapless::detail::expects(std::any_of(out.columns.begin(), out.columns.end(), [](index_type c) { return c >= 0; }), [&] {
    return "inverse kinematics: none of the " + std::to_string(b.markers.size()) + " markers of skeleton '" + b.name +
           "' is in the take; use a template that names its markers";
  });
  const auto frames = take.frames();
  out.poses.resize(static_cast<std::size_t>(frames));
  out.residual_mm.resize(frames, b.marker_count());
  out.rms_mm.resize(static_cast<std::size_t>(frames));
  const index_type workers = std::clamp<index_type>(index_type(options.threads), 1, std::max<index_type>(frames, 1));
  const index_type block = (frames + workers - 1) / workers;
  std::atomic<index_type> iterations{0};
  gapless::detail::run_parts(workers, [&](index_type worker) {
    ik_solver<Real> solver(b, options);
    Eigen::Matrix<Real, 3, Eigen::Dynamic> targets;
    std::vector<Real> residual(b.markers.size()), other(b.markers.size());
    pose<Real> current;
    index_type count = 0;
    {
      bool have_previous = false;
      for (index_type r = worker * block; r < std::min(frames, (worker + 1) * block); ++r) {
        marker_targets(take, out.columns, r, targets);
        if (!have_previous) current = solver.initial_pose(targets);
        Real rms = solver.solve(targets, current, residual);
        count += solver.iterations();
        if (have_previous && std::isfinite(rms) && rms > Real(3 * options.scale_mm)) {
          pose<Real> cold = solver.initial_pose(targets);
          const Real cold_rms = solver.solve(targets, cold, other);
          count += solver.iterations();
          if (cold_rms < rms) {
            current = cold;
            rms = cold_rms;
            residual.swap(other);
          }
        }
        have_previous = std::isfinite(rms);
        out.poses[static_cast<std::size_t>(r)] = current;
        out.rms_mm[static_cast<std::size_t>(r)] = rms;
        for (std::size_t m = 0; m < residual.size(); ++m) out.residual_mm(r, static_cast<Eigen::Index>(m)) = residual[m];
      }
    }
    iterations += count;
  });
  out.iterations = iterations;
  interpolate_undecided(b, out);
  return out;
}

} // namespace gapless::skeleton
