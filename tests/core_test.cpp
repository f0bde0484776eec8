// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <gapless/core.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

using gapless::axis;
using gapless::clip;
using gapless::gap_kind;
using Index = gapless::index_type;

namespace {
template <class Real>
clip<Real> ramp_clip(Index frames, std::vector<std::string> names) {
  clip<Real> c(std::move(names), frames, {100.0, 11});
  for (Index m = 0; m < c.markers(); ++m)
    for (Index r = 0; r < frames; ++r)
      c.set_position(r, m, {Real(r), Real(10 * m), Real(r + m)});
  return c;
}
} // namespace

TEST_CASE_TEMPLATE("clip: shape, metadata and views", Real, float, double) {
  auto c = ramp_clip<Real>(20, {"LFIN", "RFIN", "CLAV"});
  CHECK(c.frames() == 20);
  CHECK(c.markers() == 3);
  CHECK(c.rate() == 100.0);
  CHECK(c.first_frame() == 11);
  CHECK(c.frame_number(4) == 15);
  CHECK(c.marker_index("RFIN") == 1);
  CHECK_FALSE(c.find_marker("T10").has_value());

  // Views alias the storage: writing through a view changes the clip.
  c.channel(1, axis::y)(3) = Real(-7);
  CHECK(c.position(3, 1).y() == Real(-7));
  c.marker("CLAV")(0, 2) = Real(42);
  CHECK(c.data()(0, 8) == Real(42));
  CHECK(c.channel_span(2, axis::z)[0] == Real(42));
  CHECK(c.channel_span(2, axis::z).data() == c.data().col(8).data());
  CHECK(c.frame_range(5, 8).rows() == 3);
  CHECK(c.frame_range(5, 8)(0, 0) == Real(5));
}

TEST_CASE_TEMPLATE("clip: bad input names what was wrong", Real, float, double) {
  auto c = ramp_clip<Real>(5, {"A", "B"});
  CHECK_THROWS_WITH_AS(c.marker_index("T10"), doctest::Contains("no marker named \"T10\""), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS(c.marker_index("T10"), doctest::Contains("A, B"), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((clip<Real>({"A", "B", "A"}, 3)), doctest::Contains("\"A\" is used twice"),
                       gapless::invalid_argument);
  CHECK_THROWS_AS(c.frame_range(3, 9), gapless::invalid_argument);
  CHECK_THROWS_AS(c.position(5, 0), gapless::invalid_argument);
  CHECK_THROWS_AS(c.marker(2), gapless::invalid_argument);
  CHECK_THROWS_WITH_AS((clip<Real>({"A"}, 3, {0.0, 1})), doctest::Contains("rate 0"), gapless::invalid_argument);
  CHECK_THROWS_AS(c.rename_marker(0, "B"), gapless::invalid_argument);
  c.rename_marker(0, "C");
  CHECK(c.marker_index("C") == 0);
  CHECK_FALSE(c.find_marker("A"));
}

TEST_CASE_TEMPLATE("clip: sub-clip, select markers, append frames", Real, float, double) {
  const auto c = ramp_clip<Real>(10, {"A", "B", "C"});
  const auto s = c.sub_clip(4, 7);
  CHECK(s.frames() == 3);
  CHECK(s.first_frame() == c.first_frame() + 4);
  CHECK(s.position(0, 2) == c.position(4, 2));

  const auto picked = c.select_markers({"C", "A"});
  CHECK(picked.marker_names() == std::vector<std::string>{"C", "A"});
  CHECK(picked.position(3, 0) == c.position(3, 2));
  CHECK_THROWS_AS(c.select_markers({"Z"}), gapless::invalid_argument);

  auto joined = c.sub_clip(0, 5);
  auto tail = c.sub_clip(5, 10).select_markers({"B", "C", "A"}); // other order: matched by name
  joined.append_frames(tail);
  CHECK(joined == c.sub_clip(0, 10));
  CHECK_THROWS_AS(joined.append_frames(c.select_markers({"A"})), gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("find_gaps: half-open runs and their kinds", Real, float, double) {
  auto c = ramp_clip<Real>(12, {"A", "B", "C"});
  for (Index r : {0, 1, 5, 6, 7, 11}) c.set_gap(r, 0);
  const auto gaps = gapless::find_gaps(c, 0);
  REQUIRE(gaps.size() == 3);
  CHECK(gaps[0] == gapless::gap{0, 2, gap_kind::leading});
  CHECK(gaps[1] == gapless::gap{5, 8, gap_kind::interior});
  CHECK(gaps[2] == gapless::gap{11, 12, gap_kind::trailing});

  // One NaN coordinate makes the marker-frame a gap.
  c.data()(3, 3 + 2) = std::numeric_limits<Real>::quiet_NaN();
  CHECK(c.is_gap(3, 1));
  CHECK(gapless::find_gaps(c, 1) == std::vector<gapless::gap>{{3, 4, gap_kind::interior}});

  for (Index r = 0; r < 12; ++r) c.set_gap(r, 2);
  CHECK(gapless::find_gaps(c, 2) == std::vector<gapless::gap>{{0, 12, gap_kind::whole}});

  const auto report = gapless::report_gaps(c);
  REQUIRE(report.markers.size() == 3);
  CHECK(report.markers[0].gaps == 3);
  CHECK(report.markers[0].interior_gaps == 1);
  CHECK(report.markers[0].missing_frames == 6);
  CHECK(report.markers[0].longest_gap == 3);
  CHECK(report.markers[0].valid_frames == 6);
  CHECK(report.markers[2].missing_frames == 12);
  CHECK(report.total_missing() == 19);
  CHECK(report.missing_fraction() == doctest::Approx(19.0 / 36.0));

  const std::vector<Real> channel{Real(1), std::numeric_limits<Real>::quiet_NaN(), Real(3)};
  CHECK(gapless::find_gaps(std::span<const Real>(channel)) == std::vector<gapless::gap>{{1, 2, gap_kind::interior}});
}

TEST_CASE("units") {
  CHECK(gapless::parse_length_unit("mm") == gapless::length_unit::millimetre);
  CHECK(gapless::parse_length_unit(" m  ") == gapless::length_unit::metre);
  CHECK(gapless::parse_length_unit("CM") == gapless::length_unit::centimetre);
  CHECK(gapless::millimetres_per(gapless::length_unit::metre) == 1000.0);
  CHECK_THROWS_WITH_AS(gapless::parse_length_unit("furlong"), doctest::Contains("furlong"), gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("mean_distance and nearest_markers", Real, float, double) {
  gapless::clip<Real> c({"A", "B", "C", "D"}, 10, {100.0, 1});
  for (gapless::index_type r = 0; r < 10; ++r) {
    c.set_position(r, 0, {Real(r), 0, 0});
    c.set_position(r, 1, {Real(r), Real(3), Real(4)});  // 5 mm from A
    c.set_position(r, 2, {Real(r) + Real(r), 0, 0});     // r mm from A: mean 4.5
    c.set_gap(r, 3);                                      // never seen
  }
  c.set_gap(0, 1);
  CHECK(*gapless::mean_distance(c, 0, 1) == doctest::Approx(5.0));
  CHECK(*gapless::mean_distance(c, 0, 2) == doctest::Approx(4.5));
  CHECK(*gapless::mean_distance(c, 0, 2, 3) == doctest::Approx((0.0 + 3 + 6 + 9) / 4));
  CHECK(!gapless::mean_distance(c, 0, 3).has_value());
  CHECK(gapless::nearest_markers(c, 0) == std::vector<gapless::index_type>{2, 1});
}

TEST_CASE("validated blend: ranking, choice, weights and the mean") {
  using gapless::blend_member;
  const std::vector<double> mse{4.0, 1.0, std::numeric_limits<double>::infinity(), 1.0, 2.0};
  std::vector<std::size_t> asked;
  const auto all_make = [&](std::size_t k) { return asked.push_back(k), true; };
  SUBCASE("the best `combine` by error, ties in list order, failed trials out") {
    const auto chosen = gapless::choose_blend(mse.size(), mse, 3, 0.0, all_make);
    REQUIRE(chosen.size() == 3);
    CHECK(chosen[0].candidate == 1);
    CHECK(chosen[1].candidate == 3);
    CHECK(chosen[2].candidate == 4);
    CHECK(asked == std::vector<std::size_t>{1, 3, 4}); // only the chosen are made
    // weights ∝ 1 / mse, summing to 1: 1 : 1 : 0.5
    CHECK(chosen[0].weight == doctest::Approx(0.4));
    CHECK(chosen[1].weight == doctest::Approx(0.4));
    CHECK(chosen[2].weight == doctest::Approx(0.2));
    CHECK(chosen[2].mean_squared_error == 2.0);
  }
  SUBCASE("a candidate that cannot make its result hands its place to the next") {
    const auto chosen = gapless::choose_blend(mse.size(), mse, 2, 0.0, [&](std::size_t k) { return k != 1; });
    REQUIRE(chosen.size() == 2);
    CHECK(chosen[0].candidate == 3);
    CHECK(chosen[1].candidate == 4);
  }
  SUBCASE("the floor keeps an exact candidate from taking all the weight") {
    const std::vector<double> exact{0.0, 1e-6};
    const auto chosen = gapless::choose_blend(2, exact, 2, 1e-6, all_make);
    REQUIRE(chosen.size() == 2);
    CHECK(chosen[0].weight == doctest::Approx(2.0 / 3.0));
  }
  SUBCASE("without evidence: the first in list order that makes it, alone") {
    const auto chosen = gapless::choose_blend(5, {}, 3, 1e-6, [&](std::size_t k) { return k >= 2; });
    REQUIRE(chosen.size() == 1);
    CHECK(chosen[0].candidate == 2);
    CHECK(chosen[0].weight == 1.0);
    CHECK(gapless::choose_blend(5, {}, 3, 1e-6, [](std::size_t) { return false; }).empty());
  }
  SUBCASE("nothing finite: nothing chosen") {
    const std::vector<double> failed(3, std::numeric_limits<double>::infinity());
    CHECK(gapless::choose_blend(3, failed, 2, 0.0, all_make).empty());
  }
  SUBCASE("the mean skips a member's undefined value and renormalises") {
    const std::vector<blend_member> members{{0, 1.0, 0.5}, {1, 1.0, 0.25}, {2, 2.0, 0.25}};
    const double values[] = {1.0, std::numeric_limits<double>::quiet_NaN(), 4.0};
    CHECK(gapless::blended_value(members, [&](std::size_t i) { return values[i]; }) == doctest::Approx(2.0)); // (0.5 + 1) / 0.75
    const double none[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()};
    CHECK(std::isnan(gapless::blended_value(members, [&](std::size_t i) { return none[i]; })));
  }
  SUBCASE("for_each_candidate visits a tuple in order") {
    std::string seen;
    gapless::for_each_candidate(std::tuple{1, 'b', std::string("c")}, [&](std::size_t k, const auto& v) {
      seen += std::to_string(k);
      if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::string>) seen += v;
    });
    CHECK(seen == "012c");
  }
}
