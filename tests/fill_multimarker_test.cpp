// SPDX-License-Identifier: MIT
// Gap filling across markers — pattern (Nexus), rigid body (Kabsch), PCA (Gløersen & Federolf
// 2016), affine combination, the automatic choice among them and the channel-wise fills — and the rigid fit they
// stand on: exact on motions each method models, continuous
// at the gap ends, declining (NaN, reported) what it cannot fill, never touching a valid
// sample; and better than per-channel interpolation on long gaps in the real recordings.
#include <doctest/doctest.h>

#include <gapless/fill.hpp>
#include <gapless/fill/affine.hpp>
#include <gapless/fill/auto.hpp>
#include <gapless/fill/pattern.hpp>
#include <gapless/fill/pca.hpp>
#include <gapless/fill/rigid.hpp>
#include <gapless/geometry/rigid.hpp>
#include <gapless/interp/linear.hpp>
#include <gapless/instances.hpp> // the heavy entry points, compiled once (tests/instances_*.cpp)

#include "c3d/c3d.hpp"
#include "golden/fill_affine_golden.hpp"
#include "test_support.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

using gapless::clip;
using gapless::index_type;
using gapless::testing::valid_samples_unchanged;
namespace fill = gapless::fill;
namespace geometry = gapless::geometry;

namespace {

template <class Real>
using vec3 = Eigen::Matrix<Real, 3, 1>;

/// A rotation about a unit axis by `angle` radians, in Real.
template <class Real>
Eigen::Matrix<Real, 3, 3> rotation(double angle, vec3<double> axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix().cast<Real>();
}

/// Markers 0–3 a rigid body turning and moving; marker 4 wanders on its own; marker 5 is
/// marker 0 plus an offset that changes linearly with time.
template <class Real>
clip<Real> moving_body(index_type frames = 400) {
  clip<Real> c({"A", "B", "C", "D", "LOOSE", "FOLLOWER"}, frames, {100.0, 1});
  const std::vector<vec3<double>> body{{0, 0, 0}, {120, 0, 10}, {0, 90, -20}, {60, 40, 80}};
  for (index_type r = 0; r < frames; ++r) {
    const double t = double(r) / 100.0;
    const auto R = rotation<double>(0.9 * std::sin(1.1 * t), {0.3, 1.0, 0.2});
    const vec3<double> origin{300 * std::sin(0.7 * t), 200 * std::cos(0.5 * t), 900 + 50 * t};
    for (index_type m = 0; m < 4; ++m) c.set_position(r, m, (R * body[std::size_t(m)] + origin).cast<Real>());
    c.set_position(r, 4, vec3<double>(500 * std::sin(2.3 * t), -400 + 90 * t * t, 700 * std::cos(1.7 * t)).cast<Real>());
    c.set_position(r, 5, (R * body[0] + origin + vec3<double>(40 + 10 * t, -30, 5 * t)).cast<Real>());
  }
  return c;
}

template <class Real>
void cut(clip<Real>& c, index_type m, index_type begin, index_type end) {
  for (index_type r = begin; r < end; ++r) c.set_gap(r, m);
}

template <class Real>
double max_error(const clip<Real>& filled, const clip<Real>& truth, index_type m, index_type begin, index_type end) {
  double e = 0;
  for (index_type r = begin; r < end; ++r) e = std::max(e, double((filled.position(r, m) - truth.position(r, m)).norm()));
  return e;
}

template <class Real>
double tolerance() {
  return std::is_same_v<Real, float> ? 0.05 : 1e-8; // mm, on coordinates of ~1000 mm
}

} // namespace

TEST_CASE_TEMPLATE("fit_rigid recovers a rotation and translation, never a reflection", Real, float, double) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-200, 200);
  Eigen::Matrix<Real, 3, Eigen::Dynamic> from(3, 6), to(3, 6);
  const auto R = rotation<Real>(1.2, {1, -2, 0.5});
  const vec3<Real> t(10, -20, 300);
  for (int i = 0; i < 6; ++i) {
    from.col(i) = vec3<double>(u(rng), u(rng), u(rng)).cast<Real>();
    to.col(i) = R * from.col(i) + t;
  }
  const auto fit = geometry::fit_rigid<Real>(from, to);
  CHECK((fit.rotation - R).norm() < Real(std::is_same_v<Real, float> ? 1e-5 : 1e-12));
  CHECK((fit.translation - t).norm() < Real(std::is_same_v<Real, float> ? 1e-3 : 1e-9));
  CHECK((fit.inverse() * fit).rotation.isIdentity(Real(1e-5)));
  // A mirrored target still gets a proper rotation.
  Eigen::Matrix<Real, 3, Eigen::Dynamic> mirrored = to;
  mirrored.row(0) *= Real(-1);
  CHECK(geometry::fit_rigid<Real>(from, mirrored).rotation.determinant() == doctest::Approx(1.0).epsilon(1e-5));
  // Weights: a zero weight drops a point.
  Eigen::Matrix<Real, 3, Eigen::Dynamic> noisy = to;
  noisy.col(5) += vec3<Real>(50, 0, 0);
  const std::vector<Real> w{1, 1, 1, 1, 1, 0};
  CHECK((geometry::fit_rigid<Real>(from, noisy, w).rotation - R).norm() < Real(1e-4));
  CHECK_THROWS_WITH_AS(geometry::fit_rigid<Real>(from, to.leftCols(5)), doctest::Contains("6 source points and 5 target"),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS(geometry::fit_rigid<Real>(from, to, std::vector<Real>(6, Real(0))),
                       doctest::Contains("every weight is zero"), gapless::invalid_argument);
  // No fit for points whose cross-covariance overflows, or an infinite point: all NaN, every
  // time (the SVD refused such input and the rotation was read from unset memory, so a rigid
  // fill of the same clip came out differently from run to run; found by robustness_test).
  const Real scale = Real(std::is_same_v<Real, float> ? 1e30 : 1e300);
  const Eigen::Matrix<Real, 3, Eigen::Dynamic> far_from = from * scale, far = to * scale;
  Eigen::Matrix<Real, 3, Eigen::Dynamic> infinite = to;
  infinite(1, 2) = std::numeric_limits<Real>::infinity();
  for (const Eigen::Matrix<Real, 3, Eigen::Dynamic>* target : {&far, static_cast<const Eigen::Matrix<Real, 3, Eigen::Dynamic>*>(&infinite)}) {
    const auto none = geometry::fit_rigid<Real>(target == &far ? far_from : from, *target);
    CHECK(none.rotation.array().isNaN().all());
    CHECK(none.translation.array().isNaN().all());
  }
}

TEST_CASE_TEMPLATE("pattern fill follows the donor: Nexus's lin_F + D - lin_D", Real, float, double) {
  const auto truth = moving_body<Real>();
  auto raw = truth;
  cut(raw, 5, 100, 180); // FOLLOWER = A + an offset linear in time: exact with donor A
  cut(raw, 1, 250, 260);
  const auto filled = fill::fill_gaps(raw, fill::pattern{.donor = "A"});
  CHECK(valid_samples_unchanged(raw, filled.clip));
  CHECK(max_error(filled.clip, truth, 5, 100, 180) < tolerance<Real>());
  // The formula itself, at one row, for the gap of B (donor A).
  const index_type r = 255, b = 249, e = 260;
  const Real w = Real(r - b) / Real(e - b);
  const vec3<Real> lin_f = (1 - w) * raw.position(b, 1) + w * raw.position(e, 1);
  const vec3<Real> lin_d = (1 - w) * raw.position(b, 0) + w * raw.position(e, 0);
  CHECK((filled.clip.position(r, 1) - (lin_f + raw.position(r, 0) - lin_d)).norm() < Real(tolerance<Real>()));
  CHECK(filled.report.filled_gaps() == 2);
  CHECK(filled.report.gaps[0].donors == std::vector<std::string>{"A"});
  CHECK(fill::used_text(filled.report.gaps[0]) == "donor A");

  // The automatic donor of FOLLOWER is A (its offset from A changes least).
  const auto automatic = fill::fill_gaps(raw, fill::pattern{});
  CHECK(max_error(automatic.clip, truth, 5, 100, 180) < tolerance<Real>());
  for (const auto& g : automatic.report.gaps)
    if (g.marker == "FOLLOWER") CHECK(g.donors == std::vector<std::string>{"A"});

  // The donor missing inside the gap: declined, left NaN, reported.
  auto both = raw;
  cut(both, 0, 150, 151);
  const auto declined = fill::fill_gaps(both, fill::pattern{.donor = "A"});
  CHECK(declined.clip.is_gap(120, 5));
  CHECK(valid_samples_unchanged(both, declined.clip));
  bool reported = false;
  for (const auto& g : declined.report.gaps)
    reported = reported || (g.marker == "FOLLOWER" && g.outcome == fill::gap_outcome::method_declined);
  CHECK(reported);
  CHECK_THROWS_WITH_AS((void)fill::fill_gaps(raw, fill::pattern{.donor = "NOPE"}),
                       doctest::Contains("donor \"NOPE\" is not a marker"), gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("rigid-body fill rebuilds a marker of a turning body exactly", Real, float, double) {
  const auto truth = moving_body<Real>();
  auto raw = truth;
  cut(raw, 3, 60, 260); // 2 s of D while the body turns by up to ±50°
  for (const auto& method : {fill::rigid_body{.donors = {"A", "B", "C"}}, fill::rigid_body{}}) {
    const auto filled = fill::fill_gaps(raw, method);
    CHECK(valid_samples_unchanged(raw, filled.clip));
    CHECK(max_error(filled.clip, truth, 3, 60, 260) < 10 * tolerance<Real>());
    REQUIRE(filled.report.gaps.size() == 1);
    CHECK(filled.report.gaps[0].outcome == fill::gap_outcome::filled);
  }
  // The automatic donors are the body's markers, not the loose one.
  const auto automatic = fill::fill_gaps(raw, fill::rigid_body{});
  CHECK(std::ranges::find(automatic.report.gaps[0].donors, "LOOSE") == automatic.report.gaps[0].donors.end());

  // Edge gaps: left by default; under hold the marker keeps its place on the body.
  auto edge = truth;
  cut(edge, 2, 0, 50);
  CHECK(fill::fill_gaps(edge, fill::rigid_body{}).report.gaps[0].outcome == fill::gap_outcome::edge_left);
  const auto held = fill::fill_gaps(edge, fill::rigid_body{.donors = {"A", "B", "D"}}, {.edges = fill::edge_policy::hold});
  CHECK(max_error(held.clip, truth, 2, 0, 50) < 10 * tolerance<Real>());

  // A donor missing: declined. Too few donors: an error naming the count.
  auto gappy = raw;
  cut(gappy, 1, 100, 101);
  const auto declined = fill::fill_gaps(gappy, fill::rigid_body{.donors = {"A", "B", "C"}});
  for (const auto& g : declined.report.gaps)
    if (g.marker == "D") CHECK(g.outcome == fill::gap_outcome::method_declined);
  CHECK(declined.clip.is_gap(150, 3));
  CHECK_THROWS_WITH_AS((void)fill::fill_gaps(raw, fill::rigid_body{.donors = {"A", "B"}}),
                       doctest::Contains("2 donors given; a rigid body needs at least 3"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)fill::fill_gaps(raw, fill::rigid_body{.donors = {"A", "B", "A"}}),
                       doctest::Contains("donor \"A\" is named twice"), gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("PCA fill rebuilds correlated markers, meets the gap ends, declines without complete frames", Real,
                   float, double) {
  const auto truth = moving_body<Real>(600);
  auto raw = truth;
  cut(raw, 3, 200, 300);
  cut(raw, 5, 400, 420);
  const auto filled = fill::fill_gaps(raw, fill::pca{});
  CHECK(valid_samples_unchanged(raw, filled.clip));
  CHECK(filled.report.filled_gaps() == 2);
  // The baseline as it is, unchecked: the plausibility check refuses some of its fills.
  const auto linear = fill::fill_gaps(raw, fill::channelwise<gapless::interp::linear<Real>>{}, {.plausibility = {.check = false}});
  const double pca_error = max_error(filled.clip, truth, 3, 200, 300);
  CHECK(pca_error < 0.25 * max_error(linear.clip, truth, 3, 200, 300));
  CHECK(pca_error < 15.0);
  // Continuous at the ends: the first and last filled rows are as close to their valid
  // neighbours as the true motion is.
  for (const auto& [in, out] : {std::pair<index_type, index_type>{200, 199}, {299, 300}}) {
    const double step = double((filled.clip.position(in, 3) - filled.clip.position(out, 3)).norm());
    const double true_step = double((truth.position(in, 3) - truth.position(out, 3)).norm());
    CHECK(step < true_step + 2.0);
  }
  // Without blending, the paper's raw reconstruction: same interior shape, jumps at the ends.
  const auto paper = fill::fill_gaps(raw, fill::pca{.blend_ends = false});
  CHECK(valid_samples_unchanged(raw, paper.clip));
  CHECK(max_error(paper.clip, truth, 3, 200, 300) < 30.0);

  // No other marker to learn from (the only other one is missing at the same time, so R2
  // leaves it out): declined, reported, left NaN.
  auto hopeless = truth.select_markers({"A", "LOOSE"});
  cut(hopeless, 0, 100, 150);
  cut(hopeless, 1, 120, 130);
  const auto declined = fill::fill_gaps(hopeless, fill::pca{});
  CHECK(declined.report.filled_gaps() == 0);
  CHECK(declined.report.left_gaps() == static_cast<index_type>(declined.report.gaps.size()));
  CHECK(valid_samples_unchanged(hopeless, declined.clip));
  CHECK_THROWS_WITH_AS((void)fill::fill_gaps(raw, fill::pca{.min_cumulative_sv = 1.5}),
                       doctest::Contains("0 < min_cumulative_sv <= 1"), gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("affine fill: exact for a point moving with four non-coplanar markers", Real, float, double) {
  // A, B, C, D of the turning body and E, a fifth point of it; LOOSE wanders on its own.
  const auto body = moving_body<Real>(500);
  clip<Real> truth({"A", "B", "C", "D", "E", "LOOSE"}, body.frames(), {100.0, 1});
  for (index_type r = 0; r < body.frames(); ++r) {
    for (index_type m = 0; m < 4; ++m) truth.set_position(r, m, body.position(r, m));
    // E = 0.5 A + 0.3 B − 0.4 C + 0.6 D (weights summing to 1): rigid with the body
    truth.set_position(r, 4, Real(0.5) * body.position(r, 0) + Real(0.3) * body.position(r, 1) -
                                 Real(0.4) * body.position(r, 2) + Real(0.6) * body.position(r, 3));
    truth.set_position(r, 5, body.position(r, 4));
  }
  auto raw = truth;
  cut(raw, 4, 150, 350); // 2 s
  const auto exact = fill::fill_gaps(raw, fill::affine{.donors = {"A", "B", "C", "D"}, .ridge = 0});
  CHECK(valid_samples_unchanged(raw, exact.clip));
  CHECK(max_error(exact.clip, truth, 4, 150, 350) < 10 * tolerance<Real>());
  REQUIRE(exact.report.gaps.size() == 1);
  CHECK(exact.report.gaps[0].donors == std::vector<std::string>{"A", "B", "C", "D"});
  CHECK(fill::used_text(exact.report.gaps[0]) == "donors A B C D");
  // Automatic donors include LOOSE, which gets no weight; the default ridge costs little.
  const auto automatic = fill::fill_gaps(raw, fill::affine{});
  CHECK(valid_samples_unchanged(raw, automatic.clip));
  CHECK(max_error(automatic.clip, truth, 4, 150, 350) < 0.5);
  // The baseline as it is, unchecked: the plausibility check refuses some of its fills.
  const auto linear = fill::fill_gaps(raw, fill::channelwise<gapless::interp::linear<Real>>{}, {.plausibility = {.check = false}});
  CHECK(max_error(automatic.clip, truth, 4, 150, 350) < 0.01 * max_error(linear.clip, truth, 4, 150, 350));

  // A nearby donor seen only next to the gap would leave too few training rows: passed over.
  clip<Real> sparse({"A", "B", "C", "D", "E", "LOOSE", "SPARSE"}, raw.frames(), {100.0, 1});
  for (index_type r = 0; r < raw.frames(); ++r) {
    for (index_type m = 0; m < 6; ++m) sparse.set_position(r, m, raw.position(r, m));
    if (r >= 145 && r < 355) sparse.set_position(r, 6, Real(0.5) * (truth.position(r, 4) + truth.position(r, 0)));
    else sparse.set_gap(r, 6);
  }
  const auto passed_over = fill::fill_gaps(sparse, fill::affine{}, {.markers = {"E"}});
  REQUIRE(passed_over.report.filled_gaps() == 1);
  CHECK(std::ranges::find(passed_over.report.gaps[0].donors, "SPARSE") == passed_over.report.gaps[0].donors.end());
  CHECK(max_error(passed_over.clip, truth, 4, 150, 350) < 0.5);

  // A given donor missing in the gap: declined, NaN, reported. Bad donors: errors naming them.
  auto gappy = raw;
  cut(gappy, 1, 200, 201);
  const auto declined = fill::fill_gaps(gappy, fill::affine{.donors = {"A", "B", "C", "D"}});
  for (const auto& g : declined.report.gaps)
    if (g.marker == "E") CHECK(g.outcome == fill::gap_outcome::method_declined);
  CHECK(declined.clip.is_gap(250, 4));
  CHECK(valid_samples_unchanged(gappy, declined.clip));
  CHECK_THROWS_WITH_AS((void)fill::fill_gaps(raw, fill::affine{.donors = {"A", "Q"}}), doctest::Contains("donor \"Q\""),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)fill::fill_gaps(raw, fill::affine{.donors = {"A", "B", "A"}}),
                       doctest::Contains("donor \"A\" is named twice"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)fill::fill_gaps(raw, fill::affine{.donors = {}, .max_donors = 1}), doctest::Contains("max_donors = 1"),
                       gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("affine fill matches an independent NumPy least-squares fill", Real, float, double) {
  namespace golden = gapless::golden::fill_affine;
  // The clip of tests/golden/generate_fill_affine.py: five markers moving non-rigidly.
  clip<Real> c({"M0", "M1", "M2", "M3", "M4"}, golden::frames, {100.0, 1});
  for (index_type r = 0; r < golden::frames; ++r) {
    const double t = double(r) / 100.0;
    for (index_type j = 0; j < 5; ++j) {
      const double jd = double(j);
      c.set_position(r, j,
                     vec3<double>(100 * jd + 50 * std::sin(1.3 * t + jd) + 10 * std::cos(2.1 * t * (jd + 1)),
                                  30 * jd + 40 * std::cos(0.9 * t + 0.5 * jd) + 5 * std::sin(3.3 * t),
                                  1000 + 20 * jd + 25 * std::sin(0.7 * t + 0.3 * jd) * std::cos(1.1 * t))
                         .cast<Real>());
    }
  }
  cut(c, 0, golden::gap_begin, golden::gap_end);
  const auto filled = fill::fill_gaps(c, fill::affine{.donors = {"M1", "M2", "M3", "M4"}});
  CHECK(valid_samples_unchanged(c, filled.clip));
  const double tol = std::is_same_v<Real, float> ? 0.005 : 1e-8;
  double worst = 0;
  for (index_type r = golden::gap_begin; r < golden::gap_end; ++r)
    for (int a = 0; a < 3; ++a)
      worst = std::max(worst, std::abs(double(filled.clip.position(r, 0)[a]) -
                                       golden::filled[3 * (r - golden::gap_begin) + a]));
  CHECK(worst < tol);
}

TEST_CASE_TEMPLATE("auto fill: validated per gap, weighted toward what the recording supports", Real, float, double) {
  const auto truth = moving_body<Real>(600);
  auto raw = truth;
  cut(raw, 3, 200, 300); // D of the rigid body: rigid and PCA can rebuild it, interpolation cannot
  cut(raw, 4, 100, 103); // LOOSE, a short gap: interpolation is right here
  cut(raw, 2, 0, 20);    // an edge gap, left under the default edge policy
  const auto filled = fill::fill_gaps(raw, fill::automatic{});
  CHECK(valid_samples_unchanged(raw, filled.clip));
  CHECK(filled.report.filled_gaps() == 2);
  CHECK(filled.clip.is_gap(10, 2));
  const auto spline = fill::fill_gaps(raw, fill::channelwise<gapless::interp::cubic_spline<Real>>{});
  CHECK(max_error(filled.clip, truth, 3, 200, 300) < 0.01 * max_error(spline.clip, truth, 3, 200, 300));
  CHECK(max_error(filled.clip, truth, 4, 100, 103) < 1.0);
  for (const auto& g : filled.report.gaps) {
    CAPTURE(g.marker);
    if (g.outcome != fill::gap_outcome::filled) continue;
    REQUIRE(!g.blend.empty());
    double total = 0;
    for (const auto& b : g.blend) total += b.weight;
    CHECK(total == doctest::Approx(1.0));
    if (g.marker == "D") CHECK(g.blend.front().method == "rigid body"); // the exact method leads the blend
  }
  // One candidate only: the best alone.
  const auto best = fill::fill_gaps(raw, fill::automatic{.combine = 1});
  for (const auto& g : best.report.gaps)
    if (g.marker == "D") {
      CHECK(g.blend == std::vector<fill::blend_share>{{"rigid body", 1.0}});
      REQUIRE(g.expected_error_mm.has_value()); // and the validation error it measured
      CHECK(*g.expected_error_mm < 1e-2);
      CHECK(g.trial_gaps > 0);
      CHECK(fill::used_text(g) == "rigid body 1.00; expected error " + gapless::detail::fixed(*g.expected_error_mm, 2) +
                                      " mm (on " + std::to_string(g.trial_gaps) + " trial gaps)");
    }
  // Nothing to learn from and nothing to interpolate: declined, NaN, reported.
  auto lonely = truth.select_markers({"A"});
  for (index_type r = 1; r < lonely.frames(); ++r) lonely.set_gap(r, 0);
  const auto declined = fill::fill_gaps(lonely, fill::automatic{}, {.edges = fill::edge_policy::hold});
  CHECK(declined.report.filled_gaps() == 0);
  CHECK(valid_samples_unchanged(lonely, declined.clip));
  CHECK_THROWS_WITH_AS((void)fill::fill_gaps(raw, fill::automatic{.combine = 0}), doctest::Contains("combine = 0"),
                       gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("auto fill scores its candidates where the real gap's donors are present; lists of candidates",
                   Real, float, double) {
  const auto truth = moving_body<Real>(600);
  auto raw = truth;
  cut(raw, 3, 300, 360); // D of the rigid body
  for (index_type m : {0, 1, 2}) cut(raw, m, 200, 260); // its donors, where the nearest trial gap would go
  const auto spline = fill::fill_gaps(raw, fill::channelwise<gapless::interp::cubic_spline<Real>>{});
  const auto filled = fill::fill_gaps(raw, fill::automatic{});
  CHECK(valid_samples_unchanged(raw, filled.clip));
  CHECK(max_error(filled.clip, truth, 3, 300, 360) < 0.01 * max_error(spline.clip, truth, 3, 300, 360));
  // The candidates are a list of types; the note names them by their own names.
  const auto two = fill::fill_gaps(raw, fill::automatic_of<fill::rigid_body, fill::channelwise_of<gapless::interp::linear>>{});
  const auto more = fill::fill_gaps(raw, fill::automatic_of<fill::channelwise_of<gapless::interp::linear>>{}.with(fill::rigid_body{}));
  for (const auto* result : {&two, &more})
    for (const auto& g : result->report.gaps)
      if (g.marker == "D") {
        CAPTURE(fill::used_text(g));
        REQUIRE(g.blend.size() == 2);
        CHECK(g.blend[0].method == "rigid body"); // exact, so it leads
        CHECK(g.blend[1].method == "linear");
        CHECK(fill::used_text(g).rfind("rigid body 1.00 + linear 0.00", 0) == 0);
      }
  CHECK(max_error(two.clip, truth, 3, 300, 360) == doctest::Approx(max_error(more.clip, truth, 3, 300, 360)));
}

TEST_CASE_TEMPLATE("fill_options::markers fills only the named markers", Real, float, double) {
  auto raw = moving_body<Real>();
  cut(raw, 3, 60, 80);
  cut(raw, 5, 60, 80);
  const auto only = fill::fill_gaps(raw, fill::rigid_body{}, {.markers = {"D"}});
  CHECK(!only.clip.is_gap(70, 3));
  CHECK(only.clip.is_gap(70, 5));
  CHECK(only.report.gaps.size() == 1);
  CHECK_THROWS_WITH_AS((void)fill::fill_gaps(raw, fill::channelwise<gapless::interp::linear<Real>>{}, {.markers = {"Q"}}),
                       doctest::Contains("marker \"Q\" to fill is not a marker"), gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("a gap whose rebuild is not finite is declined, not reported filled", Real, float, double) {
  // Found by robustness_test: donors at 1e30 overflow the rigid fit in float (no rotation),
  // and a donor holding inf makes the pattern fill inf − inf; such gaps stayed NaN (or became
  // inf) while the report said "filled".
  const auto truth = moving_body<Real>(100);
  auto raw = truth;
  cut(raw, 3, 40, 45);
  auto huge = raw;
  huge.marker(2) *= Real(std::is_same_v<Real, float> ? 1e30 : 1e300);
  auto infinite = raw;
  infinite.data()(42, 3 * 0 + 1) = std::numeric_limits<Real>::infinity();
  const auto check = [](const clip<Real>& in, const fill::fill_result<Real>& out) {
    CHECK(valid_samples_unchanged(in, out.clip));
    REQUIRE(out.report.gaps.size() == 1);
    const auto& g = out.report.gaps[0];
    for (index_type r = g.gap.begin; r < g.gap.end; ++r) {
      INFO("row " << r << ": " << fill::to_string(g.outcome));
      if (g.outcome == fill::gap_outcome::filled) CHECK(out.clip.position(r, 3).allFinite());
      else CHECK(out.clip.is_gap(r, 3));
    }
  };
  check(huge, fill::fill_gaps(huge, fill::rigid_body{.donors = {"A", "B", "C"}}));
  const auto pattern = fill::fill_gaps(infinite, fill::pattern{"A"});
  check(infinite, pattern);
  CHECK(pattern.report.gaps[0].outcome == fill::gap_outcome::method_declined);
  // The same clips with finite donors are filled as before.
  CHECK(fill::fill_gaps(raw, fill::rigid_body{.donors = {"A", "B", "C"}}).report.gaps[0].outcome == fill::gap_outcome::filled);
  CHECK(fill::fill_gaps(raw, fill::pattern{"A"}).report.gaps[0].outcome == fill::gap_outcome::filled);
}

TEST_CASE("multi-marker and auto fills beat linear interpolation on long gaps in real recordings") {
  if (!gapless::testing::have_real_data()) return;
  for (const std::string file : {"test1.c3d", "Vicon.c3d", "M1_02_v2_gest1_sample0.c3d"}) {
    CAPTURE(file);
    const auto truth = gapless::c3d::read(gapless::testing::real_data_dir() / file).points;
    std::mt19937 rng(7);
    double linear = 0, rigid = 0, pca = 0, pattern = 0, affine = 0, automatic = 0;
    int trials = 0;
    const index_type len = static_cast<index_type>(0.5 * truth.rate());
    for (int attempt = 0; attempt < 400 && trials < 6; ++attempt) {
      const auto m = std::uniform_int_distribution<index_type>(0, truth.markers() - 1)(rng);
      const auto b = std::uniform_int_distribution<index_type>(10, truth.frames() - len - 10)(rng);
      bool complete = true, moves = false;
      for (index_type r = b - 1; r <= b + len; ++r) complete = complete && !truth.is_gap(r, m);
      if (!complete) continue;
      moves = (truth.position(b - 1, m) - truth.position(b + len / 2, m)).norm() > 30;
      if (!moves) continue;
      auto raw = truth;
      cut(raw, m, b, b + len);
      const fill::fill_options only{.markers = {truth.marker_name(m)}};
      const auto error = [&](const auto& method) {
        const auto r = fill::fill_gaps(raw, method, only);
        CHECK(valid_samples_unchanged(raw, r.clip));
        return r.clip.is_gap(b, m) ? 1e9 : max_error(r.clip, truth, m, b, b + len);
      };
      linear += error(fill::channelwise<gapless::interp::linear<double>>{});
      rigid += error(fill::rigid_body{});
      pca += error(fill::pca{});
      pattern += error(fill::pattern{});
      affine += error(fill::affine{});
      automatic += error(fill::automatic{});
      ++trials;
    }
    REQUIRE(trials == 6);
    MESSAGE(file << ": max error over 0.5 s gaps, mean of 6: linear " << linear / 6 << " mm, pattern " << pattern / 6
                 << ", rigid " << rigid / 6 << ", pca " << pca / 6 << ", affine " << affine / 6 << ", auto " << automatic / 6);
    CHECK(rigid < 0.5 * linear);
    CHECK(pca < 0.5 * linear);
    CHECK(pattern < linear);
    CHECK(affine < 0.5 * linear);
    CHECK(automatic < 1.25 * std::min({rigid, pca, pattern, affine}) + 0.05); // validated choice: near the best, or better
  }
}

TEST_CASE("fill methods take designated initializers for any subset of their fields") {
  // Every member has a default, so `-Wextra -Werror` (missing-field-initializers) accepts
  // naming only some of them; this file is compiled with those flags.
  const fill::affine a{.min_context_rows = 5};
  const fill::rigid_body r{.donors = {"A", "B", "C"}};
  const fill::virtual_marker v{.name = "LASI"};
  CHECK(a.donors.empty());
  CHECK(r.donors.size() == 3);
  CHECK(v.donors.empty());
}

TEST_CASE("fill reports: the words come from the record's fields (fill::used_text, describe, summary)") {
  fill::gap_record g{"RWRB", 4, gapless::gap{119, 141, gapless::gap_kind::interior}};
  g.donors = {"RWRA", "RFIN", "RELB"};
  CHECK(fill::describe(g, 1) == "filled RWRB frames 120-141 (22 frames, interior): donors RWRA RFIN RELB");
  g.donors.clear();
  g.blend = {{"rigid body", 0.7}, {"pca", 0.3}};
  CHECK(fill::used_text(g) == "rigid body 0.70 + pca 0.30; no evidence of its error (no room for a trial gap)");
  g.expected_error_mm = 1.204;
  g.trial_gaps = 6;
  CHECK(fill::used_text(g) == "rigid body 0.70 + pca 0.30; expected error 1.20 mm (on 6 trial gaps)");
  g.implausibility = "would move at 19.40 m/s";
  CHECK(fill::describe(g, 101).find("frames 220-241") != std::string::npos);
  CHECK(fill::describe(g).ends_with("; IMPLAUSIBLE, kept: would move at 19.40 m/s"));
  fill::gap_record left{"LTOE", 9, gapless::gap{0, 40, gapless::gap_kind::leading}, fill::gap_outcome::edge_left};
  CHECK(fill::describe(left) == "left   LTOE frames 1-40 (40 frames, leading): at the edge (edge policy: leave)");
  left.outcome = fill::gap_outcome::method_declined;
  left.note = "too few frames to learn from";
  CHECK(fill::describe(left).ends_with(": the method could not fill it (too few frames to learn from)"));

  const fill::fill_report report{"auto", {g, left}, {"LKneeAngles"}};
  CHECK(fill::summary(report) == "method auto: filled 1 gaps (22 marker-frames); left 1 gaps (40 marker-frames); 1 "
                                 "implausible fills kept on request (flagged); 1 model output (angles, forces, moments, "
                                 "powers) left alone: LKneeAngles");
}
