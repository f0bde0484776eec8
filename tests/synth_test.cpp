// SPDX-License-Identifier: MIT
// The synthetic signer's kinematic model: the thesis's 41 markers, a plausible rest pose,
// rigid segments that keep their size in every pose, joints that move the hand where they
// should, mirror symmetry, and keyframe animation along minimum-jerk profiles.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "synth/signer.hpp"

using namespace gapless;
using synth::pose;

namespace {

Eigen::Vector3d at(const Eigen::Matrix<double, 41, 3>& m, const std::string& name) {
  const auto& names = synth::marker_names();
  const auto i = std::find(names.begin(), names.end(), name) - names.begin();
  REQUIRE(i < 41);
  return m.row(i).transpose();
}

pose signing_pose() {
  pose p;
  p.right.shoulder_flexion = 0.6;
  p.right.shoulder_abduction = 0.3;
  p.right.elbow_flexion = 1.6;
  p.right.pronation = 0.4;
  p.right.wrist_flexion = -0.3;
  p.right.curl = {0.5, 0.1, 0.8, 0.9, 1.0};
  p.head_turn = 0.2;
  p.jaw_open = 0.5;
  return p;
}

} // namespace

TEST_CASE("synth: the thesis's 41 markers, unique names, a standing rest pose") {
  const auto& names = synth::marker_names();
  CHECK(names.size() == 41);
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == 41);
  const auto rest = synth::markers_of(pose{});
  CHECK(rest.allFinite());
  // Hands down by the thighs: wrists 0.8–0.95 m above the floor, beside the body.
  for (const char* w : {"RWRA", "LWRA"}) {
    CHECK(at(rest, w).z() > 800);
    CHECK(at(rest, w).z() < 950);
    CHECK(std::abs(at(rest, w).x()) > 150);
  }
  CHECK(at(rest, "RWRA").x() > 0); // right is +x
  CHECK(at(rest, "LFHD").z() > at(rest, "C7").z());
}

TEST_CASE("synth: segments keep their size in every pose; joints move the hand where they should") {
  const auto rest = synth::markers_of(pose{}), moved = synth::markers_of(signing_pose());
  auto distance = [](const auto& m, const char* a, const char* b) { return (at(m, a) - at(m, b)).norm(); };
  // The wrist pair and the back of the hand ride on the hand; knuckle to wrist too.
  for (const auto& [a, b] : {std::pair{"RWRA", "RWRB"}, {"RWRA", "RHAND"}, {"RWRB", "RIDX1"}, {"RHAND", "RPNK1"}})
    CHECK(distance(rest, a, b) == doctest::Approx(distance(moved, a, b)).epsilon(1e-9));
  // Upper arm: the elbow marker stays at one distance from the shoulder joint (180, 0, 1420).
  const Eigen::Vector3d shoulder(180, 0, 1420);
  CHECK((at(rest, "RELB") - shoulder).norm() == doctest::Approx((at(moved, "RELB") - shoulder).norm()).epsilon(1e-9));
  // Curling a finger brings its tip towards the wrist.
  CHECK(distance(moved, "RPNK3", "RWRB") < distance(rest, "RPNK3", "RWRB") - 20);
  // The left arm did not move; the jaw opened downwards.
  CHECK((at(rest, "LWRA") - at(moved, "LWRA")).norm() < 1e-9);
  CHECK(at(moved, "JAW").z() < at(rest, "JAW").z());
  pose nod;
  nod.head_nod = 0.3;
  CHECK(at(synth::markers_of(nod), "RFHD").z() < at(rest, "RFHD").z()); // the face turns down

  // Elbow at 90° with the upper arm hanging: the forearm points forward at elbow height.
  pose bent;
  bent.right.elbow_flexion = std::numbers::pi / 2;
  const auto b = synth::markers_of(bent);
  const Eigen::Vector3d wrist = 0.5 * (at(b, "RWRA") + at(b, "RWRB")), elbow = at(b, "RELB");
  CHECK(wrist.y() - elbow.y() > 200);
  CHECK(std::abs(wrist.z() - elbow.z()) < 40);
  // Shoulder flexion of 90° with a straight arm: the hand in front of the shoulder.
  pose raised;
  raised.right.shoulder_flexion = std::numbers::pi / 2;
  const auto r = synth::markers_of(raised);
  CHECK(at(r, "RHAND").y() > 500);
  CHECK(std::abs(at(r, "RHAND").z() - 1420) < 60);
}

TEST_CASE("synth: a symmetric pose is mirrored in x") {
  pose p = signing_pose();
  p.left = p.right;
  p.head_turn = 0;
  const auto m = synth::markers_of(p);
  for (const std::string h : {"WRA", "WRB", "HAND", "THM3", "IDX3", "PNK3"}) {
    const Eigen::Vector3d r = at(m, "R" + h), l = at(m, "L" + h);
    CHECK(r.x() == doctest::Approx(-l.x()));
    CHECK(r.y() == doctest::Approx(l.y()));
    CHECK(r.z() == doctest::Approx(l.z()));
  }
}

TEST_CASE("synth: animation reaches every keyframe, still, along minimum-jerk profiles") {
  const std::vector<synth::keyframe> keys{{0.0, pose{}}, {0.6, signing_pose()}, {1.0, signing_pose()}, {1.5, pose{}}};
  const auto c = synth::animate(keys, 100.0);
  CHECK(c.frames() == 151);
  CHECK(c.markers() == 41);
  CHECK(c.rate() == 100.0);
  CHECK(c.data().allFinite());
  const auto key1 = synth::markers_of(signing_pose());
  const index_type hand = c.marker_index("RHAND");
  CHECK((c.position(60, hand) - key1.row(hand).transpose()).norm() < 1e-9);
  CHECK((c.position(150, hand) - synth::markers_of(pose{}).row(hand).transpose()).norm() < 1e-9);
  // Still at a keyframe, fastest half way between.
  const double at_key = (c.position(61, hand) - c.position(59, hand)).norm();
  const double half_way = (c.position(31, hand) - c.position(29, hand)).norm();
  CHECK(at_key < 0.05);
  CHECK(half_way > 10);
  // A keyframe that leaves the left arm free: the left moves from the keyframe before to the
  // one after that hold it, in one smooth movement through the free keyframe's time.
  pose raised_left;
  raised_left.left = signing_pose().right;
  const std::vector<synth::keyframe> free_left{{0.0, raised_left}, {0.5, pose{}, true, false, true}, {1.0, pose{}}};
  const auto f = synth::animate(free_left, 100.0);
  const index_type left_hand = f.marker_index("LHAND");
  const Eigen::Vector3d rest_left = synth::markers_of(pose{}).row(left_hand).transpose();
  const Eigen::Vector3d raised_at = synth::markers_of(raised_left).row(left_hand).transpose();
  const double span = (rest_left - raised_at).norm();
  CHECK((f.position(50, left_hand) - rest_left).norm() > 0.2 * span);
  CHECK((f.position(50, left_hand) - raised_at).norm() > 0.2 * span);
  CHECK((f.position(51, left_hand) - f.position(49, left_hand)).norm() > 5); // still moving
  CHECK_THROWS_WITH_AS(synth::animate({{0.0, pose{}, true, false, true}}), doctest::Contains("left arm"), std::invalid_argument);
  CHECK_THROWS_AS(synth::animate({{0.5, pose{}}, {0.2, pose{}}}), std::invalid_argument);
  CHECK_THROWS_AS(synth::animate({}), std::invalid_argument);
  CHECK_THROWS_AS(synth::animate(keys, 0.0), std::invalid_argument);
}
