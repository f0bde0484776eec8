// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <gapless/fill/bridge.hpp>
#include <gapless/interp/pchip.hpp>
#include <gapless/filter.hpp>
#include <gapless/instances.hpp> // the heavy entry points, compiled once (tests/instances_*.cpp)

#include <cmath>
#include <cstring>
#include <random>
#include <span>
#include <vector>

using Index = gapless::index_type;
using gapless::axis;
using gapless::clip;
namespace filter = gapless::filter;
namespace fill = gapless::fill;

namespace {

template <class Real>
clip<Real> noisy_clip(Index frames = 600, Index markers = 5) {
  std::vector<std::string> names;
  for (Index m = 0; m < markers; ++m) names.push_back("M" + std::to_string(m));
  clip<Real> c(names, frames, {100.0, 1});
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (Index m = 0; m < markers; ++m)
    for (Index r = 0; r < frames; ++r) {
      const double s = double(r) / 100.0;
      c.set_position(r, m,
                     {static_cast<Real>(200 * std::sin(1.3 * s + double(m)) + noise(rng)),
                      static_cast<Real>(80 * std::cos(2.1 * s) + noise(rng)),
                      static_cast<Real>(900 + 10 * double(m) + noise(rng))});
    }
  return c;
}

template <class Real>
void cut(clip<Real>& c, Index m, Index begin, Index end) {
  for (Index r = begin; r < end; ++r) c.set_gap(r, m);
}

template <class Real>
bool same_gaps(const clip<Real>& a, const clip<Real>& b) {
  for (Index i = 0; i < a.data().size(); ++i)
    if (std::isnan(a.data().data()[i]) != std::isnan(b.data().data()[i])) return false;
  return true;
}

template <class Real>
bool bitwise_equal(const clip<Real>& a, const clip<Real>& b) {
  return a.data().size() == b.data().size() &&
         std::memcmp(a.data().data(), b.data().data(), sizeof(Real) * static_cast<std::size_t>(a.data().size())) == 0;
}

} // namespace

TEST_CASE_TEMPLATE("clip filtfilt: every valid run on its own, gaps kept, short runs reported", Real, float, double) {
  auto raw = noisy_clip<Real>();
  cut(raw, 1, 200, 230);
  cut(raw, 2, 0, 40);
  cut(raw, 3, 300, 310);
  cut(raw, 3, 318, 400); // leaves a run of 8 frames, too short for the padding of 12
  const auto lowpass = filter::butterworth_lowpass<Real>(4, 6.0, 100.0);
  const auto [out, report] = filter::filtfilt(raw, lowpass);

  CHECK(out.frames() == raw.frames());
  CHECK(out.time() == raw.time());
  CHECK(out.marker_names() == raw.marker_names());
  CHECK(same_gaps(raw, out));

  // The run [230, 600) of marker 1 equals filtfilt of that run alone.
  const auto run = raw.channel_span(1, axis::y).subspan(230);
  const auto expected = filter::filtfilt(std::span<const Real>(run), lowpass);
  const auto got = out.channel_span(1, axis::y).subspan(230);
  CHECK(std::memcmp(expected.data(), got.data(), expected.size() * sizeof(Real)) == 0);

  REQUIRE(report.skipped.size() == 1);
  CHECK(report.skipped[0].marker == "M3");
  CHECK(report.skipped[0].begin == 310);
  CHECK(report.skipped[0].end == 318);
  for (Index r = 310; r < 318; ++r) CHECK(out.position(r, 3) == raw.position(r, 3)); // left as it was
  CHECK(report.filtered_runs == 1 + 2 + 1 + 2 + 1);

  // Filtering removed the noise: the result is smoother than the input.
  const auto roughness = [](std::span<const Real> x) {
    double s = 0;
    for (std::size_t i = 2; i < x.size(); ++i) s += std::abs(double(x[i] - 2 * x[i - 1] + x[i - 2]));
    return s;
  };
  CHECK(roughness(out.channel_span(0, axis::z)) < 0.1 * roughness(raw.channel_span(0, axis::z)));
}

TEST_CASE_TEMPLATE("clip filtfilt: two threads give the same bits as one", Real, float, double) {
  auto raw = noisy_clip<Real>(800, 9);
  cut(raw, 4, 100, 150);
  const auto lowpass = filter::butterworth_lowpass<Real>(4, 8.0, 100.0);
  const auto one = filter::filtfilt(raw, lowpass, filter::padding::scipy{}, {.threads = 1});
  const auto two = filter::filtfilt(raw, lowpass, filter::padding::scipy{}, {.threads = 2});
  const auto many = filter::filtfilt(raw, lowpass, filter::padding::scipy{}, {.threads = 16});
  CHECK(bitwise_equal(one.clip, two.clip));
  CHECK(bitwise_equal(one.clip, many.clip));
  CHECK(one.report.filtered_runs == two.report.filtered_runs);
}

TEST_CASE_TEMPLATE("fill::bridged filtfilt: filtered across gaps, gaps put back", Real, float, double) {
  auto raw = noisy_clip<Real>();
  cut(raw, 0, 300, 305);
  cut(raw, 0, 500, 590); // longer than the bridge limit: a real gap that stays one
  const auto lowpass = filter::butterworth_lowpass<Real>(4, 6.0, 100.0);
  const auto per_run = filter::filtfilt(raw, lowpass);
  const auto bridged = fill::bridged(raw, [&](const clip<Real>& c) { return filter::filtfilt(c, lowpass); }, 20);
  CHECK(same_gaps(raw, bridged.clip));
  CHECK(bridged.report.bridged_gaps == 1);
  CHECK(per_run.report.filtered_runs == 2 + 4); // marker 0: [0, 300) and [305, 500); [590, 600) is too short
  CHECK(per_run.report.skipped.size() == 1);
  // Next to the bridged gap the two differ (the filter saw across it); far away they agree.
  CHECK(bridged.clip.position(298, 0) != per_run.clip.position(298, 0));
  CHECK((bridged.clip.position(100, 0) - per_run.clip.position(100, 0)).norm() < Real(1e-3));
  // Any method can bridge; a longer limit bridges the long gap too, and still puts it back.
  const auto wide = fill::bridged(raw, fill::channelwise<gapless::interp::pchip<Real>>{}, {.max_gap_frames = 100},
                                  [&](const clip<Real>& c) { return filter::filtfilt(c, lowpass); });
  CHECK(same_gaps(raw, wide.clip));
  CHECK(wide.report.bridged_gaps == 2);
  CHECK(wide.report.filtered_runs == 5); // one run per marker
  CHECK(wide.report.skipped.empty());
}

TEST_CASE_TEMPLATE("clip hampel: a spike is replaced and reported, nothing else", Real, float, double) {
  auto raw = noisy_clip<Real>(400, 3);
  raw.data()(150, 3 * 1 + 2) += Real(40); // marker 1, z
  cut(raw, 2, 50, 60);
  const auto [out, report] = filter::hampel(raw, {.half_window = 5, .sigmas = 3.0}, {.threads = 2});
  CHECK(same_gaps(raw, out));
  bool found = false;
  for (const auto& r : report.replaced) found = found || (r.marker == "M1" && r.row == 150 && r.axis == axis::z);
  CHECK(found);
  CHECK(std::abs(double(out.data()(150, 5) - raw.data()(149, 5))) < 5.0);
  // Every sample not in the report is untouched.
  auto untouched = raw;
  for (const auto& r : report.replaced) untouched.data()(r.row, 3 * r.marker_index + static_cast<int>(r.axis)) = out.data()(r.row, 3 * r.marker_index + static_cast<int>(r.axis));
  CHECK(untouched == out);
}

TEST_CASE_TEMPLATE("clip smoothing spline: noise reduced, gaps kept, short runs reported", Real, float, double) {
  auto raw = noisy_clip<Real>(300, 2);
  cut(raw, 0, 100, 110);
  cut(raw, 1, 2, 299); // runs of 2 and 1 frames: too short
  const auto [out, report] = filter::smooth(raw, {.smoothing = filter::generalized_cross_validation{}});
  CHECK(same_gaps(raw, out));
  CHECK(report.filtered_runs == 2);
  CHECK(report.skipped.size() == 2);
  for (Index r : {0, 1, 299}) CHECK(out.position(r, 1) == raw.position(r, 1));
  // Against the noise-free path the smoothed z (a constant plus 0.5 mm noise) is closer.
  double raw_error = 0, smooth_error = 0;
  for (Index r = 0; r < 100; ++r) {
    raw_error += std::abs(double(raw.data()(r, 2)) - 900.0);
    smooth_error += std::abs(double(out.data()(r, 2)) - 900.0);
  }
  CHECK(smooth_error < 0.5 * raw_error);
}

TEST_CASE_TEMPLATE("clip remove_spikes: injected spikes replaced and reported, clean markers untouched", Real, float,
                   double) {
  auto raw = noisy_clip<Real>(400, 4);
  const auto clean = raw;
  raw.data()(120, 3 * 2 + 0) += Real(30);  // marker 2, x
  raw.data()(300, 3 * 0 + 1) -= Real(45);  // marker 0, y
  cut(raw, 3, 200, 230);
  const auto [out, report] = filter::remove_spikes(raw, {}, {.threads = 2});
  CHECK(same_gaps(raw, out));
  REQUIRE(report.replaced.size() == 2);
  CHECK(report.replaced[0].marker == "M0");
  CHECK(report.replaced[0].row == 300);
  CHECK(report.replaced[0].axis == axis::y);
  CHECK(report.replaced[1].marker == "M2");
  CHECK(report.replaced[1].row == 120);
  CHECK(std::abs(double(out.data()(120, 6) - clean.data()(120, 6))) < 3.0);
  CHECK(out.marker(1) == raw.marker(1));
}
