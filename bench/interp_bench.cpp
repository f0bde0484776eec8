// SPDX-License-Identifier: MIT
// The job "fill one channel of 100 000 frames with 10 % of its frames missing in gaps of
// 5–60 frames", one benchmark per method (fill_channel/<method>), and the same job through
// Boost.Math and GSL when they are installed (fill_channel_peer/<library>_<method>).
// items_per_second counts frames of the channel; every iteration first puts the NaNs back
// into the work buffer (the same 10 000 stores for every entry).
#include <benchmark/benchmark.h>

#include <gapless/fill.hpp>
#include <gapless/interp.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#if defined(GAPLESS_BENCH_HAVE_BOOST)
// Boost 1.74's pchip.hpp calls isnan unqualified; give it the standard one.
using std::isnan;
#include <boost/math/interpolators/makima.hpp>
#include <boost/math/interpolators/pchip.hpp>
#endif
#if defined(GAPLESS_BENCH_HAVE_GSL)
#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#endif

namespace {

constexpr std::size_t channel_frames = 100000;

/// A smooth, marker-like channel with 10 % of its frames missing in gaps of 5–60 frames, at
/// random positions (fixed seed), none touching the ends.
const std::vector<double>& raw_channel() {
  static const std::vector<double> channel = [] {
    std::vector<double> x(channel_frames);
    std::mt19937 rng(20261212);
    std::normal_distribution<double> jitter(0.0, 0.3);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double s = double(i) / 100.0;
      x[i] = 300.0 * std::sin(0.7 * s) + 80.0 * std::sin(3.1 * s + 1.0) + jitter(rng);
    }
    std::size_t missing = 0;
    std::uniform_int_distribution<std::size_t> start(100, channel_frames - 200), length(5, 60);
    while (missing < channel_frames / 10) {
      const std::size_t b = start(rng), n = length(rng);
      bool clear = true; // keep gaps apart so each has valid neighbours
      for (std::size_t i = b - 2; i < b + n + 2; ++i) clear = clear && !std::isnan(x[i]);
      if (!clear) continue;
      for (std::size_t i = b; i < b + n; ++i) x[i] = std::numeric_limits<double>::quiet_NaN();
      missing += n;
    }
    return x;
  }();
  return channel;
}

/// Puts the gaps of raw_channel() back into `work` (a filled copy of it).
void restore_gaps(std::vector<double>& work) {
  static const std::vector<std::size_t> missing = [] {
    std::vector<std::size_t> rows;
    const auto& raw = raw_channel();
    for (std::size_t i = 0; i < raw.size(); ++i)
      if (std::isnan(raw[i])) rows.push_back(i);
    return rows;
  }();
  for (const std::size_t i : missing) work[i] = std::numeric_limits<double>::quiet_NaN();
}

template <class F>
void fill_channel_gapless(benchmark::State& state) {
  const auto& raw = raw_channel();
  std::vector<double> work = raw;
  const gapless::fill::channelwise<F> method{};
  for (auto _ : state) {
    restore_gaps(work);
    auto report = gapless::fill::fill_channel(std::span<double>(work), method);
    benchmark::DoNotOptimize(report);
    benchmark::DoNotOptimize(work.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(raw.size()));
}

/// The peers' version of the job: the same scan for NaN runs, knots = valid frames, the
/// peer's interpolant built over them and evaluated at every missing frame.
template <class Build, class Evaluate>
void peer_fill(std::vector<double>& work, std::vector<double>& t, std::vector<double>& x, Build&& build,
               Evaluate&& evaluate) {
  t.clear();
  x.clear();
  for (std::size_t i = 0; i < work.size(); ++i)
    if (!std::isnan(work[i])) {
      t.push_back(double(i));
      x.push_back(work[i]);
    }
  auto f = build(t, x);
  for (std::size_t i = 0; i < work.size(); ++i)
    if (std::isnan(work[i])) work[i] = evaluate(f, double(i));
}

void fill_channel_reference_linear(benchmark::State& state) {
  // A plain loop: the floor for linear filling.
  const auto& raw = raw_channel();
  std::vector<double> work = raw;
  for (auto _ : state) {
    restore_gaps(work);
    std::size_t i = 0;
    while (i < work.size()) {
      if (!std::isnan(work[i])) {
        ++i;
        continue;
      }
      const std::size_t b = i;
      while (i < work.size() && std::isnan(work[i])) ++i;
      const double x0 = work[b - 1], x1 = work[i], step = (x1 - x0) / double(i - b + 1);
      for (std::size_t k = b; k < i; ++k) work[k] = x0 + step * double(k - b + 1);
    }
    benchmark::DoNotOptimize(work.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(raw.size()));
}

#if defined(GAPLESS_BENCH_HAVE_BOOST)
template <template <class> class BoostInterpolator>
void fill_channel_boost(benchmark::State& state) {
  const auto& raw = raw_channel();
  std::vector<double> work = raw, t, x;
  for (auto _ : state) {
    restore_gaps(work);
    peer_fill(
        work, t, x,
        [](std::vector<double>& tt, std::vector<double>& xx) {
          // Boost takes its containers by move; copy so the next iteration can reuse ours.
          return BoostInterpolator<std::vector<double>>(std::vector<double>(tt), std::vector<double>(xx));
        },
        [](const auto& f, double v) { return f(v); });
    benchmark::DoNotOptimize(work.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(raw.size()));
}
template <class C>
using boost_pchip = boost::math::interpolators::pchip<C>;
template <class C>
using boost_makima = boost::math::interpolators::makima<C>;
#endif

#if defined(GAPLESS_BENCH_HAVE_GSL)
void fill_channel_gsl(benchmark::State& state, const gsl_interp_type* type) {
  const auto& raw = raw_channel();
  std::vector<double> work = raw, t, x;
  gsl_set_error_handler_off();
  for (auto _ : state) {
    restore_gaps(work);
    gsl_interp* interp = nullptr;
    gsl_interp_accel* accel = gsl_interp_accel_alloc();
    peer_fill(
        work, t, x,
        [&](std::vector<double>& tt, std::vector<double>& xx) {
          interp = gsl_interp_alloc(type, tt.size());
          gsl_interp_init(interp, tt.data(), xx.data(), tt.size());
          return interp;
        },
        [&](gsl_interp* f, double v) { return gsl_interp_eval(f, t.data(), x.data(), v, accel); });
    gsl_interp_free(interp);
    gsl_interp_accel_free(accel);
    benchmark::DoNotOptimize(work.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(raw.size()));
}
#endif

} // namespace

namespace interp = gapless::interp;
BENCHMARK(fill_channel_gapless<interp::linear<double>>)->Name("fill_channel/linear");
BENCHMARK(fill_channel_gapless<interp::pchip<double>>)->Name("fill_channel/pchip");
BENCHMARK(fill_channel_gapless<interp::cubic_spline<double>>)->Name("fill_channel/spline");
BENCHMARK(fill_channel_gapless<interp::akima<double>>)->Name("fill_channel/akima");
BENCHMARK(fill_channel_gapless<interp::makima<double>>)->Name("fill_channel/makima");
BENCHMARK(fill_channel_gapless<interp::catmull_rom<double>>)->Name("fill_channel/catmull-rom");
BENCHMARK(fill_channel_gapless<interp::quintic_spline<double>>)->Name("fill_channel/quintic");
BENCHMARK(fill_channel_reference_linear)->Name("fill_channel_peer/plain_loop_linear");
#if defined(GAPLESS_BENCH_HAVE_BOOST)
BENCHMARK(fill_channel_boost<boost_pchip>)->Name("fill_channel_peer/boost_pchip");
BENCHMARK(fill_channel_boost<boost_makima>)->Name("fill_channel_peer/boost_makima");
#endif
#if defined(GAPLESS_BENCH_HAVE_GSL)
BENCHMARK_CAPTURE(fill_channel_gsl, linear, gsl_interp_linear)->Name("fill_channel_peer/gsl_linear");
BENCHMARK_CAPTURE(fill_channel_gsl, cspline, gsl_interp_cspline)->Name("fill_channel_peer/gsl_cspline");
BENCHMARK_CAPTURE(fill_channel_gsl, akima, gsl_interp_akima)->Name("fill_channel_peer/gsl_akima");
BENCHMARK_CAPTURE(fill_channel_gsl, steffen, gsl_interp_steffen)->Name("fill_channel_peer/gsl_steffen");
#endif
