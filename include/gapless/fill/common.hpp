// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What every fill method shares: the options (`fill_options`, `edge_policy`), the plan of
/// each gap (filled, too long, edge left, …), the rule that a fill writes only missing
/// samples, and the frame of every public `fill_gaps` (positions in, plausibility checked,
/// model outputs left alone). Also the shape of a method's rebuild of one gap
/// (`prediction` over `gap_rows`), which the methods across markers, `automatic` and a
/// user's own method share.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/core/gaps.hpp"
#include "gapless/fill/plausibility.hpp"
#include "gapless/fill/report.hpp"

namespace gapless::fill {

/// What to do with a gap at the start or end of a marker's trajectory (no valid sample on
/// one side).
enum class edge_policy {
  leave,      ///< keep it NaN and report it (the default: nothing is invented)
  hold,       ///< repeat the nearest valid position
  extrapolate ///< continue with the interpolant's end velocity, damped (see `fill_options`)
};

/// Options of `fill_gaps`, shared by every filling method.
struct fill_options {
  /// Gaps longer than this many frames stay NaN and are reported as `too_long`.
  index_type max_gap_frames = std::numeric_limits<index_type>::max();
  /// Leading and trailing gaps (which `max_gap_frames` limits too).
  edge_policy edges = edge_policy::leave;
  /// Under `edge_policy::extrapolate`, a channel-wise fill leaves its last knot with the
  /// interpolant's velocity v there, damped with this time constant τ (frames): x(t) = x_n +
  /// v τ (1 − e^{−(t − t_n)/τ}), so it never goes farther than v τ from the last sample (a
  /// polynomial end piece extended over a long edge gap reaches metres). Edge gaps longer
  /// than `max_extrapolation_frames` stay NaN (`edge_too_long`).
  index_type extrapolation_damping_frames = 20;
  index_type max_extrapolation_frames = 50;
  /// A marker with fewer valid frames than this (or than the method's minimum) is left as it
  /// is and reported.
  index_type min_valid_samples = 2;
  /// Fill only the points named here (empty: every marker and virtual marker; model outputs
  /// such as angles are filled only when named); the others are copied as they are and their
  /// gaps not reported.
  std::vector<std::string> markers{};
  /// The check every fill must pass (speed, acceleration, reach at the edges, rigid
  /// neighbours; see plausibility.hpp). A fill that fails is left as a gap, reported
  /// `implausible` with the numbers.
  plausibility_options plausibility{};
};

/// Rows a method's rebuild of gap `g` covers: the gap and the valid row on each side that
/// exists, [lo, hi] inclusive.
struct gap_rows {
  index_type lo = 0, hi = 0;
  index_type size() const noexcept { return hi - lo + 1; }
};

/// A method's rebuild of one gap: positions over the gap's `gap_rows`, and what the report
/// says of it (`gap_record`'s fields of the same names): the method's own words, the markers
/// it followed, the error it expects (mm, when it measured one), and for `automatic` the
/// blend and its trial gaps. A prediction with no positions declines the gap, its note
/// saying why.
template <class Real>
struct prediction {
  std::vector<typename clip<Real>::point> positions{};
  std::string note{};
  std::vector<index_type> donors{};
  std::optional<double> expected_error_mm{};
  std::vector<blend_share> blend{};
  index_type trial_gaps = 0;
};

namespace detail {

/// Writes `value` into `target` only where `target` is NaN: fillers never change a valid
/// coordinate, even in a marker-frame that is a gap because another coordinate is missing.
template <class Real>
inline void put_if_missing(Real& target, Real value) noexcept {
  if (std::isnan(target)) target = value;
}

inline fill_options checked(const fill_options& o) {
  gapless::detail::expects(o.max_gap_frames >= 0, [&] {
    return "fill_options: max_gap_frames = " + std::to_string(o.max_gap_frames) + " is negative";
  });
  gapless::detail::expects(o.min_valid_samples >= 0, [&] {
    return "fill_options: min_valid_samples = " + std::to_string(o.min_valid_samples) + " is negative";
  });
  gapless::detail::expects(o.extrapolation_damping_frames >= 1 && o.max_extrapolation_frames >= 0, [&] {
    return "fill_options: extrapolation_damping_frames = " + std::to_string(o.extrapolation_damping_frames) +
           " and max_extrapolation_frames = " + std::to_string(o.max_extrapolation_frames) +
           "; expected at least 1 and at least 0";
  });
  return o;
}

/// Which markers of `c` the options ask to fill; throws naming an unknown marker.
template <class Real>
std::vector<bool> selected_markers(const clip<Real>& c, const fill_options& o) {
  std::vector<bool> selected(static_cast<std::size_t>(c.markers()), o.markers.empty());
  for (const auto& name : o.markers) {
    const auto m = c.find_marker(name);
    gapless::detail::expects(m.has_value(), [&] {
      return "fill_options: marker \"" + name + "\" to fill is not a marker of the clip";
    });
    selected[static_cast<std::size_t>(*m)] = true;
  }
  return selected;
}

/// Decides, for one gap of a marker that has enough valid frames, whether a method fills it.
inline gap_outcome planned_outcome(const gap& g, const fill_options& o) {
  if (g.size() > o.max_gap_frames) return gap_outcome::too_long;
  if (g.kind != gap_kind::interior && o.edges == edge_policy::extrapolate && g.size() > o.max_extrapolation_frames)
    return gap_outcome::edge_too_long;
  if (g.kind != gap_kind::interior && o.edges == edge_policy::leave) return gap_outcome::edge_left;
  return gap_outcome::filled;
}

/// The frame of every public `fill_gaps`: runs `fill(points, options)` on the positions of
/// `raw` (markers and virtual markers, plus any model output named in `options.markers`), puts
/// the result back into a copy of `raw` and checks its plausibility there. Model outputs with
/// gaps that were not named are listed in the report's `left_alone`.
template <class Real, class Fill>
fill_result<Real> fill_positions(const clip<Real>& raw, const fill_options& options, Fill&& fill) {
  const fill_options o = checked(options);
  if (raw.all_positions()) {
    fill_result<Real> result = fill(raw, o);
    check_plausibility(raw, result, o.plausibility);
    return result;
  }
  std::vector<index_type> kept;
  std::vector<std::string> left_alone;
  for (index_type m = 0; m < raw.markers(); ++m) {
    const bool named = std::find(o.markers.begin(), o.markers.end(), raw.marker_name(m)) != o.markers.end();
    if (raw.is_position(m) || named)
      kept.push_back(m);
    else if (!find_gaps(raw, m).empty())
      left_alone.push_back(raw.marker_name(m));
  }
  const clip<Real> points = raw.select_points(kept);
  fill_result<Real> inner = fill(points, o);
  check_plausibility(points, inner, o.plausibility);
  fill_result<Real> result{raw, std::move(inner.report)};
  for (std::size_t i = 0; i < kept.size(); ++i)
    result.clip.marker(kept[i]) = inner.clip.marker(static_cast<index_type>(i));
  for (auto& g : result.report.gaps)
    if (g.marker_index >= 0) g.marker_index = kept[static_cast<std::size_t>(g.marker_index)];
  result.report.left_alone = std::move(left_alone);
  return result;
}

/// The planned fate of every gap of one marker (or channel) with `valid` valid frames.
inline std::vector<gap_outcome> plan_gaps(const std::vector<gap>& gaps, index_type frames, index_type method_minimum,
                                          const fill_options& o) {
  index_type missing = 0;
  for (const gap& g : gaps) missing += g.size();
  const index_type valid = frames - missing;
  const index_type needed = std::max(o.min_valid_samples, method_minimum);
  std::vector<gap_outcome> plan(gaps.size());
  for (std::size_t k = 0; k < gaps.size(); ++k)
    plan[k] = valid == 0 ? gap_outcome::no_valid_samples
              : valid < needed ? gap_outcome::too_few_valid_samples
                               : planned_outcome(gaps[k], o);
  return plan;
}

} // namespace detail

} // namespace gapless::fill
