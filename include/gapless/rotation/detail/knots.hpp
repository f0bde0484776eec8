// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What the rotation interpolants share: knot validation, sign continuity, the piece lookup,
/// the kinematics of a product of exponentials, and numerical angular rates.

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "gapless/core/error.hpp"
#include "gapless/rotation/quaternion.hpp"

namespace gapless::rotation::detail {

/// Checks the knots of a rotation interpolant (equal lengths, at least `minimum` knots, finite
/// strictly increasing t, finite non-zero quaternions), then normalises every quaternion and
/// flips each one to have a non-negative dot product with its predecessor, so that everything
/// built on them is invariant to the signs of the inputs.
template <std::floating_point Real>
void prepare_knots(const std::vector<Real>& t, std::vector<quaternion<Real>>& q, std::size_t minimum,
                   const char* name) {
  gapless::detail::expects(t.size() == q.size(), [&] {
    return std::string(name) + ": " + std::to_string(t.size()) + " times but " + std::to_string(q.size()) +
           " rotations";
  });
  gapless::detail::expects(t.size() >= minimum, [&] {
    return std::string(name) + ": needs at least " + std::to_string(minimum) + " knots, got " +
           std::to_string(t.size());
  });
  for (std::size_t i = 0; i < t.size(); ++i) {
    gapless::detail::expects(std::isfinite(t[i]), [&] {
      return std::string(name) + ": time " + std::to_string(i) + " is not finite (" + std::to_string(t[i]) + ")";
    });
    gapless::detail::expects(i == 0 || t[i] > t[i - 1], [&] {
      return std::string(name) + ": times must increase strictly, but t[" + std::to_string(i) +
             "] = " + std::to_string(t[i]) + " follows " + std::to_string(t[i - 1]);
    });
    const Real norm = q[i].norm();
    gapless::detail::expects(std::isfinite(norm) && norm > std::numeric_limits<Real>::min(), [&] {
      return std::string(name) + ": rotation " + std::to_string(i) + " is not a finite non-zero quaternion (norm " +
             std::to_string(norm) + ")";
    });
    q[i].coeffs() /= norm;
    if (i > 0 && q[i].dot(q[i - 1]) < 0) q[i].coeffs() = -q[i].coeffs();
  }
}

/// The piece of t containing v: the i with t[i] <= v < t[i+1], clamped to 0 … n−2 (the end
/// pieces are extended outside the knots, as SciPy's `searchsorted(side='right') − 1`).
template <std::floating_point Real>
std::size_t piece(std::span<const Real> t, Real v) noexcept {
  const auto it = std::upper_bound(t.begin(), t.end(), v);
  const std::size_t right = static_cast<std::size_t>(it - t.begin());
  return std::clamp<std::size_t>(right == 0 ? 0 : right - 1, 0, t.size() - 2);
}

/// A rotation with its world-frame angular velocity and acceleration.
template <std::floating_point Real>
struct kinematics {
  quaternion<Real> value;
  vector3<Real> velocity;
  vector3<Real> acceleration;
};

/// The kinematics of q(t) = start·exp(b₁(t)·v₁)·…·exp(b_N(t)·v_N) with fixed vectors vⱼ and
/// scalar functions bⱼ (values, first and second derivatives given). With Mⱼ = start·exp(b₁v₁)…
/// exp(bⱼ₋₁vⱼ₋₁) and uⱼ = Mⱼvⱼ (the axis in the world frame), ω = Σ ḃⱼuⱼ and
/// α = Σ b̈ⱼuⱼ + Σⱼ ḃⱼ·(Ωⱼ × uⱼ), Ωⱼ = Σ_{k<j} ḃₖuₖ the world angular velocity of Mⱼ.
template <std::floating_point Real, std::size_t N>
kinematics<Real> exp_product(const quaternion<Real>& start, const std::array<vector3<Real>, N>& v,
                             const std::array<Real, N>& b, const std::array<Real, N>& db,
                             const std::array<Real, N>& ddb) {
  quaternion<Real> m = start;
  vector3<Real> omega = vector3<Real>::Zero(), alpha = vector3<Real>::Zero();
  for (std::size_t j = 0; j < N; ++j) {
    const vector3<Real> u = m * v[j];
    alpha += ddb[j] * u + db[j] * omega.cross(u);
    omega += db[j] * u;
    m = m * exp(vector3<Real>(b[j] * v[j]));
  }
  m.normalize();
  return {m, omega, alpha};
}

/// World angular velocity and acceleration of a smooth rotation curve `curve(t)` by central
/// differences with one Richardson step (fourth order): ω(t) ≈ log(q(t+δ)·q(t−δ)⁻¹)/(2δ),
/// α(t) by the same difference of ω. Steps are `scale` (the piece's length) times ε^(1/5)
/// for ω and 4ε^(1/5) for α, near the optimum of truncation against rounding.
template <std::floating_point Real, class Curve>
vector3<Real> numerical_velocity(const Curve& curve, Real t, Real scale) {
  const Real delta = scale * std::pow(std::numeric_limits<Real>::epsilon(), Real(0.2));
  const auto difference = [&](Real h) {
    const quaternion<Real> plus = curve(t + h), minus = curve(t - h);
    return vector3<Real>(log(quaternion<Real>(plus * minus.conjugate())) / (Real(2) * h));
  };
  return (Real(4) * difference(Real(0.5) * delta) - difference(delta)) / Real(3);
}

template <std::floating_point Real, class Curve>
vector3<Real> numerical_acceleration(const Curve& curve, Real t, Real scale) {
  const Real delta = Real(4) * scale * std::pow(std::numeric_limits<Real>::epsilon(), Real(0.2));
  const auto difference = [&](Real h) {
    return vector3<Real>((numerical_velocity(curve, t + h, scale) - numerical_velocity(curve, t - h, scale)) /
                         (Real(2) * h));
  };
  return (Real(4) * difference(Real(0.5) * delta) - difference(delta)) / Real(3);
}

} // namespace gapless::rotation::detail
