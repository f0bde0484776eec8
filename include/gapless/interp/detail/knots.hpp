// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Knot validation shared by every interpolant.

#include <cmath>
#include <cstddef>
#include <span>
#include <sstream>
#include <string>

#include "gapless/core/error.hpp"

namespace gapless::interp::detail {

template <class Real>
std::string number(Real v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/// Checks that `t` and `x` have the same length, at least `minimum` entries, that every
/// entry is finite and that `t` is strictly increasing. The message names the method, the
/// index and the value that broke the rule.
template <class Real>
void check_knots(const char* method, std::span<const Real> t, std::span<const Real> x, std::size_t minimum) {
  using gapless::detail::fail;
  if (t.size() != x.size())
    fail(std::string(method) + ": " + std::to_string(t.size()) + " knots but " + std::to_string(x.size()) +
         " values; expected the same number");
  if (t.size() < minimum)
    fail(std::string(method) + ": needs at least " + std::to_string(minimum) + " knots, got " +
         std::to_string(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]))
      fail(std::string(method) + ": knot t[" + std::to_string(i) + "] = " + number(t[i]) + " is not finite");
    if (!std::isfinite(x[i]))
      fail(std::string(method) + ": value x[" + std::to_string(i) + "] = " + number(x[i]) + " at t = " +
           number(t[i]) + " is not finite");
    if (i > 0 && !(t[i] > t[i - 1]))
      fail(std::string(method) + ": knots must be strictly increasing, but t[" + std::to_string(i) +
           "] = " + number(t[i]) + " follows t[" + std::to_string(i - 1) + "] = " + number(t[i - 1]));
  }
}

/// Index i of the piece [t[i], t[i+1]] that holds `v`, clamped to [0, n-2] so that points
/// outside the knots use the end pieces. O(log n).
template <class Real>
std::size_t find_piece(std::span<const Real> t, Real v) noexcept {
  std::size_t lo = 0, hi = t.size() - 1; // invariant: answer in [lo, hi)
  if (v <= t[0]) return 0;
  if (v >= t[hi]) return hi - 1;
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (t[mid] <= v)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

/// Advances a piece index monotonically for sorted batch evaluation: amortised O(1).
template <class Real>
std::size_t advance_piece(std::span<const Real> t, std::size_t piece, Real v) noexcept {
  const std::size_t last = t.size() - 2;
  if (v < t[piece]) return find_piece(t, v); // unsorted input still gives the right answer
  while (piece < last && v >= t[piece + 1]) ++piece;
  return piece;
}

} // namespace gapless::interp::detail
