// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Moving median over a centred window of 2k+1 samples that shrinks at the edges (MATLAB
/// `movmedian(x, 2k+1)`, Octave `movmedian`), ignoring gap (NaN) samples inside windows; and
/// the window-statistics engine (median and median absolute deviation of every window) it
/// shares with the Hampel filter.

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <ranges>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"

namespace gapless::filter {
namespace detail {

/// Comparators (i < j) of Batcher's merge-exchange sorting network for `size` elements
/// (Knuth, TAOCP vol. 3, §5.2.2, Algorithm M), valid for any size, about ¼·n·log²n of them
/// (37 for n = 11, 107 for n = 21). Applying them in order, each as (min → i, max → j),
/// sorts any input of finite values.
constexpr std::vector<std::pair<index_type, index_type>> merge_exchange_network(index_type size) {
  std::vector<std::pair<index_type, index_type>> comparators;
  if (size < 2) return comparators;
  index_type t = 0;
  while ((index_type{1} << t) < size) ++t;
  for (index_type p = index_type{1} << (t - 1); p > 0; p >>= 1) {
    index_type q = index_type{1} << (t - 1), r = 0, d = p;
    for (;;) {
      for (index_type i = 0; i < size - d; ++i)
        if ((i & p) == r) comparators.emplace_back(i, i + d);
      if (q == p) break;
      d = q - p;
      q >>= 1;
      r = p;
    }
  }
  return comparators;
}

/// Median of `count` sorted values at `w` (mean of the two middle ones for an even count).
template <std::floating_point Real>
inline Real median_of_sorted(const Real* w, index_type count) noexcept {
  const index_type h = count / 2;
  return (count & 1) ? w[h] : (w[h - 1] + w[h]) / 2;
}

/// The r-th smallest (0-based) of |w − m| over `count` sorted values at `w`, for m their
/// median and r ≤ count/2; cells w[−1] and w[count] must hold −∞ and +∞.
///
/// The deviations of the values at or below the median (read leftwards) and above it (read
/// rightwards) are two ascending lists A and B, and the r-th smallest of their union is
/// min over t of max(A[t−1], B[r−t]): any t values of A with r+1−t of B are r+1 deviations,
/// so their largest is at least the r-th smallest, with equality for the right split. In
/// window indices the term for t is max(m − w[u], w[u+r] − m), u = i0+1−t, i0 = (count−1)/2
/// — the narrowest run of r+1 consecutive sorted values around m. The terms are independent
/// (no dependency chain), and every term is one of the deviations a sort of |w − m| would
/// produce, bit for bit, so the result equals that sort's order statistic exactly.
template <std::floating_point Real>
inline Real deviation_order_statistic(const Real* w, index_type count, Real m, index_type r) noexcept {
  const index_type i0 = (count - 1) / 2;
  Real best = std::numeric_limits<Real>::infinity();
  for (index_type u = i0 - r; u <= i0 + 1; ++u) {
    const Real below = m - w[u], above = w[u + r] - m;
    const Real term = below > above ? below : above;
    best = term < best ? term : best;
  }
  return best;
}

/// Median absolute deviation of `count` ≥ 1 sorted values at `w` about their median `m`
/// (guards as for deviation_order_statistic).
template <std::floating_point Real>
inline Real median_absolute_deviation_of_sorted(const Real* w, index_type count, Real m) noexcept {
  const Real d1 = deviation_order_statistic(w, count, m, (count - 1) / 2);
  return (count & 1) ? d1 : (d1 + deviation_order_statistic(w, count, m, count / 2)) / 2;
}

/// Refuses infinite samples (NaN is a gap and allowed), naming the first offender.
template <std::floating_point Real>
void check_samples(const char* function, std::span<const Real> x) {
  constexpr Real infinity = std::numeric_limits<Real>::infinity();
  unsigned any_infinite = 0; // a branch-free, vectorised pass first; the offender only if there is one
  for (const Real v : x) any_infinite |= static_cast<unsigned>((v < 0 ? -v : v) == infinity);
  if (any_infinite == 0) return;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isinf(x[i]))
      gapless::detail::fail(std::string(function) + ": sample x[" + std::to_string(i) + "] = " +
                            (x[i] > 0 ? "inf" : "-inf") + " is infinite; samples must be finite or NaN (a gap)");
}

/// Refuses a negative half-window.
inline void check_half_window(const char* function, index_type half_window) {
  gapless::detail::expects(half_window >= 0, [&] {
    return std::string(function) + ": half_window = " + std::to_string(half_window) +
           " is negative; expected k >= 0 (window of 2k+1 samples)";
  });
}

/// Elementwise compare-exchange of two rows: the smaller values to `lo`, the larger to `hi`.
template <class Row>
inline void compare_exchange(Row& lo, Row& hi) noexcept {
  for (std::size_t l = 0; l < lo.size(); ++l) {
    const auto a = lo[l], b = hi[l];
    lo[l] = std::min(a, b);
    hi[l] = std::max(a, b);
  }
}

/// One term of the MAD formula for every lane: d = min(d, max(m − low, high − m)).
template <class Row>
inline void narrowest_run(Row& d, const Row& m, const Row& low, const Row& high) noexcept {
  for (std::size_t l = 0; l < d.size(); ++l) {
    const auto below = m[l] - low[l], above = high[l] - m[l];
    const auto term = below > above ? below : above;
    d[l] = term < d[l] ? term : d[l];
  }
}

/// The comparators of merge_exchange_network(Size) as a compile-time array, so a sorting
/// kernel for a fixed window size is fully unrolled with constant row indices.
template <index_type Size>
constexpr auto fixed_network() {
  constexpr std::size_t count = merge_exchange_network(Size).size();
  std::array<std::pair<index_type, index_type>, count> comparators{};
  const auto all = merge_exchange_network(Size);
  for (std::size_t c = 0; c < count; ++c) comparators[c] = all[c];
  return comparators;
}

/// Number of windows measured side by side (one lane each) by the whole-window kernels.
template <std::floating_point Real>
inline constexpr index_type window_lanes = 16;

/// Median and MAD of the `window_lanes` whole windows of 2K+1 samples centred on
/// data[0], data[1], …: rows[j][l] = data[l − K + j], sorted by the merge-exchange network
/// with elementwise min/max (fully unrolled, branch-free, vectorised across lanes).
template <std::floating_point Real, index_type K, bool WithDeviation>
void whole_windows(const Real* data, Real* median, Real* deviation) noexcept {
  constexpr index_type lanes = window_lanes<Real>;
  constexpr index_type size = 2 * K + 1;
  constexpr auto network = fixed_network<size>();
  std::array<std::array<Real, lanes>, size> rows;
  for (index_type j = 0; j < size; ++j)
    for (index_type l = 0; l < lanes; ++l) rows[j][l] = data[l - K + j];
  [&]<std::size_t... c>(std::index_sequence<c...>) {
    ((compare_exchange(rows[network[c].first], rows[network[c].second])), ...);
  }(std::make_index_sequence<network.size()>{});
  // Local results, written out at the end, so the compiler sees nothing aliases the rows.
  const std::array<Real, lanes>& m = rows[K];
  std::array<Real, lanes> d;
  d.fill(0);
  if constexpr (WithDeviation) {
    // Odd whole window: MAD = min over u in [0, K] of max(m − w[u], w[u+K] − m).
    d.fill(std::numeric_limits<Real>::infinity());
    [&]<std::size_t... u>(std::index_sequence<u...>) {
      (narrowest_run(d, m, rows[u], rows[u + K]), ...);
    }(std::make_index_sequence<K + 1>{});
  }
  std::copy(m.begin(), m.end(), median);
  std::copy(d.begin(), d.end(), deviation);
}

/// Computes, for every sample i of `x`, the median of the window x[max(0,i−k) … min(n−1,i+k)]
/// with NaN samples left out, and (when `WithDeviation`) the median absolute deviation about
/// it, and calls `visit(i, median, mad)` in increasing i (NaN statistics for a window of gaps
/// only; mad = 0 when `WithDeviation` is false). Samples must be finite or NaN.
///
/// Windows that are whole (2k+1 samples, no gap) are done `lanes` at a time: lane l holds the
/// window of sample i0+l, the merge-exchange network sorts all lanes with elementwise
/// min/max (no data-dependent branch; the compiler vectorises across lanes), the median is
/// the middle row and the MAD the min–max formula above. Windows cut by an edge or holding a
/// gap are gathered, insertion-sorted and measured one by one with the same formulas. Both
/// paths give bit-identical statistics for the same window.
template <std::floating_point Real, bool WithDeviation, index_type... K>
constexpr auto whole_window_kernels(std::integer_sequence<index_type, K...>) {
  using kernel = void (*)(const Real*, Real*, Real*) noexcept;
  return std::array<kernel, sizeof...(K)>{&whole_windows<Real, K, WithDeviation>...};
}

/// Half-windows k = 0 … largest_fixed_half_window get a fully unrolled kernel of their own.
inline constexpr index_type largest_fixed_half_window = 8;

template <bool WithDeviation, std::floating_point Real, class Visit>
void for_each_window_statistics(std::span<const Real> x, index_type half_window, Visit&& visit) {
  constexpr index_type lanes = window_lanes<Real>;
  constexpr Real infinity = std::numeric_limits<Real>::infinity();
  const auto n = static_cast<index_type>(x.size());
  if (n == 0) return;
  const index_type k = std::min(half_window, n); // a window never holds more than n samples
  const index_type size = 2 * k + 1;
  const Real* data = x.data();

  // One window at a time: gather the valid samples between guards, sort, measure.
  std::vector<Real> gathered(static_cast<std::size_t>(size + 2));
  auto one_window = [&](index_type i) {
    Real* w = gathered.data() + 1;
    index_type count = 0;
    for (index_type j = std::max<index_type>(0, i - k), end = std::min(n - 1, i + k); j <= end; ++j) {
      const Real v = data[j];
      if (v != v) continue; // a gap
      index_type p = count++;
      for (; p > 0 && w[p - 1] > v; --p) w[p] = w[p - 1];
      w[p] = v;
    }
    if (count == 0) {
      visit(i, std::numeric_limits<Real>::quiet_NaN(), std::numeric_limits<Real>::quiet_NaN());
      return;
    }
    w[-1] = -infinity;
    w[count] = infinity;
    const Real m = median_of_sorted(w, count);
    visit(i, m, WithDeviation ? median_absolute_deviation_of_sorted(w, count, m) : Real(0));
  };

  constexpr auto kernels = whole_window_kernels<Real, WithDeviation>(
      std::make_integer_sequence<index_type, largest_fixed_half_window + 1>{});
  const auto fixed = k <= largest_fixed_half_window ? kernels[static_cast<std::size_t>(k)] : nullptr;
  const auto network = fixed ? std::vector<std::pair<index_type, index_type>>{} : merge_exchange_network(size);
  std::vector<Real> rows(fixed ? 0 : static_cast<std::size_t>(size * lanes)); // rows[j*lanes + l]: element j of lane l
  std::array<Real, lanes> median{}, deviation{};
  index_type i = 0;
  while (i < n) {
    const bool whole_block = i - k >= 0 && i + lanes - 1 + k < n;
    unsigned has_gap = 0;
    if (whole_block)
      for (index_type j = i - k; j < i + lanes + k; ++j) has_gap |= static_cast<unsigned>(data[j] != data[j]);
    if (!whole_block || has_gap != 0) {
      one_window(i);
      ++i;
      continue;
    }
    if (fixed != nullptr) {
      fixed(data + i, median.data(), deviation.data());
      for (index_type l = 0; l < lanes; ++l)
        visit(i + l, median[static_cast<std::size_t>(l)], deviation[static_cast<std::size_t>(l)]);
      i += lanes;
      continue;
    }
    Real* r = rows.data();
    for (index_type j = 0; j < size; ++j)
#if defined(__GNUC__) // keep the lane loop whole so it is vectorised, not fully unrolled to scalars
#pragma GCC unroll 1
#endif
      for (index_type l = 0; l < lanes; ++l) r[j * lanes + l] = data[i - k + j + l];
    for (const auto& [a, b] : network) {
      Real* ra = r + a * lanes;
      Real* rb = r + b * lanes; // a < b, so the two rows never overlap
#if defined(__GNUC__) // keep the lane loop whole so it is vectorised, not fully unrolled to scalars
#pragma GCC unroll 1
#endif
      for (index_type l = 0; l < lanes; ++l) {
        const Real va = ra[l], vb = rb[l];
        ra[l] = std::min(va, vb);
        rb[l] = std::max(va, vb);
      }
    }
    for (index_type l = 0; l < lanes; ++l) median[static_cast<std::size_t>(l)] = r[k * lanes + l];
    if constexpr (WithDeviation) {
      // Odd whole window: MAD = min over u in [0, k] of max(m − w[u], w[u+k] − m).
      for (index_type l = 0; l < lanes; ++l) deviation[static_cast<std::size_t>(l)] = infinity;
      for (index_type u = 0; u <= k; ++u)
#if defined(__GNUC__) // keep the lane loop whole so it is vectorised, not fully unrolled to scalars
#pragma GCC unroll 1
#endif
        for (index_type l = 0; l < lanes; ++l) {
          const Real m = median[static_cast<std::size_t>(l)];
          const Real below = m - r[u * lanes + l], above = r[(u + k) * lanes + l] - m;
          const Real term = below > above ? below : above;
          Real& best = deviation[static_cast<std::size_t>(l)];
          best = term < best ? term : best;
        }
    }
    for (index_type l = 0; l < lanes; ++l)
      visit(i + l, median[static_cast<std::size_t>(l)], deviation[static_cast<std::size_t>(l)]);
    i += lanes;
  }
}

} // namespace detail

/// Moving median with MATLAB `movmedian(x, 2k+1)` windows: the window centred on sample i
/// holds samples max(0, i−k) … min(n−1, i+k), so it shrinks (is truncated, never padded) at
/// the edges. The median of an even count is the mean of the two middle values.
///
/// Gaps: NaN samples are left out of every window (MATLAB's `'omitnan'`), and a NaN sample
/// stays NaN in the output, so the filter never fills or spreads a gap. Where no NaN is
/// present the result equals MATLAB/Octave `movmedian(x, 2k+1)` (default `'shrink'`
/// endpoints). SciPy `medfilt(x, 2k+1)` / `scipy.ndimage.median_filter(mode='constant')`
/// differ at the first and last k samples because they pad with zeros; interior samples agree.
///
/// Preconditions: `half_window` ≥ 0 (k = 0 is the identity); samples finite or NaN (an
/// infinite sample throws `gapless::invalid_argument` naming its index).
/// Complexity: O(n·k·log²k) comparisons, branch-free and vectorised across 16 windows at a
/// time (see docs/reference/moving_median.md); windows at the edges or next to gaps cost
/// O(k²) each. Memory O(n + k·log²k).
template <std::floating_point Real>
std::vector<Real> moving_median(std::span<const Real> x, index_type half_window) {
  detail::check_half_window("moving_median", half_window);
  detail::check_samples("moving_median", x);
  std::vector<Real> out(x.size());
  detail::for_each_window_statistics<false>(x, half_window, [&](index_type i, Real median, Real) {
    const auto u = static_cast<std::size_t>(i);
    out[u] = x[u] != x[u] ? x[u] : median;
  });
  return out;
}

/// Convenience overload for contiguous ranges (`std::vector<double>`, `std::span<float>`, …).
template <std::ranges::contiguous_range Range>
  requires std::floating_point<std::ranges::range_value_t<Range>>
std::vector<std::ranges::range_value_t<Range>> moving_median(const Range& x, index_type half_window) {
  return moving_median(std::span<const std::ranges::range_value_t<Range>>(std::ranges::data(x), std::ranges::size(x)),
                       half_window);
}

} // namespace gapless::filter
