// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Distances between markers over a clip: the mean distance of a pair and the markers nearest
/// to one.

#include <algorithm>
#include <cmath>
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
  const auto ax = c.channel_span(a, axis::x), ay = c.channel_span(a, axis::y), az = c.channel_span(a, axis::z);
  const auto bx = c.channel_span(b, axis::x), by = c.channel_span(b, axis::y), bz = c.channel_span(b, axis::z);
  double sum = 0;
  index_type n = 0;
  for (std::size_t r = 0; r < ax.size(); r += static_cast<std::size_t>(std::max<index_type>(step, 1))) {
    const double dx = double(ax[r] - bx[r]), dy = double(ay[r] - by[r]), dz = double(az[r] - bz[r]);
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (std::isnan(d)) continue; // either marker missing
    sum += d;
    ++n;
  }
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
