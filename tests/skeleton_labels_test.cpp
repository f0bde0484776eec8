// SPDX-License-Identifier: MIT
// Label swaps decided by inverse kinematics (skeleton::repair_labels): on the synthetic signer,
// the swaps `markers::repair_labels` misses because they start or end inside a gap are undone
// exactly; untouched real recordings come back unchanged; samples only move between labels.
#include <doctest/doctest.h>

#include <gapless/markers/relabel.hpp>
#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/labels.hpp>
#include <gapless/skeleton/template.hpp>

#include "c3d/c3d.hpp"
#include "synth/takes.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace sk = gapless::skeleton;
namespace markers = gapless::markers;
using gapless::clip;
using gapless::index_type;

namespace {

/// The body of the synthetic signer, calibrated once on seed 1's first raw take: the signer is
/// the same person in every take, and the IK root is free (heading and floor do not matter).
const sk::body<double>& signer() {
  static const sk::body<double> b = sk::calibrate(sk::templates::thesis_upper_body(), gapless::synth::session(1).front().raw).skeleton;
  return b;
}

/// `raw` with its recorded swaps undone: what a perfect relabelling gives.
clip<double> unswapped(const gapless::synth::take& t) {
  auto c = t.raw;
  for (const auto& s : t.swaps) {
    const auto a = c.marker_index(s.a), b = c.marker_index(s.b);
    for (index_type r = s.first; r <= s.last; ++r) {
      const clip<double>::point pa = c.position(r, a), pb = c.position(r, b);
      c.set_position(r, a, pb);
      c.set_position(r, b, pa);
    }
  }
  return c;
}

/// `c` in another precision.
template <class Real>
clip<Real> as(const clip<double>& c) {
  clip<Real> out(c.marker_names(), c.frames(), c.time());
  for (index_type r = 0; r < c.frames(); ++r)
    for (index_type m = 0; m < c.markers(); ++m) out.set_position(r, m, c.position(r, m).template cast<Real>());
  return out;
}

/// Every valid sample of `after` is a valid sample of `before` at the same row, bit for bit
/// (under some label), and the two hold the same number of valid samples per row.
template <class Real>
bool samples_only_moved(const clip<Real>& before, const clip<Real>& after) {
  for (index_type r = 0; r < before.frames(); ++r) {
    index_type valid_before = 0, valid_after = 0;
    for (index_type m = 0; m < before.markers(); ++m) {
      valid_before += before.is_gap(r, m) ? 0 : 1;
      if (after.is_gap(r, m)) continue;
      ++valid_after;
      bool found = false;
      for (index_type k = 0; k < before.markers() && !found; ++k) found = !before.is_gap(r, k) && before.position(r, k) == after.position(r, m);
      if (!found) return false;
    }
    if (valid_before != valid_after) return false;
  }
  return true;
}

std::string describe(const markers::relabel_report& report) {
  std::string s;
  for (const auto& ch : report.changes)
    s += " " + ch.marker + "/" + ch.other + " " + std::to_string(ch.begin) + "-" + std::to_string(ch.end);
  return s.empty() ? " none" : s;
}

} // namespace

TEST_CASE("synthetic signer, seeds 1-5: swaps undone exactly by repair_labels alone and followed by the IK repair") {
  int swaps = 0, continuity = 0, with_ik = 0;
  // Under the sanitizers two seeds (every check per take); the counts over five are release's.
  const std::uint64_t seeds = gapless::testing::sanitized ? 2 : 5;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    int seed_swaps = 0, seed_continuity = 0, seed_ik = 0;
    for (const auto& t : gapless::synth::session(seed)) {
      CAPTURE(t.name);
      const auto expected = unswapped(t);
      const auto first = markers::repair_labels(t.raw);
      const auto second = sk::repair_labels(signer(), first.clip);
      CHECK(samples_only_moved(t.raw, second.clip));
      const bool a = gapless::testing::same_bits(first.clip, expected), b = gapless::testing::same_bits(second.clip, expected);
      seed_swaps += int(t.swaps.size());
      seed_continuity += a ? int(t.swaps.size()) : 0;
      seed_ik += b ? int(t.swaps.size()) : 0;
      if (!b)
        MESSAGE("seed " << seed << " " << t.name << ": swap " << t.swaps.front().a << "/" << t.swaps.front().b << " rows "
                        << t.swaps.front().first << "-" << t.swaps.front().last + 1 << " not undone; repair_labels:"
                        << describe(first.report) << "; IK:" << describe(second.report));
      // Where the continuity repair was already right, the IK repair changes nothing.
      if (a) CHECK(second.report.changes.empty());
    }
    std::printf("seed %d: %d swaps, undone exactly by repair_labels %d, followed by the IK repair %d\n", int(seed), seed_swaps,
                seed_continuity, seed_ik);
    swaps += seed_swaps;
    continuity += seed_continuity;
    with_ik += seed_ik;
  }
  std::printf("seeds 1-%d: %d swaps, undone exactly by repair_labels %d, followed by the IK repair %d\n", int(seeds), swaps, continuity, with_ik);
  if (gapless::testing::sanitized) return;
  CHECK(swaps == 65);
  CHECK(continuity == 51);
  CHECK(with_ik >= 63); // 64 measured; the miss is a swap of one frame (shorter than min_frames)
}

TEST_CASE_TEMPLATE("the IK repair leaves a take without swaps unchanged, in float and double", Real, float, double) {
  const auto t = gapless::synth::perform({"mother", "pretty"}, 3);
  const auto b = sk::calibrate(sk::templates::thesis_upper_body(), as<Real>(t.truth)).skeleton;
  // The clean take, and the raw one with its swap undone (gaps, jitter, spikes, floor and heading).
  for (const auto& c : {as<Real>(t.truth), as<Real>(unswapped(t))}) {
    const auto out = sk::repair_labels(b, c);
    CHECK(out.report.changes.empty());
    CHECK(gapless::testing::same_bits(out.clip, c));
  }
  // The raw take: its swap undone, samples only moved.
  const auto raw = as<Real>(t.raw);
  const auto out = sk::repair_labels(b, markers::repair_labels(raw).clip);
  CHECK(samples_only_moved(raw, out.clip));
  CHECK(gapless::testing::same_bits(out.clip, as<Real>(unswapped(t))));
}

TEST_CASE("a label carrying another marker's trajectory while that marker is missing moves to the right label") {
  const auto t = gapless::synth::perform({"mother", "pretty"}, 3);
  auto c = unswapped(t);
  const auto idx = c.marker_index("RIDX3"), mdl = c.marker_index("RMDL3");
  // From rows where both are seen, RMDL3's label carries RIDX3's trajectory over 30 rows
  // while RIDX3's label is missing (RMDL3's own trajectory lost): no pair of seen labels to swap.
  index_type begin = 150;
  while (c.is_gap(begin, idx) || c.is_gap(begin + 29, idx) || c.is_gap(begin, mdl) || c.is_gap(begin + 29, mdl)) ++begin;
  auto broken = c;
  for (index_type r = begin; r < begin + 30; ++r) {
    broken.set_position(r, mdl, c.position(r, idx));
    broken.set_gap(r, idx);
  }
  auto expected = broken; // the right labelling of what was recorded: RIDX3 there, RMDL3 missing
  for (index_type r = begin; r < begin + 30; ++r) {
    expected.set_position(r, idx, broken.position(r, mdl));
    expected.set_gap(r, mdl);
  }
  const auto out = sk::repair_labels(signer(), broken);
  REQUIRE(out.report.changes.size() == 1);
  const auto& ch = out.report.changes.front();
  CHECK(ch.what == markers::label_change::kind::swap);
  CHECK(((ch.marker == "RIDX3" && ch.other == "RMDL3") || (ch.marker == "RMDL3" && ch.other == "RIDX3")));
  CHECK(samples_only_moved(broken, out.clip));
  CHECK(gapless::testing::same_bits(out.clip, expected));
}

TEST_CASE("the IK repair's errors name what is wrong") {
  const auto& b = signer();
  const clip<double> tiny({"C7", "T10", "CLAV"}, 10);
  CHECK_THROWS_WITH_AS(sk::repair_labels(b, tiny), doctest::Contains("the take has no marker STRN, RBAK, LSHO"), gapless::invalid_argument);
  sk::ik_relabel_options no_margin;
  no_margin.margin = 0;
  CHECK_THROWS_WITH_AS(sk::repair_labels(b, gapless::synth::perform({"mother"}, 3).raw, no_margin),
                       doctest::Contains("margin and accept_mm > 0"), gapless::invalid_argument);
}

TEST_CASE("untouched real recordings: the IK repair changes nothing") {
  if (!gapless::testing::have_real_data()) return;
  struct recording {
    const char* file = "";
    const char* template_name = "";
  };
  for (const recording r : {recording{"M1_02_v2_gest1_sample0.c3d", "full-body-fingers-83"}, recording{"PiG_Motion-FlatFoot-Full.c3d", "plug-in-gait"},
                            recording{"kinematics_tennis_serve.c3d", "plug-in-gait"}, recording{"test1.c3d", "plug-in-gait"}}) {
    const std::string file = r.file;
    CAPTURE(file);
    // Under the sanitizers the two smaller takes (the 83-marker and the 1092-frame ones take minutes there).
    if (gapless::testing::sanitized && (file.starts_with("M1_02") || file.starts_with("kinematics"))) continue;
    const auto take = gapless::c3d::read(gapless::testing::real_data_dir() / r.file).points;
    // A quicker calibration than the default (100 sampled rows, 10 rounds, and the first
    // reference row without calibrate's search for a better one): its residuals are larger,
    // which makes the check harder, not easier.
    sk::calibration_options quick;
    quick.max_frames = 100;
    quick.refinement_rounds = 10;
    quick.reference_row = 0;
    const auto b = sk::calibrate(sk::templates::by_name(r.template_name), take, quick).skeleton;
    // As the IK repair is meant to run: after the continuity repair (which changes nothing
    // here but the tennis serve's one real jump, LWRA on LWRB at one row).
    const auto c = markers::repair_labels(take).clip;
    const auto out = sk::repair_labels(b, c);
    MESSAGE(std::string(r.file) << ": IK repair changes:" << describe(out.report));
    CHECK(out.report.changes.empty());
    CHECK(gapless::testing::same_bits(out.clip, c));
  }
}
