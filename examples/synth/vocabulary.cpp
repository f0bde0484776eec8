// SPDX-License-Identifier: MIT
#include "synth/vocabulary.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gapless::synth {

namespace {

using vec = Eigen::Vector3d;

// Handshapes: curls of thumb, index, middle, ring, little (0 straight … 1 fist).
constexpr std::array<double, 5> flat{0.15, 0, 0, 0, 0};
constexpr std::array<double, 5> open{0, 0, 0, 0, 0};
constexpr std::array<double, 5> index_finger{0.8, 0, 1, 1, 1};
constexpr std::array<double, 5> pinch{0.6, 0.65, 1, 1, 1};
constexpr std::array<double, 5> bunched{0.7, 0.7, 0.7, 0.7, 0.7};

hand_key hand(vec at, std::array<double, 5> curl, double pronation = 0, double wrist_flexion = 0) {
  return {.at = at, .pronation = pronation, .wrist_flexion = wrist_flexion, .curl = curl};
}

/// A key of the dominant (right) hand alone.
sign_key one(double seconds, const hand_key& right, double head_nod = 0) {
  sign_key k;
  k.seconds = seconds;
  k.right = right;
  k.head_nod = head_nod;
  return k;
}

/// A key of both hands.
sign_key both(double seconds, const hand_key& right, const hand_key& left) {
  sign_key k = one(seconds, right);
  k.left = left;
  return k;
}

/// The left hand's mirror of a right-hand key (x negated).
hand_key mirrored(hand_key k) {
  k.at.x() = -k.at.x();
  return k;
}

std::vector<sign_definition> make_vocabulary() {
  std::vector<sign_definition> v;
  // MOTHER: the flat hand strokes down the cheek, twice.
  v.push_back({"mother", true,
               {one(0.00, hand(vec(70, 200, 1560), flat, 0.2, -0.2), 0.05),
                one(0.35, hand(vec(50, 215, 1500), flat, 0.2, -0.1), 0.05),
                one(0.65, hand(vec(70, 200, 1560), flat, 0.2, -0.2), 0.05),
                one(1.00, hand(vec(50, 215, 1500), flat, 0.2, -0.1), 0.05)}});
  // CAT: both hands pinch at the nose and pull the whiskers outwards, twice.
  {
    const hand_key in = hand(vec(40, 230, 1545), pinch, 0.3), out = hand(vec(170, 240, 1545), pinch, 0.3);
    const hand_key in2 = hand(vec(50, 230, 1540), pinch, 0.3), out2 = hand(vec(170, 240, 1540), pinch, 0.3);
    v.push_back({"cat", true,
                 {both(0.00, in, mirrored(in)), both(0.35, out, mirrored(out)), both(0.65, in2, mirrored(in2)), both(1.00, out2, mirrored(out2))}});
  }
  // TABLE: flat hands, palms down, draw the table top apart and the legs down.
  {
    const hand_key together = hand(vec(50, 330, 1180), flat, 1.4), apart = hand(vec(260, 330, 1180), flat, 1.4);
    const hand_key down = hand(vec(260, 320, 1030), flat, 1.4, 0.4);
    v.push_back({"table", true, {both(0.00, together, mirrored(together)), both(0.45, apart, mirrored(apart)), both(0.85, down, mirrored(down))}});
  }
  // BLACK: the index finger draws along the eyebrow, out to the side.
  v.push_back({"black", false,
               {one(0.00, hand(vec(-20, 190, 1620), index_finger, 0.8, 0.3)),
                one(0.45, hand(vec(130, 190, 1630), index_finger, 0.8, 0.3)),
                one(0.70, hand(vec(150, 200, 1600), index_finger, 0.9, 0.2))}});
  // WOODEN: the dominant hand's edge saws across the back of the still, flat other hand.
  {
    const hand_key base = hand(vec(-60, 300, 1150), flat, 1.4);
    v.push_back({"wooden", false,
                 {both(0.00, hand(vec(30, 330, 1200), flat), base),
                  both(0.30, hand(vec(30, 230, 1200), flat), base),
                  both(0.60, hand(vec(30, 330, 1200), flat), base),
                  both(0.90, hand(vec(30, 230, 1200), flat), base),
                  both(1.20, hand(vec(30, 320, 1200), flat), base)}});
  }
  // PRETTY: the open hand circles before the face, then closes moving forwards.
  v.push_back({"pretty", false,
               {one(0.00, hand(vec(20, 300, 1560), open, 0.3)),
                one(0.30, hand(vec(90, 300, 1600), open, 0.3)),
                one(0.60, hand(vec(140, 300, 1540), open, 0.3)),
                one(0.90, hand(vec(70, 300, 1500), open, 0.3)),
                one(1.25, hand(vec(60, 400, 1480), bunched, 0.5))}});
  // STRANGER'S: the index finger flicks forwards and away from the body.
  v.push_back({"stranger's", false,
               {one(0.00, hand(vec(80, 260, 1300), index_finger, 0.5)),
                one(0.40, hand(vec(300, 430, 1330), index_finger, 1.0)),
                one(0.65, hand(vec(310, 440, 1310), index_finger, 1.0))}});
  return v;
}

constexpr int hand_row(bool right) { return right ? 15 : 29; } // RHAND, LHAND in marker_names()

vec hand_position(const pose& p, bool right) { return markers_of(p).row(hand_row(right)).transpose(); }

double& joint(arm_pose& a, int j) {
  switch (j) {
  case 0: return a.shoulder_flexion;
  case 1: return a.shoulder_abduction;
  case 2: return a.shoulder_rotation;
  default: return a.elbow_flexion;
  }
}

// Joint limits of shoulder flexion, abduction, rotation and the elbow (radians).
constexpr double lower[4] = {-0.6, -0.4, -1.2, 0.05}, upper[4] = {2.8, 1.6, 1.4, 2.7};
// The posture the solver prefers among the arm's many that reach a point (the elbow's
// swivel): a relaxed signing arm.
constexpr double preferred[4] = {0.4, 0.2, 0.2, 1.6};

/// Places one hand: damped Gauss–Newton on the four arm joints, with a weak pull towards the
/// preferred posture that picks one arm out of the many that reach the target.
void reach(pose& p, bool right, const hand_key& key) {
  arm_pose& a = right ? p.right : p.left;
  a.pronation = key.pronation;
  a.wrist_flexion = key.wrist_flexion;
  a.wrist_deviation = key.wrist_deviation;
  a.curl = key.curl;
  // A strong pull first picks the posture, weaker ones then close the last millimetres.
  for (const double posture_weight : {15.0, 1.0, 0.02}) // mm per radian
  for (int iteration = 0; iteration < 100; ++iteration) {
    const vec r = hand_position(p, right) - key.at;
    Eigen::Matrix<double, 3, 4> J;
    for (int j = 0; j < 4; ++j) {
      pose q = p;
      arm_pose& b = right ? q.right : q.left;
      joint(b, j) += 1e-6;
      J.col(j) = (hand_position(q, right) - hand_position(p, right)) / 1e-6;
    }
    Eigen::Matrix4d H = J.transpose() * J;
    Eigen::Vector4d g = J.transpose() * r;
    for (int j = 0; j < 4; ++j) {
      H(j, j) += posture_weight * posture_weight + 1.0;
      g(j) += posture_weight * posture_weight * (joint(a, j) - preferred[j]);
    }
    const Eigen::Vector4d step = H.ldlt().solve(g);
    for (int j = 0; j < 4; ++j) joint(a, j) = std::clamp(joint(a, j) - step(j), lower[j], upper[j]);
    if (step.norm() < 1e-9) break;
  }
}

} // namespace

const std::vector<sign_definition>& vocabulary() {
  static const std::vector<sign_definition> v = make_vocabulary();
  return v;
}

const sign_definition& sign_named(std::string_view name) {
  for (const auto& s : vocabulary())
    if (s.name == name) return s;
  std::string known;
  for (const auto& s : vocabulary()) known += (known.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument("synth: no sign called \"" + std::string(name) + "\" (known: " + known + ")");
}

const std::vector<std::pair<std::string, std::string>>& natural_pairs() {
  static const std::vector<std::pair<std::string, std::string>> pairs{
      {"mother", "pretty"}, {"mother", "stranger's"}, {"cat", "black"},
      {"cat", "pretty"},    {"table", "wooden"},      {"table", "black"}};
  return pairs;
}

pose solve(const sign_key& key, const pose& from) {
  pose p = from;
  p.head_nod = key.head_nod;
  p.head_turn = key.head_turn;
  p.jaw_open = key.jaw_open;
  if (key.right) reach(p, true, *key.right);
  else p.right = arm_pose{};
  if (key.left) reach(p, false, *key.left);
  else p.left = arm_pose{};
  return p;
}

double reach_error(const sign_key& key, const pose& solved) {
  double e = 0;
  if (key.right) e = std::max(e, (hand_position(solved, true) - key.right->at).norm());
  if (key.left) e = std::max(e, (hand_position(solved, false) - key.left->at).norm());
  return e;
}

} // namespace gapless::synth
