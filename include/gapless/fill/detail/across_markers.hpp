// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The frame of every filler that rebuilds a marker from other markers (pattern, rigid body,
/// PCA): plan each gap, ask the method for a prediction over the gap and its two boundary
/// rows, blend the prediction's mismatch at the boundaries out, write only missing samples,
/// report every gap. Also the channel-wise rebuild of one gap in the same form, for `auto`.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/gaps.hpp"
#include "gapless/fill/common.hpp"
#include "gapless/fill/report.hpp"

namespace gapless::fill::detail {

inline gap_rows prediction_rows(const gap& g, index_type frames) {
  return {std::max<index_type>(g.begin - 1, 0), std::min<index_type>(g.end, frames - 1)};
}

/// True when marker `m` of `c` is valid at every row of [lo, hi].
template <class Real>
bool valid_over(const clip<Real>& c, index_type m, index_type lo, index_type hi) {
  for (index_type r = lo; r <= hi; ++r)
    if (c.is_gap(r, m)) return false;
  return true;
}

/// `predicted` (rows [rows.lo, rows.hi]) made to meet the data of marker m at the boundary
/// rows of gap g (the rows just outside it): their mismatch is removed, blended linearly
/// across the gap for an interior gap, constant for an edge gap. Returns the gap's rows.
template <class Real>
std::vector<typename clip<Real>::point> blended(const clip<Real>& raw, index_type m, const gap& g, const gap_rows& rows,
                                                const std::vector<typename clip<Real>::point>& predicted) {
  using point = typename clip<Real>::point;
  const bool before = g.begin > 0, after = g.end < raw.frames();
  const point e0 = before ? point(raw.position(g.begin - 1, m) - predicted.front()) : point::Zero();
  const point e1 = after ? point(raw.position(g.end, m) - predicted.back()) : point::Zero();
  const Real span = Real(g.end - (g.begin - 1));
  std::vector<point> out;
  out.reserve(static_cast<std::size_t>(g.size()));
  for (index_type r = g.begin; r < g.end; ++r) {
    point correction = before ? e0 : e1;
    if (before && after) {
      const Real w = Real(r - (g.begin - 1)) / span;
      correction = (Real(1) - w) * e0 + w * e1;
    }
    out.push_back(predicted[static_cast<std::size_t>(r - rows.lo)] + correction);
  }
  return out;
}

/// Writes the `blended` prediction into the NaN samples of gap g of marker m of `out`, and
/// returns true; writes nothing and returns false when a value it would write is not finite
/// (a prediction that overflowed, or donors holding infinities): such a gap is not filled.
template <class Real>
bool write_blended(const clip<Real>& raw, clip<Real>& out, index_type m, const gap& g, const gap_rows& rows,
                   const std::vector<typename clip<Real>::point>& predicted) {
  const auto values = blended(raw, m, g, rows, predicted);
  for (index_type r = g.begin; r < g.end; ++r)
    for (int a = 0; a < 3; ++a)
      if (std::isnan(raw.data()(r, 3 * m + a)) && !std::isfinite(values[static_cast<std::size_t>(r - g.begin)][a])) return false;
  for (index_type r = g.begin; r < g.end; ++r)
    for (int a = 0; a < 3; ++a) put_if_missing(out.data()(r, 3 * m + a), values[static_cast<std::size_t>(r - g.begin)][a]);
  return true;
}

/// Fills every gap of every marker of `raw` that `predict` can rebuild.
///
/// `predict(m, g, rows)` returns a `prediction<Real>`: the positions of marker m over `rows`
/// (the gap g and its boundary rows), from the other markers of `raw`, and a note for the
/// report; or `std::nullopt` when it cannot
/// (a donor is missing too, say); such gaps stay NaN and are reported `method_declined`, as
/// are gaps whose prediction is not finite where it would be written (see `write_blended`).
/// Gaps are planned as for channel-wise fills (`max_gap_frames`, `min_valid_samples`); edge
/// gaps are filled under `edge_policy::hold` and `extrapolate` alike, keeping the marker's
/// offset from the prediction at the one boundary it has.
template <class Real, class Predict>
fill_result<Real> fill_across_markers(const clip<Real>& raw, std::string method_name, const fill_options& options,
                                      index_type method_minimum, Predict&& predict) {
  const fill_options o = checked(options);
  fill_result<Real> result{raw, fill_report{std::move(method_name), {}}};
  const auto selected = selected_markers(raw, o);
  for (index_type m = 0; m < raw.markers(); ++m) {
    if (!selected[static_cast<std::size_t>(m)]) continue;
    const auto gaps = find_gaps(raw, m);
    if (gaps.empty()) continue;
    const auto plan = plan_gaps(gaps, raw.frames(), method_minimum, o);
    for (std::size_t k = 0; k < gaps.size(); ++k) {
      gap_record record{raw.marker_name(m), m, gaps[k], plan[k]};
      if (record.outcome == gap_outcome::filled) {
        const auto rows = prediction_rows(gaps[k], raw.frames());
        const std::optional<prediction<Real>> predicted = predict(m, gaps[k], rows);
        if (predicted && static_cast<index_type>(predicted->positions.size()) == rows.size() &&
            write_blended(raw, result.clip, m, gaps[k], rows, predicted->positions)) {
          record.note = predicted->note;
          for (const index_type d : predicted->donors) record.donors.push_back(raw.marker_name(d));
          record.expected_error_mm = predicted->expected_error_mm;
          record.blend = predicted->blend;
          record.trial_gaps = predicted->trial_gaps;
        } else {
          record.outcome = gap_outcome::method_declined;
          if (predicted) record.note = predicted->note;
        }
      }
      result.report.gaps.push_back(std::move(record));
    }
  }
  return result;
}

/// The markers named in `names`, as indices of `c`; throws naming the first unknown one.
template <class Real>
std::vector<index_type> marker_indices(const clip<Real>& c, const std::vector<std::string>& names, const char* what) {
  std::vector<index_type> out;
  for (const auto& n : names) {
    const auto m = c.find_marker(n);
    gapless::detail::expects(m.has_value(), [&] {
      return std::string(what) + ": donor \"" + n + "\" is not a marker of the clip";
    });
    out.push_back(*m);
  }
  return out;
}

/// Throws naming the first donor that `names` lists twice.
inline void expect_distinct(const std::vector<std::string>& names, const char* what) {
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = i + 1; j < names.size(); ++j)
      gapless::detail::expects(names[i] != names[j], [&] {
        return std::string(what) + ": donor \"" + names[i] + "\" is named twice";
      });
}

/// Context rows the automatic donor choices look at on each side of a gap: as long as the
/// gap, at least 20 and at most 200.
inline index_type context_rows(const gap& g) { return std::clamp<index_type>(g.size(), 20, 200); }

/// Rows near gap g where both markers a and b are valid: up to `context_rows(g)` rows before
/// it and after it, nearest first, stepping over rows where either is missing.
struct context_sides {
  std::vector<index_type> before, after;
};

template <class Real>
context_sides shared_context(const clip<Real>& c, index_type a, index_type b, const gap& g) {
  const index_type context = context_rows(g);
  context_sides rows;
  for (index_type r = g.begin - 1; r >= 0 && static_cast<index_type>(rows.before.size()) < context; --r)
    if (!c.is_gap(r, a) && !c.is_gap(r, b)) rows.before.push_back(r);
  for (index_type r = g.end; r < c.frames() && static_cast<index_type>(rows.after.size()) < context; ++r)
    if (!c.is_gap(r, a) && !c.is_gap(r, b)) rows.after.push_back(r);
  return rows;
}

} // namespace gapless::fill::detail
