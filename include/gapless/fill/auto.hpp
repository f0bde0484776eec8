// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The automatic fill: for every gap, the recording itself decides which methods fill it. The
/// candidates rebuild artificial gaps of the same length cut into the marker's own valid
/// stretches near the gap (with the markers that are missing during the real gap cut too),
/// and the gap gets the inverse-error-weighted mean of the best candidates.
///
/// Averaging several recoveries follows the model averaging of M. Tits's MocapRecovery (2018,
/// github.com/numediart/MocapRecovery, Zenodo 10.5281/zenodo.1182937): individual
/// interpolation and regression recoveries, each corrected by a linear ramp at the gap ends,
/// combined by a weighted mean. Its weights measure how well each recovery keeps the distances
/// to neighbouring markers; here they are 1 / the mean squared error on artificial gaps cut
/// into the recording itself. The candidates cite their own sources (pattern.hpp, rigid.hpp,
/// pca.hpp and the interpolants' headers); affine.hpp follows no published method. The
/// ranking, choice and weighted mean are core/validated_blend.hpp's, shared with
/// `splice::automatic`.

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/distance.hpp"
#include "gapless/core/validated_blend.hpp"
#include "gapless/fill/affine.hpp"
#include "gapless/fill/channelwise.hpp"
#include "gapless/fill/detail/across_markers.hpp"
#include "gapless/fill/pattern.hpp"
#include "gapless/fill/pca.hpp"
#include "gapless/fill/predicted.hpp"
#include "gapless/fill/report.hpp"
#include "gapless/fill/rigid.hpp"
#include "gapless/interp/akima.hpp"
#include "gapless/interp/cubic_spline.hpp"
#include "gapless/interp/pchip.hpp"
#include "gapless/interp/quintic_spline.hpp"

namespace gapless::fill {

namespace detail {

/// The quintic spline through 16 valid knots on each side of the gap instead of 48: a knot's
/// influence decays by ≈ 0.43 per knot, so farther ones move the fill by less than 1e-5 of
/// the data (see `quintic_spline::support_radius`), at a third of the cost.
template <class Real>
struct near_quintic : interp::quintic_spline<Real> {
  using interp::quintic_spline<Real>::quintic_spline;
  static constexpr std::size_t support_radius = 16;
};

} // namespace detail

/// The automatic method over the candidate methods `Candidates`: each a `predicting_method`
/// (predicted.hpp) — pattern, rigid body, PCA, affine, a channel-wise method
/// (`channelwise_of<F>` for any scalar, or `channelwise<F>` for one), or a method of your own.
/// The order of the list breaks ties and, where no trial gap fits, is the order in which the
/// candidates are tried. `automatic` is the default list; `automatic{}.with(mine{})` adds to it
/// (`automatic{}.with(kinematic{calibration.skeleton})`: the kinematic fill, kinematic.hpp). A
/// candidate that declares `reads_every_marker` sees every marker of the take, not only the
/// `neighbours`, with the same trial cuts (`detail::reads_every_marker`).
template <class... Candidates>
struct automatic_of {
  /// Artificial gaps per real gap on which the candidates are scored.
  index_type validation_gaps = 4;
  /// How many of the best-scoring candidates are averaged (1: the best alone).
  index_type combine = 3;
  /// Rows on each side of a gap that the candidates see: clamp(`context_gaps` × the gap's
  /// length, `min_context_rows`, `max_context_rows`).
  index_type context_gaps = 6;
  index_type min_context_rows = 150;
  index_type max_context_rows = 1500;
  /// The other markers the candidates may use: the nearest this many (mean distance).
  index_type neighbours = 15;
  /// The candidates, with their settings.
  std::tuple<Candidates...> candidates{};
  static constexpr const char* name = "auto";

  /// The same method with `more` candidates after these.
  template <class... More>
  automatic_of<Candidates..., More...> with(More... more) const {
    return {validation_gaps, combine, context_gaps, min_context_rows, max_context_rows, neighbours,
            std::tuple_cat(candidates, std::make_tuple(std::move(more)...))};
  }
};

/// The automatic method with its default candidates: affine combination, rigid body, PCA,
/// pattern, and channel-wise not-a-knot spline, Akima, pchip and quintic spline (each with
/// its defaults).
using automatic = automatic_of<affine, rigid_body, pca, pattern, channelwise_of<interp::cubic_spline>,
                               channelwise_of<interp::akima>, channelwise_of<interp::pchip>,
                               channelwise_of<detail::near_quintic>>;

namespace detail {

/// A candidate as a method for `clip<Real>`: `channelwise_of<F>` becomes `channelwise<F<Real>>`.
template <class Real, class Method>
auto for_scalar(const Method& method) {
  if constexpr (requires { typename Method::template method<Real>; })
    return typename Method::template method<Real>{};
  else
    return method;
}

/// Whether a method reads only the marker it fills: such candidates are scored on one trial
/// gap at a time; the others see every trial gap at once (each builds its model once).
template <class Method>
inline constexpr bool own_channel_only = false;
template <class F>
inline constexpr bool own_channel_only<channelwise<F>> = true;

/// Whether a method sees every marker of the take on the rows around the gap instead of the
/// marker and its `neighbours` nearest: one that declares `static constexpr bool
/// reads_every_marker = true` (the kinematic fill, whose skeleton needs the markers of the
/// whole segment chain). It gets the same rows, the marker first, with the same cuts: the
/// trial gaps of the marker and, over every trial, each marker missing during the real gap.
template <class Method>
inline constexpr bool reads_every_marker = false;
template <class Method>
  requires requires { requires Method::reads_every_marker; }
inline constexpr bool reads_every_marker<Method> = true;

/// Up to `count` windows [b, b + length) of rows where marker m is valid from b − 1 to
/// b + length, inside [lo, hi), not touching `avoid` or each other, nearest to `avoid` first.
template <class Real>
std::vector<gap> validation_windows(const clip<Real>& c, index_type m, const gap& avoid, index_type lo, index_type hi,
                                    index_type count) {
  const index_type length = avoid.size(), apart = 2;
  std::vector<gap> out;
  const auto clear_of = [&](index_type b, const gap& w) { return b + length + apart <= w.begin || w.end + apart <= b; };
  const auto usable = [&](index_type b) {
    if (b - 1 < lo || b + length >= hi || !clear_of(b, avoid)) return false;
    for (const gap& w : out)
      if (!clear_of(b, w)) return false;
    for (index_type r = b - 1; r <= b + length; ++r)
      if (c.is_gap(r, m)) return false;
    return true;
  };
  const index_type step = std::max<index_type>(1, length / 2);
  for (index_type offset = length + apart; static_cast<index_type>(out.size()) < count; offset += step) {
    const index_type left = avoid.begin - offset, right = avoid.end + offset - length;
    if (left - 1 < lo && right + length >= hi) break;
    if (usable(left)) out.push_back({left, left + length, gap_kind::interior});
    if (static_cast<index_type>(out.size()) < count && usable(right)) out.push_back({right, right + length, gap_kind::interior});
  }
  return out;
}

/// Whether every marker of `present` is valid over window w and its boundary rows: a *fair*
/// trial, where a candidate has the donors it has for the real gap.
template <class Real>
bool fair_trial(const clip<Real>& c, const gap& w, const std::vector<index_type>& present) {
  for (const index_type j : present)
    if (!valid_over(c, j, std::max<index_type>(w.begin - 1, 0), std::min<index_type>(w.end, c.frames() - 1))) return false;
  return true;
}

template <class Real, class... Candidates>
fill_result<Real> fill_automatic(const clip<Real>& raw, const automatic_of<Candidates...>& method, const fill_options& options) {
  gapless::detail::expects(method.validation_gaps >= 0 && method.combine >= 1 && method.neighbours >= 1, [&] {
    return "auto fill: validation_gaps = " + std::to_string(method.validation_gaps) + ", combine = " +
           std::to_string(method.combine) + ", neighbours = " + std::to_string(method.neighbours) +
           "; expected validation_gaps >= 0, combine >= 1 and neighbours >= 1";
  });
  using point = typename clip<Real>::point;
  const auto methods = std::apply([](const auto&... c) { return std::make_tuple(for_scalar<Real>(c)...); }, method.candidates);
  using methods_type = std::remove_const_t<decltype(methods)>;
  constexpr std::size_t count = std::tuple_size_v<methods_type>;
  static_assert(count > 0, "automatic_of: give at least one candidate");
  static_assert([]<std::size_t... I>(std::index_sequence<I...>) {
    return (predicting_method<std::tuple_element_t<I, methods_type>, Real> && ...);
  }(std::make_index_sequence<count>{}), "automatic_of: every candidate must be a predicting_method (fill/predicted.hpp)");
  const auto candidate_names =
      std::apply([](const auto&... m) { return std::array<std::string, count>{std::string(m.name)...}; }, methods);
  const auto own_channel =
      std::apply([](const auto&... m) { return std::array<bool, count>{own_channel_only<std::decay_t<decltype(m)>>...}; }, methods);
  const auto every_marker =
      std::apply([](const auto&... m) { return std::array<bool, count>{reads_every_marker<std::decay_t<decltype(m)>>...}; }, methods);
  constexpr bool any_every_marker = []<std::size_t... I>(std::index_sequence<I...>) {
    return (reads_every_marker<std::tuple_element_t<I, methods_type>> || ...);
  }(std::make_index_sequence<count>{});
  // Each candidate's predictor over the local clip `near`, or over `every` (the same rows and
  // cuts, every marker) when it reads every marker.
  const auto predictors_over = [&](const clip<Real>& near, const clip<Real>& every, const fill_options& o) {
    return std::apply(
        [&](const auto&... m) {
          return std::make_tuple(predictor(reads_every_marker<std::decay_t<decltype(m)>> ? every : near, m, o)...);
        },
        methods);
  };
  // Mean distances between markers over up to ~200 rows, for the neighbour lists.
  const index_type step = std::max<index_type>(1, raw.frames() / 200);
  const auto neighbours_of = [&](index_type m) {
    std::vector<std::string> names{raw.marker_name(m)};
    for (const index_type j : nearest_markers(raw, m, step)) {
      if (static_cast<index_type>(names.size()) > method.neighbours) break;
      names.push_back(raw.marker_name(j));
    }
    return names;
  };
  index_type cached_marker = -1;
  std::vector<std::string> local_markers, all_markers;
  return detail::fill_across_markers(
      raw, "auto", options, 1, [&](index_type m, const gap& g, const gap_rows& rows) -> std::optional<prediction<Real>> {
        if (m != cached_marker) {
          cached_marker = m, local_markers = neighbours_of(m);
          all_markers.clear();
          if (any_every_marker) { // m and its neighbours first, then the others in the take's order
            all_markers = local_markers;
            for (index_type j = 0; j < raw.markers(); ++j)
              if (std::find(local_markers.begin(), local_markers.end(), raw.marker_name(j)) == local_markers.end())
                all_markers.push_back(raw.marker_name(j));
          }
        }
        const index_type context =
            std::clamp<index_type>(method.context_gaps * g.size(), method.min_context_rows, method.max_context_rows);
        const index_type lo = std::max<index_type>(0, g.begin - context), hi = std::min<index_type>(raw.frames(), g.end + context);
        const clip<Real> original = raw.sub_clip(lo, hi).select_markers(local_markers); // marker 0 is m
        clip<Real> local = original; // with the trial gaps cut
        const gap real{g.begin - lo, g.end - lo, g.kind};
        const gap_rows real_rows{rows.lo - lo, rows.hi - lo};
        std::vector<index_type> co_missing, present; // missing anywhere over the real gap and its boundary rows, or not
        for (index_type j = 1; j < local.markers(); ++j)
          (detail::valid_over(local, j, real_rows.lo, real_rows.hi) ? present : co_missing).push_back(j);
        const auto windows = detail::validation_windows(local, 0, real, 0, local.frames(), method.validation_gaps);
        std::vector<bool> fair;
        for (const gap& w : windows) fair.push_back(detail::fair_trial(local, w, present));
        // The same for the candidates that read every marker (none: `every` is `local`).
        std::optional<clip<Real>> original_all, local_all;
        std::vector<index_type> co_missing_all;
        std::vector<bool> fair_all = fair;
        if (any_every_marker) {
          original_all = raw.sub_clip(lo, hi).select_markers(all_markers);
          local_all = original_all;
          std::vector<index_type> present_all;
          for (index_type j = 1; j < local_all->markers(); ++j)
            (detail::valid_over(*local_all, j, real_rows.lo, real_rows.hi) ? present_all : co_missing_all).push_back(j);
          fair_all.clear();
          for (const gap& w : windows) fair_all.push_back(detail::fair_trial(*local_all, w, present_all));
        }
        const clip<Real>& every_original = original_all ? *original_all : original;
        clip<Real>& every_local = local_all ? *local_all : local;
        fill_options o = options;
        o.markers = {local.marker_name(0)}; // the one marker the candidates fill
        // Every candidate rebuilds each trial gap and is scored there: the ones that read only
        // the marker see one trial cut at a time (their knots are its own samples around it);
        // the others see every trial cut at once, with the markers missing during the real gap
        // cut too, so that each builds its model once (PCA learns from none of the trial rows).
        // A candidate that cannot rebuild a fair trial (one with the real gap's donors) is out;
        // one that cannot rebuild another trial (a donor it needs is missing there, not during
        // the real gap) is scored on the trials it rebuilt.
        std::array<double, count> score{};
        std::array<std::size_t, count> scored{};
        const auto score_on = [&](std::size_t k, auto& predict, std::size_t t) {
          if (!std::isfinite(score[k])) return;
          const gap& w = windows[t];
          const auto span = detail::prediction_rows(w, local.frames());
          const auto p = predict(0, w, span);
          if (!p || static_cast<index_type>(p->positions.size()) != span.size()) {
            if ((every_marker[k] ? fair_all : fair)[t]) score[k] = std::numeric_limits<double>::infinity();
            return;
          }
          const auto values = detail::blended(local, 0, w, span, p->positions);
          double error = 0;
          for (index_type r = w.begin; r < w.end; ++r)
            error += double((values[static_cast<std::size_t>(r - w.begin)] - original.position(r, 0)).norm());
          error /= double(w.size());
          score[k] += error * error;
          ++scored[k];
        };
        auto trials = predictors_over(local, every_local, o); // they read the clips as they are at each call
        for (std::size_t t = 0; t < windows.size(); ++t) {
          const gap& w = windows[t];
          for (index_type r = w.begin; r < w.end; ++r) local.set_gap(r, 0), every_local.set_gap(r, 0);
          for_each_candidate(trials, [&](std::size_t k, auto& predict) {
            if (own_channel[k]) score_on(k, predict, t);
          });
          for (index_type r = w.begin; r < w.end; ++r)
            local.set_position(r, 0, original.position(r, 0)), every_local.set_position(r, 0, original.position(r, 0));
        }
        for (const gap& w : windows)
          for (index_type r = w.begin; r < w.end; ++r) {
            local.set_gap(r, 0);
            for (const index_type j : co_missing) local.set_gap(r, j);
            if (local_all) {
              local_all->set_gap(r, 0);
              for (const index_type j : co_missing_all) local_all->set_gap(r, j);
            }
          }
        for (std::size_t t = 0; t < windows.size(); ++t)
          for_each_candidate(trials, [&](std::size_t k, auto& predict) {
            if (!own_channel[k]) score_on(k, predict, t);
          });
        // The real gap, on the rows as they were (PCA learns from every frame again), by the
        // best candidates in turn until `combine` have filled it; without trials, by the first
        // candidate of the list that fills it.
        std::array<double, count> mse{};
        for (std::size_t k = 0; k < count; ++k)
          mse[k] = scored[k] > 0 ? score[k] / double(scored[k]) : std::numeric_limits<double>::infinity();
        std::array<std::optional<std::vector<point>>, count> fill{};
        auto real_predictors = predictors_over(original, every_original, o);
        const auto make = [&](std::size_t k) {
          for_each_candidate(real_predictors, [&](std::size_t j, auto& predict) {
            if (j != k) return;
            const auto p = predict(0, real, real_rows);
            if (!p || static_cast<index_type>(p->positions.size()) != real_rows.size()) return;
            auto values = detail::blended(original, 0, real, real_rows, p->positions);
            for (index_type r = real.begin; r < real.end; ++r)
              for (int a = 0; a < 3; ++a)
                if (std::isnan(original.data()(r, a)) && !std::isfinite(values[static_cast<std::size_t>(r - real.begin)][a]))
                  return; // a value it would write is not finite: it did not make the fill
            fill[k] = std::move(values);
          });
          return fill[k].has_value();
        };
        const auto chosen = choose_blend(count, windows.empty() ? std::span<const double>{} : std::span<const double>(mse),
                                         static_cast<std::size_t>(method.combine), 1e-6, make);
        if (chosen.empty()) return std::nullopt;
        prediction<Real> p;
        for (const auto& c : chosen) p.blend.push_back({candidate_names[c.candidate], c.weight});
        if (!windows.empty()) {
          p.expected_error_mm = std::sqrt(chosen.front().mean_squared_error);
          p.trial_gaps = static_cast<index_type>(windows.size());
        }
        // Boundary rows are the data; the gap's rows the weighted mean (already blended, so
        // the driver's own blending leaves them as they are).
        for (index_type r = rows.lo; r <= rows.hi; ++r) {
          if (r < g.begin || r >= g.end) {
            p.positions.push_back(raw.position(r, m));
            continue;
          }
          const auto i = static_cast<std::size_t>(r - g.begin);
          point mean;
          for (int a = 0; a < 3; ++a)
            mean[a] = Real(blended_value(chosen, [&](std::size_t c) { return (*fill[chosen[c].candidate])[i][a]; }));
          p.positions.push_back(mean);
        }
        return p;
      });
}

} // namespace detail

/// Fills every gap of `raw` with the automatic method (see `automatic_of`). For a gap of
/// marker m, the candidates work on the rows around it and m's `neighbours` nearest markers:
/// `validation_gaps` artificial gaps of its length are cut where m is valid (cutting as well
/// every marker that is missing during the real gap, so each candidate faces the same missing
/// donors), each candidate rebuilds them, and the candidates are ranked by their mean squared
/// 3-D error there; the gap gets the mean of the `combine` best candidates' fills weighted by
/// 1 / (that error + 1e-6 mm²). With no room for an artificial gap, the first candidate of the
/// list that fills the gap is used (by default: affine, rigid body, PCA, pattern, spline).
/// The report's note names the candidates used and their weights.
template <std::floating_point Real, class... Candidates>
fill_result<Real> fill_gaps(const clip<Real>& raw, const automatic_of<Candidates...>& method, const fill_options& options = {}) {
  return detail::fill_positions(raw, options, [&](const clip<Real>& points, const fill_options& o) {
    return detail::fill_automatic(points, method, o);
  });
}

} // namespace gapless::fill
