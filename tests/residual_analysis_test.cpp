// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <gapless/filter.hpp>

#include "c3d/c3d.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <filesystem>
#include <numbers>
#include <random>
#include <span>
#include <vector>

namespace filter = gapless::filter;

namespace {
template <class Real>
auto butterworth_at(double rate) {
  return [rate](std::span<const Real> x, double fc) {
    return filter::filtfilt(x, filter::butterworth_lowpass<Real>(4, fc, rate));
  };
}
} // namespace

TEST_CASE_TEMPLATE("residual analysis: white noise on a slow movement", Real, float, double) {
  const double rate = 100.0, sigma = 0.5;
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<Real> x(2000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<Real>(150.0 * std::sin(2 * std::numbers::pi * 1.5 * double(i) / rate) + noise(rng));
  const std::vector<std::span<const Real>> channels{std::span<const Real>(x)};
  const auto r = filter::residual_analysis<Real>(channels, rate, butterworth_at<Real>(rate));
  // The noise line's intercept estimates the noise, and the cutoff sits above the movement's
  // 1.5 Hz and well below Nyquist.
  CHECK(r.noise_rms == doctest::Approx(sigma).epsilon(0.2));
  CHECK(r.noise_line_slope < 0);
  CHECK(r.cutoff_hz > 1.5);
  CHECK(r.cutoff_hz < 10.0);
  CHECK(r.cutoffs_hz.size() == r.residual_rms.size());
  // The residual falls as the cutoff rises.
  CHECK(r.residual_rms.front() > r.residual_rms.back());

  // More noise, same movement: a lower cutoff.
  std::vector<Real> noisier(x.size());
  std::normal_distribution<double> more(0.0, 4 * sigma);
  for (std::size_t i = 0; i < x.size(); ++i)
    noisier[i] = static_cast<Real>(150.0 * std::sin(2 * std::numbers::pi * 1.5 * double(i) / rate) + more(rng));
  const std::vector<std::span<const Real>> noisy_channels{std::span<const Real>(noisier)};
  CHECK(filter::residual_analysis<Real>(noisy_channels, rate, butterworth_at<Real>(rate)).cutoff_hz < r.cutoff_hz);
}

TEST_CASE("residual analysis: bad grids are refused") {
  const std::vector<double> x(100, 1.0);
  const std::vector<std::span<const double>> channels{std::span<const double>(x)};
  CHECK_THROWS_WITH_AS(filter::residual_analysis<double>(channels, 100.0, butterworth_at<double>(100.0),
                                                         {.max_fraction_of_rate = 0.6}),
                       doctest::Contains("Nyquist"), gapless::invalid_argument);
}

TEST_CASE("residual analysis on real recordings: cutoffs where the literature puts them") {
  if (!gapless::testing::have_real_data()) return;
  for (const char* name : {"M1_02_v2_gest1_sample0.c3d", "Vicon.c3d", "test1.c3d"}) {
    const auto points = gapless::c3d::read(gapless::testing::real_data_dir() / name).points;
    std::vector<double> cutoffs;
    for (gapless::index_type m = 0; m < points.markers(); ++m) {
      if (!gapless::find_gaps(points, m).empty()) continue;
      std::vector<std::span<const double>> channels;
      for (int a = 0; a < 3; ++a) channels.push_back(points.channel_span(m, static_cast<gapless::axis>(a)));
      cutoffs.push_back(filter::residual_analysis<double>(channels, points.rate(), butterworth_at<double>(points.rate())).cutoff_hz);
    }
    REQUIRE(!cutoffs.empty());
    std::sort(cutoffs.begin(), cutoffs.end());
    const double median = cutoffs[cutoffs.size() / 2];
    MESSAGE(std::string(name) << ": " << cutoffs.size() << " complete markers, residual-analysis cutoff median " << median
                 << " Hz (range " << cutoffs.front() << "-" << cutoffs.back() << " Hz)");
    // Human movement at 100-128 Hz: Winter's cutoffs fall in the few-Hz to ~15 Hz range.
    CHECK(median > 1.0);
    CHECK(median < 15.0);
  }
}
