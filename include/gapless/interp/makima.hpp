// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Modified Akima interpolation: MATLAB `makima`, Boost.Math `makima`.

#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/interp/akima.hpp"
#include "gapless/interp/concepts.hpp"
#include "gapless/interp/detail/cubic_hermite.hpp"
#include "gapless/interp/detail/knots.hpp"

namespace gapless::interp {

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
class makima {
public:
  using value_type = Real;
  /// makima has no settings.
  struct options {};
  static constexpr std::size_t minimum_points = 2;
  /// A piece between knots i and i+1 depends only on knots i−2 … i+3 (a knot's slope comes from the two secants on each side of it):
  /// gap fillers build it over this many valid knots on each side of a gap and get the same
  /// values as over the whole recording.
  static constexpr std::size_t support_radius = 3;
  static constexpr const char* name = "makima";

  makima(std::vector<Real> t, std::vector<Real> x, options = {}) {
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
    std::vector<Real> s(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Real before2 = m[i], before = m[i + 1], after = m[i + 2], after2 = m[i + 3];
      const Real w1 = std::abs(after2 - after) + std::abs(after2 + after) / Real(2);
      const Real w2 = std::abs(before - before2) + std::abs(before + before2) / Real(2);
      const Real sum = w1 + w2;
      s[i] = sum > Real(0) ? (w1 * before + w2 * after) / sum : Real(0);
    }
    return s;
  }

  detail::cubic_hermite<Real> curve_;
};

} // namespace gapless::interp
