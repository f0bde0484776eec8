// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The variance of a recording's white measurement noise, estimated robustly from second
/// differences: what a smoothing spline's `predicted_mse` needs when no one knows it.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/detail/numbers.hpp"

namespace gapless::filter {

/// Which points of a clip `noise_variance` pools.
struct noise_options {
  /// Pool model outputs too (angles, forces, moments, powers: points that are not positions,
  /// see `point_role`). Off, only markers and virtual markers count.
  bool model_outputs = false;
};

namespace detail {

/// Appends x[i−1] − 2x[i] + x[i+1] for every i whose three samples are valid (finite result).
template <std::floating_point Real>
void append_second_differences(std::span<const Real> x, std::vector<double>& out) {
  for (std::size_t r = 1; r + 1 < x.size(); ++r) {
    const double v = double(x[r - 1]) - 2 * double(x[r]) + double(x[r + 1]);
    if (std::isfinite(v)) out.push_back(v);
  }
}

/// (1.4826 · MAD(d))² / 6; none for no differences.
inline std::optional<double> variance_from_second_differences(std::vector<double> d) {
  if (d.empty()) return std::nullopt;
  const double m = gapless::detail::median(d);
  for (auto& v : d) v = std::abs(v - m);
  const double sigma6 = 1.4826 * gapless::detail::median(std::move(d));
  return sigma6 * sigma6 / 6.0;
}

} // namespace detail

/// Noise variance (squared units of `x`, mm² for positions) of a channel from its second
/// differences: for white noise of variance σ², x[i−1] − 2x[i] + x[i+1] has variance 6σ², so
/// σ² is estimated robustly as (1.4826 · MAD)² / 6, the MAD (median absolute deviation from
/// the median) of the second differences whose three samples are valid (Hampel 1974 for the
/// MAD's 1.4826, the consistency factor for a normal distribution). At motion-capture rates
/// the movement's own curvature is far below the noise in the second difference, so the
/// movement barely biases the estimate; a slow movement sampled fast is the best case. None
/// when no three consecutive samples are valid (NaN marks a gap). O(n) expected time (two
/// `nth_element`s), one buffer of n doubles.
template <std::floating_point Real>
[[nodiscard]] std::optional<double> noise_variance(std::span<const Real> x) {
  std::vector<double> d;
  d.reserve(x.size());
  detail::append_second_differences(x, d);
  return detail::variance_from_second_differences(std::move(d));
}

/// `std::vector` overload of `noise_variance` (template deduction does not convert a vector to
/// a span).
template <std::floating_point Real>
[[nodiscard]] std::optional<double> noise_variance(const std::vector<Real>& x) {
  return noise_variance(std::span<const Real>(x));
}

/// The noise variance of a whole clip: the estimate above over the second differences of every
/// channel pooled (one median over all of them, not a mean of per-channel estimates), of the
/// positions only unless `o.model_outputs`. None when no channel has three consecutive valid
/// samples. O(frames × channels).
template <std::floating_point Real>
[[nodiscard]] std::optional<double> noise_variance(const clip<Real>& c, const noise_options& o = {}) {
  std::vector<double> d;
  for (index_type m = 0; m < c.markers(); ++m) {
    if (!o.model_outputs && !c.is_position(m)) continue;
    for (int a = 0; a < 3; ++a) detail::append_second_differences(c.channel_span(m, static_cast<axis>(a)), d);
  }
  return detail::variance_from_second_differences(std::move(d));
}

} // namespace gapless::filter
