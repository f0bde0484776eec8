// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The one piecewise cubic Hermite evaluator that pchip, Akima, makima, Catmull–Rom, the
/// cardinal spline and the cubic spline share: they differ only in how they choose the slopes
/// at the knots (as in Boost.Math's detail/cubic_hermite_detail.hpp).

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "gapless/interp/concepts.hpp"
#include "gapless/interp/detail/knots.hpp"

namespace gapless::interp::detail {

/// Piecewise cubic with values x[i] and slopes m[i] at knots t[i]. On piece i, with
/// d = v − t[i], h = t[i+1] − t[i] and δ = (x[i+1] − x[i]) / h:
///   p(d) = x[i] + d·(m[i] + d·(c2 + d·c3)),
///   c2 = (3δ − 2m[i] − m[i+1]) / h,  c3 = (m[i] + m[i+1] − 2δ) / h².
/// The form is exact at the left knot of each piece; the last knot is returned exactly.
/// Outside the knots the end cubics are extended.
template <class Real>
class cubic_hermite {
public:
  cubic_hermite() = default;
  /// Takes ownership of validated knots, values and slopes (same length, ≥ 2).
  cubic_hermite(std::vector<Real> t, std::vector<Real> x, std::vector<Real> m)
      : t_(std::move(t)), x_(std::move(x)), m_(std::move(m)) {}

  std::span<const Real> knots() const noexcept { return t_; }
  std::span<const Real> values() const noexcept { return x_; }
  std::span<const Real> slopes() const noexcept { return m_; }

  Real operator()(Real v) const noexcept { return at(find_piece<Real>(t_, v), v, derivative::value); }
  Real prime(Real v) const noexcept { return at(find_piece<Real>(t_, v), v, derivative::first); }
  Real double_prime(Real v) const noexcept { return at(find_piece<Real>(t_, v), v, derivative::second); }

  /// Evaluates at sorted `points` into `out` (same size). O(n + m); a piece's coefficients
  /// are computed once for all the points that fall in it (a filled gap is one piece).
  void evaluate(std::span<const Real> points, std::span<Real> out, derivative d = derivative::value) const noexcept {
    std::size_t piece = 0;
    piece_coefficients c = coefficients(0);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const std::size_t next = advance_piece<Real>(t_, piece, points[k]);
      if (next != piece) c = coefficients(next);
      piece = next;
      out[k] = at(piece, c, points[k], d);
    }
  }

  /// The value (or derivative) of piece `i` at `v`.
  Real at(std::size_t i, Real v, derivative d) const noexcept { return at(i, coefficients(i), v, d); }

private:
  struct piece_coefficients {
    Real c2, c3;
  };
  piece_coefficients coefficients(std::size_t i) const noexcept {
    const Real h = t_[i + 1] - t_[i];
    const Real delta = (x_[i + 1] - x_[i]) / h;
    return {(Real(3) * delta - Real(2) * m_[i] - m_[i + 1]) / h, (m_[i] + m_[i + 1] - Real(2) * delta) / (h * h)};
  }
  Real at(std::size_t i, const piece_coefficients& c, Real v, derivative d) const noexcept {
    const Real s = v - t_[i];
    switch (d) {
    case derivative::value:
      if (v == t_[i + 1]) return x_[i + 1];
      return x_[i] + s * (m_[i] + s * (c.c2 + s * c.c3));
    case derivative::first:
      if (v == t_[i + 1]) return m_[i + 1];
      return m_[i] + s * (Real(2) * c.c2 + Real(3) * s * c.c3);
    case derivative::second:
      return Real(2) * c.c2 + Real(6) * s * c.c3;
    }
    return Real(0);
  }

  std::vector<Real> t_, x_, m_;
};

} // namespace gapless::interp::detail
