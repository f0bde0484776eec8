// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Skeleton templates: what a marker set says about the body before any take is seen — the
/// segments and their joints, which markers ride on which segment, how to find each joint's
/// centre when the motion does not decide it, and the body frame. `calibrate` turns a template
/// and a take into a `body` with numbers. Templates are plain data (a JSON file maps onto
/// them one to one; see docs/design/skeleton_templates.md); the built-in ones are here.

#include <array>
#include <utility>
#include <string>
#include <vector>

#include "gapless/core/error.hpp"

namespace gapless::skeleton {

/// A direction in the body frame of the reference pose: x to the subject's right, y forward,
/// z up.
using body_direction = std::array<double, 3>;

/// One segment of a template and its proximal joint.
struct segment_template {
  std::string name;   ///< "RightHand"
  std::string parent; ///< the parent segment; empty for the root (the first segment)
  std::string kind = "ball"; ///< "free" (root), "ball", "saddle", "hinge", "fixed"
  std::vector<std::string> markers; ///< labels of the markers riding on it
  /// The joint centre when no functional fit decides it: the mean of these markers in the
  /// reference pose (the wrist between its two wrist markers). Empty: the first of the
  /// segment's markers.
  std::vector<std::string> centre;
  /// Added to the rule's mean (mm, body frame): where a joint lies at a known depth from its
  /// marker (Plug-in-Gait's elbow half an elbow width in front of the marker on its back).
  body_direction centre_offset_mm{0, 0, 0};
  /// Find the centre (and a hinge's axis) from the motion first: SCoRE / SARA when both
  /// segments carry three markers, a sphere or circle fit of the child's markers otherwise.
  bool functional = true;
  /// Hinge: the first axis; saddle: both, in the order they turn (body frame, reference pose).
  std::vector<body_direction> axes;
  /// Limits in degrees, one pair per angle (hinge 1, saddle 2; ball: {−, max angle}). Empty:
  /// no limits.
  std::vector<std::array<double, 2>> limits_deg;
  /// Markers that ride on the segment when the take has them (a marker set's variants:
  /// Plug-in-Gait's upper-arm and forearm wands, RBAK, SACR, the fifth metatarsal) and are
  /// left out when it does not. Rules (`centre`, the body frame) name only `markers`.
  std::vector<std::string> optional_markers;
};

/// How the body frame is found in the reference pose: x from the mean of `left` to the mean
/// of `right`, z from the mean of `lower` to the mean of `upper` (made orthogonal to x),
/// y = z × x (forward).
struct body_frame_rule {
  std::vector<std::string> left, right, lower, upper;
};

struct skeleton_template {
  std::string name;
  std::vector<segment_template> segments; ///< parents before children
  body_frame_rule frame;
};

namespace templates {

namespace detail {

inline void add_arm(skeleton_template& t, const std::string& side, const std::string& s) {
  const std::string root = t.segments.front().name;
  // The shoulder: a sphere fit of the elbow marker in the thorax, else 40 mm below the
  // marker on top of the shoulder.
  t.segments.push_back({side + "UpperArm", root, "ball", {s + "ELB"}, {s + "SHO"}, {0, 0, -40}, true, {}, {}, {}});
  // The forearm carries no marker: the elbow lies half an elbow width (30 mm) in front of the
  // marker on its back (in the reference pose, arms hanging); a saddle — flexion, then the
  // forearm's own turn — so that the twist is not shared, undecidably, with the wrist.
  t.segments.push_back({side + "ForeArm", side + "UpperArm", "saddle", {}, {s + "ELB"}, {0, 30, 0}, false,
                        {{1, 0, 0}, {0, 0, 1}}, {}, {}});
  t.segments.push_back({side + "Hand", side + "ForeArm", "saddle",
                        {s + "WRA", s + "WRB", s + "HAND", s + "THM1", s + "IDX1", s + "MDL1", s + "RNG1", s + "PNK1"},
                        {s + "WRA", s + "WRB"}, {0, 0, 0}, false, {{0, 1, 0}, {1, 0, 0}}, {}, {}});
  t.segments.push_back({side + "Thumb", side + "Hand", "saddle", {s + "THM2", s + "THM3"}, {s + "THM1"}, {0, 0, 0}, false,
                        {{0, 0, 1}, {1, 0, 0}}, {}, {}});
  // A finger: a circle fit of its tip in the hand, else 8 mm (a marker's radius and the skin)
  // below the marker on the back of its knuckle, towards the palm (the thigh, at rest).
  const char* fingers[4][2] = {{"Index", "IDX"}, {"Middle", "MDL"}, {"Ring", "RNG"}, {"Pinky", "PNK"}};
  const double palm_side = side == "Right" ? -8 : 8;
  for (const auto& f : fingers)
    t.segments.push_back(
        {side + f[0], side + "Hand", "hinge", {s + f[1] + "3"}, {s + f[1] + "1"}, {palm_side, 0, 0}, true, {{0, 1, 0}}, {}, {}});
}

} // namespace detail

/// The thesis's 41-marker upper body (the synthetic signer's set): thorax as the root (the
/// recording had no hip markers), head with the jaw, and for each side the upper arm (the
/// elbow marker), a forearm without markers, the hand (wrist pair, back of the hand, the
/// finger bases), the thumb (two markers: a saddle, since two markers on one line cannot
/// decide a twist) and four fingers (one tip marker each: a hinge at the knuckle).
inline skeleton_template thesis_upper_body() {
  skeleton_template t;
  t.name = "thesis-41";
  t.segments.push_back(
      {"Thorax", "", "free", {"C7", "T10", "CLAV", "STRN", "RBAK", "LSHO", "RSHO"}, {"C7", "CLAV"}, {0, 0, 0}, false, {}, {}, {}});
  // The neck: SCoRE of the head on the thorax when the head turns, else 40 mm above C7.
  t.segments.push_back({"Head", "Thorax", "ball", {"LFHD", "RFHD", "BHD"}, {"C7"}, {0, 0, 40}, true, {}, {}, {}});
  t.segments.push_back({"Jaw", "Head", "hinge", {"JAW"}, {"LFHD", "RFHD", "BHD"}, {0, 0, 0}, true, {{1, 0, 0}}, {}, {}});
  detail::add_arm(t, "Right", "R");
  detail::add_arm(t, "Left", "L");
  t.frame = {{"LSHO"}, {"RSHO"}, {"T10", "STRN"}, {"C7", "CLAV"}};
  return t;
}

/// The full body with three markers per finger of the shared sign-language take
/// M1_02_v2_gest1_sample0 (83 markers, Vicon naming): the pelvis (six waist markers) as the
/// root; thorax, head; for each side a shoulder (front and back shoulder markers), the upper
/// arm (UPA, lateral and medial elbow), the forearm (the two wrist markers and the extra one),
/// the hand (inner and outer hand, the finger bases), each finger as two segments (the
/// knuckle to the middle marker, the middle to the tip) and the thumb likewise; thigh, shank
/// and foot. Centres: SCoRE / SARA / sphere and circle fits where the motion decides, else the
/// anatomical rule — the elbow between its epicondyle markers, the wrist between its two wrist
/// markers, the knee between its two knee markers.
inline skeleton_template full_body_fingers() {
  skeleton_template t;
  t.name = "full-body-fingers-83";
  t.segments.push_back({"Pelvis", "", "free", {"LFWT", "LMWT", "LBWT", "RFWT", "RMWT", "RBWT"},
                        {"LFWT", "LMWT", "LBWT", "RFWT", "RMWT", "RBWT"}, {0, 0, 0}, false, {}, {}, {}});
  t.segments.push_back({"Thorax", "Pelvis", "ball", {"C7", "T10", "CLAV", "STRN"}, {"LBWT", "RBWT", "LFWT", "RFWT"}, {0, 0, 80},
                        true, {}, {}, {}});
  t.segments.push_back({"Head", "Thorax", "ball", {"ARIEL", "LFHD", "LBHD", "RFHD", "RBHD"}, {"C7"}, {0, 0, 40}, true, {}, {}, {}});
  for (const auto& [side, s] : {std::pair<std::string, std::string>{"Right", "R"}, {"Left", "L"}}) {
    t.segments.push_back({side + "Shoulder", "Thorax", "ball", {s + "FSH", s + "BSH"}, {"CLAV"}, {0, 0, 0}, false, {}, {}, {}});
    t.segments.push_back({side + "UpperArm", side + "Shoulder", "ball", {s + "UPA", s + "ELB", s + "IEL"}, {s + "FSH", s + "BSH"},
                          {0, 0, -40}, true, {}, {}, {}});
    // The forearm and the hand carry three markers each, which decide every turn: ball joints,
    // with no axes that would assume a reference posture.
    t.segments.push_back({side + "ForeArm", side + "UpperArm", "ball", {s + "OWR", s + "IWR", s + "WRE"}, {s + "ELB", s + "IEL"},
                          {0, 0, 0}, false, {}, {}, {}});
    t.segments.push_back({side + "Hand", side + "ForeArm", "ball",
                          {s + "IHAND", s + "OHAND", s + "IDX1", s + "MDL1", s + "RNG1", s + "PNK1", s + "THM1"},
                          {s + "OWR", s + "IWR"}, {0, 0, 0}, false, {}, {}, {}});
    const char* fingers[5][2] = {{"Thumb", "THM"}, {"Index", "IDX"}, {"Middle", "MDL"}, {"Ring", "RNG"}, {"Pinky", "PNK"}};
    for (const auto& f : fingers) {
      const std::string name = side + f[0], m = s + f[1];
      t.segments.push_back({name + "1", side + "Hand", "saddle", {m + "2"}, {m + "1"}, {0, 0, 0}, true, {{0, 1, 0}, {1, 0, 0}}, {}, {}});
      t.segments.push_back({name + "2", name + "1", "hinge", {m + "3"}, {m + "2"}, {0, 0, 0}, true, {{0, 1, 0}}, {}, {}});
    }
    t.segments.push_back({side + "Thigh", "Pelvis", "ball", {s + "HIP", s + "KNE", s + "KNI"}, {s + "HIP"}, {0, 0, 0}, true, {}, {}, {}});
    t.segments.push_back({side + "Shank", side + "Thigh", "hinge", {s + "SHN", s + "ANK"}, {s + "KNE", s + "KNI"}, {0, 0, 0}, true,
                          {{1, 0, 0}}, {}, {}});
    t.segments.push_back({side + "Foot", side + "Shank", "ball", {s + "HEL", s + "MT5", s + "MT1", s + "TOE"}, {s + "ANK"}, {0, 0, 0},
                          true, {}, {}, {}});
  }
  t.frame = {{"LFWT", "LMWT", "LBWT"}, {"RFWT", "RMWT", "RBWT"}, {"LFWT", "LBWT", "RFWT", "RBWT"}, {"C7", "CLAV"}};
  return t;
}

/// Plug-in-Gait full body (Vicon's marker set, as in the shared PiG recordings): pelvis (the
/// two ASIS and two PSIS markers, SACR where a take has it instead of or beside the PSIS) as the
/// root; thorax (C7, T10, CLAV, STRN, RBAK where there is one); head (four head markers); per
/// side the clavicle (the shoulder marker), the upper arm (elbow marker and the upper-arm wand, UPA, where
/// there is one), the forearm (its wand, FRA or FRM, where there is one), the hand (the two wrist
/// markers and FIN), thigh (THI, KNE), shank (TIB, ANK) and foot (HEE, TOE, MT5 where there is
/// one). The arms are built as the thesis's: a saddle elbow (flexion, then the forearm's turn)
/// and a saddle wrist, their axes for a reference pose with the arms at the sides.
///
/// The rule centres, where the motion does not decide them, are Plug-in-Gait's offsets at an
/// adult's typical sizes rather than a subject's measured widths: the hip from the ASIS as the
/// Davis regression gives it for a 250 mm pelvis (35 mm medial, 55 mm back, 75 mm down), the
/// knee 55 mm medial of KNE (half a 100 mm knee and a marker), the ankle 40 mm medial of ANK,
/// the elbow 40 mm medial of ELB, the shoulder 50 mm below SHO, the neck 40 mm above C7.
inline skeleton_template plug_in_gait() {
  skeleton_template t;
  t.name = "plug-in-gait";
  const auto segment = [&](std::string name, std::string parent, std::string kind, std::vector<std::string> markers,
                           std::vector<std::string> centre, body_direction offset, bool functional,
                           std::vector<body_direction> axes, std::vector<std::string> optional) {
    segment_template s;
    s.name = std::move(name);
    s.parent = std::move(parent);
    s.kind = std::move(kind);
    s.markers = std::move(markers);
    s.centre = std::move(centre);
    s.centre_offset_mm = offset;
    s.functional = functional;
    s.axes = std::move(axes);
    s.optional_markers = std::move(optional);
    t.segments.push_back(std::move(s));
  };
  segment("Pelvis", "", "free", {"LASI", "RASI", "LPSI", "RPSI"}, {"LASI", "RASI", "LPSI", "RPSI"}, {0, 0, 0}, false, {}, {"SACR"});
  segment("Thorax", "Pelvis", "ball", {"C7", "T10", "CLAV", "STRN"}, {"LASI", "RASI", "LPSI", "RPSI"}, {0, 0, 80}, true,
          {}, {"RBAK"});
  segment("Head", "Thorax", "ball", {"LFHD", "RFHD", "LBHD", "RBHD"}, {"C7"}, {0, 0, 40}, true, {}, {});
  for (const auto& [side, s] : {std::pair<std::string, std::string>{"Right", "R"}, {"Left", "L"}}) {
    const double medial = side == "Right" ? -1 : 1;
    // The shoulder marker rides on the clavicle, which lifts and swings forward as the arm
    // rises (a tennis serve): a saddle at the top of the sternum, elevation about the forward
    // axis, then protraction about the vertical.
    segment(side + "Shoulder", "Thorax", "saddle", {s + "SHO"}, {"CLAV"}, {0, 0, 0}, false, {{0, 1, 0}, {0, 0, 1}}, {});
    segment(side + "UpperArm", side + "Shoulder", "ball", {s + "ELB"}, {s + "SHO"}, {0, 0, -50}, true, {}, {s + "UPA"});
    segment(side + "ForeArm", side + "UpperArm", "ball", {}, {s + "ELB"}, {40 * medial, 0, 0}, true, {}, {s + "FRA", s + "FRM"});
    segment(side + "Hand", side + "ForeArm", "ball", {s + "WRA", s + "WRB", s + "FIN"}, {s + "WRA", s + "WRB"}, {0, 0, 0}, false, {}, {});
  }
  for (const auto& [side, s] : {std::pair<std::string, std::string>{"Right", "R"}, {"Left", "L"}}) {
    const double medial = side == "Right" ? -1 : 1;
    segment(side + "Thigh", "Pelvis", "ball", {s + "THI", s + "KNE"}, {s + "ASI"}, {35 * medial, -55, -75}, true, {}, {});
    segment(side + "Shank", side + "Thigh", "hinge", {s + "TIB", s + "ANK"}, {s + "KNE"}, {55 * medial, 0, 0}, true, {{1, 0, 0}}, {});
    segment(side + "Foot", side + "Shank", "ball", {s + "HEE", s + "TOE"}, {s + "ANK"}, {40 * medial, 0, 0}, true, {}, {s + "MT5"});
  }
  t.frame = {{"LASI", "LPSI"}, {"RASI", "RPSI"}, {"LASI", "RASI", "LPSI", "RPSI"}, {"C7", "CLAV"}};
  return t;
}

/// The names of the built-in templates, for messages and the command line.
inline std::vector<std::string> names() { return {"thesis-41", "full-body-fingers-83", "plug-in-gait"}; }

/// The built-in template named `name`; throws listing the names there are.
inline skeleton_template by_name(const std::string& name) {
  if (name == "thesis-41") return thesis_upper_body();
  if (name == "full-body-fingers-83") return full_body_fingers();
  if (name == "plug-in-gait") return plug_in_gait();
  std::string known;
  for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
  gapless::detail::fail("no built-in skeleton template '" + name + "'; there are " + known + ", or give a template file (JSON)");
}

} // namespace templates
} // namespace gapless::skeleton
