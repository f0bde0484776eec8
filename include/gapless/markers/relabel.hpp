// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Label repair: markers whose labels were exchanged by the tracker over a stretch of frames
/// (swaps), and a label that jumped onto another marker's place (jumps), found from the
/// continuity of the trajectories and corrected, every change reported.
///
/// The thesis (§3.2.3) met both errors — a marker mistaken for another and a marker misplaced
/// — and corrected them by scrubbing through the recording and relabelling by hand. The
/// continuity test here (constant-velocity prediction from the two rows before) follows no
/// published method.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/detail/numbers.hpp"
#include "gapless/core/result.hpp"
#include "gapless/core/error.hpp"

namespace gapless::markers {

/// Thresholds of `repair_labels`. The defaults are conservative: a recording without label
/// errors comes back unchanged (tested on the real recordings).
struct relabel_options {
  /// Pairs of markers considered: median distance at most this (mm).
  double max_pair_distance_mm = 600;
  /// A swap at row s: the two labels' positions fit the other label's constant-velocity
  /// prediction (from rows s−2, s−1) at most `swap_ratio` × as badly as their own.
  double swap_ratio = 0.2;
  /// ... and their own prediction misses by at least max(`min_jump_mm`, `noise_factor` × the
  /// pair's typical prediction miss) in sum.
  double min_jump_mm = 8;
  double noise_factor = 5;
  /// A jump: a label within `duplicate_fraction` × the pair's median distance (and within
  /// `duplicate_mm`) of another marker, where its own prediction misses by `min_jump_mm`.
  double duplicate_fraction = 0.15;
  double duplicate_mm = 4;
};

/// One correction.
struct label_change {
  enum class kind {
    swap, ///< `marker` and `other` exchanged over [begin, end)
    jump  ///< `marker` sat on `other` over [begin, end): removed (now a gap, to be filled)
  };
  kind what = kind::swap;
  std::string marker, other;
  index_type marker_index = 0, other_index = 0;
  index_type begin = 0, end = 0;
};

/// What `repair_labels` did: every swap and jump it repaired, in frame order.
struct relabel_report {
  std::vector<label_change> changes;
};

/// The repaired clip (`.clip`) and its report (`.report`): the shape every clip stage returns
/// (core/result.hpp).
template <std::floating_point Real>
using relabel_result = gapless::result<Real, relabel_report>;

namespace detail {

/// Constant-velocity prediction miss of marker m at row r (needs r−2, r−1, r valid), or −1.
template <class Real>
double prediction_miss(const clip<Real>& c, index_type m, index_type r, const typename clip<Real>::point& at) {
  if (r < 2 || c.is_gap(r - 1, m) || c.is_gap(r - 2, m)) return -1;
  return double((at - (Real(2) * c.position(r - 1, m) - c.position(r - 2, m))).norm());
}

/// The median of `v` (gapless::detail::median), 0 for none.
inline double median_of(std::vector<double> v) {
  const double m = gapless::detail::median(std::move(v));
  return std::isfinite(m) ? m : 0;
}

} // namespace detail

/// Finds and corrects label swaps and jumps in `raw` (see `relabel_options`).
///
/// Swaps: for every pair of nearby markers, a row where exchanging the two labels explains the
/// new positions far better than keeping them (constant-velocity prediction from the two rows
/// before) is a swap event; the labels are exchanged from each odd event to the next even one
/// (or to the end of the pair's shared valid run). Swaps are found one pair at a time on the
/// data as corrected so far, strongest events first. Jumps: rows where a label sits on another
/// marker (a duplicate) and its own trajectory breaks there are made gaps. Only positions
/// (markers, virtual markers) are paired: model outputs (angles, moments, ...) are left alone.
template <std::floating_point Real>
relabel_result<Real> repair_labels(const clip<Real>& raw, const relabel_options& o = {}) {
  gapless::detail::expects(o.swap_ratio > 0 && o.swap_ratio < 1 && o.min_jump_mm > 0 && o.noise_factor > 0, [&] {
    return "repair_labels: expected 0 < swap_ratio < 1, min_jump_mm > 0 and noise_factor > 0";
  });
  relabel_result<Real> result{raw, {}};
  clip<Real>& c = result.clip;
  const index_type n = c.frames(), markers = c.markers();
  using point = typename clip<Real>::point;

  // Typical prediction miss per marker (median over its rows), and pairs worth checking.
  std::vector<double> typical(static_cast<std::size_t>(markers), 0.0);
  for (index_type m = 0; m < markers; ++m) {
    std::vector<double> miss;
    for (index_type r = 2; r < n; r += std::max<index_type>(1, n / 2000))
      if (!c.is_gap(r, m))
        if (const double e = detail::prediction_miss(c, m, r, c.position(r, m)); e >= 0) miss.push_back(e);
    typical[std::size_t(m)] = detail::median_of(std::move(miss));
  }
  struct pair_info {
    index_type a, b;
    double median_distance;
  };
  std::vector<pair_info> pairs;
  for (index_type a = 0; a < markers; ++a)
    for (index_type b = a + 1; b < markers; ++b) {
      if (!c.is_position(a) || !c.is_position(b)) continue; // model outputs have no labels to swap
      std::vector<double> d;
      for (index_type r = 0; r < n; r += std::max<index_type>(1, n / 500))
        if (!c.is_gap(r, a) && !c.is_gap(r, b)) d.push_back(double((c.position(r, a) - c.position(r, b)).norm()));
      if (d.size() < 3) continue;
      const double med = detail::median_of(std::move(d));
      if (med <= o.max_pair_distance_mm) pairs.push_back({a, b, med});
    }

  // Swaps, pair by pair.
  for (const auto& p : pairs) {
    const double threshold = std::max(o.min_jump_mm, o.noise_factor * (typical[std::size_t(p.a)] + typical[std::size_t(p.b)]));
    std::vector<index_type> events;
    for (index_type r = 2; r < n; ++r) {
      if (c.is_gap(r, p.a) || c.is_gap(r, p.b)) continue;
      const point at_a = c.position(r, p.a), at_b = c.position(r, p.b);
      const double keep_a = detail::prediction_miss(c, p.a, r, at_a), keep_b = detail::prediction_miss(c, p.b, r, at_b);
      if (keep_a < 0 || keep_b < 0) continue;
      // Both labels must break (a label jumping onto the other is a jump, not a swap), and the
      // two must be apart (labels of one marker seen twice cannot be told apart).
      const double keep = keep_a + keep_b;
      if (keep < threshold || std::min(keep_a, keep_b) < 0.25 * threshold) continue;
      if (double((at_a - at_b).norm()) < 0.5 * o.min_jump_mm) continue;
      const double swap_a = detail::prediction_miss(c, p.a, r, at_b), swap_b = detail::prediction_miss(c, p.b, r, at_a);
      if (swap_a + swap_b <= o.swap_ratio * keep && std::max(swap_a, swap_b) <= o.swap_ratio * std::min(keep_a, keep_b) * 2)
        events.push_back(r);
    }
    if (events.empty()) continue;
    // Exchange from each odd event to the next (or to the end of the run both are valid in).
    for (std::size_t k = 0; k < events.size(); k += 2) {
      const index_type begin = events[k];
      index_type end = k + 1 < events.size() ? events[k + 1] : n;
      for (index_type r = begin; r < end; ++r)
        if (c.is_gap(r, p.a) && c.is_gap(r, p.b)) {
          end = r;
          break;
        }
      for (index_type r = begin; r < end; ++r) {
        const point pa = c.position(r, p.a), pb = c.position(r, p.b);
        c.set_position(r, p.a, pb);
        c.set_position(r, p.b, pa);
      }
      result.report.changes.push_back({label_change::kind::swap, c.marker_name(p.a), c.marker_name(p.b), p.a, p.b, begin, end});
    }
  }

  // Jumps: a label on top of another marker, where its own trajectory breaks.
  for (const auto& p : pairs) {
    const double close = std::min(o.duplicate_mm, o.duplicate_fraction * p.median_distance);
    if (p.median_distance < 3 * o.duplicate_mm) continue; // two labels of one marker: never apart
    for (index_type r = 2; r < n; ++r) {
      if (c.is_gap(r, p.a) || c.is_gap(r, p.b)) continue;
      if (double((c.position(r, p.a) - c.position(r, p.b)).norm()) > close) continue;
      // Which of the two jumped: the one whose own prediction misses.
      const double miss_a = detail::prediction_miss(c, p.a, r, c.position(r, p.a));
      const double miss_b = detail::prediction_miss(c, p.b, r, c.position(r, p.b));
      const index_type jumper = miss_a >= miss_b ? p.a : p.b, host = jumper == p.a ? p.b : p.a;
      if (std::max(miss_a, miss_b) < o.min_jump_mm) continue;
      index_type end = r;
      while (end < n && !c.is_gap(end, jumper) && !c.is_gap(end, host) &&
             double((c.position(end, jumper) - c.position(end, host)).norm()) <= close)
        ++end;
      for (index_type q = r; q < end; ++q) c.set_gap(q, jumper);
      result.report.changes.push_back({label_change::kind::jump, c.marker_name(jumper), c.marker_name(host), jumper, host, r, end});
      r = end;
    }
  }
  std::sort(result.report.changes.begin(), result.report.changes.end(), [](const label_change& x, const label_change& y) {
    return x.begin != y.begin ? x.begin < y.begin : x.marker_index < y.marker_index;
  });
  return result;
}

} // namespace gapless::markers
