// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The C² interpolating spline on rotations of SciPy's `RotationSpline`.

#include <Eigen/Core>
#include <Eigen/LU>

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "gapless/rotation/concepts.hpp"
#include "gapless/rotation/detail/knots.hpp"
#include "gapless/rotation/quaternion.hpp"

namespace gapless::rotation {

namespace detail {

template <std::floating_point Real>
using matrix3 = Eigen::Matrix<Real, 3, 3>;

/// The rotation-vector threshold below which the coefficients below use their series: SciPy's
/// 1e-4 in double; 0.1 in float, where the closed forms lose too many digits at 1e-4.
template <std::floating_point Real>
constexpr Real rotation_spline_threshold() noexcept {
  return std::numeric_limits<Real>::epsilon() < Real(1e-10) ? Real(1e-4) : Real(0.1);
}

template <std::floating_point Real>
matrix3<Real> skew(const vector3<Real>& x) {
  matrix3<Real> m;
  m << 0, -x.z(), x.y(), x.z(), 0, -x.x(), -x.y(), x.x(), 0;
  return m;
}

/// d/dt r = A(r)·ω, with ω the body angular rate of exp(r): A = I + ½[r]× + k[r]×²,
/// k = (1 − (θ/2)·cot(θ/2))/θ² (SciPy `_angular_rate_to_rotvec_dot_matrix`).
template <std::floating_point Real>
matrix3<Real> rate_to_rotvec_dot(const vector3<Real>& r) {
  const Real theta = r.norm(), t2 = theta * theta;
  const Real k = theta > rotation_spline_threshold<Real>()
                     ? (Real(1) - Real(0.5) * theta / std::tan(Real(0.5) * theta)) / t2
                     : Real(1) / Real(12) + t2 / Real(720) + t2 * t2 / Real(30240);
  const matrix3<Real> s = skew(r);
  return matrix3<Real>::Identity() + Real(0.5) * s + k * s * s;
}

/// ω = A⁻¹(r)·ṙ: A⁻¹ = I − k₁[r]× + k₂[r]×², k₁ = (1 − cos θ)/θ², k₂ = (θ − sin θ)/θ³ (the right
/// Jacobian of SO(3); SciPy `_rotvec_dot_to_angular_rate_matrix`).
template <std::floating_point Real>
matrix3<Real> rotvec_dot_to_rate(const vector3<Real>& r) {
  const Real theta = r.norm(), t2 = theta * theta;
  Real k1, k2;
  if (theta > rotation_spline_threshold<Real>()) {
    k1 = (Real(1) - std::cos(theta)) / t2;
    k2 = (theta - std::sin(theta)) / (t2 * theta);
  } else {
    k1 = Real(0.5) - t2 / Real(24) + t2 * t2 / Real(720);
    k2 = Real(1) / Real(6) - t2 / Real(120) + t2 * t2 / Real(5040);
  }
  const matrix3<Real> s = skew(r);
  return matrix3<Real>::Identity() - k1 * s + k2 * s * s;
}

/// The part of the body angular acceleration quadratic in ṙ (SciPy
/// `_angular_acceleration_nonlinear_term`): (r·ṙ)(k₁ r×ṙ + k₂ r×(r×ṙ)) + k₃ ṙ×(r×ṙ).
template <std::floating_point Real>
vector3<Real> acceleration_nonlinear_term(const vector3<Real>& r, const vector3<Real>& rdot) {
  const Real theta = r.norm(), t2 = theta * theta;
  const Real dp = r.dot(rdot);
  const vector3<Real> cp = r.cross(rdot), ccp = r.cross(cp), dccp = rdot.cross(cp);
  Real k1, k2, k3;
  if (theta > rotation_spline_threshold<Real>()) {
    const Real s = std::sin(theta), c = std::cos(theta);
    k1 = (-theta * s - Real(2) * (c - Real(1))) / (t2 * t2);
    k2 = (-Real(2) * theta + Real(3) * s - theta * c) / (t2 * t2 * theta);
    k3 = (theta - s) / (t2 * theta);
  } else {
    // SciPy 1.10 writes the θ² term of k₂ as θ²/12604; the series is θ²/1260 (a difference
    // below 1e-12 of the term at θ < 1e-4).
    k1 = Real(1) / Real(12) - t2 / Real(180) + t2 * t2 / Real(6720);
    k2 = -Real(1) / Real(60) + t2 / Real(1260) - t2 * t2 / Real(60480);
    k3 = Real(1) / Real(6) - t2 / Real(120) + t2 * t2 / Real(5040);
  }
  return dp * (k1 * cp + k2 * ccp) + k3 * dccp;
}

} // namespace detail

/// Options of `c2_spline_interpolant`: SciPy's fixed-point iteration for the angular rates.
template <std::floating_point Real>
struct c2_spline_options {
  int max_iterations = 10; ///< SciPy's MAX_ITER
  Real tolerance = Real(1e-9); ///< SciPy's TOL: stop when every |Δω| < tol·(1 + |ω|)
};

/// The C² interpolating spline on rotations of SciPy's `RotationSpline` (SciPy 1.10,
/// scipy/spatial/transform/_rotation_spline.py; N. Mayorov, "Smooth attitude interpolation",
/// the note cited there), the same algorithm step by step:
/// - rᵢ = log(qᵢ⁻¹qᵢ₊₁), the rotation vector of each piece; on [tᵢ, tᵢ₊₁] with s = t − tᵢ,
///   q(t) = qᵢ·exp(r(s)) with r(s) a cubic, r(0) = 0, r(Δtᵢ) = rᵢ;
/// - ṙ(0) = ωᵢ and ṙ(Δtᵢ) = A(rᵢ)·ωᵢ₊₁ with ωᵢ the body angular rate at knot i; the end rates
///   are fixed to r₀/Δt₀ and rₙ₋₂/Δtₙ₋₂, and the interior ones solve the block-tridiagonal
///   system of continuity of angular acceleration at the interior knots, whose nonlinear term
///   is iterated (at most `max_iterations` times, SciPy's stopping rule);
/// - r(s) = c₀s³ + c₁s² + ωᵢs, c₀ = (−2rᵢ + Δt·ωᵢ + Δt·ṙᵢ)/Δt³, c₁ = (3rᵢ − 2Δt·ωᵢ − Δt·ṙᵢ)/Δt².
/// The block system (3 × 3 blocks, diagonally dominant) is factored once by block elimination;
/// SciPy solves the same system as a band matrix with LAPACK.
///
/// Rates: SciPy's `spline(t, 1)` and `spline(t, 2)` are the body-frame angular rate
/// A⁻¹(r)·ṙ and acceleration A⁻¹(r)·r̈ + (the nonlinear term), available here as
/// `body_angular_velocity` and `body_angular_acceleration`; `angular_velocity` and
/// `angular_acceleration` are the world-frame ones, q(t) applied to them (ω_world = R·ω_body,
/// α_world = R·α_body). Outside [t₀, tₙ₋₁] the end cubics are extended (SciPy's PPoly
/// extrapolation). With 2 knots the spline is slerp. C² at the interior knots.
/// Construction O(n·iterations), evaluation O(log n), no allocation.
template <std::floating_point Real = double>
class c2_spline_interpolant {
public:
  using value_type = Real;
  using options = c2_spline_options<Real>;
  static constexpr std::size_t minimum_points = 2;
  static constexpr const char* name = "C2 rotation spline";

  c2_spline_interpolant(std::vector<Real> t, std::vector<quaternion<Real>> q, options opts = {})
      : t_(std::move(t)), q_(std::move(q)) {
    using detail::matrix3;
    detail::prepare_knots(t_, q_, minimum_points, name);
    const std::size_t n = t_.size(), pieces = n - 1;
    std::vector<Real> dt(pieces);
    std::vector<vector3<Real>> r(pieces), rate(n), rotvec_dot(pieces);
    for (std::size_t i = 0; i < pieces; ++i) {
      dt[i] = t_[i + 1] - t_[i];
      r[i] = log(quaternion<Real>(q_[i].conjugate() * q_[i + 1]));
    }
    rate[0] = r[0] / dt[0];
    for (std::size_t i = 1; i < n; ++i) rate[i] = r[i - 1] / dt[i - 1]; // the initial guess
    if (n == 2) {
      rotvec_dot[0] = rate[1];
    } else {
      const std::size_t m = n - 2; // unknowns: rates at knots 1 … n−2
      std::vector<matrix3<Real>> A(pieces), A_inv(pieces);
      for (std::size_t i = 0; i < pieces; ++i) {
        A[i] = detail::rate_to_rotvec_dot(r[i]);
        A_inv[i] = detail::rotvec_dot_to_rate(r[i]);
      }
      // Row k (knot k + 1): D_k x_k + U_k x_{k+1} + L_{k−1} x_{k−1}; D_k = 4(1/Δt_k + 1/Δt_{k+1}) I,
      // U_k = 2A(r_{k+1})/Δt_{k+1}, L_k (row k + 1, column k) = 2A⁻¹(r_{k+1})/Δt_{k+1}.
      // Block elimination: S₀ = D₀, Sₖ = Dₖ − Lₖ₋₁Sₖ₋₁⁻¹Uₖ₋₁.
      std::vector<matrix3<Real>> S_inv(m), upper(m > 0 ? m - 1 : 0), lower(m > 0 ? m - 1 : 0);
      for (std::size_t k = 0; k + 1 < m; ++k) {
        upper[k] = Real(2) * A[k + 1] / dt[k + 1];
        lower[k] = Real(2) * A_inv[k + 1] / dt[k + 1];
      }
      for (std::size_t k = 0; k < m; ++k) {
        matrix3<Real> S = Real(4) * (Real(1) / dt[k] + Real(1) / dt[k + 1]) * matrix3<Real>::Identity();
        if (k > 0) S -= lower[k - 1] * S_inv[k - 1] * upper[k - 1];
        S_inv[k] = S.inverse();
      }
      std::vector<vector3<Real>> b0(m), y(m);
      for (std::size_t k = 0; k < m; ++k)
        b0[k] = Real(6) * (r[k] / (dt[k] * dt[k]) + r[k + 1] / (dt[k + 1] * dt[k + 1]));
      b0[0] -= Real(2) / dt[0] * (A_inv[0] * rate[0]);
      b0[m - 1] -= Real(2) / dt[pieces - 1] * (A[pieces - 1] * rate[n - 1]);
      for (int iteration = 0; iteration < opts.max_iterations; ++iteration) {
        for (std::size_t k = 0; k < m; ++k) {
          const vector3<Real> end_dot = A[k] * rate[k + 1];
          const vector3<Real> rhs = b0[k] - detail::acceleration_nonlinear_term(r[k], end_dot);
          y[k] = S_inv[k] * (k > 0 ? vector3<Real>(rhs - lower[k - 1] * y[k - 1]) : rhs);
        }
        for (std::size_t k = m; k-- > 0;)
          if (k + 1 < m) y[k] -= S_inv[k] * (upper[k] * y[k + 1]);
        bool converged = true;
        for (std::size_t k = 0; k < m; ++k) {
          const vector3<Real> delta = (y[k] - rate[k + 1]).cwiseAbs();
          for (int c = 0; c < 3; ++c)
            if (!(delta(c) < opts.tolerance * (Real(1) + std::abs(y[k](c))))) converged = false;
          rate[k + 1] = y[k];
        }
        if (converged) break;
      }
      for (std::size_t i = 0; i < pieces; ++i) rotvec_dot[i] = A[i] * rate[i + 1];
    }
    c3_.resize(pieces);
    c2_.resize(pieces);
    c1_.resize(pieces);
    for (std::size_t i = 0; i < pieces; ++i) {
      const Real h = dt[i];
      c3_[i] = (Real(-2) * r[i] + h * rate[i] + h * rotvec_dot[i]) / (h * h * h);
      c2_[i] = (Real(3) * r[i] - Real(2) * h * rate[i] - h * rotvec_dot[i]) / (h * h);
      c1_[i] = rate[i];
    }
  }

  quaternion<Real> operator()(Real v) const noexcept {
    const std::size_t i = detail::piece<Real>(t_, v);
    return quaternion<Real>(q_[i] * exp(rotvec(i, v - t_[i]))).normalized();
  }
  /// SciPy's `RotationSpline(t, 1)`: the angular rate in the body frame.
  vector3<Real> body_angular_velocity(Real v) const noexcept {
    const std::size_t i = detail::piece<Real>(t_, v);
    const Real s = v - t_[i];
    return detail::rotvec_dot_to_rate(rotvec(i, s)) * rotvec_dot(i, s);
  }
  /// SciPy's `RotationSpline(t, 2)`: the angular acceleration in the body frame.
  vector3<Real> body_angular_acceleration(Real v) const noexcept {
    const std::size_t i = detail::piece<Real>(t_, v);
    const Real s = v - t_[i];
    const vector3<Real> r = rotvec(i, s), rd = rotvec_dot(i, s);
    const vector3<Real> rdd = Real(6) * c3_[i] * s + Real(2) * c2_[i];
    return detail::rotvec_dot_to_rate(r) * rdd + detail::acceleration_nonlinear_term(r, rd);
  }
  vector3<Real> angular_velocity(Real v) const noexcept { return (*this)(v) * body_angular_velocity(v); }
  vector3<Real> angular_acceleration(Real v) const noexcept { return (*this)(v) * body_angular_acceleration(v); }

  std::span<const Real> knots() const noexcept { return t_; }
  /// The knot rotations, normalised and sign-continuous.
  std::span<const quaternion<Real>> rotations() const noexcept { return q_; }

private:
  vector3<Real> rotvec(std::size_t i, Real s) const noexcept { return ((c3_[i] * s + c2_[i]) * s + c1_[i]) * s; }
  vector3<Real> rotvec_dot(std::size_t i, Real s) const noexcept {
    return (Real(3) * c3_[i] * s + Real(2) * c2_[i]) * s + c1_[i];
  }

  std::vector<Real> t_;
  std::vector<quaternion<Real>> q_;
  std::vector<vector3<Real>> c3_, c2_, c1_;
};

} // namespace gapless::rotation
