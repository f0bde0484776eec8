// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What marker names say: a name split into its subject ("Subject:LWRA") and its label, the
/// label normalised for matching (upper case), and the named sets that the rest of `markers/`
/// matches against — the Plug-in-Gait trunk and pelvis markers, the hand and wrist naming of
/// the thesis, Vicon and Qualisys, and the body parts a label names when it is not a hand.

#include <cctype>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"

namespace gapless::markers {

namespace detail {

/// `s` upper-cased (ASCII), for matching marker names whatever their case.
inline std::string upper(std::string_view s) {
  std::string out(s);
  for (char& ch : out) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return out;
}

} // namespace detail

/// A marker name split at its last ':' ("Subject:LWRA" → subject "Subject", base "LWRA"),
/// the base upper-cased for matching.
struct marker_label_parts {
  std::string subject, base;
};

/// `name` split into subject (empty when there is no ':') and upper-cased base.
inline marker_label_parts label_parts(const std::string& name) {
  const auto colon = name.rfind(':');
  if (colon == std::string::npos) return {"", detail::upper(name)};
  return {name.substr(0, colon), detail::upper(name.substr(colon + 1))};
}

/// The name without a "Subject:" prefix, upper-cased.
inline std::string marker_label(const std::string& full) { return label_parts(full).base; }

/// Base name (`label_parts`) → index into `names`, per subject (the prefix before ':'; "" when
/// there is none). A base that occurs twice in one subject keeps its first index.
using names_by_subject = std::map<std::string, std::map<std::string, index_type>>;

inline names_by_subject by_subject(const std::vector<std::string>& names) {
  names_by_subject out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto l = label_parts(names[i]);
    out[l.subject].emplace(std::move(l.base), static_cast<index_type>(i));
  }
  return out;
}

/// The Plug-in-Gait trunk and pelvis markers, as `trunk_markers` matches them (the whole
/// name, upper-cased).
inline constexpr std::string_view plug_in_gait_trunk[] = {"C7",   "T10",  "CLAV", "STRN", "RBAK", "LSHO",
                                                          "RSHO", "LASI", "RASI", "LPSI", "RPSI", "SACR"};

/// A label names a hand marker when it contains `key` and has at most `longest` letters.
struct hand_name_rule {
  std::string_view key;
  std::size_t longest;
};

/// The hand naming rules `guess_hands` tries in order: HAND in at most 6 letters (RHAND, LHAND
/// of the thesis; LIHAND, ROHAND of Vicon's finger sets), else WR in at most 5 (wrist markers
/// RWRA, LIWR, …). Short names only, so that model outputs stored as points (LWristAngles,
/// RHandPower) are not taken for markers.
inline constexpr hand_name_rule hand_name_rules[] = {{"HAND", 6}, {"WR", 5}};

/// The body part a marker's label names when it is not the end of an arm ("head", "trunk",
/// "leg", "elbow or upper arm"; Plug-in-Gait, Vicon and Qualisys conventions), else empty.
/// `label` is upper case without a subject prefix (`marker_label`).
inline std::string_view non_hand_part(const std::string& label) {
  auto has = [&](std::string_view key) { return label.find(key) != std::string::npos; };
  auto ends_with = [&](std::string_view key) { return label.size() >= key.size() && label.ends_with(key); };
  if (has("HAND") || has("WR") || has("FIN") || has("THUMB") || has("PALM")) return {};
  if (has("HEAD") || ends_with("FHD") || ends_with("BHD") || has("NOSE")) return "head";
  if (has("THI") || has("KNE") || has("TIB") || has("ANK") || has("HEE") || has("TOE") || has("FOOT") || has("SHANK") ||
      has("HIP") || has("MT1") || has("MT2") || has("MT5") || has("CAL"))
    return "leg";
  // LTH2, RSH1: thigh and shank cluster markers.
  for (std::string_view key : {"TH", "SH"})
    if (const auto at = label.find(key);
        at != std::string::npos && at + 2 < label.size() && std::isdigit(static_cast<unsigned char>(label[at + 2])))
      return "leg";
  if (label == "C7" || label == "T10" || has("CLAV") || has("STRN") || has("BAK") || has("SACR") || has("ASI") ||
      has("PSI") || has("SHO") || has("PELV") || has("STERN"))
    return "trunk";
  if (has("ELB") || has("UPA") || has("HUM")) return "elbow or upper arm";
  return {};
}

} // namespace gapless::markers
