// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Spike detection for marker trajectories: a single-frame mis-triangulation shows as one
/// sample off the smooth path. Two detectors: the acceleration threshold Qualisys Track
/// Manager uses, and a robust one (a Hampel identifier on the residual of a cubic prediction
/// from the neighbours) that holds on fast real movements without per-file tuning.

#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <ranges>
#include <span>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/filter/hampel.hpp"
#include "gapless/filter/moving_median.hpp"

namespace gapless::filter {

/// Settings of `detect_spikes_by_acceleration`: the sampling rate and the acceleration above
/// which a sample is a spike, in the data's length unit (mm) per s². Both must be positive.
struct acceleration_threshold {
  double rate_hz = 0.0;
  double threshold_mm_per_s2 = 0.0;
};

/// Spikes by acceleration threshold, as Qualisys Track Manager's spike detection does: the
/// acceleration a_i = (x[i−1] − 2·x[i] + x[i+1])·rate² is computed wherever the three samples
/// are valid (not NaN); a sample i is flagged when |a_i| > threshold (strictly) and |a_i| is
/// strictly larger than |a_{i−1}| and |a_{i+1}|, both of which must exist (so x[i−2] …
/// x[i+2] must all be valid).
///
/// A single-sample spike of height h on a smooth path gives accelerations (h, −2h, h)·rate²
/// at i−1, i, i+1 — the +,−,+ pattern — so only the spike itself is a strict peak and only it
/// is flagged, while a plain threshold would flag all three. Requiring both neighbouring
/// accelerations keeps a spike beside a gap (whose own acceleration is undefined) from
/// flagging its valid neighbour instead; the price is that samples within two frames of a
/// gap or of either end are never flagged. Returns ascending indices. O(n).
template <std::floating_point Real>
std::vector<index_type> detect_spikes_by_acceleration(std::span<const Real> x, const acceleration_threshold& rule) {
  gapless::detail::expects(rule.rate_hz > 0.0 && std::isfinite(rule.rate_hz), [&] {
    return "detect_spikes_by_acceleration: rate_hz = " + std::to_string(rule.rate_hz) +
           " is not a positive frame rate";
  });
  gapless::detail::expects(rule.threshold_mm_per_s2 > 0.0, [&] {
    return "detect_spikes_by_acceleration: threshold_mm_per_s2 = " + std::to_string(rule.threshold_mm_per_s2) +
           " is not a positive acceleration";
  });
  const auto n = static_cast<index_type>(x.size());
  const double rate2 = rule.rate_hz * rule.rate_hz;
  auto magnitude = [&](index_type i) -> double { // |a_i| in mm/s², −1 where undefined
    if (i < 1 || i > n - 2) return -1.0;
    const double a = (double(x[static_cast<std::size_t>(i - 1)]) - 2.0 * double(x[static_cast<std::size_t>(i)]) +
                      double(x[static_cast<std::size_t>(i + 1)])) * rate2;
    return a == a ? std::abs(a) : -1.0;
  };
  std::vector<index_type> flagged;
  double previous = -1.0, current = magnitude(0);
  for (index_type i = 0; i < n; ++i) {
    const double next = magnitude(i + 1);
    if (current > rule.threshold_mm_per_s2 && previous >= 0.0 && next >= 0.0 && current > previous && current > next)
      flagged.push_back(i);
    previous = current;
    current = next;
  }
  return flagged;
}

/// Settings of `remove_spikes` / `detect_spikes`. The defaults were chosen on the real
/// recordings of the test suite (docs/reference/spike_detection.md): Hampel half-window 5 on
/// the residual, 5 σ, and a floor of 8 mm below which nothing is a spike.
struct spike_options {
  index_type half_window = 5;
  double sigmas = 5.0;
  double min_deviation_mm = 8.0;
};

/// What `remove_spikes` returns: the channel with every spike replaced by its cubic
/// prediction from the neighbours (`filtered`), and the ascending indices of those spikes
/// (`replaced`, the name `hampel_result` uses too).
template <std::floating_point Real>
struct spike_result {
  std::vector<Real> filtered;
  std::vector<index_type> replaced;
};

namespace detail {

/// Residual of each sample from the cubic through its four neighbours,
/// r_i = x_i − (−x_{i−2} + 4x_{i−1} + 4x_{i+1} − x_{i+2})/6 = Δ⁴x_i / 6; NaN where one of
/// the five samples is missing or outside the channel.
template <std::floating_point Real>
std::vector<Real> cubic_prediction_residual(std::span<const Real> x) {
  const std::size_t n = x.size();
  std::vector<Real> r(n, std::numeric_limits<Real>::quiet_NaN());
  for (std::size_t i = 2; i + 2 < n; ++i)
    r[i] = x[i] - (-x[i - 2] + 4 * x[i - 1] + 4 * x[i + 1] - x[i + 2]) / 6; // NaN propagates
  return r;
}

} // namespace detail

/// Spike detection robust to fast movement: a Hampel identifier on the residual from a
/// local cubic rather than on the positions themselves.
///
/// Rule. Let r_i be the residual of x_i from the cubic through x_{i−2}, x_{i−1}, x_{i+1},
/// x_{i+2} (Δ⁴x_i/6; exactly 0 on any cubic path, so speed and constant acceleration leave
/// it untouched). A single-sample spike of height h gives residuals (h/6, −2h/3, h, −2h/3,
/// h/6) at i−2 … i+2, so the local scale is taken beside that footprint: σ_i is the larger of
/// the Hampel σ (1.4826·MAD, NaN left out, shrinking at the edges) of the 2k+1 residuals
/// ending three frames before i and of the 2k+1 starting three frames after i (a side that
/// does not exist counts as 0). Sample i is a spike when
///   |r_i| > max(nsigma·σ_i, min_deviation_mm)  and  |r_i| > |r_{i−1}|, |r_i| > |r_{i+1}|
/// (undefined neighbours count as 0): the peak rule flags the spike and not its neighbours,
/// the floor keeps the jitter of a still marker (σ ≈ 0) from counting, and the guard band
/// keeps the spike from inflating its own σ, even at the first and last frames where a
/// centred window would be mostly spike.
/// The replacement is the cubic prediction x_i − r_i, which follows a moving marker where a
/// median would lag.
///
/// Samples within two frames of a gap or of either end have no residual and are never
/// flagged; NaN samples are never replaced. Designed for isolated single-frame spikes; two
/// spikes closer than three frames disturb each other's prediction. O(n·k).
template <std::floating_point Real>
spike_result<Real> remove_spikes(std::span<const Real> x, const spike_options& options = {}) {
  gapless::detail::expects(options.min_deviation_mm >= 0.0, [&] {
    return "remove_spikes: min_deviation_mm = " + std::to_string(options.min_deviation_mm) +
           " is not a non-negative length";
  });
  detail::check_samples("remove_spikes", x);
  const auto residual = detail::cubic_prediction_residual(x);
  const auto stats = hampel(std::span<const Real>(residual),
                            {.half_window = options.half_window, .sigmas = options.sigmas, .keep_statistics = true});
  const Real nsigma = static_cast<Real>(options.sigmas);
  const Real floor = static_cast<Real>(options.min_deviation_mm);
  const auto n = static_cast<index_type>(x.size());
  const index_type offset = std::max<index_type>(options.half_window, 0) + 3; // side windows end 3 frames away
  auto magnitude = [&](index_type i) {
    const Real r = residual[static_cast<std::size_t>(i)];
    return r == r ? std::abs(r) : Real(0);
  };
  auto side_sigma = [&](index_type c) { // σ of the residual window centred on c; 0 when there is none
    if (c < 0 || c >= n) return Real(0);
    const Real s = stats.sigma[static_cast<std::size_t>(c)];
    return s == s ? s : Real(0);
  };
  spike_result<Real> result;
  result.filtered.assign(x.begin(), x.end());
  for (index_type i = 2; i + 2 < n; ++i) {
    const Real r = residual[static_cast<std::size_t>(i)];
    const Real sigma = std::max(side_sigma(i - offset), side_sigma(i + offset));
    const Real bound = std::max(nsigma * sigma, floor);
    if (!(std::abs(r) > bound)) continue; // also skips NaN residuals
    if (!(std::abs(r) > magnitude(i - 1) && std::abs(r) > magnitude(i + 1))) continue;
    result.filtered[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(i)] - r;
    result.replaced.push_back(i);
  }
  return result;
}

/// The spikes `remove_spikes` would replace, without building the filtered channel.
template <std::floating_point Real>
std::vector<index_type> detect_spikes(std::span<const Real> x, const spike_options& options = {}) {
  return remove_spikes(x, options).replaced;
}

/// Convenience overloads for contiguous ranges (`std::vector<double>`, …).
template <std::ranges::contiguous_range Range>
  requires std::floating_point<std::ranges::range_value_t<Range>>
spike_result<std::ranges::range_value_t<Range>> remove_spikes(const Range& x, const spike_options& options = {}) {
  return remove_spikes(std::span<const std::ranges::range_value_t<Range>>(std::ranges::data(x), std::ranges::size(x)),
                       options);
}

template <std::ranges::contiguous_range Range>
  requires std::floating_point<std::ranges::range_value_t<Range>>
std::vector<index_type> detect_spikes_by_acceleration(const Range& x, const acceleration_threshold& rule) {
  return detect_spikes_by_acceleration(
      std::span<const std::ranges::range_value_t<Range>>(std::ranges::data(x), std::ranges::size(x)), rule);
}

} // namespace gapless::filter
