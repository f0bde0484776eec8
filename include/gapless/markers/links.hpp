// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Links for drawing: which markers of the known marker sets are joined by a line in a stick
/// figure, and the pairs of a take's markers that those rules join.

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/markers/names.hpp"

namespace gapless::markers {

/// Two markers joined by a line, as indices into a list of marker names (the smaller first).
using marker_pair = std::pair<index_type, index_type>;

/// One line of the built-in stick figure: the first marker present of `from` to the first
/// present of `to`. '|' separates alternatives, '*' stands for L and for R.
struct link_rule {
  std::string_view from, to;
};

/// The built-in stick figure. The names are the thesis's 41 (LFHD … RPNK3), Plug-in-Gait's
/// upper and lower body, and Vicon's hand and finger set (LOWR, LIHAND, LIDX2, …). Markers no
/// rule names are drawn as dots.
inline constexpr link_rule stick_figure_rules[] = {
    // head and neck
    {"LFHD", "RFHD"}, {"LBHD", "RBHD"}, {"LFHD", "LBHD|BHD"}, {"RFHD", "RBHD|BHD"}, {"JAW", "LFHD"}, {"JAW", "RFHD"},
    {"ARIEL", "LFHD"}, {"ARIEL", "RFHD"}, {"ARIEL", "LBHD|BHD"}, {"ARIEL", "RBHD"}, {"C7", "BHD|LBHD"}, {"C7", "RBHD"},
    // trunk
    {"C7", "T10"}, {"C7", "CLAV"}, {"CLAV", "STRN"}, {"T10", "STRN"}, {"RBAK", "T10"},
    // shoulders, arms, wrists
    {"*SHO|*FSH", "CLAV"}, {"*SHO|*FSH", "C7"}, {"*FSH", "*BSH"}, {"*SHO|*FSH", "*ELB"}, {"*UPA", "*ELB"},
    {"*IEL", "*ELB"}, {"*ELB", "*WRA|*OWR"}, {"*ELB", "*WRB|*IWR"}, {"*WRA|*OWR", "*WRB|*IWR"},
    // back of the hand
    {"*WRA|*OWR", "*HAND|*OHAND|*FIN"}, {"*WRB|*IWR", "*HAND|*IHAND|*FIN"}, {"*FIN", "*HAND"}, {"*IHAND", "*OHAND"},
    {"*HAND|*OHAND", "*IDX1"}, {"*HAND|*IHAND", "*PNK1"}, {"*IDX1", "*MDL1"}, {"*MDL1", "*RNG1"}, {"*RNG1", "*PNK1"},
    // fingers: knuckle (1), middle (2), tip (3); a tip without its knuckle hangs from the hand
    {"*IDX1", "*IDX2|*IDX3"}, {"*IDX2", "*IDX3"}, {"*IDX2", "*IDX1|*HAND|*FIN"}, {"*IDX3", "*IDX2|*IDX1|*HAND|*FIN"},
    {"*MDL1", "*MDL2|*MDL3"}, {"*MDL2", "*MDL3"}, {"*MDL2", "*MDL1|*HAND|*FIN"}, {"*MDL3", "*MDL2|*MDL1|*HAND|*FIN"},
    {"*RNG1", "*RNG2|*RNG3"}, {"*RNG2", "*RNG3"}, {"*RNG2", "*RNG1|*HAND|*FIN"}, {"*RNG3", "*RNG2|*RNG1|*HAND|*FIN"},
    {"*PNK1", "*PNK2|*PNK3"}, {"*PNK2", "*PNK3"}, {"*PNK2", "*PNK1|*HAND|*FIN"}, {"*PNK3", "*PNK2|*PNK1|*HAND|*FIN"},
    // thumb: base (1), middle (2), tip (3)
    {"*THM1", "*WRA|*OWR|*HAND"}, {"*THM1", "*THM2|*THM3"}, {"*THM2", "*THM3"}, {"*THM2", "*THM1|*HAND|*FIN"},
    {"*THM3", "*THM2|*THM1|*HAND|*FIN"},
    // pelvis and legs (Plug-in-Gait; Vicon's waist markers)
    {"LASI", "RASI"}, {"LPSI", "RPSI"}, {"*ASI", "*PSI|SACR"}, {"LFWT", "RFWT"}, {"LBWT", "RBWT"}, {"*FWT", "*MWT"},
    {"*MWT", "*BWT"}, {"*HIP", "*FWT|*ASI"}, {"*ASI|*HIP|*FWT", "*KNE"}, {"*THI", "*KNE"}, {"*KNI", "*KNE"}, {"*KNE", "*ANK"},
    {"*TIB|*SHN", "*ANK"}, {"*ANK", "*HEE|*HEL"}, {"*HEE|*HEL", "*TOE"}, {"*ANK", "*TOE"}, {"*MT1", "*TOE"},
    {"*MT5", "*TOE"},
};

namespace detail {

/// The first of "A|B|C" (with '*' replaced by `side`) that `markers` holds.
inline std::optional<index_type> first_present(std::string_view alternatives, char side,
                                               const std::map<std::string, index_type>& markers) {
  std::stringstream in{std::string(alternatives)};
  for (std::string name; std::getline(in, name, '|');) {
    std::replace(name.begin(), name.end(), '*', side);
    if (auto it = markers.find(name); it != markers.end()) return it->second;
  }
  return std::nullopt;
}

} // namespace detail

/// The lines of the built-in stick figure (`stick_figure_rules`) between the markers `names`,
/// as index pairs into `names`. Names are matched by their upper-cased base within each
/// subject ("Subject:LWRA" links only to markers of "Subject"); a rule with '*' is tried for
/// L and for R. O(names · log names + subjects · rules · log names).
inline std::set<marker_pair> stick_figure_links(const std::vector<std::string>& names) {
  std::set<marker_pair> out;
  for (const auto& [subject, markers] : by_subject(names))
    for (const auto& rule : stick_figure_rules) {
      const bool sided = rule.from.find('*') != std::string_view::npos || rule.to.find('*') != std::string_view::npos;
      for (char side : sided ? std::string_view("LR") : std::string_view("-")) {
        const auto a = detail::first_present(rule.from, side, markers);
        const auto b = detail::first_present(rule.to, side, markers);
        if (a && b && *a != *b) out.insert(std::minmax(*a, *b));
      }
    }
  return out;
}

} // namespace gapless::markers
