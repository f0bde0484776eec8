// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Links for drawing: which markers of the known marker sets are joined by a line in a stick
/// figure, and the pairs of a take's markers that those rules join.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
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
/// upper and lower body (with its optional LFRA, LUPA, LBAK, SACR, LMT5), Vicon's hand and
/// finger set (LOWR, LIHAND, LIDX2, …) and waist markers (LFWT, LMWT, LBWT), Qualisys's
/// sports and gait set (L_IAS, L_IPS, SNJ, SXS, TV8, CV7, L_HDF, L_SAJ, L_HLE, L_RSP, L_FTC,
/// L_FLE, L_FAL, L_FCC, L_FM1, …), ART's body (PELV, LLSP … NECK, HEAD, LUAR, LLAR, LHAN,
/// LULE, LLLE, LFOO) and the ISB shoulder set's trunk (ASISl, PSISr, STER, XIPH, T1). The trunk
/// is joined to the pelvis (the sternum to the front, T10 to the back). Markers no rule names
/// are drawn as dots (or joined by `rigid_links`).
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
    {"*MT5", "*TOE"}, {"*MAL", "*ANK"}, {"*MAL", "*HEE"}, {"*MT1", "*MT5"},
    // Plug-in-Gait's optional markers: forearm, back, clavicle
    {"*FRA", "*ELB"}, {"*FRA", "*WRA|*WRB"}, {"*BAK", "T10"}, {"LCLA", "RCLA"}, {"*CLA", "C7"}, {"*CLA", "*SHO"},
    // the trunk joined to the pelvis: front to the ASIS (or the front waist), back to the
    // sacrum or PSIS (or the back waist)
    {"STRN|CLAV", "*ASI|*FWT"}, {"T10|C7", "SACR|*PSI|*BWT"},
    // Qualisys: head, trunk, arms, pelvis, legs ('_' after the side)
    {"L_HDF", "R_HDF"}, {"L_HDB", "R_HDB"}, {"*_HDF", "*_HDB"}, {"CV7", "*_HDB"}, {"CV7", "TV8"}, {"CV7", "SNJ"},
    {"SNJ", "SXS"}, {"TV8", "SXS"}, {"*_SAJ", "SNJ"}, {"*_SAJ", "CV7"}, {"*_SCAP", "TV8"}, {"*_SAJ", "*_HLE"},
    {"*_HLE", "*_HME"}, {"*_HLE", "*_RSP"}, {"*_HME", "*_UHE"}, {"*_RSP", "*_UHE"}, {"*_RSP", "*_HM2"},
    {"*_UHE", "*_HM5"}, {"*_HM2", "*_HM5"}, {"L_IAS", "R_IAS"}, {"L_IPS", "R_IPS"}, {"*_IAS", "*_IPS"},
    {"SXS|SNJ", "*_IAS"}, {"TV8|CV7", "*_IPS"}, {"*_FTC", "*_IAS"}, {"*_FTC", "*_FLE"}, {"*_FLE", "*_FME"},
    {"*_FLE", "*_FAX"}, {"*_FLE", "*_FAL"}, {"*_TTC", "*_FAX"}, {"*_FME", "*_TAM"}, {"*_FAL", "*_TAM"},
    {"*_FAL", "*_FCC"}, {"*_FCC", "*_FM1"}, {"*_FCC", "*_FM5"}, {"*_FM1", "*_FM5"},
    // ART: spine up from the pelvis, arms, legs
    {"PELV", "LLSP"}, {"LLSP", "ULSP"}, {"ULSP", "LTSP"}, {"LTSP", "UTSP"}, {"UTSP", "NECK"}, {"NECK", "HEAD"},
    {"*SHO", "NECK"}, {"*SHO", "*UAR"}, {"*UAR", "*LAR"}, {"*LAR", "*HAN"}, {"PELV", "*ULE"}, {"*ULE", "*LLE"},
    {"*LLE", "*FOO"},
    // the ISB shoulder set (side after the name: ASISl, PSISr)
    {"ASISL", "ASISR"}, {"PSISL", "PSISR"}, {"ASIS*", "PSIS*"}, {"STER", "XIPH"}, {"T1", "T10"}, {"STER", "T1"},
    {"XIPH", "ASIS*"}, {"T10", "PSIS*"},
};

/// The suffixes of a model's segment axis points: Plug-in-Gait writes each segment's origin,
/// anterior, lateral and proximal points (PELO, PELA, PELL, PELP; LFEO … LFEP) beside the
/// markers. They are positions, but of the model's axes, not of the body's surface.
inline constexpr std::string_view virtual_axis_suffixes[] = {"O", "A", "L", "P"};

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

/// The indices of `names` that are a model's segment axis points: every name whose base
/// (`label_parts`, within its subject) is a stem of at least two characters followed by one of
/// `virtual_axis_suffixes`, where the subject has the stem with every one of them (PELO, PELA,
/// PELL and PELP all present). Ascending. O(names · log names).
inline std::vector<index_type> virtual_axis_points(const std::vector<std::string>& names) {
  std::set<index_type> out;
  for (const auto& [subject, markers] : by_subject(names))
    for (const auto& [base, index] : markers) {
      if (base.size() < 3 || base.substr(base.size() - 1) != virtual_axis_suffixes[0]) continue;
      const std::string stem = base.substr(0, base.size() - 1);
      std::vector<index_type> group;
      for (const auto suffix : virtual_axis_suffixes)
        if (auto it = markers.find(stem + std::string(suffix)); it != markers.end()) group.push_back(it->second);
      if (group.size() == std::size(virtual_axis_suffixes)) out.insert(group.begin(), group.end());
    }
  return {out.begin(), out.end()};
}

/// Options of `rigid_links`.
struct rigid_link_options {
  index_type neighbours = 3;          ///< each marker's nearest markers (by mean distance) that may be joined to it
  double max_variation = 0.06;        ///< the largest standard deviation of a pair's distance, over its mean
  index_type sampled_frames = 400;    ///< at most this many frames, evenly spaced, are measured
  double min_shared_fraction = 0.25;  ///< of the sampled frames, where both markers must be seen
};

/// Links inferred from rigid distances, for marker sets no rule knows: each marker of `loose`
/// is joined to those of its `neighbours` nearest markers (among `loose` and `anchors`, by the
/// mean distance over the frames where both are seen) whose distance varies little over the
/// take — its standard deviation at most `max_variation` of its mean — so markers on one
/// segment (a thigh cluster, a wand, a box) are joined and markers across a joint are not.
/// Distances are measured on at most `sampled_frames` evenly spaced frames; a pair seen
/// together on fewer than `min_shared_fraction` of them (or fewer than 3) is never joined.
/// Indices are the clip's; pairs have the smaller first. O(|loose| · (|loose| + |anchors|) ·
/// sampled_frames).
template <std::floating_point Real>
std::set<marker_pair> rigid_links(const clip<Real>& c, const std::vector<index_type>& loose,
                                  const std::vector<index_type>& anchors = {}, const rigid_link_options& options = {}) {
  std::set<marker_pair> out;
  if (c.frames() == 0 || loose.empty()) return out;
  const index_type samples = std::max<index_type>(1, std::min(options.sampled_frames, c.frames()));
  std::vector<index_type> rows(static_cast<std::size_t>(samples));
  for (index_type k = 0; k < samples; ++k)
    rows[static_cast<std::size_t>(k)] = samples == 1 ? 0 : k * (c.frames() - 1) / (samples - 1);
  std::vector<index_type> all = loose;
  for (index_type a : anchors)
    if (std::find(all.begin(), all.end(), a) == all.end()) all.push_back(a);
  const auto min_shared = std::max<double>(3.0, options.min_shared_fraction * static_cast<double>(samples));
  struct measured {
    double mean, variation;
    index_type other;
  };
  for (index_type u : loose) {
    std::vector<measured> near;
    for (index_type v : all) {
      if (v == u) continue;
      double sum = 0, sum_squares = 0;
      index_type n = 0;
      for (index_type r : rows) {
        if (c.is_gap(r, u) || c.is_gap(r, v)) continue;
        const double d = static_cast<double>((c.position(r, u) - c.position(r, v)).norm());
        sum += d;
        sum_squares += d * d;
        ++n;
      }
      if (static_cast<double>(n) < min_shared) continue;
      const double mean = sum / static_cast<double>(n);
      if (!(mean > 0)) continue;
      const double variance = std::max(0.0, sum_squares / static_cast<double>(n) - mean * mean);
      near.push_back({mean, std::sqrt(variance) / mean, v});
    }
    const auto keep = std::min(near.size(), static_cast<std::size_t>(std::max<index_type>(0, options.neighbours)));
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(keep), near.end(),
                      [](const measured& a, const measured& b) { return a.mean < b.mean; });
    for (std::size_t k = 0; k < keep; ++k)
      if (near[k].variation <= options.max_variation) out.insert(std::minmax(u, near[k].other));
  }
  return out;
}

} // namespace gapless::markers
