// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Fills checked against a calibrated body (skeleton/): a filled marker must keep the
/// distances the skeleton allows to the markers seen beside it — fixed to the markers of its
/// own segment, within the reach of the joint to the markers of its parent and child segments.
/// The check of `check_plausibility` (plausibility.hpp) knows only what the recording shows;
/// this one knows the bones, so it refuses a fill that leaves the body even where the
/// recording never saw the two markers move together. See docs/reference/fill_plausibility.md.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <optional>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/detail/numbers.hpp"
#include "gapless/core/error.hpp"
#include "gapless/fill/report.hpp"
#include "gapless/skeleton/ik.hpp"
#include "gapless/skeleton/skeleton.hpp"

namespace gapless::fill {

/// How far a fill may stray from the distances the body allows.
struct body_check_options {
  /// Tolerance around each allowed distance: the larger of this and `slack_fraction` of the
  /// distance (skin slides over bone, and a calibration is a few millimetres off).
  double slack_mm = 20.0;
  double slack_fraction = 0.25;
  /// Keep fills that fail and flag them (`gap_record::implausibility`) instead of leaving the
  /// gap NaN with outcome `implausible`.
  bool keep_implausible = false;
};

namespace detail {

/// The distances a marker may keep to another marker of the body: [low, high] in mm, for
/// markers on one segment (fixed) or on a segment and its parent (any turn of the joint
/// between them); nothing for markers farther apart in the tree.
template <class Real>
std::optional<std::pair<double, double>> allowed_distance(const skeleton::body<Real>& b, std::size_t p, std::size_t q) {
  const auto& mp = b.markers[p];
  const auto& mq = b.markers[q];
  const auto offset = [](const auto& v) { return v.template cast<double>(); };
  if (mp.segment == mq.segment) {
    const double d = (offset(mp.offset) - offset(mq.offset)).norm();
    return std::pair{d, d};
  }
  const auto parent_of = [&](index_type s) { return b.joints[static_cast<std::size_t>(s)].parent; };
  // The child marker turns about its joint centre; the parent marker is fixed to the centre.
  const auto range = [&](const auto& child, const auto& parent) -> std::pair<double, double> {
    const double arm = offset(child.offset).norm();
    const double other = (offset(b.joints[static_cast<std::size_t>(child.segment)].offset) - offset(parent.offset)).norm();
    return {std::abs(arm - other), arm + other};
  };
  if (parent_of(mp.segment) == mq.segment) return range(mp, mq);
  if (parent_of(mq.segment) == mp.segment) return range(mq, mp);
  return std::nullopt;
}

} // namespace detail

/// Checks every filled gap of `result` (a fill of `raw`) against body `b`: at each filled frame,
/// the marker's distance to every body marker *seen* in that frame (not filled) on its own
/// segment, its parent's or a child's must lie within what the skeleton allows, widened by
/// the slack. A fill that fails is left a gap (outcome `implausible`, the reason with the
/// numbers in `gap_record::implausibility`), or kept and flagged under `keep_implausible`.
/// Markers the body does not know are not checked. Valid samples are never touched.
/// Complexity: O(filled frames × markers of the segment and its neighbours).
template <std::floating_point Real>
void check_against_body(const skeleton::body<Real>& b, const clip<Real>& raw, fill_result<Real>& result,
                        const body_check_options& o = {}) {
  gapless::detail::expects(o.slack_mm >= 0 && o.slack_fraction >= 0, [&] {
    return "body_check_options: slack_mm = " + std::to_string(o.slack_mm) + ", slack_fraction = " + std::to_string(o.slack_fraction) +
           "; expected both at least 0";
  });
  gapless::detail::expects(raw.frames() == result.clip.frames() && raw.markers() == result.clip.markers(), [] {
    return std::string("check_against_body: the filled clip does not have the raw clip's shape");
  });
  const auto columns = skeleton::marker_columns(b, raw);
  const auto fixed = [](double v) { return gapless::detail::fixed(v, 0); };
  for (gap_record& record : result.report.gaps) {
    if (record.outcome != gap_outcome::filled || record.marker_index < 0) continue;
    const auto on_body = std::find(columns.begin(), columns.end(), record.marker_index);
    if (on_body == columns.end()) continue;
    const auto p = static_cast<std::size_t>(on_body - columns.begin());
    std::optional<std::string> why;
    for (std::size_t q = 0; q < columns.size() && !why; ++q) {
      if (q == p || columns[q] < 0) continue;
      const auto allowed = detail::allowed_distance(b, p, q);
      if (!allowed) continue;
      const double slack = std::max(o.slack_mm, o.slack_fraction * allowed->second);
      for (index_type r = record.gap.begin; r < record.gap.end && !why; ++r) {
        if (raw.is_gap(r, columns[q]) || result.clip.is_gap(r, record.marker_index)) continue;
        const double d = (result.clip.position(r, record.marker_index) - raw.position(r, columns[q])).template cast<double>().norm();
        if (d < allowed->first - slack || d > allowed->second + slack)
          why = "would be " + fixed(d) + " mm from " + raw.marker_name(columns[q]) + " at frame " + std::to_string(raw.frame_number(r)) +
                "; the skeleton '" + b.name + "' allows " +
                (allowed->first == allowed->second ? fixed(allowed->first) : fixed(allowed->first) + "–" + fixed(allowed->second)) +
                " mm (± " + fixed(slack) + ")";
      }
    }
    if (!why) continue;
    record.implausibility = record.implausibility.empty() ? *why : record.implausibility + "; " + *why;
    if (o.keep_implausible) continue;
    record.outcome = gap_outcome::implausible;
    result.clip.data().block(record.gap.begin, 3 * record.marker_index, record.gap.size(), 3) =
        raw.data().block(record.gap.begin, 3 * record.marker_index, record.gap.size(), 3);
  }
}

} // namespace gapless::fill
