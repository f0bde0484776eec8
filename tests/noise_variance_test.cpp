// SPDX-License-Identifier: MIT
// The noise variance from second differences: white noise of known σ on a slow movement comes
// back within a few per cent, for a channel and for a clip (pooled, positions only unless
// asked), gaps skipped, and none when there is nothing to estimate from.
#include <doctest/doctest.h>

#include <gapless/filter/noise.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

using gapless::axis;
using gapless::clip;
using gapless::index_type;
namespace filter = gapless::filter;

namespace {

/// A 0.5 Hz sway of 100 mm at 100 Hz plus white Gaussian noise of `sigma` mm.
template <class Real>
std::vector<Real> noisy_sway(std::size_t n, double sigma, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<Real> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = Real(100.0 * std::sin(2 * std::numbers::pi * 0.5 * double(i) / 100.0) + noise(random));
  return x;
}

} // namespace

TEST_CASE_TEMPLATE("noise_variance: white noise of known sigma comes back within a few per cent", Real, float, double) {
  for (const double sigma : {0.3, 1.0, 3.0}) {
    const auto x = noisy_sway<Real>(100000, sigma, 7);
    const auto estimate = filter::noise_variance(x);
    REQUIRE(estimate.has_value());
    CHECK(*estimate == doctest::Approx(sigma * sigma).epsilon(0.05));
  }
  // Gaps are skipped: a difference touching a NaN is left out, not bridged.
  auto gappy = noisy_sway<Real>(100000, 1.0, 8);
  for (std::size_t i = 1000; i < 3000; ++i) gappy[i] = std::numeric_limits<Real>::quiet_NaN();
  CHECK(*filter::noise_variance(gappy) == doctest::Approx(1.0).epsilon(0.05));
  // Nothing to estimate from: no three consecutive valid samples.
  CHECK_FALSE(filter::noise_variance(std::vector<Real>{1, 2}).has_value());
  CHECK_FALSE(filter::noise_variance(std::vector<Real>{1, std::numeric_limits<Real>::quiet_NaN(), 3, 4}).has_value());
}

TEST_CASE_TEMPLATE("noise_variance of a clip: every position channel pooled, model outputs on request", Real, float,
                   double) {
  clip<Real> c({"A", "B", "LKneeAngles"}, 20000, {100.0, 1});
  for (index_type m = 0; m < 2; ++m)
    for (int a = 0; a < 3; ++a) {
      const auto x = noisy_sway<Real>(20000, 2.0, unsigned(10 + 3 * m + a));
      auto channel = c.channel_span(m, static_cast<axis>(a));
      std::copy(x.begin(), x.end(), channel.begin());
    }
  // The "angles" are far noisier than the markers: pooled, they would raise the estimate.
  for (int a = 0; a < 3; ++a) {
    const auto x = noisy_sway<Real>(20000, 20.0, unsigned(30 + a));
    auto channel = c.channel_span(2, static_cast<axis>(a));
    std::copy(x.begin(), x.end(), channel.begin());
  }
  c.set_role(2, gapless::point_role::angle);
  CHECK(*filter::noise_variance(c) == doctest::Approx(4.0).epsilon(0.05));
  CHECK(*filter::noise_variance(c, {.model_outputs = true}) > 5.0);
  // The clip's estimate pools the differences: for one marker it is the estimate over its three
  // channels laid end to end, a NaN between them so that no difference straddles two.
  clip<Real> one = c.select_markers({"A"});
  std::vector<Real> joined;
  for (int a = 0; a < 3; ++a) {
    const auto ch = one.channel_span(0, static_cast<axis>(a));
    joined.insert(joined.end(), ch.begin(), ch.end());
    joined.push_back(std::numeric_limits<Real>::quiet_NaN());
  }
  CHECK(*filter::noise_variance(one) == *filter::noise_variance(joined));
  CHECK_FALSE(filter::noise_variance(clip<Real>({"A"}, 2, {100.0, 1})).has_value());
}
