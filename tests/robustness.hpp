// SPDX-License-Identifier: MIT
#pragma once
// The hostile-clip battery of robustness_test.cpp (double) and robustness_float_test.cpp
// (float): random clips from a fixed seed through every fill, filter, splice, geometry and
// metrics entry point, and the contracts each must keep. Two translation units, so that the
// two scalar types build in parallel.
#include <doctest/doctest.h>

#include <gapless/gapless.hpp>
#include <gapless/instances.hpp> // the heavy entry points, compiled once (tests/instances_*.cpp)

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace robustness {

using gapless::clip;
using gapless::index_type;
namespace fill = gapless::fill;
namespace filter = gapless::filter;
namespace splice = gapless::splice;
namespace geometry = gapless::geometry;
namespace markers = gapless::markers;
namespace metrics = gapless::metrics;
namespace interp = gapless::interp;

constexpr int cases_per_entry_point = 300;
constexpr std::uint64_t base_seed = 20261217;

/// A random hostile clip and what was done to it, for the failure message.
template <class Real>
struct hostile {
  clip<Real> c;
  std::string description;
};

/// Clip number `k` of the battery: a few markers moving together (so that donors exist), then
/// per marker and per clip one of the hostile patterns.
template <class Real>
hostile<Real> hostile_clip(std::uint64_t k) {
  std::mt19937_64 rng(base_seed + 7919 * k);
  const auto pick = [&](auto... options) {
    const index_type values[] = {static_cast<index_type>(options)...};
    return values[std::uniform_int_distribution<std::size_t>(0, sizeof...(options) - 1)(rng)];
  };
  const auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const auto chance = [&](double p) { return std::bernoulli_distribution(p)(rng); };
  const auto below = [&](index_type n) { return n <= 0 ? index_type(0) : std::uniform_int_distribution<index_type>(0, n - 1)(rng); };

  const index_type frames = pick(0, 1, 2, 3, 4, 5, 8, 12, 20, 33, 64, 64, 120, 200);
  const index_type markers = pick(0, 1, 2, 3, 3, 4, 4, 5, 6, 8);
  std::vector<std::string> pool{"LHAND", "RHAND", "LWRA", "RWRA", "C7", "CLAV", "LSHO", "RSHO", "T10", "STRN", "LFIN", "RFIN"};
  std::shuffle(pool.begin(), pool.end(), rng);
  std::vector<std::string> names(pool.begin(), pool.begin() + markers);
  const double rate = static_cast<double>(pick(50, 100, 100, 120, 250));
  clip<Real> c(names, frames, gapless::time_base{rate, static_cast<long>(pick(0, 1, 1, 100))});

  std::ostringstream what;
  what << "case " << k << ": " << frames << " frames, " << markers << " markers at " << rate << " Hz;";
  // The body sways; each marker rides on it at its own offset, the hands lift and fall.
  const double sway = uniform(0, 300), period = uniform(5, 100), lift = uniform(0, 400);
  for (index_type m = 0; m < markers; ++m) {
    const Eigen::Vector3d offset(uniform(-300, 300), uniform(-300, 300), uniform(700, 1500));
    const bool hand = names[std::size_t(m)].find("HAND") != std::string::npos || names[std::size_t(m)].find("WR") != std::string::npos;
    for (index_type r = 0; r < frames; ++r) {
      const double t = double(r) / period;
      Eigen::Vector3d p = offset + Eigen::Vector3d(sway * std::sin(t), sway * std::cos(0.7 * t), 0) +
                          Eigen::Vector3d(uniform(-0.5, 0.5), uniform(-0.5, 0.5), uniform(-0.5, 0.5));
      if (hand) p.z() += lift * std::max(0.0, std::sin(3.14159 * double(r) / double(std::max<index_type>(frames, 1))));
      c.set_position(r, m, p.cast<Real>());
    }
  }
  const Real nan = std::numeric_limits<Real>::quiet_NaN(), inf = std::numeric_limits<Real>::infinity();
  const Real tiny = std::numeric_limits<Real>::denorm_min();
  for (index_type m = 0; m < markers; ++m) {
    const auto kind = pick(0, 0, 0, 1, 1, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10);
    auto block = c.marker(m);
    switch (kind) {
    case 0: break;
    case 1: { // random gaps: interior, leading, trailing, of any length
      const index_type count = pick(1, 1, 2, 3, 6);
      for (index_type g = 0; g < count && frames > 0; ++g) {
        const index_type begin = chance(0.2) ? 0 : below(frames), length = 1 + below(std::max<index_type>(1, frames / 2));
        for (index_type r = begin; r < std::min(frames, begin + length); ++r) c.set_gap(r, m);
      }
      what << ' ' << names[std::size_t(m)] << ":gaps";
      break;
    }
    case 2: block.setConstant(nan), what << ' ' << names[std::size_t(m)] << ":all-NaN"; break;
    case 3: { // one valid sample
      const index_type keep = below(frames);
      for (index_type r = 0; r < frames; ++r)
        if (r != keep) c.set_gap(r, m);
      what << ' ' << names[std::size_t(m)] << ":one-valid";
      break;
    }
    case 4: { // constant, perhaps with gaps
      if (frames > 0) block.rowwise() = Eigen::Matrix<Real, 1, 3>(block.row(0));
      if (chance(0.5))
        for (index_type r = 0; r < frames; ++r)
          if (chance(0.3)) c.set_gap(r, m);
      what << ' ' << names[std::size_t(m)] << ":constant";
      break;
    }
    case 5: { // infinities among the samples
      for (index_type q = 0; q < 1 + below(3) && frames > 0; ++q)
        block(below(frames), below(3)) = chance(0.5) ? inf : -inf;
      what << ' ' << names[std::size_t(m)] << ":inf";
      break;
    }
    case 6: block *= Real(1e30), what << ' ' << names[std::size_t(m)] << ":huge"; break;
    case 7: { // denormals: the whole marker, or a few samples
      if (chance(0.5)) block.setConstant(tiny * Real(3));
      else
        for (index_type r = 0; r < frames; ++r) block(r, below(3)) = tiny * Real(below(5));
      what << ' ' << names[std::size_t(m)] << ":denormal";
      break;
    }
    case 8: { // one coordinate missing here and there (a gap for the marker, the others valid)
      for (index_type r = 0; r < frames; ++r)
        if (chance(0.25)) block(r, below(3)) = nan;
      what << ' ' << names[std::size_t(m)] << ":partial-NaN";
      break;
    }
    case 9: { // every other frame missing
      for (index_type r = below(2); r < frames; r += 2) c.set_gap(r, m);
      what << ' ' << names[std::size_t(m)] << ":alternate";
      break;
    }
    case 10: { // gaps at both ends
      const index_type lead = below(frames / 2 + 1), trail = below(frames / 2 + 1);
      for (index_type r = 0; r < lead; ++r) c.set_gap(r, m);
      for (index_type r = frames - trail; r < frames; ++r) c.set_gap(r, m);
      what << ' ' << names[std::size_t(m)] << ":edges";
      break;
    }
    default: break;
    }
  }
  // Clip-wide: duplicated frames (a frame repeated), or every marker the same (coincident).
  if (frames > 1 && chance(0.2)) {
    for (index_type r = 1; r < frames; ++r)
      if (chance(0.4)) c.data().row(r) = c.data().row(r - 1);
    what << " duplicated-frames";
  }
  if (markers > 1 && chance(0.05)) {
    for (index_type m = 1; m < markers; ++m) c.marker(m) = c.marker(0);
    what << " coincident-markers";
  }
  return {std::move(c), what.str()};
}

bool has_infinity(const auto& data) {
  for (index_type i = 0; i < data.size(); ++i)
    if (std::isinf(data.data()[i])) return true;
  return false;
}

/// Runs `body`; only gapless::invalid_argument may escape it (counted in `refused`).
template <class Body>
void survives(const std::string& entry, const std::string& description, int& refused, Body&& body) {
  try {
    body();
  } catch (const gapless::invalid_argument&) {
    ++refused;
  } catch (const std::exception& e) {
    FAIL_CHECK(entry << " threw " << e.what() << " on " << description);
  } catch (...) {
    FAIL_CHECK(entry << " threw a non-standard exception on " << description);
  }
}

/// The fillers' contract: shape and time base kept, valid samples bit-identical, every gap of
/// every filled marker reported once in order, unfilled gaps still NaN, filled gaps complete
/// (where the input is finite), markers not asked for untouched.
template <class Real>
void check_fill(const std::string& entry, const hostile<Real>& h, const fill::fill_result<Real>& r,
                const fill::fill_options& o, bool reports_every_gap = true) {
  const clip<Real>& raw = h.c;
  const clip<Real>& out = r.clip;
  INFO(entry << " on " << h.description);
  REQUIRE(out.marker_names() == raw.marker_names());
  REQUIRE(out.time() == raw.time());
  REQUIRE(out.frames() == raw.frames());
  CHECK(gapless::testing::valid_samples_unchanged(raw, out));
  const bool finite_input = !has_infinity(raw.data());
  std::size_t next = 0;
  for (index_type m = 0; m < raw.markers(); ++m) {
    const bool selected = o.markers.empty() || std::find(o.markers.begin(), o.markers.end(), raw.marker_name(m)) != o.markers.end();
    if (!selected) {
      // (no memcmp on the empty data of a 0-frame clip: its pointer may be null)
      CHECK((raw.frames() == 0 ||
             std::memcmp(out.marker(m).eval().data(), raw.marker(m).eval().data(), sizeof(Real) * std::size_t(3 * raw.frames())) == 0));
      continue;
    }
    if (!reports_every_gap) continue;
    for (const gapless::gap& g : gapless::find_gaps(raw, m)) {
      REQUIRE(next < r.report.gaps.size());
      const fill::gap_record& record = r.report.gaps[next++];
      CHECK(record.marker_index == m);
      CHECK(record.marker == raw.marker_name(m));
      CHECK(record.gap == g);
      for (index_type row = g.begin; row < g.end; ++row)
        for (int a = 0; a < 3; ++a) {
          const Real before = raw.data()(row, 3 * m + a), after = out.data()(row, 3 * m + a);
          if (!std::isnan(before)) continue;
          if (record.outcome != fill::gap_outcome::filled)
            CHECK_MESSAGE(std::isnan(after), "gap rows " << g.begin << "–" << g.end << " of " << record.marker << " are "
                                                         << fill::to_string(record.outcome) << " but row " << row
                                                         << " was written");
          else if (finite_input)
            CHECK_MESSAGE(!std::isnan(after), "gap rows " << g.begin << "–" << g.end << " of " << record.marker
                                                          << " reported filled, row " << row << " axis " << a << " is NaN");
        }
    }
  }
  if (reports_every_gap) CHECK(next == r.report.gaps.size());
}

/// Options drawn for case k: edge policy, maximum gap, minimum valid samples, sometimes one marker.
template <class Real>
fill::fill_options fill_options_for(const hostile<Real>& h, std::uint64_t k) {
  std::mt19937_64 rng(base_seed ^ (k * 0x9E3779B97F4A7C15ull));
  fill::fill_options o;
  const auto edge = std::uniform_int_distribution<int>(0, 2)(rng);
  o.edges = edge == 0 ? fill::edge_policy::leave : edge == 1 ? fill::edge_policy::hold : fill::edge_policy::extrapolate;
  if (std::bernoulli_distribution(0.5)(rng)) o.max_gap_frames = std::uniform_int_distribution<index_type>(0, 40)(rng);
  o.min_valid_samples = std::uniform_int_distribution<index_type>(0, 4)(rng);
  if (h.c.markers() > 0 && std::bernoulli_distribution(0.2)(rng))
    o.markers = {h.c.marker_name(std::uniform_int_distribution<index_type>(0, h.c.markers() - 1)(rng))};
  return o;
}

template <class Real, class Method>
void fill_battery(const std::string& entry, const Method& method) {
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point; ++k) {
    const auto h = hostile_clip<Real>(std::uint64_t(k));
    const auto o = fill_options_for(h, std::uint64_t(k));
    survives(entry, h.description, refused, [&] { check_fill(entry, h, fill::fill_gaps(h.c, method, o), o); });
  }
  MESSAGE(entry << ": " << refused << " of " << cases_per_entry_point << " clips refused with gapless::invalid_argument");
}

/// `fill_channel`, the one-channel kernel: the same contract on every channel of the clip.
template <class Real, class F>
void channel_battery(const std::string& entry) {
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point / 3; ++k) {
    const auto h = hostile_clip<Real>(std::uint64_t(k));
    const auto o = fill_options_for(h, std::uint64_t(k));
    for (index_type col = 0; col < h.c.data().cols(); ++col)
      survives(entry, h.description, refused, [&] {
        std::vector<Real> channel(h.c.data().col(col).data(), h.c.data().col(col).data() + h.c.frames());
        const auto report = fill::fill_channel(std::span<Real>(channel), fill::channelwise<F>{}, o);
        const auto gaps = gapless::find_gaps(std::span<const Real>(h.c.data().col(col).data(), std::size_t(h.c.frames())));
        INFO(entry << " column " << col << " on " << h.description);
        REQUIRE(report.gaps.size() == gaps.size());
        for (std::size_t i = 0; i < std::size_t(h.c.frames()); ++i) {
          const Real before = h.c.data()(index_type(i), col);
          if (!std::isnan(before)) CHECK(std::memcmp(&before, &channel[i], sizeof(Real)) == 0);
        }
        for (std::size_t g = 0; g < gaps.size(); ++g) {
          CHECK(report.gaps[g].gap == gaps[g]);
          if (report.gaps[g].outcome != fill::gap_outcome::filled)
            for (index_type r = gaps[g].begin; r < gaps[g].end; ++r) CHECK(std::isnan(channel[std::size_t(r)]));
        }
      });
  }
  MESSAGE(entry << ": " << refused << " channels refused");
}

template <class Real>
void channelwise_batteries(const char* type) {
  const std::string t = std::string(" <") + type + ">";
  fill_battery<Real>("channelwise linear" + t, fill::channelwise<interp::linear<Real>>{});
  fill_battery<Real>("channelwise pchip" + t, fill::channelwise<interp::pchip<Real>>{});
  fill_battery<Real>("channelwise cubic_spline" + t, fill::channelwise<interp::cubic_spline<Real>>{});
  fill_battery<Real>("channelwise akima" + t, fill::channelwise<interp::akima<Real>>{});
  fill_battery<Real>("channelwise makima" + t, fill::channelwise<interp::makima<Real>>{});
  fill_battery<Real>("channelwise catmull_rom" + t, fill::channelwise<interp::catmull_rom<Real>>{});
  fill_battery<Real>("channelwise quintic_spline" + t, fill::channelwise<interp::quintic_spline<Real>>{});
  channel_battery<Real, interp::pchip<Real>>("fill_channel pchip" + t);
  channel_battery<Real, interp::cubic_spline<Real>>("fill_channel cubic_spline" + t);
}

/// The donor lists a case names: the first three markers, when there are three.
std::vector<std::string> first_names(const auto& c, index_type count) {
  std::vector<std::string> out;
  for (index_type m = 0; m < std::min(count, c.markers()); ++m) out.push_back(c.marker_name(m));
  return out;
}

template <class Real>
void across_marker_batteries(const char* type) {
  const std::string t = std::string(" <") + type + ">";
  fill_battery<Real>("pattern (automatic donor)" + t, fill::pattern{});
  fill_battery<Real>("rigid_body (automatic donors)" + t, fill::rigid_body{});
  fill_battery<Real>("pca" + t, fill::pca{});
  fill_battery<Real>("pca (4 neighbours, no blend)" + t, fill::pca{.blend_ends = false, .neighbours = 4});
  fill::affine short_context;
  short_context.min_context_rows = 5;
  fill_battery<Real>("affine (automatic donors)" + t, short_context);
  fill_battery<Real>("automatic" + t, fill::automatic{});
  // Named donors: the first markers of each clip.
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point; ++k) {
    const auto h = hostile_clip<Real>(std::uint64_t(k));
    const auto o = fill_options_for(h, std::uint64_t(k));
    const auto three = first_names(h.c, 3);
    if (!three.empty())
      survives("pattern (donor)" + t, h.description, refused,
               [&] { check_fill("pattern (donor)" + t, h, fill::fill_gaps(h.c, fill::pattern{three[0]}, o), o); });
    if (three.size() == 3) {
      survives("rigid_body (given donors)" + t, h.description, refused,
               [&] { check_fill("rigid_body (given donors)" + t, h, fill::fill_gaps(h.c, fill::rigid_body{three}, o), o); });
      survives("affine (given donors)" + t, h.description, refused, [&] {
        fill::affine given;
        given.donors = three;
        given.min_context_rows = 5;
        check_fill("affine (given donors)" + t, h, fill::fill_gaps(h.c, given, o), o);
      });
    }
  }
  MESSAGE("named donors" << t << ": " << refused << " refused");
}

/// What a filter must keep: markers, time base, length; and every gap a gap.
template <class Real>
void check_filtered(const std::string& entry, const hostile<Real>& h, const filter::filter_result<Real>& r) {
  INFO(entry << " on " << h.description);
  REQUIRE(r.clip.marker_names() == h.c.marker_names());
  REQUIRE(r.clip.time() == h.c.time());
  REQUIRE(r.clip.frames() == h.c.frames());
  for (index_type i = 0; i < h.c.data().size(); ++i)
    if (std::isnan(h.c.data().data()[i])) CHECK(std::isnan(r.clip.data().data()[i]));
  for (const auto& s : r.report.replaced) {
    CHECK(s.marker_index >= 0);
    CHECK(s.marker_index < h.c.markers());
    CHECK(s.row >= 0);
    CHECK(s.row < h.c.frames());
  }
  for (const auto& s : r.report.skipped) {
    CHECK(0 <= s.begin);
    CHECK(s.begin < s.end);
    CHECK(s.end <= h.c.frames());
  }
}

template <class Real, class Filter>
void filter_battery(const std::string& entry, Filter&& run) {
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point; ++k) {
    const auto h = hostile_clip<Real>(std::uint64_t(k));
    survives(entry, h.description, refused, [&] { check_filtered(entry, h, run(h.c)); });
  }
  MESSAGE(entry << ": " << refused << " of " << cases_per_entry_point << " clips refused");
}

template <class Real>
void filter_batteries(const char* type) {
  const std::string t = std::string(" <") + type + ">";
  const auto lowpass = [](const clip<Real>& c) { return filter::butterworth_lowpass<Real>(4, std::min(6.0, 0.2 * c.rate()), c.rate()); };
  filter_battery<Real>("filtfilt (matlab padding)" + t, [&](const clip<Real>& c) { return filter::filtfilt(c, lowpass(c)); });
  filter_battery<Real>("filtfilt (scipy padding, 2 threads)" + t, [&](const clip<Real>& c) {
    return filter::filtfilt(c, lowpass(c), filter::padding::scipy{}, {.threads = 2});
  });
  filter_battery<Real>("filtfilt (no padding)" + t,
                       [&](const clip<Real>& c) { return filter::filtfilt(c, lowpass(c), filter::padding::none{}); });
  filter_battery<Real>("hampel" + t, [](const clip<Real>& c) { return filter::hampel(c, filter::hampel_options{}); });
  filter_battery<Real>("hampel (k = 0)" + t, [](const clip<Real>& c) { return filter::hampel(c, {.half_window = 0}); });
  filter_battery<Real>("remove_spikes" + t, [](const clip<Real>& c) { return filter::remove_spikes(c); });
  filter_battery<Real>("smooth (GCV)" + t,
                       [](const clip<Real>& c) { return filter::smooth(c, filter::smoothing_options<Real>{}); });
  filter_battery<Real>("smooth (quintic)" + t, [](const clip<Real>& c) {
    return filter::smooth<filter::spline_order::quintic>(c, filter::smoothing_options<Real>{});
  });
  filter_battery<Real>("bridged (default spline bridge)" + t, [&](const clip<Real>& c) {
    return fill::bridged(c, [&](const clip<Real>& in) { return filter::filtfilt(in, lowpass(in)); });
  });
  filter_battery<Real>("bridged (pattern, hold edges)" + t, [&](const clip<Real>& c) {
    return fill::bridged(c, fill::pattern{}, fill::fill_options{.edges = fill::edge_policy::hold},
                         [&](const clip<Real>& in) { return filter::filtfilt(in, lowpass(in)); });
  });
  // One-channel filters on every channel: moving median, Hampel, spikes; the same length.
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point; ++k) {
    const auto h = hostile_clip<Real>(std::uint64_t(k));
    for (index_type col = 0; col < h.c.data().cols(); ++col) {
      const std::span<const Real> x(h.c.data().col(col).data(), std::size_t(h.c.frames()));
      survives("moving_median" + t, h.description, refused, [&] {
        const auto y = filter::moving_median(x, index_type(k % 7));
        CHECK(y.size() == x.size());
      });
      survives("hampel (channel)" + t, h.description, refused, [&] {
        const auto y = filter::hampel(x);
        CHECK(y.filtered.size() == x.size());
      });
      survives("remove_spikes (channel)" + t, h.description, refused, [&] {
        const auto y = filter::remove_spikes(x);
        CHECK(y.filtered.size() == x.size());
      });
      survives("detect_spikes_by_acceleration" + t, h.description, refused, [&] {
        for (const index_type i : filter::detect_spikes_by_acceleration(x, {.rate_hz = h.c.rate(), .threshold_mm_per_s2 = 1e5})) {
          CHECK(i >= 0);
          CHECK(i < index_type(x.size()));
        }
      });
    }
  }
  MESSAGE("one-channel filters" << t << ": " << refused << " refused");
}

/// Residual analysis over a marker's channels (it asks for gap-free channels of equal length:
/// the valid run is what callers pass).
template <class Real>
void residual_battery(const char* type) {
  const std::string entry = std::string("residual_analysis <") + type + ">";
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point; ++k) {
    const auto h = hostile_clip<Real>(std::uint64_t(k));
    for (index_type m = 0; m < h.c.markers(); ++m) {
      std::vector<std::vector<Real>> kept(3);
      for (index_type r = 0; r < h.c.frames(); ++r)
        if (!h.c.is_gap(r, m))
          for (int a = 0; a < 3; ++a) kept[std::size_t(a)].push_back(h.c.data()(r, 3 * m + a));
      const std::vector<std::span<const Real>> channels(kept.begin(), kept.end());
      survives(entry, h.description, refused, [&] {
        const auto lowpass = [&](std::span<const Real> x, double fc) {
          return filter::filtfilt(x, filter::butterworth_lowpass<Real>(2, fc, h.c.rate()));
        };
        const auto r = filter::residual_analysis<Real>(channels, h.c.rate(), lowpass);
        CHECK(r.cutoffs_hz.size() == r.residual_rms.size());
      });
    }
  }
  MESSAGE(entry << ": " << refused << " refused");
}

template <class Real>
void relabel_and_virtual_batteries(const char* type) {
  const std::string t = std::string(" <") + type + ">";
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point; ++k) {
    const auto h = hostile_clip<Real>(std::uint64_t(k));
    survives("repair_labels" + t, h.description, refused, [&] {
      const auto r = markers::repair_labels(h.c);
      INFO("repair_labels" << t << " on " << h.description);
      REQUIRE(r.clip.marker_names() == h.c.marker_names());
      REQUIRE(r.clip.frames() == h.c.frames());
      CHECK(r.clip.time() == h.c.time());
      for (const auto& change : r.report.changes) {
        CHECK(0 <= change.begin);
        CHECK(change.begin <= change.end);
        CHECK(change.end <= h.c.frames());
      }
    });
    const auto donors = first_names(h.c, 4);
    for (std::size_t count : {std::size_t(1), std::size_t(3), std::size_t(4)}) {
      if (donors.size() < count) continue;
      const std::vector<std::string> d(donors.begin(), donors.begin() + std::ptrdiff_t(count));
      for (int placed = 0; placed < 2; ++placed)
        survives("add_virtual_marker" + t, h.description, refused, [&] {
          fill::virtual_marker vm{.name = "VIRTUAL", .donors = d};
          if (placed == 0) vm.offset = Eigen::Vector3d(10, -20, 30);
          else vm.reference_row = index_type(k) % std::max<index_type>(h.c.frames(), 1), vm.reference_position = Eigen::Vector3d(1, 2, 3);
          const auto r = fill::add_virtual_marker(h.c, vm);
          INFO("add_virtual_marker" << t << " with " << count << " donors on " << h.description);
          REQUIRE(r.clip.markers() == h.c.markers() + 1);
          REQUIRE(r.clip.frames() == h.c.frames());
          CHECK((h.c.data().size() == 0 ||
                 std::memcmp(r.clip.data().data(), h.c.data().data(), sizeof(Real) * std::size_t(h.c.data().size())) == 0));
          CHECK(r.report.missing_rows >= 0);
          CHECK(r.report.missing_rows <= h.c.frames());
        });
    }
  }
  MESSAGE("repair_labels and virtual markers" << t << ": " << refused << " refused");
}

template <class Real>
void geometry_battery(const char* type) {
  const std::string t = std::string(" <") + type + ">";
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point; ++k) {
    const auto h = hostile_clip<Real>(std::uint64_t(k));
    survives("floor_height" + t, h.description, refused, [&] { (void)geometry::floor_height(h.c); });
    survives("floor_height (percentile 50, named)" + t, h.description, refused,
             [&] { (void)geometry::floor_height(h.c, {.markers = first_names(h.c, 2), .percentile = 50}); });
    if (h.c.markers() >= 2)
      survives("floor_and_heading" + t, h.description, refused, [&] {
        const auto transform = geometry::floor_and_heading(
            h.c, {}, geometry::heading_options{.left = h.c.marker_name(0), .right = h.c.marker_name(1)});
        const auto moved = geometry::transformed(h.c, transform);
        INFO("floor_and_heading" << t << " on " << h.description);
        REQUIRE(moved.frames() == h.c.frames());
        for (index_type r = 0; r < h.c.frames(); ++r)
          for (index_type m = 0; m < h.c.markers(); ++m)
            if (h.c.is_gap(r, m)) CHECK(moved.is_gap(r, m));
      });
  }
  MESSAGE("geometry" << t << ": " << refused << " refused");
}

/// The signs of case k: two hostile clips cut by their boundaries (or taken whole).
template <class Real>
std::vector<splice::sign<Real>> signs_of(const hostile<Real>& a, const hostile<Real>& b, bool cut) {
  std::vector<splice::sign<Real>> signs;
  for (const auto* h : {&a, &b})
    signs.push_back(cut ? splice::trim(h->c, splice::find_sign_boundaries(h->c), 3) : splice::whole_take(h->c));
  return signs;
}

/// One hostile pair through `concatenate`. The policy and the duration model come type-erased
/// (splice::any_transition, bit-identical to the policy itself: splice_test), so that
/// `concatenate` is compiled once per scalar type rather than once per policy × model; each
/// policy's own `transition` is still compiled and run.
template <class Real>
void splice_case(const std::string& entry, const hostile<Real>& a, const hostile<Real>& b,
                 const splice::any_transition<Real>& transition, const splice::any_duration& duration, bool align,
                 int& refused) {
  const std::string description = a.description + " | " + b.description;
  survives(entry, description, refused, [&] {
    const auto signs = signs_of(a, b, align);
    splice::concatenate_options co;
    co.align = align;
    const auto s = splice::concatenate(signs, transition, duration, co);
    INFO(entry << (align ? " (cut and aligned)" : " (whole takes)") << " on " << description);
    index_type sign_rows = 0;
    for (const auto& sg : signs) sign_rows += sg.frames();
    REQUIRE(s.clip.frames() >= sign_rows);
    REQUIRE(s.sources.size() == std::size_t(s.clip.frames()));
    CHECK(s.clip.marker_names() == a.c.marker_names());
    CHECK(s.clip.rate() == a.c.rate());
    if (!align) // whole takes, not aligned: the takes' samples exactly, around the transition
      for (const auto& p : s.parts)
        if (p.kind == splice::part_kind::sign)
          for (index_type r = p.begin; r < p.end; ++r)
            for (index_type col = 0; col < s.clip.data().cols(); ++col) {
              const Real x = s.clip.data()(r, col), y = signs[p.index].take.data()(r - p.begin, col);
              CHECK((std::memcmp(&x, &y, sizeof(Real)) == 0 || (std::isnan(x) && std::isnan(y))));
            }
  });
}

/// A take with the markers of `like` (names and count), hostile in its own way.
template <class Real>
hostile<Real> partner_of(const hostile<Real>& like, std::uint64_t k) {
  for (std::uint64_t j = 1; j < 400; ++j) {
    auto h = hostile_clip<Real>(k + 1000 * j);
    if (h.c.markers() == like.c.markers()) {
      h.c = clip<Real>(like.c.marker_names(), h.c.data(), gapless::time_base{like.c.rate(), h.c.first_frame()});
      return h;
    }
  }
  return like;
}

template <class Real>
void transition_battery(const std::string& entry, const splice::any_transition<Real>& transition) {
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point / 3; ++k) {
    const auto a = hostile_clip<Real>(std::uint64_t(k));
    const auto b = partner_of(a, std::uint64_t(k));
    splice_case<Real>(entry, a, b, transition, splice::duration::fixed{index_type(k % 13)}, k % 2 == 0, refused);
  }
  MESSAGE(entry << ": " << refused << " refused");
}

template <class Real>
void splice_batteries(const char* type) {
  const std::string t = std::string(" <") + type + ">";
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point; ++k) {
    const auto h = hostile_clip<Real>(std::uint64_t(k));
    survives("find_sign_boundaries + trim" + t, h.description, refused, [&] {
      for (const bool space : {false, true}) {
        const auto b = space ? splice::find_sign_boundaries(h.c, splice::signing_space{})
                             : splice::find_sign_boundaries(h.c, splice::speed_minima{});
        INFO("find_sign_boundaries" << t << " on " << h.description);
        CHECK(0 <= b.begin);
        CHECK(b.begin < b.end);
        CHECK(b.end <= h.c.frames());
        const auto s = splice::trim(h.c, b, index_type(k % 5));
        CHECK(s.frames() == b.end - b.begin);
        CHECK(s.take.frames() <= h.c.frames());
      }
    });
    const auto partner = partner_of(h, std::uint64_t(k));
    survives("aligned" + t, h.description + " | " + partner.description, refused, [&] {
      splice::align_options ao;
      ao.rotate_about_vertical = k % 2 == 0;
      const auto next = splice::aligned(splice::whole_take(h.c), splice::whole_take(partner.c), ao);
      CHECK(next.take.frames() == partner.c.frames());
      for (index_type r = 0; r < partner.c.frames(); ++r)
        for (index_type m = 0; m < partner.c.markers(); ++m)
          if (partner.c.is_gap(r, m)) CHECK(next.take.is_gap(r, m));
    });
  }
  MESSAGE("boundaries, trim, aligned" << t << ": " << refused << " refused");

  transition_battery<Real>("interpolated<linear>" + t, splice::interpolated<interp::linear<Real>>{});
  transition_battery<Real>("interpolated<pchip>" + t, splice::interpolated<interp::pchip<Real>>{});
  transition_battery<Real>("interpolated<cubic_spline>" + t, splice::interpolated<interp::cubic_spline<Real>>{});
  transition_battery<Real>("interpolated<akima>" + t, splice::interpolated<interp::akima<Real>>{.context_frames = 4});
  transition_battery<Real>("interpolated<makima>" + t, splice::interpolated<interp::makima<Real>>{});
  transition_battery<Real>("interpolated<catmull_rom>" + t, splice::interpolated<interp::catmull_rom<Real>>{});
  transition_battery<Real>("interpolated<quintic_spline>" + t, splice::interpolated<interp::quintic_spline<Real>>{.context_frames = 10});
  transition_battery<Real>("arched" + t, splice::arched<>{});
  transition_battery<Real>("minimum_jerk" + t, splice::minimum_jerk{});
  transition_battery<Real>("minimum_jerk (via arch)" + t, splice::minimum_jerk{.via_arch_ratio = 0.2});
  transition_battery<Real>("cross_fade" + t, splice::cross_fade{});
  transition_battery<Real>("motion_matched" + t, splice::motion_matched{});
  transition_battery<Real>("automatic" + t, splice::automatic{});
  transition_battery<Real>("rigid_projected<minimum_jerk>" + t, splice::rigid_projected<splice::minimum_jerk>{});

  // Every duration model, on the same hostile pairs (distance-driven ones see hostile travel).
  refused = 0;
  for (int k = 0; k < cases_per_entry_point / 3; ++k) {
    const auto a = hostile_clip<Real>(std::uint64_t(k));
    const auto b = partner_of(a, std::uint64_t(k));
    splice_case<Real>("duration::distance_rate" + t, a, b, splice::cross_fade{}, splice::duration::distance_rate{},
                      k % 2 == 0, refused);
    splice_case<Real>("duration::fitts" + t, a, b, splice::cross_fade{}, splice::duration::fitts{}, k % 2 == 0, refused);
  }
  MESSAGE("duration models" << t << ": " << refused << " refused");
}

template <class Real>
void compare_battery(const char* type) {
  const std::string entry = std::string("compare <") + type + ">";
  int refused = 0;
  for (int k = 0; k < cases_per_entry_point; ++k) {
    const auto a = hostile_clip<Real>(std::uint64_t(k));
    const auto b = k % 3 == 0 ? hostile_clip<Real>(std::uint64_t(k + 5000)) : partner_of(a, std::uint64_t(k));
    survives(entry, a.description + " | " + b.description, refused, [&] {
      const auto report = metrics::compare(a.c, b.c, {.dtw_band = index_type(k % 4) * 5});
      (void)report;
    });
  }
  MESSAGE(entry << ": " << refused << " refused");
}

} // namespace robustness
