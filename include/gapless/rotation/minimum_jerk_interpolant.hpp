// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Minimum-jerk interpolation through rotation knots: per piece, the quintic in the rotation-
/// vector chart of the piece's first knot that meets angular position, velocity and
/// acceleration estimated one-sidedly at both ends.

#include <Eigen/Core>
#include <Eigen/QR>

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "gapless/core/error.hpp"
#include "gapless/rotation/c2_spline_interpolant.hpp"
#include "gapless/rotation/concepts.hpp"
#include "gapless/rotation/detail/knots.hpp"
#include "gapless/rotation/quaternion.hpp"

namespace gapless::rotation {

/// Options of `minimum_jerk_interpolant`.
struct minimum_jerk_options {
  /// Knots per side, counted from the piece's end knot outward, that estimate the velocity and
  /// acceleration at that end (at least 2; fewer are used where the data ends).
  int derivative_knots = 9;
};

namespace detail {

/// Velocity and acceleration at knot `at` from the chart values x[k] at times t[k] of the
/// knots k in `side` (the first is `at` itself, the others going away from the piece):
/// the least-squares polynomial of degree min(2, m − 1) in τ = t − t[at] through the m knots,
/// as `splice::detail::local_state` fits a quadratic in 1-D (the position is not taken from
/// the fit: the curve meets the knot itself). With m = 2 it is the difference quotient and no
/// acceleration; m = 1 is not handled here (the caller uses the piece's chord rate).
template <std::floating_point Real>
std::pair<vector3<Real>, vector3<Real>> one_sided_rates(std::span<const Real> t,
                                                        std::span<const vector3<Real>> x,
                                                        std::span<const std::size_t> side) {
  const std::size_t at = side[0], m = side.size();
  if (m == 2) {
    const std::size_t k = side[1];
    return {vector3<Real>((x[k] - x[at]) / (t[k] - t[at])), vector3<Real>::Zero()};
  }
  Eigen::Matrix<Real, Eigen::Dynamic, 3> design(static_cast<Eigen::Index>(m), 3), y(static_cast<Eigen::Index>(m), 3);
  for (std::size_t j = 0; j < m; ++j) {
    const Real tau = t[side[j]] - t[at];
    const auto row = static_cast<Eigen::Index>(j);
    design.row(row) << Real(1), tau, tau * tau;
    y.row(row) = x[side[j]].transpose();
  }
  const Eigen::Matrix<Real, 3, 3> c = design.colPivHouseholderQr().solve(y);
  return {vector3<Real>(c.row(1).transpose()), vector3<Real>(Real(2) * c.row(2).transpose())};
}

} // namespace detail

/// Minimum-jerk interpolation through knots (tᵢ, qᵢ), the rotation analogue of
/// `splice::minimum_jerk` (Flash & Hogan 1985: among paths meeting position, velocity and
/// acceleration at both ends, the quintic minimises ∫ |d³r/dt³|² dt, here of the chart
/// coordinates r). On [tᵢ, tᵢ₊₁], s = t − tᵢ, h = tᵢ₊₁ − tᵢ:
///   q(t) = qᵢ·exp(r(s)),  with u = s/h:
///   r = v₀h·u + ½a₀h²·u² + (10A − 4B + ½C)u³ + (−15A + 7B − C)u⁴ + (6A − 3B + ½C)u⁵,
///   A = p₁ − v₀h − ½a₀h², B = h(v₁ − v₀ − a₀h), C = h²(a₁ − a₀),
/// the quintic with r(0) = 0, ṙ(0) = v₀, r̈(0) = a₀, r(h) = p₁ = log(qᵢ⁻¹qᵢ₊₁), ṙ(h) = v₁,
/// r̈(h) = a₁. All six are in the rotation-vector chart of qᵢ, xₖ = log(qᵢ⁻¹qₖ): (v₀, a₀) from
/// knots i, i−1, …, and (v₁, a₁) from knots i+1, i+2, …, up to `derivative_knots` of each, by
/// the least-squares quadratic in t through them (`detail::one_sided_rates`; with 2 knots the
/// difference quotient and a = 0; with 1, at the ends of the data, the chord rate p₁/h and
/// a = 0). So each piece is `splice::minimum_jerk` applied to the three chart coordinates.
///
/// Guaranteed: unit quaternions, through every knot, invariance to the signs (and norms) of
/// the inputs, and exact reproduction of a constant angular velocity, q(t) = q₀·exp(tω) (then
/// xₖ = (tₖ − tᵢ)ω exactly, every fit returns v = ω, a = 0, and the quintic is r = sω), on any
/// spacing, as long as the derivative windows turn by less than π (below). With 2 knots it is
/// slerp. Not guaranteed: continuity of the angular velocity or acceleration at interior
/// knots. The two pieces meeting at knot i + 1 estimate its rates from different knots (piece i
/// from i+1, i+2, … in the chart of qᵢ; piece i + 1 from i+1, i, … in the chart of qᵢ₊₁), so
/// the curve is C² there only where the two one-sided fits agree (data exactly quadratic in
/// time along a fixed axis, a constant rate), and C⁰ in general, its jumps as small as the
/// fits' error on smooth data. The chart needs the knots of a window within a turn of π of qᵢ
/// (log takes the shorter way; farther knots wrap and spoil the fit); not checked.
///
/// Rates: the body angular velocity A⁻¹(r)·ṙ and acceleration A⁻¹(r)·r̈ + (the nonlinear term),
/// with A⁻¹ the right Jacobian of `c2_spline_interpolant`; `angular_velocity` and
/// `angular_acceleration` are these turned by q(t) (world frame). Outside [t₀, tₙ₋₁] the end
/// quintics are extended. Construction O(n · derivative_knots), evaluation O(log n), no
/// allocation. Preconditions (checked): those of every interpolant, derivative_knots ≥ 2.
template <std::floating_point Real = double>
class minimum_jerk_interpolant {
public:
  using value_type = Real;
  using options = minimum_jerk_options;
  static constexpr std::size_t minimum_points = 2;
  static constexpr const char* name = "minimum jerk";

  minimum_jerk_interpolant(std::vector<Real> t, std::vector<quaternion<Real>> q, options opts = {})
      : t_(std::move(t)), q_(std::move(q)) {
    gapless::detail::expects(opts.derivative_knots >= 2, [&] {
      return std::string(name) + ": derivative_knots = " + std::to_string(opts.derivative_knots) + "; need at least 2";
    });
    detail::prepare_knots(t_, q_, minimum_points, name);
    const std::size_t n = t_.size(), pieces = n - 1, window = static_cast<std::size_t>(opts.derivative_knots);
    std::vector<vector3<Real>> x(n);
    std::vector<std::size_t> side;
    side.reserve(window);
    for (auto* c : {&c1_, &c2_, &c3_, &c4_, &c5_}) c->resize(pieces);
    for (std::size_t i = 0; i < pieces; ++i) {
      const quaternion<Real> inverse = q_[i].conjugate();
      const std::size_t first = i + 1 >= window ? i + 1 - window : 0, last = std::min(n - 1, i + window);
      for (std::size_t k = first; k <= last; ++k) x[k] = log(quaternion<Real>(inverse * q_[k]));
      x[i] = vector3<Real>::Zero();
      const Real h = t_[i + 1] - t_[i];
      const vector3<Real> p1 = x[i + 1], chord = p1 / h;
      vector3<Real> v0 = chord, a0 = vector3<Real>::Zero(), v1 = chord, a1 = vector3<Real>::Zero();
      side.clear();
      for (std::size_t k = i + 1; k-- > first;) side.push_back(k); // i, i − 1, …, first
      if (side.size() >= 2) std::tie(v0, a0) = detail::one_sided_rates<Real>(t_, x, side);
      side.clear();
      for (std::size_t k = i + 1; k <= last; ++k) side.push_back(k); // i + 1, i + 2, …, last
      if (side.size() >= 2) std::tie(v1, a1) = detail::one_sided_rates<Real>(t_, x, side);
      const vector3<Real> A = p1 - h * v0 - Real(0.5) * h * h * a0;
      const vector3<Real> B = h * (v1 - v0 - h * a0);
      const vector3<Real> C = h * h * (a1 - a0);
      const Real h3 = h * h * h;
      c1_[i] = v0;
      c2_[i] = Real(0.5) * a0;
      c3_[i] = (Real(10) * A - Real(4) * B + Real(0.5) * C) / h3;
      c4_[i] = (Real(-15) * A + Real(7) * B - C) / (h3 * h);
      c5_[i] = (Real(6) * A - Real(3) * B + Real(0.5) * C) / (h3 * h * h);
    }
  }

  quaternion<Real> operator()(Real v) const noexcept {
    const std::size_t i = detail::piece<Real>(t_, v);
    return quaternion<Real>(q_[i] * exp(rotvec(i, v - t_[i]))).normalized();
  }
  /// The angular velocity in the body frame, A⁻¹(r)·ṙ.
  vector3<Real> body_angular_velocity(Real v) const noexcept {
    const std::size_t i = detail::piece<Real>(t_, v);
    const Real s = v - t_[i];
    return detail::rotvec_dot_to_rate(rotvec(i, s)) * rotvec_dot(i, s);
  }
  /// The angular acceleration in the body frame, A⁻¹(r)·r̈ + (the nonlinear term).
  vector3<Real> body_angular_acceleration(Real v) const noexcept {
    const std::size_t i = detail::piece<Real>(t_, v);
    const Real s = v - t_[i];
    const vector3<Real> r = rotvec(i, s), rd = rotvec_dot(i, s);
    const vector3<Real> rdd = ((Real(20) * c5_[i] * s + Real(12) * c4_[i]) * s + Real(6) * c3_[i]) * s + Real(2) * c2_[i];
    return detail::rotvec_dot_to_rate(r) * rdd + detail::acceleration_nonlinear_term(r, rd);
  }
  vector3<Real> angular_velocity(Real v) const noexcept { return (*this)(v) * body_angular_velocity(v); }
  vector3<Real> angular_acceleration(Real v) const noexcept { return (*this)(v) * body_angular_acceleration(v); }

  std::span<const Real> knots() const noexcept { return t_; }
  /// The knot rotations, normalised and sign-continuous.
  std::span<const quaternion<Real>> rotations() const noexcept { return q_; }

private:
  vector3<Real> rotvec(std::size_t i, Real s) const noexcept {
    return ((((c5_[i] * s + c4_[i]) * s + c3_[i]) * s + c2_[i]) * s + c1_[i]) * s;
  }
  vector3<Real> rotvec_dot(std::size_t i, Real s) const noexcept {
    return (((Real(5) * c5_[i] * s + Real(4) * c4_[i]) * s + Real(3) * c3_[i]) * s + Real(2) * c2_[i]) * s + c1_[i];
  }

  std::vector<Real> t_;
  std::vector<quaternion<Real>> q_;
  std::vector<vector3<Real>> c1_, c2_, c3_, c4_, c5_; ///< r(s) = Σ cⱼ·sʲ per piece
};

} // namespace gapless::rotation
