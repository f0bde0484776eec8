// SPDX-License-Identifier: MIT
// Transitions in rotation space (splice/rotation_space.hpp): the guarantees (the concept, ends
// met exactly by the pose curve, zero drift of every bone and of every marker pair on one
// segment, finite output, a constant angular velocity reproduced, NaN where too little context)
// and the measurement against the natural transitions of the synthetic signer, printed beside
// the marker-space policies (docs/reference/splice_rotation.md). The policy solves in double
// (its body is double); a float sign is only checked to satisfy the concept.
#include <doctest/doctest.h>

#include <gapless/interp/cubic_spline.hpp>
#include <gapless/interp/linear.hpp>
#include <gapless/interp/quintic_spline.hpp>
#include <gapless/rotation/bspline_interpolant.hpp>
#include <gapless/rotation/c2_spline_interpolant.hpp>
#include <gapless/rotation/euler_lerp_interpolant.hpp>
#include <gapless/rotation/minimum_jerk_interpolant.hpp>
#include <gapless/rotation/slerp_interpolant.hpp>
#include <gapless/rotation/squad_interpolant.hpp>
#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/ik.hpp>
#include <gapless/skeleton/template.hpp>
#include <gapless/splice/rotation_space.hpp>
#include <gapless/splice/transition.hpp>

#include "synth/signer.hpp"
#include "synth/takes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

using namespace gapless;
namespace sk = gapless::skeleton;
namespace rot = gapless::rotation;
using splice::sign;
using matrix = clip<double>::matrix;

using slerp_space = splice::in_rotation_space<rot::slerp_interpolant<double>>;
using squad_space = splice::in_rotation_space<rot::squad_interpolant<double>>;
using c2_space = splice::in_rotation_space<rot::c2_spline_interpolant<double>>;
using bspline_space = splice::in_rotation_space<rot::bspline_interpolant<double>>;
using euler_space = splice::in_rotation_space<rot::euler_lerp_interpolant<double>>;
using jerk_space = splice::in_rotation_space<rot::minimum_jerk_interpolant<double>>;

static_assert(splice::transition_policy<slerp_space, double>);
static_assert(splice::transition_policy<slerp_space, float>);
static_assert(splice::transition_policy<c2_space, double>);
static_assert(splice::transition_policy<jerk_space, double>);
static_assert(splice::transition_policy<splice::in_rotation_space<rot::squad_interpolant<double>, interp::linear<double>>, double>);

namespace {

// ---------------------------------------------------------------------------------------------
// A two-segment body (a free root with three markers, a ball-jointed arm with three) whose arm
// turns at a constant angular velocity while the root drifts on a line: the ground truth of a
// transition that a rotation-space policy through its knots must reproduce.

sk::body<double> two_segment_body() {
  sk::body<double> b;
  b.name = "two segments";
  sk::joint<double> root, arm;
  root.name = "Root";
  root.kind = sk::joint_kind::free;
  arm.name = "Arm";
  arm.parent = 0;
  arm.offset = {100, 0, 50};
  b.joints = {root, arm};
  b.markers = {{"R1", 0, {0, 0, 0}, 1}, {"R2", 0, {60, 0, 0}, 1},  {"R3", 0, {0, 70, 0}, 1},
               {"A1", 1, {0, 0, -200}, 1}, {"A2", 1, {40, 0, -120}, 1}, {"A3", 1, {0, 50, -60}, 1}};
  return b;
}

const Eigen::Vector3d arm_rate{0.02, -0.015, 0.03}; // rad per frame

sk::pose<double> constant_rate_pose(const sk::body<double>& b, double t) {
  auto p = sk::reference_pose(b, Eigen::Vector3d(10 + 0.5 * t, -20 + 0.25 * t, 1000 - 0.1 * t),
                              Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())));
  p.rotations[1] = rot::exp(Eigen::Vector3d(t * arm_rate)) * rot::exp(Eigen::Vector3d(0.1, 0.2, -0.1));
  return p;
}

/// Rows 0 … n−1 of the two-segment truth at t = row − a_rows (so the junction's a side ends at
/// t = −1), plus an "EXTRA" marker the body does not carry.
clip<double> constant_rate_take(const sk::body<double>& b, index_type n, index_type a_rows) {
  std::vector<std::string> names;
  for (const auto& m : b.markers) names.push_back(m.name);
  names.push_back("EXTRA");
  clip<double> c(names, n, time_base{100.0, 1});
  for (index_type r = 0; r < n; ++r) {
    const auto x = sk::marker_positions(b, constant_rate_pose(b, double(r - a_rows)));
    for (index_type m = 0; m < b.marker_count(); ++m) c.set_position(r, m, x.col(m));
    c.set_position(r, b.marker_count(), Eigen::Vector3d(1, 2, 3));
  }
  return c;
}

double angle_between(const Eigen::Quaterniond& p, const Eigen::Quaterniond& q) {
  return 2 * std::asin(std::min(1.0, (p.conjugate() * q).vec().norm()));
}

// ---------------------------------------------------------------------------------------------
// The synthetic signer's natural pairs.

const sk::body<double>& signer_body() {
  static const sk::body<double> b =
      sk::calibrate(sk::templates::thesis_upper_body(), synth::perform({"mother", "pretty"}, 3).truth).skeleton;
  return b;
}

/// One junction with its truth: a pair signed naturally, each sign shortened by `widen` rows at
/// the junction, so the transition to make is the natural one plus 2·widen rows of the signs.
struct junction_case {
  std::string name;
  const synth::take* take = nullptr;
  sign<double> a, b;
  index_type frames = 0;
  Eigen::Matrix3d body_frame; ///< the body's root rotation at rest: segment frames vs the signer's
};

const std::vector<synth::take>& pair_takes() {
  static const std::vector<synth::take> takes = [] {
    std::vector<synth::take> out;
    std::uint64_t seed = 11;
    for (const auto& [noun, adjective] : std::vector<std::pair<std::string, std::string>>{
             {"mother", "pretty"}, {"cat", "black"}, {"table", "wooden"}})
      out.push_back(synth::perform({noun, adjective}, seed++));
    return out;
  }();
  return takes;
}

std::vector<junction_case> junction_cases(std::initializer_list<index_type> widths) {
  std::vector<junction_case> out;
  for (const auto& t : pair_takes()) {
    REQUIRE(t.parts.size() == 3);
    REQUIRE(t.parts[1].what == "transition");
    const auto rest = sk::solve_motion(signer_body(), t.truth.sub_clip(0, 1));
    for (const index_type w : widths) {
      junction_case c;
      c.name = t.name;
      c.take = &t;
      c.a = {t.truth, t.parts[0].begin, t.parts[0].end - w};
      c.b = {t.truth, t.parts[2].begin + w, t.parts[2].end};
      c.frames = c.b.begin - c.a.end;
      c.body_frame = rest.poses[0].rotations[0].toRotationMatrix();
      out.push_back(std::move(c));
    }
  }
  return out;
}

struct score {
  double rms_mm = 0, max_mm = 0;  ///< markers against the natural transition
  double drift_mm = 0;            ///< largest change of a distance between two markers on one segment
  double arm_deg = 0, finger_deg = 0; ///< joint rotations against the signer's (RMS)
  bool finite = true;             ///< every body marker made
};

/// Pairs of columns of markers on one segment of `b`.
std::vector<std::pair<index_type, index_type>> segment_pairs(const sk::body<double>& b, const clip<double>& take) {
  const auto columns = sk::marker_columns(b, take);
  std::vector<std::pair<index_type, index_type>> out;
  for (std::size_t i = 0; i < b.markers.size(); ++i)
    for (std::size_t j = i + 1; j < b.markers.size(); ++j)
      if (b.markers[i].segment == b.markers[j].segment && columns[i] >= 0 && columns[j] >= 0) out.emplace_back(columns[i], columns[j]);
  return out;
}

bool finger(const std::string& segment) {
  for (const char* f : {"Thumb", "Index", "Middle", "Ring", "Pinky"})
    if (segment.find(f) != std::string::npos) return true;
  return false;
}

score measure(const junction_case& c, const matrix& out, const std::vector<sk::pose<double>>* poses, bool angles = true) {
  const auto& b = signer_body();
  const auto& truth = c.take->truth;
  score s;
  const auto columns = sk::marker_columns(b, truth);
  double sum = 0;
  index_type n = 0;
  for (index_type i = 0; i < c.frames; ++i)
    for (const index_type col : columns) {
      const Eigen::Vector3d made = out.block<1, 3>(i, 3 * col).transpose();
      if (!made.allFinite()) {
        s.finite = false;
        continue;
      }
      const double e = (made - truth.position(c.a.end + i, col)).norm();
      sum += e * e;
      ++n;
      s.max_mm = std::max(s.max_mm, e);
    }
  s.rms_mm = std::sqrt(sum / double(std::max<index_type>(n, 1)));
  for (const auto& [p, q] : segment_pairs(b, truth)) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (index_type i = 0; i < c.frames; ++i) {
      const double d = (out.block<1, 3>(i, 3 * p) - out.block<1, 3>(i, 3 * q)).norm();
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    s.drift_mm = std::max(s.drift_mm, hi - lo);
  }
  if (!angles) return s;
  // Joint rotations: the policy's own poses, or inverse kinematics of its markers.
  std::vector<sk::pose<double>> solved;
  if (!poses) {
    // Solved from the take's first row (rest) through a's sign into the made rows, as the
    // rotation-space policy solves a's side: a cold start mid-sign can land on a mirror pose
    // of a forearm without markers or a two-marker thumb, which the markers cannot tell apart.
    clip<double> made(truth.marker_names(), c.a.end + c.frames, truth.time());
    made.data().topRows(c.a.end) = truth.data().topRows(c.a.end);
    made.data().bottomRows(c.frames) = out;
    solved = sk::solve_motion(b, made).poses;
    solved.erase(solved.begin(), solved.begin() + c.a.end);
    poses = &solved;
  }
  const Eigen::Matrix3d& k = c.body_frame;
  double arm = 0, fingers = 0;
  index_type arm_n = 0, finger_n = 0;
  for (index_type i = 0; i < c.frames; ++i) {
    std::map<std::string, Eigen::Matrix3d> world;
    for (const auto& [segment, r] : synth::segment_orientations(synth::pose_at(c.take->keys, truth.seconds(c.a.end + i))))
      world[segment] = r;
    const auto& p = (*poses)[static_cast<std::size_t>(i)];
    for (std::size_t j = 1; j < b.joints.size(); ++j) {
      const auto& jt = b.joints[j];
      const Eigen::Matrix3d expected =
          k.transpose() * world[b.joints[static_cast<std::size_t>(jt.parent)].name].transpose() * world[jt.name] * k;
      const double e = Eigen::AngleAxisd(p.rotations[j].toRotationMatrix().transpose() * expected).angle();
      (finger(jt.name) ? fingers : arm) += e * e;
      ++(finger(jt.name) ? finger_n : arm_n);
    }
  }
  const double degrees = 180 / std::numbers::pi;
  s.arm_deg = std::sqrt(arm / double(std::max<index_type>(arm_n, 1))) * degrees;
  s.finger_deg = std::sqrt(fingers / double(std::max<index_type>(finger_n, 1))) * degrees;
  return s;
}

template <class Policy>
score run_rotation(const Policy& policy, const junction_case& c) {
  const matrix out = policy.transition(c.a, c.b, c.frames);
  std::vector<double> times(static_cast<std::size_t>(c.frames));
  for (index_type i = 0; i < c.frames; ++i) times[static_cast<std::size_t>(i)] = double(i);
  const auto j = policy.junction(c.a, c.b, c.frames, std::span<const double>(times));
  REQUIRE(j.made);
  return measure(c, out, &j.poses);
}

template <class Policy>
score run_marker(const Policy& policy, const junction_case& c) {
  return measure(c, policy.transition(c.a, c.b, c.frames), nullptr);
}

/// The largest change of a bone's length along `poses` from the body's: forward kinematics of
/// the joint centres.
double bone_drift(const sk::body<double>& b, const std::vector<sk::pose<double>>& poses) {
  double worst = 0;
  for (const auto& p : poses) {
    const auto x = sk::joint_positions(b, p);
    for (index_type j = 1; j < b.joint_count(); ++j)
      worst = std::max(worst, std::abs((x.col(j) - x.col(b.joints[static_cast<std::size_t>(j)].parent)).norm() - sk::bone_length(b, j)));
  }
  return worst;
}

} // namespace

TEST_CASE("in_rotation_space: names, frames = 0, markers the body lacks, too little context") {
  CHECK(std::string(slerp_space::name) == "slerp in rotation space");
  CHECK(std::string(c2_space::name) == "C2 rotation spline in rotation space");
  CHECK(splice::policy_name(squad_space{}) == "squad in rotation space");
  CHECK(splice::default_rotation_context<rot::slerp_interpolant<double>> == 2);
  CHECK(splice::default_rotation_context<rot::c2_spline_interpolant<double>> == 0);
  CHECK(std::string(jerk_space::name) == "minimum jerk in rotation space");
  CHECK(splice::default_rotation_context<rot::minimum_jerk_interpolant<double>> ==
        rot::minimum_jerk_interpolant<double>::options{}.derivative_knots);

  const auto body = two_segment_body();
  const auto take = constant_rate_take(body, 60, 20);
  const sign<double> a{take, 0, 20}, b{take, 40, 60};
  slerp_space policy{.body = body};

  CHECK(policy.transition(a, b, 0).rows() == 0);
  CHECK(policy.transition(a, b, 0).cols() == take.data().cols());

  const matrix out = policy.transition(a, b, 20);
  REQUIRE(out.rows() == 20);
  CHECK(out.leftCols(3 * body.marker_count()).allFinite());
  CHECK(out.rightCols(3).array().isNaN().all()); // EXTRA: not in the body

  // A sign without rows, or with no marker seen on one side: nothing to interpolate.
  CHECK(policy.transition(sign<double>{take, 20, 20}, b, 20).array().isNaN().all());
  auto blind = take;
  for (index_type r = 0; r < 20; ++r)
    for (index_type m = 0; m < take.markers(); ++m) blind.set_gap(r, m);
  CHECK(policy.transition(sign<double>{blind, 0, 20}, b, 20).array().isNaN().all());
  // Two rows per side: 4 knots, fewer than a quintic-spline root needs (6) …
  splice::in_rotation_space<rot::slerp_interpolant<double>, interp::quintic_spline<double>> quintic_root{.body = body};
  CHECK(quintic_root.transition(a, b, 20).array().isNaN().all());
  quintic_root.context_frames = 3;
  CHECK(quintic_root.transition(a, b, 20).leftCols(3 * body.marker_count()).allFinite());
  // … one row per side is enough for slerp and a linear root (the cubic spline's line).
  splice::in_rotation_space<rot::slerp_interpolant<double>, interp::linear<double>> linear_root{.body = body, .context_frames = 1};
  CHECK(linear_root.transition(a, b, 20).leftCols(3 * body.marker_count()).allFinite());
  for (const auto start : {splice::ik_start::context_rows, splice::ik_start::take_ends}) {
    auto p = policy;
    p.start = start;
    CHECK(p.transition(a, b, 20).leftCols(3 * body.marker_count()).allFinite());
  }

  // A float sign is solved in double and rounded once.
  const auto take_f = clip<float>(take.marker_names(), take.data().cast<float>(), take.time());
  const auto out_f = policy.transition(sign<float>{take_f, 0, 20}, sign<float>{take_f, 40, 60}, 20);
  CHECK((out_f.leftCols(18).cast<double>() - out.leftCols(18)).cwiseAbs().maxCoeff() < 0.05);
}

TEST_CASE("in_rotation_space: a constant angular velocity and a straight root path are reproduced; the ends are met") {
  const auto body = two_segment_body();
  const index_type frames = 25;
  const auto take = constant_rate_take(body, 20 + frames + 20, 20);
  const sign<double> a{take, 0, 20}, b{take, 20 + frames, 20 + frames + 20};
  sk::ik_options exact;
  exact.tolerance_mm = 1e-9;
  exact.robust = sk::loss::squared;

  auto check = [&](const auto& policy, double tolerance_mm) {
    const std::string name = policy.name;
    CAPTURE(name);
    const matrix out = policy.transition(a, b, frames);
    double worst = 0;
    for (index_type i = 0; i < frames; ++i)
      for (index_type m = 0; m < body.marker_count(); ++m)
        worst = std::max(worst, (out.block<1, 3>(i, 3 * m).transpose() - take.position(20 + i, m)).norm());
    MESSAGE(name << ": constant rate reproduced within " << worst << " mm");
    CHECK(worst < tolerance_mm);
    // The pose curve meets the poses solved at a's last and b's first sign row.
    const std::vector<double> ends{-1.0, double(frames)};
    const auto j = policy.junction(a, b, frames, std::span<const double>(ends));
    REQUIRE(j.made);
    const auto last_a = std::find(j.knot_times.begin(), j.knot_times.end(), -1.0) - j.knot_times.begin();
    const auto first_b = std::find(j.knot_times.begin(), j.knot_times.end(), double(frames)) - j.knot_times.begin();
    REQUIRE(std::size_t(first_b) < j.knot_times.size());
    for (std::size_t e = 0; e < 2; ++e) {
      const auto& knot = j.knot_poses[std::size_t(e == 0 ? last_a : first_b)];
      CHECK((j.poses[e].root_position - knot.root_position).norm() < 1e-9);
      for (std::size_t k = 0; k < knot.rotations.size(); ++k) CHECK(angle_between(j.poses[e].rotations[k], knot.rotations[k]) < 1e-9);
    }
  };
  check(slerp_space{.body = body, .ik = exact}, 1e-6);
  check(slerp_space{.body = body, .ik = exact, .start = splice::ik_start::context_rows}, 1e-6);
  check(c2_space{.body = body, .ik = exact}, 1e-6);
  check(c2_space{.body = body, .context_frames = 3, .ik = exact}, 1e-6);
  check(jerk_space{.body = body, .ik = exact}, 1e-6);
  check(jerk_space{.body = body, .context_frames = 2, .ik = exact}, 1e-6);
  check(jerk_space{.body = body, .ik = exact, .rotation_options = {.derivative_knots = 3}}, 1e-6);
  // Not asserted inside: squad's tangents are built in u, and the knot spacing here is uneven
  // (1 frame beside the gap of frames + 1); Euler angles of a constant rate are not linear.
  const double anything = std::numeric_limits<double>::infinity();
  check(squad_space{.body = body, .ik = exact}, anything);
  check(euler_space{.body = body, .ik = exact}, anything);
}

TEST_CASE("in_rotation_space on the synthetic signer: zero bone and segment drift, finite, and the measured comparison") {
  const auto started = std::chrono::steady_clock::now();
  const auto& body = signer_body();
  const auto cases = junction_cases({0, 8, 20});

  const slerp_space slerp{.body = body};
  const squad_space squad{.body = body};
  const c2_space c2{.body = body};
  const bspline_space bspline{.body = body};
  const jerk_space jerk_rotation{.body = body};
  const jerk_space jerk_rotation3{.body = body, .rotation_options = {.derivative_knots = 3}};
  const slerp_space slerp_context{.body = body, .start = splice::ik_start::context_rows};
  const c2_space c2_context{.body = body, .start = splice::ik_start::context_rows};
  const splice::interpolated<interp::cubic_spline<double>> spline{};
  const splice::minimum_jerk jerk{};

  struct row {
    std::string policy;
    std::map<index_type, std::vector<score>> by_frames;
  };
  std::vector<std::string> order{slerp.name,
                                 squad.name,
                                 c2.name,
                                 bspline.name,
                                 jerk_rotation.name,
                                 "minimum jerk, 3 derivative knots",
                                 "slerp, IK from context rows",
                                 "C2, IK from context rows",
                                 "cubic spline (markers)",
                                 "minimum jerk (markers)"};
  std::map<std::string, std::vector<std::pair<const junction_case*, score>>> results;

  std::printf("\n%-14s %6s  %-34s %8s %8s %9s %8s %8s\n", "pair", "frames", "policy", "rms mm", "max mm", "drift mm", "arm deg",
              "fing deg");
  for (const auto& c : cases) {
    CAPTURE(c.name);
    CAPTURE(c.frames);
    auto add = [&](const std::string& policy, const score& s, bool rotation_space) {
      std::printf("%-14s %6ld  %-34s %8.2f %8.2f %9.2g %8.2f %8.2f\n", c.name.c_str(), long(c.frames), policy.c_str(), s.rms_mm,
                  s.max_mm, s.drift_mm, s.arm_deg, s.finger_deg);
      CHECK(s.finite);
      if (rotation_space) CHECK(s.drift_mm < 1e-9);
      results[policy].emplace_back(&c, s);
    };
    add(slerp.name, run_rotation(slerp, c), true);
    add(squad.name, run_rotation(squad, c), true);
    add(c2.name, run_rotation(c2, c), true);
    add(bspline.name, run_rotation(bspline, c), true);
    add(jerk_rotation.name, run_rotation(jerk_rotation, c), true);
    add("minimum jerk, 3 derivative knots", run_rotation(jerk_rotation3, c), true);
    add("slerp, IK from context rows", run_rotation(slerp_context, c), true);
    add("C2, IK from context rows", run_rotation(c2_context, c), true);
    add("cubic spline (markers)", run_marker(spline, c), false);
    add("minimum jerk (markers)", run_marker(jerk, c), false);
    // Every bone keeps the body's length in every interpolated pose.
    std::vector<double> times(static_cast<std::size_t>(c.frames));
    for (index_type i = 0; i < c.frames; ++i) times[static_cast<std::size_t>(i)] = double(i);
    CHECK(bone_drift(body, c2.junction(c.a, c.b, c.frames, std::span<const double>(times)).poses) < 1e-9);
    CHECK(bone_drift(body, squad.junction(c.a, c.b, c.frames, std::span<const double>(times)).poses) < 1e-9);
    CHECK(bone_drift(body, jerk_rotation.junction(c.a, c.b, c.frames, std::span<const double>(times)).poses) < 1e-9);
  }
  // The means per policy and widening (0: the natural transition's own length).
  std::printf("\nmeans over the %zu pairs, by rows added to the natural transition (0, 16, 40)\n", pair_takes().size());
  std::printf("%-34s %22s %22s %22s\n", "policy", "rms mm / arm deg", "rms mm / arm deg", "rms mm / arm deg");
  for (const auto& policy : order) {
    std::printf("%-34s", policy.c_str());
    for (std::size_t w = 0; w < 3; ++w) {
      double mm = 0, deg = 0, n = 0;
      for (std::size_t k = w; k < results[policy].size(); k += 3) {
        mm += results[policy][k].second.rms_mm;
        deg += results[policy][k].second.arm_deg;
        n += 1;
      }
      std::printf(" %13.2f / %6.2f", mm / n, deg / n);
    }
    std::printf("\n");
  }
  // Context rows per side (0: every sign row): how the default was chosen. Minimum jerk reads
  // min(context, derivative_knots) rows per side at the junction, so it is also run at 3 and 9.
  std::printf("\ncontext rows per side: mean rms mm over all junctions\n%-34s", "policy");
  const std::vector<index_type> contexts{2, 3, 9, 10, 0};
  for (const auto k : contexts) std::printf(" %8ld", long(k));
  std::printf("\n");
  auto context_row = [&](auto policy, bool every) {
    std::printf("%-34s", policy.name);
    for (const auto k : contexts) {
      if (!every && (k == 3 || k == 9)) {
        std::printf(" %8s", "-");
        continue;
      }
      policy.context_frames = k;
      double mm = 0;
      for (const auto& c : cases) mm += measure(c, policy.transition(c.a, c.b, c.frames), nullptr, false).rms_mm / double(cases.size());
      std::printf(" %8.2f", mm);
    }
    std::printf("\n");
  };
  context_row(squad, false);
  context_row(c2, false);
  context_row(jerk_rotation, true);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  MESSAGE("signer comparison took " << seconds << " s");
}
