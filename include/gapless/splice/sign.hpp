// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A sign: a take and the rows of it that are the sign itself — what every stage of splicing
/// takes and returns.

#include <concepts>
#include <utility>

#include "gapless/core/clip.hpp"

namespace gapless::splice {

/// A sign: a whole take and the rows [begin, end) of it that are the sign itself. The rows
/// outside are context (the movement from and back to rest) that a transition may read.
template <std::floating_point Real>
struct sign {
  clip<Real> take;
  index_type begin = 0;
  index_type end = 0;

  index_type frames() const noexcept { return end - begin; }
};

/// The whole take as the sign (no trimming).
template <std::floating_point Real>
sign<Real> whole_take(clip<Real> take) {
  const index_type n = take.frames();
  return {std::move(take), 0, n};
}

} // namespace gapless::splice
