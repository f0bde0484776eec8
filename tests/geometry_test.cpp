// SPDX-License-Identifier: MIT
// Whole-clip transforms, floor and heading, units, and virtual markers that ride on donors.
#include <doctest/doctest.h>

#include <gapless/fill/virtual_marker.hpp>
#include <gapless/geometry.hpp>

#include "c3d/c3d.hpp"
#include "test_support.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using gapless::clip;
using gapless::index_type;
namespace geometry = gapless::geometry;
namespace fill = gapless::fill;

namespace {

/// A standing subject facing +x (so LSHO → RSHO points −y), feet 700 mm below z = 0,
/// swaying; the trunk (CLAV, LSHO, RSHO, STRN) is rigid.
template <class Real>
clip<Real> subject(index_type frames = 300) {
  clip<Real> c({"LTOE", "RTOE", "CLAV", "LSHO", "RSHO", "STRN"}, frames, {100.0, 1});
  for (index_type r = 0; r < frames; ++r) {
    const double t = double(r) / 100.0;
    const double sway = 0.2 * std::sin(1.3 * t);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(sway, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d base(100 * t, 20 * std::sin(t), -700);
    const auto put = [&](index_type m, Eigen::Vector3d local) { c.set_position(r, m, (R * local + base).cast<Real>()); };
    put(0, {120, 90, 30 + 10 * std::max(0.0, std::sin(3 * t))});
    put(1, {120, -90, 30});
    put(2, {0, 0, 1450});
    put(3, {-20, 180, 1420});
    put(4, {-20, -180, 1420});
    put(5, {30, 0, 1300});
  }
  return c;
}

} // namespace

TEST_CASE_TEMPLATE("floor and heading: the floor to z = 0, the subject facing +y", Real, float, double) {
  const auto c = subject<Real>();
  // Lowest markers: the toes at −670 (1st percentile of each marker's heights).
  CHECK(geometry::floor_height(c) == doctest::Approx(-670).epsilon(1e-4));
  CHECK(geometry::floor_height(c, {.clearance_mm = 30}) == doctest::Approx(-700).epsilon(1e-4));
  CHECK(geometry::floor_height(c, {.height_mm = 12.5}) == 12.5);
  CHECK(geometry::floor_height(c, {.markers = {"CLAV"}}) == doctest::Approx(-700 + 1450).epsilon(1e-4));
  // Facing +x: left → right points −y, the heading is −90°.
  const double angle = geometry::heading_angle(c, {.left = "LSHO", .right = "RSHO"});
  CHECK(std::abs(angle + std::numbers::pi / 2) < 0.1); // the mean of the sway is a few degrees
  const auto t = geometry::floor_and_heading(c, {.clearance_mm = 30}, geometry::heading_options{.left = "LSHO", .right = "RSHO"});
  const auto level = geometry::transformed(c, t);
  CHECK(geometry::floor_height(level, {.clearance_mm = 30}) == doctest::Approx(0).epsilon(1e-3).scale(1));
  CHECK(std::abs(geometry::heading_angle(level, {.left = "LSHO", .right = "RSHO"})) < 1e-5);
  // Distances are kept; gaps stay gaps.
  auto gappy = c;
  gappy.set_gap(10, 2);
  const auto moved = geometry::transformed(gappy, t);
  CHECK(moved.is_gap(10, 2));
  CHECK((moved.position(50, 3) - moved.position(50, 4)).norm() == doctest::Approx((c.position(50, 3) - c.position(50, 4)).norm()));
  // A given angle.
  CHECK(geometry::heading_angle(c, {.angle_rad = 0.25}) == 0.25);
  CHECK_THROWS_WITH_AS((void)geometry::heading_angle(c, {}), doctest::Contains("give an angle or a left and a right marker"),
                       gapless::invalid_argument);
  CHECK_THROWS_AS((void)geometry::heading_angle(c, {.left = "LSHO", .right = "NOPE"}), gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("units: a clip in metres to millimetres and back", Real, float, double) {
  const auto c = subject<Real>(20);
  const auto metres = geometry::from_millimetres(c, gapless::length_unit::metre);
  CHECK(metres.position(5, 2).z() == doctest::Approx(double(c.position(5, 2).z()) / 1000));
  const auto back = geometry::to_millimetres(metres, gapless::length_unit::metre);
  CHECK((back.position(5, 2) - c.position(5, 2)).norm() < Real(1e-3));
  CHECK(geometry::to_millimetres(c, gapless::length_unit::centimetre).position(3, 0).x() ==
        doctest::Approx(10 * double(c.position(3, 0).x())));
}

TEST_CASE_TEMPLATE("virtual markers ride on their donors", Real, float, double) {
  auto c = subject<Real>();
  const double tol = std::is_same_v<Real, float> ? 0.05 : 1e-8;
  // T10 moving with CLAV: a fixed offset in room axes.
  const auto t10 = fill::add_virtual_marker(c, {.name = "T10", .donors = {"CLAV"}, .offset = Eigen::Vector3d(-120, 0, -300)});
  CHECK(t10.clip.markers() == c.markers() + 1);
  CHECK(t10.report.missing_rows == 0);
  CHECK((t10.clip.position(77, 6) - (c.position(77, 2) + Eigen::Matrix<Real, 3, 1>(-120, 0, -300))).norm() < Real(tol));
  // A hip marker on the rigid trunk from its position at a reference row: it then moves
  // exactly as a trunk point (compare with the trunk's own motion).
  const index_type ref = 40;
  const Eigen::Vector3d lasi_at_ref = c.position(ref, 3).template cast<double>() + Eigen::Vector3d(50, -30, -400);
  const auto hip = fill::add_virtual_marker(
      c, {.name = "LASI", .donors = {"CLAV", "LSHO", "RSHO", "STRN"}, .reference_row = ref, .reference_position = lasi_at_ref});
  for (const index_type r : {index_type(0), index_type(150), index_type(299)}) {
    // The distances to every trunk marker are those at the reference row.
    for (index_type d = 2; d < 6; ++d)
      CHECK(double((hip.clip.position(r, 6) - c.position(r, d)).norm()) ==
            doctest::Approx((lasi_at_ref - c.position(ref, d).template cast<double>()).norm()).epsilon(1e-5));
  }
  CHECK((hip.clip.position(ref, 6).template cast<double>() - lasi_at_ref).norm() < tol);
  // The same marker by an offset in the three-donor frame: origin CLAV, x toward LSHO.
  const auto frame = fill::detail::donor_frame(c, std::vector<index_type>{2, 3, 4}, ref);
  REQUIRE(frame.has_value());
  const Eigen::Vector3d local = frame->inverse()(lasi_at_ref.cast<Real>()).template cast<double>();
  const auto by_offset = fill::add_virtual_marker(c, {.name = "LASI", .donors = {"CLAV", "LSHO", "RSHO"}, .offset = local});
  CHECK((by_offset.clip.position(200, 6) - hip.clip.position(200, 6)).norm() < Real(10 * tol));
  // A donor missing: that row is a gap, counted.
  c.set_gap(100, 3);
  const auto gappy = fill::add_virtual_marker(c, {.name = "LASI", .donors = {"CLAV", "LSHO", "RSHO"}, .offset = local});
  CHECK(gappy.clip.is_gap(100, 6));
  CHECK(gappy.report.missing_rows == 1);
  CHECK(gapless::testing::valid_samples_unchanged(c, gappy.clip.select_markers(c.marker_names())));
  // Bad requests.
  CHECK_THROWS_WITH_AS((void)fill::add_virtual_marker(c, {.name = "CLAV", .donors = {"STRN"}, .offset = Eigen::Vector3d::Zero()}),
                       doctest::Contains("already a marker"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)fill::add_virtual_marker(c, {.name = "X", .donors = {"CLAV", "STRN"}, .offset = Eigen::Vector3d::Zero()}),
                       doctest::Contains("2 donors; expected 1"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)fill::add_virtual_marker(c, {.name = "X", .donors = {"CLAV"}}),
                       doctest::Contains("either an offset or a reference"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((void)fill::add_virtual_marker(c, {.name = "X", .donors = {"LSHO", "CLAV", "RSHO"}, .reference_row = 100,
                                                          .reference_position = Eigen::Vector3d::Zero()}),
                       doctest::Contains("donor LSHO is missing at the reference row 100"), gapless::invalid_argument);
}

TEST_CASE("floor and heading of real recordings") {
  if (!gapless::testing::have_real_data()) return;
  // A gait trial (its file also stores model outputs such as moments as "points", so the
  // estimate is asked of the foot markers): the heel and toe markers' low points sit a marker
  // radius or so above the lab's floor, z = 0; levelling at them moves that to exactly 0.
  const auto c = gapless::c3d::read(gapless::testing::real_data_dir() / "PiG_Motion-FlatFoot-Full.c3d").points;
  const geometry::floor_options feet{.markers = {"LHEE", "RHEE", "LTOE", "RTOE"}};
  const double floor = geometry::floor_height(c, feet);
  MESSAGE("PiG_Motion-FlatFoot-Full: feet's lowest 1st percentile at z = " << floor << " mm");
  CHECK(floor > 5);
  CHECK(floor < 30);
  const auto level = geometry::transformed(c, geometry::floor_and_heading(c, feet, std::nullopt));
  CHECK(std::abs(geometry::floor_height(level, feet)) < 1e-6);
  // Walking along the lab: the heading from the shoulders is a multiple of 90° give or take.
  const double heading = geometry::heading_angle(c, {.left = "LSHO", .right = "RSHO"});
  MESSAGE("heading from LSHO -> RSHO: " << heading * 180 / std::numbers::pi << " degrees");
  const double quarter = std::numbers::pi / 2;
  CHECK(std::abs(heading - quarter * std::round(heading / quarter)) < 0.35);
}
