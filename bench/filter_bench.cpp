// SPDX-License-Identifier: MIT
// filtfilt of a 4th-order Butterworth (6 Hz at 100 Hz): one channel of 100 000 samples (the
// job SciPy's filtfilt / sosfiltfilt are timed on by bench/scipy_filtfilt.py), and every
// channel of a 41-marker clip of 10 000 frames on 1 and 2 threads. items_per_second counts
// samples (frames × channels).
#include <benchmark/benchmark.h>

#include <gapless/filter.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

std::vector<double> noisy_signal(std::size_t n, unsigned seed) {
  std::vector<double> x(n);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (std::size_t i = 0; i < n; ++i) x[i] = 200.0 * std::sin(0.013 * double(i) + double(seed)) + noise(rng);
  return x;
}

const gapless::clip<double>& clip_41_markers() {
  static const gapless::clip<double> c = [] {
    std::vector<std::string> names;
    for (int m = 0; m < 41; ++m) names.push_back(std::string("M").append(std::to_string(m))); // not "M" + ...: GCC 12 -Wrestrict false positive
    gapless::clip<double> out(names, 10000, {100.0, 1});
    for (gapless::index_type ch = 0; ch < out.data().cols(); ++ch) {
      const auto x = noisy_signal(10000, static_cast<unsigned>(ch));
      for (gapless::index_type r = 0; r < 10000; ++r) out.data()(r, ch) = x[static_cast<std::size_t>(r)];
    }
    return out;
  }();
  return c;
}

void filtfilt_one_channel(benchmark::State& state) {
  const auto lowpass = gapless::filter::butterworth_lowpass<double>(4, 6.0, 100.0);
  const auto x = noisy_signal(100000, 1);
  for (auto _ : state) {
    auto y = gapless::filter::filtfilt(std::span<const double>(x), lowpass, gapless::filter::padding::scipy{});
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(x.size()));
}

void filtfilt_clip(benchmark::State& state) {
  const auto lowpass = gapless::filter::butterworth_lowpass<double>(4, 6.0, 100.0);
  const auto& c = clip_41_markers();
  const auto threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    auto result = gapless::filter::filtfilt(c, lowpass, gapless::filter::padding::matlab{}, {.threads = threads});
    benchmark::DoNotOptimize(result.clip.data().data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.data().size()));
}

} // namespace

BENCHMARK(filtfilt_one_channel)->Name("filtfilt/butterworth4/one_channel_100000");
BENCHMARK(filtfilt_clip)->Name("filtfilt/butterworth4/clip_41x10000/threads")->Arg(1)->Arg(2)->UseRealTime();
