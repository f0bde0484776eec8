// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Channel-wise gap filling: every coordinate of a marker interpolated on its own over the
/// marker's valid frames, with any 1-D interpolant of gapless::interp.
///
/// What it computes is MATLAB's `interp1(t(valid), x(valid), t(gap), method)` (SciPy: the
/// interpolant built over t[valid], x[valid] and evaluated at t[gap]) per coordinate, with the
/// row index as t: the gap interpolation of the thesis (§3.2.4.1, `interp1(x, v, 1:n,
/// 'spline')` over one coordinate's recorded samples). Each interpolant cites its method in its
/// own header; the damped edge extrapolation (`edge_policy::extrapolate`) follows no published
/// method.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/core/gaps.hpp"
#include "gapless/fill/common.hpp"
#include "gapless/interp/concepts.hpp"

namespace gapless::fill {

/// The channel-wise method: interpolant `F` (e.g. `interp::pchip<double>`) built over each
/// coordinate's valid frames, with the row index as the abscissa. `F`'s scalar must be the
/// clip's scalar.
template <interp::buildable_interpolant F>
struct channelwise {
  typename F::options options{};
  static constexpr const char* name = F::name;
};

/// The channel-wise method for a clip of any scalar: `channelwise<F<Real>>` (with `F`'s default
/// options) for a `clip<Real>`. `automatic`'s candidate lists name interpolants this way, so
/// that one list serves `float` and `double` clips: `channelwise_of<interp::akima>`.
template <template <class> class F>
struct channelwise_of {
  template <std::floating_point Real>
  using method = channelwise<F<Real>>;
  static constexpr const char* name = F<double>::name;
};

namespace detail {

/// An interpolant that says how far its pieces reach: a piece between knots i and i+1
/// depends only on knots i−r+1 … i+r, r = `F::support_radius` (exactly for local methods;
/// for global splines, beyond r a knot's influence is below double rounding).
template <class F>
concept locally_supported = requires {
  { F::support_radius } -> std::convertible_to<std::size_t>;
};

/// Calls `interpolate(knots, rows)` for every set of rows to interpolate together: rows of
/// the gaps planned `filled` (edge gaps under `edge_policy::hold` excepted, `hold_edges` does
/// them), and as knots the valid rows the interpolant is built over.
///
/// A locally supported `F` is built per cluster of nearby gaps over the valid rows between
/// them plus `support_radius` valid rows on each side: the same pieces, with the same
/// arithmetic, as building it over every valid row, at a cost that grows with the gaps rather
/// than with the recording. Any other `F` is built once over every valid row.
template <class F, class Real, class Interpolate>
void for_each_interpolation(const std::vector<gap>& gaps, const std::vector<gap_outcome>& plan,
                            const fill_options& o, index_type frames, Interpolate&& interpolate) {
  std::vector<Real> knots, rows;
  const auto wanted = [&](std::size_t k) {
    return plan[k] == gap_outcome::filled && !(gaps[k].kind != gap_kind::interior && o.edges == edge_policy::hold);
  };
  // Valid rows of [begin, end), stepping over gaps; `j` is the first gap ending after `begin`.
  const auto add_valid_rows = [&](index_type begin, index_type end, std::size_t j) {
    for (index_type row = begin; row < end;) {
      while (j < gaps.size() && gaps[j].end <= row) ++j;
      if (j < gaps.size() && row >= gaps[j].begin) {
        row = gaps[j].end;
        continue;
      }
      knots.push_back(static_cast<Real>(row++));
    }
  };
  if constexpr (locally_supported<F>) {
    const auto radius = static_cast<index_type>(std::max<std::size_t>(F::support_radius, F::minimum_points));
    std::size_t k = 0;
    while (k < gaps.size()) {
      if (!wanted(k)) {
        ++k;
        continue;
      }
      // A cluster: gaps[k] and the wanted gaps that follow within 2·radius rows of each other.
      std::size_t last = k;
      rows.clear();
      for (index_type r = gaps[k].begin; r < gaps[k].end; ++r) rows.push_back(static_cast<Real>(r));
      for (std::size_t j = k + 1; j < gaps.size() && gaps[j].begin - gaps[last].end <= 2 * radius; ++j) {
        if (!wanted(j)) continue;
        last = j;
        for (index_type r = gaps[j].begin; r < gaps[j].end; ++r) rows.push_back(static_cast<Real>(r));
      }
      knots.clear();
      // Up to `radius` valid rows before the cluster, stepping back over other gaps.
      index_type row = gaps[k].begin - 1;
      for (std::ptrdiff_t j = static_cast<std::ptrdiff_t>(k) - 1; row >= 0 && static_cast<index_type>(knots.size()) < radius;) {
        if (j >= 0 && row < gaps[static_cast<std::size_t>(j)].end) {
          row = gaps[static_cast<std::size_t>(j--)].begin - 1;
          continue;
        }
        knots.push_back(static_cast<Real>(row--));
      }
      std::reverse(knots.begin(), knots.end());
      add_valid_rows(gaps[k].begin, gaps[last].end, k); // the valid rows inside the cluster
      const auto inside = static_cast<index_type>(knots.size());
      row = gaps[last].end;
      for (std::size_t j = last + 1; row < frames && static_cast<index_type>(knots.size()) - inside < radius;) {
        if (j < gaps.size() && row >= gaps[j].begin) {
          row = gaps[j++].end;
          continue;
        }
        knots.push_back(static_cast<Real>(row++));
      }
      interpolate(knots, rows);
      k = last + 1;
    }
  } else {
    rows.clear();
    for (std::size_t k = 0; k < gaps.size(); ++k)
      if (wanted(k))
        for (index_type r = gaps[k].begin; r < gaps[k].end; ++r) rows.push_back(static_cast<Real>(r));
    if (rows.empty()) return;
    knots.clear();
    add_valid_rows(0, frames, 0);
    interpolate(knots, rows);
  }
}

/// Builds `F` over (t, channel[t]) and puts its values at `points` into `values`. Points
/// outside [t.front(), t.back()] get the damped extrapolation of `fill_options` with time
/// constant `damping` (rows).
template <class F, class Real>
void evaluate_channel(std::span<const Real> channel, const std::vector<Real>& t, const std::vector<Real>& points,
                      const typename F::options& options, std::vector<Real>& values, index_type damping) {
  std::vector<Real> x(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) x[i] = channel[static_cast<std::size_t>(t[i])];
  const F f(t, std::move(x), options);
  values.resize(points.size());
  f.evaluate(points, values, interp::derivative::value);
  if (points.empty() || (points.front() >= t.front() && points.back() <= t.back())) return;
  const double tau = double(damping);
  const auto damped = [&](Real end, Real offset) { // offset: signed rows from the end knot
    const double reach = tau * (1 - std::exp(-std::fabs(double(offset)) / tau));
    return Real(double(f(end)) + double(f.prime(end)) * (offset < 0 ? -reach : reach));
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i] > t.back()) values[i] = damped(t.back(), points[i] - t.back());
    if (points[i] < t.front()) values[i] = damped(t.front(), points[i] - t.front());
  }
}

/// Builds `F` over (t, channel[t]) and writes its values at `points` into the NaN entries
/// of `target`.
template <class F, class Real>
void interpolate_channel(std::span<const Real> channel, std::span<Real> target, const std::vector<Real>& t,
                         const std::vector<Real>& points, const typename F::options& options,
                         std::vector<Real>& values, index_type damping) {
  evaluate_channel<F>(channel, t, points, options, values, damping);
  for (std::size_t i = 0; i < points.size(); ++i) put_if_missing(target[static_cast<std::size_t>(points[i])], values[i]);
}

/// Fills edge gaps planned `filled` under `edge_policy::hold` with the nearest valid row.
/// `copy(target_row, source_row)` does the writing.
template <class Copy>
void hold_edges(const std::vector<gap>& gaps, const std::vector<gap_outcome>& plan, const fill_options& o,
                Copy&& copy) {
  if (o.edges != edge_policy::hold) return;
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    const gap& g = gaps[k];
    if (plan[k] != gap_outcome::filled || g.kind == gap_kind::interior) continue;
    const index_type source = g.kind == gap_kind::leading ? g.end : g.begin - 1;
    for (index_type r = g.begin; r < g.end; ++r) copy(r, source);
  }
}

} // namespace detail

namespace detail {

template <class Real, class F>
fill_result<Real> fill_channelwise(const clip<Real>& raw, const channelwise<F>& method, const fill_options& o) {
  fill_result<Real> result{raw, fill_report{F::name, {}}};
  clip<Real>& out = result.clip;

  std::vector<Real> values;
  const auto selected = detail::selected_markers(raw, o);
  for (index_type m = 0; m < raw.markers(); ++m) {
    if (!selected[static_cast<std::size_t>(m)]) continue;
    const auto gaps = find_gaps(raw, m);
    if (gaps.empty()) continue;
    const auto plan = detail::plan_gaps(gaps, raw.frames(), static_cast<index_type>(F::minimum_points), o);
    detail::hold_edges(gaps, plan, o, [&](index_type r, index_type source) {
      for (int a = 0; a < 3; ++a) detail::put_if_missing(out.data()(r, 3 * m + a), raw.data()(source, 3 * m + a));
    });
    detail::for_each_interpolation<F, Real>(gaps, plan, o, raw.frames(), [&](const auto& knots, const auto& rows) {
      for (int a = 0; a < 3; ++a)
        detail::interpolate_channel<F>(raw.channel_span(m, static_cast<axis>(a)),
                                       out.channel_span(m, static_cast<axis>(a)), knots, rows, method.options, values,
                                       o.extrapolation_damping_frames);
    });
    for (std::size_t k = 0; k < gaps.size(); ++k)
      result.report.gaps.push_back({raw.marker_name(m), m, gaps[k], plan[k]});
  }
  return result;
}

} // namespace detail

/// Fills the gaps of `raw` channel by channel with the interpolant `F`.
///
/// For each marker, the knots are the rows where all three coordinates are valid; each
/// coordinate gets its own `F` over those knots (over the `F::support_radius` knots on each
/// side of a gap, when `F` declares one), evaluated at the rows of every gap that is filled
/// (interior gaps up to `max_gap_frames`; edge gaps per `edges`). Every valid sample
/// comes out bit-identical; gaps that are not filled stay NaN and are reported with the reason.
/// Complexity: O(frames) per marker plus the cost of building `F` over its valid frames.
template <std::floating_point Real, interp::buildable_interpolant F>
fill_result<Real> fill_gaps(const clip<Real>& raw, const channelwise<F>& method, const fill_options& options = {}) {
  static_assert(std::same_as<typename F::value_type, Real>,
                "channelwise<F>: F's scalar must be the clip's scalar, e.g. "
                "channelwise<interp::pchip<float>> for a clip<float>");
  return detail::fill_positions(raw, options, [&](const clip<Real>& points, const fill_options& o) {
    return detail::fill_channelwise(points, method, o);
  });
}

/// Fills the NaN runs of one channel in place, with the same rules as `fill_gaps` (the
/// report's records have an empty marker name and marker index −1). This is the kernel for
/// code that keeps its channels outside a clip, and what the benchmarks time.
template <std::floating_point Real, interp::buildable_interpolant F>
fill_report fill_channel(std::span<Real> channel, const channelwise<F>& method, const fill_options& options = {}) {
  static_assert(std::same_as<typename F::value_type, Real>, "channelwise<F>: F's scalar must be the channel's scalar");
  const fill_options o = detail::checked(options);
  fill_report report{F::name, {}};
  const auto gaps = find_gaps(std::span<const Real>(channel));
  if (gaps.empty()) return report;
  const auto frames = static_cast<index_type>(channel.size());
  const auto plan = detail::plan_gaps(gaps, frames, static_cast<index_type>(F::minimum_points), o);
  detail::hold_edges(gaps, plan, o, [&](index_type r, index_type source) {
    channel[static_cast<std::size_t>(r)] = channel[static_cast<std::size_t>(source)];
  });
  std::vector<Real> values;
  detail::for_each_interpolation<F, Real>(gaps, plan, o, frames, [&](const auto& knots, const auto& rows) {
    detail::interpolate_channel<F>(std::span<const Real>(channel), channel, knots, rows, method.options, values,
                                   o.extrapolation_damping_frames);
  });
  report.gaps.reserve(gaps.size());
  for (std::size_t k = 0; k < gaps.size(); ++k) report.gaps.push_back({std::string(), -1, gaps[k], plan[k]});
  return report;
}

/// The channel-wise method as a predictor of one gap at a time (see `predicting_method` in
/// predicted.hpp), as `automatic` asks its candidates: `F` built over the valid rows around
/// the gap (the same knots `fill_gaps(clip, channelwise<F>)` uses for it) and evaluated over
/// the gap; the boundary rows are the data. Edge gaps follow `o.edges` (`hold` repeats the
/// nearest valid position).
template <class Real, class F>
auto predictor(const clip<Real>& raw, const channelwise<F>& method, const fill_options& o) {
  return [&raw, method, o](index_type m, const gap& g, const gap_rows& rows) -> std::optional<prediction<Real>> {
    const auto gaps = find_gaps(raw, m);
    std::vector<gap_outcome> plan(gaps.size(), gap_outcome::too_long);
    std::size_t target = gaps.size();
    for (std::size_t k = 0; k < gaps.size(); ++k)
      if (gaps[k] == g) target = k, plan[k] = gap_outcome::filled;
    index_type valid = raw.frames();
    for (const gap& h : gaps) valid -= h.size();
    if (target == gaps.size() || valid < std::max<index_type>(o.min_valid_samples, static_cast<index_type>(F::minimum_points)))
      return std::nullopt;
    prediction<Real> p;
    p.positions.resize(static_cast<std::size_t>(rows.size()));
    for (index_type r = rows.lo; r <= rows.hi; ++r)
      if (!raw.is_gap(r, m)) p.positions[static_cast<std::size_t>(r - rows.lo)] = raw.position(r, m);
    if (g.kind != gap_kind::interior && o.edges == edge_policy::hold) {
      const auto held = raw.position(g.kind == gap_kind::leading ? g.end : g.begin - 1, m);
      for (index_type r = g.begin; r < g.end; ++r) p.positions[static_cast<std::size_t>(r - rows.lo)] = held;
      return p;
    }
    if (g.kind != gap_kind::interior && o.edges == edge_policy::leave) return std::nullopt;
    bool done = false;
    std::vector<Real> values;
    detail::for_each_interpolation<F, Real>(gaps, plan, o, raw.frames(), [&](const std::vector<Real>& knots, const std::vector<Real>& at) {
      for (int a = 0; a < 3; ++a) {
        detail::evaluate_channel<F>(raw.channel_span(m, static_cast<axis>(a)), knots, at, method.options, values,
                                    o.extrapolation_damping_frames);
        for (std::size_t i = 0; i < at.size(); ++i) {
          const auto r = static_cast<index_type>(at[i]);
          if (r >= rows.lo && r <= rows.hi) p.positions[static_cast<std::size_t>(r - rows.lo)][a] = values[i];
        }
      }
      done = true;
    });
    if (!done) return std::nullopt;
    return p;
  };
}

} // namespace gapless::fill
