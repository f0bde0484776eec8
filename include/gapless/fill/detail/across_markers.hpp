// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The frame of every filler that rebuilds a marker from other markers (pattern, rigid body,
/// PCA): plan each gap, ask the method for a prediction over the gap and its two boundary
/// rows, blend the prediction's mismatch at the boundaries out, write only missing samples,
/// report every gap.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/gaps.hpp"
#include "gapless/fill/channelwise.hpp"
#include "gapless/fill/report.hpp"

namespace gapless::fill::detail {

/// Rows a prediction for gap `g` covers: the gap and the valid row on each side that exists,
/// [lo, hi] inclusive.
struct span_rows {
  index_type lo = 0, hi = 0;
  index_type size() const noexcept { return hi - lo + 1; }
};

inline span_rows prediction_rows(const gap& g, index_type frames) {
  return {std::max<index_type>(g.begin - 1, 0), std::min<index_type>(g.end, frames - 1)};
}

/// True when marker `m` of `c` is valid at every row of [lo, hi].
template <class Real>
bool valid_over(const clip<Real>& c, index_type m, index_type lo, index_type hi) {
  for (index_type r = lo; r <= hi; ++r)
    if (c.is_gap(r, m)) return false;
  return true;
}

/// Writes `predicted` (rows [rows.lo, rows.hi]) into the gap `g` of marker `m` of `out`:
/// the mismatch between prediction and data at the boundary rows (the rows just outside the
/// gap) is removed, blended linearly across the gap for an interior gap (so the filled
/// trajectory meets both ends), constant for an edge gap. Only NaN samples are written.
template <class Real>
void write_blended(const clip<Real>& raw, clip<Real>& out, index_type m, const gap& g, const span_rows& rows,
                   const std::vector<typename clip<Real>::point>& predicted) {
  using point = typename clip<Real>::point;
  const bool before = g.begin > 0, after = g.end < raw.frames();
  const point e0 = before ? point(raw.position(g.begin - 1, m) - predicted.front()) : point::Zero();
  const point e1 = after ? point(raw.position(g.end, m) - predicted.back()) : point::Zero();
  const Real span = Real(g.end - (g.begin - 1));
  for (index_type r = g.begin; r < g.end; ++r) {
    point correction = before ? e0 : e1;
    if (before && after) {
      const Real w = Real(r - (g.begin - 1)) / span;
      correction = (Real(1) - w) * e0 + w * e1;
    }
    const point p = predicted[static_cast<std::size_t>(r - rows.lo)] + correction;
    for (int a = 0; a < 3; ++a) put_if_missing(out.data()(r, 3 * m + a), p[a]);
  }
}

/// A method's rebuild of one gap: positions over the gap's `span_rows`, and what it used.
template <class Real>
struct prediction {
  std::vector<typename clip<Real>::point> positions;
  std::string note;
};

/// Fills every gap of every marker of `raw` that `predict` can rebuild.
///
/// `predict(m, g, rows)` returns a `prediction<Real>`: the positions of marker m over `rows`
/// (the gap g and its boundary rows), from the other markers of `raw`, and a note for the
/// report; or `std::nullopt` when it cannot
/// (a donor is missing too, say); such gaps stay NaN and are reported `method_declined`.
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
        if (predicted && static_cast<index_type>(predicted->positions.size()) == rows.size()) {
          write_blended(raw, result.filled, m, gaps[k], rows, predicted->positions);
          record.note = predicted->note;
        } else {
          record.outcome = gap_outcome::method_declined;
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

/// Rows near gap g where both markers a and b are valid: up to `context` rows on each side,
/// nearest first, stepping over rows where either is missing.
template <class Real>
std::vector<index_type> shared_context(const clip<Real>& c, index_type a, index_type b, const gap& g, index_type context) {
  std::vector<index_type> rows;
  index_type taken = 0;
  for (index_type r = g.begin - 1; r >= 0 && taken < context; --r)
    if (!c.is_gap(r, a) && !c.is_gap(r, b)) rows.push_back(r), ++taken;
  taken = 0;
  for (index_type r = g.end; r < c.frames() && taken < context; ++r)
    if (!c.is_gap(r, a) && !c.is_gap(r, b)) rows.push_back(r), ++taken;
  return rows;
}

/// Context rows the automatic donor choices look at on each side of a gap: as long as the
/// gap, at least 20 and at most 200.
inline index_type context_rows(const gap& g) { return std::clamp<index_type>(g.size(), 20, 200); }

} // namespace gapless::fill::detail
