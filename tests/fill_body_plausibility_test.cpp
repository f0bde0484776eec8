// SPDX-License-Identifier: MIT
// Fills checked against a calibrated body (fill/body_plausibility.hpp), on the synthetic
// signer's clean take with the thesis-41 template: the true path passes, a fill that leaves
// the hand (a wrist marker 150 mm off) or stretches the arm fails with the numbers, a fill
// kept on request is flagged, valid samples never move; float and double.
#include <doctest/doctest.h>

#include <gapless/fill/body_plausibility.hpp>
#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/template.hpp>

#include "synth/takes.hpp"

#include <string>

using gapless::index_type;
namespace fill = gapless::fill;
namespace sk = gapless::skeleton;

namespace {

template <class Real>
gapless::clip<Real> as(const gapless::clip<double>& c) {
  return {c.marker_names(), c.data().cast<Real>(), c.time()};
}

template <class Real>
struct setting {
  gapless::clip<Real> truth = as<Real>(gapless::synth::perform({"mother", "pretty"}, 3).truth);
  sk::body<Real> body = sk::calibrate(sk::templates::thesis_upper_body(), truth).skeleton;
};

/// A fill of rows [100, 140) of `marker` by its true path moved by `shift` (mm).
template <class Real>
fill::fill_result<Real> shifted_fill(const gapless::clip<Real>& truth, gapless::clip<Real>& raw, const std::string& marker,
                                     const Eigen::Matrix<Real, 3, 1>& shift) {
  const index_type m = truth.marker_index(marker), begin = 100, end = 140;
  raw = truth;
  for (index_type r = begin; r < end; ++r) raw.set_gap(r, m);
  fill::fill_result<Real> result{raw, {"by hand", {}}};
  for (index_type r = begin; r < end; ++r) result.clip.set_position(r, m, truth.position(r, m) + shift);
  result.report.gaps.push_back({marker, m, gapless::gap{begin, end, gapless::gap_kind::interior}, fill::gap_outcome::filled});
  return result;
}

} // namespace

TEST_CASE_TEMPLATE("a fill checked against the body: the true path passes, one leaving the hand fails with the numbers", Real, float,
                   double) {
  const setting<Real> s;
  gapless::clip<Real> raw;
  auto good = shifted_fill(s.truth, raw, "RWRA", Eigen::Matrix<Real, 3, 1>(Real(3), Real(-2), Real(4))); // skin: a few mm
  fill::check_against_body(s.body, raw, good);
  CHECK(good.report.gaps[0].outcome == fill::gap_outcome::filled);
  CHECK(good.report.gaps[0].implausibility.empty());

  auto off = shifted_fill(s.truth, raw, "RWRA", Eigen::Matrix<Real, 3, 1>(Real(150), Real(0), Real(0)));
  const auto before = off.clip;
  fill::check_against_body(s.body, raw, off);
  const auto& g = off.report.gaps[0];
  CHECK(g.outcome == fill::gap_outcome::implausible);
  CHECK(g.implausibility.find("mm from ") != std::string::npos);
  CHECK(g.implausibility.find("at frame " + std::to_string(raw.frame_number(100)) + "; the skeleton 'thesis-41' allows 60 mm") !=
        std::string::npos);
  MESSAGE(g.implausibility);
  // Left a gap; every other sample as it was.
  const index_type m = raw.marker_index("RWRA");
  for (index_type r = 100; r < 140; ++r) CHECK(off.clip.is_gap(r, m));
  for (index_type r = 0; r < raw.frames(); ++r)
    for (index_type j = 0; j < raw.markers(); ++j)
      if (j != m || r < 100 || r >= 140) CHECK(off.clip.data().row(r).segment(3 * j, 3) == before.data().row(r).segment(3 * j, 3));

  // Kept on request, flagged.
  auto kept = shifted_fill(s.truth, raw, "RWRA", Eigen::Matrix<Real, 3, 1>(Real(150), Real(0), Real(0)));
  fill::check_against_body(s.body, raw, kept, {.keep_implausible = true});
  CHECK(kept.report.gaps[0].outcome == fill::gap_outcome::filled);
  CHECK(!kept.report.gaps[0].implausibility.empty());
  CHECK(kept.clip.position(120, m) == s.truth.position(120, m) + Eigen::Matrix<Real, 3, 1>(Real(150), Real(0), Real(0)));
}

TEST_CASE_TEMPLATE("a fill checked against the body: an elbow marker farther from the shoulder than the upper arm reaches", Real, float,
                   double) {
  const setting<Real> s;
  gapless::clip<Real> raw;
  // The elbow marker rides on the upper arm, whose markers sit around the shoulder on the
  // thorax: pushed 200 mm down, the arm would have to stretch.
  auto stretched = shifted_fill(s.truth, raw, "RELB", Eigen::Matrix<Real, 3, 1>(Real(0), Real(0), Real(-200)));
  fill::check_against_body(s.body, raw, stretched);
  CHECK(stretched.report.gaps[0].outcome == fill::gap_outcome::implausible);
  MESSAGE(stretched.report.gaps[0].implausibility);
  // A marker the body does not know is not checked.
  auto other = stretched;
  other.report.gaps[0].outcome = fill::gap_outcome::filled;
  other.report.gaps[0].implausibility.clear();
  auto b = s.body;
  for (auto& mk : b.markers)
    if (mk.name == "RELB") mk.name = "NOT_IN_THE_TAKE";
  fill::check_against_body(b, raw, other);
  CHECK(other.report.gaps[0].outcome == fill::gap_outcome::filled);
  CHECK_THROWS_WITH_AS(fill::check_against_body(s.body, raw, other, {.slack_mm = -1}), doctest::Contains("slack_mm = -1"),
                       gapless::invalid_argument);
}
