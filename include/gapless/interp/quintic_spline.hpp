// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The interpolating quintic spline (C⁴ piecewise quintic through the knots), built in the
/// B-spline basis by collocation and evaluated in piecewise-polynomial form.

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "gapless/core/error.hpp"
#include "gapless/interp/concepts.hpp"
#include "gapless/interp/cubic_spline.hpp" // the end-condition tags not_a_knot and natural
#include "gapless/interp/detail/knots.hpp"

namespace gapless::interp {
namespace detail {

/// Values and derivatives 0 … `orders` of the `degree + 1` B-splines that are non-zero on
/// knot span `span` (knots[span] ≤ u < knots[span + 1]), at u: `out[r][j]` is
/// D^r B_{span − degree + j}(u). Piegl & Tiller, The NURBS Book (1997), algorithm A2.3, built
/// on the Cox–de Boor recurrence (de Boor 1972). Needs knots[span] < knots[span + 1].
template <class Real, std::size_t degree>
void bspline_basis_derivatives(std::span<const Real> knots, std::size_t span, Real u, std::size_t orders,
                               std::array<std::array<Real, degree + 1>, degree + 1>& out) noexcept {
  constexpr std::size_t p = degree;
  std::array<std::array<Real, p + 1>, p + 1> ndu{}; // upper triangle: basis, lower: knot differences
  std::array<Real, p + 1> left{}, right{};
  ndu[0][0] = 1;
  for (std::size_t j = 1; j <= p; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    Real saved = 0;
    for (std::size_t r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const Real temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (std::size_t j = 0; j <= p; ++j) out[0][j] = ndu[j][p];

  std::array<std::array<Real, p + 1>, 2> a{};
  const int pi = static_cast<int>(p);
  for (int r = 0; r <= pi; ++r) {
    std::size_t s1 = 0, s2 = 1;
    a[0][0] = 1;
    for (int k = 1; k <= static_cast<int>(orders); ++k) {
      Real d = 0;
      const int rk = r - k, pk = pi - k;
      const auto at = [](int i) { return static_cast<std::size_t>(i); };
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[at(pk + 1)][at(rk)];
        d = a[s2][0] * ndu[at(rk)][at(pk)];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = r - 1 <= pk ? k - 1 : pi - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][at(j)] = (a[s1][at(j)] - a[s1][at(j - 1)]) / ndu[at(pk + 1)][at(rk + j)];
        d += a[s2][at(j)] * ndu[at(rk + j)][at(pk)];
      }
      if (r <= pk) {
        a[s2][at(k)] = -a[s1][at(k - 1)] / ndu[at(pk + 1)][at(r)];
        d += a[s2][at(k)] * ndu[at(r)][at(pk)];
      }
      out[at(k)][at(r)] = d;
      std::swap(s1, s2);
    }
  }
  Real factor = Real(pi);
  for (std::size_t k = 1; k <= orders; ++k) {
    for (std::size_t j = 0; j <= p; ++j) out[k][j] *= factor;
    factor *= Real(pi - static_cast<int>(k));
  }
}

/// D^r B_j at the left end of a knot span of the cardinal B-splines of `degree` (unit knots
/// 0, 1, …, 2·degree + 1, span `degree`): `bspline_basis_derivatives`' table there. Where the
/// knots around a span are evenly spaced by h, its table is this one with row r divided by
/// hʳ; for h = 1 (frame numbers as times) it is the same table bit for bit, since that
/// routine only ever sees differences of the knots.
template <class Real, std::size_t degree>
const std::array<std::array<Real, degree + 1>, degree + 1>& cardinal_basis_derivatives() noexcept {
  static const auto table = [] {
    std::array<Real, 2 * degree + 2> knots{};
    for (std::size_t i = 0; i < knots.size(); ++i) knots[i] = Real(i);
    std::array<std::array<Real, degree + 1>, degree + 1> out{};
    bspline_basis_derivatives<Real, degree>(std::span<const Real>(knots), degree, Real(degree), degree, out);
    return out;
  }();
  return table;
}

/// Solves the banded system A·y = b in place by Gaussian elimination with partial pivoting
/// (LAPACK `gbsv`'s algorithm, which SciPy's `make_interp_spline` calls). Row r of A is stored
/// at band[r·w + (c − r + lower)] for columns c ∈ [r − lower, r + upper + lower],
/// w = 2·lower + upper + 1 (the extra `lower` columns take the fill-in of row swaps).
/// Each row's last non-zero column is tracked (a swap moves it, an elimination widens it), and
/// only columns up to it are touched: the rest are exact zeros, whose products change nothing,
/// so the result is the same bit for bit as sweeping the whole band. `last` is scratch of n
/// entries. O(n·lower·(lower + upper)) at most. Returns false when a pivot column is exactly zero.
template <class Real>
bool banded_solve(std::size_t n, std::size_t lower, std::size_t upper, std::vector<Real>& band, std::vector<Real>& rhs,
                  std::vector<std::size_t>& last) noexcept {
  const std::size_t w = 2 * lower + upper + 1;
  const auto entry = [&](std::size_t r, std::size_t c) -> Real& { return band[r * w + (c + lower - r)]; };
  last.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    std::size_t c = std::min(n - 1, r + upper + lower);
    while (c > r && entry(r, c) == Real(0)) --c;
    last[r] = c;
  }
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t last_row = std::min(n - 1, j + lower);
    std::size_t pivot = j;
    for (std::size_t i = j + 1; i <= last_row; ++i)
      if (std::abs(entry(i, j)) > std::abs(entry(pivot, j))) pivot = i;
    if (entry(pivot, j) == Real(0)) return false;
    if (pivot != j) {
      for (std::size_t c = j; c <= std::max(last[pivot], last[j]); ++c) std::swap(entry(pivot, c), entry(j, c));
      std::swap(rhs[pivot], rhs[j]);
      std::swap(last[pivot], last[j]);
    }
    const Real inverse = Real(1) / entry(j, j);
    for (std::size_t i = j + 1; i <= last_row; ++i) {
      const Real factor = entry(i, j) * inverse;
      if (factor == Real(0)) continue;
      for (std::size_t c = j + 1; c <= last[j]; ++c) entry(i, c) -= factor * entry(j, c);
      last[i] = std::max(last[i], last[j]);
      rhs[i] -= factor * rhs[j];
    }
  }
  for (std::size_t i = n; i-- > 0;) {
    Real sum = rhs[i];
    for (std::size_t c = i + 1; c <= last[i]; ++c) sum -= entry(i, c) * rhs[c];
    rhs[i] = sum / entry(i, i);
  }
  return true;
}

} // namespace detail

/// The interpolating quintic spline s: s(tᵢ) = xᵢ, piecewise quintic and C⁴ at its
/// breakpoints, with one of two end conditions (see `options`):
/// - `not_a_knot` (default): SciPy 1.10 `make_interp_spline(t, x, k=5)`. The B-spline knots
///   are t₀ (6 times), t₃, …, tₙ₋₄, tₙ₋₁ (6 times): the first and last three data intervals
///   are each one quintic, so no end derivative is imposed. Needs n ≥ 6; with 6 knots it is
///   the quintic polynomial through them.
/// - `natural`: every data site is a knot and s''' = s'''' = 0 at both ends, the natural
///   spline of order 6 — the limit of Woltring's GCVSPL quintic smoothing spline (1986) at
///   zero smoothing, i.e. the minimiser of ∫ (s''')² among all interpolants. SciPy
///   `make_interp_spline(t, x, k=5, bc_type=([(3, 0), (4, 0)], [(3, 0), (4, 0)]))`. It bends
///   less than not-a-knot just outside the data, which makes it calmer across long gaps.
///
/// Construction: the collocation system Σⱼ cⱼ·Bⱼ(tᵢ) = xᵢ (plus the end rows) is banded with
/// at most 5 sub- and super-diagonals (de Boor, A Practical Guide to Splines, 2001, ch. XIII)
/// and is solved by banded Gaussian elimination with partial pivoting, O(n). Where the knots
/// are evenly spaced (eleven in a row around a span: a take's frames away from its gaps and
/// ends) the B-splines' values and derivatives are the cardinal ones, scaled, instead of a
/// Cox–de Boor recurrence per row and piece. The B-spline
/// form is then converted once to Taylor coefficients about each breakpoint, so evaluation
/// is a binary search plus one Horner sweep. Values at breakpoint knots are the data exactly.
/// Outside [t₀, tₙ₋₁] the end quintics are extended (SciPy `extrapolate=True`).
template <std::floating_point Real = double>
class quintic_spline {
public:
  using value_type = Real;
  /// The end condition, applied at both ends.
  using end_condition = std::variant<not_a_knot, natural>;
  /// Construction options: `quintic_spline<>(t, x, {.ends = natural{}})`.
  struct options {
    end_condition ends = not_a_knot{};
  };
  static constexpr std::size_t degree = 5;
  static constexpr std::size_t minimum_points = 6;
  /// How far a piece reaches, for gap filling (`fill::channelwise` builds the spline over a
  /// gap plus this many valid knots on each side). For evenly spaced knots a knot's influence
  /// on the interpolating quintic decays by the largest root of its Euler–Frobenius
  /// polynomial, ≈ 0.43 per knot (Schoenberg, Cardinal Spline Interpolation, 1973): beyond
  /// 48 knots it is below 1e-17 of the data (the fill tests check the windowed result
  /// against the spline over every valid frame).
  static constexpr std::size_t support_radius = 48;
  static constexpr const char* name = "quintic spline";

  /// Builds the spline through (t[i], x[i]). Preconditions (checked, gapless::invalid_argument
  /// naming the index and value otherwise): equal lengths, at least 6 knots, finite entries,
  /// strictly increasing t.
  quintic_spline(std::vector<Real> t, std::vector<Real> x, options opts = {}) : t_(std::move(t)), x_(std::move(x)) {
    detail::check_knots<Real>(name, t_, x_, minimum_points);
    build(std::holds_alternative<natural>(opts.ends));
  }

  Real operator()(Real v) const noexcept { return at(detail::find_piece<Real>(breaks_, v), v, derivative::value); }
  Real prime(Real v) const noexcept { return at(detail::find_piece<Real>(breaks_, v), v, derivative::first); }
  Real double_prime(Real v) const noexcept {
    return at(detail::find_piece<Real>(breaks_, v), v, derivative::second);
  }

  /// Evaluates the spline (or its derivative `d`) at sorted `points` into `out` (same size).
  /// O(n + m); unsorted points are still answered correctly, at O(log n) each.
  void evaluate(std::span<const Real> points, std::span<Real> out, derivative d = derivative::value) const noexcept {
    std::size_t piece = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      piece = detail::advance_piece<Real>(breaks_, piece, points[k]);
      out[k] = at(piece, points[k], d);
    }
  }

  std::span<const Real> knots() const noexcept { return t_; }
  std::span<const Real> values() const noexcept { return x_; }
  /// The polynomial pieces' ends b₀ < b₁ < … < b_P (a subset of the knots: all of them for
  /// `natural`, all but t₁, t₂, tₙ₋₃, tₙ₋₂ for `not_a_knot`).
  std::span<const Real> breakpoints() const noexcept { return breaks_; }
  /// Piece p is Σ_{r=0}^{5} coefficients()[6p + r]·(v − b_p)^r (SciPy `PPoly` form, ascending).
  std::span<const Real> coefficients() const noexcept { return coefficients_; }

private:
  using basis_table = std::array<std::array<Real, degree + 1>, degree + 1>;

  void build(bool natural_ends) {
    constexpr std::size_t k = degree;
    const std::size_t n = t_.size();
    // Knot vector: end knots with multiplicity k + 1, interior knots as the end condition says.
    const std::size_t first_interior = natural_ends ? 1 : (k - 1) / 2 + 1;
    const std::size_t coefficient_count = natural_ends ? n + k - 1 : n;
    std::vector<Real> knot_vector;
    knot_vector.reserve(coefficient_count + k + 1);
    knot_vector.insert(knot_vector.end(), k + 1, t_.front());
    for (std::size_t i = first_interior; i + first_interior < n; ++i) knot_vector.push_back(t_[i]);
    knot_vector.insert(knot_vector.end(), k + 1, t_.back());
    const std::span<const Real> knots_view(knot_vector);

    // Rows in order: (left end rows), interpolation at every site, (right end rows). Each row
    // touches the k + 1 columns span − k … span.
    struct row {
      std::size_t span, order;
      Real site, rhs;
    };
    std::vector<row> rows;
    rows.reserve(coefficient_count);
    const auto span_of = [&](Real u, std::size_t guess) {
      while (guess + 1 < coefficient_count && knot_vector[guess + 1] <= u) ++guess;
      return guess;
    };
    if (natural_ends) {
      rows.push_back({k, 3, t_.front(), Real(0)});
      rows.push_back({k, 4, t_.front(), Real(0)});
    }
    std::size_t span = k;
    for (std::size_t i = 0; i < n; ++i) {
      span = span_of(t_[i], span);
      rows.push_back({span, 0, t_[i], x_[i]});
    }
    if (natural_ends) {
      rows.push_back({coefficient_count - 1, 3, t_.back(), Real(0)});
      rows.push_back({coefficient_count - 1, 4, t_.back(), Real(0)});
    }

    std::size_t lower = 0, upper = 0;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const std::size_t first_column = rows[r].span - k;
      if (r > first_column) lower = std::max(lower, r - first_column);
      if (rows[r].span > r) upper = std::max(upper, rows[r].span - r);
    }
    const std::size_t width = 2 * lower + upper + 1;
    std::vector<Real> band(rows.size() * width, Real(0));
    std::vector<Real> solution(rows.size());
    basis_table basis{};
    // Where the knots around a span are evenly spaced (the interior of a take's frames), the
    // basis there is the cardinal one, scaled: no Cox–de Boor recurrence per row and piece.
    const auto& cardinal = detail::cardinal_basis_derivatives<Real, k>();
    const auto even_step = [&](std::size_t l) -> Real { // h when knots l − k … l + k + 1 are evenly spaced, else 0
      if (l < k || l + k + 1 >= knot_vector.size()) return Real(0);
      const Real h = knot_vector[l + 1] - knot_vector[l];
      for (std::size_t i = l - k; i <= l + k; ++i)
        if (knot_vector[i + 1] - knot_vector[i] != h) return Real(0);
      return h;
    };
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const bool cardinal_row = rows[r].order == 0 && rows[r].site == knot_vector[rows[r].span] && even_step(rows[r].span) > 0;
      if (!cardinal_row)
        detail::bspline_basis_derivatives<Real, k>(knots_view, rows[r].span, rows[r].site, rows[r].order, basis);
      const auto& values = cardinal_row ? cardinal[0] : basis[rows[r].order];
      for (std::size_t j = 0; j <= k; ++j) {
        const std::size_t column = rows[r].span - k + j;
        band[r * width + (column + lower - r)] = values[j];
      }
      solution[r] = rows[r].rhs;
    }
    std::vector<std::size_t> last_columns;
    if (!detail::banded_solve<Real>(rows.size(), lower, upper, band, solution, last_columns))
      gapless::detail::fail(std::string(name) + ": the collocation system is singular for these " +
                            std::to_string(n) + " knots");

    // Taylor coefficients of each non-empty knot span about its left end.
    breaks_.clear();
    coefficients_.clear();
    breaks_.reserve(n);
    coefficients_.reserve((n - 1) * (k + 1));
    std::size_t data_index = 0;
    for (std::size_t l = k; l < coefficient_count; ++l) {
      const Real left = knot_vector[l];
      if (!(left < knot_vector[l + 1])) continue;
      if (const Real h = even_step(l); h > 0) {
        Real scale = 1;
        for (std::size_t order = 0; order <= k; ++order, scale /= h)
          for (std::size_t j = 0; j <= k; ++j) basis[order][j] = cardinal[order][j] * scale;
      } else {
        detail::bspline_basis_derivatives<Real, k>(knots_view, l, left, k, basis);
      }
      Real factorial = 1;
      for (std::size_t order = 0; order <= k; ++order) {
        if (order > 1) factorial *= Real(order);
        Real sum = 0;
        for (std::size_t j = 0; j <= k; ++j) sum += basis[order][j] * solution[l - k + j];
        coefficients_.push_back(sum / factorial);
      }
      while (t_[data_index] < left) ++data_index;
      coefficients_[coefficients_.size() - (k + 1)] = x_[data_index]; // the interpolation condition
      breaks_.push_back(left);
    }
    breaks_.push_back(t_.back());
  }

  Real at(std::size_t piece, Real v, derivative d) const noexcept {
    const Real* c = coefficients_.data() + piece * (degree + 1);
    const Real s = v - breaks_[piece];
    switch (d) {
    case derivative::value:
      if (v == breaks_.back()) return x_.back();
      return c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
    case derivative::first:
      return c[1] + s * (Real(2) * c[2] + s * (Real(3) * c[3] + s * (Real(4) * c[4] + s * Real(5) * c[5])));
    case derivative::second:
      return Real(2) * c[2] + s * (Real(6) * c[3] + s * (Real(12) * c[4] + s * Real(20) * c[5]));
    }
    return Real(0);
  }

  std::vector<Real> t_, x_;
  std::vector<Real> breaks_;       // piece ends, P + 1 entries
  std::vector<Real> coefficients_; // 6 per piece, ascending powers of (v − b_p)
};

} // namespace gapless::interp
