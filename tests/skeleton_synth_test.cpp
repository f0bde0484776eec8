// SPDX-License-Identifier: MIT
// The synthetic signer is a kinematic model: calibrating the thesis-41 template to its takes
// and solving inverse kinematics must recover its joint rotations (goal: 2° RMS for the arm
// joints, 5° for the fingers) and its markers (1 mm RMS), on the clean markers and on the
// raw takes (jitter, gaps, a label swap, spikes, the floor and heading off).
#include <doctest/doctest.h>

#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/ik.hpp>
#include <gapless/skeleton/template.hpp>

#include "synth/signer.hpp"
#include "synth/takes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <optional>

namespace sk = gapless::skeleton;
using gapless::index_type;

namespace {

struct recovery {
  /// Per segment: RMS of the joint rotation's error over the frames where a marker of the
  /// segment or of one below it is seen (what the markers decide), and over all frames (with
  /// the runs where none is seen, which inverse kinematics interpolates).
  std::map<std::string, double> rms_deg, all_frames_rms_deg;
  double marker_rms_mm = 0;        ///< model markers against the clean ones, where seen in the take
  double unseen_marker_rms_mm = 0; ///< and where not (gaps)
};

/// Joint rotation errors of `m` against the signer's truth. `turn`: the raw take's heading
/// (the world of `m` is the model frame turned by it about z).
recovery compare(const sk::body<double>& b, const sk::motion<double>& m, const gapless::synth::take& t,
                 index_type reference_row, double turn, const gapless::clip<double>& clean) {
  using mat = Eigen::Matrix3d;
  const mat heading = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Segment frames are the body frame in the reference row: the constant between the
  // signer's frames (identity at rest) and ours is the root's there.
  std::vector<gapless::geometry::rigid_transform<double>> frames;
  sk::segment_frames(b, m.poses[static_cast<std::size_t>(reference_row)], frames);
  const mat c = heading.transpose() * frames[0].rotation;
  recovery out;
  std::map<std::string, double> sum, all_sum;
  std::map<std::string, index_type> count;
  double seen_sum = 0, unseen_sum = 0;
  index_type seen_n = 0, unseen_n = 0;
  const auto frame_count = static_cast<index_type>(m.poses.size());
  for (index_type r = 0; r < frame_count; ++r) {
    const auto truth = gapless::synth::segment_orientations(gapless::synth::pose_at(t.keys, clean.seconds(r)));
    std::map<std::string, mat> world;
    for (const auto& [name, rotation] : truth) world[name] = rotation;
    const auto& p = m.poses[static_cast<std::size_t>(r)];
    for (std::size_t j = 1; j < b.joints.size(); ++j) {
      const auto& jt = b.joints[j];
      const mat expected = c.transpose() * world[b.joints[static_cast<std::size_t>(jt.parent)].name].transpose() * world[jt.name] * c;
      const double e = Eigen::AngleAxisd(p.rotations[j].toRotationMatrix().transpose() * expected).angle();
      all_sum[jt.name] += e * e;
      bool decided = false;
      for (std::size_t i = 0; i < b.markers.size(); ++i)
        for (auto s = b.markers[i].segment; s > 0 && !decided; s = b.joints[static_cast<std::size_t>(s)].parent)
          decided = s == static_cast<index_type>(j) && std::isfinite(m.residual_mm(r, static_cast<Eigen::Index>(i)));
      if (decided) {
        sum[jt.name] += e * e;
        ++count[jt.name];
      }
    }
    const auto model = sk::marker_positions(b, p);
    for (gapless::index_type i = 0; i < b.marker_count(); ++i) {
      const auto col = clean.find_marker(b.markers[static_cast<std::size_t>(i)].name);
      const double d2 = (model.col(i) - clean.position(r, *col)).squaredNorm();
      if (std::isfinite(m.residual_mm(r, i))) {
        seen_sum += d2;
        ++seen_n;
      } else {
        unseen_sum += d2;
        ++unseen_n;
      }
    }
  }
  const double degrees = 180 / std::numbers::pi;
  for (const auto& [name, e2] : all_sum) {
    out.all_frames_rms_deg[name] = std::sqrt(e2 / double(frame_count)) * degrees;
    out.rms_deg[name] = count[name] > 0 ? std::sqrt(sum[name] / double(count[name])) * degrees : 0;
  }
  out.marker_rms_mm = std::sqrt(seen_sum / double(std::max<index_type>(1, seen_n)));
  out.unseen_marker_rms_mm = std::sqrt(unseen_sum / double(std::max<index_type>(1, unseen_n)));
  return out;
}

bool finger(const std::string& segment) {
  for (const char* f : {"Thumb", "Index", "Middle", "Ring", "Pinky"})
    if (segment.find(f) != std::string::npos) return true;
  return false;
}

void print(const sk::calibration<double>& c, const char* what) {
  for (const auto& j : c.joints)
    std::printf("%s %-14s %-40s frames %4ld rms %7.3f cond %8.2g refined %6.2f mm %s\n", what, j.joint.c_str(), j.method.c_str(),
                long(j.frames), j.rms_mm, j.condition, j.refined_mm, j.declined.c_str());
}

/// Calibration and inverse kinematics of the signer's "mother pretty" take (seed 3), on the
/// clean markers or on the raw take, each computed once.
struct result {
  sk::calibration<double> calibration;
  recovery recovered;
};

result calibrated(bool raw) {
  const char* what = raw ? "raw" : "clean";
  const auto t = gapless::synth::perform({"mother", "pretty"}, 3);
  const auto& take = raw ? t.raw : t.truth;
  result out{sk::calibrate(sk::templates::thesis_upper_body(), take), {}};
  print(out.calibration, what);
  std::printf("%s calibration rms %.3f -> %.3f mm in %d rounds\n", what, out.calibration.first_rms_mm, out.calibration.rms_mm,
              out.calibration.rounds);
  const auto m = sk::solve_motion(out.calibration.skeleton, take);
  // The clean markers in the take's world: the raw take's is turned by its heading and its floor is off.
  const double heading = raw ? t.heading_rad : 0.0;
  auto clean = t.truth;
  if (raw) {
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (gapless::index_type row = 0; row < clean.frames(); ++row)
      for (gapless::index_type i = 0; i < clean.markers(); ++i)
        clean.set_position(row, i, turn * clean.position(row, i) + Eigen::Vector3d(0, 0, t.floor_offset_mm));
  }
  out.recovered = compare(out.calibration.skeleton, m, t, out.calibration.reference_row, heading, clean);
  return out;
}

const result& signer_result(bool raw) {
  static std::array<std::optional<result>, 2> results; // clean, raw
  auto& r = results[raw ? 1 : 0];
  if (!r) r = calibrated(raw);
  return *r;
}

void print(const recovery& r, const char* what) {
  for (const auto& [segment, deg] : r.rms_deg)
    std::printf("%s %-14s %6.2f deg RMS where decided, %6.2f over all frames\n", what, segment.c_str(), deg,
                r.all_frames_rms_deg.at(segment));
  std::printf("%s markers %.3f mm RMS where seen, %.3f where not\n", what, r.marker_rms_mm, r.unseen_marker_rms_mm);
}

} // namespace

void check_goals(const recovery& r) {
  for (const auto& entry : r.rms_deg) // not a structured binding: clang 14 cannot capture one
    CHECK_MESSAGE(entry.second <= (finger(entry.first) ? 5.0 : 2.0), entry.first);
  CHECK(r.marker_rms_mm <= 1.0);
}

TEST_CASE("the thesis-41 template calibrated on the signer's clean markers recovers its joint rotations") {
  const auto& r = signer_result(false);
  print(r.recovered, "clean");
  CHECK(r.calibration.reference_row < 60); // the take starts at rest
  CHECK(r.calibration.rms_mm < r.calibration.first_rms_mm);
  check_goals(r.recovered);
}

// On the raw take a joint is judged where a marker decides it: through a gap of a finger's
// only marker the finger's curl is interpolated from the ends of the gap, and the signer may
// have curled and uncurled it meanwhile (printed: "over all frames").
TEST_CASE("calibrated on the raw take (jitter, gaps, a finger swap, spikes, floor and heading off), inverse kinematics recovers the signer") {
  const auto& r = signer_result(true);
  print(r.recovered, "raw");
  check_goals(r.recovered);
}

TEST_CASE("optional markers ride on their segment when the take sees them and are left out when it does not") {
  auto t = sk::templates::thesis_upper_body();
  auto& thorax = t.segments.front();
  thorax.markers.erase(std::find(thorax.markers.begin(), thorax.markers.end(), "RBAK"));
  thorax.optional_markers = {"RBAK", "SACR"}; // the signer has RBAK, no SACR
  auto take = gapless::synth::perform({"mother"}, 3).truth;
  const auto with = sk::calibrate(t, take);
  CHECK(with.skeleton.marker_count() == 41);
  CHECK(with.skeleton.markers.back().name != "SACR");
  const auto rbak = take.marker_index("RBAK");
  for (gapless::index_type row = 0; row < take.frames(); ++row)
    take.set_position(row, rbak, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  const auto without = sk::calibrate(t, take);
  CHECK(without.skeleton.marker_count() == 40);
  for (const auto& m : without.skeleton.markers) CHECK(m.name != "RBAK");
  // A required marker never seen is named.
  CHECK_THROWS_WITH_AS(sk::calibrate(sk::templates::thesis_upper_body(), take),
                       doctest::Contains("marker RBAK of template 'thesis-41' is in the take but never seen"), gapless::invalid_argument);
}

// The second thread's block starts cold in the middle of the take. The markers come out the
// same; the rotations of a marker-less forearm and the hand below it may not: its twist and the
// hand's turn compensate (measured here: the cold start turns both 180 degrees at the block's
// first frame), so joint angles from more than one thread need that caveat (ik.hpp).
TEST_CASE("solve_motion on two threads fits the markers as one thread does where the second block starts mid-take") {
  const auto& r = signer_result(false);
  auto take = gapless::synth::perform({"mother", "pretty"}, 3).truth;
  const auto once = take;
  take.append_frames(once);
  take.append_frames(once); // three copies: the second block starts inside the second copy
  sk::ik_options one, two;
  two.threads = 2;
  const auto a = sk::solve_motion(r.calibration.skeleton, take, one), b = sk::solve_motion(r.calibration.skeleton, take, two);
  REQUIRE(a.poses.size() == b.poses.size());
  double worst_mm = 0;
  for (gapless::index_type f = 0; f < a.residual_mm.rows(); ++f)
    for (gapless::index_type m = 0; m < a.residual_mm.cols(); ++m) worst_mm = std::max(worst_mm, std::abs(a.residual_mm(f, m) - b.residual_mm(f, m)));
  MESSAGE("one vs two threads: marker residuals within " << worst_mm << " mm");
  CHECK(worst_mm < 0.2); // the residuals themselves are 0.26 mm RMS
  // The first block is the one-thread solve, frame for frame.
  const auto half = static_cast<std::size_t>((take.frames() + 1) / 2);
  bool same = true;
  for (std::size_t f = 0; f < half && same; ++f) same = a.poses[f].root_position == b.poses[f].root_position && a.rms_mm[f] == b.rms_mm[f];
  CHECK(same);
}
