// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Fill methods that rebuild one gap at a time — pattern, rigid body, PCA, affine, the
/// channel-wise methods, and a user's own — and the one `fill_gaps` that runs any of them.
///
/// A method `M` is a `predicting_method` when `predictor(clip, m, options)` (found by
/// argument-dependent lookup, so a user declares it beside their own type) returns a callable
/// `(marker, gap, rows) → std::optional<prediction<Real>>`: the marker's positions over the
/// gap and its boundary rows (`gap_rows`), rebuilt from the clip. The driver then blends the
/// prediction's mismatch at the boundary rows out, writes only missing samples, checks the
/// fill's plausibility and reports every gap. `automatic` scores the same predictors on
/// trial gaps, so a method written this way can be one of its candidates.

#include <concepts>
#include <optional>
#include <string>

#include "gapless/core/clip.hpp"
#include "gapless/core/gaps.hpp"
#include "gapless/fill/common.hpp"
#include "gapless/fill/detail/across_markers.hpp"
#include "gapless/fill/report.hpp"

namespace gapless::fill {

/// A method that rebuilds one gap at a time (see the file's comment), with a `name` for
/// reports.
template <class M, class Real>
concept predicting_method = requires(const clip<Real>& c, const M& method, const fill_options& o, index_type m,
                                     const gap& g, const gap_rows& rows) {
  { M::name } -> std::convertible_to<std::string>;
  { predictor(c, method, o)(m, g, rows) } -> std::same_as<std::optional<prediction<Real>>>;
};

/// The method as the report names it: its `name`. Methods that report their settings too
/// (which donor, automatic or given) overload this.
template <class M>
std::string method_label(const M&) {
  return M::name;
}

/// Fills every gap of `raw` with a method that predicts each gap (pattern, rigid body, PCA,
/// affine, or your own; each method's header says what it computes). Gaps are planned as for
/// channel-wise fills (`max_gap_frames`, `min_valid_samples`, edge gaps per `edges`: under
/// `hold` and `extrapolate` an edge gap keeps the marker's offset from the prediction at the
/// one boundary it has); a gap whose prediction the method declines (a donor missing too) or
/// that is not finite stays NaN and is reported `method_declined`. Every valid sample comes
/// out bit-identical.
template <std::floating_point Real, class Method>
  requires predicting_method<Method, Real>
fill_result<Real> fill_gaps(const clip<Real>& raw, const Method& method, const fill_options& options = {}) {
  return detail::fill_positions(raw, options, [&](const clip<Real>& points, const fill_options& o) {
    return detail::fill_across_markers(points, method_label(method), o, 1, predictor(points, method, o));
  });
}

} // namespace gapless::fill
