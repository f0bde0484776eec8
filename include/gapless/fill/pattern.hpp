// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Pattern fill (Vicon Nexus): a gap follows a donor marker's movement,
/// F(t) = lin_F(t) + (D(t) − lin_D(t)).
///
/// Source: Vicon, "What Gap Filling Algorithms are used Nexus 2?" (Vicon FAQ), Pattern fill:
/// with V(G(t)) the straight line through G at the valid frames t0 and t1 either side of the
/// gap, F(t) = V(F(t)) − V(D(t)) + D(t), rejected when the donor has an invalid frame within
/// the gap or either trajectory is invalid at t0 or t1 — the formula and the rule followed here.
/// Nexus offers it as a manual operation with a donor the user picks; the automatic donor
/// choice (`pattern{}` without a donor) is gapless's own. The thesis used it for neighbouring
/// finger markers (§2.4.1, §3.2.4.2).

#include <concepts>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/fill/detail/across_markers.hpp"
#include "gapless/fill/predicted.hpp"
#include "gapless/fill/report.hpp"

namespace gapless::fill {

/// Pattern fill with an explicit `donor`, or (empty) the automatic donor for every gap: among
/// the markers valid over the gap and its two boundary rows, the one whose offset from the
/// missing marker stays the most constant over the rows around the gap (least mean squared
/// deviation of F − D from its mean, on each side separately, over up to
/// `detail::context_rows(gap)` rows per side where both are valid).
///
/// `fill_gaps(raw, pattern{})` (predicted.hpp): over the gap's rows the marker gets the
/// donor's positions plus an offset that goes linearly from its offset at the row before the
/// gap to its offset at the row after (Nexus's lin_F + D − lin_D). A gap whose donor is
/// missing anywhere over the gap or at its boundary rows is declined (stays NaN, reported
/// `method_declined`), as is a gap with no candidate donor. Edge gaps (under `hold` or
/// `extrapolate`) keep the one offset they have. Throws `gapless::invalid_argument` when the
/// explicit donor is not a marker of the clip.
struct pattern {
  std::string donor = {};
  static constexpr const char* name = "pattern";
};

namespace detail {

/// How far F − D strays from constant near gap g (mm²), or +inf when too few rows are shared.
template <class Real>
double offset_variation(const clip<Real>& c, index_type f, index_type d, const gap& g) {
  const auto sides = shared_context(c, f, d, g);
  double total = 0;
  index_type counted = 0;
  for (const auto* rows : {&sides.before, &sides.after}) {
    std::vector<typename clip<Real>::point> offsets;
    for (const index_type r : *rows) offsets.push_back(c.position(r, f) - c.position(r, d));
    if (offsets.size() < 2) continue;
    typename clip<Real>::point mean = clip<Real>::point::Zero();
    for (const auto& o : offsets) mean += o;
    mean /= Real(offsets.size());
    for (const auto& o : offsets) total += double((o - mean).squaredNorm());
    counted += static_cast<index_type>(offsets.size());
  }
  return counted < 3 ? std::numeric_limits<double>::infinity() : total / double(counted);
}

} // namespace detail

/// The pattern rebuild of a gap of `raw` (see `pattern`), as a predictor (predicted.hpp).
/// Throws `gapless::invalid_argument` when the explicit donor is not a marker of `raw`.
template <class Real>
auto predictor(const clip<Real>& raw, const pattern& method, const fill_options& = {}) {
  std::optional<index_type> explicit_donor;
  if (!method.donor.empty()) explicit_donor = detail::marker_indices(raw, {method.donor}, "pattern fill").front();
  return [&raw, explicit_donor](index_type m, const gap& g, const gap_rows& rows) -> std::optional<prediction<Real>> {
    std::optional<index_type> donor = explicit_donor;
    if (!donor) {
      double best = std::numeric_limits<double>::infinity();
      for (index_type d = 0; d < raw.markers(); ++d) {
        if (d == m || !detail::valid_over(raw, d, rows.lo, rows.hi)) continue;
        const double score = detail::offset_variation(raw, m, d, g);
        if (score < best) best = score, donor = d;
      }
    }
    if (!donor || *donor == m || !detail::valid_over(raw, *donor, rows.lo, rows.hi)) return std::nullopt;
    prediction<Real> p{{}, {}, {*donor}};
    p.positions.reserve(static_cast<std::size_t>(rows.size()));
    for (index_type r = rows.lo; r <= rows.hi; ++r) p.positions.push_back(raw.position(r, *donor));
    return p;
  };
}

/// "pattern (automatic donor)" or "pattern (donor D)", for the report.
inline std::string method_label(const pattern& method) {
  return method.donor.empty() ? std::string("pattern (automatic donor)") : "pattern (donor " + method.donor + ")";
}

} // namespace gapless::fill
