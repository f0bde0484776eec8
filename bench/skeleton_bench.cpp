// SPDX-License-Identifier: MIT
// Inverse kinematics of the synthetic signer (the thesis's 41-marker upper body at 100 Hz, the
// thesis-41 template calibrated once on its clean markers): one frame warm-started from the
// previous one (ik/solve_frame, allocation-free), and solve_motion over a 10 000-frame take on
// 1 and 2 threads (ik/solve_motion/threads). items_per_second counts frames; real_time_factor
// is frames per second over the take's 100 Hz (the goal: ≥ 40 on one core, two cores
// ≥ 1.7 × one).
#include <benchmark/benchmark.h>

#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/ik.hpp>
#include <gapless/skeleton/template.hpp>

#include "synth/takes.hpp"

#include <cstddef>
#include <vector>

namespace {

namespace sk = gapless::skeleton;

struct signer {
  gapless::clip<double> take;
  sk::body<double> body;
};

/// "mother pretty", seed 3, repeated to 10 000 frames; the body calibrated on its first copy.
const signer& long_take() {
  static const signer s = [] {
    const auto performed = gapless::synth::perform({"mother", "pretty"}, 3).truth;
    signer out{performed, sk::calibrate(sk::templates::thesis_upper_body(), performed).skeleton};
    while (out.take.frames() < 10000) out.take.append_frames(performed);
    return out;
  }();
  return s;
}

void solve_frame(benchmark::State& state) {
  const auto& s = long_take();
  sk::ik_solver<double> solver(s.body, {});
  const auto columns = sk::marker_columns(s.body, s.take);
  Eigen::Matrix<double, 3, Eigen::Dynamic> targets;
  std::vector<double> residual(s.body.markers.size());
  sk::marker_targets(s.take, columns, 0, targets);
  auto current = solver.initial_pose(targets);
  gapless::index_type row = 0;
  for (auto _ : state) {
    sk::marker_targets(s.take, columns, row, targets);
    benchmark::DoNotOptimize(solver.solve(targets, current, residual));
    if (++row == s.take.frames()) row = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["real_time_factor"] = benchmark::Counter(double(state.iterations()) / s.take.rate(), benchmark::Counter::kIsRate);
}
BENCHMARK(solve_frame)->Name("ik/solve_frame/thesis41");

void solve_motion(benchmark::State& state) {
  const auto& s = long_take();
  sk::ik_options options;
  options.threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    auto m = sk::solve_motion(s.body, s.take, options);
    benchmark::DoNotOptimize(m.rms_mm.data());
  }
  const double frames = double(state.iterations()) * double(s.take.frames());
  state.SetItemsProcessed(static_cast<std::int64_t>(frames));
  state.counters["real_time_factor"] = benchmark::Counter(frames / s.take.rate(), benchmark::Counter::kIsRate);
}
BENCHMARK(solve_motion)->Name("ik/solve_motion/thesis41_10000/threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

} // namespace
