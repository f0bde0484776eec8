// SPDX-License-Identifier: MIT
// Splicing signs: boundaries on synthetic takes with known answers and on the real
// sign-language take, trimming, alignment, duration models, every transition policy's
// properties (exact on straight lines, meets the signs, arch height, via point), and the
// layout and annotations of `concatenate`.
#include <doctest/doctest.h>

#include <gapless/interp.hpp>
#include <gapless/splice.hpp>
#include <gapless/instances.hpp> // the heavy entry points, compiled once (tests/instances_*.cpp)

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "c3d/c3d.hpp"
#include "test_support.hpp"

using namespace gapless;
using splice::sign;

namespace {

double minimum_jerk_shape(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

/// A take at 100 Hz: rest (hands at z = 800) for `rest` frames, a minimum-jerk lift of 40
/// frames to z = 1200, a stroke (a circle of 80 mm radius in the frontal plane, with a
/// minimum-jerk angle so it starts and ends still) of `stroke` frames, a 40-frame drop and
/// rest again. The sign is the stroke: rows [rest + 40, rest + 40 + stroke). Trunk markers
/// stand still at `offset`; RFIN rides 60 mm above RHAND.
template <class Real>
clip<Real> synthetic_take(index_type rest = 50, index_type stroke = 60, Eigen::Vector3d offset = Eigen::Vector3d::Zero(),
                          double jitter_mm = 0, unsigned seed = 1) {
  const std::vector<std::string> names{"C7", "CLAV", "STRN", "LSHO", "RSHO", "LHAND", "RHAND", "RFIN"};
  const index_type n = rest + 40 + stroke + 40 + rest;
  clip<Real> c(names, n, time_base{100.0, 1});
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, jitter_mm);
  const Eigen::Vector3d trunk[5] = {{0, 0, 1450}, {0, 80, 1400}, {0, 90, 1250}, {-180, 0, 1400}, {180, 0, 1400}};
  for (index_type r = 0; r < n; ++r) {
    Eigen::Vector3d rhand(200, 150, 800), lhand(-200, 150, 800);
    const double lift = r < rest + 40 ? minimum_jerk_shape(double(r - rest) / 40)
                                      : 1 - minimum_jerk_shape(double(r - rest - 40 - stroke) / 40);
    rhand.z() += 400 * lift;
    lhand.z() += 400 * lift;
    if (r >= rest + 40 && r < rest + 40 + stroke) {
      const double angle = 2 * std::numbers::pi * minimum_jerk_shape(double(r - rest - 40) / double(stroke - 1));
      rhand += Eigen::Vector3d(80 * std::sin(angle), 0, 80 * (1 - std::cos(angle)));
    }
    const Eigen::Vector3d at[8] = {trunk[0], trunk[1], trunk[2], trunk[3], trunk[4], lhand, rhand,
                                   rhand + Eigen::Vector3d(0, 0, 60)};
    for (index_type m = 0; m < 8; ++m) {
      Eigen::Vector3d p = at[m] + offset;
      if (jitter_mm > 0) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      c.set_position(r, m, p.cast<Real>());
    }
  }
  return c;
}

/// A sign whose every marker moves on one straight line at constant velocity: take rows
/// 0 … frames−1 at times t0 + row.
template <class Real>
sign<Real> straight_sign(index_type frames, double t0) {
  clip<Real> c({"A", "B"}, frames, time_base{100.0, 1});
  for (index_type r = 0; r < frames; ++r) {
    const double t = t0 + double(r);
    c.set_position(r, 0, Eigen::Vector3d(10 + 2 * t, -3 * t, 1000 + 0.5 * t).cast<Real>());
    c.set_position(r, 1, Eigen::Vector3d(-4 * t, 100 + t, 900 - 1.5 * t).cast<Real>());
  }
  return splice::whole_take(std::move(c));
}

template <class Real>
constexpr double tolerance() {
  return std::is_same_v<Real, float> ? 2e-2 : 1e-7;
}

} // namespace

TEST_CASE_TEMPLATE("find_sign_boundaries: the stroke of a synthetic take, with and without jitter", Real, float, double) {
  for (double jitter : {0.0, 0.5}) {
    CAPTURE(jitter);
    const auto take = synthetic_take<Real>(50, 60, Eigen::Vector3d::Zero(), jitter);
    const auto b = splice::find_sign_boundaries(take);
    CHECK(b.hands == std::vector<std::string>{"LHAND", "RHAND"});
    CHECK(std::abs(b.begin - 90) <= 3);
    CHECK(std::abs(b.end - 150) <= 3);
    CHECK(b.movement_begin >= 45);
    CHECK(b.movement_begin < 60);
    CHECK(b.movement_end > 180);
    CHECK(b.movement_end <= 200);
    CHECK(std::abs(b.rest_height_mm - 800) < 2);
    CHECK(b.peak_lift_mm > 400);
    REQUIRE(b.notes.size() >= 3);
    CHECK(b.notes.back().find("frame " + std::to_string(b.begin + 1)) != std::string::npos);
  }
}

TEST_CASE("find_sign_boundaries: signing-space box, manual ranges, still takes, errors") {
  const auto take = synthetic_take<double>();
  const splice::signing_space box{.space = splice::box{{-1000, -1000, 1150}, {1000, 1000, 2000}}};
  const auto boxed = splice::find_sign_boundaries(take, box);
  // The hands pass z = 1150 during the lift (s ≈ 0.79 of the 40 frames) and the drop.
  CHECK(boxed.begin > 70);
  CHECK(boxed.begin < 90);
  CHECK(boxed.end > 150);
  CHECK(boxed.end < 170);
  CHECK(boxed.rule == "signing space");
  const auto derived = splice::find_sign_boundaries(take, splice::signing_space{}); // "lifted 0.3 of the peak lift"
  CHECK(derived.begin < boxed.begin);
  CHECK(derived.end > boxed.end);
  CHECK(splice::find_sign_boundaries(take).rule == "speed minima");

  splice::boundary_options manual;
  manual.manual = std::pair<index_type, index_type>{10, 20};
  const auto m = splice::find_sign_boundaries(take, manual);
  CHECK(m.begin == 10);
  CHECK(m.end == 20);
  CHECK(m.notes.at(0).find("manual") != std::string::npos);
  CHECK(m.rule == "manual");
  manual.manual = std::pair<index_type, index_type>{10, 10000};
  CHECK_THROWS_WITH_AS(splice::find_sign_boundaries(take, manual), doctest::Contains("10000"), invalid_argument);

  clip<double> still({"RHAND", "C7"}, 100);
  still.data().setConstant(500);
  const auto s = splice::find_sign_boundaries(still);
  CHECK(s.begin == 0);
  CHECK(s.end == 100);
  CHECK(s.notes.at(0).find("no movement") != std::string::npos);

  splice::boundary_options bad_hand;
  bad_hand.hands = {"RWRIST"};
  CHECK_THROWS_WITH_AS(splice::find_sign_boundaries(take, bad_hand), doctest::Contains("RWRIST"), invalid_argument);

  // The same take recorded y-up (y and z exchanged) is cut alike with vertical_axis = y.
  clip<double> y_up = take;
  for (index_type k = 0; k < take.markers(); ++k) {
    y_up.data().col(3 * k + 1) = take.data().col(3 * k + 2);
    y_up.data().col(3 * k + 2) = take.data().col(3 * k + 1);
  }
  const auto z_cut = splice::find_sign_boundaries(take);
  const auto y_cut = splice::find_sign_boundaries(y_up, {.vertical_axis = axis::y});
  CHECK(y_cut.begin == z_cut.begin);
  CHECK(y_cut.end == z_cut.end);
  CHECK(y_cut.rest_height_mm == z_cut.rest_height_mm);
  CHECK_THROWS_WITH_AS(splice::find_sign_boundaries(take, {.vertical_axis = static_cast<axis>(5)}),
                       doctest::Contains("vertical_axis 5 is not x, y or z"), invalid_argument);
}

TEST_CASE("find_sign_boundaries on the real sign-language take M1_02_v2_gest1_sample0") {
  if (!testing::have_real_data()) return;
  const auto rec = c3d::read(testing::real_data_dir() / "M1_02_v2_gest1_sample0.c3d");
  const auto& take = rec.points;
  const auto b = splice::find_sign_boundaries(take);
  for (const auto& n : b.notes) MESSAGE(n);
  REQUIRE(b.hands.size() == 4); // LIHAND, LOHAND, RIHAND, ROHAND
  // The take rests, lifts both hands ~0.4 s, signs, holds high and drops back: the sign must
  // sit strictly inside the movement, start after the lift's speed peak and end before the
  // drop's, and the hands must be well above rest at both boundaries.
  CHECK(b.movement_begin < b.begin);
  CHECK(b.begin < b.end);
  CHECK(b.end < b.movement_end);
  const auto hands = markers::hand_markers(take);
  const auto speed = splice::hand_speed(take, hands);
  const auto height = splice::hand_height(take, hands);
  const auto lift_peak = std::max_element(speed.begin(), speed.begin() + b.begin) - speed.begin();
  CHECK(lift_peak > b.movement_begin);
  CHECK(speed[std::size_t(b.begin)] < 0.6 * speed[std::size_t(lift_peak)]);
  CHECK(height[std::size_t(b.begin)] - b.rest_height_mm > 0.3 * b.peak_lift_mm);
  CHECK(height[std::size_t(b.end - 1)] - b.rest_height_mm > 0.3 * b.peak_lift_mm);
  // It rests at least 0.3 s before and 0.2 s after.
  CHECK(b.movement_begin > index_type(0.3 * take.rate()));
  CHECK(take.frames() - b.movement_end > index_type(0.2 * take.rate()));
}

TEST_CASE_TEMPLATE("trim keeps context rows; alignment undoes a move of the signer", Real, float, double) {
  const auto take = synthetic_take<Real>();
  splice::sign_boundaries b;
  b.begin = 90;
  b.end = 150;
  const auto s = splice::trim(take, b, 10);
  CHECK(s.take.frames() == 80);
  CHECK(s.begin == 10);
  CHECK(s.end == 70);
  CHECK(s.take.first_frame() == 81);
  CHECK(s.take.position(s.begin, 6) == take.position(90, 6));
  const auto edge = splice::trim(take, b, 200);
  CHECK(edge.take.frames() == take.frames());
  CHECK(edge.begin == 90);

  // The next take stands 120 mm aside and 30 mm higher, turned 20° about the vertical.
  const double angle = 20 * std::numbers::pi / 180;
  geometry::rigid_transform<Real> moved;
  moved.rotation = Eigen::AngleAxis<Real>(Real(angle), Eigen::Matrix<Real, 3, 1>::UnitZ()).toRotationMatrix();
  moved.translation = Eigen::Matrix<Real, 3, 1>(120, -40, 30);
  const sign<Real> first = splice::whole_take(take);
  const sign<Real> second = splice::whole_take(geometry::transformed(take, moved));
  splice::align_options o;
  o.rotate_about_vertical = true;
  const auto back = splice::aligned(first, second, o);
  double worst = 0;
  for (index_type m = 0; m < take.markers(); ++m)
    worst = std::max(worst, double((back.take.position(0, m) - take.position(take.frames() - 1, m)).norm()));
  CHECK(worst < (std::is_same_v<Real, float> ? 5e-2 : 1e-6)); // rest pose at both ends: same positions
  o.rotate_about_vertical = false;
  const auto shifted = splice::aligned(first, second, o);
  const auto t = splice::alignment(first, second, o);
  CHECK(t.rotation.isIdentity());
  // The trunk centroid matches; the hands, turned, do not.
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
  for (index_type m = 0; m < 5; ++m)
    a += take.position(take.frames() - 1, m).template cast<double>(), c += shifted.take.position(0, m).template cast<double>();
  CHECK((a - c).norm() < (std::is_same_v<Real, float> ? 5e-2 : 1e-6));

  splice::align_options missing;
  missing.trunk = {"T10"};
  CHECK_THROWS_WITH_AS(splice::alignment(first, second, missing), doctest::Contains("T10"), invalid_argument);
}

TEST_CASE("duration models: fixed, the thesis's distance rate, a fitted Fitts law") {
  CHECK(splice::duration::fixed{12}.frames({500, 100}) == 12);
  const splice::duration::distance_rate thesis;
  CHECK(thesis.frames({200, 100}) == 30);
  CHECK(thesis.frames({100, 100}) == 15);
  CHECK(thesis.frames({200, 200}) == 60); // scaled with the rate
  CHECK(thesis.frames({0, 100}) == 1);    // at least the minimum
  const splice::duration::fitts law{0.15, 0.08, 40, 1};
  CHECK(law.seconds(40) == doctest::Approx(0.23));
  CHECK(law.frames({40, 100}) == 22);
  CHECK(law.frames({1000, 100}) < 2 * law.frames({250, 100})); // less than linear

  std::vector<splice::movement> moves;
  for (double d : {20.0, 50.0, 80.0, 130.0, 200.0, 320.0, 500.0}) moves.push_back({0, 0, d, law.seconds(d), 0, 0});
  const auto fit = splice::fit_fitts(moves);
  CHECK(fit.law.a_s == doctest::Approx(0.15).epsilon(1e-3));
  CHECK(fit.law.b_s == doctest::Approx(0.08).epsilon(1e-3));
  CHECK(fit.law.c_mm == doctest::Approx(40).epsilon(1e-2));
  CHECK(fit.rms_s < 1e-6);
  CHECK(fit.samples == 7);
  moves.resize(2);
  CHECK_THROWS_WITH_AS(splice::fit_fitts(moves), doctest::Contains("2 movements"), invalid_argument);
}

TEST_CASE("movements: the take's lift, stroke and drop, with their arch") {
  const auto take = synthetic_take<double>();
  const auto moves = splice::movements(take, take.marker_index("LHAND"));
  // The left hand only lifts and drops: two movements of 400 mm, straight (no arch).
  REQUIRE(moves.size() == 2);
  for (const auto& mv : moves) {
    CHECK(mv.distance_mm == doctest::Approx(400).epsilon(0.02));
    CHECK(mv.arch_mm < 1);
    CHECK(mv.seconds == doctest::Approx(0.4).epsilon(0.1));
  }
  CHECK(splice::fit_arch_ratio(moves) < 0.01);
}

TEST_CASE_TEMPLATE("every transition policy is exact on straight lines at constant speed", Real, float, double) {
  // Two signs on the same lines: the first covers t = 0 … 39, the second t = 52 … 91, so
  // the 12 transition frames are t = 40 … 51 of the same straight motion.
  const auto a = straight_sign<Real>(40, 0), b = straight_sign<Real>(40, 52);
  const auto truth = straight_sign<Real>(12, 40);
  auto check = [&](const auto& policy, const char* what) {
    CAPTURE(what);
    const auto made = policy.transition(a, b, 12);
    REQUIRE(made.rows() == 12);
    REQUIRE(made.cols() == 6);
    CHECK(double((made - truth.take.data()).cwiseAbs().maxCoeff()) < tolerance<Real>() * 10);
  };
  using namespace gapless::interp;
  check(splice::interpolated<linear<double>>{}, "linear");
  check(splice::interpolated<linear<double>>{.context_frames = 1}, "linear, one frame a side");
  check(splice::interpolated<pchip<double>>{}, "pchip");
  check(splice::interpolated<cubic_spline<double>>{}, "spline");
  check(splice::interpolated<cubic_spline<double>>{.context_frames = 4}, "spline, 4 frames");
  check(splice::interpolated<akima<double>>{}, "akima");
  check(splice::interpolated<makima<double>>{}, "makima");
  check(splice::interpolated<catmull_rom<double>>{}, "catmull-rom");
  check(splice::interpolated<quintic_spline<double>>{.context_frames = 10}, "quintic");
  check(splice::interpolated<cubic_spline<float>>{}, "spline in float");
  check(splice::minimum_jerk{}, "minimum jerk");
  check(splice::minimum_jerk{.derivative_frames = 3}, "minimum jerk, raw differences");
  check(splice::arched<>{.arch_ratio = 0}, "arched with no arch");
  // The cross-fade blends a's continuation and b's lead-in, both on the line here.
  const auto long_a = straight_sign<Real>(80, 0), long_b = straight_sign<Real>(80, 12);
  const sign<Real> ca{long_a.take, 0, 40}, cb{long_b.take, 40, 80};
  const auto faded = splice::cross_fade{}.transition(ca, cb, 12);
  CHECK(double((faded - truth.take.data()).cwiseAbs().maxCoeff()) < tolerance<Real>() * 10);
}

TEST_CASE("arched and minimum-jerk transitions: the arch height, the via point, smooth ends") {
  // Two still signs 300 mm apart horizontally: every interpolant gives the straight line;
  // the arch lifts its middle by arch_ratio × 300 mm.
  clip<double> left({"RHAND"}, 20), right({"RHAND"}, 20);
  for (index_type r = 0; r < 20; ++r) {
    left.set_position(r, 0, {0, 0, 1000});
    right.set_position(r, 0, {300, 0, 1000});
  }
  const auto a = splice::whole_take(left), b = splice::whole_take(right);
  const index_type n = 21; // odd: the middle, t = 10, is an output frame
  const auto arch = splice::arched<>{.arch_ratio = 0.2}.transition(a, b, n);
  CHECK(arch(10, 2) == doctest::Approx(1060));
  CHECK(arch(10, 0) == doctest::Approx(150));
  CHECK(std::abs(arch(10, 1)) < 1e-9);
  const auto via = splice::minimum_jerk{.via_arch_ratio = 0.2}.transition(a, b, n);
  CHECK(via(10, 2) == doctest::Approx(1060));
  CHECK(via(10, 0) == doctest::Approx(150));
  const auto plain = splice::minimum_jerk{}.transition(a, b, n);
  CHECK(plain(10, 2) == doctest::Approx(1000));
  CHECK(plain(10, 0) == doctest::Approx(150)); // symmetric minimum-jerk profile: half way at half time
  // From rest to rest the minimum-jerk path starts and ends still: its first step is tiny.
  CHECK(plain(0, 0) < 1.0);
  CHECK(300 - plain(n - 1, 0) < 1.0);
  // The via point keeps the jerk-optimal velocity there, not a stop: the hand passes through
  // it at about the speed of the plain profile's peak (25.6 mm per frame).
  CHECK(via(11, 0) - via(9, 0) > 20);
}

TEST_CASE_TEMPLATE("concatenate: exact layout with whole takes and no alignment, annotations, errors", Real, float, double) {
  const auto take_a = synthetic_take<Real>(20, 40), take_b = synthetic_take<Real>(30, 50, {50, 20, 0});
  const std::vector<sign<Real>> signs{splice::whole_take(take_a), splice::whole_take(take_b)};
  splice::concatenate_options o;
  o.align = false;
  const auto s = splice::concatenate(signs, splice::interpolated<interp::makima<double>>{}, splice::duration::fixed{17}, o);
  const index_type na = take_a.frames(), nb = take_b.frames();
  REQUIRE(s.clip.frames() == na + 17 + nb);
  CHECK(s.clip.data().topRows(na) == take_a.data());
  CHECK(s.clip.data().bottomRows(nb) == take_b.data());
  CHECK(s.clip.data().middleRows(na, 17).allFinite());
  REQUIRE(s.parts.size() == 3);
  CHECK(s.parts[0].kind == splice::part_kind::sign);
  CHECK(s.parts[1].kind == splice::part_kind::transition);
  CHECK(s.parts[1].begin == na);
  CHECK(s.parts[1].end == na + 17);
  CHECK(s.parts[2].index == 1);
  REQUIRE(s.sources.size() == std::size_t(s.clip.frames()));
  CHECK(s.sources[0] == splice::frame_source{0, 0});
  CHECK(s.sources[std::size_t(na)] == splice::frame_source{});
  CHECK(s.sources.back() == splice::frame_source{1, nb - 1});
  CHECK(s.clip.first_frame() == 1);
  CHECK(s.notes.at(0).find("17 frames") != std::string::npos);

  // Trimmed and aligned: the second sign's trunk continues the first's.
  const auto ba = splice::find_sign_boundaries(take_a), bb = splice::find_sign_boundaries(take_b);
  const std::vector<sign<Real>> trimmed{splice::trim(take_a, ba, 10), splice::trim(take_b, bb, 10)};
  const auto t = splice::concatenate(trimmed, splice::minimum_jerk{}, splice::duration::distance_rate{});
  CHECK(t.clip.frames() == (ba.end - ba.begin) + (bb.end - bb.begin) + t.parts[1].end - t.parts[1].begin);
  const index_type junction = t.parts[1].end;
  CHECK(double((t.clip.position(junction, 0) - take_a.position(0, 0)).norm()) < 1e-3); // C7 back in place
  CHECK(t.clip.data().allFinite());

  // Markers are the first sign's; a later sign lacking one is named.
  const std::vector<std::string> fewer{"C7", "RHAND"};
  const std::vector<sign<Real>> short_second{signs[0], splice::whole_take(take_b.select_markers(fewer))};
  CHECK_THROWS_WITH_AS(splice::concatenate(short_second, splice::cross_fade{}, splice::duration::fixed{5}),
                       doctest::Contains("sign 2 has no marker \"CLAV\""), invalid_argument);
  const std::vector<sign<Real>> subset{splice::whole_take(take_a.select_markers(fewer)), signs[1]};
  CHECK(splice::concatenate(subset, splice::cross_fade{}, splice::duration::fixed{5}).clip.markers() == 2);
  clip<Real> other_rate = take_b;
  other_rate = clip<Real>(take_b.marker_names(), take_b.data(), time_base{120.0, 1});
  const std::vector<sign<Real>> rates{signs[0], splice::whole_take(other_rate)};
  CHECK_THROWS_WITH_AS(splice::concatenate(rates, splice::cross_fade{}, splice::duration::fixed{5}),
                       doctest::Contains("120.000 Hz"), invalid_argument);
}

namespace {

/// A periodic take: every marker on its own ellipse, period 50 frames, rows [first, first+n).
template <class Real>
sign<Real> periodic_sign(index_type first, index_type n) {
  clip<Real> c({"A", "B", "C"}, n, time_base{100.0, 1});
  for (index_type r = 0; r < n; ++r) {
    const double phase = 2 * std::numbers::pi * double(first + r) / 50;
    for (index_type m = 0; m < 3; ++m)
      c.set_position(r, m,
                     Eigen::Vector3d(100 * double(m) + 80 * std::cos(phase + double(m)), 40 * std::sin(phase + double(m)), 1000 + 30 * std::sin(2 * phase))
                         .cast<Real>());
  }
  return splice::whole_take(std::move(c));
}

} // namespace

TEST_CASE_TEMPLATE("motion matching rebuilds periodic movement; automatic chooses it there and is exact on lines", Real,
                   float, double) {
  // The window t = 200 … 229 of a periodic movement: the same phase lies one period earlier
  // in a, so the matched stretch is the truth itself and the offsets are zero.
  const auto a = periodic_sign<Real>(0, 200), b = periodic_sign<Real>(230, 200), truth = periodic_sign<Real>(200, 30);
  const auto matched = splice::motion_matched{}.transition(a, b, 30);
  const double tol = std::is_same_v<Real, float> ? 5e-3 : 1e-9;
  CHECK(double((matched - truth.take.data()).cwiseAbs().maxCoeff()) < tol * 100);
  // A marker missing at the junction is left as a gap; the others are still matched.
  auto gappy = a;
  gappy.take.set_gap(gappy.end - 1, 1);
  const auto partly = splice::motion_matched{}.transition(gappy, b, 30);
  CHECK(partly.middleCols(3, 3).array().isNaN().all());
  CHECK(double((partly.leftCols(3) - truth.take.data().leftCols(3)).cwiseAbs().maxCoeff()) < tol * 100);
  const auto chosen = splice::automatic{}.transition(a, b, 30);
  const auto spline = splice::interpolated<interp::cubic_spline<double>>{}.transition(a, b, 30);
  const double auto_error = double((chosen - truth.take.data()).cwiseAbs().maxCoeff());
  CHECK(auto_error < 0.5 * double((spline - truth.take.data()).cwiseAbs().maxCoeff()));
  // Straight lines at constant speed: every candidate is exact, and so is their blend.
  const auto la = straight_sign<Real>(60, 0), lb = straight_sign<Real>(60, 72), line = straight_sign<Real>(12, 60);
  CHECK(double((splice::automatic{}.transition(la, lb, 12) - line.take.data()).cwiseAbs().maxCoeff()) <
        tolerance<Real>() * 100);
  CHECK(double((splice::motion_matched{}.transition(la, lb, 12) - line.take.data()).cwiseAbs().maxCoeff()) <
        tolerance<Real>() * 100);
  // Signs too short for any validation window: the spline alone.
  const auto sa = straight_sign<Real>(8, 0), sb = straight_sign<Real>(8, 38);
  CHECK(splice::automatic{}.transition(sa, sb, 30) ==
        splice::interpolated<interp::cubic_spline<double>>{}.transition(sa, sb, 30));
}

TEST_CASE("rigid_projected keeps the length of a rotating bar that interpolation shortens") {
  // Two markers on a 200 mm bar turning half a turn about its centre during the transition:
  // the straight-line (linear) transition shortens the bar to nothing in the middle; the
  // projection restores the length at every frame and leaves the bar's centre where it was.
  auto bar = [](index_type first, index_type n) {
    clip<double> c({"P", "Q"}, n);
    for (index_type r = 0; r < n; ++r) {
      const double angle = std::numbers::pi * std::clamp(double(first + r - 19) / 21.0, 0.0, 1.0);
      const Eigen::Vector3d half(100 * std::cos(angle), 100 * std::sin(angle), 0);
      c.set_position(r, 0, Eigen::Vector3d(0, 0, 1000) + half);
      c.set_position(r, 1, Eigen::Vector3d(0, 0, 1000) - half);
    }
    return splice::whole_take(std::move(c));
  };
  const auto a = bar(0, 20), b = bar(40, 20);
  const splice::interpolated<interp::linear<double>> line{.context_frames = 1};
  const auto plain = line.transition(a, b, 20);
  const auto kept = splice::rigid_projected<decltype(line)>{.inner = line}.transition(a, b, 20);
  double shortest = 1e9, worst = 0;
  for (index_type r = 0; r < 20; ++r) {
    shortest = std::min(shortest, (plain.block<1, 3>(r, 0) - plain.block<1, 3>(r, 3)).norm());
    worst = std::max(worst, std::abs((kept.block<1, 3>(r, 0) - kept.block<1, 3>(r, 3)).norm() - 200));
    CHECK((kept.block<1, 3>(r, 0) + kept.block<1, 3>(r, 3) - plain.block<1, 3>(r, 0) - plain.block<1, 3>(r, 3)).norm() <
          1e-9);
  }
  CHECK(shortest < 20);
  CHECK(worst < 1e-6);
  // Markers that are not rigid in the signs are left as the inner policy made them.
  const auto free = splice::rigid_projected<decltype(line)>{.inner = line, .max_variation = 0}.transition(a, b, 20);
  CHECK(free == plain);
}

TEST_CASE("hand and trunk markers: by name, then by how much they move") {
  const auto take = synthetic_take<double>();
  CHECK(markers::hand_markers(take) == std::vector<index_type>{5, 6}); // LHAND, RHAND
  CHECK(markers::trunk_markers(take) == std::vector<index_type>{0, 1, 2, 3, 4});
  CHECK(markers::hand_markers(take, {"RFIN"}) == std::vector<index_type>{7});
  // Without telling names: the two markers that travel most are the hands; the quarter
  // (at least 3) that travel least are the trunk.
  auto anonymous = take;
  for (index_type m = 0; m < take.markers(); ++m) anonymous.rename_marker(m, "M" + std::to_string(m));
  CHECK(markers::hand_markers(anonymous) == std::vector<index_type>{6, 7}); // RHAND and RFIN draw the circle
  const auto still = markers::trunk_markers(anonymous);
  REQUIRE(still.size() == 3);
  for (index_type m : still) CHECK(m < 5);
  // Wrist markers stand in for hands.
  auto wrists = take;
  wrists.rename_marker(5, "LWRA");
  wrists.rename_marker(6, "RWRA");
  CHECK(markers::hand_markers(wrists) == std::vector<index_type>{5, 6});
  // Model outputs stored as points are not markers; a subject prefix is not part of the name.
  wrists.rename_marker(7, "RWristAngles");
  wrists.rename_marker(0, "Fingers2a:LIHAND");
  CHECK(markers::hand_markers(wrists) == std::vector<index_type>{0});
  wrists.rename_marker(0, "C7");
  CHECK(markers::hand_markers(wrists) == std::vector<index_type>{5, 6});
  // Trunk markers with a subject prefix are the same trunk markers.
  auto prefixed = take;
  for (index_type m = 0; m < take.markers(); ++m) prefixed.rename_marker(m, "Signer:" + take.marker_name(m));
  CHECK(markers::trunk_markers(prefixed) == std::vector<index_type>{0, 1, 2, 3, 4});
}

namespace {
/// A user's boundary rule: the middle half of the movement (or, with `broken`, no rows).
struct middle_half {
  static constexpr const char* name = "middle half";
  bool broken = false;
  template <std::floating_point Real>
  splice::boundary_cut cut(const splice::boundary_context<Real>& c) const {
    const index_type quarter = (c.offset + 1 - c.onset) / 4;
    if (broken) return {c.onset, c.onset, {}};
    return {c.onset + quarter, c.offset + 1 - quarter, {"the middle half of the movement"}};
  }
};
static_assert(splice::boundary_rule<middle_half, float> && splice::boundary_rule<splice::speed_minima, double> &&
              splice::boundary_rule<splice::signing_space, double> &&
              !splice::boundary_rule<splice::boundary_options, double>);
} // namespace

TEST_CASE_TEMPLATE("find_sign_boundaries: a user's own rule decides inside the movement the library finds", Real, float,
                   double) {
  const auto take = synthetic_take<Real>();
  const auto b = splice::find_sign_boundaries(take, middle_half{});
  const index_type movement = b.movement_end - b.movement_begin, quarter = movement / 4;
  CHECK(movement > 100);
  CHECK(b.begin == b.movement_begin + quarter);
  CHECK(b.end == b.movement_end - quarter);
  CHECK(b.rule == "middle half");
  CHECK(b.notes.back() == "the middle half of the movement");
  CHECK(b.notes.front().find("movement: ") == 0); // the library's own step comes first
  CHECK_THROWS_WITH_AS(splice::find_sign_boundaries(take, middle_half{.broken = true}),
                       doctest::Contains("rule \"middle half\" cut rows"), invalid_argument);
}

TEST_CASE("find_sign_boundaries: hands that move without rising are all sign") {
  // The hands slide 300 mm sideways and back at one height (a wheelchair push, a table
  // wipe): no lift to cut at, so the sign is the whole movement.
  clip<double> c({"RHAND", "C7"}, 200, time_base{100.0, 1});
  for (index_type r = 0; r < 200; ++r) {
    const double s = std::clamp(double(r - 50) / 100.0, 0.0, 1.0);
    c.set_position(r, 0, Eigen::Vector3d(200 + 300 * std::sin(std::numbers::pi * s), 150, 800));
    c.set_position(r, 1, Eigen::Vector3d(0, 0, 1450));
  }
  const auto b = splice::find_sign_boundaries(c);
  CHECK(b.begin == b.movement_begin);
  CHECK(b.end == b.movement_end);
  CHECK(b.end - b.begin > 80);
  CHECK(b.notes.back().find("no lift to cut at") != std::string::npos);
}

TEST_CASE("find_sign_boundaries: one sweep up and down, with no stillness at the top, is all sign") {
  // The hands rise and fall in one sweep, turning at the top without holding there: the only
  // speed minimum inside is that instant, too short for a sign, so the sign is the whole time
  // in signing space.
  clip<double> c({"RHAND", "C7"}, 200, time_base{100.0, 1});
  for (index_type r = 0; r < 200; ++r) {
    const double s = std::clamp(double(r - 50) / 100.0, 0.0, 1.0), up = std::sin(std::numbers::pi * s);
    c.set_position(r, 0, Eigen::Vector3d(200, 150, 800 + 400 * up * up));
    c.set_position(r, 1, Eigen::Vector3d(0, 0, 1450));
  }
  const auto b = splice::find_sign_boundaries(c);
  for (const auto& n : b.notes) MESSAGE(n);
  CHECK(b.end - b.begin >= 10);
  CHECK(b.notes.back().find("whole time in signing space") != std::string::npos);
  // Lifted ≥ 0.3 of 400 mm: sin² ≥ 0.3, s ∈ [0.185, 0.815], rows 68 … 131.
  CHECK(std::abs(b.begin - 69) <= 2);
  CHECK(std::abs(b.end - 132) <= 2);
}

TEST_CASE("duration models: no wrap-around on a long travel, no duration for a travel that is not a distance") {
  const splice::duration::distance_rate thesis;
  constexpr index_type most = std::numeric_limits<index_type>::max();
  // 10^20 mm is ~1.5·10^19 frames: past what index_type holds, so it saturates (it wrapped to 1).
  CHECK(thesis.frames({1e20, 100}) == most);
  CHECK(thesis.frames({1e300, 100}) == most);
  CHECK(thesis.frames({1e6, 100}) == 150000);
  const splice::duration::fitts steep{0.1, 1e18, 1, 1};
  CHECK(steep.frames({1000, 100}) == most);
  for (double travel : {std::nan(""), std::numeric_limits<double>::infinity(), -5.0}) {
    CHECK_THROWS_WITH_AS(thesis.frames({travel, 100}), doctest::Contains("expected a finite distance >= 0"),
                         invalid_argument);
    CHECK_THROWS_WITH_AS(steep.frames({travel, 100}), doctest::Contains("duration::fitts"), invalid_argument);
  }
}

namespace {

/// A policy that counts its calls and makes straight lines: for checks made before any frame.
struct counted_policy {
  static constexpr const char* name = "counted";
  int* calls = nullptr;
  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    ++*calls;
    return splice::interpolated<interp::linear<double>>{}.transition(a, b, frames);
  }
};

} // namespace

TEST_CASE("concatenate: a transition longer than max_transition_seconds is refused before any frame is made") {
  const auto take = synthetic_take<double>(20, 40);
  auto far = take;
  far.data().array() += 1e6; // a kilometre away: 150 000 frames by the thesis's rule
  const std::vector<sign<double>> signs{splice::whole_take(take), splice::whole_take(take), splice::whole_take(far)};
  splice::concatenate_options o;
  o.align = false;
  int calls = 0;
  CHECK_THROWS_WITH_AS(splice::concatenate(signs, counted_policy{&calls}, splice::duration::distance_rate{}, o),
                       doctest::Contains("junction 2: the hands travel 1732050.8 mm and the duration model asks for "
                                         "259808 frames (2598.08 s at 100.000 Hz); the longest transition is 3.00 s "
                                         "(300 frames, max_transition_seconds)"),
                       invalid_argument);
  CHECK(calls == 0); // junction 1 was fine, and still nothing was made
  // --frames 100000000 of the CLI: refused, not an allocation of 10^8 frames.
  CHECK_THROWS_WITH_AS(splice::concatenate(signs, counted_policy{&calls}, splice::duration::fixed{100000000}, o),
                       doctest::Contains("asks for 100000000 frames"), invalid_argument);
  // A travel past what index_type counts: refused too, never wrapped to a short transition.
  auto farther = take;
  farther.data().array() += 1e20;
  const std::vector<sign<double>> wrapped{splice::whole_take(take), splice::whole_take(farther)};
  CHECK_THROWS_WITH_AS(splice::concatenate(wrapped, counted_policy{&calls}, splice::duration::distance_rate{}, o),
                       doctest::Contains("asks for 9223372036854775807 frames"), invalid_argument);
  CHECK(calls == 0);
  // A travel that overflows to infinity (coordinates near the largest double) is refused.
  auto low = take, high = take;
  low.data()(low.frames() - 1, 3 * 6) = -1.7e308;
  high.data()(0, 3 * 6) = 1.7e308;
  const std::vector<sign<double>> endless{splice::whole_take(low), splice::whole_take(high)};
  CHECK_THROWS_WITH_AS(splice::concatenate(endless, counted_policy{&calls}, splice::duration::distance_rate{}, o),
                       doctest::Contains("junction 1: RHAND travels inf mm; expected a finite distance"), invalid_argument);
  // Exactly the longest is fine; a longer maximum lets it through.
  CHECK(splice::concatenate(signs, counted_policy{&calls}, splice::duration::fixed{300}, o).clip.frames() ==
        3 * take.frames() + 600);
  o.max_transition_seconds = 0.5;
  CHECK_THROWS_WITH_AS(splice::concatenate(signs, counted_policy{&calls}, splice::duration::fixed{51}, o),
                       doctest::Contains("the longest transition is 0.50 s (50 frames"), invalid_argument);
  o.max_transition_seconds = std::nan("");
  CHECK_THROWS_WITH_AS(splice::concatenate(signs, counted_policy{&calls}, splice::duration::fixed{5}, o),
                       doctest::Contains("max_transition_seconds = nan"), invalid_argument);
}

TEST_CASE_TEMPLATE("concatenate: no policy leaves a hole where a marker is valid at both ends", Real, float, double) {
  // Two signs of 2 frames: marker A valid throughout, B only at the junction's two ends, C
  // missing at a's end. Too little context for motion matching, minimum jerk, the quintic
  // spline and the validation of `automatic`.
  auto make = [](double x0) {
    clip<Real> c({"A", "B", "C"}, 2, time_base{100.0, 1});
    for (index_type r = 0; r < 2; ++r)
      for (index_type m = 0; m < 3; ++m)
        c.set_position(r, m, Eigen::Vector3d(x0 + 10 * double(r), 100 * double(m), 1000).cast<Real>());
    return c;
  };
  auto a = make(0), b = make(300);
  a.set_position(0, 1, Eigen::Vector3d::Constant(std::nan("")).cast<Real>());
  b.set_position(1, 1, Eigen::Vector3d::Constant(std::nan("")).cast<Real>());
  a.set_position(1, 2, Eigen::Vector3d::Constant(std::nan("")).cast<Real>());
  const std::vector<sign<Real>> signs{splice::whole_take(a), splice::whole_take(b)};
  splice::concatenate_options o;
  o.align = false;
  constexpr index_type n = 20;
  int fell_back = 0;
  // The policy's own transition directly; concatenate through any_transition (bit-identical
  // to the policy itself, see the any_transition case), so that concatenate is compiled once.
  auto check_policy = [&](const auto& policy) {
    CAPTURE(std::string(policy.name));
    const auto own = policy.transition(signs[0], signs[1], n);
    const bool hole = !own.leftCols(6).array().isFinite().all();
    const splice::any_transition<Real> erased = policy;
    const splice::any_duration fixed_n = splice::duration::fixed{n};
    const auto s = splice::concatenate(signs, erased, fixed_n, o);
    const auto made = s.clip.data().middleRows(2, n);
    CHECK(made.leftCols(6).array().isFinite().all());
    std::string notes;
    for (const auto& note : s.notes) notes += note + '\n';
    CAPTURE(notes);
    CHECK((notes.find("made by minimum jerk instead") != std::string::npos) == hole);
    // C, missing at a's end, is made only where the policy makes it from context, and the
    // note says when it is left as a gap.
    const bool gap = !made.middleCols(6, 3).array().isFinite().all();
    CHECK(gap == !own.middleCols(6, 3).array().isFinite().all());
    CHECK((notes.find("junction 1: C left as gaps (1 marker missing at the end of sign 1 or the start of sign 2)") !=
           std::string::npos) == gap);
    if (hole) {
      ++fell_back;
      // B has one valid frame at each end: the straight path, rest to rest.
      CHECK(notes.find("on the straight path rest to rest") != std::string::npos);
      const Eigen::Vector3d p0(10, 100, 1000), p1(300, 100, 1000);
      for (index_type i = 0; i < n; ++i)
        CHECK(double((made.row(i).segment(3, 3).transpose().template cast<double>() -
                      (p0 + (p1 - p0) * splice::detail::fade_weight(i, n)))
                         .norm()) < tolerance<Real>() * 1000);
      auto strict = o;
      strict.when_unmade = splice::concatenate_options::unmade_rule::fail;
      const std::string refusal = "junction 1: " + std::string(policy.name) + " made no transition for";
      CHECK_THROWS_WITH_AS(splice::concatenate(signs, erased, fixed_n, strict),
                           doctest::Contains(refusal.c_str()), invalid_argument);
    }
  };
  check_policy(splice::interpolated<interp::linear<double>>{});
  check_policy(splice::interpolated<interp::pchip<double>>{});
  check_policy(splice::interpolated<interp::cubic_spline<double>>{});
  check_policy(splice::interpolated<interp::akima<double>>{});
  check_policy(splice::interpolated<interp::makima<double>>{});
  check_policy(splice::interpolated<interp::catmull_rom<double>>{});
  check_policy(splice::interpolated<interp::quintic_spline<double>>{});
  check_policy(splice::arched<>{});
  check_policy(splice::minimum_jerk{});
  check_policy(splice::minimum_jerk{.via_arch_ratio = 0.1});
  check_policy(splice::cross_fade{});
  check_policy(splice::motion_matched{});
  check_policy(splice::automatic{});
  check_policy(splice::rigid_projected<splice::motion_matched>{});
  CHECK(fell_back >= 3); // motion matching, minimum jerk, the quintic spline at least
}

TEST_CASE("hand guesses: among markers with data, said how, refused when they are not hands") {
  const auto take = synthetic_take<double>();
  const auto named = markers::guess_hands(take);
  CHECK(named.rule == markers::hands_rule::by_name);
  CHECK(named.describe(take) == "LHAND, RHAND (by name)");
  CHECK(markers::guess_hands(take, {"RFIN"}).describe(take) == "RFIN (given)");
  // Hand markers without data are not chosen: the wrists are.
  auto lost = take;
  lost.rename_marker(3, "LWRA");
  lost.rename_marker(4, "RWRA");
  for (index_type r = 0; r < lost.frames(); ++r)
    for (index_type m : {5, 6}) lost.set_position(r, m, Eigen::Vector3d::Constant(std::nan("")));
  CHECK(markers::hand_markers(lost) == std::vector<index_type>{3, 4});
  // By movement: said so; refused when the movers are named like head or leg markers.
  auto anonymous = take;
  for (index_type m = 0; m < take.markers(); ++m) anonymous.rename_marker(m, "M" + std::to_string(m));
  const auto moved = markers::guess_hands(anonymous);
  CHECK(moved.refused.empty());
  CHECK(moved.describe(anonymous) == "M6, M7 (by movement: the 2 markers with the longest path)");
  auto walking = anonymous;
  walking.rename_marker(6, "RFHD");
  walking.rename_marker(7, "LTH2");
  const auto head = markers::guess_hands(walking);
  CHECK(head.refused.find("RFHD is named like a head marker; LTH2 is named like a leg marker") != std::string::npos);
  CHECK_THROWS_WITH_AS(markers::hand_markers(walking), doctest::Contains("name the hand markers"), invalid_argument);
  CHECK_THROWS_WITH_AS(splice::find_sign_boundaries(walking), doctest::Contains("RFHD is named like a head marker"),
                       invalid_argument);
  auto named_hands = [](std::vector<std::string> hands) {
    splice::boundary_options o;
    o.hands = std::move(hands);
    return o;
  };
  CHECK(splice::find_sign_boundaries(walking, named_hands({"RFHD"})).hands == std::vector<std::string>{"RFHD"});
  // … and when a mover is the highest marker of the body (the head, whatever its name).
  auto high = anonymous;
  for (index_type r = 0; r < high.frames(); ++r) high.data()(r, 3 * 7 + 2) += 1000;
  CHECK(markers::guess_hands(high).refused.find("M7 is among the highest markers of the body") != std::string::npos);
  // A take of gaps only has no hands; nor does one whose named hands have no valid frame.
  auto empty = take;
  empty.data().setConstant(std::nan(""));
  CHECK_THROWS_WITH_AS(splice::find_sign_boundaries(empty), doctest::Contains("has two valid frames"),
                       invalid_argument);
  CHECK_THROWS_WITH_AS(splice::find_sign_boundaries(empty, named_hands({"RHAND"})),
                       doctest::Contains("the hands (RHAND (given)) have no two consecutive valid frames"),
                       invalid_argument);
  CHECK_THROWS_WITH_AS(splice::find_sign_boundaries(lost, named_hands({"LHAND", "RHAND"})),
                       doctest::Contains("no two consecutive valid frames"), invalid_argument);
}

TEST_CASE_TEMPLATE("any_transition and any_duration give the wrapped policy's sentence, bit for bit, and its name", Real,
                   float, double) {
  const auto take_a = synthetic_take<Real>(20, 40), take_b = synthetic_take<Real>(30, 50, {50, 20, 0});
  const auto ba = splice::find_sign_boundaries(take_a), bb = splice::find_sign_boundaries(take_b);
  const std::vector<sign<Real>> signs{splice::trim(take_a, ba, 10), splice::trim(take_b, bb, 10)};
  const auto same = [&](const auto& policy, const auto& duration) {
    const auto direct = splice::concatenate(signs, policy, duration);
    const splice::any_transition<Real> erased_policy = policy;
    const splice::any_duration erased_duration = duration;
    CHECK(erased_policy.name == splice::policy_name(policy));
    const auto erased = splice::concatenate(signs, erased_policy, erased_duration);
    REQUIRE(erased.clip.frames() == direct.clip.frames());
    CHECK(testing::same_bits(erased.clip, direct.clip));
    CHECK(erased.notes == direct.notes);
    CHECK(erased.sources == direct.sources);
  };
  same(splice::interpolated<interp::makima<double>>{}, splice::duration::fixed{17});
  same(splice::minimum_jerk{}, splice::duration::distance_rate{});
  same(splice::rigid_projected<splice::arched<>>{}, splice::duration::distance_rate{});
  same(splice::cross_fade{}, splice::duration::fixed{9});
  // A copy is independent of the policy it was made from (a spline's context changes it).
  splice::interpolated<interp::cubic_spline<double>> spline{.context_frames = 3};
  const splice::any_transition<Real> copy = spline;
  spline.context_frames = 0;
  const auto a = splice::concatenate(signs, copy, splice::duration::fixed{12});
  const auto b = splice::concatenate(signs, splice::interpolated<interp::cubic_spline<double>>{.context_frames = 3},
                                     splice::duration::fixed{12});
  const auto changed = splice::concatenate(signs, spline, splice::duration::fixed{12});
  CHECK(testing::same_bits(a.clip, b.clip));
  CHECK_FALSE(testing::same_bits(a.clip, changed.clip)); // so the check above can tell them apart
  CHECK(copy.name == splice::policy_name(spline));
}

TEST_CASE("splice options take designated initializers for any subset of their fields") {
  // Every member has a default, so `-Wextra -Werror` (missing-field-initializers) accepts
  // naming only some of them; this file is compiled with those flags.
  const splice::concatenate_options co{.align = false};
  const splice::align_options ao{.rotate_about_vertical = true};
  const splice::boundary_options bo{.min_lift_mm = 20};
  const splice::signing_space rule{.space_fraction = 0.5};
  CHECK_FALSE(co.align);
  CHECK(co.hands.empty());
  CHECK(ao.trunk.empty());
  CHECK(bo.hands.empty());
  CHECK_FALSE(bo.manual.has_value());
  CHECK_FALSE(rule.space.has_value());
}

namespace {

/// A policy that makes marker A on its line and leaves marker B NaN in every frame but the
/// first; it counts its calls.
struct only_marker_a {
  static constexpr const char* name = "only A";
  int* calls = nullptr;
  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    if (calls) ++*calls;
    auto out = splice::interpolated<interp::linear<double>>{}.transition(a, b, frames);
    out.block(1, 3, frames - 1, 3).setConstant(std::numeric_limits<Real>::quiet_NaN());
    out(0, 3) = Real(12345); // a value the fallback would not make: it must stay
    return out;
  }
};

} // namespace

TEST_CASE_TEMPLATE("with_fallback: the primary's positions kept, the ones it leaves NaN made by the fallback", Real, float, double) {
  const auto a = straight_sign<Real>(40, 0), b = straight_sign<Real>(40, 52);
  const auto truth = straight_sign<Real>(12, 40);
  int primary_calls = 0, fallback_calls = 0;
  const splice::with_fallback<only_marker_a, only_marker_a> both{.primary = {&primary_calls}, .fallback = {&fallback_calls}};
  static_assert(splice::transition_policy<std::remove_const_t<decltype(both)>, Real>);
  CHECK(std::string(both.name) == "only A");
  // A fallback that leaves the same positions NaN: they stay NaN, the primary's values stay.
  const auto same = both.transition(a, b, 12);
  CHECK(primary_calls == 1);
  CHECK(fallback_calls == 1);
  CHECK(same(0, 3) == Real(12345));
  CHECK(same.block(1, 3, 11, 3).array().isNaN().all());
  CHECK(double((same.leftCols(3) - truth.take.data().leftCols(3)).cwiseAbs().maxCoeff()) < tolerance<Real>() * 10);
  // A fallback that makes them: B's rows 1 … 11 are the fallback's, row 0 the primary's.
  int calls = 0;
  const splice::with_fallback<only_marker_a, splice::interpolated<interp::linear<double>>> filled{.primary = {&calls}};
  const auto made = filled.transition(a, b, 12);
  CHECK(made(0, 3) == Real(12345));
  CHECK(double((made.block(1, 3, 11, 3) - truth.take.data().block(1, 3, 11, 3)).cwiseAbs().maxCoeff()) < tolerance<Real>() * 10);
  CHECK(!made.hasNaN());
  // A primary that makes everything: the fallback is not run.
  int linear_calls = 0;
  const splice::with_fallback<splice::interpolated<interp::linear<double>>, only_marker_a> complete{.fallback = {&linear_calls}};
  CHECK(!complete.transition(a, b, 12).hasNaN());
  CHECK(linear_calls == 0);
}

namespace {

/// Markers RHAND, LHAND, LELB (300 mm below LHAND, moving with it) and HEAD (still). RHAND
/// signs in both signs (never near its lowest at a junction); LHAND is lifted to 1000 mm in the sign that has it up
/// and rests at 0 in the other, so it leaves or joins the sentence at the junction.
template <class Real>
sign<Real> one_hand_sign(bool lifted, index_type frames, index_type rest_rows) {
  clip<Real> c({"RHAND", "LHAND", "LELB", "HEAD"}, frames, time_base{100.0, 1});
  for (index_type r = 0; r < frames; ++r) {
    const double t = double(r) / 10;
    const double dip = (double(r) - 25) / 8; // RHAND at its lowest at row 25, 200 mm higher at every junction row
    c.set_position(r, 0, Eigen::Vector3d(300 + 2 * double(r), 50 * std::sin(t), 900 + 200 * (1 - std::exp(-dip * dip))).cast<Real>());
    // Lifted: rest for rest_rows, then up at 1000 (a smooth rise over 20 rows).
    const double s = std::clamp(double(r - rest_rows) / 20, 0.0, 1.0);
    const double lift = lifted ? 1000 * s * s * (3 - 2 * s) : 0;
    const Eigen::Vector3d l(-300, 0, lift);
    c.set_position(r, 1, l.cast<Real>());
    c.set_position(r, 2, (l - Eigen::Vector3d(0, 0, 300)).cast<Real>());
    c.set_position(r, 3, Eigen::Vector3d(0, 0, 1500).cast<Real>());
  }
  // The lifted sign starts with the hand up; its take keeps the rest before (as trim does).
  return sign<Real>{std::move(c), lifted ? rest_rows + 30 : 0, frames};
}

} // namespace

TEST_CASE_TEMPLATE("concatenate: a leaving or joining hand on its own timing", Real, float, double) {
  const auto up = one_hand_sign<Real>(true, 120, 10), down = one_hand_sign<Real>(false, 80, 10);
  splice::concatenate_options off;
  off.align = false;
  off.hands = {"RHAND", "LHAND"};
  auto on = off;
  on.resting_hands_own_timing = true;
  const splice::minimum_jerk policy{};
  const splice::duration::distance_rate rate{};
  for (const bool leaving : {true, false}) {
    CAPTURE(leaving);
    const std::vector<sign<Real>> signs = leaving ? std::vector<sign<Real>>{up, down} : std::vector<sign<Real>>{down, up};
    const auto before = splice::concatenate(signs, policy, rate, off);
    const auto after = splice::concatenate(signs, policy, rate, on);
    REQUIRE(before.clip.frames() == after.clip.frames());
    const auto& tp = after.parts[1];
    const index_type n = tp.end - tp.begin;
    // RHAND's travel (its circle's chord) sets the junction; LHAND's metre asks for more.
    const index_type own = std::min<index_type>(rate.frames(splice::junction{1000, 100}), n + 40);
    CHECK(n < own);
    bool noted = false;
    for (const auto& note : after.notes)
      noted = noted || note.find("LHAND, LELB on their own timing: " + std::to_string(own) + " frames, " + std::to_string(own - n) +
                                 (leaving ? " into sign 2" : " from the end of sign 1")) != std::string::npos;
    CHECK(noted);
    const auto& d0 = before.clip.data();
    const auto& d1 = after.clip.data();
    // RHAND and HEAD are untouched; LHAND and LELB move together over `own` frames.
    CHECK((d0.leftCols(3) - d1.leftCols(3)).cwiseAbs().maxCoeff() == Real(0));
    CHECK((d0.rightCols(3) - d1.rightCols(3)).cwiseAbs().maxCoeff() == Real(0));
    const index_type first = leaving ? tp.begin : tp.end - own, last = first + own;
    for (index_type r = 0; r < d1.rows(); ++r) {
      CAPTURE(r);
      const bool moved = r >= first && r < last;
      if (!moved) CHECK((d1.block(r, 3, 1, 6) - d0.block(r, 3, 1, 6)).cwiseAbs().maxCoeff() == Real(0));
      CHECK(double((d1.block(r, 3, 1, 3) - d1.block(r, 6, 1, 3)).norm()) == doctest::Approx(300).epsilon(1e-5));
    }
    // Slower: the peak speed of LHAND over the longer movement is lower, and it is continuous.
    auto peak = [](const auto& d) {
      double v = 0;
      for (index_type r = 1; r < d.rows(); ++r) v = std::max(v, double((d.block(r, 3, 1, 3) - d.block(r - 1, 3, 1, 3)).norm()));
      return v;
    };
    CHECK(peak(d1) < 0.6 * peak(d0));
    // Off by default: the layout is the signs' own rows.
    const auto by_default = splice::concatenate(signs, policy, rate, [&] {
      auto o = off;
      o.resting_hands_own_timing = splice::concatenate_options{}.resting_hands_own_timing;
      return o;
    }());
    CHECK((by_default.clip.data() - d0).cwiseAbs().maxCoeff() == Real(0));
  }
}
