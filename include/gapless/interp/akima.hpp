// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Akima's 1970 interpolant, as SciPy 1.10 `Akima1DInterpolator` computes it.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <vector>

#include "gapless/interp/detail/hermite_interpolant.hpp"

namespace gapless::interp {

namespace detail {

/// The secants δ_k = (x[k+1] − x[k]) / (t[k+1] − t[k]), k = 0..n−2, with two more on each
/// side by linear extrapolation of the secant sequence (Akima 1970, eq. 8–9):
///   δ_{−1} = 2δ_0 − δ_1, δ_{−2} = 2δ_{−1} − δ_0, δ_{n−1} = 2δ_{n−2} − δ_{n−3}, δ_n = 2δ_{n−1} − δ_{n−2}.
/// Entry j of the result is δ_{j−2} (n + 3 entries). Needs n ≥ 3.
template <class Real>
std::vector<Real> extended_secants(const std::vector<Real>& t, const std::vector<Real>& x) {
  const std::size_t n = t.size();
  std::vector<Real> m(n + 3);
  for (std::size_t k = 0; k + 1 < n; ++k) m[k + 2] = (x[k + 1] - x[k]) / (t[k + 1] - t[k]);
  m[1] = Real(2) * m[2] - m[3];
  m[0] = Real(2) * m[1] - m[2];
  m[n + 1] = Real(2) * m[n] - m[n - 1];
  m[n + 2] = Real(2) * m[n + 1] - m[n];
  return m;
}

/// Akima-type slopes (Akima 1970, eq. 1) from the extended secants δ_{−2} … δ_n of
/// `extended_secants`: at every knot i, including the ends,
///   w1 = Weights::weight(δ_{i+1}, δ_i),  w2 = Weights::weight(δ_{i−1}, δ_{i−2}),
///   m_i = (w1·δ_{i−1} + w2·δ_i) / (w1 + w2)   where w1 + w2 > Weights::relative_threshold · max_j (w1 + w2)_j,
///   m_i = Weights::fallback(δ_{i−2}, δ_{i+1})   otherwise,
/// in this order of operations (SciPy's for Akima, Boost's for makima). With 2 knots both
/// slopes are the secant: the straight line. `akima` and `makima` differ only in `Weights`.
/// Complexity: O(n), one scratch vector of n + 3 secants.
template <class Weights, class Real>
std::vector<Real> akima_slopes(const std::vector<Real>& t, const std::vector<Real>& x) {
  const std::size_t n = t.size();
  if (n == 2) {
    const Real delta = (x[1] - x[0]) / (t[1] - t[0]);
    return {delta, delta};
  }
  const std::vector<Real> m = extended_secants(t, x); // m[j] = δ_{j−2}
  Real threshold = Real(0);
  if constexpr (Weights::relative_threshold > 0) {
    Real largest = Real(0);
    for (std::size_t i = 0; i < n; ++i)
      largest = std::max(largest, Weights::weight(m[i + 3], m[i + 2]) + Weights::weight(m[i + 1], m[i]));
    threshold = Weights::relative_threshold * largest;
  }
  std::vector<Real> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Real before2 = m[i], before = m[i + 1], after = m[i + 2], after2 = m[i + 3];
    const Real w1 = Weights::weight(after2, after), w2 = Weights::weight(before, before2);
    const Real sum = w1 + w2;
    s[i] = sum > threshold ? (w1 * before + w2 * after) / sum : Weights::fallback(before2, after2);
  }
  return s;
}

/// Akima's weights as SciPy 1.10 `Akima1DInterpolator` computes them: |a − b|, a relative
/// threshold of 1e-9, and (δ_{i−2} + δ_{i+1})/2 where the weights vanish.
template <std::floating_point Real>
struct akima_weights {
  static Real weight(Real a, Real b) noexcept { return std::abs(a - b); }
  static constexpr Real relative_threshold = Real(1e-9);
  static Real fallback(Real before2, Real after2) noexcept { return Real(0.5) * (after2 + before2); }
};

/// The slope rule of `akima` (Akima 1970 with SciPy's weights; see `akima`).
template <std::floating_point Real>
struct akima_rule {
  /// akima has no settings.
  struct options {};
  /// A piece between knots i and i+1 depends only on knots i−2 … i+3 (a knot's slope comes from the two secants on each side of it):
  /// gap fillers build it over this many valid knots on each side of a gap and get the same
  /// values as over the whole recording.
  static constexpr std::size_t support_radius = 3;
  static constexpr const char* name = "akima";

  static std::vector<Real> slopes(const std::vector<Real>& t, const std::vector<Real>& x, const options&) {
    return akima_slopes<akima_weights<Real>>(t, x);
  }
};

} // namespace detail

/// Akima's interpolant (H. Akima, "A new method of interpolation and smooth curve fitting
/// based on local procedures", J. ACM 17(4):589–602, 1970, eq. 1 and 8–9), following SciPy 1.10
/// `scipy.interpolate.Akima1DInterpolator` operation by operation. With the extended secants
/// δ_{−2} … δ_n of `detail::extended_secants`, f1 = |δ_{i+1} − δ_i| and f2 = |δ_{i−1} − δ_{i−2}|,
///   m_i = (f1·δ_{i−1} + f2·δ_i) / (f1 + f2)   where f1 + f2 > 1e-9 · max_j (f1 + f2)_j,
///   m_i = (δ_{i−2} + δ_{i+1}) / 2              otherwise (SciPy's fill value; when the weights
///                                              vanish exactly it is Akima's (δ_{i−1} + δ_i)/2).
/// The relative threshold is SciPy's. The interpolant is C¹, exact on straight lines and on
/// constant stretches, and does not overshoot much near isolated steps; it does not preserve
/// monotonicity. With 2 knots it is the straight line (SciPy 1.10 reads an uninitialised secant
/// there). SciPy returns NaN outside [t[0], t[n−1]]; here the end cubics are extended.
/// Preconditions: n ≥ 2 finite values at strictly increasing finite knots (checked).
/// Complexity: O(n) to build, O(log n) per point, O(n + m) for m sorted points.
template <std::floating_point Real = double>
using akima = detail::hermite_interpolant<Real, detail::akima_rule<Real>>;

} // namespace gapless::interp
