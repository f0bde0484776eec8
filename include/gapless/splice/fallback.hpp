// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// `with_fallback<P, F>`: policy P's transition, and where it makes no marker, policy F's.

#include <cmath>
#include <concepts>

#include "gapless/core/clip.hpp"
#include "gapless/splice/sign.hpp"
#include "gapless/splice/transition.hpp"

namespace gapless::splice {

/// Policy `primary`'s transition; every marker position (row, marker) it leaves NaN is
/// `fallback`'s, when the fallback makes it. For a policy that makes only some of the markers:
/// `in_rotation_space` makes those its skeleton carries, and a marker no segment carries
/// (a prop, a marker the template lacks) would otherwise be a gap in every transition.
/// Positions both leave NaN stay NaN. The fallback runs only when the primary left a position
/// NaN, so a primary that makes every marker costs nothing more. The name is the primary's.
template <class P, class F>
struct with_fallback {
  static constexpr const char* name = P::name;
  P primary{};
  F fallback{};

  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    auto out = primary.transition(a, b, frames);
    if (!out.hasNaN()) return out;
    const auto other = fallback.transition(a, b, frames);
    for (index_type m = 0; 3 * m + 2 < out.cols(); ++m)
      for (index_type r = 0; r < out.rows(); ++r) {
        const bool missing = !std::isfinite(out(r, 3 * m) + out(r, 3 * m + 1) + out(r, 3 * m + 2));
        const bool made = std::isfinite(other(r, 3 * m) + other(r, 3 * m + 1) + other(r, 3 * m + 2));
        if (missing && made) out.block(r, 3 * m, 1, 3) = other.block(r, 3 * m, 1, 3);
      }
    return out;
  }
};

} // namespace gapless::splice
