// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Plausibility of fills: every filled gap checked against what the recording itself shows
/// of that marker — its speed, its acceleration, how far it ever moves in the time of an edge
/// gap, and the distances to the markers it moves rigidly with. Every `fill_gaps` runs it
/// (`fill_options::plausibility`); a fill that fails is left as a gap and reported with the
/// numbers, or kept and flagged on request. See docs/reference/fill_plausibility.md.
///
/// The rigid-neighbour test is the distance constraint of M. Tits's MocapRecovery (2018,
/// github.com/numediart/MocapRecovery): a recovered marker must keep its distance to each
/// neighbour inside the interval the recording shows (there a confidence interval of the
/// distance). MocapRecovery moves a recovery back to the interval's limit; here a fill outside
/// its band is refused. The speed, acceleration and reach limits follow no published method.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/detail/numbers.hpp"
#include "gapless/core/error.hpp"
#include "gapless/core/gaps.hpp"
#include "gapless/fill/report.hpp"

namespace gapless::fill {

/// What a fill must respect. Limits come from the marker's own valid data: the larger of a high
/// quantile of its speed (and acceleration) times a margin and the largest it ever showed, plus
/// an allowance so that a marker that hardly moves may still be filled by a gentle path (and a
/// rare true peak, a club's impact, is not refused); an edge fill may not go farther from its one boundary
/// than the marker ever moved in the same number of frames (plus `slack_mm`); and a marker
/// whose distance to another stays within a narrow band wherever both are seen (a rigid
/// neighbour: same segment or cluster) must stay within that band, widened by `slack_mm`, at
/// every filled frame where the neighbour has a position (measured or filled).
struct plausibility_options {
  /// Check fills at all. Off, `fill_gaps` reports what the method did, unchecked.
  bool check = true;
  /// Keep fills that fail and flag them (`gap_record::implausibility`) instead of leaving the
  /// gap NaN with outcome `implausible`.
  bool keep_implausible = false;
  /// Quantile of the marker's valid frame-to-frame speeds (and accelerations) that sets the limit.
  double quantile = 0.995;
  /// A fill may move up to max(`speed_margin` × that quantile, the fastest seen) plus this
  /// allowance (mm/s).
  double speed_margin = 2.0;
  double speed_allowance_mm_s = 200.0;
  /// Accelerations are measured over ±`acceleration_window_s` (50 ms), so that the kink where a
  /// linear fill meets the data is judged as a body would have to make it, and compared with
  /// max(`acceleration_margin` × the quantile of the marker's own, its largest) plus this
  /// allowance (mm/s²).
  double acceleration_window_s = 0.05;
  double acceleration_margin = 3.0;
  double acceleration_allowance_mm_s2 = 5000.0;
  /// A neighbour is rigid when, over the rows where both are seen, its distance's 1st–99th
  /// percentile range is at most `rigid_range_fraction` of the median distance or
  /// `rigid_range_mm`, whichever is larger, over at least `min_common_frames` rows.
  double rigid_range_fraction = 0.1;
  double rigid_range_mm = 5.0;
  index_type min_common_frames = 50;
  /// ... and only where m moves: the box its positions span over those rows has a diagonal of
  /// at least this (and 10 × the band's width). Markers seen together only at rest say nothing.
  double rigid_min_travel_mm = 100.0;
  /// Tolerance around the smallest and largest distance seen to a rigid neighbour — the
  /// largest of `slack_mm`, the band's width and `rigid_slack_fraction` of the distance — and
  /// added to the edge-gap reach (mm). The distance-relative part is generous on purpose: a
  /// marker is often hidden exactly when its segment takes an unusual pose (a finger marker
  /// while the wrist flexes), so the band seen elsewhere is not the whole truth; the check is
  /// there to catch fills that leave the body, not a few centimetres of pose.
  double slack_mm = 15.0;
  double rigid_slack_fraction = 0.5;
};

namespace detail {

/// Quantile q of `v` (nearest rank on a sorted copy; `v` is reordered). 0 when empty.
inline double quantile_of(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * double(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

using gapless::detail::fixed;

template <class Real>
bool row_valid(const clip<Real>& c, index_type r, index_type m) {
  return !c.is_gap(r, m);
}

template <class Real>
Eigen::Vector3d position(const clip<Real>& c, index_type r, index_type m) {
  return c.position(r, m).template cast<double>();
}

template <class Real>
double distance(const clip<Real>& a, index_type ra, index_type ma, const clip<Real>& b, index_type rb, index_type mb) {
  return (position(a, ra, ma) - position(b, rb, mb)).norm();
}

/// |x(r + k) − 2 x(r) + x(r − k)| of marker m, in mm.
template <class Real>
double second_difference(const clip<Real>& c, index_type r, index_type k, index_type m) {
  return (position(c, r + k, m) - 2 * position(c, r, m) + position(c, r - k, m)).norm();
}

/// What one marker's valid data shows: its speed and acceleration limits, and its rigid
/// neighbours with their distance bands.
struct marker_evidence {
  double speed_quantile = 0, max_speed = 0, speed_limit = 0;                       // mm/s
  double acceleration_quantile = 0, max_acceleration = 0, acceleration_limit = 0;  // mm/s²
  index_type acceleration_step = 1;                                                // rows
  struct neighbour {
    index_type marker;
    double low, high, width; // smallest and largest distance seen, and the 1st–99th percentile range, mm
  };
  std::vector<neighbour> rigid;
};

template <class Real>
marker_evidence evidence_of(const clip<Real>& raw, index_type m, const plausibility_options& o) {
  marker_evidence e;
  const index_type n = raw.frames();
  const double rate = raw.rate();
  std::vector<double> values;
  for (index_type r = 0; r + 1 < n; ++r)
    if (row_valid(raw, r, m) && row_valid(raw, r + 1, m)) values.push_back(distance(raw, r, m, raw, r + 1, m) * rate);
  for (double v : values) e.max_speed = std::max(e.max_speed, v);
  e.speed_quantile = quantile_of(values, o.quantile);
  e.speed_limit = std::max(o.speed_margin * e.speed_quantile, e.max_speed) + o.speed_allowance_mm_s;

  const index_type k = e.acceleration_step = std::max<index_type>(1, static_cast<index_type>(std::lround(o.acceleration_window_s * rate)));
  const double scale = rate * rate / double(k * k);
  values.clear();
  for (index_type r = k; r + k < n; ++r)
    if (row_valid(raw, r - k, m) && row_valid(raw, r, m) && row_valid(raw, r + k, m))
      values.push_back(second_difference(raw, r, k, m) * scale);
  for (double a : values) e.max_acceleration = std::max(e.max_acceleration, a);
  e.acceleration_quantile = quantile_of(values, o.quantile);
  e.acceleration_limit =
      std::max(o.acceleration_margin * e.acceleration_quantile, e.max_acceleration) + o.acceleration_allowance_mm_s2;

  // Rigid neighbours, from up to ~1000 evenly spaced rows.
  const index_type step = std::max<index_type>(1, n / 1000);
  const index_type min_common = std::min<index_type>(o.min_common_frames, std::max<index_type>(1, n / step / 2));
  for (index_type j = 0; j < raw.markers(); ++j) {
    if (j == m) continue;
    values.clear();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (index_type r = 0; r < n; r += step)
      if (row_valid(raw, r, m) && row_valid(raw, r, j)) {
        values.push_back(distance(raw, r, m, raw, r, j));
        lo = lo.cwiseMin(position(raw, r, m));
        hi = hi.cwiseMax(position(raw, r, m));
      }
    if (static_cast<index_type>(values.size()) < min_common) continue;
    const double p01 = quantile_of(values, 0.01), p99 = quantile_of(values, 0.99), median = quantile_of(values, 0.5);
    // Evidence of rigidity only where m moved: two markers both at rest keep any distance.
    const double travel = (hi - lo).norm();
    if (travel < std::max(o.rigid_min_travel_mm, 10 * (p99 - p01))) continue;
    if (p99 - p01 <= std::max(o.rigid_range_fraction * median, o.rigid_range_mm))
      e.rigid.push_back({j, *std::min_element(values.begin(), values.end()), *std::max_element(values.begin(), values.end()),
                         p99 - p01});
  }
  return e;
}

/// The distance test of `rigid_neighbours`: at every row of gap `g` where a rigid neighbour of
/// m has a position — measured (`filled_neighbours` false) or itself filled (true) — m's fill
/// must keep the distance within the neighbour's band.
template <class Real>
std::optional<std::string> rigid_violation(const clip<Real>& raw, const clip<Real>& filled, index_type m, const gap& g,
                                           const marker_evidence& e, const plausibility_options& o, bool filled_neighbours) {
  for (const auto& nb : e.rigid) {
    const double slack = std::max({o.slack_mm, nb.width, nb.high - nb.low, o.rigid_slack_fraction * 0.5 * (nb.low + nb.high)});
    const double low = nb.low - slack, high = nb.high + slack;
    for (index_type r = g.begin; r < g.end; ++r) {
      if (!row_valid(filled, r, m) || !row_valid(filled, r, nb.marker) || row_valid(raw, r, nb.marker) == filled_neighbours)
        continue;
      const double d = distance(filled, r, m, filled, r, nb.marker);
      if (!(d >= low && d <= high))
        return "would be " + fixed(d, 0) + " mm from " + raw.marker_name(nb.marker) + (filled_neighbours ? " (itself filled)" : "") +
               " at frame " + std::to_string(raw.frame_number(r)) + "; where both are seen they stay " + fixed(nb.low, 0) +
               "–" + fixed(nb.high, 0) + " mm apart";
    }
  }
  return std::nullopt;
}

/// Why the fill of gap `g` of marker m (in `filled`) is implausible against m's own data and
/// its measured rigid neighbours, or nothing.
template <class Real>
std::optional<std::string> implausibility(const clip<Real>& raw, const clip<Real>& filled, index_type m, const gap& g,
                                          const marker_evidence& e, const plausibility_options& o) {
  const index_type n = raw.frames();
  const double rate = raw.rate();
  const auto frame = [&](index_type r) { return std::to_string(raw.frame_number(r)); };
  const auto m_s = [](double mm_s) { return fixed(mm_s / 1000.0, 2) + " m/s"; };
  // Speed over the gap and its boundary steps.
  const index_type lo = std::max<index_type>(g.begin - 1, 0), hi = std::min<index_type>(g.end, n - 1);
  double fastest = 0;
  index_type fastest_row = g.begin;
  for (index_type r = lo; r < hi; ++r) {
    if (!row_valid(filled, r, m) || !row_valid(filled, r + 1, m)) continue;
    const double v = distance(filled, r, m, filled, r + 1, m) * rate;
    if (!(v <= fastest)) fastest = v, fastest_row = r;
  }
  if (!(fastest <= e.speed_limit))
    return "would move at " + m_s(fastest) + " at frame " + frame(fastest_row) + "; the marker never exceeds " +
           m_s(e.max_speed) + " where it is seen (" + fixed(100 * o.quantile, 1) + " % of its frames below " +
           m_s(e.speed_quantile) + "; limit " + m_s(e.speed_limit) + ")";
  // Acceleration over ±k rows around every filled row.
  const index_type k = e.acceleration_step;
  const double scale = rate * rate / double(k * k);
  double hardest = 0;
  index_type hardest_row = g.begin;
  for (index_type r = std::max<index_type>(g.begin - k, k); r < std::min<index_type>(g.end + k, n - k); ++r) {
    if (!row_valid(filled, r - k, m) || !row_valid(filled, r, m) || !row_valid(filled, r + k, m)) continue;
    const double a = second_difference(filled, r, k, m) * scale;
    if (!(a <= hardest)) hardest = a, hardest_row = r;
  }
  if (!(hardest <= e.acceleration_limit))
    return "would accelerate at " + fixed(hardest / 1000.0, 1) + " m/s² at frame " + frame(hardest_row) +
           "; the marker never exceeds " + fixed(e.max_acceleration / 1000.0, 1) + " m/s² where it is seen (" +
           fixed(100 * o.quantile, 1) + " % of its frames below " + fixed(e.acceleration_quantile / 1000.0, 1) +
           " m/s²; limit " + fixed(e.acceleration_limit / 1000.0, 1) + " m/s²)";
  // An edge gap: never farther from its boundary than the marker ever moved in that time.
  if (g.kind != gap_kind::interior && g.kind != gap_kind::whole) {
    const index_type boundary = g.kind == gap_kind::leading ? g.end : g.begin - 1;
    for (index_type span = g.size(); span >= 1; span /= 2) {
      const index_type r = g.kind == gap_kind::leading ? boundary - span : boundary + span;
      if (r < 0 || r >= n || !row_valid(filled, r, m)) continue;
      const double reach = distance(filled, r, m, filled, boundary, m);
      double most = 0;
      for (index_type a = 0; a + span < n; ++a)
        if (row_valid(raw, a, m) && row_valid(raw, a + span, m)) most = std::max(most, distance(raw, a, m, raw, a + span, m));
      if (!(reach <= most + o.slack_mm))
        return "would be " + fixed(reach, 0) + " mm from its last seen position " + std::to_string(span) +
               " frames away (frame " + frame(r) + "); the marker never moves more than " + fixed(most, 0) +
               " mm in " + std::to_string(span) + " frames";
    }
  }
  return rigid_violation(raw, filled, m, g, e, o, false);
}

} // namespace detail

/// Checks every filled gap of `result` (a fill of `raw`) and leaves those that fail as gaps
/// (outcome `implausible`), or keeps and flags them under `keep_implausible`. The reason, with
/// the numbers, goes into `gap_record::implausibility`. Valid samples are never touched.
/// `fill_gaps` calls this for every method; call it yourself after a filler of your own.
/// Complexity: O(frames) per filled marker, plus O(1000 × markers) to find its rigid neighbours.
template <std::floating_point Real>
void check_plausibility(const clip<Real>& raw, fill_result<Real>& result, const plausibility_options& o = {}) {
  if (!o.check) return;
  gapless::detail::expects(o.quantile > 0 && o.quantile <= 1 && o.speed_margin > 0 && o.acceleration_margin > 0 &&
                               o.acceleration_window_s >= 0 && o.slack_mm >= 0 && o.rigid_range_fraction >= 0 &&
                               o.rigid_range_mm >= 0 && o.speed_allowance_mm_s >= 0 &&
                               o.acceleration_allowance_mm_s2 >= 0,
                           [] { return std::string("plausibility_options: quantile must be in (0, 1], margins above 0, "
                                                   "windows, ranges, limits and slack at least 0"); });
  gapless::detail::expects(raw.frames() == result.clip.frames() && raw.markers() == result.clip.markers(), [] {
    return std::string("check_plausibility: the filled clip does not have the raw clip's shape");
  });
  // Pass 1: each fill against its marker's own data and its measured rigid neighbours.
  // Pass 2: the fills that passed, against rigid neighbours that were filled too and passed
  // (a whole cluster filled, its markers drifting apart): both of a disagreeing pair fail.
  std::vector<std::pair<std::size_t, std::string>> failed;
  std::vector<std::size_t> passed;
  std::vector<detail::marker_evidence> evidence(static_cast<std::size_t>(raw.markers()));
  std::vector<bool> known(static_cast<std::size_t>(raw.markers()), false);
  const auto evidence_for = [&](index_type m) -> const detail::marker_evidence& {
    if (!known[static_cast<std::size_t>(m)]) evidence[static_cast<std::size_t>(m)] = detail::evidence_of(raw, m, o);
    known[static_cast<std::size_t>(m)] = true;
    return evidence[static_cast<std::size_t>(m)];
  };
  const auto revert = [&](std::size_t k) {
    const gap_record& record = result.report.gaps[k];
    result.clip.data().block(record.gap.begin, 3 * record.marker_index, record.gap.size(), 3) =
        raw.data().block(record.gap.begin, 3 * record.marker_index, record.gap.size(), 3);
  };
  for (std::size_t k = 0; k < result.report.gaps.size(); ++k) {
    const gap_record& record = result.report.gaps[k];
    if (record.outcome != gap_outcome::filled || record.marker_index < 0) continue;
    if (auto why = detail::implausibility(raw, result.clip, record.marker_index, record.gap, evidence_for(record.marker_index), o))
      failed.emplace_back(k, std::move(*why));
    else
      passed.push_back(k);
  }
  // Pass 2 sees only the fills that passed pass 1: the failed ones are gaps again for it (under
  // keep_implausible their fills wait aside and come back after), so no copy of the clip.
  const std::size_t failed_first = failed.size();
  std::vector<typename clip<Real>::matrix> aside;
  for (const auto& f : failed) {
    if (o.keep_implausible) {
      const gap_record& record = result.report.gaps[f.first];
      aside.emplace_back(result.clip.data().block(record.gap.begin, 3 * record.marker_index, record.gap.size(), 3));
    }
    revert(f.first);
  }
  for (const std::size_t k : passed) {
    const gap_record& record = result.report.gaps[k];
    if (auto why = detail::rigid_violation(raw, result.clip, record.marker_index, record.gap,
                                           evidence_for(record.marker_index), o, true))
      failed.emplace_back(k, std::move(*why));
  }
  for (std::size_t i = 0; i < failed.size(); ++i) {
    auto& [k, why] = failed[i];
    gap_record& record = result.report.gaps[k];
    record.implausibility = std::move(why);
    if (!o.keep_implausible) {
      record.outcome = gap_outcome::implausible;
      revert(k);
    } else if (i < failed_first) {
      result.clip.data().block(record.gap.begin, 3 * record.marker_index, record.gap.size(), 3) = aside[i];
    }
  }
}

} // namespace gapless::fill
