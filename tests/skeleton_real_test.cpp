// SPDX-License-Identifier: MIT
// The built-in templates on the shared recordings: full-body-fingers-83 on the sign-language take
// M1_02_v2_gest1_sample0 (83 markers, 120 Hz) and plug-in-gait on the PiG takes — calibration,
// inverse kinematics, the marker residual per segment (skin moves on bone: a few millimetres is
// normal, the forearm's wrist markers more, since the radius turns about the ulna), bone
// lengths constant; and templates whose markers a take does not have or never sees. Needs the
// shared recordings; skips visibly without them.
#include <doctest/doctest.h>

#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/ik.hpp>
#include <gapless/skeleton/template.hpp>

#include "c3d/c3d.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string_view>

namespace sk = gapless::skeleton;

namespace {

/// Each segment's marker residual RMS (mm) over the frames where its markers are seen, printed.
std::map<std::string, double> residual_per_segment(const sk::body<double>& b, const sk::motion<double>& m) {
  std::map<std::string, std::pair<double, long>> sums;
  for (Eigen::Index r = 0; r < m.residual_mm.rows(); ++r)
    for (Eigen::Index i = 0; i < m.residual_mm.cols(); ++i)
      if (const double e = m.residual_mm(r, i); std::isfinite(e)) {
        auto& sum = sums[b.joints[static_cast<std::size_t>(b.markers[static_cast<std::size_t>(i)].segment)].name];
        sum.first += e * e;
        ++sum.second;
      }
  std::map<std::string, double> out;
  for (const auto& [segment, sum] : sums) {
    out[segment] = std::sqrt(sum.first / double(sum.second));
    std::printf("%-14s %6.2f mm RMS\n", segment.c_str(), out[segment]);
  }
  return out;
}

} // namespace

TEST_CASE("full-body-fingers-83 on the sign-language take: calibrated, solved, residuals per segment") {
  if (!gapless::testing::have_real_data()) return;
  const auto rec = gapless::c3d::read(gapless::testing::real_data_dir() / "M1_02_v2_gest1_sample0.c3d");
  // Under the sanitizers the whole take and the default calibration take ten minutes: there,
  // the same steps on fewer sampled rows and rounds and a third of the take solved; the
  // release build checks the numbers.
  using gapless::testing::sanitized;
  sk::calibration_options options;
  if (sanitized) options.max_frames = 50, options.refinement_rounds = 5;
  const auto take = sanitized ? rec.points.sub_clip(0, 130) : rec.points;
  const auto cal = sk::calibrate(sk::templates::full_body_fingers(), rec.points, options);
  CHECK(cal.skeleton.marker_count() == 83);
  CHECK(cal.rms_mm < cal.first_rms_mm);
  // From row 0 the right wrist marker ROWR fits to 23 mm only: calibrate tries other reference
  // rows and keeps a better one, with a note (docs/reference/skeleton_calibrate.md, step 2).
  CHECK(cal.reference_row != 0);
  CHECK(cal.rms_mm < (sanitized ? 6.0 : 4.4));
  CHECK(std::any_of(cal.notes.begin(), cal.notes.end(), [](const std::string& n) { return n.starts_with("the first reference row (0) left ROWR"); }));
  const auto m = sk::solve_motion(cal.skeleton, take);
  CHECK(m.residual_mm.allFinite()); // the take has no gaps
  for (const auto& entry : residual_per_segment(cal.skeleton, m)) { // not a structured binding: clang 14 cannot capture one
    // Fingers and legs within a few millimetres; the arms' skin and the forearm's twist more.
    const bool forearm = entry.first.find("ForeArm") != std::string::npos;
    CHECK_MESSAGE(entry.second < (forearm ? 25.0 : 12.0), entry.first);
  }
  // Bone lengths are constant by construction: joint distances equal the offsets' norms.
  for (std::size_t r = 0; r < m.poses.size(); r += 50) {
    const auto joints = sk::joint_positions(cal.skeleton, m.poses[r]);
    for (gapless::index_type j = 1; j < cal.skeleton.joint_count(); ++j)
      CHECK((joints.col(j) - joints.col(cal.skeleton.joints[static_cast<std::size_t>(j)].parent)).norm() ==
            doctest::Approx(sk::bone_length(cal.skeleton, j)).epsilon(1e-9));
  }
}

TEST_CASE("plug-in-gait on the shared PiG recordings: the wands where a take has them, residuals per segment") {
  if (!gapless::testing::have_real_data()) return;
  struct expectation {
    const char* file = "";
    std::size_t markers = 0; ///< the take's PiG markers: its optional ones differ
    double trunk_mm = 0, others_mm = 0;
  };
  // Walking: skin on bone, a few millimetres. The tennis serve: the spine bends (the thorax
  // markers are not one rigid body) and the thigh wands wobble. test1 (c3d.org sample00) was
  // made from a rigid-segment model: its markers ride on the skeleton to a fraction of a mm.
  for (const expectation e : {expectation{"PiG_Motion-FlatFoot-Full.c3d", 35, 6, 6}, expectation{"kinematics_tennis_serve.c3d", 39, 25, 18},
                              expectation{"test1.c3d", 40, 1.5, 1.5}}) {
    CAPTURE(e.file);
    // The tennis serve is 1092 frames with a long calibration: under the sanitizers, the two others.
    if (gapless::testing::sanitized && std::string_view(e.file).starts_with("kinematics")) continue;
    const auto rec = gapless::c3d::read(gapless::testing::real_data_dir() / e.file);
    const auto cal = sk::calibrate(sk::templates::by_name("plug-in-gait"), rec.points);
    CHECK(static_cast<std::size_t>(cal.skeleton.marker_count()) == e.markers);
    const auto m = sk::solve_motion(cal.skeleton, rec.points);
    for (const auto& entry : residual_per_segment(cal.skeleton, m))
      CHECK_MESSAGE(entry.second < (entry.first == "Thorax" ? e.trunk_mm : e.others_mm), entry.first);
  }
  // Markers a template needs that the take holds but never sees are named.
  const auto hip = gapless::c3d::read(gapless::testing::real_data_dir() / "FunctionalLHip.c3d");
  CHECK_THROWS_WITH_AS(sk::calibrate(sk::templates::plug_in_gait(), hip.points),
                       doctest::Contains("markers C7, T10, CLAV, STRN, LFHD, RFHD, LBHD, RBHD, RSHO"), gapless::invalid_argument);
}

TEST_CASE("a template whose markers the take does not have is refused, naming them") {
  if (!gapless::testing::have_real_data()) return;
  const auto rec = gapless::c3d::read(gapless::testing::real_data_dir() / "M1_02_v2_gest1_sample0.c3d");
  CHECK_THROWS_WITH_AS(sk::calibrate(sk::templates::thesis_upper_body(), rec.points),
                       doctest::Contains("the take has no marker RBAK, LSHO, RSHO, BHD, JAW, RWRA, RWRB, RHAND, LWRA, LWRB, LHAND of template 'thesis-41'"), gapless::invalid_argument);
}

TEST_CASE("calibration errors name what to do") {
  gapless::clip<double> tiny({"C7", "T10"}, 5);
  CHECK_THROWS_WITH_AS(sk::calibrate(sk::templates::thesis_upper_body(), tiny), doctest::Contains("the take has no marker"),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS(sk::templates::by_name("hands-only"), doctest::Contains("there are thesis-41, full-body-fingers-83"),
                       gapless::invalid_argument);
  auto t = sk::templates::thesis_upper_body();
  t.segments[3].markers.clear(); // the right upper arm without its elbow marker
  t.segments[4].markers.clear();
  t.segments[5].markers.clear(); // and the hand without its markers: the arm carries only the fingers'
  for (std::size_t s = 6; s < 11; ++s) t.segments[s].markers.clear();
  std::vector<std::string> names;
  for (const auto& seg : t.segments) names.insert(names.end(), seg.markers.begin(), seg.markers.end());
  const gapless::clip<double> take(names, 40);
  CHECK_THROWS_WITH_AS(sk::calibrate(t, take), doctest::Contains("segment 'RightUpperArm' (ball joint, 3 degrees of freedom)"),
                       gapless::invalid_argument);
  t = sk::templates::thesis_upper_body();
  t.segments[4].parent = "Nowhere";
  CHECK_THROWS_WITH_AS(sk::calibrate(t, take), doctest::Contains("has parent 'Nowhere'"), gapless::invalid_argument);
}
