// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Piecewise linear interpolation: MATLAB `interp1(t, x, v, 'linear', 'extrap')`, `numpy.interp`.

#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/interp/concepts.hpp"
#include "gapless/interp/detail/knots.hpp"

namespace gapless::interp {

/// Piecewise linear interpolant through (t[i], x[i]). On piece i, with slope
/// δ_i = (x[i+1] − x[i]) / (t[i+1] − t[i]), the value is x[i] + δ_i·(v − t[i]) — the form of
/// `numpy.interp` (numpy/core/src/multiarray/compiled_base.c) and MATLAB `interp1 'linear'` —
/// and it returns x[i] bit-exactly at every knot. `prime` is the slope of the piece that holds
/// v (the right-hand piece at an interior knot), `double_prime` is 0.
/// Outside [t[0], t[n−1]] the end pieces are extended (MATLAB's 'extrap'); `numpy.interp`
/// would clamp instead and MATLAB's default would return NaN.
/// Preconditions: n ≥ 2 finite values at strictly increasing finite knots (checked).
/// Complexity: O(n) to build, O(log n) per point, O(n + m) for m sorted points.
template <std::floating_point Real = double>
class linear {
public:
  using value_type = Real;
  /// linear has no settings.
  struct options {};
  static constexpr std::size_t minimum_points = 2;
  /// A piece between knots i and i+1 depends only on knots i … i+1 (a piece is the line through its two knots):
  /// gap fillers build it over this many valid knots on each side of a gap and get the same
  /// values as over the whole recording.
  static constexpr std::size_t support_radius = 1;
  static constexpr const char* name = "linear";

  linear(std::vector<Real> t, std::vector<Real> x, options = {}) : t_(std::move(t)), x_(std::move(x)) {
    detail::check_knots<Real>(name, t_, x_, minimum_points);
  }

  Real operator()(Real v) const noexcept { return at(detail::find_piece<Real>(t_, v), v, derivative::value); }
  Real prime(Real v) const noexcept { return at(detail::find_piece<Real>(t_, v), v, derivative::first); }
  Real double_prime(Real v) const noexcept { return at(detail::find_piece<Real>(t_, v), v, derivative::second); }

  /// Evaluates at `points` (sorted for the O(n + m) walk; unsorted points are still right)
  /// into `out`, which must have the same size.
  void evaluate(std::span<const Real> points, std::span<Real> out, derivative d = derivative::value) const {
    gapless::detail::expects(points.size() == out.size(), [&] {
      return std::string(name) + ": evaluate got " + std::to_string(points.size()) + " points but room for " +
             std::to_string(out.size()) + " results; expected the same number";
    });
    std::size_t piece = 0;
    Real slope = slope_of(0);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const std::size_t next = detail::advance_piece<Real>(t_, piece, points[k]);
      if (next != piece) slope = slope_of(next);
      piece = next;
      out[k] = at(piece, slope, points[k], d);
    }
  }

  std::span<const Real> knots() const noexcept { return t_; }
  std::span<const Real> values() const noexcept { return x_; }

private:
  Real slope_of(std::size_t i) const noexcept { return (x_[i + 1] - x_[i]) / (t_[i + 1] - t_[i]); }
  Real at(std::size_t i, Real v, derivative d) const noexcept { return at(i, slope_of(i), v, d); }
  Real at(std::size_t i, Real slope, Real v, derivative d) const noexcept {
    switch (d) {
    case derivative::value:
      if (v == t_[i + 1]) return x_[i + 1];
      return x_[i] + slope * (v - t_[i]);
    case derivative::first:
      return slope;
    case derivative::second:
      return Real(0);
    }
    return Real(0);
  }

  std::vector<Real> t_, x_;
};

} // namespace gapless::interp
