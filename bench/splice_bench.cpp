// SPDX-License-Identifier: MIT
// The job "make the transition between two signs" (transition/<policy>/<frames>) for every
// transition policy, over a 41-marker junction at 100 Hz: two signs of 150 frames each
// (markers on smooth curves with 0.5 mm of jitter, fixed seed) and a transition of 30 frames
// (the thesis's typical length) or 80. items_per_second counts transition frames made.
#include <benchmark/benchmark.h>

#include <gapless/interp.hpp>
#include <gapless/splice.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using sign = gapless::splice::sign<double>;

sign make_sign(double t0, unsigned seed) {
  constexpr int markers = 41, frames = 150;
  std::vector<std::string> names;
  for (int m = 0; m < markers; ++m) names.push_back(std::string("M").append(std::to_string(m)));
  gapless::clip<double> c(names, frames, {100.0, 1});
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0.0, 0.5);
  for (int r = 0; r < frames; ++r) {
    const double t = t0 + r / 100.0;
    for (int m = 0; m < markers; ++m)
      c.set_position(r, m,
                     Eigen::Vector3d(200 * std::sin(0.9 * t + m) + 10 * m, 150 * std::cos((0.6 + 0.02 * m) * t),
                                     1200 + 100 * std::sin(1.3 * t + 0.3 * m)) +
                         Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
  }
  return gapless::splice::whole_take(std::move(c));
}

const sign& first_sign() {
  static const sign s = make_sign(0.0, 1);
  return s;
}
const sign& second_sign() {
  static const sign s = make_sign(1.8, 2);
  return s;
}

template <class Policy>
void transition(benchmark::State& state, Policy policy) {
  const auto frames = static_cast<gapless::index_type>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(policy.transition(first_sign(), second_sign(), frames));
  state.SetItemsProcessed(state.iterations() * frames);
}

using namespace gapless::interp;
namespace splice = gapless::splice;

BENCHMARK_CAPTURE(transition, linear, splice::interpolated<linear<double>>{.context_frames = 1})->Arg(30)->Arg(80);
BENCHMARK_CAPTURE(transition, spline, splice::interpolated<cubic_spline<double>>{})->Arg(30)->Arg(80);
BENCHMARK_CAPTURE(transition, spline_20_frames, splice::interpolated<cubic_spline<double>>{.context_frames = 20})->Arg(30);
BENCHMARK_CAPTURE(transition, akima, splice::interpolated<akima<double>>{})->Arg(30)->Arg(80);
BENCHMARK_CAPTURE(transition, makima, splice::interpolated<makima<double>>{})->Arg(30);
BENCHMARK_CAPTURE(transition, pchip, splice::interpolated<pchip<double>>{})->Arg(30);
BENCHMARK_CAPTURE(transition, catmull_rom, splice::interpolated<catmull_rom<double>>{})->Arg(30);
BENCHMARK_CAPTURE(transition, quintic, splice::interpolated<quintic_spline<double>>{.context_frames = 48})->Arg(30);
BENCHMARK_CAPTURE(transition, arched, splice::arched<>{})->Arg(30);
BENCHMARK_CAPTURE(transition, minimum_jerk, splice::minimum_jerk{})->Arg(30)->Arg(80);
BENCHMARK_CAPTURE(transition, minimum_jerk_via, splice::minimum_jerk{.via_arch_ratio = 0.1})->Arg(30);
BENCHMARK_CAPTURE(transition, cross_fade, splice::cross_fade{})->Arg(30);
BENCHMARK_CAPTURE(transition, motion_matched, splice::motion_matched{})->Arg(30)->Arg(80);
BENCHMARK_CAPTURE(transition, automatic, splice::automatic{})->Arg(30)->Arg(80);
BENCHMARK_CAPTURE(transition, rigid_spline, splice::rigid_projected<splice::interpolated<cubic_spline<double>>>{})->Arg(30);

} // namespace
