// SPDX-License-Identifier: MIT
// Point roles: markers and model outputs (angles, forces, moments, powers) in one clip. The
// clip carries them, the C3D codec reads and writes them (POINT:ANGLES, ...), and every stage
// works on markers only: fill, filters, relabel, floor and heading, compare. Synthetic clips,
// then the Plug-in-Gait recording of ../shared/data/c3d, whose model outputs once were filled,
// despiked, "relabelled" and used as the floor.
#include <doctest/doctest.h>

#include <gapless/fill.hpp>
#include <gapless/filter.hpp>
#include <gapless/geometry.hpp>
#include <gapless/interp.hpp>
#include <gapless/markers/relabel.hpp>
#include <gapless/metrics.hpp>
#include <gapless/instances.hpp> // the heavy entry points, compiled once (tests/instances_*.cpp)

#include "c3d/c3d.hpp"
#include "test_support.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

using gapless::clip;
using gapless::index_type;
using gapless::point_role;
namespace fill = gapless::fill;
namespace filter = gapless::filter;
namespace geometry = gapless::geometry;
namespace markers = gapless::markers;
namespace c3d = gapless::c3d;

namespace {

/// Two feet, a knee marker and a knee angle (degrees, strongly negative): a walker whose
/// model output would pass for the lowest "marker".
template <class Real>
clip<Real> walker(index_type frames = 400) {
  clip<Real> c({"LTOE", "LHEE", "LKNE", "LKneeAngles"}, frames, {100.0, 1});
  c.set_role(3, point_role::angle);
  for (index_type r = 0; r < frames; ++r) {
    const double t = double(r) / 100.0;
    const double x = 1000 * t;
    c.set_position(r, 0, Eigen::Matrix<Real, 3, 1>(Real(x + 120), Real(0), Real(40 + 30 * std::max(0.0, std::sin(6 * t)))));
    c.set_position(r, 1, Eigen::Matrix<Real, 3, 1>(Real(x - 60), Real(0), Real(60 + 40 * std::max(0.0, std::sin(6 * t)))));
    c.set_position(r, 2, Eigen::Matrix<Real, 3, 1>(Real(x), Real(60), Real(480)));
    c.set_position(r, 3, Eigen::Matrix<Real, 3, 1>(Real(5 * std::sin(6 * t)), Real(-2), Real(-220 + 40 * std::sin(6 * t))));
  }
  return c;
}

} // namespace

TEST_CASE("point roles: the clip carries one per point") {
  clip<double> c({"A", "B", "LAnkleAngles"}, 10);
  CHECK(c.role(0) == point_role::marker);
  CHECK(c.all_positions());
  c.set_role(2, point_role::angle);
  CHECK_FALSE(c.all_positions());
  CHECK(c.is_position(0));
  CHECK_FALSE(c.is_position(2));
  CHECK(c.position_indices() == std::vector<index_type>{0, 1});
  // Views and selections keep the roles; equality compares them.
  CHECK(c.sub_clip(2, 5).role(2) == point_role::angle);
  const std::vector<std::string> picked{"LAnkleAngles", "A"};
  const auto s = c.select_markers(picked);
  CHECK(s.role(0) == point_role::angle);
  CHECK(s.role(1) == point_role::marker);
  auto d = c;
  CHECK(d == c);
  d.set_role(2, point_role::moment);
  CHECK_FALSE(d == c);
  CHECK_THROWS_WITH_AS(c.set_roles({point_role::marker}), doctest::Contains("1 roles given for 3 points"),
                       gapless::invalid_argument);
  CHECK(gapless::to_string(point_role::virtual_marker) == "virtual marker");
  CHECK(gapless::is_position(point_role::virtual_marker));
  // A virtual marker added to a clip is one.
  const auto v = fill::add_virtual_marker(c, {.name = "MID", .donors = {"A"}, .offset = Eigen::Vector3d::Zero()});
  CHECK(v.clip.role(3) == point_role::virtual_marker);
  CHECK(v.clip.role(2) == point_role::angle);
}

TEST_CASE("point roles: C3D reads POINT:ANGLES and friends, keeps model outputs in their unit, writes them back") {
  // A file in metres with one marker and one angle: the marker becomes mm, the angle stays
  // in degrees, and both come back as they were.
  c3d::recording rec;
  rec.points = clip<double>({"LKNE", "LKneeAngles"}, 3, {100.0, 1});
  rec.points.set_role(1, point_role::angle);
  for (index_type r = 0; r < 3; ++r) {
    rec.points.set_position(r, 0, {1000.0 + double(r), 2000.0, 500.0}); // mm
    rec.points.set_position(r, 1, {10.0 + double(r), -5.0, 90.0});     // degrees
  }
  rec.labels = rec.points.marker_names();
  rec.descriptions.assign(2, "");
  rec.units = gapless::length_unit::metre;
  rec.groups.push_back({1, "POINT", "", false});
  rec.parameters.push_back(c3d::parameter::from_strings("POINT", "ANGLE_UNITS", {"deg"}));
  rec.parameters.back().group_id = 1;
  const auto bytes = c3d::write(rec);
  const auto back = c3d::read(bytes, "roles.c3d");
  REQUIRE(back.points.markers() == 2);
  CHECK(back.points.role(0) == point_role::marker);
  CHECK(back.points.role(1) == point_role::angle);
  CHECK(back.points.position(2, 0).x() == doctest::Approx(1002.0));
  CHECK(back.points.position(2, 1).x() == doctest::Approx(12.0));
  CHECK(back.points.position(2, 1).z() == doctest::Approx(90.0));
  CHECK(c3d::unit_of(back, point_role::angle) == "deg");
  CHECK(c3d::unit_of(back, point_role::marker) == "mm");
  const auto* angles = back.find_parameter("POINT", "ANGLES");
  REQUIRE(angles != nullptr);
  CHECK(angles->as_strings() == std::vector<std::string>{"LKneeAngles"});
  // A role changed in the clip is written back.
  auto changed = back;
  changed.points.set_role(1, point_role::moment);
  const auto again = c3d::read(c3d::write(changed), "roles2.c3d");
  CHECK(again.points.role(1) == point_role::moment);
}

TEST_CASE_TEMPLATE("point roles: fill, filters, relabel, floor and heading work on markers only", Real, float, double) {
  auto c = walker<Real>();
  for (index_type r = 100; r < 110; ++r) {
    c.set_gap(r, 2);
    c.set_gap(r, 3);
  }
  // Fill: the angle's gap is left alone and listed; named, it is filled.
  for (const auto& result : {fill::fill_gaps(c, fill::channelwise<gapless::interp::cubic_spline<Real>>{}),
                             fill::fill_gaps(c, fill::automatic{}), fill::fill_gaps(c, fill::pca{})}) {
    CHECK(result.report.left_alone == std::vector<std::string>{"LKneeAngles"});
    CHECK(result.clip.is_gap(105, 3));
    CHECK_FALSE(result.clip.is_gap(105, 2));
    CHECK(result.clip.roles() == c.roles());
    for (const auto& g : result.report.gaps) CHECK(g.marker != "LKneeAngles");
    CHECK(gapless::testing::valid_samples_unchanged(c, result.clip));
  }
  const auto named = fill::fill_gaps(c, fill::channelwise<gapless::interp::linear<Real>>{}, {.markers = {"LKneeAngles"}});
  CHECK_FALSE(named.clip.is_gap(105, 3));
  CHECK(named.report.left_alone.empty());
  // A model output is never a donor.
  CHECK_THROWS_AS((void)fill::fill_gaps(c, fill::pattern{.donor = "LKneeAngles"}), gapless::invalid_argument);

  // Filters copy model outputs as they are.
  const auto low = filter::filtfilt(c, filter::butterworth_lowpass<Real>(4, 6.0, 100.0));
  CHECK(low.report.left_alone == std::vector<std::string>{"LKneeAngles"});
  CHECK(low.clip.roles() == c.roles());
  for (index_type r = 0; r < c.frames(); ++r)
    if (!c.is_gap(r, 3)) CHECK((low.clip.position(r, 3).array() == c.position(r, 3).array()).all());
  const auto with_outputs = filter::filtfilt(c, filter::butterworth_lowpass<Real>(4, 6.0, 100.0), filter::padding::matlab{},
                                             {.model_outputs = true});
  CHECK(with_outputs.report.left_alone.empty());

  // Relabel never pairs a model output (it sits 700 mm below the toes, but its own jumps do
  // not matter to labels).
  auto jumpy = c;
  for (index_type r = 200; r < 260; ++r) jumpy.set_position(r, 3, jumpy.position(r, 0)); // an "angle" on a marker
  const auto relabelled = markers::repair_labels(jumpy);
  for (const auto& ch : relabelled.report.changes) {
    CHECK(ch.marker != "LKneeAngles");
    CHECK(ch.other != "LKneeAngles");
  }

  // Floor: from the feet, never from the angle's -260 "mm"; heading turns markers only.
  CHECK(geometry::floor_height(c) == doctest::Approx(40).epsilon(1e-3));
  const auto t = geometry::floor_and_heading(c, {}, geometry::heading_options{.angle_rad = std::numbers::pi / 2});
  const auto level = geometry::transformed(c, t);
  for (index_type r = 0; r < c.frames(); r += 37)
    if (!c.is_gap(r, 3)) CHECK((level.position(r, 3).array() == c.position(r, 3).array()).all());
  CHECK(geometry::floor_height(level) == doctest::Approx(0).scale(1).epsilon(1e-3));
  CHECK_THROWS_WITH_AS((void)geometry::floor_height(c, {.markers = {"LKneeAngles"}}), doctest::Contains("model output"),
                       gapless::invalid_argument);

  // Compare: model outputs have no error in mm.
  const auto report = gapless::metrics::compare(c, c);
  for (const auto& e : report.markers) CHECK(e.marker != "LKneeAngles");
}

TEST_CASE("point roles: no floor is estimated from markers that never touch it") {
  clip<double> upper({"LSHO", "RSHO", "LWRA"}, 50, {100.0, 1});
  for (index_type r = 0; r < 50; ++r) {
    upper.set_position(r, 0, {-180, 0, 1400});
    upper.set_position(r, 1, {180, 0, 1400});
    upper.set_position(r, 2, {-250, 100, 900 + double(r)});
  }
  CHECK_THROWS_WITH_AS((void)geometry::floor_height(upper), doctest::Contains("no foot marker"), gapless::invalid_argument);
  CHECK(geometry::floor_height(upper, {.markers = {"LWRA"}}) == doctest::Approx(900).epsilon(1e-2));
  CHECK(geometry::floor_height(upper, {.height_mm = -700.0}) == -700);
  CHECK(geometry::is_foot_marker("Daphnee:LHEE"));
  CHECK(geometry::is_foot_marker("R_FM1"));
  CHECK_FALSE(geometry::is_foot_marker("LWRA"));
}

TEST_CASE("point roles: the Plug-in-Gait recording") {
  if (!gapless::testing::have_real_data()) return;
  const auto rec = c3d::read(gapless::testing::real_data_dir() / "PiG_Motion-FlatFoot-Full.c3d");
  const auto& c = rec.points;
  const auto role_of = [&](const char* name) { return c.role(c.marker_index(name)); };
  CHECK(role_of("LAnkleAngles") == point_role::angle);
  CHECK(role_of("LAnkleForce") == point_role::force);
  CHECK(role_of("RKneeMoment") == point_role::moment);
  CHECK(role_of("LAnklePower") == point_role::power);
  CHECK(role_of("LHEE") == point_role::marker);
  index_type outputs = 0;
  for (index_type m = 0; m < c.markers(); ++m) outputs += !c.is_position(m);
  MESSAGE("PiG_Motion-FlatFoot-Full: " << c.markers() - outputs << " markers, " << outputs << " model outputs");
  CHECK(outputs > 20);

  // The automatic fill fills no model output (it used to fill 70 gaps, all of them in powers
  // and forces) and changes none of their samples.
  const auto filled = fill::fill_gaps(c, fill::automatic{}, {.max_gap_frames = 200});
  for (const auto& g : filled.report.gaps) CHECK(c.is_position(g.marker_index));
  for (index_type m = 0; m < c.markers(); ++m)
    if (!c.is_position(m))
      CHECK(std::memcmp(filled.clip.marker(m).eval().data(), c.marker(m).eval().data(), sizeof(double) * 3 * std::size_t(c.frames())) == 0);
  CHECK(gapless::testing::valid_samples_unchanged(c, filled.clip));
  // Relabel changes no model output (it once "removed RKneeMoment (sat on LShoulderMoment)").
  for (const auto& ch : markers::repair_labels(c).report.changes) {
    CHECK(c.is_position(ch.marker_index));
    CHECK(c.is_position(ch.other_index));
  }
  // The floor is where the feet are: a few mm above the lab's z = 0 (it once was −228 mm,
  // from an angle).
  const double floor = geometry::floor_height(c);
  MESSAGE("floor from the foot markers: " << floor << " mm");
  CHECK(floor > -20);
  CHECK(floor < 40);
  // Levelling and turning leave the angles as they were.
  const auto level = geometry::transformed(c, geometry::floor_and_heading(c, {}, geometry::heading_options{.angle_rad = 0.5}));
  const index_type ankle = c.marker_index("LAnkleAngles");
  for (index_type r = 0; r < c.frames(); r += 50)
    if (!c.is_gap(r, ankle)) CHECK((level.position(r, ankle).array() == c.position(r, ankle).array()).all());
}
