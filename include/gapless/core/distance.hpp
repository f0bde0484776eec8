// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Distances between markers over a clip: the mean distance of a pair and the markers nearest
/// to one.

#include <algorithm>
#include <concepts>
#include <optional>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"

namespace gapless {

/// The mean distance (mm) between markers a and b over the rows where both are valid, looking
/// at every `step`-th row; nullopt when they are never valid together there.
template <std::floating_point Real>
std::optional<double> mean_distance(const clip<Real>& c, index_type a, index_type b, index_type step = 1) {
  double sum = 0;
  index_type n = 0;
  for (index_type r = 0; r < c.frames(); r += std::max<index_type>(step, 1))
    if (!c.is_gap(r, a) && !c.is_gap(r, b)) sum += double((c.position(r, a) - c.position(r, b)).norm()), ++n;
  if (n == 0) return std::nullopt;
  return sum / double(n);
}

/// The other markers in order of their `mean_distance` to m (nearest first), leaving out those
/// never valid together with m.
template <std::floating_point Real>
std::vector<index_type> nearest_markers(const clip<Real>& c, index_type m, index_type step = 1) {
  std::vector<std::pair<double, index_type>> by_distance;
  for (index_type j = 0; j < c.markers(); ++j)
    if (j != m)
      if (const auto d = mean_distance(c, m, j, step)) by_distance.emplace_back(*d, j);
  std::sort(by_distance.begin(), by_distance.end());
  std::vector<index_type> out;
  out.reserve(by_distance.size());
  for (const auto& [d, j] : by_distance) out.push_back(j);
  return out;
}

} // namespace gapless
