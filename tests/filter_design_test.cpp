// SPDX-License-Identifier: MIT
// Butterworth and Chebyshev II designs: coefficients against SciPy 1.10 (butter / cheby2,
// output='sos'), then the properties every design must have, then the errors.
#include <doctest/doctest.h>

#include <gapless/filter/design.hpp>

#include "golden/filter_golden.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace filter = gapless::filter;
namespace golden = gapless_golden::filter;

namespace {

template <class Real>
filter::sos<Real> make(const char* family, const char* band, int order, double rs, double f1, double f2, double rate) {
  const bool butter = std::strcmp(family, "butterworth") == 0;
  const std::string b = band;
  if (b == "lowpass")
    return butter ? filter::butterworth_lowpass<Real>(order, f1, rate) : filter::chebyshev2_lowpass<Real>(order, rs, f1, rate);
  if (b == "highpass")
    return butter ? filter::butterworth_highpass<Real>(order, f1, rate)
                  : filter::chebyshev2_highpass<Real>(order, rs, f1, rate);
  if (b == "bandpass")
    return butter ? filter::butterworth_bandpass<Real>(order, f1, f2, rate)
                  : filter::chebyshev2_bandpass<Real>(order, rs, f1, f2, rate);
  return butter ? filter::butterworth_bandstop<Real>(order, f1, f2, rate)
                : filter::chebyshev2_bandstop<Real>(order, rs, f1, f2, rate);
}

template <class Real>
std::array<double, 6> row(const filter::sos<Real>& f, std::size_t s) {
  const auto& c = f[s];
  return {double(c.b0), double(c.b1), double(c.b2), double(c.a0), double(c.a1), double(c.a2)};
}

// Relative coefficient tolerance: the design is computed in double either way; float only rounds.
template <class Real>
constexpr double coefficient_tolerance = std::is_same_v<Real, float> ? 1.5e-7 : 1e-12;

template <class Real>
constexpr double response_tolerance = std::is_same_v<Real, float> ? 2e-5 : 1e-11;

} // namespace

TEST_CASE_TEMPLATE("designs: coefficients equal SciPy butter / cheby2 (output='sos')", Real, float, double) {
  double worst = 0.0;
  std::size_t compared = 0;
  for (const auto& d : golden::designs) {
    CAPTURE(d.family);
    CAPTURE(d.band);
    CAPTURE(d.order);
    CAPTURE(d.f1_hz);
    CAPTURE(d.f2_hz);
    CAPTURE(d.rate_hz);
    const auto f = make<Real>(d.family, d.band, d.order, d.rs_db, d.f1_hz, d.f2_hz, d.rate_hz);
    REQUIRE(f.size() == d.sections);
    for (std::size_t s = 0; s < d.sections; ++s) {
      const auto got = row(f, s);
      const double* ref = d.sos + 6 * s;
      // The first section carries the gain, which may be tiny: its numerator is compared
      // relative to its own size.
      const double b_scale = std::max({std::abs(ref[0]), std::abs(ref[1]), std::abs(ref[2]), s == 0 ? 0.0 : 1.0});
      for (std::size_t c = 0; c < 6; ++c) {
        const double scale = c < 3 ? b_scale : std::max(1.0, std::abs(ref[c]));
        const double error = std::abs(got[c] - ref[c]) / scale;
        worst = std::max(worst, error);
        CAPTURE(s);
        CAPTURE(c);
        CHECK(error <= coefficient_tolerance<Real>);
        ++compared;
      }
    }
  }
  CHECK(compared > 1000);
  MESSAGE("largest relative coefficient difference from SciPy over " << compared << " coefficients: " << worst);
}

TEST_CASE_TEMPLATE("designs: gain 1 in the pass band, 0 at the blocked end, -3 dB at the Butterworth cutoff", Real,
                   float, double) {
  const double tol = response_tolerance<Real>;
  const double half_power = 1.0 / std::sqrt(2.0);
  for (int order = 1; order <= 10; ++order) {
    CAPTURE(order);
    const double rate = 100.0;
    const auto low = filter::butterworth_lowpass<Real>(order, 6.0, rate);
    CHECK(std::abs(low.dc_gain() - 1.0) <= tol);
    CHECK(std::abs(std::abs(low.response(0.0, rate)) - 1.0) <= tol);
    CHECK(std::abs(std::abs(low.response(6.0, rate)) - half_power) <= tol);
    CHECK(std::abs(low.response(49.999, rate)) <= 1e-3);
    CHECK(low.size() == std::size_t(order + 1) / 2);
    CHECK(low.order() == std::size_t(order));

    const auto high = filter::butterworth_highpass<Real>(order, 10.0, rate);
    CHECK(std::abs(high.dc_gain()) <= tol);
    CHECK(std::abs(std::abs(high.response(50.0, rate)) - 1.0) <= tol);
    CHECK(std::abs(std::abs(high.response(10.0, rate)) - half_power) <= tol);

    const auto pass = filter::butterworth_bandpass<Real>(order, 5.0, 15.0, rate);
    CHECK(pass.size() == std::size_t(order));
    CHECK(pass.order() == std::size_t(2 * order));
    CHECK(std::abs(pass.dc_gain()) <= tol);
    CHECK(std::abs(std::abs(pass.response(5.0, rate)) - half_power) <= tol);
    CHECK(std::abs(std::abs(pass.response(15.0, rate)) - half_power) <= tol);
    // Centre of the digital pass band: tan²(πf0/rate) = tan(πf1/rate)·tan(πf2/rate).
    const double centre = rate / std::numbers::pi *
                          std::atan(std::sqrt(std::tan(std::numbers::pi * 5.0 / rate) * std::tan(std::numbers::pi * 15.0 / rate)));
    CHECK(std::abs(std::abs(pass.response(centre, rate)) - 1.0) <= tol);

    const auto stop = filter::butterworth_bandstop<Real>(order, 5.0, 15.0, rate);
    CHECK(std::abs(stop.dc_gain() - 1.0) <= tol);
    CHECK(std::abs(std::abs(stop.response(5.0, rate)) - half_power) <= tol);
    CHECK(std::abs(stop.response(centre, rate)) <= 1e-6);
  }
}

TEST_CASE_TEMPLATE("designs: Chebyshev II stop band stays below -rs dB beyond the edge", Real, float, double) {
  const double tol = response_tolerance<Real>;
  const double rate = 100.0;
  for (int order = 1; order <= 10; ++order)
    for (double rs : {20.0, 40.0, 60.0}) {
      CAPTURE(order);
      CAPTURE(rs);
      const double floor = std::pow(10.0, -rs / 20.0) * (1.0 + 1e-6) + tol;
      const auto low = filter::chebyshev2_lowpass<Real>(order, rs, 12.0, rate);
      CHECK(std::abs(low.dc_gain() - 1.0) <= tol);
      CHECK(std::abs(std::abs(low.response(12.0, rate)) - std::pow(10.0, -rs / 20.0)) <= 1e-6 + tol);
      double worst = 0.0;
      for (double f = 12.0; f < 50.0; f += 0.05) worst = std::max(worst, std::abs(low.response(f, rate)));
      CHECK(worst <= floor);
      // The pass band is monotone and above -rs well below the edge.
      CHECK(std::abs(low.response(1.0, rate)) > std::abs(low.response(6.0, rate)) - tol);

      const auto high = filter::chebyshev2_highpass<Real>(order, rs, 12.0, rate);
      CHECK(std::abs(std::abs(high.response(50.0, rate)) - 1.0) <= tol);
      worst = 0.0;
      for (double f = 0.0; f <= 12.0; f += 0.05) worst = std::max(worst, std::abs(high.response(f, rate)));
      CHECK(worst <= floor);

      const auto stop = filter::chebyshev2_bandstop<Real>(order, rs, 10.0, 20.0, rate);
      // Order 1 with rs = 60 puts a pole at 0.9939, so 1 + a1 + a2 cancels to 2e-3 and the DC
      // gain carries 2e-11 of rounding, in SciPy too.
      CHECK(std::abs(stop.dc_gain() - 1.0) <= std::max(tol, 1e-9));
      worst = 0.0;
      for (double f = 10.0; f <= 20.0; f += 0.05) worst = std::max(worst, std::abs(stop.response(f, rate)));
      CHECK(worst <= floor);

      const auto pass = filter::chebyshev2_bandpass<Real>(order, rs, 10.0, 20.0, rate);
      worst = 0.0;
      for (double f = 0.0; f <= 10.0; f += 0.05) worst = std::max(worst, std::abs(pass.response(f, rate)));
      for (double f = 20.0; f < 50.0; f += 0.05) worst = std::max(worst, std::abs(pass.response(f, rate)));
      CHECK(worst <= floor);
    }
}

TEST_CASE_TEMPLATE("designs: every pole lies inside the unit circle", Real, float, double) {
  for (const auto& d : golden::designs) {
    const auto f = make<Real>(d.family, d.band, d.order, d.rs_db, d.f1_hz, d.f2_hz, d.rate_hz);
    for (const auto& c : f.sections()) {
      // Roots of z² + a1·z + a2.
      const std::complex<double> a1 = double(c.a1), a2 = double(c.a2);
      const auto root = std::sqrt(a1 * a1 - 4.0 * a2);
      CAPTURE(d.family);
      CAPTURE(d.band);
      CAPTURE(d.order);
      CHECK(std::abs((-a1 + root) / 2.0) < 1.0);
      CHECK(std::abs((-a1 - root) / 2.0) < 1.0);
      CHECK(c.a0 == Real(1));
    }
  }
}

TEST_CASE_TEMPLATE("designs: bad orders and cutoffs are refused with what was wrong", Real, float, double) {
  using filter::butterworth_lowpass;
  CHECK_THROWS_WITH_AS((void)butterworth_lowpass<Real>(4, 6.0, 10.0),
                       doctest::Contains("cutoff 6 Hz on a 10 Hz stream must lie strictly between 0 and the Nyquist "
                                         "frequency 5 Hz"),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)butterworth_lowpass<Real>(4, 0.0, 100.0),
 doctest::Contains("cutoff 0 Hz"),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)butterworth_lowpass<Real>(4, 50.0, 100.0),
 doctest::Contains("Nyquist frequency 50 Hz"),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)butterworth_lowpass<Real>(4, std::nan(""), 100.0),
 doctest::Contains("cutoff nan Hz"),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)butterworth_lowpass<Real>(0, 6.0, 100.0),
                       doctest::Contains("butterworth_lowpass: order 0 is outside 1 to 10"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)filter::chebyshev2_highpass<Real>(11, 40.0, 6.0, 100.0),
                       doctest::Contains("order 11 is outside 1 to 10"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)butterworth_lowpass<Real>(4, 6.0, -100.0),
 doctest::Contains("sampling rate -100 Hz"),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)filter::butterworth_bandpass<Real>(2, 12.0, 8.0, 100.0),
                       doctest::Contains("lower edge 12 Hz must be below the upper edge 8 Hz"),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)filter::butterworth_bandstop<Real>(2, 8.0, 60.0, 100.0),
                       doctest::Contains("upper edge 60 Hz on a 100 Hz stream"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)filter::chebyshev2_lowpass<Real>(4, 0.0, 6.0, 100.0),
                       doctest::Contains("stop-band attenuation 0 dB must be positive"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)filter::chebyshev2_bandpass<Real>(4, 40.0, 0.0, 6.0, 100.0),
                       doctest::Contains("lower edge 0 Hz"), gapless::invalid_argument);
  CHECK_NOTHROW((void)butterworth_lowpass<Real>(10, 49.9, 100.0));
  CHECK_NOTHROW((void)butterworth_lowpass<Real>(1, 0.01, 100.0));
}

TEST_CASE_TEMPLATE("sos: rows are normalised and checked", Real, float, double) {
  const filter::sos<Real> f{{Real(2), Real(4), Real(2), Real(2), Real(-1), Real(0.5)}};
  REQUIRE(f.size() == 1);
  CHECK(f[0].b0 == Real(1));
  CHECK(f[0].b1 == Real(2));
  CHECK(f[0].a0 == Real(1));
  CHECK(f[0].a1 == Real(-0.5));
  CHECK(f[0].a2 == Real(0.25));
  CHECK(f.order() == 2);
  CHECK(filter::sos<Real>{}.size() == 1);
  CHECK(std::abs(filter::sos<Real>{}.dc_gain() - 1.0) == 0.0);
  const auto d = filter::butterworth_lowpass<double>(5, 6.0, 100.0);
  CHECK(d.cast<Real>().size() == d.size());
  CHECK(d.cast<double>() == d);
  CHECK(d.order() == 5);
  CHECK_THROWS_WITH_AS((filter::sos<Real>{{Real(1), Real(0), Real(0), Real(0), Real(0), Real(0)}}),
                       doctest::Contains("a0 of section 0 is 0"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((filter::sos<Real>{{Real(1), std::numeric_limits<Real>::infinity(), Real(0), Real(1), Real(0),
                                           Real(0)}}),
                       doctest::Contains("coefficient 1 of section 0 is inf"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS(filter::sos<Real>(std::span<const std::array<Real, 6>>{}),
                       doctest::Contains("needs 1 to 10 sections, got 0"), gapless::invalid_argument);
}
