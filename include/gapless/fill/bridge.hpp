// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Bridging gaps for a filter: fill them, filter the longer runs this makes, put them back.

#include <cmath>
#include <concepts>
#include <utility>

#include "gapless/core/clip.hpp"
#include "gapless/fill/channelwise.hpp"
#include "gapless/filter/clip_filter.hpp"
#include "gapless/interp/cubic_spline.hpp"

namespace gapless::fill {

/// Applies `clip_filter` (a callable `const clip<Real>& → filter::filter_result<Real>`, e.g.
/// a lambda calling `filter::filtfilt(c, lowpass)`) to `in` with its gaps filled by `method`
/// under `options`, then puts every gap back (NaN): the filter sees continuous data across
/// the gaps it may bridge, and the output still has exactly the input's gaps. The report is
/// the filter's, with `bridged_gaps` the number of gaps the fill closed; gaps it left (longer
/// than `options.max_gap_frames`, or at the edges under `edge_policy::leave`) are gaps for
/// the filter too, so their runs are filtered on their own.
template <std::floating_point Real, class Method, class ClipFilter>
  requires std::invocable<ClipFilter&, const clip<Real>&>
filter::filter_result<Real> bridged(const clip<Real>& in, const Method& method, const fill_options& options,
                                    ClipFilter&& clip_filter) {
  auto filled = fill_gaps(in, method, options);
  filter::filter_result<Real> result = clip_filter(std::as_const(filled.clip));
  result.report.bridged_gaps = filled.report.filled_gaps();
  Real* out = result.clip.data().data();
  const Real* original = in.data().data();
  for (index_type i = 0; i < in.data().size(); ++i)
    if (std::isnan(original[i])) out[i] = original[i];
  return result;
}

/// `bridged` with the default bridge: interior gaps of up to `max_gap_frames` (60 = 0.6 s at
/// 100 Hz) filled by a not-a-knot cubic spline.
template <std::floating_point Real, class ClipFilter>
  requires std::invocable<ClipFilter&, const clip<Real>&>
filter::filter_result<Real> bridged(const clip<Real>& in, ClipFilter&& clip_filter, index_type max_gap_frames = 60) {
  return bridged(in, channelwise<interp::cubic_spline<Real>>{}, fill_options{.max_gap_frames = max_gap_frames},
                 std::forward<ClipFilter>(clip_filter));
}

} // namespace gapless::fill
