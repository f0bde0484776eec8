// SPDX-License-Identifier: MIT
// The signs of a sentence with known glosses (`splice::match_signs`): each sign's isolated
// take matched in order along the sentence. Sentences of the synthetic signer against the
// truth, a take matched with its own sign (exact, whatever rigid move the template had), the
// errors, and the real sign-language take.
#include <doctest/doctest.h>

#include <gapless/geometry/rigid.hpp>
#include <gapless/splice/matched_signs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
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

/// The template of a gloss: an isolated take of it, cut as `find_sign_boundaries` cuts it.
template <class Real>
splice::sign_template<Real> template_of(const std::string& gloss, std::uint64_t seed, const synth::artefact_options& a) {
  const clip<Real> take = as<Real>(synth::perform({gloss}, seed, {}, a).raw);
  const auto b = splice::find_sign_boundaries(take);
  return {gloss, {take, b.begin, b.end}};
}

template <class Real>
std::vector<splice::sign_template<Real>> one_template(const clip<Real>& take, index_type begin, index_type end) {
  return {{"it", {take, begin, end}}};
}

} // namespace

TEST_CASE_TEMPLATE("match_signs: sentences of three signs, the templates from other takes, within 3 frames of the truth",
                   Real, float, double) {
  // Every sentence of three different signs drawn as below (seeds 1–8: 35 sentences, 210
  // boundaries), with jitter, gaps, spikes and label swaps. The templates are other takes of
  // each sign (other seeds: other placement, tempo and keys), turned 25° and standing
  // elsewhere. find_all_signs gets the number of signs right in 19 of these 35 (its speed
  // contrast cannot see a transition no faster than the signs).
  const auto& vocabulary = synth::vocabulary();
  synth::artefact_options sentence_artefacts;
  sentence_artefacts.heading_deg = 0;
  synth::artefact_options template_artefacts; // the defaults: turned 25°, floor elsewhere
  int boundaries = 0, within3 = 0, worst = 0, sentences = 0, clear = 0;
  double sum = 0;
  for (unsigned seed = 1; seed <= 8; ++seed)
    for (std::size_t k = 0; k < vocabulary.size(); ++k) {
      const std::vector<std::string> glosses{vocabulary[k].name, vocabulary[(k + seed) % vocabulary.size()].name,
                                             vocabulary[(k + 2 * seed + 1) % vocabulary.size()].name};
      if (glosses[0] == glosses[1] || glosses[1] == glosses[2] || glosses[0] == glosses[2]) continue;
      const auto t = synth::perform(glosses, 1000 * seed + k, {}, sentence_artefacts);
      std::vector<splice::sign_template<Real>> templates;
      for (std::size_t i = 0; i < glosses.size(); ++i)
        templates.push_back(template_of<Real>(glosses[i], 77 * seed + 13 * i + 5, template_artefacts));
      const auto found = splice::match_signs(as<Real>(t.raw), std::span<const splice::sign_template<Real>>(templates));
      ++sentences;
      REQUIRE(found.signs.size() == 3);
      std::size_t truth = 0;
      for (const auto& part : t.parts) {
        if (part.what == "transition") continue;
        const auto& s = found.signs[truth];
        INFO(t.name << " seed " << seed << ", " << glosses[truth] << ": found [" << s.begin << ", " << s.end << "), truth ["
                    << part.begin << ", " << part.end << ")");
        CHECK(s.name == glosses[truth]);
        CHECK(s.begin < s.end);
        if (truth > 0) CHECK(found.signs[truth - 1].end <= s.begin);
        for (const index_type e : {s.begin - part.begin, s.end - part.end}) {
          const int a = std::abs(static_cast<int>(e));
          ++boundaries, sum += a, worst = std::max(worst, a), within3 += a <= 3;
          CHECK(a <= 25);
        }
        CHECK(s.confidence > 0);
        clear += s.confidence > 0.5;
        ++truth;
      }
    }
  MESSAGE(sentences << " sentences: " << within3 << " of " << boundaries << " boundaries within 3 frames of the truth, mean "
                    << sum / boundaries << ", worst " << worst << "; " << clear << " of " << boundaries / 2
                    << " signs matched with a confidence above 0.5");
  CHECK(sentences == 35);
  // Measured: 200 of 210 within 3 frames, mean 1.25 frames, worst 18, 103 of 105 signs above
  // 0.5 (the same in float and double). Fewer is a regression.
  CHECK(within3 >= 198);
  CHECK(sum / boundaries <= 1.5);
  CHECK(clear >= 100);
}

TEST_CASE_TEMPLATE("match_signs: a take matched with its own sign finds exactly that sign, however the template was moved",
                   Real, float, double) {
  synth::artefact_options a;
  a.spikes = 0;
  a.swaps = 0;
  const clip<Real> take = as<Real>(synth::perform({"cat", "black"}, 7, {}, a).raw);
  const auto b = splice::find_sign_boundaries(take);
  // The template: the same take, turned 30° about the vertical and 2 m away — the trunk
  // alignment undoes it, so every feature matches exactly and the path is the diagonal.
  geometry::rigid_transform<Real> move;
  move.rotation = Eigen::AngleAxis<Real>(Real(std::numbers::pi / 6), Eigen::Vector3<Real>::UnitZ()).toRotationMatrix();
  move.translation = Eigen::Vector3<Real>(Real(2000), Real(-500), Real(30));
  for (const auto& t : {take, geometry::transformed(take, move)}) {
    const auto found = splice::match_signs(take, std::span<const splice::sign_template<Real>>(one_template(t, b.begin, b.end)));
    REQUIRE(found.signs.size() == 1);
    CHECK(found.signs[0].begin == b.begin);
    CHECK(found.signs[0].end == b.end);
    CHECK(found.signs[0].name == "it");
    CHECK(found.signs[0].confidence == doctest::Approx(1.0).epsilon(std::is_same_v<Real, float> ? 1e-2 : 1e-6));
  }
  // Two pieces of the take as two glosses, in order: each found where it was cut.
  const index_type middle = (b.begin + b.end) / 2;
  std::vector<splice::sign_template<Real>> two{{"first", {take, b.begin, middle}}, {"second", {take, middle + 5, b.end}}};
  const auto found = splice::match_signs(take, std::span<const splice::sign_template<Real>>(two));
  REQUIRE(found.signs.size() == 2);
  CHECK(found.signs[0].begin == b.begin);
  CHECK(found.signs[0].end == middle);
  CHECK(found.signs[1].begin == middle + 5);
  CHECK(found.signs[1].end == b.end);
}

TEST_CASE_TEMPLATE("match_signs: errors name what is wrong", Real, float, double) {
  synth::artefact_options a;
  const clip<Real> take = as<Real>(synth::perform({"cat"}, 3, {}, a).raw);
  const auto good = one_template(take, 100, 200);
  auto call = [&](const std::vector<splice::sign_template<Real>>& g, const splice::match_options& o = {}) {
    return splice::match_signs(take, std::span<const splice::sign_template<Real>>(g), o);
  };
  CHECK_THROWS_WITH_AS(call({}), doctest::Contains("no glosses"), invalid_argument);
  CHECK_THROWS_WITH_AS(call(one_template(take, 200, 200)),
                       doctest::Contains("template 1 (it) has rows [200, 200)"), invalid_argument);
  CHECK_THROWS_WITH_AS(call(one_template(take, 0, take.frames() + 1)), doctest::Contains("expected a sign of at least one row"),
                       invalid_argument);
  const clip<Real> fast(take.marker_names(), take.data(), time_base{120.0, 1});
  CHECK_THROWS_WITH_AS(call(one_template(fast, 100, 200)), doctest::Contains("is at 120.000 Hz, the sentence at 100.000 Hz"),
                       invalid_argument);
  clip<Real> no_hand = take;
  no_hand.rename_marker(no_hand.marker_index("RHAND"), "R_HAND");
  CHECK_THROWS_WITH_AS(call(one_template(no_hand, 100, 200)), doctest::Contains("has no hand marker RHAND"), invalid_argument);
  CHECK_THROWS_WITH_AS(call(good, {.max_stretch = 0}), doctest::Contains("max_stretch 0 is not in 1"), invalid_argument);
  CHECK_THROWS_WITH_AS(call(good, {.max_squeeze = 9}), doctest::Contains("max_squeeze 9 is not in 1"), invalid_argument);
  CHECK_THROWS_WITH_AS(call(good, {.velocity_s = -1}), doctest::Contains("velocity_s -1.000"), invalid_argument);
  CHECK_THROWS_WITH_AS(call(good, {.still_hand = 2}), doctest::Contains("still_hand 2.000 is not in [0, 1]"), invalid_argument);
  CHECK_THROWS_WITH_AS(call(good, {.boundaries = {.manual = std::pair<index_type, index_type>{0, 10}}}),
                       doctest::Contains("manual range is one sign"), invalid_argument);
  // A sentence shorter than its template can be squeezed into (2 template rows a frame).
  const clip<Real> short_take = take.sub_clip(100, 140);
  CHECK_THROWS_WITH_AS(
      splice::match_signs(short_take, std::span<const splice::sign_template<Real>>(one_template(take, 20, 200))),
      doctest::Contains("too few for its 1 signs"), invalid_argument);
}

TEST_CASE("match_signs on the real sign-language take M1_02_v2_gest1_sample0") {
  if (!testing::have_real_data()) return;
  const auto rec = c3d::read(testing::real_data_dir() / "M1_02_v2_gest1_sample0.c3d");
  const auto& take = rec.points;
  // Its one sign (frames 1098–1259, find_sign_boundaries) as the template, the template take
  // turned 40° and moved: 120 Hz, 83 markers with fingers, no gaps, the hand markers chosen by name.
  const auto b = splice::find_sign_boundaries(take);
  geometry::rigid_transform<double> move;
  move.rotation = Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  move.translation = Eigen::Vector3d(-800, 1200, 0);
  const auto moved = geometry::transformed(take, move);
  const auto found = splice::match_signs(take, std::span<const splice::sign_template<double>>(one_template(moved, b.begin, b.end)));
  for (const auto& n : found.notes) MESSAGE(n);
  REQUIRE(found.signs.size() == 1);
  for (const auto& n : found.signs[0].notes) MESSAGE(n);
  CHECK(take.frame_number(found.signs[0].begin) == 1098);
  CHECK(take.frame_number(found.signs[0].end - 1) == 1259);
  CHECK(found.signs[0].confidence == doctest::Approx(1.0).epsilon(1e-6));
  // Half the sign as the template: found where it was cut.
  const index_type half = (b.begin + b.end) / 2;
  const auto part = splice::match_signs(take, std::span<const splice::sign_template<double>>(one_template(moved, half, b.end)));
  CHECK(part.signs[0].begin == half);
  CHECK(part.signs[0].end == b.end);
}
