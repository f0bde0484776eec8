// SPDX-License-Identifier: MIT
// Hampel filter, moving median and spike detectors on one channel: properties, and exact
// agreement with a naive, independent implementation of MATLAB's hampel definition (copy
// each window, drop NaN, sort, take the order statistics).
#include <doctest/doctest.h>

#include <gapless/filter/hampel.hpp>
#include <gapless/filter/moving_median.hpp>
#include <gapless/filter/spikes.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <span>
#include <vector>

using Index = gapless::index_type;
namespace filter = gapless::filter;

namespace {

template <class Real>
constexpr Real nan_v = std::numeric_limits<Real>::quiet_NaN();

template <class Real>
bool same_bits(Real a, Real b) {
  return std::memcmp(&a, &b, sizeof(Real)) == 0;
}

/// Equal values (an order statistic may be +0 or −0 when both are in the window: the sort
/// order of the two zeros is unspecified), or both NaN.
template <class Real>
bool same_value(Real a, Real b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

/// MATLAB's hampel, written the obvious way: O(n·k log k).
template <class Real>
struct naive_hampel {
  std::vector<Real> filtered, median, sigma;
  std::vector<Index> replaced;
};

template <class Real>
Real naive_median(std::vector<Real> v) {
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : (v[h - 1] + v[h]) / 2;
}

template <class Real>
naive_hampel<Real> reference_hampel(const std::vector<Real>& x, Index k, double nsigma) {
  naive_hampel<Real> out;
  out.filtered = x;
  const auto n = static_cast<Index>(x.size());
  for (Index i = 0; i < n; ++i) {
    std::vector<Real> w;
    for (Index j = std::max<Index>(0, i - k); j <= std::min(n - 1, i + k); ++j)
      if (!std::isnan(x[std::size_t(j)])) w.push_back(x[std::size_t(j)]);
    Real m = nan_v<Real>, s = nan_v<Real>;
    if (!w.empty()) {
      m = naive_median(w);
      std::vector<Real> d;
      for (Real v : w) d.push_back(std::abs(v - m));
      s = static_cast<Real>(filter::mad_to_sigma) * naive_median(d);
    }
    out.median.push_back(m);
    out.sigma.push_back(s);
    const Real xi = x[std::size_t(i)];
    if (!std::isnan(xi) && std::abs(xi - m) > static_cast<Real>(nsigma) * s) {
      out.filtered[std::size_t(i)] = m;
      out.replaced.push_back(i);
    }
  }
  return out;
}

template <class Real>
std::vector<Real> smooth_signal(std::size_t n, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0.0, noise);
  std::vector<Real> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = static_cast<Real>(200.0 * std::sin(double(i) / 40.0) + 50.0 * std::cos(double(i) / 13.0) + jitter(rng));
  return x;
}

/// A marker drifting at up to 1 mm per frame (plain Hampel on positions is for slow channels).
template <class Real>
std::vector<Real> slow_signal(std::size_t n) {
  std::vector<Real> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<Real>(100.0 * std::sin(double(i) / 100.0) + 300.0);
  return x;
}

/// Random test signals: noise with outliers, quantised values (many ties), constant stretches
/// and gaps.
template <class Real>
std::vector<Real> random_signal(std::size_t n, std::mt19937& rng) {
  std::uniform_int_distribution<int> kind(0, 3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::bernoulli_distribution outlier(0.05), gap(0.05), hold(0.3);
  std::vector<Real> x(n);
  const int flavour = kind(rng);
  Real held = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double v = 10.0 * std::sin(double(i) / 7.0) + g(rng);
    if (flavour == 1) v = std::round(v); // ties
    if (flavour == 2 && hold(rng)) v = double(held); // constant stretches
    if (outlier(rng)) v += 40.0 * g(rng);
    x[i] = static_cast<Real>(v);
    held = x[i];
    if (flavour == 3 && gap(rng)) x[i] = nan_v<Real>;
  }
  return x;
}

} // namespace

TEST_CASE_TEMPLATE("hampel agrees exactly with the naive MATLAB definition", Real, float, double) {
  std::mt19937 rng(424242);
  std::uniform_int_distribution<int> length(0, 60);
  std::uniform_int_distribution<int> half(0, 13); // covers the unrolled kernels and the general path
  const double sigmas[] = {0.0, 1.0, 2.5, 3.0};
  int trials = 0;
  for (int t = 0; t < 400; ++t) {
    const auto n = static_cast<std::size_t>(t < 40 ? t % 8 : length(rng) + (t % 5 == 0 ? 200 : 0));
    const auto x = random_signal<Real>(n, rng);
    const Index k = half(rng);
    const double ns = sigmas[t % 4];
    const auto got = filter::hampel(std::span<const Real>(x), {.half_window = k, .sigmas = ns, .keep_statistics = true});
    const auto want = reference_hampel(x, k, ns);
    REQUIRE(got.filtered.size() == n);
    bool equal = got.replaced == want.replaced;
    for (std::size_t i = 0; i < n; ++i)
      equal = equal && same_value(got.filtered[i], want.filtered[i]) && same_value(got.median[i], want.median[i]) &&
              same_value(got.sigma[i], want.sigma[i]);
    if (!equal) FAIL_CHECK("trial " << t << ": n = " << n << ", k = " << k << ", nsigma = " << ns);
    ++trials;
  }
  CHECK(trials == 400);
}

TEST_CASE_TEMPLATE("hampel: properties", Real, float, double) {
  SUBCASE("smooth data without outliers comes back bit for bit") {
    const auto x = smooth_signal<Real>(500, 0.0, 1);
    const auto r = filter::hampel(std::span<const Real>(x), {.half_window = 5, .sigmas = 3});
    CHECK(r.replaced.empty());
    bool identical = true;
    for (std::size_t i = 0; i < x.size(); ++i) identical = identical && same_bits(r.filtered[i], x[i]);
    CHECK(identical);
    CHECK(r.median.empty()); // statistics only on request
  }
  SUBCASE("a single 30 mm spike in smooth data is replaced by the window median, nothing else") {
    auto x = slow_signal<Real>(400);
    x[173] += Real(30);
    const auto r = filter::hampel(std::span<const Real>(x), {.half_window = 5, .sigmas = 3, .keep_statistics = true});
    REQUIRE(r.replaced == std::vector<Index>{173});
    std::vector<Real> w(x.begin() + 168, x.begin() + 179);
    std::nth_element(w.begin(), w.begin() + 5, w.end());
    CHECK(same_bits(r.filtered[173], w[5]));
    CHECK(same_bits(r.median[173], w[5]));
    for (std::size_t i = 0; i < x.size(); ++i)
      if (i != 173) CHECK(same_bits(r.filtered[i], x[i]));
  }
  SUBCASE("edges: windows shrink symmetrically, so a reversed signal gives the reversed result") {
    std::mt19937 rng(5);
    for (int t = 0; t < 20; ++t) {
      const auto x = random_signal<Real>(37, rng);
      const std::vector<Real> rx(x.rbegin(), x.rend());
      const auto a = filter::hampel(std::span<const Real>(x), {.half_window = 4, .sigmas = 2, .keep_statistics = true});
      const auto b = filter::hampel(std::span<const Real>(rx), {.half_window = 4, .sigmas = 2, .keep_statistics = true});
      for (std::size_t i = 0; i < x.size(); ++i) {
        CHECK((same_bits(a.filtered[i], b.filtered[x.size() - 1 - i])));
        CHECK((same_bits(a.median[i], b.median[x.size() - 1 - i])));
      }
    }
  }
  SUBCASE("edge windows are truncated, not padded: the first sample's window is x[0..k]") {
    const std::vector<Real> x{Real(100), Real(1), Real(2), Real(3), Real(4), Real(5), Real(6)};
    const auto r = filter::hampel(std::span<const Real>(x), {.half_window = 3, .sigmas = 3, .keep_statistics = true});
    CHECK(r.median[0] == Real(2.5)); // median of {100, 1, 2, 3}: mean of the middle two
    CHECK(r.median[1] == Real(3));   // {100, 1, 2, 3, 4}
    CHECK(r.replaced == std::vector<Index>{0});
  }
  SUBCASE("NaN samples are never replaced and never listed; they are left out of windows") {
    auto x = slow_signal<Real>(200);
    for (std::size_t i = 50; i < 56; ++i) x[i] = nan_v<Real>;
    x[58] += Real(25); // a spike right after the gap is still found
    const auto r = filter::hampel(std::span<const Real>(x), {.half_window = 3, .sigmas = 3});
    for (std::size_t i = 50; i < 56; ++i) CHECK(std::isnan(r.filtered[i]));
    CHECK(r.replaced == std::vector<Index>{58});
    const std::vector<Real> all_nan(9, nan_v<Real>);
    const auto q = filter::hampel(std::span<const Real>(all_nan), {.half_window = 2, .keep_statistics = true});
    CHECK(q.replaced.empty());
    CHECK(std::isnan(q.median[4]));
  }
  SUBCASE("k = 0 is the identity; sigma 0 follows MATLAB's strict rule") {
    std::mt19937 rng(9);
    const auto x = random_signal<Real>(80, rng);
    const auto r = filter::hampel(std::span<const Real>(x), {.half_window = 0, .sigmas = 0});
    CHECK(r.replaced.empty());
    for (std::size_t i = 0; i < x.size(); ++i) CHECK((same_bits(r.filtered[i], x[i]) || std::isnan(x[i])));
    // MAD 0 (constant stretch): any deviation is replaced, exact equality is not.
    const std::vector<Real> c{Real(1), Real(1), Real(1), Real(1.5), Real(1), Real(1), Real(1)};
    const auto s = filter::hampel(std::span<const Real>(c), {.half_window = 3, .sigmas = 3});
    CHECK(s.replaced == std::vector<Index>{3});
    CHECK(s.filtered[3] == Real(1));
  }
  SUBCASE("very short signals (n < 2k+1) and empty input") {
    const std::vector<Real> x{Real(1), Real(50), Real(2)};
    const auto r = filter::hampel(std::span<const Real>(x), {.half_window = 10, .sigmas = 1});
    CHECK(r.filtered.size() == 3);
    const auto e = filter::hampel(std::span<const Real>(), {});
    CHECK(e.filtered.empty());
  }
  SUBCASE("precondition failures name the value") {
    const std::vector<Real> x{Real(1), std::numeric_limits<Real>::infinity()};
    CHECK_THROWS_WITH_AS(filter::hampel(std::span<const Real>(x)),
                         doctest::Contains("x[1] = inf"), gapless::invalid_argument);
    CHECK_THROWS_WITH_AS(filter::hampel(std::span<const Real>(x), {.half_window = -1}),
                         doctest::Contains("half_window = -1"), gapless::invalid_argument);
    CHECK_THROWS_WITH_AS(filter::hampel(std::span<const Real>(x), {.half_window = 1, .sigmas = -2}),
                         doctest::Contains("sigmas = -2"), gapless::invalid_argument);
  }
  SUBCASE("the range overload matches the span overload") {
    const auto x = smooth_signal<Real>(64, 1.0, 4);
    CHECK(filter::hampel(x).filtered == filter::hampel(std::span<const Real>(x)).filtered);
  }
}

TEST_CASE_TEMPLATE("moving_median: MATLAB movmedian windows, NaN kept as gaps", Real, float, double) {
  std::mt19937 rng(77);
  for (int t = 0; t < 120; ++t) {
    const auto x = random_signal<Real>(std::size_t(t % 7 == 0 ? 150 : t % 30), rng);
    const Index k = t % 12;
    const auto got = filter::moving_median(std::span<const Real>(x), k);
    const auto n = static_cast<Index>(x.size());
    REQUIRE(got.size() == x.size());
    for (Index i = 0; i < n; ++i) {
      std::vector<Real> w;
      for (Index j = std::max<Index>(0, i - k); j <= std::min(n - 1, i + k); ++j)
        if (!std::isnan(x[std::size_t(j)])) w.push_back(x[std::size_t(j)]);
      if (std::isnan(x[std::size_t(i)]))
        CHECK(std::isnan(got[std::size_t(i)]));
      else
        CHECK(same_value(got[std::size_t(i)], naive_median(w)));
    }
  }
  // A hand-checked case: k = 1 on [5, 1, 4, NaN, 2].
  const std::vector<Real> x{Real(5), Real(1), Real(4), nan_v<Real>, Real(2)};
  const auto m = filter::moving_median(x, 1);
  CHECK(m[0] == Real(3)); // {5, 1}
  CHECK(m[1] == Real(4)); // {5, 1, 4}
  CHECK(m[2] == Real(2.5)); // {1, 4}
  CHECK(std::isnan(m[3]));
  CHECK(m[4] == Real(2)); // {2}
  CHECK(filter::moving_median(x, 0)[1] == Real(1));
}

TEST_CASE_TEMPLATE("merge-exchange network sorts every 0/1 input (zero-one principle)", Real, float, double) {
  for (Index size = 1; size <= 13; ++size) {
    const auto network = filter::detail::merge_exchange_network(size);
    bool sorted_all = true;
    for (unsigned mask = 0; mask < (1u << size); ++mask) {
      std::vector<Real> v(static_cast<std::size_t>(size));
      for (Index j = 0; j < size; ++j) v[std::size_t(j)] = Real((mask >> j) & 1u);
      for (const auto& [a, b] : network)
        if (v[std::size_t(b)] < v[std::size_t(a)]) std::swap(v[std::size_t(a)], v[std::size_t(b)]);
      sorted_all = sorted_all && std::is_sorted(v.begin(), v.end());
    }
    CHECK_MESSAGE(sorted_all, "size " << size);
  }
}

TEST_CASE_TEMPLATE("detect_spikes_by_acceleration flags exactly a single-sample spike", Real, float, double) {
  auto x = smooth_signal<Real>(300, 0.0, 6);
  x[120] += Real(30);
  x[200] -= Real(20);
  const double rate = 100.0;
  // The spike's acceleration is 2·h·rate² = 6e5 / 4e5 mm/s²; the path's own is below 2e3.
  const auto flagged = filter::detect_spikes_by_acceleration(x, {.rate_hz = rate, .threshold_mm_per_s2 = 5e4});
  CHECK(flagged == std::vector<Index>{120, 200});
  // Its neighbours also exceed the threshold (h·rate² = 3e5): only the peak is flagged.
  const auto low = filter::detect_spikes_by_acceleration(x, {.rate_hz = rate, .threshold_mm_per_s2 = 1e5});
  CHECK(low == std::vector<Index>{120, 200});
  CHECK(filter::detect_spikes_by_acceleration(x, {.rate_hz = rate, .threshold_mm_per_s2 = 7e5}).empty());
  x[121] = nan_v<Real>; // the spike loses its right neighbour: neither it nor sample 119 is flagged
  CHECK(filter::detect_spikes_by_acceleration(x, {.rate_hz = rate, .threshold_mm_per_s2 = 5e4}) ==
        std::vector<Index>{200});
  CHECK_THROWS_WITH_AS(filter::detect_spikes_by_acceleration(x, {.rate_hz = 0, .threshold_mm_per_s2 = 1}),
                       doctest::Contains("rate_hz = 0"), gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("remove_spikes: fast movement is kept, spikes are replaced by the cubic prediction", Real, float,
                   double) {
  // A marker swinging at 3 m/s peak (30 mm per frame at 100 Hz) with 0.3 mm jitter: plain
  // Hampel on the positions is blind to a 20 mm spike here, the residual detector is not.
  std::mt19937 rng(11);
  std::normal_distribution<double> jitter(0.0, 0.3);
  std::vector<Real> x(600);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<Real>(600.0 * std::sin(double(i) / 20.0) + jitter(rng));
  const auto clean = x;
  CHECK(filter::detect_spikes(std::span<const Real>(x)).empty());
  const std::vector<std::size_t> at{2, 97, 250, 251 + 40, 597};
  for (std::size_t j = 0; j < at.size(); ++j) x[at[j]] += Real(j % 2 ? -20 : 20);
  const auto r = filter::remove_spikes(std::span<const Real>(x));
  CHECK(r.replaced == std::vector<Index>{2, 97, 250, 291, 597});
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::find(at.begin(), at.end(), i) == at.end())
      CHECK(same_bits(r.filtered[i], x[i]));
    else
      CHECK(std::abs(double(r.filtered[i]) - double(clean[i])) < 2.0); // back on the path
  }
  const auto plain = filter::hampel(std::span<const Real>(x), {.half_window = 5, .sigmas = 3});
  CHECK(std::find(plain.replaced.begin(), plain.replaced.end(), Index{250}) == plain.replaced.end());
  CHECK_THROWS_AS(filter::remove_spikes(std::span<const Real>(x), {.min_deviation_mm = -1}),
                  gapless::invalid_argument);
}
