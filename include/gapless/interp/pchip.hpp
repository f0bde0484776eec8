// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Piecewise cubic Hermite interpolating polynomial (PCHIP), Fritsch & Carlson 1980.

#include <cmath>
#include <concepts>
#include <cstddef>
#include <vector>

#include "gapless/interp/detail/hermite_interpolant.hpp"

namespace gapless::interp {

/// How pchip chooses the slopes at the first and last knot.
enum class pchip_end_slope {
  /// The shape-preserving one-sided three-point formula of MATLAB `pchip` (Moler, Numerical
  /// Computing with MATLAB, §3.6, pchiptx.m) and SciPy `PchipInterpolator`.
  three_point,
  /// The one-sided difference (x[1] − x[0]) / (t[1] − t[0]) of Boost.Math `pchip`.
  one_sided_difference,
};

namespace detail {

/// The slope rule of `pchip` (Fritsch & Carlson 1980, Fritsch & Butland 1984; see `pchip`).
template <std::floating_point Real>
struct pchip_rule {
  struct options {
    pchip_end_slope end_slope = pchip_end_slope::three_point;
  };
  /// A piece between knots i and i+1 depends only on knots i−1 … i+2 (the slopes at a piece's knots come from their neighbouring secants):
  /// gap fillers build it over this many valid knots on each side of a gap and get the same
  /// values as over the whole recording.
  static constexpr std::size_t support_radius = 2;
  static constexpr const char* name = "pchip";

  static std::vector<Real> slopes(const std::vector<Real>& t, const std::vector<Real>& x, const options& o) {
    const std::size_t n = t.size();
    std::vector<Real> h(n - 1), delta(n - 1), m(n);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      h[k] = t[k + 1] - t[k];
      delta[k] = (x[k + 1] - x[k]) / h[k];
    }
    if (n == 2) {
      m[0] = m[1] = delta[0];
      return m;
    }
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const Real before = delta[k - 1], after = delta[k];
      if (sign(before) != sign(after) || before == 0 || after == 0) {
        m[k] = Real(0);
      } else {
        const Real w1 = Real(2) * h[k] + h[k - 1], w2 = h[k] + Real(2) * h[k - 1];
        m[k] = (w1 + w2) / (w1 / before + w2 / after);
      }
    }
    if (o.end_slope == pchip_end_slope::three_point) {
      m[0] = three_point_end(h[0], h[1], delta[0], delta[1]);
      m[n - 1] = three_point_end(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
    } else {
      m[0] = delta[0];
      m[n - 1] = delta[n - 2];
    }
    return m;
  }

private:
  static Real sign(Real v) noexcept { return Real((v > 0) - (v < 0)); }

  /// SciPy's `PchipInterpolator._edge_case`: h0, δ0 at the end, h1, δ1 one piece inwards.
  static Real three_point_end(Real h0, Real h1, Real d0, Real d1) noexcept {
    const Real d = ((Real(2) * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (sign(d) != sign(d0)) return Real(0);
    if (sign(d0) != sign(d1) && std::abs(d) > Real(3) * std::abs(d0)) return Real(3) * d0;
    return d;
  }
};

} // namespace detail

/// Monotone piecewise cubic Hermite interpolant (Fritsch & Carlson 1980, SIAM J. Numer. Anal.
/// 17(2):238–246; Fritsch & Butland 1984). With secants δ_k = (x[k+1] − x[k]) / h_k and
/// h_k = t[k+1] − t[k], the interior slope is 0 where δ_{k−1} and δ_k differ in sign or either
/// is 0, and otherwise the weighted harmonic mean
///   m_k = (w1 + w2) / (w1/δ_{k−1} + w2/δ_k),  w1 = 2h_k + h_{k−1},  w2 = h_k + 2h_{k−1}.
/// End slopes (default `pchip_end_slope::three_point`): d = ((2h_0 + h_1)δ_0 − h_0 δ_1)/(h_0 + h_1),
/// set to 0 if its sign differs from δ_0, and to 3δ_0 if δ_0, δ_1 differ in sign and |d| > 3|δ_0|
/// (mirrored at the right end). This is MATLAB `pchip` / `interp1 'pchip'` and SciPy 1.10
/// `PchipInterpolator`; `one_sided_difference` gives Boost.Math 1.74 `pchip`. With 2 knots the
/// result is the straight line (as MATLAB and SciPy). Monotone data give a monotone interpolant
/// on [t[0], t[n−1]]; the interpolant is C¹, not C².
/// Preconditions: n ≥ 2 finite values at strictly increasing finite knots (checked).
/// Complexity: O(n) to build, O(log n) per point, O(n + m) for m sorted points.
template <std::floating_point Real = double>
using pchip = detail::hermite_interpolant<Real, detail::pchip_rule<Real>>;

} // namespace gapless::interp
