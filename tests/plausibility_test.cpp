// SPDX-License-Identifier: MIT
// Plausibility of fills (fill/plausibility.hpp) and the damped extrapolation at the edges:
// fills checked against the marker's own speed, acceleration and reach and its rigid
// neighbours; implausible ones left as gaps with the numbers, or kept and flagged. Synthetic
// fills made by hand, then the real recordings where fills once left the body
// (kinematics_basket_sprint, walking2).
#include <doctest/doctest.h>

#include <gapless/fill.hpp>
#include <gapless/interp.hpp>
#include <gapless/instances.hpp> // the heavy entry points, compiled once (tests/instances_*.cpp)

#include "c3d/c3d.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <numbers>
#include <string>
#include <vector>

using gapless::clip;
using gapless::gap;
using gapless::gap_kind;
using gapless::index_type;
namespace fill = gapless::fill;

namespace {

constexpr double pi = std::numbers::pi;

/// Marker A on a slow sine along x (amplitude 200 mm, 0.5 Hz: at most 628 mm/s and
/// 1974 mm/s²), marker B riding 50 mm above it (rigid).
template <class Real>
clip<Real> pair(index_type frames = 1000) {
  clip<Real> c({"A", "B"}, frames, {100.0, 1});
  for (index_type r = 0; r < frames; ++r) {
    const double x = 200 * std::sin(pi * double(r) / 100.0);
    c.set_position(r, 0, Eigen::Matrix<Real, 3, 1>(Real(x), Real(0), Real(1000)));
    c.set_position(r, 1, Eigen::Matrix<Real, 3, 1>(Real(x), Real(0), Real(1050)));
  }
  return c;
}

/// `raw` with rows [begin, end) of marker m made a gap, and a "fill" of it by `path(row)`.
template <class Real, class Path>
fill::fill_result<Real> hand_fill(clip<Real>& raw, index_type m, index_type begin, index_type end, Path path) {
  for (index_type r = begin; r < end; ++r) raw.set_gap(r, m);
  const gap_kind kind = end == raw.frames() ? gap_kind::trailing : begin == 0 ? gap_kind::leading : gap_kind::interior;
  fill::fill_result<Real> result{raw, {"by hand", {}}};
  for (index_type r = begin; r < end; ++r) result.clip.set_position(r, m, path(r).template cast<Real>());
  result.report.gaps.push_back({raw.marker_name(m), m, gap{begin, end, kind}, fill::gap_outcome::filled});
  return result;
}

template <class Real>
Eigen::Vector3d truth(const clip<Real>& full, index_type r, index_type m) {
  return full.position(r, m).template cast<double>();
}

} // namespace

TEST_CASE_TEMPLATE("plausibility: a fill that follows the marker passes, untouched", Real, float, double) {
  const auto full = pair<Real>();
  auto raw = full;
  auto result = hand_fill(raw, 1, 300, 340, [&](index_type r) { return truth(full, r, 1); });
  const auto before = result.clip;
  fill::check_plausibility(raw, result);
  CHECK(result.report.gaps[0].outcome == fill::gap_outcome::filled);
  CHECK(result.report.gaps[0].implausibility.empty());
  CHECK(result.clip == before);
}

TEST_CASE_TEMPLATE("plausibility: too fast, left as a gap with the numbers", Real, float, double) {
  const auto full = pair<Real>();
  auto raw = full;
  // B jumps 300 mm up and back down inside its gap: 30 m/s for a frame.
  auto result = hand_fill(raw, 1, 300, 340, [&](index_type r) {
    return Eigen::Vector3d(truth(full, r, 1) + Eigen::Vector3d(0, 0, r >= 310 && r < 330 ? 300.0 : 0.0));
  });
  fill::check_plausibility(raw, result);
  const auto& g = result.report.gaps[0];
  CHECK(g.outcome == fill::gap_outcome::implausible);
  CHECK(g.implausibility.find("would move at 30.") == 0);
  CHECK(g.implausibility.find("the marker never exceeds 0.63 m/s") != std::string::npos);
  for (index_type r = 300; r < 340; ++r) CHECK(result.clip.is_gap(r, 1));
  CHECK(gapless::testing::valid_samples_unchanged(raw, result.clip));
  CHECK(result.report.filled_gaps() == 0);

  // Kept on request: filled, and flagged.
  auto kept = hand_fill(raw, 1, 300, 340, [&](index_type r) {
    return Eigen::Vector3d(truth(full, r, 1) + Eigen::Vector3d(0, 0, r >= 310 && r < 330 ? 300.0 : 0.0));
  });
  fill::check_plausibility(raw, kept, {.keep_implausible = true});
  CHECK(kept.report.gaps[0].outcome == fill::gap_outcome::filled);
  CHECK_FALSE(kept.report.gaps[0].implausibility.empty());
  CHECK(kept.report.flagged_gaps() == 1);
  CHECK_FALSE(kept.clip.is_gap(315, 1));
  // Switched off: nothing checked.
  auto unchecked = hand_fill(raw, 1, 300, 340, [&](index_type r) {
    return Eigen::Vector3d(truth(full, r, 1) + Eigen::Vector3d(0, 0, r >= 310 && r < 330 ? 300.0 : 0.0));
  });
  fill::check_plausibility(raw, unchecked, {.check = false});
  CHECK(unchecked.report.gaps[0].implausibility.empty());
}

TEST_CASE_TEMPLATE("plausibility: a sharp turn the marker never makes", Real, float, double) {
  const auto full = pair<Real>();
  auto raw = full;
  // Over B's gap around the sine's crest (row 50 of every 200), straight up to the crest and
  // straight back: the speed is the marker's own, the corner is 16 m/s² (its own: 2 m/s²).
  const Eigen::Vector3d start = truth(full, 19, 1), crest = truth(full, 50, 1), finish = truth(full, 81, 1);
  auto result = hand_fill(raw, 1, 20, 81, [&](index_type r) {
    return Eigen::Vector3d(r <= 50 ? start + (crest - start) * double(r - 19) / 31.0 : crest + (finish - crest) * double(r - 50) / 31.0);
  });
  fill::check_plausibility(raw, result);
  const auto& g = result.report.gaps[0];
  CHECK(g.outcome == fill::gap_outcome::implausible);
  CHECK(g.implausibility.find("would accelerate at") == 0);
  CHECK(g.implausibility.find("at frame 51") != std::string::npos);
}

TEST_CASE_TEMPLATE("plausibility: an edge fill never goes farther than the marker ever moved", Real, float, double) {
  const auto full = pair<Real>();
  auto raw = full;
  // A trailing gap from the sine's upward zero crossing, continued at its own speed (628 mm/s,
  // no kink): 200 frames later 1257 mm away, where the marker itself, one period later, is
  // back where it was.
  const Eigen::Vector3d at = truth(full, 799, 1);
  auto result = hand_fill(raw, 1, 800, 1000, [&](index_type r) { return Eigen::Vector3d(at + Eigen::Vector3d(2 * pi * double(r - 799), 0, 0)); });
  fill::check_plausibility(raw, result);
  const auto& g = result.report.gaps[0];
  CHECK(g.outcome == fill::gap_outcome::implausible);
  CHECK(g.implausibility.find("from its last seen position") != std::string::npos);
  CHECK(g.implausibility.find("would be 1257 mm from its last seen position 200 frames away") == 0);
  CHECK(g.implausibility.find("the marker never moves more than") != std::string::npos);
}

TEST_CASE_TEMPLATE("plausibility: a fill that leaves its rigid neighbour", Real, float, double) {
  const auto full = pair<Real>();
  auto raw = full;
  // B filled 100 mm beside where it belongs, gently (easing out and back in over the gap's
  // first and last 100 frames), while A, 50 mm below it everywhere, is seen.
  auto result = hand_fill(raw, 1, 300, 600, [&](index_type r) {
    const double s = std::min({1.0, double(r - 299) / 100.0, double(600 - r) / 100.0});
    return Eigen::Vector3d(truth(full, r, 1) + Eigen::Vector3d(0, 50 * (1 - std::cos(pi * s)), 0));
  });
  fill::check_plausibility(raw, result);
  const auto& g = result.report.gaps[0];
  CHECK(g.outcome == fill::gap_outcome::implausible);
  CHECK(g.implausibility.find("mm from A at frame") != std::string::npos);
  CHECK(g.implausibility.find("they stay 50–50 mm apart") != std::string::npos);
}

TEST_CASE_TEMPLATE("extrapolation at the edges is damped and limited", Real, float, double) {
  // A straight line at 2 mm per frame, cut off for its last 40 frames: the edge fill leaves
  // with the line's velocity and slows, x_n + v τ (1 − e^{−k/τ}), never more than v τ away.
  clip<Real> c({"M"}, 200, {100.0, 1});
  for (index_type r = 0; r < 160; ++r) c.set_position(r, 0, Eigen::Matrix<Real, 3, 1>(Real(2 * r), Real(0), Real(500)));
  const auto result = fill::fill_gaps(c, fill::channelwise<gapless::interp::cubic_spline<Real>>{},
                                      {.edges = fill::edge_policy::extrapolate, .extrapolation_damping_frames = 10,
                                       .max_extrapolation_frames = 50});
  REQUIRE(result.report.gaps.size() == 1);
  CHECK(result.report.gaps[0].outcome == fill::gap_outcome::filled);
  const double tol = std::is_same_v<Real, float> ? 2e-3 : 1e-9;
  for (index_type k = 1; k <= 40; ++k)
    CHECK(double(result.clip.position(159 + k, 0).x()) ==
          doctest::Approx(318 + 2 * 10 * (1 - std::exp(-double(k) / 10))).epsilon(tol));
  CHECK(double(result.clip.position(199, 0).x()) < 318 + 20);
  // Longer than max_extrapolation_frames: left, too long.
  const auto limited = fill::fill_gaps(c, fill::channelwise<gapless::interp::cubic_spline<Real>>{},
                                       {.edges = fill::edge_policy::extrapolate, .max_extrapolation_frames = 30});
  CHECK(limited.report.gaps[0].outcome == fill::gap_outcome::edge_too_long);
  CHECK(limited.clip.is_gap(199, 0));
}

TEST_CASE("plausibility on the real recordings: no fill leaves the body") {
  if (!gapless::testing::have_real_data()) return;
  const auto dir = gapless::testing::real_data_dir();
  {
    // walking2 with extrapolated edges once reached z = −2·10⁸ mm (quintic 1.8·10¹²). Now every
    // coordinate stays within 1 m of the box the marker's own samples span.
    const auto c = gapless::c3d::read(dir / "walking2.c3d").points;
    const auto result = fill::fill_gaps(c, fill::channelwise<gapless::interp::quintic_spline<double>>{},
                                        {.edges = fill::edge_policy::extrapolate});
    index_type implausible = 0;
    for (const auto& g : result.report.gaps) implausible += g.outcome == fill::gap_outcome::implausible;
    MESSAGE("walking2, quintic, extrapolated edges: " << result.report.filled_gaps() << " gaps filled, " << implausible
                                                      << " left as implausible");
    for (index_type m = 0; m < c.markers(); ++m) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
      for (index_type r = 0; r < c.frames(); ++r)
        if (!c.is_gap(r, m)) lo = lo.cwiseMin(c.position(r, m)), hi = hi.cwiseMax(c.position(r, m));
      for (index_type r = 0; r < c.frames(); ++r)
        if (!result.clip.is_gap(r, m)) {
          const Eigen::Vector3d p = result.clip.position(r, m);
          CHECK(((p - hi).maxCoeff() <= 1000 && (lo - p).maxCoeff() <= 1000));
        }
    }
    CHECK(gapless::testing::valid_samples_unchanged(c, result.clip));
  }
  {
    // The basket sprint: ForearmL:Marker2, frames 2853–2904, its whole cluster missing; a
    // spline swung it 1.5 m away and back at 19.4 m/s.
    const auto c = gapless::c3d::read(dir / "kinematics_basket_sprint.c3d").points;
    const auto result = fill::fill_gaps(c, fill::channelwise<gapless::interp::cubic_spline<double>>{}, {.max_gap_frames = 200});
    bool seen = false;
    for (const auto& g : result.report.gaps)
      if (g.marker == "ForearmL:Marker2" && c.frame_number(g.gap.begin) == 2853) {
        seen = true;
        MESSAGE("ForearmL:Marker2 2853-2904: " << fill::to_string(g.outcome) << ": " << g.implausibility);
        CHECK(g.outcome == fill::gap_outcome::implausible);
        CHECK_FALSE(g.implausibility.empty());
      }
    CHECK(seen);
    CHECK(gapless::testing::valid_samples_unchanged(c, result.clip));
  }
}
