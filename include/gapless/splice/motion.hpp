// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What splicing measures on a take: the hands' speed and height, and the take cut into single
/// movements (speed minimum to speed minimum) from which durations and arch heights are
/// learned. Which markers are the hands and the trunk is `markers/hands.hpp`'s knowledge.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/detail/numbers.hpp"
#include "gapless/metrics/smoothness.hpp"

namespace gapless::splice {

namespace detail {

// The number text and median of notes and learned ratios (core/detail/numbers.hpp).
using gapless::detail::fixed;
using gapless::detail::median;

} // namespace detail

/// The hands' speed (mm/s) at every row: the fastest of `hands`, each by
/// `metrics::speed_profile` (central differences, one-sided at the ends), smoothed by a centred moving average over `smoothing_s` seconds
/// (an odd number of frames, at least 1). Rows where no hand is valid are NaN before
/// smoothing and are skipped by the average.
template <std::floating_point Real>
std::vector<double> hand_speed(const clip<Real>& c, const std::vector<index_type>& hands, double smoothing_s = 0.05) {
  const index_type n = c.frames();
  std::vector<double> raw(static_cast<std::size_t>(n), std::nan(""));
  if (n < 2) return raw;
  for (index_type m : hands) {
    const std::vector<double> v = metrics::speed_profile(c.marker(m), c.rate());
    for (std::size_t r = 0; r < raw.size(); ++r)
      if (std::isfinite(v[r]) && !(v[r] <= raw[r])) raw[r] = v[r];
  }
  const index_type half = std::max<index_type>(0, static_cast<index_type>(std::lround(smoothing_s * c.rate())) / 2);
  std::vector<double> out(raw.size(), std::nan(""));
  for (index_type r = 0; r < n; ++r) {
    double sum = 0;
    int count = 0;
    for (index_type k = std::max<index_type>(r - half, 0); k <= std::min<index_type>(r + half, n - 1); ++k)
      if (std::isfinite(raw[static_cast<std::size_t>(k)])) sum += raw[static_cast<std::size_t>(k)], ++count;
    if (count) out[static_cast<std::size_t>(r)] = sum / count;
  }
  return out;
}

/// The hands' height at every row: the highest of `hands` along `vertical_axis` (C3D labs use
/// +z); NaN where no hand is valid.
template <std::floating_point Real>
std::vector<double> hand_height(const clip<Real>& c, const std::vector<index_type>& hands,
                                axis vertical_axis = axis::z) {
  std::vector<double> out(static_cast<std::size_t>(c.frames()), std::nan(""));
  for (index_type r = 0; r < c.frames(); ++r)
    for (index_type m : hands) {
      const double h = double(c.data()(r, 3 * m + static_cast<int>(vertical_axis)));
      if (std::isfinite(h) && !(h <= out[static_cast<std::size_t>(r)])) out[static_cast<std::size_t>(r)] = h;
    }
  return out;
}

/// One movement of a hand between two speed minima: what duration models and arch heights
/// are learned from.
struct movement {
  index_type begin = 0, end = 0; ///< rows of the two speed minima
  double distance_mm = 0;        ///< straight-line distance the hand moved, begin to end
  double seconds = 0;            ///< (end − begin) / rate
  double arch_mm = 0;            ///< largest distance of the path from the straight line
  double peak_speed_mm_s = 0;
};

/// The take cut into movements of marker `hand`: between consecutive local minima of its
/// smoothed speed (`hand_speed` over `smoothing_s`) whose peak in between exceeds
/// `min_peak_mm_s` and whose straight distance is at least `min_distance_mm`. Shaking in
/// place (a peak below the threshold) does not split a movement. O(frames).
template <std::floating_point Real>
std::vector<movement> movements(const clip<Real>& c, index_type hand, double min_peak_mm_s = 100.0,
                                double min_distance_mm = 20.0, double smoothing_s = 0.05) {
  const std::vector<double> s = hand_speed(c, {hand}, smoothing_s);
  const index_type n = c.frames();
  // Valleys of the speed: a minimum, or a flat run of equal minima from `enter` to `leave`.
  // A movement runs from one valley's leave to the next valley's enter.
  auto at = [&](index_type r) { return std::isfinite(s[std::size_t(r)]) ? s[std::size_t(r)] : 0.0; };
  // The take's ends are valleys too: down to the first rise, and back from the last fall.
  index_type first_rise = 0, last_fall = std::max<index_type>(n - 1, 0);
  while (first_rise + 1 < n && at(first_rise + 1) <= at(first_rise)) ++first_rise;
  while (last_fall > first_rise && at(last_fall - 1) <= at(last_fall)) --last_fall;
  std::vector<std::pair<index_type, index_type>> valleys{{0, first_rise}};
  for (index_type r = first_rise + 1; r < last_fall; ++r) {
    if (!(at(r) < at(r - 1))) continue;
    index_type q = r;
    while (q + 1 < n && at(q + 1) == at(r)) ++q;
    if (q + 1 < n && at(q + 1) > at(r) && q < last_fall) valleys.emplace_back(r, q);
    r = q;
  }
  if (last_fall > first_rise) valleys.emplace_back(last_fall, n - 1);
  std::vector<movement> out;
  for (std::size_t i = 1; i < valleys.size(); ++i) {
    const index_type b = valleys[i - 1].second, e = valleys[i].first;
    double peak = 0;
    for (index_type r = b; r <= e; ++r)
      if (std::isfinite(s[std::size_t(r)])) peak = std::max(peak, s[std::size_t(r)]);
    if (peak < min_peak_mm_s) continue;
    const auto p0 = c.position(b, hand), p1 = c.position(e, hand);
    if (!p0.allFinite() || !p1.allFinite()) continue;
    movement mv{b, e, double((p1 - p0).norm()), double(e - b) / c.rate(), 0, peak};
    if (mv.distance_mm < min_distance_mm) continue;
    const auto chord = ((p1 - p0) / (p1 - p0).norm()).eval();
    for (index_type r = b; r <= e; ++r) {
      const auto p = c.position(r, hand);
      if (!p.allFinite()) continue;
      const auto off = (p - p0).eval();
      mv.arch_mm = std::max(mv.arch_mm, double((off - chord * off.dot(chord)).norm()));
    }
    out.push_back(mv);
  }
  return out;
}

} // namespace gapless::splice
