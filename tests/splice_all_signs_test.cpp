// SPDX-License-Identifier: MIT
// Every sign of a take of many signs (`splice::find_all_signs`): isolated takes of the
// synthetic signer joined end to end (rests between the signs), sentences of signs flowing
// into each other (the truth from `synth::perform`'s parts), one-sign takes (exactly
// `find_sign_boundaries`), a still take, the errors, and the real sign-language take.
#include <doctest/doctest.h>

#include <gapless/splice/all_signs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "c3d/c3d.hpp"
#include "synth/takes.hpp"
#include "test_support.hpp"

using namespace gapless;

namespace {

template <class Real>
clip<Real> as(const clip<double>& c) {
  return {c.marker_names(), c.data().cast<Real>(), c.time()};
}

/// The signer's takes with 0.5 mm jitter and occlusion gaps, in one lab frame (no heading
/// turn, so takes joined end to end meet at the same rest pose). No spikes or label swaps:
/// a 45 mm single-frame spike on a hand marker is a 900 mm/s bump of the hands' speed, to be
/// removed before cutting (filter::hampel), as every speed-based cut needs.
synth::artefact_options clean_enough() {
  synth::artefact_options a;
  a.spikes = 0;
  a.swaps = 0;
  a.heading_deg = 0;
  return a;
}

/// The truth of a take: the signs' rows [begin, end).
std::vector<std::pair<index_type, index_type>> true_signs(const synth::take& t) {
  std::vector<std::pair<index_type, index_type>> out;
  for (const auto& p : t.parts)
    if (p.what != "transition") out.emplace_back(p.begin, p.end);
  return out;
}

struct error_stats {
  int count = 0, max = 0;
  double sum = 0;
  void add(index_type e) {
    const int a = std::abs(static_cast<int>(e));
    ++count;
    sum += a;
    max = std::max(max, a);
  }
  double mean() const { return count ? sum / count : 0.0; }
};

} // namespace

TEST_CASE_TEMPLATE("find_sign_boundaries: each isolated take of the signer, with jitter, cut within 0.1 s of the truth",
                   Real, float, double) {
  // 0.5 mm of jitter ripples the hands' speed; a walk to the speed minimum that stopped at
  // the first ripple began many of these signs some 40 frames early (it fails 15 of these
  // checks per scalar type).
  error_stats begins, ends;
  for (unsigned seed = 1; seed <= 4; ++seed)
    for (const auto& entry : synth::vocabulary()) {
      const auto t = synth::perform({entry.name}, 100 * seed, {}, clean_enough());
      const auto truth = true_signs(t);
      REQUIRE(truth.size() == 1);
      const auto b = splice::find_sign_boundaries(as<Real>(t.raw));
      CAPTURE(t.name);
      CAPTURE(seed);
      CHECK(std::abs(b.begin - truth[0].first) <= 10);
      CHECK(std::abs(b.end - truth[0].second) <= 10);
      begins.add(b.begin - truth[0].first);
      ends.add(b.end - truth[0].second);
    }
  MESSAGE("begin: mean ", begins.mean(), " frames, max ", begins.max, "; end: mean ", ends.mean(), " frames, max ", ends.max);
  CHECK(begins.mean() <= 2);
  CHECK(ends.mean() <= 2);
}

TEST_CASE_TEMPLATE("find_all_signs: isolated takes joined end to end, a rest between the signs", Real, float, double) {
  const auto& vocabulary = synth::vocabulary();
  error_stats vs_isolated, vs_truth;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    // Four different signs, a different four for each seed, each its own take from rest to rest.
    std::vector<synth::take> takes;
    for (std::size_t k = 0; k < 4; ++k)
      takes.push_back(synth::perform({vocabulary[(seed + 2 * k) % vocabulary.size()].name}, 10 * seed + k, {},
                                     clean_enough()));
    index_type frames = 0;
    for (const auto& t : takes) frames += t.raw.frames();
    clip<double> joined(takes.front().raw.marker_names(), frames, takes.front().raw.time());
    std::vector<index_type> offsets;
    index_type at = 0;
    for (const auto& t : takes) {
      offsets.push_back(at);
      joined.data().middleRows(at, t.raw.frames()) = t.raw.data();
      at += t.raw.frames();
    }
    const auto found = splice::find_all_signs(as<Real>(joined));
    std::string names;
    for (const auto& t : takes) names += t.name + " ";
    INFO("seed " << seed << ": " << names);
    for (const auto& n : found.notes) INFO(n);
    REQUIRE(found.signs.size() == takes.size());
    for (std::size_t k = 0; k < takes.size(); ++k) {
      const auto alone = splice::find_sign_boundaries(as<Real>(takes[k].raw));
      const auto& s = found.signs[k];
      INFO(takes[k].name << ": found [" << s.begin - offsets[k] << ", " << s.end - offsets[k] << "), alone [" << alone.begin
                         << ", " << alone.end << ")");
      CHECK(std::abs(s.begin - offsets[k] - alone.begin) <= 3);
      CHECK(std::abs(s.end - offsets[k] - alone.end) <= 3);
      CHECK(s.confidence == 1.0); // rests on both sides
      vs_isolated.add(s.begin - offsets[k] - alone.begin);
      vs_isolated.add(s.end - offsets[k] - alone.end);
      const auto truth = true_signs(takes[k]).front();
      vs_truth.add(s.begin - offsets[k] - truth.first);
      vs_truth.add(s.end - offsets[k] - truth.second);
    }
  }
  MESSAGE("rests between signs, " << vs_isolated.count << " boundaries: from find_sign_boundaries on each take alone, mean "
                                  << vs_isolated.mean() << " max " << vs_isolated.max << " frames; from the truth, mean "
                                  << vs_truth.mean() << " max " << vs_truth.max << " frames");
}

TEST_CASE_TEMPLATE("find_all_signs: sentences of three signs flowing into each other", Real, float, double) {
  // Every order of three one-handed signs of the vocabulary (mother, black, pretty), five
  // seeds: 30 takes, 60 transitions. The cuts inside the sentence are the transitions'
  // speed valleys; they must sit within 3 frames of the truth (the keys where a sign ends and
  // the next begins). The sentence's outer ends are `find_sign_boundaries`' by construction.
  std::vector<std::string> signs{"black", "mother", "pretty"};
  error_stats inner, outer;
  int transitions = 0, missed = 0;
  do {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const auto t = synth::perform(signs, seed, {}, clean_enough());
      const clip<Real> take = as<Real>(t.raw);
      const auto found = splice::find_all_signs(take);
      const auto alone = splice::find_sign_boundaries(take);
      const auto truth = true_signs(t);
      std::string cut;
      for (const auto& s : found.signs) cut += "[" + std::to_string(s.begin) + ", " + std::to_string(s.end) + ") ";
      INFO(t.name << " seed " << seed << ": " << cut);
      REQUIRE(!found.signs.empty());
      CHECK(found.signs.front().begin == alone.begin);
      CHECK(found.signs.back().end == alone.end);
      outer.add(found.signs.front().begin - truth.front().first);
      outer.add(found.signs.back().end - truth.back().second);
      transitions += int(truth.size()) - 1;
      // No cut where there is no transition: fewer signs than the truth is a missed transition.
      CHECK(found.signs.size() <= truth.size());
      missed += int(truth.size()) - int(found.signs.size());
      // Every cut is at a transition of the truth: the end of a sign and the next one's start.
      for (std::size_t k = 0; k + 1 < found.signs.size(); ++k) {
        const index_type end = found.signs[k].end, begin = found.signs[k + 1].begin;
        std::size_t j = 0;
        while (j + 2 < truth.size() && std::abs(truth[j + 1].second - end) < std::abs(truth[j].second - end)) ++j;
        INFO("cut " << end << " → " << begin << ", truth " << truth[j].second << " → " << truth[j + 1].first);
        CHECK(std::abs(end - truth[j].second) <= 3);
        CHECK(std::abs(begin - truth[j + 1].first) <= 3);
        CHECK(found.signs[k].confidence > 0.2);
        inner.add(end - truth[j].second);
        inner.add(begin - truth[j + 1].first);
      }
    }
  } while (std::next_permutation(signs.begin(), signs.end()));
  MESSAGE("sentences: " << missed << " of " << transitions << " transitions missed; cuts at transitions, "
                        << inner.count << " boundaries: mean " << inner.mean() << " max " << inner.max
                        << " frames from the truth; the sentences' ends (find_sign_boundaries'): mean " << outer.mean()
                        << " max " << outer.max << " frames");
  // Measured: 1 of 60 (mother → pretty, seed 4: the hand travels ~50 mm between two signs at
  // the face, a movement no faster than the signs'). More is a regression.
  CHECK(missed <= 1);
}

TEST_CASE_TEMPLATE("find_all_signs: a take of one sign is find_sign_boundaries' sign", Real, float, double) {
  for (unsigned seed = 1; seed <= 5; ++seed)
    for (const auto& definition : synth::vocabulary()) {
      const clip<Real> take = as<Real>(synth::perform({definition.name}, seed, {}, clean_enough()).raw);
      const auto found = splice::find_all_signs(take);
      const auto alone = splice::find_sign_boundaries(take);
      INFO(definition.name << " seed " << seed);
      REQUIRE(found.signs.size() == 1);
      CHECK(found.signs[0].begin == alone.begin);
      CHECK(found.signs[0].end == alone.end);
      CHECK(found.signs[0].confidence == 1.0);
      CHECK(found.hands == alone.hands);
      CHECK(found.hands_chosen == alone.hands_chosen);
      CHECK(found.peak_speed_mm_s == alone.peak_speed_mm_s);
    }
}

TEST_CASE_TEMPLATE("find_all_signs: a still take has no sign; errors name what is wrong", Real, float, double) {
  const std::vector<std::string> names{"C7", "LHAND", "RHAND"};
  clip<Real> still(names, 200, time_base{100.0, 1});
  for (index_type r = 0; r < still.frames(); ++r)
    for (index_type m = 0; m < 3; ++m)
      still.set_position(r, m, Eigen::Vector3d(100.0 * double(m), 0.01 * double(r % 3), 1000.0).cast<Real>());
  const auto none = splice::find_all_signs(still);
  CHECK(none.signs.empty());
  REQUIRE(!none.notes.empty());
  CHECK(none.notes.back().find("no movement") != std::string::npos);
  CHECK(none.hands == std::vector<std::string>{"LHAND", "RHAND"});

  CHECK_THROWS_WITH_AS(splice::find_all_signs(clip<Real>(names, 1, time_base{100.0, 1})),
                       doctest::Contains("find_all_signs: the take has 1 frames; need at least 2"), invalid_argument);
  // No hands: nothing is named like a hand or wrist, and what moves most is the head.
  clip<Real> heads({"LFHD", "RFHD"}, 50, time_base{100.0, 1});
  for (index_type r = 0; r < heads.frames(); ++r)
    for (index_type m = 0; m < 2; ++m) heads.set_position(r, m, Eigen::Vector3d(double(m), double(r), 1600.0).cast<Real>());
  CHECK_THROWS_WITH_AS(splice::find_all_signs(heads), doctest::Contains("not hands"), invalid_argument);
  CHECK_THROWS_WITH_AS(splice::find_all_signs(still, {.boundaries = {.hands = {"RWRIST"}}}), doctest::Contains("RWRIST"),
                       invalid_argument);
  clip<Real> gone = still;
  for (index_type r = 0; r < gone.frames(); ++r) gone.set_gap(r, 1), gone.set_gap(r, 2);
  CHECK_THROWS_WITH_AS(splice::find_all_signs(gone, {.boundaries = {.hands = {"LHAND", "RHAND"}}}),
                       doctest::Contains("no two consecutive valid frames"), invalid_argument);
  CHECK_THROWS_WITH_AS(splice::find_all_signs(still, {.boundaries = {.manual = std::pair<index_type, index_type>{0, 10}}}),
                       doctest::Contains("manual range is one sign"), invalid_argument);
  CHECK_THROWS_WITH_AS(splice::find_all_signs(still, {.min_rest_s = 0}), doctest::Contains("min_rest_s 0.000"),
                       invalid_argument);
  CHECK_THROWS_WITH_AS(splice::find_all_signs(still, {.transition_contrast = 0.5}),
                       doctest::Contains("transition_contrast 0.500 is below 1"), invalid_argument);
  CHECK_THROWS_WITH_AS(splice::find_all_signs(still, {.valley_prominence = 1.5}),
                       doctest::Contains("valley_prominence 1.500 is not in [0, 1)"), invalid_argument);
}

TEST_CASE("find_all_signs on the real sign-language take M1_02_v2_gest1_sample0") {
  if (!testing::have_real_data()) return;
  const auto rec = c3d::read(testing::real_data_dir() / "M1_02_v2_gest1_sample0.c3d");
  const auto& take = rec.points;
  const auto found = splice::find_all_signs(take);
  for (const auto& n : found.notes) MESSAGE(n);
  for (const auto& s : found.signs)
    for (const auto& n : s.notes) MESSAGE(n);
  // By the hand speed (120 Hz): rest until frame ~1046, one lift (peak 1214 mm/s at 1082),
  // then four movements without a stop — peaks 1236 (1115), 867 (1160), 745 (1202) and
  // 567 mm/s (1238), valleys of 395, 413 and 485 mm/s between them, never still — then the
  // drop (peak 1396 mm/s at 1305) and rest from ~1360. The peaks fall one after the other: no
  // movement inside stands out from both its neighbours as a transition does, so the take is
  // one sign, the one `find_sign_boundaries` finds (frames 1098–1259).
  REQUIRE(found.signs.size() == 1);
  const auto alone = splice::find_sign_boundaries(take);
  CHECK(found.signs[0].begin == alone.begin);
  CHECK(found.signs[0].end == alone.end);
  CHECK(take.frame_number(found.signs[0].begin) == 1098);
  CHECK(take.frame_number(found.signs[0].end - 1) == 1259);
  CHECK(found.signs[0].confidence == 1.0);
}
