// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The gap map: where markers are missing, and a per-marker quality report like the one
/// Vicon Nexus shows in its trajectory quality tab.

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <span>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/point_role.hpp"

namespace gapless {

/// Where a gap sits in its marker's trajectory.
enum class gap_kind {
  interior, ///< valid samples on both sides
  leading,  ///< starts at row 0, valid samples after it
  trailing, ///< ends at the last row, valid samples before it
  whole     ///< the marker has no valid sample at all
};

constexpr const char* to_string(gap_kind k) noexcept {
  switch (k) {
  case gap_kind::interior: return "interior";
  case gap_kind::leading: return "leading";
  case gap_kind::trailing: return "trailing";
  case gap_kind::whole: return "whole";
  }
  return "interior";
}

/// A half-open run of rows [begin, end) in which a marker is missing.
struct gap {
  index_type begin = 0;
  index_type end = 0;
  gap_kind kind = gap_kind::interior;

  index_type size() const noexcept { return end - begin; }
  friend bool operator==(const gap&, const gap&) = default;
};

namespace detail {

/// True when any of the `Block` values at `p` is NaN; branch-free, so the compiler vectorises
/// it (v != v holds exactly for NaN under IEEE arithmetic).
template <class Real, int Block>
inline bool block_has_nan(const Real* p) noexcept {
  unsigned any = 0;
  for (int k = 0; k < Block; ++k) any |= static_cast<unsigned>(p[k] != p[k]);
  return any != 0;
}

/// Gaps of the rows of `channels` (all of one length): a row is missing when any channel is
/// NaN there. Runs of valid rows are skipped a block at a time with a vectorised NaN test,
/// so complete stretches cost a fraction of a nanosecond per row. Requires IEEE
/// semantics (no -ffast-math).
template <class Real, std::size_t K>
std::vector<gap> find_gaps_any(const std::array<std::span<const Real>, K>& channels) {
  const auto n = static_cast<index_type>(channels[0].size());
  const auto missing = [&](index_type r) {
    bool any = false;
    for (const auto& c : channels) any |= std::isnan(c[static_cast<std::size_t>(r)]);
    return any;
  };
  constexpr int block = 32;
  const auto block_has_gap = [&](index_type r) {
    for (const auto& c : channels)
      if (block_has_nan<Real, block>(c.data() + r)) return true;
    return false;
  };
  std::vector<gap> gaps;
  index_type r = 0;
  while (r < n) {
    while (r + block <= n && !block_has_gap(r)) r += block;
    while (r < n && !missing(r)) ++r;
    if (r == n) break;
    const index_type begin = r;
    while (r < n && missing(r)) ++r;
    gap_kind kind = gap_kind::interior;
    if (begin == 0 && r == n)
      kind = gap_kind::whole;
    else if (begin == 0)
      kind = gap_kind::leading;
    else if (r == n)
      kind = gap_kind::trailing;
    gaps.push_back({begin, r, kind});
  }
  return gaps;
}

} // namespace detail

/// Gaps (NaN runs) of one channel. O(n).
template <std::floating_point Real>
std::vector<gap> find_gaps(std::span<const Real> channel) {
  return detail::find_gaps_any<Real, 1>({channel});
}

/// Gaps of marker `m`: rows where any of its coordinates is NaN. O(frames).
template <std::floating_point Real>
std::vector<gap> find_gaps(const clip<Real>& c, index_type m) {
  return detail::find_gaps_any<Real, 3>({c.channel_span(m, axis::x), c.channel_span(m, axis::y), c.channel_span(m, axis::z)});
}

/// One row of the gap report.
struct marker_gap_summary {
  std::string marker;
  point_role role = point_role::marker; ///< markers and model outputs are listed apart by tools
  index_type gaps = 0;           ///< number of gaps of any kind
  index_type interior_gaps = 0;  ///< gaps with valid samples on both sides
  index_type missing_frames = 0; ///< frames in all gaps
  index_type longest_gap = 0;    ///< frames in the longest gap
  index_type valid_frames = 0;
};

/// Per-marker gap statistics of a clip, in marker order.
struct gap_report {
  index_type frames = 0;
  std::vector<marker_gap_summary> markers;

  index_type total_missing() const noexcept {
    index_type n = 0;
    for (const auto& m : markers) n += m.missing_frames;
    return n;
  }
  index_type total_gaps() const noexcept {
    index_type n = 0;
    for (const auto& m : markers) n += m.gaps;
    return n;
  }
  /// Fraction of marker-frames that are gaps.
  double missing_fraction() const noexcept {
    const double all = static_cast<double>(frames) * static_cast<double>(markers.size());
    return all > 0 ? static_cast<double>(total_missing()) / all : 0.0;
  }
};

/// The gap report of a clip. O(frames × markers).
template <std::floating_point Real>
gap_report report_gaps(const clip<Real>& c) {
  gap_report report;
  report.frames = c.frames();
  report.markers.reserve(static_cast<std::size_t>(c.markers()));
  for (index_type m = 0; m < c.markers(); ++m) {
    marker_gap_summary s;
    s.marker = c.marker_name(m);
    s.role = c.role(m);
    for (const gap& g : find_gaps(c, m)) {
      ++s.gaps;
      if (g.kind == gap_kind::interior) ++s.interior_gaps;
      s.missing_frames += g.size();
      s.longest_gap = std::max(s.longest_gap, g.size());
    }
    s.valid_frames = c.frames() - s.missing_frames;
    report.markers.push_back(std::move(s));
  }
  return report;
}

} // namespace gapless
