// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The Hampel filter with MATLAB's semantics (`hampel(x, k, nsigma)`, Signal Processing
/// Toolbox): each sample is compared with the median of the 2k+1 samples centred on it and
/// replaced by that median when it lies more than nsigma scaled median absolute deviations
/// away.

#include <cmath>
#include <concepts>
#include <cstddef>
#include <ranges>
#include <span>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/filter/moving_median.hpp"

namespace gapless::filter {

/// Settings of `hampel`: the half-window k (window of 2k+1 samples), the threshold in
/// estimated standard deviations (defaults are MATLAB's, k = 3, nsigma = 3), and whether to
/// return the per-sample window median and σ (MATLAB's third and fourth outputs; two more
/// arrays of n values to allocate and write, about a third of the cost at k = 5).
struct hampel_options {
  index_type half_window = 3;
  double sigmas = 3.0;
  bool keep_statistics = false;
};

/// What `hampel` returns: the filtered channel (same length as the input), the ascending
/// indices of the samples it replaced, and — when `keep_statistics` is set, else empty — the
/// per-sample window statistics MATLAB returns as `xmedian` and `xsigma` (σ = 1.4826·MAD).
template <std::floating_point Real>
struct hampel_result {
  std::vector<Real> filtered;
  std::vector<index_type> replaced;
  std::vector<Real> median;
  std::vector<Real> sigma;
};

/// The factor that turns a median absolute deviation into a standard-deviation estimate for
/// Gaussian data, 1/(√2·erf⁻¹(½)) = 1.4826022185056018…, as MATLAB computes it
/// (`-1/(sqrt(2)*erfcinv(3/2))`) rounded to double.
inline constexpr double mad_to_sigma = 1.4826022185056018;

/// Hampel filter (Hampel 1974; Pearson, "Mining Imperfect Data", 2005, §4.3.4) with the
/// semantics of MATLAB `hampel(x, k, nsigma)`:
///
/// - the window of sample i is x[max(0, i−k) … min(n−1, i+k)]: centred, truncated (never
///   padded) at the edges, so the first and last k samples see shorter windows;
/// - m_i = median of the window (mean of the two middle values for an even count),
///   MAD_i = median of |w − m_i| over the window, σ_i = 1.4826·MAD_i (`mad_to_sigma`,
///   multiplied in `Real` as MATLAB does in single precision: σ = Real(c)·MAD, bound
///   = Real(nsigma)·σ);
/// - x_i is replaced by m_i when |x_i − m_i| > nsigma·σ_i, strictly. So when the window's
///   MAD is 0 (more than half of it identical) any sample differing from the median is
///   replaced, exactly as MATLAB does; nsigma = 0 replaces every sample that differs from its
///   median (a moving median on those samples).
///
/// Gaps: NaN samples are left out of every window, as MATLAB does (`movmadmed(...,'omitnan')`).
/// Unlike MATLAB, which flags every NaN sample as an outlier and fills it with the median of
/// its neighbours, a NaN sample here is never replaced and never listed in `replaced`:
/// filling gaps is the job of gapless::fill. `median`/`sigma` at a NaN sample still hold the
/// statistics of its window (NaN when the whole window is gaps). k = 0 returns the input
/// unchanged (MATLAB refuses k = 0); samples that are not replaced are copied bit for bit.
///
/// Preconditions: `half_window` ≥ 0, `sigmas` ≥ 0 and not NaN, samples finite or NaN;
/// otherwise throws `gapless::invalid_argument` naming the value.
/// Complexity: O(n·k·log²k) comparisons with a small constant — whole windows are sorted 16
/// at a time by a branch-free merge-exchange network vectorised across windows, the median
/// read from the middle and the MAD found in k+1 independent min/max steps; windows at the
/// edges or next to gaps are sorted one by one — and O(n + k·log²k) memory. See
/// docs/reference/hampel.md and docs/benchmarks.md for measured speed.
template <std::floating_point Real>
hampel_result<Real> hampel(std::span<const Real> x, const hampel_options& options = {}) {
  detail::check_half_window("hampel", options.half_window);
  gapless::detail::expects(options.sigmas >= 0.0, [&] {
    return "hampel: sigmas = " + std::to_string(options.sigmas) + " is not a non-negative number of standard deviations";
  });
  detail::check_samples("hampel", x);
  const Real nsigma = static_cast<Real>(options.sigmas);
  const Real scale = static_cast<Real>(mad_to_sigma);

  hampel_result<Real> result;
  result.filtered.assign(x.begin(), x.end());
  const bool keep = options.keep_statistics;
  if (keep) {
    result.median.resize(x.size());
    result.sigma.resize(x.size());
  }
  detail::for_each_window_statistics<true>(x, options.half_window, [&](index_type i, Real m, Real mad) {
    const auto u = static_cast<std::size_t>(i);
    const Real s = scale * mad;
    if (keep) {
      result.median[u] = m;
      result.sigma[u] = s;
    }
    if (std::abs(x[u] - m) > nsigma * s) [[unlikely]] { // false for a NaN sample
      result.filtered[u] = m;
      result.replaced.push_back(i);
    }
  });
  return result;
}

/// Convenience overload for contiguous ranges (`std::vector<double>`, `std::span<float>`, …).
template <std::ranges::contiguous_range Range>
  requires std::floating_point<std::ranges::range_value_t<Range>>
hampel_result<std::ranges::range_value_t<Range>> hampel(const Range& x, const hampel_options& options = {}) {
  return hampel(std::span<const std::ranges::range_value_t<Range>>(std::ranges::data(x), std::ranges::size(x)),
                options);
}

} // namespace gapless::filter
