// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Akima's 1970 interpolant, as SciPy 1.10 `Akima1DInterpolator` computes it.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/interp/concepts.hpp"
#include "gapless/interp/detail/cubic_hermite.hpp"
#include "gapless/interp/detail/knots.hpp"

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
class akima {
public:
  using value_type = Real;
  /// akima has no settings.
  struct options {};
  static constexpr std::size_t minimum_points = 2;
  /// A piece between knots i and i+1 depends only on knots i−2 … i+3 (a knot's slope comes from the two secants on each side of it):
  /// gap fillers build it over this many valid knots on each side of a gap and get the same
  /// values as over the whole recording.
  static constexpr std::size_t support_radius = 3;
  static constexpr const char* name = "akima";

  akima(std::vector<Real> t, std::vector<Real> x, options = {}) {
    detail::check_knots<Real>(name, t, x, minimum_points);
    std::vector<Real> m = slopes(t, x);
    curve_ = detail::cubic_hermite<Real>(std::move(t), std::move(x), std::move(m));
  }

  Real operator()(Real v) const noexcept { return curve_(v); }
  Real prime(Real v) const noexcept { return curve_.prime(v); }
  Real double_prime(Real v) const noexcept { return curve_.double_prime(v); }
  /// Evaluates at `points` (sorted for the O(n + m) walk) into `out` of the same size.
  void evaluate(std::span<const Real> points, std::span<Real> out, derivative d = derivative::value) const {
    gapless::detail::expects(points.size() == out.size(), [&] {
      return std::string(name) + ": evaluate got " + std::to_string(points.size()) + " points but room for " +
             std::to_string(out.size()) + " results; expected the same number";
    });
    curve_.evaluate(points, out, d);
  }
  std::span<const Real> knots() const noexcept { return curve_.knots(); }
  std::span<const Real> values() const noexcept { return curve_.values(); }
  /// The slopes at the knots.
  std::span<const Real> slopes() const noexcept { return curve_.slopes(); }

private:
  static std::vector<Real> slopes(const std::vector<Real>& t, const std::vector<Real>& x) {
    const std::size_t n = t.size();
    if (n == 2) {
      const Real delta = (x[1] - x[0]) / (t[1] - t[0]);
      return {delta, delta};
    }
    const std::vector<Real> m = detail::extended_secants(t, x); // m[j] = δ_{j−2}
    std::vector<Real> f1(n), f2(n), s(n);
    Real largest = Real(0);
    for (std::size_t i = 0; i < n; ++i) {
      f1[i] = std::abs(m[i + 3] - m[i + 2]);
      f2[i] = std::abs(m[i + 1] - m[i]);
      largest = std::max(largest, f1[i] + f2[i]);
    }
    const Real threshold = Real(1e-9) * largest;
    for (std::size_t i = 0; i < n; ++i) {
      const Real f12 = f1[i] + f2[i];
      s[i] = f12 > threshold ? (f1[i] * m[i + 1] + f2[i] * m[i + 2]) / f12 : Real(0.5) * (m[i + 3] + m[i]);
    }
    return s;
  }

  detail::cubic_hermite<Real> curve_;
};

} // namespace gapless::interp
