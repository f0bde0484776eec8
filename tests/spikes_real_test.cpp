// SPDX-License-Identifier: MIT
// Spike detection on the real recordings of ../shared/data/c3d: spikes of 20–50 mm injected
// (fixed seed) into complete recordings are all found by remove_spikes with its default
// settings, and no other sample is replaced. Skips, saying so, when the folder is absent.
#include <doctest/doctest.h>

#include <gapless/filter/hampel.hpp>
#include <gapless/filter/spikes.hpp>

#include "c3d/c3d.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

using Index = gapless::index_type;
namespace filter = gapless::filter;

namespace {


template <class Real>
std::vector<std::vector<Real>> channels_of(const std::string& name) {
  const auto points = gapless::c3d::read(gapless::testing::real_data_dir() / name).points;
  std::vector<std::vector<Real>> out;
  for (Index c = 0; c < points.data().cols(); ++c) {
    std::vector<Real> ch(static_cast<std::size_t>(points.frames()));
    for (Index r = 0; r < points.frames(); ++r) ch[std::size_t(r)] = static_cast<Real>(points.data()(r, c));
    out.push_back(std::move(ch));
  }
  return out;
}

template <class Real>
bool same_bits(Real a, Real b) {
  return std::memcmp(&a, &b, sizeof(Real)) == 0;
}

struct injection {
  std::size_t channel;
  Index frame;
  double height;
};

/// About 20 spikes of 20–50 mm at random channel/frame/sign (fixed seed), each with two valid
/// neighbours on both sides and at least 6 frames from any other spike on its channel.
template <class Real>
std::vector<injection> inject(std::vector<std::vector<Real>>& channels, unsigned seed) {
  std::mt19937 rng(seed);
  const auto frames = static_cast<Index>(channels.front().size());
  std::uniform_int_distribution<std::size_t> pick_channel(0, channels.size() - 1);
  std::uniform_int_distribution<Index> pick_frame(2, frames - 3);
  std::uniform_real_distribution<double> height(20.0, 50.0);
  std::bernoulli_distribution negative(0.5);
  std::vector<injection> done;
  for (int attempt = 0; attempt < 1000 && done.size() < 20; ++attempt) {
    const std::size_t c = pick_channel(rng);
    const Index f = pick_frame(rng);
    const double h = negative(rng) ? -height(rng) : height(rng);
    bool ok = true;
    for (Index j = f - 2; j <= f + 2; ++j) ok = ok && !std::isnan(channels[c][std::size_t(j)]);
    for (const auto& d : done) ok = ok && !(d.channel == c && std::abs(d.frame - f) < 6);
    if (!ok) continue;
    channels[c][std::size_t(f)] += static_cast<Real>(h);
    done.push_back({c, f, h});
  }
  return done;
}

/// Injects spikes into `name` and checks both claims; `baseline` is how many samples the
/// detector replaces in the untouched recording (0 for all but the 50 Hz tennis serve).
template <class Real>
void check_recording(const std::string& name, std::size_t expected_baseline) {
  auto channels = channels_of<Real>(name);
  REQUIRE_FALSE(channels.empty());
  std::vector<std::set<Index>> baseline(channels.size());
  std::size_t baseline_count = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    for (Index i : filter::detect_spikes(std::span<const Real>(channels[c]))) baseline[c].insert(i);
    baseline_count += baseline[c].size();
  }
  CHECK_MESSAGE(baseline_count == expected_baseline, name << ": detections in the untouched recording");

  const auto original = channels;
  const auto injected = inject(channels, 20260101u + static_cast<unsigned>(name.size()));
  CHECK(injected.size() == 20);
  std::vector<std::set<Index>> expected = baseline;
  for (const auto& d : injected) expected[d.channel].insert(d.frame);

  std::size_t found = 0, other = 0;
  double worst_error = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const auto r = filter::remove_spikes(std::span<const Real>(channels[c]));
    const std::set<Index> got(r.replaced.begin(), r.replaced.end());
    for (const auto& d : injected)
      if (d.channel == c && got.count(d.frame)) {
        ++found;
        worst_error = std::max(worst_error, std::abs(double(r.filtered[std::size_t(d.frame)]) -
                                                     double(original[c][std::size_t(d.frame)])));
      }
    for (Index i : got)
      if (!expected[c].count(i)) ++other;
    // Every sample not in the detections is returned bit for bit.
    bool untouched = true;
    for (std::size_t i = 0; i < channels[c].size(); ++i)
      if (!got.count(Index(i))) untouched = untouched && same_bits(r.filtered[i], channels[c][i]);
    CHECK(untouched);
  }
  MESSAGE(name << ": " << found << "/" << injected.size() << " injected spikes found, " << other
               << " other samples replaced, baseline " << baseline_count
               << ", worst replacement error " << worst_error << " mm");
  CHECK_MESSAGE(found == injected.size(), name);
  CHECK_MESSAGE(other == 0, name);
  CHECK_MESSAGE(worst_error < 10.0, name); // the cubic prediction lands near the true path
}

} // namespace

TEST_CASE_TEMPLATE("remove_spikes finds injected 20-50 mm spikes in real recordings, and nothing else", Real, float,
                   double) {
  if (!gapless::testing::have_real_data()) return;
  for (const char* name : {"test1.c3d", "golfswing1.c3d", "Sample_Jump2.c3d", "M1_02_v2_gest1_sample0.c3d",
                           "Vicon.c3d", "Qualisys.c3d"}) {
    CAPTURE(name);
    check_recording<Real>(name, 0);
  }
}

TEST_CASE_TEMPLATE("the 50 Hz tennis serve: genuine motion looks like spikes at that rate", Real, float, double) {
  if (!gapless::testing::have_real_data()) return;
  // At 50 Hz the racket-side markers move up to ~100 mm off the cubic through their
  // neighbours, so the untouched recording already has detections (reported, pinned here);
  // injected spikes are still all found and nothing beyond those is replaced.
  auto channels = channels_of<Real>("kinematics_tennis_serve.c3d");
  std::size_t baseline = 0;
  for (const auto& ch : channels) baseline += filter::detect_spikes(std::span<const Real>(ch)).size();
  MESSAGE("kinematics_tennis_serve: " << baseline << " detections in the untouched recording");
  CHECK(baseline > 0);
  check_recording<Real>("kinematics_tennis_serve.c3d", baseline);
}

TEST_CASE_TEMPLATE("plain Hampel on raw positions is not enough on real data", Real, float, double) {
  if (!gapless::testing::have_real_data()) return;
  // The reason remove_spikes works on residuals: MATLAB-style Hampel (k = 5, 3 σ) on the
  // positions of an untouched recording replaces many genuine samples.
  const auto channels = channels_of<Real>("golfswing1.c3d");
  std::size_t replaced = 0;
  for (const auto& ch : channels)
    replaced += filter::hampel(std::span<const Real>(ch), {.half_window = 5, .sigmas = 3}).replaced.size();
  MESSAGE("golfswing1: plain hampel replaces " << replaced << " untouched samples");
  CHECK(replaced > 0);
}
