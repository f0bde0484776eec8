// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Modified Akima interpolation: MATLAB `makima`, Boost.Math `makima`.

#include <cmath>
#include <concepts>
#include <cstddef>
#include <vector>

#include "gapless/interp/akima.hpp"
#include "gapless/interp/detail/hermite_interpolant.hpp"

namespace gapless::interp {

namespace detail {

/// The modified Akima weights of MATLAB `makima` and Boost.Math 1.74 `makima`:
/// |a − b| + |a + b|/2, no relative threshold, and slope 0 where the weights vanish.
template <std::floating_point Real>
struct makima_weights {
  static Real weight(Real a, Real b) noexcept { return std::abs(a - b) + std::abs(a + b) / Real(2); }
  static constexpr Real relative_threshold = Real(0);
  static Real fallback(Real, Real) noexcept { return Real(0); }
};

/// The slope rule of `makima` (Moler 2019, Boost.Math `makima`; see `makima`).
template <std::floating_point Real>
struct makima_rule {
  /// makima has no settings.
  struct options {};
  /// A piece between knots i and i+1 depends only on knots i−2 … i+3 (a knot's slope comes from the two secants on each side of it):
  /// gap fillers build it over this many valid knots on each side of a gap and get the same
  /// values as over the whole recording.
  static constexpr std::size_t support_radius = 3;
  static constexpr const char* name = "makima";

  static std::vector<Real> slopes(const std::vector<Real>& t, const std::vector<Real>& x, const options&) {
    return akima_slopes<makima_weights<Real>>(t, x);
  }
};

} // namespace detail

/// Modified Akima interpolant (C. Moler, "Makima piecewise cubic interpolation", MATLAB blog,
/// 2019-04-29; MATLAB `makima`; Boost.Math 1.74 `boost::math::interpolators::makima`). With the
/// secants extended two places on each side as in Akima 1970 (δ_{−1} = 2δ_0 − δ_1,
/// δ_{−2} = 2δ_{−1} − δ_0 and mirrored on the right, `detail::extended_secants`),
///   w1 = |δ_{i+1} − δ_i| + |δ_{i+1} + δ_i|/2,  w2 = |δ_{i−1} − δ_{i−2}| + |δ_{i−1} + δ_{i−2}|/2,
///   m_i = (w1·δ_{i−1} + w2·δ_i) / (w1 + w2),   and m_i = 0 when w1 + w2 = 0,
/// at every knot including the ends — the same expressions Boost evaluates, in the same order.
/// The |δ + δ|/2 terms stop the overshoot of Akima on flat stretches: where two consecutive
/// secants are 0 the slope is 0, so constant data stay constant. With 2 knots it is the
/// straight line (as MATLAB); Boost needs 4 knots, MATLAB and this class handle 3 with the
/// same formulas. The interpolant is C¹ and exact on straight lines; it is not monotone.
/// Preconditions: n ≥ 2 finite values at strictly increasing finite knots (checked).
/// Complexity: O(n) to build, O(log n) per point, O(n + m) for m sorted points.
template <std::floating_point Real = double>
using makima = detail::hermite_interpolant<Real, detail::makima_rule<Real>>;

} // namespace gapless::interp
