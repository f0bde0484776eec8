// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Piecewise quintic Hermite interpolation through values, first and second derivatives, and
/// the minimum-jerk segment between two endpoint states (Flash & Hogan 1985).

#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/error.hpp"
#include "gapless/interp/concepts.hpp"
#include "gapless/interp/detail/knots.hpp"

namespace gapless::interp {

/// The piecewise quintic q with q(tᵢ) = xᵢ, q'(tᵢ) = dxdtᵢ and q''(tᵢ) = d2xdt2ᵢ at every
/// knot: C² by construction, one quintic per piece. Semantics of Boost.Math 1.74
/// `boost::math::interpolators::quintic_hermite` (same constructor order, same values inside
/// [t₀, tₙ₋₁]); unlike Boost, which throws outside the knots, the end quintics are extended,
/// as every gapless interpolant does.
///
/// On piece i, with h = tᵢ₊₁ − tᵢ, u = (v − tᵢ)/h and the residuals of the second-order
/// Taylor polynomial at the left end
///   A = xᵢ₊₁ − xᵢ − h·x'ᵢ − ½h²·x''ᵢ,  B = h·(x'ᵢ₊₁ − x'ᵢ − h·x''ᵢ),  C = h²·(x''ᵢ₊₁ − x''ᵢ),
///   q = xᵢ + h·x'ᵢ·u + ½h²·x''ᵢ·u² + (10A − 4B + ½C)·u³ + (−15A + 7B − C)·u⁴ + (6A − 3B + ½C)·u⁵,
/// which is the Hermite basis form of Boost's detail/quintic_hermite_detail.hpp rearranged.
/// The value at the last knot is returned exactly. Satisfies `interpolant` (its constructor
/// takes four vectors, so not `buildable_interpolant`). Construction O(n); evaluation
/// O(log n) per point, O(n + m) for m sorted points.
template <std::floating_point Real = double>
class quintic_hermite {
public:
  using value_type = Real;
  static constexpr std::size_t minimum_points = 2;
  static constexpr const char* name = "quintic Hermite";

  /// Preconditions (checked, gapless::invalid_argument naming the index and value otherwise):
  /// four vectors of the same length ≥ 2, finite entries, strictly increasing t.
  quintic_hermite(std::vector<Real> t, std::vector<Real> x, std::vector<Real> dxdt, std::vector<Real> d2xdt2)
      : t_(std::move(t)), x_(std::move(x)), v_(std::move(dxdt)), a_(std::move(d2xdt2)) {
    detail::check_knots<Real>(name, t_, x_, minimum_points);
    check_derivatives("first derivative dxdt", v_);
    check_derivatives("second derivative d2xdt2", a_);
  }

  Real operator()(Real v) const noexcept { return at(detail::find_piece<Real>(t_, v), v, derivative::value); }
  Real prime(Real v) const noexcept { return at(detail::find_piece<Real>(t_, v), v, derivative::first); }
  Real double_prime(Real v) const noexcept { return at(detail::find_piece<Real>(t_, v), v, derivative::second); }

  /// Evaluates q (or its derivative `d`) at sorted `points` into `out` (same size). O(n + m).
  void evaluate(std::span<const Real> points, std::span<Real> out, derivative d = derivative::value) const noexcept {
    std::size_t piece = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      piece = detail::advance_piece<Real>(t_, piece, points[k]);
      out[k] = at(piece, points[k], d);
    }
  }

  std::span<const Real> knots() const noexcept { return t_; }
  std::span<const Real> values() const noexcept { return x_; }
  std::span<const Real> first_derivatives() const noexcept { return v_; }
  std::span<const Real> second_derivatives() const noexcept { return a_; }

private:
  void check_derivatives(const char* what, const std::vector<Real>& d) const {
    using gapless::detail::fail;
    if (d.size() != t_.size())
      fail(std::string(name) + ": " + std::to_string(t_.size()) + " knots but " + std::to_string(d.size()) +
           " entries of the " + what + "; expected the same number");
    for (std::size_t i = 0; i < d.size(); ++i)
      if (!std::isfinite(d[i]))
        fail(std::string(name) + ": " + what + "[" + std::to_string(i) + "] = " + detail::number(d[i]) +
             " at t = " + detail::number(t_[i]) + " is not finite");
  }

  Real at(std::size_t i, Real v, derivative d) const noexcept {
    const Real h = t_[i + 1] - t_[i];
    const Real inverse_h = Real(1) / h;
    const Real u = (v - t_[i]) * inverse_h;
    const Real hv = h * v_[i], hha = h * h * a_[i];
    const Real A = x_[i + 1] - x_[i] - hv - Real(0.5) * hha;
    const Real B = h * v_[i + 1] - hv - hha;
    const Real C = h * h * a_[i + 1] - hha;
    const Real c3 = Real(10) * A - Real(4) * B + Real(0.5) * C;
    const Real c4 = Real(-15) * A + Real(7) * B - C;
    const Real c5 = Real(6) * A - Real(3) * B + Real(0.5) * C;
    switch (d) {
    case derivative::value:
      if (v == t_[i + 1]) return x_[i + 1];
      return x_[i] + u * (hv + u * (Real(0.5) * hha + u * (c3 + u * (c4 + u * c5))));
    case derivative::first:
      if (v == t_[i + 1]) return v_[i + 1];
      return v_[i] + u * inverse_h * (hha + u * (Real(3) * c3 + u * (Real(4) * c4 + u * Real(5) * c5)));
    case derivative::second:
      if (v == t_[i + 1]) return a_[i + 1];
      return a_[i] + u * inverse_h * inverse_h * (Real(6) * c3 + u * (Real(12) * c4 + u * Real(20) * c5));
    }
    return Real(0);
  }

  std::vector<Real> t_, x_, v_, a_;
};

/// Position, velocity and acceleration of one end of a minimum-jerk segment.
template <std::floating_point Real = double>
struct endpoint_state {
  Real position = 0;
  Real velocity = 0;
  Real acceleration = 0;
};

/// The minimum-jerk trajectory from `start` at t0 to `end` at t1 (Flash & Hogan 1985,
/// J Neurosci 5(7):1688–1703): among all C³ paths meeting position, velocity and
/// acceleration at both ends it minimises ∫ (d³x/dt³)² dt, and the Euler–Lagrange equation
/// x⁽⁶⁾ = 0 makes it the quintic Hermite segment through the two states. With zero end
/// velocities and accelerations it is the classic profile
///   x = x₀ + (x₁ − x₀)·(10s³ − 15s⁴ + 6s⁵),  s = (t − t0)/(t1 − t0).
/// Precondition (checked): t0 < t1, all inputs finite. Returns a one-piece quintic_hermite.
template <std::floating_point Real>
quintic_hermite<Real> minimum_jerk(Real t0, Real t1, endpoint_state<Real> start, endpoint_state<Real> end) {
  return quintic_hermite<Real>({t0, t1}, {start.position, end.position}, {start.velocity, end.velocity},
                               {start.acceleration, end.acceleration});
}

} // namespace gapless::interp
