// SPDX-License-Identifier: MIT
// SOS cascade state, sosfilt, sosfilt_zi and filtfilt: golden values from SciPy 1.10 and
// Octave (tests/golden/generate_filter.py), then properties, the many-channel path, errors.
#include <doctest/doctest.h>

#include <gapless/filter/design.hpp>
#include <gapless/filter/filtfilt.hpp>
#include <gapless/filter/sos.hpp>

#include "golden/filter_golden.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace filter = gapless::filter;
namespace golden = gapless_golden::filter;
namespace padding = gapless::filter::padding;

namespace {

template <class Real>
filter::sos<Real> make(const golden::filter_case& f) {
  const bool butter = std::strcmp(f.family, "butterworth") == 0;
  const std::string b = f.band;
  if (b == "lowpass")
    return butter ? filter::butterworth_lowpass<Real>(f.order, f.f1_hz, f.rate_hz)
                  : filter::chebyshev2_lowpass<Real>(f.order, f.rs_db, f.f1_hz, f.rate_hz);
  if (b == "highpass")
    return butter ? filter::butterworth_highpass<Real>(f.order, f.f1_hz, f.rate_hz)
                  : filter::chebyshev2_highpass<Real>(f.order, f.rs_db, f.f1_hz, f.rate_hz);
  if (b == "bandpass")
    return butter ? filter::butterworth_bandpass<Real>(f.order, f.f1_hz, f.f2_hz, f.rate_hz)
                  : filter::chebyshev2_bandpass<Real>(f.order, f.rs_db, f.f1_hz, f.f2_hz, f.rate_hz);
  return butter ? filter::butterworth_bandstop<Real>(f.order, f.f1_hz, f.f2_hz, f.rate_hz)
                : filter::chebyshev2_bandstop<Real>(f.order, f.rs_db, f.f1_hz, f.f2_hz, f.rate_hz);
}

template <class Real>
std::vector<Real> golden_signal() {
  return std::vector<Real>(golden::signal, golden::signal + golden::signal_length);
}

// Largest |got − ref| relative to the reference's scale (max(1, max |ref|)).
template <class Real>
double difference(const std::vector<Real>& got, const double* ref) {
  double scale = 1.0, worst = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i) scale = std::max(scale, std::abs(ref[i]));
  for (std::size_t i = 0; i < got.size(); ++i) worst = std::max(worst, std::abs(double(got[i]) - ref[i]));
  return worst / scale;
}

// Double: the 1e-10 asked of filtered signals. Float: coefficients and arithmetic in float; the
// band filters with poles near the unit circle amplify rounding most.
template <class Real>
constexpr double signal_tolerance = std::is_same_v<Real, float> ? 5e-5 : 1e-10;

template <class Real>
std::vector<Real> noise(std::size_t n, unsigned seed, double mean = 0.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(mean, 1.0);
  std::vector<Real> x(n);
  for (auto& v : x) v = Real(normal(rng));
  return x;
}

// Data first, then the filter, then the options (docs/design/decisions.md, "One order, one
// shape"). The filter-first order of earlier versions must fail to compile, not find another
// overload; each check beside its data-first twin, so that a typo cannot make both false.
template <class Real>
concept filter_first_filtfilt = requires(const filter::sos<Real>& f, const std::vector<Real>& v, std::span<const Real> x) {
  filter::filtfilt(f, v);
  filter::filtfilt(f, x, padding::scipy{});
};
template <class Real>
concept data_first_filtfilt = requires(const filter::sos<Real>& f, const std::vector<Real>& v, std::span<const Real> x) {
  filter::filtfilt(v, f);
  filter::filtfilt(x, f, padding::scipy{});
};
template <class Real>
concept filter_first_in_place = requires(const filter::sos<Real>& f, std::span<Real> x, filter::sos_state<Real>& z) {
  filter::filtfilt_in_place(f, x);
  filter::sosfilt_in_place(f, x, z);
};
template <class Real>
concept data_first_in_place = requires(const filter::sos<Real>& f, std::span<Real> x, filter::sos_state<Real>& z) {
  filter::filtfilt_in_place(x, f);
  filter::sosfilt_in_place(x, f, z);
};
template <class Real>
concept filter_first_sosfilt = requires(const filter::sos<Real>& f, const std::vector<Real>& v, std::span<const Real> x,
                                        filter::sos_state<Real>& z) {
  filter::sosfilt(f, v);
  filter::sosfilt(f, x, z);
};
template <class Real>
concept data_first_sosfilt = requires(const filter::sos<Real>& f, const std::vector<Real>& v, std::span<const Real> x,
                                      filter::sos_state<Real>& z) {
  filter::sosfilt(v, f);
  filter::sosfilt(x, f, z);
};
template <class Real>
concept filter_first_many = requires(const filter::sos<Real>& f, std::span<const std::span<Real>> channels) {
  filter::filtfilt_many(f, channels);
};
template <class Real>
concept filter_first_many_outputs = requires(const filter::sos<Real>& f, std::span<const std::span<const Real>> in,
                                             std::span<const std::span<Real>> out) {
  filter::filtfilt_many(f, in, out, padding::scipy{});
};
template <class Real>
concept data_first_many = requires(const filter::sos<Real>& f, std::span<const std::span<Real>> channels,
                                   std::span<const std::span<const Real>> in, std::span<const std::span<Real>> out) {
  filter::filtfilt_many(channels, f);
  filter::filtfilt_many(in, out, f, padding::scipy{});
};
static_assert(data_first_filtfilt<double> && data_first_in_place<double> && data_first_sosfilt<double> &&
              data_first_many<double> && data_first_many<float>);
static_assert(!filter_first_filtfilt<double> && !filter_first_in_place<double> && !filter_first_sosfilt<double> &&
              !filter_first_many<double> && !filter_first_many_outputs<double> && !filter_first_filtfilt<float>);

} // namespace

TEST_CASE_TEMPLATE("sosfilt, sosfilt_zi and filtfilt equal SciPy and Octave on the golden signal", Real, float,
                   double) {
  const auto x = golden_signal<Real>();
  const double tol = signal_tolerance<Real>;
  double worst_scipy = 0.0, worst_ba = 0.0, worst_octave = 0.0;
  std::size_t octave_cases = 0;
  for (const auto& g : golden::filters) {
    CAPTURE(g.name);
    const auto f = make<Real>(g);
    REQUIRE(f.size() == g.sections);

    const auto zi = filter::sosfilt_zi(f);
    for (std::size_t s = 0; s < f.size(); ++s) {
      CHECK(std::abs(double(zi[s][0]) - g.zi[2 * s]) <= tol * std::max(1.0, std::abs(g.zi[2 * s])));
      CHECK(std::abs(double(zi[s][1]) - g.zi[2 * s + 1]) <= tol * std::max(1.0, std::abs(g.zi[2 * s + 1])));
    }

    const auto one_pass = filter::sosfilt(x, f);
    auto state = zi.scaled(x[0]);
    const auto from_steady = filter::sosfilt(x, f, state);
    const double d_pass = difference(one_pass, g.sosfilt), d_steady = difference(from_steady, g.sosfilt_x0);
    CHECK(d_pass <= tol);
    CHECK(d_steady <= tol);
    for (std::size_t s = 0; s < f.size(); ++s) {
      CHECK(std::abs(double(state[s][0]) - g.zf[2 * s]) <= tol * 100.0);
      CHECK(std::abs(double(state[s][1]) - g.zf[2 * s + 1]) <= tol * 100.0);
    }

    const auto scipy = filter::filtfilt(x, f, padding::scipy{});
    const auto matlab = filter::filtfilt(x, f, padding::matlab{});
    const auto by_length = filter::filtfilt(x, f, padding::odd{.length = 3 * f.order()});
    const auto even = filter::filtfilt(x, f, padding::even{.length = 20});
    const auto constant = filter::filtfilt(x, f, padding::constant{.length = 7});
    const auto none = filter::filtfilt(x, f, padding::none{});
    const double d[] = {difference(scipy, g.scipy),     difference(matlab, g.padlen_3n),
                        difference(by_length, g.padlen_3n), difference(even, g.even_20),
                        difference(constant, g.constant_7), difference(none, g.no_pad)};
    for (double v : d) {
      CHECK(v <= tol);
      worst_scipy = std::max(worst_scipy, v);
    }
    worst_scipy = std::max({worst_scipy, d_pass, d_steady});
    CHECK(matlab == by_length);
    CHECK(matlab != scipy); // the two conventions really differ near the ends

    if (g.ba_default != nullptr) {
      const double a = difference(scipy, g.ba_default), b = difference(matlab, g.ba_matlab);
      CHECK(a <= tol);
      CHECK(b <= tol);
      worst_ba = std::max({worst_ba, a, b});
    }
    if (g.octave != nullptr) {
      const double o = difference(matlab, g.octave);
      CHECK(o <= tol);
      worst_octave = std::max(worst_octave, o);
      ++octave_cases;
    }
  }
  if (octave_cases == 0)
    MESSAGE("tests/golden/filter_golden.hpp holds no Octave values (generated without --octave)");
  MESSAGE("largest difference / signal scale: SciPy sosfilt+sosfiltfilt " << worst_scipy << ", SciPy filtfilt(b, a) "
                                                                          << worst_ba << ", Octave filtfilt "
                                                                          << worst_octave);
}

TEST_CASE_TEMPLATE("sosfilt: blocks with a carried state equal one pass; reset is idempotent", Real, float, double) {
  const auto f = filter::butterworth_lowpass<Real>(6, 8.0, 100.0);
  const auto x = noise<Real>(500, 7, 3.0);
  const auto whole = filter::sosfilt(x, f);

  filter::sos_state<Real> state(f);
  std::vector<Real> blocks(x.begin(), x.end());
  auto span = std::span<Real>(blocks);
  filter::sosfilt_in_place(span.first(123), f, state);
  filter::sosfilt_in_place(span.subspan(123, 200), f, state);
  filter::sosfilt_in_place(span.subspan(323), f, state);
  CHECK(blocks == whole);

  // After reset the state filters like a new one, and resetting twice changes nothing more.
  state.reset();
  const auto again = filter::sosfilt(x, f, state);
  CHECK(again == whole);
  state.reset();
  const auto reset_once = state;
  state.reset();
  CHECK(state == reset_once);
  CHECK(state == filter::sos_state<Real>(f));
  CHECK(filter::sosfilt(x, f, state) == whole);
}

TEST_CASE_TEMPLATE("sosfilt_zi: a constant input starting from zi·c stays in steady state", Real, float, double) {
  const double tol = std::is_same_v<Real, float> ? 2e-4 : 1e-11;
  for (int order = 1; order <= 10; ++order) {
    CAPTURE(order);
    for (const auto& f : {filter::butterworth_lowpass<Real>(order, 6.0, 100.0),
                          filter::chebyshev2_bandstop<Real>(order, 40.0, 10.0, 20.0, 100.0),
                          filter::butterworth_highpass<Real>(order, 3.0, 100.0)}) {
      const Real c = Real(-250.5);
      const std::vector<Real> x(64, c);
      const auto zi = filter::sosfilt_zi(f);
      auto state = zi.scaled(c);
      const auto y = filter::sosfilt(x, f, state);
      const double expected = double(c) * f.dc_gain();
      for (Real v : y) CHECK(std::abs(double(v) - expected) <= tol * 250.5);
      for (std::size_t s = 0; s < f.size(); ++s) {
        CHECK(std::abs(double(state[s][0] - zi[s][0] * c)) <= tol * 250.5);
        CHECK(std::abs(double(state[s][1] - zi[s][1] * c)) <= tol * 250.5);
      }
    }
  }
}

TEST_CASE_TEMPLATE("sosfilt: the impulse response decays", Real, float, double) {
  for (const auto& f : {filter::butterworth_lowpass<Real>(4, 6.0, 100.0), filter::butterworth_lowpass<Real>(10, 2.0, 100.0),
                        filter::chebyshev2_bandpass<Real>(8, 60.0, 5.0, 12.0, 100.0),
                        filter::butterworth_bandstop<Real>(10, 20.0, 30.0, 250.0)}) {
    std::vector<Real> impulse(3000, Real(0));
    impulse[0] = Real(1);
    const auto h = filter::sosfilt(impulse, f);
    double head = 0.0, tail = 0.0;
    for (std::size_t i = 0; i < 300; ++i) head = std::max(head, std::abs(double(h[i])));
    for (std::size_t i = 2500; i < h.size(); ++i) tail = std::max(tail, std::abs(double(h[i])));
    CHECK(head > 1e-3);
    CHECK(tail <= 1e-9 * head);
  }
}

TEST_CASE_TEMPLATE("filtfilt: zero phase (cross-correlation of input and output peaks at lag 0)", Real, float, double) {
  // A band-limited input: 0.7–3 Hz sines with unequal phases, well inside the 8 Hz pass band.
  const std::size_t n = 1000;
  std::vector<Real> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / 100.0;
    x[i] = Real(30.0 * std::sin(2 * std::numbers::pi * 0.7 * t + 0.3) + 12.0 * std::sin(2 * std::numbers::pi * 1.9 * t + 2.0) +
                5.0 * std::sin(2 * std::numbers::pi * 3.1 * t + 4.1));
  }
  const auto f = filter::butterworth_lowpass<Real>(4, 8.0, 100.0);
  const auto peak_lag = [&](const std::vector<Real>& y) {
    int best = 0;
    double best_value = -1e300;
    for (int lag = -20; lag <= 20; ++lag) {
      double sum = 0.0;
      for (std::size_t i = 50; i + 50 < n; ++i) sum += double(x[i]) * double(y[std::size_t(int(i) + lag)]);
      if (sum > best_value) best_value = sum, best = lag;
    }
    return best;
  };
  CHECK(peak_lag(filter::filtfilt(x, f, padding::matlab{})) == 0);
  CHECK(peak_lag(filter::filtfilt(x, f, padding::scipy{})) == 0);
  CHECK(peak_lag(filter::sosfilt(x, f)) > 0); // one pass lags: the check can tell
}

TEST_CASE_TEMPLATE("filtfilt: DC passes unchanged; in-place equals the copy", Real, float, double) {
  const double tol = std::is_same_v<Real, float> ? 1e-4 : 1e-12;
  const auto f = filter::butterworth_lowpass<Real>(5, 6.0, 100.0);
  const std::vector<Real> flat(100, Real(1234.5));
  for (const filter::padding_policy p : std::vector<filter::padding_policy>{
           padding::matlab{}, padding::scipy{}, padding::odd{.length = 30}, padding::even{.length = 30},
           padding::constant{.length = 30}, padding::none{}}) {
    const auto y = filter::filtfilt(flat, f, p);
    REQUIRE(y.size() == flat.size());
    for (Real v : y) CHECK(std::abs(double(v) - 1234.5) <= tol * 1234.5);
  }
  const auto x = noise<Real>(400, 11, 50.0);
  auto in_place = x;
  filter::filtfilt_in_place(std::span<Real>(in_place), f, padding::scipy{});
  CHECK(in_place == filter::filtfilt(x, f, padding::scipy{}));
}

TEST_CASE_TEMPLATE("filtfilt_many equals filtfilt channel by channel, bit for bit", Real, float, double) {
  // Lengths and channel counts on and off the multiples of the 8- and 16-wide register transposes.
  for (const auto& shape : std::vector<std::pair<std::size_t, std::size_t>>{{257, 1}, {257, 5}, {257, 37}, {257, 70}, {1024, 16}, {1024, 17}, {95, 33}}) {
    const std::size_t n = shape.first, channels = shape.second;
    CAPTURE(n);
    CAPTURE(channels);
    std::vector<std::vector<Real>> data;
    for (std::size_t c = 0; c < channels; ++c) data.push_back(noise<Real>(n, unsigned(100 + c), double(c) * 10.0));
    for (const auto& f : {filter::butterworth_lowpass<Real>(4, 6.0, 100.0), filter::chebyshev2_bandpass<Real>(5, 40.0, 4.0, 15.0, 100.0),
                          filter::butterworth_lowpass<Real>(3, 10.0, 100.0)}) {
      for (const filter::padding_policy p : std::vector<filter::padding_policy>{
               padding::matlab{}, padding::scipy{}, padding::even{.length = 9}, padding::constant{.length = 40},
               padding::none{}}) {
        auto copy = data;
        std::vector<std::span<Real>> spans;
        for (auto& v : copy) spans.emplace_back(v);
        filter::filtfilt_many(std::span<const std::span<Real>>(spans), f, p);
        bool identical = true;
        for (std::size_t c = 0; c < channels; ++c) identical = identical && copy[c] == filter::filtfilt(data[c], f, p);
        CHECK(identical);
      }
    }
  }
  std::vector<std::span<Real>> none;
  CHECK_NOTHROW(filter::filtfilt_many(std::span<const std::span<Real>>(none),
                                      filter::butterworth_lowpass<Real>(4, 6.0, 100.0)));
}

TEST_CASE_TEMPLATE("filtfilt_many into separate outputs leaves the inputs and equals in place", Real, float, double) {
  const auto f = filter::butterworth_lowpass<Real>(4, 6.0, 100.0);
  std::vector<std::vector<Real>> data, outputs(21, std::vector<Real>(300, Real(-1)));
  for (unsigned c = 0; c < 21; ++c) data.push_back(noise<Real>(300, 7 + c, 5.0 * c));
  const auto original = data;
  std::vector<std::span<const Real>> in;
  std::vector<std::span<Real>> out, self;
  for (std::size_t c = 0; c < data.size(); ++c) {
    in.emplace_back(data[c]);
    out.emplace_back(outputs[c]);
  }
  filter::filtfilt_many(std::span<const std::span<const Real>>(in), std::span<const std::span<Real>>(out), f, padding::scipy{});
  CHECK(data == original);
  for (auto& v : data) self.emplace_back(v);
  filter::filtfilt_many(std::span<const std::span<Real>>(self), f, padding::scipy{});
  CHECK(outputs == data);
  out.pop_back();
  CHECK_THROWS_WITH_AS(filter::filtfilt_many(std::span<const std::span<const Real>>(in), std::span<const std::span<Real>>(out), f),
                       doctest::Contains("21 inputs but 20 outputs"), gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("filtfilt: pad lengths, minimum lengths and too-short signals", Real, float, double) {
  const auto even_order = filter::butterworth_lowpass<Real>(4, 6.0, 100.0);
  const auto odd_order = filter::butterworth_lowpass<Real>(3, 6.0, 100.0);
  const auto band = filter::butterworth_bandpass<Real>(3, 2.0, 9.0, 100.0);
  CHECK(filter::pad_length(even_order, padding::matlab{}) == 12);
  CHECK(filter::pad_length(even_order, padding::scipy{}) == 15);
  CHECK(filter::pad_length(odd_order, padding::matlab{}) == 9);
  CHECK(filter::pad_length(odd_order, padding::scipy{}) == 12);
  CHECK(filter::pad_length(band, padding::matlab{}) == 18);
  CHECK(filter::pad_length(band, padding::scipy{}) == 21);
  CHECK(filter::pad_length(even_order, padding::even{.length = 4}) == 4);
  CHECK(filter::pad_length(even_order, padding::none{}) == 0);
  CHECK(filter::minimum_length(even_order, padding::matlab{}) == 13);
  CHECK(filter::minimum_length(even_order, padding::scipy{}) == 16);
  CHECK(filter::minimum_length(even_order, padding::none{}) == 1);

  const auto x = noise<Real>(13, 3);
  CHECK(filter::filtfilt(x, even_order, padding::matlab{}).size() == 13);
  CHECK_THROWS_WITH_AS((void)filter::filtfilt(x, even_order, padding::scipy{}),
                       doctest::Contains("a signal of 13 samples is too short for padding::scipy with 15 padded "
                                         "samples per end; it needs at least 16 samples"),
                       gapless::invalid_argument);
  const std::vector<Real> short_x(x.begin(), x.begin() + 12);
  CHECK_THROWS_WITH_AS((void)filter::filtfilt(short_x, even_order, padding::matlab{}),
                       doctest::Contains("a signal of 12 samples is too short for padding::matlab with 12"),
                       gapless::invalid_argument);
  CHECK_THROWS_AS((void)filter::filtfilt(std::vector<Real>{}, even_order, padding::none{}), gapless::invalid_argument);
  CHECK(filter::filtfilt(std::vector<Real>{Real(2)}, even_order, padding::none{}).size() == 1);

  std::vector<Real> a(20, Real(1)), b(21, Real(1));
  std::vector<std::span<Real>> spans{std::span<Real>(a), std::span<Real>(b)};
  CHECK_THROWS_WITH_AS(filter::filtfilt_many(std::span<const std::span<Real>>(spans), even_order),
                       doctest::Contains("channel 1 has 21 input and 21 output samples but channel 0 has 20"), gapless::invalid_argument);

  filter::sos_state<Real> wrong(1);
  CHECK_THROWS_WITH_AS((void)filter::sosfilt(x, even_order, wrong),
                       doctest::Contains("the state has 1 sections but the filter has 2"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS(filter::sos_state<Real>(11), doctest::Contains("needs 1 to 10 sections, got 11"),
                       gapless::invalid_argument);
  const filter::sos<Real> integrator{{Real(1), Real(0), Real(0), Real(1), Real(-1), Real(0)}};
  CHECK_THROWS_WITH_AS((void)filter::sosfilt_zi(integrator), doctest::Contains("section 0 has a pole at z = 1"),
                       gapless::invalid_argument);
}
