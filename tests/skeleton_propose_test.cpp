// SPDX-License-Identifier: MIT
// A template proposed from the rigid clusters of a take (skeleton/propose.hpp): on the synthetic
// signer, whose segments are known, the clusters are exactly its rigid segments with two or more
// markers, every joint of the tree joins a segment to its parent (or to the nearest ancestor
// that carries markers), and calibrate accepts the proposal; on every shared recording, propose
// and calibrate run without a crash (the measured table is docs/reference/skeleton_propose.md).
#include <doctest/doctest.h>

#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/propose.hpp>
#include <gapless/skeleton/template.hpp>

#include "c3d/c3d.hpp"
#include "synth/takes.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace sk = gapless::skeleton;
using gapless::index_type;

namespace {

/// The signer's segments as thesis-41 places its markers: marker → segment, and each segment's
/// nearest ancestor carrying markers (the forearms carry none).
struct truth {
  std::map<std::string, std::string> segment_of;
  std::map<std::string, std::string> carrying_parent;
  std::set<std::set<std::string>> rigid_groups; ///< segments with two markers or more
};

truth signer_truth() {
  truth out;
  const auto t = sk::templates::thesis_upper_body();
  std::map<std::string, std::string> parent;
  std::map<std::string, std::size_t> count;
  for (const auto& s : t.segments) {
    parent[s.name] = s.parent;
    count[s.name] = s.markers.size();
    for (const auto& m : s.markers) out.segment_of[m] = s.name;
    if (s.markers.size() >= 2) out.rigid_groups.insert(std::set<std::string>(s.markers.begin(), s.markers.end()));
  }
  for (const auto& s : t.segments) {
    std::string p = s.parent;
    while (!p.empty() && count[p] == 0) p = parent[p];
    out.carrying_parent[s.name] = p;
  }
  return out;
}

template <class Real>
gapless::clip<Real> as(const gapless::clip<double>& c) {
  gapless::clip<Real> out(c.marker_names(), c.frames(), c.time());
  for (index_type r = 0; r < c.frames(); ++r)
    for (index_type m = 0; m < c.markers(); ++m) out.set_position(r, m, c.position(r, m).template cast<Real>());
  return out;
}

/// Markers the signer's data cannot place on one segment: each thumb's base marker sits on the
/// thumb's centre of rotation (its distances to THM2 and THM3 never change), so it is rigid with
/// the thumb and the hand alike, and either cluster may take it.
bool on_a_joint_centre(const std::string& marker) { return marker == "RTHM1" || marker == "LTHM1"; }

template <class Real>
void check_signer(const gapless::clip<double>& take, double rms_bound_mm) {
  const auto truth = signer_truth();
  const auto p = sk::propose_template(as<Real>(take));
  std::printf("%s", p.report.c_str());
  // The clusters with two or more markers are exactly the rigid segments.
  auto without_centres = [](const std::vector<std::string>& markers) {
    std::set<std::string> out;
    for (const auto& m : markers)
      if (!on_a_joint_centre(m)) out.insert(m);
    return out;
  };
  std::set<std::set<std::string>> found, expected;
  for (const auto& c : p.clusters)
    if (c.markers.size() >= 2) found.insert(without_centres(c.markers));
  for (const auto& g : truth.rigid_groups) expected.insert(without_centres(std::vector<std::string>(g.begin(), g.end())));
  CHECK(found == expected);
  // Every marker is used, each cluster on one true segment.
  std::size_t used = 0;
  std::map<std::string, std::string> true_segment_of_cluster;
  for (const auto& c : p.clusters) {
    used += c.markers.size();
    const auto& named = *std::find_if(c.markers.begin(), c.markers.end(), [](const auto& m) { return !on_a_joint_centre(m); });
    true_segment_of_cluster[c.segment] = truth.segment_of.at(named);
    for (const auto& m : c.markers)
      if (!on_a_joint_centre(m)) CHECK_MESSAGE(truth.segment_of.at(m) == truth.segment_of.at(named), m);
  }
  CHECK(used == 41);
  // Every joint is a true parent / child pair, either way round. The signer's jaw turns about the
  // neck's centre (examples/synth/signer.cpp), the head's own joint, so its marker moves on a
  // sphere about that point in the thorax's frame as in the head's: it may hang on either.
  // A link (a segment without markers below a one-marker cluster) stands between the two.
  std::map<std::string, std::string> parent_of;
  for (const auto& s : p.proposed.segments) parent_of[s.name] = s.parent;
  auto carrying = [&](std::string name) {
    while (!true_segment_of_cluster.contains(name)) name = parent_of.at(name);
    return name;
  };
  for (const auto& s : p.proposed.segments) {
    if (s.parent.empty() || s.markers.empty()) continue;
    const auto a = true_segment_of_cluster.at(s.name), b = true_segment_of_cluster.at(carrying(s.parent));
    const bool jaw = a == "Jaw" && (b == "Thorax" || b == "Head");
    CHECK_MESSAGE((jaw || truth.carrying_parent.at(a) == b || truth.carrying_parent.at(b) == a), std::string(s.name + " on " + s.parent));
  }
  const auto cal = sk::calibrate(p.proposed, as<Real>(take));
  std::printf("proposal calibrated: marker RMS %.2f -> %.2f mm\n", cal.first_rms_mm, cal.rms_mm);
  CHECK(cal.skeleton.marker_count() == 41);
  CHECK(cal.rms_mm <= rms_bound_mm);
}

/// A range-of-motion take of the signer: from rest, 16 poses 0.6 s apart with every joint of
/// both arms, each finger, the head and the jaw at its own pseudo-random angle, so that no two
/// segments keep their distances by chance (a sign moves one hand, or curls every finger at
/// once: those the proposal cannot tell apart; see the last signer case).
gapless::clip<double> range_of_motion() {
  std::vector<gapless::synth::keyframe> keys;
  std::uint64_t state = 12345;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * double(state >> 11) / 9007199254740992.0;
  };
  keys.push_back({0.0, {}, true, true, true});
  for (int k = 1; k <= 16; ++k) {
    gapless::synth::pose p;
    for (auto* a : {&p.right, &p.left}) {
      a->shoulder_flexion = uniform(0, 1.4);
      a->shoulder_abduction = uniform(0, 0.8);
      a->shoulder_rotation = uniform(-0.5, 0.5);
      a->elbow_flexion = uniform(0.2, 2.2);
      a->pronation = uniform(-0.8, 0.8);
      a->wrist_flexion = uniform(-0.6, 0.6);
      a->wrist_deviation = uniform(-0.3, 0.3);
      for (auto& c : a->curl) c = uniform(0, 1);
    }
    p.head_turn = uniform(-0.6, 0.6);
    p.head_nod = uniform(-0.3, 0.4);
    p.jaw_open = uniform(0, 1);
    keys.push_back({0.6 * k, p, true, true, true});
  }
  return gapless::synth::animate(keys, 100.0);
}

/// `c` with ±0.5 mm of uniform jitter on every coordinate and a 30-frame gap in every fifth
/// marker.
gapless::clip<double> jittered(gapless::clip<double> c) {
  std::uint64_t state = 99;
  for (index_type m = 0; m < c.markers(); ++m)
    for (index_type r = 0; r < c.frames(); ++r) {
      Eigen::Vector3d p = c.position(r, m);
      for (int a = 0; a < 3; ++a) {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        p(a) += double(state >> 11) / 9007199254740992.0 - 0.5;
      }
      if (m % 5 == 0 && r >= 200 + 10 * m && r < 230 + 10 * m) p.setConstant(NAN);
      c.set_position(r, m, p);
    }
  return c;
}

} // namespace

// The bound: the proposal's joints are not all the signer's (a forearm without markers is folded
// into a joint at the elbow marker; a one-marker fingertip turns about its knuckle marker, not
// the knuckle), so a few millimetres remain (measured: docs/reference/skeleton_propose.md).
TEST_CASE_TEMPLATE("propose_template on the signer's range of motion finds its rigid segments and a tree calibrate accepts", Real,
                   float, double) {
  check_signer<Real>(range_of_motion(), 10.0);
}

TEST_CASE("propose_template on the signer's range of motion with jitter and gaps") { check_signer<double>(jittered(range_of_motion()), 12.0); }

// What the distances cannot decide: in "mother pretty" the left arm rests and the jaw stays
// shut, so they keep their distances to the trunk and the head and join their clusters; the
// proposal still calibrates.
TEST_CASE("propose_template on a take where some joints never move merges what moves together") {
  const auto take = gapless::synth::perform({"mother", "pretty"}, 3).truth;
  const auto p = sk::propose_template(take);
  std::map<std::string, std::string> cluster_of;
  for (const auto& c : p.clusters)
    for (const auto& m : c.markers) cluster_of[m] = c.segment;
  CHECK(cluster_of.at("LELB") == cluster_of.at("C7"));
  CHECK(cluster_of.at("RELB") != cluster_of.at("C7"));
  // The right hand's fingertips curl together in these signs and form one cluster of four, which
  // no joint fits well: calibrate accepts the proposal, with a large residual.
  const auto cal = sk::calibrate(p.proposed, take);
  MESSAGE("mother pretty: proposal calibrated to " << cal.rms_mm << " mm RMS");
  CHECK(std::isfinite(cal.rms_mm));
}

TEST_CASE("propose_template leaves out model outputs and points seen too rarely, and refuses fewer than three markers") {
  auto take = gapless::synth::perform({"mother"}, 3).truth;
  take.set_role(take.marker_index("JAW"), gapless::point_role::angle);
  for (index_type r = 10; r < take.frames(); ++r) take.set_position(r, take.marker_index("BHD"), Eigen::Vector3d::Constant(NAN));
  const auto p = sk::propose_template(take);
  std::map<std::string, std::string> why(p.left_out.begin(), p.left_out.end());
  CHECK(why.at("JAW") == "model output (angle)");
  CHECK(why.at("BHD") == "seen in only 10 frames");
  CHECK(p.report.find("left and right may be swapped") != std::string::npos);

  gapless::clip<double> two({"A", "B", "C"}, 50, {.rate_hz = 100.0, .first_frame = 1});
  for (index_type r = 0; r < 50; ++r) {
    two.set_position(r, 0, {0, 0, double(r)});
    two.set_position(r, 1, {100, 0, double(r)});
  }
  CHECK_THROWS_WITH_AS(sk::propose_template(two), doctest::Contains("2 markers seen in at least 20 frames; a skeleton needs at least 3"),
                       gapless::invalid_argument);
}

// Under AddressSanitizer the 33 recordings take many minutes (calibrate tries more reference rows
// where a marker fits badly, as it does on most proposals; eight of them took over 15 minutes):
// there, four small ones in the three processors' formats, integer and float. The release
// build runs them all.
using gapless::testing::sanitized;

TEST_CASE("propose_template and calibrate on every shared recording") {
  if (!gapless::testing::have_real_data()) return;
  int files = 0, calibrated = 0;
  std::vector<std::filesystem::path> paths; // in name order, as the table is
  const std::set<std::string> quick{"Eb015vr.c3d", "Eb015si.c3d", "TESTDPI.c3d", "bigparlove.c3d"};
  for (const auto& entry : std::filesystem::directory_iterator(gapless::testing::real_data_dir()))
    if (entry.path().extension() == ".c3d" && (!sanitized || quick.contains(entry.path().filename().string())))
      paths.push_back(entry.path());
  std::sort(paths.begin(), paths.end());
  for (const auto& path : paths) {
    ++files;
    const auto rec = gapless::c3d::read(path);
    const auto name = path.filename().string();
    try {
      const auto p = sk::propose_template(rec.points);
      std::size_t markers = 0;
      for (const auto& c : p.clusters) markers += c.markers.size();
      const auto cal = sk::calibrate(p.proposed, rec.points);
      ++calibrated;
      // The row of the table in docs/reference/skeleton_propose.md.
      const auto worst = std::max_element(cal.markers.begin(), cal.markers.end(),
                                          [](const auto& a, const auto& b) { return !(a.rms_mm >= b.rms_mm); });
      std::printf("| %s | %zu | %zu | %zu | %.2f | %.2f | %s %.2f |\n", name.c_str(), p.clusters.size(), markers, p.left_out.size(),
                  cal.first_rms_mm, cal.rms_mm, worst == cal.markers.end() ? "-" : worst->marker.c_str(),
                  worst == cal.markers.end() ? 0.0 : worst->rms_mm);
      CHECK(std::isfinite(cal.rms_mm));
      // Where it works (measured: docs/reference/skeleton_propose.md), within 15 mm: skin on
      // bone, and joints a distance rule places roughly. Elsewhere (a fragmented trunk in gait,
      // a wheelchair, sparse takes) calibration runs but the proposal needs a person's edit.
      for (const char* works : {"Eb015", "TEST", "Facial-Sing", "M1_02", "Qualisys", "Sample_Jump2", "test1", "bigparlove"})
        if (name.starts_with(works)) CHECK_MESSAGE(cal.rms_mm < 15.0, name);
    } catch (const gapless::invalid_argument& e) {
      std::printf("| %s | refused: %s |\n", name.c_str(), e.what());
    }
  }
  MESSAGE(calibrated << " of " << files << " recordings proposed and calibrated");
  const int expected = sanitized ? 4 : 33;
  CHECK(files == expected);
  CHECK(calibrated == expected);
}
