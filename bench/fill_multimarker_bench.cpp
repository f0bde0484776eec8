// SPDX-License-Identifier: MIT
// The job "fill a 41-marker, 10 s clip at 100 Hz with 5 % of its samples missing" with every
// multi-marker method and auto (fill_clip/<method>), on one core. The clip is 8 rigid
// clusters of markers (head, trunk, upper arms, forearms, hands) moving like an upper body,
// each marker with 0.5 mm of jitter, and gaps of 5–60 frames at random places (fixed seed).
// items_per_second counts frames of the clip.
#include <benchmark/benchmark.h>

#include <gapless/fill.hpp>
#include <gapless/interp.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

const gapless::clip<double>& gappy_clip() {
  static const gapless::clip<double> c = [] {
    constexpr int markers = 41, frames = 1000;
    std::vector<std::string> names;
    for (int m = 0; m < markers; ++m) names.push_back(std::string("M").append(std::to_string(m)));
    gapless::clip<double> out(names, frames, {100.0, 1});
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> offset(-80, 80);
    std::normal_distribution<double> jitter(0.0, 0.5);
    const int cluster_of[markers] = {0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4,
                                     5, 5, 5, 6, 6, 6, 6, 6, 6, 6, 7, 7, 7, 7, 7, 7, 7, 1, 6, 7};
    std::vector<Eigen::Vector3d> local(markers);
    for (auto& p : local) p = {offset(rng), offset(rng), offset(rng)};
    for (int r = 0; r < frames; ++r) {
      const double t = r / 100.0;
      for (int m = 0; m < markers; ++m) {
        const int k = cluster_of[m];
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(0.6 * std::sin((0.7 + 0.2 * k) * t + k), Eigen::Vector3d(0.2 * k, 1, 0.3).normalized())
                .toRotationMatrix();
        const Eigen::Vector3d origin(200 * std::sin(0.5 * t + k) + 60 * k, 150 * std::cos((0.4 + 0.1 * k) * t),
                                     1200 + 100 * std::sin(0.9 * t + 0.5 * k));
        out.set_position(r, m, R * local[std::size_t(m)] + origin + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
      }
    }
    // 5 % of marker-frames missing, in gaps of 5–60 frames away from the ends.
    std::uniform_int_distribution<int> marker(0, markers - 1), length(5, 60), start(2, frames - 62);
    long missing = 0;
    while (missing < markers * frames / 20) {
      const int m = marker(rng), b = start(rng), n = length(rng);
      for (int r = b; r < b + n; ++r)
        if (!out.is_gap(r, m)) out.set_gap(r, m), ++missing;
    }
    return out;
  }();
  return c;
}

template <class Method>
void fill_clip(benchmark::State& state, Method method) {
  const auto& raw = gappy_clip();
  for (auto _ : state) {
    auto result = gapless::fill::fill_gaps(raw, method);
    benchmark::DoNotOptimize(result.clip.data().data());
  }
  state.SetItemsProcessed(state.iterations() * raw.frames());
}

} // namespace

BENCHMARK_CAPTURE(fill_clip, spline, gapless::fill::channelwise<gapless::interp::cubic_spline<double>>{})
    ->Name("fill_clip/41x1000_5pct/spline")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fill_clip, pattern, gapless::fill::pattern{})->Name("fill_clip/41x1000_5pct/pattern")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fill_clip, rigid, gapless::fill::rigid_body{})->Name("fill_clip/41x1000_5pct/rigid")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fill_clip, pca, gapless::fill::pca{})->Name("fill_clip/41x1000_5pct/pca")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fill_clip, affine, gapless::fill::affine{})->Name("fill_clip/41x1000_5pct/affine")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fill_clip, automatic, gapless::fill::automatic{})
    ->Name("fill_clip/41x1000_5pct/auto")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
