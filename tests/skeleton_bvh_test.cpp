// SPDX-License-Identifier: MIT
// The conversions of `gapless skeleton` and `gapless bvh` (examples/cli/skeleton_json.cpp,
// skeleton_bvh.cpp): a template file reads back as the built-in template field for field,
// templates and bodies round-trip through JSON, malformed templates are refused naming the
// segment and field, and the BVH document of a body in motion puts every joint where the
// body's own forward kinematics does (BVH axes) after a write and a read.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "bvh/bvh.hpp"
#include "cli/cli.hpp"
#include "cli/skeleton_bvh.hpp"
#include "cli/skeleton_json.hpp"

namespace sk = gapless::skeleton;
namespace cli = gapless::cli;
using nlohmann::json;

namespace {

void check_same(const sk::skeleton_template& a, const sk::skeleton_template& b) {
  CHECK(a.name == b.name);
  REQUIRE(a.segments.size() == b.segments.size());
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    const auto& x = a.segments[s];
    const auto& y = b.segments[s];
    INFO("segment " << x.name);
    CHECK(x.name == y.name);
    CHECK(x.parent == y.parent);
    CHECK(x.kind == y.kind);
    CHECK(x.markers == y.markers);
    CHECK(x.centre == y.centre);
    CHECK(x.centre_offset_mm == y.centre_offset_mm);
    CHECK(x.functional == y.functional);
    CHECK(x.axes == y.axes);
    CHECK(x.limits_deg == y.limits_deg);
    CHECK(x.optional_markers == y.optional_markers);
  }
  CHECK(a.frame.left == b.frame.left);
  CHECK(a.frame.right == b.frame.right);
  CHECK(a.frame.lower == b.frame.lower);
  CHECK(a.frame.upper == b.frame.upper);
}

std::string refusal(const std::string& text) {
  try {
    cli::template_from_json(json::parse(text), "t.json");
  } catch (const cli::usage_error& e) {
    return e.what();
  }
  return "(accepted)";
}

} // namespace

TEST_CASE("skeleton json: examples/templates/thesis-41.json is exactly templates::thesis_upper_body()") {
  const auto t = cli::read_template_file(GAPLESS_TEMPLATES_DIR "/thesis-41.json");
  check_same(t, sk::templates::thesis_upper_body());
}

TEST_CASE("skeleton json: every built-in template round-trips through JSON") {
  for (const auto& name : sk::templates::names()) {
    INFO(name);
    const auto t = sk::templates::by_name(name);
    check_same(cli::template_from_json(json::parse(cli::template_to_json(t).dump()), name), t);
  }
  // Limits and a left-out field (its default).
  auto t = sk::templates::thesis_upper_body();
  t.segments[2].limits_deg = {{-10.5, 35.25}};
  auto j = cli::template_to_json(t);
  j["segments"][1].erase("functional");
  const auto back = cli::template_from_json(json::parse(j.dump()), "t.json");
  CHECK(back.segments[2].limits_deg == t.segments[2].limits_deg);
  CHECK(back.segments[1].functional == sk::segment_template{}.functional);
}

TEST_CASE("skeleton json: a malformed template is refused naming the segment, the field and what was expected") {
  const std::string frame = R"("frame": {"left": ["L"], "right": ["R"], "lower": ["D"], "upper": ["U"]})";
  CHECK(refusal(R"([1, 2])").find("must be a JSON object") != std::string::npos);
  CHECK(refusal(R"({"name": "x", )" + frame + "}").find("\"segments\" is missing") != std::string::npos);
  CHECK(refusal(R"({"name": "x", "segments": [{"name": "Root", "kind": "free", "markrs": ["A"]}], )" + frame + "}") ==
        "template t.json: segment 1 \"Root\": unknown field \"markrs\"; expected name, parent, kind, markers, centre, "
        "centre_offset_mm, functional, axes, limits_deg, optional_markers");
  CHECK(refusal(R"({"name": "x", "segments": [{"name": "Root", "kind": "free"}, {"name": "Arm", "parent": "Root", "axes": [[1, 0]]}], )" +
                frame + "}") ==
        "template t.json: segment 2 \"Arm\": \"axes\": must be an array of directions in body axes, [x, y, z] (three numbers), got [1,0]");
  CHECK(refusal(R"({"name": "x", "segments": [{"name": "Root", "kind": "elastic"}], )" + frame + "}") ==
        "template t.json: segment 1 \"Root\": \"kind\": must be free, ball, saddle, hinge or fixed, got \"elastic\"");
  CHECK(refusal(R"({"name": "x", "segments": [{"name": "Root", "markers": "A,B"}], )" + frame + "}") ==
        "template t.json: segment 1 \"Root\": \"markers\": must be an array of marker names, got \"A,B\"");
  CHECK(refusal(R"({"name": "x", "segments": [{"name": "Root", "limits_deg": [[30, 10]]}], )" + frame + "}")
            .find("lower <= upper") != std::string::npos);
  CHECK(refusal(R"({"name": "x", "segments": [{"name": "Root"}], "frame": {"left": ["L"]}})") ==
        "template t.json: \"frame\": \"right\" is missing");
}

namespace {

/// A small body: a root, a spine (ball) with a head, two arms of a saddle and a hinge, and
/// markers on every segment.
sk::body<double> small_body() {
  sk::body<double> b;
  b.name = "small";
  auto add = [&](const std::string& name, gapless::index_type parent, sk::joint_kind kind, Eigen::Vector3d offset) {
    sk::joint<double> j;
    j.name = name;
    j.parent = parent;
    j.kind = kind;
    j.offset = offset;
    b.joints.push_back(j);
  };
  add("Pelvis", -1, sk::joint_kind::free, {0, 0, 0});
  add("Spine", 0, sk::joint_kind::ball, {0, -20, 300});
  add("LeftArm", 1, sk::joint_kind::saddle, {-180, 0, 150});
  add("Head", 1, sk::joint_kind::ball, {0, 10, 200});
  add("LeftHand", 2, sk::joint_kind::hinge, {-20, 0, -280});
  add("RightLeg", 0, sk::joint_kind::hinge, {100, 0, -90}); // a child of the root after a deep branch: not depth first
  b.joints[2].axes = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1)};
  b.joints[4].axes[0] = Eigen::Vector3d(0, 1, 0);
  b.joints[5].axes[0] = Eigen::Vector3d(1, 0, 0);
  b.joints[5].lower[0] = -0.5;
  b.joints[5].upper[0] = 2.0;
  const char* names[] = {"P1", "S1", "A1", "H1", "W1", "K1"};
  for (gapless::index_type s = 0; s < 6; ++s) {
    sk::segment_marker<double> m;
    m.name = names[s];
    m.segment = s;
    m.offset = Eigen::Vector3d(10.0 * double(s), 30, -double(40 + s));
    b.markers.push_back(m);
  }
  return b;
}

} // namespace

TEST_CASE("skeleton json: a body round-trips through JSON exactly") {
  const auto b = small_body();
  const auto back = cli::body_from_json(json::parse(cli::body_to_json(b).dump()), "s.json");
  REQUIRE(back.joints.size() == b.joints.size());
  for (std::size_t j = 0; j < b.joints.size(); ++j) {
    CHECK(back.joints[j].name == b.joints[j].name);
    CHECK(back.joints[j].parent == b.joints[j].parent);
    CHECK(back.joints[j].kind == b.joints[j].kind);
    CHECK(back.joints[j].offset == b.joints[j].offset);
    const int axes = sk::degrees_of_freedom(b.joints[j].kind) < 3 ? sk::degrees_of_freedom(b.joints[j].kind) : 0;
    for (int a = 0; a < axes; ++a) CHECK(back.joints[j].axes[static_cast<std::size_t>(a)] == b.joints[j].axes[static_cast<std::size_t>(a)]);
    // Limits go through degrees: the same to the last bit or two; no limit stays infinite.
    const auto same = [](double x, double y) { return x == y || std::abs(x - y) <= 1e-15 * std::abs(y); };
    CHECK(same(back.joints[j].lower[0], b.joints[j].lower[0]));
    CHECK(same(back.joints[j].upper[0], b.joints[j].upper[0]));
  }
  REQUIRE(back.markers.size() == b.markers.size());
  for (std::size_t m = 0; m < b.markers.size(); ++m) {
    CHECK(back.markers[m].name == b.markers[m].name);
    CHECK(back.markers[m].segment == b.markers[m].segment);
    CHECK(back.markers[m].offset == b.markers[m].offset);
  }
}

TEST_CASE("skeleton bvh: Z X Y angles give back the rotation and stay continuous") {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Matrix3d r = Eigen::Quaterniond(Eigen::AngleAxisd(angle(random), Eigen::Vector3d(angle(random), angle(random), 1).normalized()))
                                  .toRotationMatrix();
    const Eigen::Vector3d d = cli::zxy_degrees(r, previous) * std::numbers::pi / 180;
    const Eigen::Matrix3d back = (Eigen::AngleAxisd(d.x(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(d.y(), Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(d.z(), Eigen::Vector3d::UnitY()))
                                     .toRotationMatrix();
    CHECK((back - r).norm() < 1e-9);
    previous = d * 180 / std::numbers::pi;
  }
  // Gimbal lock (b = ±90°) keeps the previous c.
  const Eigen::Matrix3d lock = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()))
                                   .toRotationMatrix();
  const Eigen::Vector3d d = cli::zxy_degrees(lock, Eigen::Vector3d(0, 90, 11.459155902616464));
  CHECK(d.z() == doctest::Approx(11.459155902616464));
  CHECK(d.x() == doctest::Approx(0.5 * 180 / std::numbers::pi - 11.459155902616464));
  // A small turn past 180° continues instead of jumping by 360°.
  const Eigen::Matrix3d past = Eigen::AngleAxisd(181 * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  CHECK(cli::zxy_degrees(past, Eigen::Vector3d(179, 0, 0)).x() == doctest::Approx(181));
}

TEST_CASE("skeleton bvh: the written file's forward kinematics is the body's, in BVH axes, for each lab vertical") {
  const auto b = small_body();
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0, 0.6);
  for (const Eigen::Vector3d& up : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 0, -1)}) {
    // The body stands along `up` in the lab, turned about it, and moves.
    const Eigen::Quaterniond stand = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), up);
    sk::motion<double> m;
    const int frames = 40;
    for (int r = 0; r < frames; ++r) {
      sk::pose<double> p = sk::reference_pose(b, Eigen::Vector3d(100.0 * r, 50, 900), stand * Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * r, Eigen::Vector3d::UnitZ())));
      for (std::size_t j = 1; j < b.joints.size(); ++j) {
        const auto& jt = b.joints[j];
        if (jt.kind == sk::joint_kind::hinge) p.rotations[j] = Eigen::AngleAxisd(noise(random), jt.axes[0]);
        else if (jt.kind == sk::joint_kind::saddle)
          p.rotations[j] = Eigen::AngleAxisd(noise(random), jt.axes[0]) * Eigen::AngleAxisd(noise(random), jt.axes[1]);
        else p.rotations[j] = Eigen::AngleAxisd(noise(random), Eigen::Vector3d(noise(random), noise(random), noise(random)).normalized());
      }
      m.poses.push_back(p);
      m.rms_mm.push_back(r == 5 ? std::nan("") : 1.0); // frame 5 unsolved: it holds frame 4's pose
    }
    const auto e = cli::to_bvh(b, m, 0.01, 1.0);
    INFO("lab up " << up.transpose() << ", vertical " << e.vertical);
    CHECK(e.held_frames == 1);
    CHECK(e.pose_row[5] == 4);
    CHECK(e.document.joints.front().offset == Eigen::Vector3d::Zero()); // the root's OFFSET is 0
    const auto doc = gapless::bvh::read(gapless::bvh::write(e.document, 6), "small.bvh");
    REQUIRE(doc.joints.size() == e.document.joints.size());
    double worst = 0;
    for (int r = 0; r < frames; ++r) {
      const auto want = cli::body_positions_in_bvh(e, b, m.poses[static_cast<std::size_t>(e.pose_row[static_cast<std::size_t>(r)])]);
      const auto got = gapless::bvh::world_positions(doc, r);
      for (std::size_t k = 0; k < got.size(); ++k) worst = std::max(worst, (got[k] - want[k]).norm());
      // The body's up is BVH's +Y.
      const Eigen::Vector3d body_up = e.lab_to_bvh * (m.poses[static_cast<std::size_t>(e.pose_row[static_cast<std::size_t>(r)])].rotations[0] * Eigen::Vector3d::UnitZ());
      CHECK(body_up.y() > 0.99);
    }
    CHECK(worst < 1e-4);
  }
}
