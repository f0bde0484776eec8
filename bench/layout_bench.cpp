// SPDX-License-Identifier: MIT
// The measurements behind docs/design/layout.md: the hot paths of gapless on the two ways
// of storing frames × markers × xyz in one Eigen matrix.
//   channel-major: column-major frames × 3M, a channel is contiguous (what gapless::clip uses)
//   frame-major:   row-major frames × 3M, a frame is contiguous (how C3D stores points)
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <random>

namespace {

template <int Order>
using storage = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Order>;

template <int Order>
storage<Order> make_data(Eigen::Index frames, Eigen::Index markers, bool with_gaps) {
  storage<Order> d(frames, 3 * markers);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (Eigen::Index c = 0; c < d.cols(); ++c)
    for (Eigen::Index r = 0; r < frames; ++r) d(r, c) = 100.0 * std::sin(0.01 * double(r) + double(c)) + noise(rng);
  if (with_gaps) {
    std::uniform_int_distribution<Eigen::Index> start(1, frames - 80), length(5, 60);
    for (Eigen::Index m = 0; m < markers; ++m)
      for (int k = 0; k < 5; ++k) {
        const Eigen::Index b = start(rng), e = b + length(rng);
        for (Eigen::Index r = b; r < e; ++r)
          for (int a = 0; a < 3; ++a) d(r, 3 * m + a) = std::numeric_limits<double>::quiet_NaN();
      }
  }
  return d;
}

/// Forward-backward pass of one biquad over every channel (the memory pattern of filtfilt).
template <int Order>
void filtfilt_pattern(benchmark::State& state) {
  const Eigen::Index frames = 10000, markers = state.range(0);
  auto d = make_data<Order>(frames, markers, false);
  const double b0 = 0.0675, b1 = 0.135, b2 = 0.0675, a1 = -1.143, a2 = 0.4128;
  for (auto _ : state) {
    for (Eigen::Index c = 0; c < d.cols(); ++c) {
      auto col = d.col(c);
      double z1 = 0, z2 = 0;
      for (Eigen::Index r = 0; r < frames; ++r) {
        const double x = col(r), y = b0 * x + z1;
        z1 = b1 * x - a1 * y + z2;
        z2 = b2 * x - a2 * y;
        col(r) = y;
      }
      z1 = z2 = 0;
      for (Eigen::Index r = frames - 1; r >= 0; --r) {
        const double x = col(r), y = b0 * x + z1;
        z1 = b1 * x - a1 * y + z2;
        z2 = b2 * x - a2 * y;
        col(r) = y;
      }
    }
    benchmark::DoNotOptimize(d.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * frames * 3 * markers);
}

/// Scan every marker for NaN runs and fill them linearly (the memory pattern of gap filling).
template <int Order>
void gap_fill_pattern(benchmark::State& state) {
  const Eigen::Index frames = 10000, markers = state.range(0);
  const auto raw = make_data<Order>(frames, markers, true);
  storage<Order> d = raw;
  for (auto _ : state) {
    state.PauseTiming();
    d = raw;
    state.ResumeTiming();
    for (Eigen::Index m = 0; m < markers; ++m) {
      Eigen::Index r = 0;
      while (r < frames) {
        if (!std::isnan(d(r, 3 * m))) {
          ++r;
          continue;
        }
        const Eigen::Index b = r;
        while (r < frames && std::isnan(d(r, 3 * m))) ++r;
        if (b == 0 || r == frames) continue;
        for (int a = 0; a < 3; ++a) {
          const double x0 = d(b - 1, 3 * m + a), x1 = d(r, 3 * m + a);
          for (Eigen::Index k = b; k < r; ++k)
            d(k, 3 * m + a) = x0 + (x1 - x0) * double(k - b + 1) / double(r - b + 1);
        }
      }
    }
    benchmark::DoNotOptimize(d.data());
  }
  state.SetItemsProcessed(state.iterations() * frames * markers);
}

/// Per frame: centroid of all markers (the memory pattern of rigid-body fits and per-frame
/// transforms).
template <int Order>
void per_frame_pattern(benchmark::State& state) {
  const Eigen::Index frames = 10000, markers = state.range(0);
  const auto d = make_data<Order>(frames, markers, false);
  for (auto _ : state) {
    double total = 0;
    for (Eigen::Index r = 0; r < frames; ++r) {
      double cx = 0, cy = 0, cz = 0;
      for (Eigen::Index m = 0; m < markers; ++m) {
        cx += d(r, 3 * m);
        cy += d(r, 3 * m + 1);
        cz += d(r, 3 * m + 2);
      }
      total += cx + cy + cz;
    }
    benchmark::DoNotOptimize(total);
  }
  state.SetItemsProcessed(state.iterations() * frames * markers);
}

} // namespace

BENCHMARK(filtfilt_pattern<Eigen::ColMajor>)->Name("layout/filtfilt/channel_major")->Arg(41)->Arg(80);
BENCHMARK(filtfilt_pattern<Eigen::RowMajor>)->Name("layout/filtfilt/frame_major")->Arg(41)->Arg(80);
BENCHMARK(gap_fill_pattern<Eigen::ColMajor>)->Name("layout/gap_fill/channel_major")->Arg(41)->Arg(80);
BENCHMARK(gap_fill_pattern<Eigen::RowMajor>)->Name("layout/gap_fill/frame_major")->Arg(41)->Arg(80);
BENCHMARK(per_frame_pattern<Eigen::ColMajor>)->Name("layout/per_frame/channel_major")->Arg(41)->Arg(80);
BENCHMARK(per_frame_pattern<Eigen::RowMajor>)->Name("layout/per_frame/frame_major")->Arg(41)->Arg(80);
