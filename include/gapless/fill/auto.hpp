// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The automatic fill: for every gap, the recording itself decides which methods fill it. The
/// candidates rebuild artificial gaps of the same length cut into the marker's own valid
/// stretches near the gap (with the markers that are missing during the real gap cut too),
/// and the gap gets the inverse-error-weighted mean of the best candidates.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/fill/channelwise.hpp"
#include "gapless/fill/detail/across_markers.hpp"
#include "gapless/fill/pattern.hpp"
#include "gapless/fill/pca.hpp"
#include "gapless/fill/report.hpp"
#include "gapless/fill/rigid.hpp"
#include "gapless/interp/akima.hpp"
#include "gapless/interp/cubic_spline.hpp"
#include "gapless/interp/pchip.hpp"

namespace gapless::fill {

/// The automatic method. Candidates: not-a-knot spline, Akima, pchip (channel-wise), pattern,
/// rigid body and PCA (each with its defaults).
struct automatic {
  /// Artificial gaps per real gap on which the candidates are scored.
  index_type validation_gaps = 4;
  /// How many of the best-scoring candidates are averaged (1: the best alone).
  index_type combine = 3;
  /// Rows on each side of a gap that the candidates see: clamp(`context_gaps` × the gap's
  /// length, `min_context_rows`, `max_context_rows`).
  index_type context_gaps = 6;
  index_type min_context_rows = 150;
  index_type max_context_rows = 1500;
  static constexpr const char* name = "auto";
};

namespace detail {

template <class Real>
struct candidate {
  std::string name;
  std::function<fill_result<Real>(const clip<Real>&, const fill_options&)> run;
};

template <class Real>
std::vector<candidate<Real>> auto_candidates() {
  const auto make = [](std::string name, auto method) {
    return candidate<Real>{std::move(name), [method](const clip<Real>& c, const fill_options& o) { return fill_gaps(c, method, o); }};
  };
  return {make("spline", channelwise<interp::cubic_spline<Real>>{}), make("akima", channelwise<interp::akima<Real>>{}),
          make("pchip", channelwise<interp::pchip<Real>>{}),         make("pattern", pattern{}),
          make("rigid", rigid_body{}),                               make("pca", pca{})};
}

/// Up to `count` windows [b, b + length) of rows where marker m is valid from b − 1 to
/// b + length, inside [lo, hi), not overlapping each other or `avoid`, nearest to `avoid` first.
template <class Real>
std::vector<gap> validation_windows(const clip<Real>& c, index_type m, const gap& avoid, index_type lo, index_type hi,
                                    index_type count) {
  const index_type length = avoid.size();
  std::vector<gap> out;
  const auto usable = [&](index_type b) {
    if (b - 1 < lo || b + length >= hi) return false;
    if (b + length + 1 > avoid.begin - 1 && b - 1 < avoid.end + 1) return false;
    for (const gap& w : out)
      if (b < w.end + 1 && w.begin < b + length + 1) return false;
    for (index_type r = b - 1; r <= b + length; ++r)
      if (c.is_gap(r, m)) return false;
    return true;
  };
  const index_type step = std::max<index_type>(1, length / 2);
  for (index_type offset = length + 2; static_cast<index_type>(out.size()) < count; offset += step) {
    const index_type left = avoid.begin - offset, right = avoid.end + offset - length;
    if (left - 1 < lo && right + length >= hi) break;
    if (usable(left)) out.push_back({left, left + length, gap_kind::interior});
    if (static_cast<index_type>(out.size()) < count && usable(right)) out.push_back({right, right + length, gap_kind::interior});
  }
  return out;
}

/// Mean 3-D error of marker m of `filled` against `truth` over rows [w.begin, w.end), or +inf
/// when the fill left any of them missing.
template <class Real>
double window_error(const clip<Real>& filled, const clip<Real>& truth, index_type m, const gap& w) {
  double sum = 0;
  for (index_type r = w.begin; r < w.end; ++r) {
    if (filled.is_gap(r, m)) return std::numeric_limits<double>::infinity();
    sum += double((filled.position(r, m) - truth.position(r, m)).norm());
  }
  return sum / double(w.size());
}

} // namespace detail

/// Fills every gap of `raw` with the automatic method (see `automatic`). For a gap of marker
/// m: the candidates fill, in the rows around it, `validation_gaps` artificial gaps of its
/// length cut where m is valid (cutting as well every marker that is missing during the real
/// gap, so each candidate faces the same missing donors), and are ranked by their mean 3-D
/// error there; the gap gets the mean of the `combine` best candidates' fills weighted by
/// 1 / error². With no room for a validation gap, the candidates are taken in the order
/// rigid body, PCA, pattern, spline and the first that fills the gap is used. The report's
/// note names the candidates used and their weights.
template <std::floating_point Real>
fill_result<Real> fill_gaps(const clip<Real>& raw, const automatic& method, const fill_options& options = {}) {
  gapless::detail::expects(method.validation_gaps >= 0 && method.combine >= 1, [&] {
    return "auto fill: validation_gaps = " + std::to_string(method.validation_gaps) + ", combine = " +
           std::to_string(method.combine) + "; expected validation_gaps >= 0 and combine >= 1";
  });
  const auto candidates = detail::auto_candidates<Real>();
  using point = typename clip<Real>::point;
  return detail::fill_across_markers(
      raw, "auto", options, 1, [&](index_type m, const gap& g, const detail::span_rows& rows) -> std::optional<detail::prediction<Real>> {
        const index_type context =
            std::clamp<index_type>(method.context_gaps * g.size(), method.min_context_rows, method.max_context_rows);
        const index_type lo = std::max<index_type>(0, g.begin - context), hi = std::min<index_type>(raw.frames(), g.end + context);
        const clip<Real> local = raw.sub_clip(lo, hi);
        const gap local_gap{g.begin - lo, g.end - lo, g.kind};
        // Markers missing anywhere over the gap and its boundary rows: cut them in the trials too.
        std::vector<index_type> co_missing;
        for (index_type j = 0; j < raw.markers(); ++j)
          if (j != m && !detail::valid_over(raw, j, rows.lo, rows.hi)) co_missing.push_back(j);
        fill_options o = options;
        o.markers = {raw.marker_name(m)};
        o.max_gap_frames = std::numeric_limits<index_type>::max();

        std::vector<double> score(candidates.size(), 0.0);
        const auto windows = detail::validation_windows(local, m, local_gap, 0, local.frames(), method.validation_gaps);
        for (const gap& w : windows) {
          clip<Real> trial = local;
          for (index_type r = w.begin; r < w.end; ++r) {
            trial.set_gap(r, m);
            for (const index_type j : co_missing) trial.set_gap(r, j);
          }
          fill_options trial_options = o;
          trial_options.edges = edge_policy::leave;
          for (std::size_t k = 0; k < candidates.size(); ++k) {
            if (!std::isfinite(score[k])) continue;
            const double e = detail::window_error(candidates[k].run(trial, trial_options).filled, local, m, w);
            score[k] += e * e;
          }
        }
        // The fills of the real gap, best score first.
        std::vector<std::size_t> order(candidates.size());
        for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
        if (windows.empty()) {
          const std::vector<std::string> fallback{"rigid", "pca", "pattern", "spline"};
          order.clear();
          for (const auto& name : fallback)
            for (std::size_t k = 0; k < candidates.size(); ++k)
              if (candidates[k].name == name) order.push_back(k);
        } else {
          std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] < score[b]; });
        }
        const auto wanted = static_cast<std::size_t>(windows.empty() ? 1 : method.combine);
        std::vector<std::pair<std::size_t, clip<Real>>> fills;
        for (const std::size_t k : order) {
          if (fills.size() >= wanted || !std::isfinite(score[k])) break;
          auto filled = candidates[k].run(local, o).filled;
          bool complete = true;
          for (index_type r = local_gap.begin; r < local_gap.end && complete; ++r) complete = !filled.is_gap(r, m);
          if (complete) fills.emplace_back(k, std::move(filled));
        }
        if (fills.empty()) return std::nullopt;
        std::vector<double> weight;
        double total = 0;
        for (const auto& [k, f] : fills) {
          const double mse = windows.empty() ? 1.0 : score[k] / double(windows.size());
          weight.push_back(1.0 / (mse + 1e-6));
          total += weight.back();
        }
        detail::prediction<Real> p;
        std::ostringstream note;
        for (std::size_t i = 0; i < fills.size(); ++i) {
          weight[i] /= total;
          note << (i ? " + " : "") << candidates[fills[i].first].name << ' ' << std::fixed;
          note.precision(2);
          note << weight[i];
        }
        p.note = note.str();
        for (index_type r = rows.lo; r <= rows.hi; ++r) {
          point sum = point::Zero();
          for (std::size_t i = 0; i < fills.size(); ++i) sum += Real(weight[i]) * fills[i].second.position(r - lo, m);
          p.positions.push_back(sum);
        }
        return p;
      });
}

} // namespace gapless::fill
