// SPDX-License-Identifier: MIT
// The kinematic fill (fill/kinematic.hpp) on the synthetic signer, whose markers ride rigidly
// on a kinematic model: six of a hand's eight markers are rebuilt from the skeleton better than
// by the methods that relate markers to markers; valid samples stay bit-identical; a gap whose
// segment chain no seen marker decides is declined; inside `automatic` the candidate sees every
// marker of the take with the trial cuts, so a marker cut for a trial is never seen, and auto
// with it is never worse than without it.
#include <doctest/doctest.h>

#include <gapless/fill/auto.hpp>
#include <gapless/fill/kinematic.hpp>
#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/template.hpp>

#include "synth/takes.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace fill = gapless::fill;
namespace sk = gapless::skeleton;
using gapless::clip;
using gapless::index_type;

namespace {

/// The signer's clean "mother pretty" take (seed 3), in Real.
template <class Real>
const clip<Real>& clean_take() {
  static const clip<Real> c = [] {
    const auto t = gapless::synth::perform({"mother", "pretty"}, 3);
    std::vector<std::string> names;
    for (index_type m = 0; m < t.truth.markers(); ++m) names.push_back(t.truth.marker_name(m));
    return clip<Real>(names, t.truth.data().template cast<Real>(), t.truth.time());
  }();
  return c;
}

template <class Real>
const sk::body<Real>& signer_body() {
  static const sk::body<Real> b = sk::calibrate(sk::templates::thesis_upper_body(), clean_take<Real>()).skeleton;
  return b;
}

/// The markers the template puts on `segment`.
std::vector<std::string> segment_markers(const std::string& segment) {
  for (const auto& s : sk::templates::thesis_upper_body().segments)
    if (s.name == segment) return s.markers;
  FAIL("no segment " << segment);
  return {};
}

/// `c` with `names` cut over rows [begin, end).
template <class Real>
clip<Real> cut(const clip<Real>& c, const std::vector<std::string>& names, index_type begin, index_type end) {
  clip<Real> out = c;
  for (const auto& n : names)
    for (index_type r = begin; r < end; ++r) out.set_gap(r, out.marker_index(n));
  return out;
}

/// Mean 3-D error of marker `name` of `filled` against `truth` over rows [begin, end); NaN
/// when a row is still a gap.
template <class Real>
double mean_error(const clip<Real>& filled, const clip<Real>& truth, const std::string& name, index_type begin, index_type end) {
  const index_type m = truth.marker_index(name);
  double sum = 0;
  for (index_type r = begin; r < end; ++r) {
    if (filled.is_gap(r, m)) return std::nan("");
    sum += double((filled.position(r, m) - truth.position(r, m)).norm());
  }
  return sum / double(end - begin);
}

/// A window of `length` rows where the right hand's fingers curl the most (the distance from
/// the back of the hand to the finger tips changes most), away from the ends: there the tips
/// do not move rigidly with the hand.
template <class Real>
index_type busy_start(const clip<Real>& c, index_type length) {
  const index_type hand = c.marker_index("RHAND");
  index_type best = 20;
  double best_change = -1;
  for (index_type b = 20; b + length + 20 < c.frames(); b += 5) {
    double change = 0;
    for (const char* tip : {"RIDX3", "RMDL3", "RRNG3", "RPNK3"}) {
      const index_type t = c.marker_index(tip);
      double lo = 1e300, hi = -1e300;
      for (index_type r = b; r < b + length; ++r) {
        const double d = double((c.position(r, t) - c.position(r, hand)).norm());
        lo = std::min(lo, d), hi = std::max(hi, d);
      }
      change += hi - lo;
    }
    if (change > best_change) best_change = change, best = b;
  }
  return best;
}

template <class Real>
double tolerance_mm() {
  return 3.0;
}

} // namespace

// The thesis-41 hand seen only through its finger tips (one marker per finger on a hinge) is
// not decided while the fingers curl, so the kinematic fill declines it (next test case); with
// two of its eight markers left it is, and there the other six are rebuilt better than by the
// methods that relate markers to markers, which follow the curling tips.
TEST_CASE_TEMPLATE("kinematic fill rebuilds most of a segment's markers better than auto without it", Real, float, double) {
  const auto& truth = clean_take<Real>();
  const fill::kinematic<Real> method{signer_body<Real>()};
  // 0.4 s from row 360, where the fingers curl (the tips move 58 mm relative to the back of the
  // hand) and the two hand markers left, with the tips, decide the hand.
  const index_type begin = 360, end = begin + 40;
  for (const char* segment : {"RightHand"}) {
    std::vector<std::string> names;
    for (const auto& n : segment_markers(segment))
      if (n != "RWRA" && n != "RTHM1") names.push_back(n);
    const auto raw = cut(truth, names, begin, end);
    fill::fill_options o;
    o.markers = names;
    const auto kin = fill::fill_gaps(raw, method, o);
    const auto plain = fill::fill_gaps(raw, fill::automatic{}, o);
    const auto with = fill::fill_gaps(raw, fill::automatic{}.with(method), o);
    CHECK(gapless::testing::valid_samples_unchanged(raw, kin.clip));
    CHECK(gapless::testing::valid_samples_unchanged(raw, with.clip));
    double sum_kin = 0, sum_plain = 0;
    for (const auto& n : names) {
      const double e_kin = mean_error(kin.clip, truth, n, begin, end), e_plain = mean_error(plain.clip, truth, n, begin, end),
                   e_with = mean_error(with.clip, truth, n, begin, end);
      std::printf("%s %-6s %-6s kinematic %7.3f  auto %8.3f  auto+kinematic %7.3f mm\n", segment, n.c_str(),
                  std::is_same_v<Real, float> ? "float" : "double", e_kin, e_plain, e_with);
      CHECK_MESSAGE(e_kin < tolerance_mm<Real>(), n);
      // Inside auto the candidate is scored on the trials near the gap, where the hand is not
      // always decided: it must never make auto worse.
      CHECK_MESSAGE(e_with <= 1.05 * e_plain, n);
      sum_kin += e_kin, sum_plain += e_plain;
    }
    CHECK_MESSAGE(sum_kin < 0.6 * sum_plain, segment);
  }
}

TEST_CASE_TEMPLATE("kinematic fill declines a gap that no seen marker decides, and markers not on the skeleton", Real, float,
                   double) {
  const auto& truth = clean_take<Real>();
  const fill::kinematic<Real> method{signer_body<Real>()};
  const index_type begin = busy_start(truth, 30), end = begin + 30;
  SUBCASE("a whole hand seen through its curling finger tips") {
    const auto names = segment_markers("RightHand");
    const auto raw = cut(truth, names, begin, end); // the window where the tips curl most
    fill::fill_options o;
    o.markers = names;
    const auto result = fill::fill_gaps(raw, method, o);
    index_type declined = 0;
    for (const auto& g : result.report.gaps) declined += g.outcome == fill::gap_outcome::method_declined ? 1 : 0;
    CHECK(declined >= 4);
    CHECK(gapless::testing::valid_samples_unchanged(raw, result.clip));
  }
  SUBCASE("a finger whose only marker is missing") {
    const auto raw = cut(truth, {"RIDX3"}, begin, end);
    const auto result = fill::fill_gaps(raw, method);
    REQUIRE(result.report.gaps.size() == 1);
    CHECK(result.report.gaps[0].outcome == fill::gap_outcome::method_declined);
    CHECK(result.report.gaps[0].note.find("do not decide") != std::string::npos);
    CHECK(gapless::testing::same_bits(raw, result.clip));
  }
  SUBCASE("the head and the jaw missing") {
    const auto raw = cut(truth, {"LFHD", "RFHD", "BHD", "JAW"}, begin, end);
    const auto result = fill::fill_gaps(raw, method);
    CHECK(result.report.gaps.size() == 4);
    for (const auto& g : result.report.gaps) CHECK_MESSAGE(g.outcome == fill::gap_outcome::method_declined, g.marker);
    CHECK(gapless::testing::same_bits(raw, result.clip));
  }
  SUBCASE("a marker the skeleton does not have") {
    auto names = std::vector<std::string>{};
    for (index_type m = 0; m < truth.markers(); ++m) names.push_back(truth.marker_name(m));
    names.push_back("EXTRA");
    typename clip<Real>::matrix data(truth.frames(), 3 * (truth.markers() + 1));
    data << truth.data(), truth.data().middleCols(0, 3);
    clip<Real> raw(names, data, truth.time());
    for (index_type r = begin; r < end; ++r) raw.set_gap(r, truth.markers());
    const auto result = fill::fill_gaps(raw, method);
    REQUIRE(result.report.gaps.size() == 1);
    CHECK(result.report.gaps[0].outcome == fill::gap_outcome::method_declined);
    CHECK(result.report.gaps[0].note.find("not a marker of skeleton") != std::string::npos);
  }
}

namespace {

/// A candidate that reads every marker like `kinematic` and checks what it is shown: every
/// marker of the take, the marker to fill cut over the gap it is asked for, and every marker
/// that is missing during the real gap cut over every trial gap. It predicts the marker's
/// last position before the gap.
struct spy {
  static constexpr const char* name = "spy";
  static constexpr bool reads_every_marker = true;
  std::vector<std::string>* co_missing = nullptr; ///< the markers cut with the real gap
  int* calls = nullptr;
  bool* fair = nullptr;
  index_type take_markers = 0;
};

std::function<std::optional<fill::prediction<double>>(index_type, const gapless::gap&, const fill::gap_rows&)>
predictor(const clip<double>& c, const spy& s, const fill::fill_options& = {}) {
  return [&c, s](index_type m, const gapless::gap& g, const fill::gap_rows& rows) -> std::optional<fill::prediction<double>> {
    ++*s.calls;
    if (c.markers() != s.take_markers) *s.fair = false;
    for (index_type r = g.begin; r < g.end; ++r) {
      if (!c.is_gap(r, m)) *s.fair = false;
      for (const auto& n : *s.co_missing)
        if (!c.is_gap(r, c.marker_index(n))) *s.fair = false;
    }
    fill::prediction<double> p;
    for (index_type r = rows.lo; r <= rows.hi; ++r) p.positions.push_back(c.position(std::max<index_type>(rows.lo, 0), m));
    if (c.is_gap(rows.lo, m)) return std::nullopt;
    return p;
  };
}

} // namespace

TEST_CASE("inside automatic, a candidate that reads every marker sees the trial cuts: no cut marker is seen") {
  const auto& truth = clean_take<double>();
  const index_type begin = busy_start(truth, 30), end = begin + 30;
  std::vector<std::string> co_missing{"RWRB", "RHAND", "LFHD"}; // LFHD is far: not among RWRA's nearest 15
  auto names = co_missing;
  names.insert(names.begin(), "RWRA");
  const auto raw = cut(truth, names, begin, end);
  int calls = 0;
  bool fair = true;
  fill::fill_options o;
  o.markers = {"RWRA"};
  const auto result =
      fill::fill_gaps(raw, fill::automatic{}.with(spy{&co_missing, &calls, &fair, truth.markers()}), o);
  CHECK(calls >= 4); // four trials (and the real gap when it is among the best)
  CHECK(fair);
  REQUIRE(result.report.gaps.size() == 1);
  CHECK(result.report.gaps[0].trial_gaps == 4);
}

TEST_CASE("the kinematic candidate inside automatic is scored on trials with the real gap's missing markers cut") {
  // Six of the hand's eight markers are missing over the real gap: in every trial the other
  // five are cut too, and where they leave the hand undecided the candidate declines a fair
  // trial and is out. Either way auto with it is never worse than auto without it.
  const auto& truth = clean_take<double>();
  const fill::kinematic<double> method{signer_body<double>()};
  const index_type begin = 360, end = begin + 40; // as in the first test case
  std::vector<std::string> names;
  for (const auto& n : segment_markers("RightHand"))
    if (n != "RWRA" && n != "RTHM1") names.push_back(n);
  const auto raw = cut(truth, names, begin, end);
  fill::fill_options o;
  o.markers = {"RIDX1"};
  const auto with = fill::fill_gaps(raw, fill::automatic{}.with(method), o);
  const auto plain = fill::fill_gaps(raw, fill::automatic{}, o);
  REQUIRE(with.report.gaps.size() == 1);
  const auto& g = with.report.gaps[0];
  REQUIRE(g.outcome == fill::gap_outcome::filled);
  CHECK(g.trial_gaps == 4);
  CHECK(mean_error(with.clip, truth, "RIDX1", begin, end) <= 1.05 * mean_error(plain.clip, truth, "RIDX1", begin, end));
  CHECK(gapless::testing::valid_samples_unchanged(raw, with.clip));
}
