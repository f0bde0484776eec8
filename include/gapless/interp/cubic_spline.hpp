// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The interpolating cubic spline (C² piecewise cubic through the knots) with its end
/// conditions as types: not-a-knot (MATLAB `spline`, SciPy `CubicSpline`'s default), natural,
/// clamped (given end slopes) and given end second derivatives.

#include <concepts>
#include <cstddef>
#include <type_traits>
#include <variant>
#include <vector>

#include "gapless/interp/detail/hermite_interpolant.hpp"

namespace gapless::interp {

/// End condition "not-a-knot" (de Boor, A Practical Guide to Splines, 2001, ch. IV): the third
/// derivative is continuous across the second and the next-to-last knot, so the first two and
/// the last two pieces are each one cubic. The default of MATLAB `spline` and SciPy
/// `CubicSpline(bc_type='not-a-knot')`. For the quintic spline it means the same thing in
/// SciPy's sense: the two knots nearest each end are not breakpoints.
struct not_a_knot {};

/// End condition "natural": the spline's highest "free" end derivatives vanish — for the cubic
/// spline f''(t₀) = f''(tₙ₋₁) = 0 (SciPy `bc_type='natural'`), for the quintic spline
/// f''' = f'''' = 0 at both ends (the natural spline of order 6, Woltring's GCVSPL limit).
struct natural {};

/// End condition "clamped": the first derivative is given at both ends, as SciPy
/// `CubicSpline(bc_type=((1, left_slope), (1, right_slope)))` and MATLAB `spline` with two
/// extra end values.
template <std::floating_point Real = double>
struct clamped {
  Real left_slope = 0;
  Real right_slope = 0;
};

/// End condition "second derivative given": f''(t₀) = left, f''(tₙ₋₁) = right, as SciPy
/// `CubicSpline(bc_type=((2, left), (2, right)))`. `second_derivative{0, 0}` is `natural`.
template <std::floating_point Real = double>
struct second_derivative {
  Real left = 0;
  Real right = 0;
};

namespace detail {

/// The slope rule of `cubic_spline`: the tridiagonal slope system of de Boor (2001, ch. IV)
/// closed by one end condition (see `cubic_spline`).
template <std::floating_point Real>
struct cubic_spline_rule {
  /// The end condition, applied at both ends.
  using boundary_condition = std::variant<not_a_knot, natural, clamped<Real>, second_derivative<Real>>;
  /// Construction options: `cubic_spline<>(t, x, {.boundary = natural{}})`.
  struct options {
    boundary_condition boundary = not_a_knot{};
  };
  /// How far a piece reaches, for gap filling (`fill::channelwise` builds the spline over a
  /// gap plus this many valid knots on each side). A knot's influence on the spline decays
  /// geometrically: by 2 − √3 ≈ 0.27 per knot for even spacing (de Boor, A Practical Guide
  /// to Splines, ch. IV) and, because the slope system's interior rows are diagonally
  /// dominant by a factor 2, by at least ½ per knot for any spacing. Over 32 knots of frame
  /// data (evenly spaced but for a few other gaps) that leaves below 1e-16 of the data:
  /// double rounding. The fill tests check the windowed result against the spline over
  /// every valid frame.
  static constexpr std::size_t support_radius = 32;
  static constexpr const char* name = "cubic spline";

  /// The slopes s'(tᵢ) at the knots, the solution of the tridiagonal system. The rows of the
  /// system are built on the fly inside the forward sweep; the scratch vector holds the
  /// modified super-diagonal c'ᵢ and m the modified right-hand side d'ᵢ until back
  /// substitution overwrites it with the slopes.
  static std::vector<Real> slopes(const std::vector<Real>& t, const std::vector<Real>& x, const options& opts) {
    const boundary_condition& bc = opts.boundary;
    const std::size_t n = t.size();
    std::vector<Real> m(n);
    if (n == 2 && !std::holds_alternative<clamped<Real>>(bc) && !std::holds_alternative<second_derivative<Real>>(bc)) {
      // Not-a-knot (SciPy turns it into clamped with the chord slope) and natural: the line.
      m[0] = m[1] = (x[1] - x[0]) / (t[1] - t[0]);
      return m;
    }
    if (n == 3 && std::holds_alternative<not_a_knot>(bc)) {
      // One cubic through three points with a free third derivative: SciPy and MATLAB take
      // the parabola. Its slope at the middle of [t₀, t₁] is δ₀, and s'' = 2c.
      const Real h0 = t[1] - t[0], h1 = t[2] - t[1];
      const Real d0 = (x[1] - x[0]) / h0, d1 = (x[2] - x[1]) / h1;
      const Real c = (d1 - d0) / (h0 + h1);
      m[0] = d0 - c * h0;
      m[1] = d0 + c * h0;
      m[2] = d1 + c * h1;
      return m;
    }

    // Row 0.
    const Real h0 = t[1] - t[0];
    const Real delta0 = (x[1] - x[0]) / h0;
    Real b0 = 1, c0 = 0, r0 = 0;
    std::visit(
        [&](const auto& condition) {
          using condition_type = std::decay_t<decltype(condition)>;
          if constexpr (std::is_same_v<condition_type, not_a_knot>) {
            const Real h1 = t[2] - t[1];
            const Real delta1 = (x[2] - x[1]) / h1;
            const Real span = h0 + h1;
            b0 = h1;
            c0 = span;
            r0 = ((h0 + Real(2) * span) * h1 * delta0 + h0 * h0 * delta1) / span;
          } else if constexpr (std::is_same_v<condition_type, clamped<Real>>) {
            r0 = condition.left_slope;
          } else {
            Real left = 0;
            if constexpr (std::is_same_v<condition_type, second_derivative<Real>>) left = condition.left;
            b0 = Real(2) * h0;
            c0 = h0;
            r0 = Real(3) * (x[1] - x[0]) - Real(0.5) * left * h0 * h0;
          }
        },
        bc);

    std::vector<Real> upper(n); // c'ᵢ
    {
      const Real inverse = Real(1) / b0;
      upper[0] = c0 * inverse;
      m[0] = r0 * inverse;
    }

    // Interior rows i = 1 … n−2, with the slope and width of the pieces either side.
    Real h_left = h0, delta_left = delta0;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const Real h_right = t[i + 1] - t[i];
      const Real delta_right = (x[i + 1] - x[i]) / h_right;
      const Real a = h_right, b = Real(2) * (h_left + h_right), c = h_left;
      const Real r = Real(3) * (h_right * delta_left + h_left * delta_right);
      const Real inverse = Real(1) / (b - a * upper[i - 1]);
      upper[i] = c * inverse;
      m[i] = (r - a * m[i - 1]) * inverse;
      h_left = h_right;
      delta_left = delta_right;
    }

    // Row n−1; h_left and delta_left now describe the last piece.
    const std::size_t last = n - 1;
    Real a_last = 0, b_last = 1, r_last = 0;
    std::visit(
        [&](const auto& condition) {
          using condition_type = std::decay_t<decltype(condition)>;
          if constexpr (std::is_same_v<condition_type, not_a_knot>) {
            const Real h_before = t[last - 1] - t[last - 2];
            const Real delta_before = (x[last - 1] - x[last - 2]) / h_before;
            const Real span = h_before + h_left;
            a_last = span;
            b_last = h_before;
            r_last = (h_left * h_left * delta_before + (Real(2) * span + h_left) * h_before * delta_left) / span;
          } else if constexpr (std::is_same_v<condition_type, clamped<Real>>) {
            r_last = condition.right_slope;
          } else {
            Real right = 0;
            if constexpr (std::is_same_v<condition_type, second_derivative<Real>>) right = condition.right;
            a_last = h_left;
            b_last = Real(2) * h_left;
            r_last = Real(3) * (x[last] - x[last - 1]) + Real(0.5) * right * h_left * h_left;
          }
        },
        bc);
    m[last] = (r_last - a_last * m[last - 1]) / (b_last - a_last * upper[last - 1]);

    for (std::size_t i = last; i-- > 0;) m[i] -= upper[i] * m[i + 1];
    return m;
  }
};

} // namespace detail

/// The interpolating cubic spline s with s(tᵢ) = xᵢ, C² at the interior knots, and one end
/// condition applied at both ends (see `options`).
///
/// Formulated in slopes (de Boor 2001, ch. IV, eq. (6)–(9); the same rows as SciPy 1.10
/// `CubicSpline` and MATLAB `spline`): with hᵢ = tᵢ₊₁ − tᵢ and δᵢ = (xᵢ₊₁ − xᵢ)/hᵢ, the
/// slopes mᵢ = s'(tᵢ) satisfy for i = 1 … n−2
///   hᵢ·mᵢ₋₁ + 2(hᵢ₋₁ + hᵢ)·mᵢ + hᵢ₋₁·mᵢ₊₁ = 3(hᵢ·δᵢ₋₁ + hᵢ₋₁·δᵢ),
/// closed by one row at each end:
/// - not-a-knot: h₁·m₀ + (h₀ + h₁)·m₁ = ((h₀ + 2(h₀ + h₁))·h₁·δ₀ + h₀²·δ₁)/(h₀ + h₁), and its
///   mirror image at the right end;
/// - clamped: m₀ = left_slope, mₙ₋₁ = right_slope;
/// - second derivative f''₀ (natural: 0): 2h₀·m₀ + h₀·m₁ = 3(x₁ − x₀) − ½·f''₀·h₀², and
///   hₙ₋₂·mₙ₋₂ + 2hₙ₋₂·mₙ₋₁ = 3(xₙ₋₁ − xₙ₋₂) + ½·f''ₙ₋₁·hₙ₋₂².
/// The tridiagonal system is solved by one forward sweep and back substitution (Thomas
/// algorithm) without pivoting: the interior rows are strictly diagonally dominant, and on the
/// not-a-knot rows LAPACK's partial pivoting (SciPy's `solve_banded`) would not swap either
/// (the first column's two entries are equal; the last pivot stays larger than the
/// sub-diagonal entry), so the elimination is the one SciPy performs. The spline is then
/// evaluated as a piecewise cubic Hermite through (tᵢ, xᵢ, mᵢ).
///
/// Few points, as MATLAB and SciPy: with 2 knots not-a-knot and natural give the straight
/// line, clamped the cubic with the given end slopes; with 3 knots not-a-knot gives the
/// parabola through them (SciPy's special case), the others solve the 3×3 system.
///
/// Outside [t₀, tₙ₋₁] the end cubics are extended (SciPy's `extrapolate=True`, MATLAB).
/// Construction O(n) time, one scratch vector of n entries; evaluation O(log n) per point,
/// O(n + m) for m sorted points.
///
/// Preconditions of the constructor (checked, gapless::invalid_argument naming the index and
/// value otherwise): equal lengths, at least 2 knots, finite entries, strictly increasing t.
template <std::floating_point Real = double>
using cubic_spline = detail::hermite_interpolant<Real, detail::cubic_spline_rule<Real>>;

} // namespace gapless::interp
