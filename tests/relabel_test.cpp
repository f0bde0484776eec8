// SPDX-License-Identifier: MIT
// Label repair: injected swaps between neighbouring markers and jumps onto another marker are
// found and undone exactly; recordings without injected errors come back unchanged.
#include <doctest/doctest.h>

#include <gapless/core/distance.hpp>
#include <gapless/markers/relabel.hpp>
#include <gapless/instances.hpp> // the heavy entry points, compiled once (tests/instances_*.cpp)

#include "c3d/c3d.hpp"
#include "test_support.hpp"

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

using gapless::clip;
using gapless::index_type;
namespace markers = gapless::markers;

namespace {

template <class Real>
bool identical(const clip<Real>& a, const clip<Real>& b) {
  if (a.data().size() != b.data().size()) return false;
  for (index_type i = 0; i < a.data().size(); ++i) {
    const Real x = a.data().data()[i], y = b.data().data()[i];
    if (!(std::isnan(x) && std::isnan(y)) && std::memcmp(&x, &y, sizeof(Real)) != 0) return false;
  }
  return true;
}

template <class Real>
void swap_labels(clip<Real>& c, index_type a, index_type b, index_type begin, index_type end) {
  for (index_type r = begin; r < end; ++r) {
    const auto pa = c.position(r, a), pb = c.position(r, b);
    c.set_position(r, a, pb);
    c.set_position(r, b, pa);
  }
}

/// Three fingertip-like markers 15–25 mm apart circling together.
template <class Real>
clip<Real> fingers(index_type frames = 400) {
  clip<Real> c({"F1", "F2", "F3"}, frames, {100.0, 1});
  for (index_type r = 0; r < frames; ++r) {
    const double t = double(r) / 100.0;
    const double x = 300 * std::sin(1.5 * t), y = 200 * std::cos(1.1 * t), z = 1000 + 80 * std::sin(2.3 * t);
    c.set_position(r, 0, typename clip<Real>::point(Real(x), Real(y), Real(z)));
    c.set_position(r, 1, typename clip<Real>::point(Real(x + 15), Real(y + 5), Real(z)));
    c.set_position(r, 2, typename clip<Real>::point(Real(x + 20), Real(y - 15), Real(z + 5)));
  }
  return c;
}

} // namespace

TEST_CASE_TEMPLATE("repair_labels undoes a swap and removes a jump, and reports both", Real, float, double) {
  const auto truth = fingers<Real>();
  CHECK(markers::repair_labels(truth).report.changes.empty());
  CHECK(identical(markers::repair_labels(truth).clip, truth));

  auto swapped = truth;
  swap_labels(swapped, 0, 1, 120, 180);
  const auto fixed = markers::repair_labels(swapped);
  CHECK(identical(fixed.clip, truth));
  REQUIRE(fixed.report.changes.size() == 1);
  CHECK(fixed.report.changes[0].what == markers::label_change::kind::swap);
  CHECK(fixed.report.changes[0].begin == 120);
  CHECK(fixed.report.changes[0].end == 180);
  CHECK(fixed.report.changes[0].marker == "F1");
  CHECK(fixed.report.changes[0].other == "F2");

  // A swap to the end of the recording (one event only).
  auto to_end = truth;
  swap_labels(to_end, 1, 2, 300, 400);
  CHECK(identical(markers::repair_labels(to_end).clip, truth));

  // F3 jumps onto F1 for 5 frames: those samples become a gap.
  auto jumped = truth;
  for (index_type r = 200; r < 205; ++r) jumped.set_position(r, 2, truth.position(r, 0));
  const auto cleaned = markers::repair_labels(jumped);
  for (index_type r = 200; r < 205; ++r) CHECK(cleaned.clip.is_gap(r, 2));
  CHECK(!cleaned.clip.is_gap(199, 2));
  CHECK(!cleaned.clip.is_gap(205, 2));
  REQUIRE(cleaned.report.changes.size() == 1);
  CHECK(cleaned.report.changes[0].what == markers::label_change::kind::jump);
  CHECK(cleaned.report.changes[0].marker == "F3");
  CHECK(cleaned.report.changes[0].other == "F1");
  CHECK(cleaned.report.changes[0].end - cleaned.report.changes[0].begin == 5);

  CHECK_THROWS_WITH_AS((void)markers::repair_labels(truth, {.swap_ratio = 1.5}), doctest::Contains("0 < swap_ratio < 1"),
                       gapless::invalid_argument);
}

TEST_CASE("repair_labels on real recordings: injected swaps found and fixed, untouched recordings unchanged") {
  if (!gapless::testing::have_real_data()) return;
  int injected = 0, fixed = 0;
  for (const std::string file : {"M1_02_v2_gest1_sample0.c3d", "ART-Human_hands_real_no6dof.c3d", "test1.c3d", "Vicon.c3d",
                                 "golfswing1.c3d", "Sample_Jump2.c3d", "Qualisys.c3d", "kinematics_tennis_serve.c3d"}) {
    CAPTURE(file);
    const auto truth = gapless::c3d::read(gapless::testing::real_data_dir() / file).points;
    // Untouched: no swap at all. A jump is only ever a label sitting on another marker in
    // the recording itself (a tracker error the recording really has; each is listed).
    const auto untouched = markers::repair_labels(truth);
    for (const auto& ch : untouched.report.changes) {
      MESSAGE(file << ": " << (ch.what == markers::label_change::kind::swap ? "swap" : "jump") << " in the untouched recording: "
                   << ch.marker << " / " << ch.other << " rows " << ch.begin << "-" << ch.end);
      CHECK(ch.what == markers::label_change::kind::jump);
      for (index_type r = ch.begin; r < ch.end; ++r)
        CHECK((truth.position(r, ch.marker_index) - truth.position(r, ch.other_index)).norm() <= 4.0);
    }
    std::mt19937 rng(11);
    int file_injected = 0, file_fixed = 0;
    for (int attempt = 0; attempt < 2000 && file_injected < 12; ++attempt) {
      const auto a = std::uniform_int_distribution<index_type>(0, truth.markers() - 1)(rng);
      // Its nearest neighbour (mean distance over the rows both are seen).
      const auto nearest = gapless::nearest_markers(truth, a, 10);
      if (nearest.empty()) continue;
      const index_type b = nearest.front();
      const index_type length = std::uniform_int_distribution<index_type>(10, 150)(rng);
      if (truth.frames() < length + 20) continue;
      const index_type begin = std::uniform_int_distribution<index_type>(5, truth.frames() - length - 5)(rng), end = begin + length;
      bool usable = true;
      for (index_type r = begin - 3; r < end + 3 && usable; ++r) usable = !truth.is_gap(r, a) && !truth.is_gap(r, b);
      // Distinct at the two swap rows (labels of markers on top of each other cannot be told apart).
      usable = usable && (truth.position(begin, a) - truth.position(begin, b)).norm() > 10 &&
               (truth.position(end, a) - truth.position(end, b)).norm() > 10;
      if (!usable) continue;
      auto swapped = truth;
      swap_labels(swapped, a, b, begin, end);
      ++file_injected;
      // Undone exactly: the repair of the swapped recording equals the repair of the untouched one.
      const auto repaired = markers::repair_labels(swapped);
      if (identical(repaired.clip, untouched.clip)) {
        ++file_fixed;
      } else {
        std::string found;
        for (const auto& ch : repaired.report.changes)
          found += " " + ch.marker + "/" + ch.other + " " + std::to_string(ch.begin) + "-" + std::to_string(ch.end);
        MESSAGE(file << ": not undone: " << truth.marker_name(a) << " / " << truth.marker_name(b) << " rows " << begin << "-"
                     << end << " (distance " << (truth.position(begin, a) - truth.position(begin, b)).norm() << " / "
                     << (truth.position(end, a) - truth.position(end, b)).norm() << " mm); found:" << found);
      }
    }
    MESSAGE(file << ": " << file_fixed << " of " << file_injected << " injected swaps found and undone exactly");
    injected += file_injected;
    fixed += file_fixed;
  }
  MESSAGE("all recordings: " << fixed << " of " << injected << " injected swaps undone exactly");
  CHECK(injected >= 80);
  CHECK(double(fixed) >= 0.95 * double(injected));
}
