// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Which markers of a take are the hands and which the trunk: given by name, found by the
/// naming rules of `names.hpp`, or guessed from the movement (the hands move most, the trunk
/// least), with the reason a guess by movement is refused.

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <functional>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/detail/numbers.hpp"
#include "gapless/core/error.hpp"
#include "gapless/markers/names.hpp"
#include "gapless/metrics/compare.hpp"

namespace gapless::markers {

namespace detail {

/// Marker indices of `names`; throws naming an absent marker and the ones there are.
template <std::floating_point Real>
std::vector<index_type> indices_of(const clip<Real>& c, const std::vector<std::string>& names) {
  std::vector<index_type> out;
  out.reserve(names.size());
  for (const auto& n : names) out.push_back(c.marker_index(n));
  return out;
}

/// The `count` markers with the shortest (`shortest`) or longest path in the take.
template <std::floating_point Real>
std::vector<index_type> by_path_length(const clip<Real>& c, std::size_t count, bool shortest) {
  std::vector<std::pair<double, index_type>> lengths;
  for (index_type m = 0; m < c.markers(); ++m) lengths.emplace_back(metrics::path_length(c.marker(m)), m);
  std::sort(lengths.begin(), lengths.end());
  if (!shortest) std::reverse(lengths.begin(), lengths.end());
  std::vector<index_type> out;
  for (std::size_t i = 0; i < lengths.size() && i < count; ++i) out.push_back(lengths[i].second);
  std::sort(out.begin(), out.end());
  return out;
}

/// Whether marker m has at least two valid frames.
template <std::floating_point Real>
bool has_data(const clip<Real>& c, index_type m) {
  index_type valid = 0;
  for (index_type r = 0; r < c.frames() && valid < 2; ++r) valid += c.is_gap(r, m) ? 0 : 1;
  return valid >= 2;
}

} // namespace detail

/// How `guess_hands` chose the hand markers.
enum class hands_rule { given, by_name, by_movement };

/// The hand markers of a take, how they were chosen, and — for a guess by movement that makes
/// no sense — why it is refused.
struct hand_choice {
  std::vector<index_type> markers;
  hands_rule rule = hands_rule::given;
  /// Empty when the choice stands; else why the guess is refused (`hand_markers` throws it).
  std::string refused;

  /// "LWRA, RWRA (by name)", "M6, M7 (by movement: the 2 markers with the longest path)",
  /// "RFIN (given)".
  template <std::floating_point Real>
  std::string describe(const clip<Real>& c) const {
    std::string out;
    for (std::size_t i = 0; i < markers.size(); ++i) out += (i ? ", " : "") + c.marker_name(markers[i]);
    return out + (rule == hands_rule::given     ? " (given)"
                  : rule == hands_rule::by_name ? " (by name)"
                                                : " (by movement: the " + std::to_string(markers.size()) +
                                                      " markers with the longest path)");
  }
};

/// The hand markers of a take. With `names` given, exactly those (`given`; throws naming a
/// marker the take lacks). Else, among the markers with at least two valid frames: those whose
/// name (after any "Subject:" prefix) matches the first of `hand_name_rules` that any does —
/// HAND in at most 6 letters (RHAND, LHAND of the thesis; LIHAND, ROHAND of Vicon's finger
/// sets), else WR in at most 5 (wrist markers RWRA, LIWR, …) (`by_name`); else the two with
/// the longest path (`by_movement`). A guess by movement is refused (`refused` says why) when
/// a guessed marker is named like a marker that is not at the end of an arm (head RFHD, leg
/// LTH2 or LKNE, trunk C7, elbow; `non_hand_part`) or is among the highest tenth (at least the
/// highest one) of the markers by median height along `vertical_axis`: the head, not a hand. A
/// take with no marker of two valid frames is refused too. O(frames × markers).
template <std::floating_point Real>
hand_choice guess_hands(const clip<Real>& c, const std::vector<std::string>& names = {},
                        axis vertical_axis = axis::z) {
  const int vertical = static_cast<int>(vertical_axis);
  gapless::detail::expects(vertical >= 0 && vertical <= 2, [&] {
    return "guess_hands: vertical_axis " + std::to_string(vertical) + " is not x, y or z";
  });
  if (!names.empty()) return {detail::indices_of(c, names), hands_rule::given, {}};
  std::vector<index_type> with_data;
  for (index_type m = 0; m < c.markers(); ++m)
    if (detail::has_data(c, m)) with_data.push_back(m);
  if (with_data.empty())
    return {{}, hands_rule::by_movement, "no marker of the take's " + std::to_string(c.markers()) +
                                             " has two valid frames: there are no hands to find"};
  for (const auto& [key, longest] : hand_name_rules) {
    std::vector<index_type> found;
    for (index_type m : with_data)
      if (const std::string l = marker_label(c.marker_name(m)); l.size() <= longest && l.find(key) != std::string::npos)
        found.push_back(m);
    if (!found.empty()) return {found, hands_rule::by_name, {}};
  }
  std::vector<std::pair<double, index_type>> lengths, heights;
  for (index_type m : with_data) {
    lengths.emplace_back(metrics::path_length(c.marker(m)), m);
    std::vector<double> h;
    h.reserve(static_cast<std::size_t>(c.frames()));
    for (index_type r = 0; r < c.frames(); ++r) h.push_back(double(c.data()(r, 3 * m + vertical)));
    heights.emplace_back(gapless::detail::median(std::move(h)), m);
  }
  std::sort(lengths.begin(), lengths.end(), std::greater<>{});
  std::sort(heights.begin(), heights.end(), std::greater<>{});
  hand_choice out{{}, hands_rule::by_movement, {}};
  for (std::size_t i = 0; i < lengths.size() && i < 2; ++i) out.markers.push_back(lengths[i].second);
  std::sort(out.markers.begin(), out.markers.end());
  const std::size_t highest = std::max<std::size_t>(1, heights.size() / 10);
  std::string why;
  for (index_type m : out.markers) {
    const std::string& name = c.marker_name(m);
    if (const auto part = non_hand_part(marker_label(name)); !part.empty())
      why += (why.empty() ? "" : "; ") + name + " is named like a " + std::string(part) + " marker";
    else if (heights.size() >= 4)
      for (std::size_t i = 0; i < highest; ++i)
        if (heights[i].second == m)
          why += (why.empty() ? "" : "; ") + name + " is among the highest markers of the body (median height " +
                 gapless::detail::fixed(heights[i].first) + " mm)";
  }
  if (!why.empty()) {
    std::string guessed;
    for (index_type m : out.markers) guessed += (guessed.empty() ? "" : ", ") + c.marker_name(m);
    out.refused = "no marker is named like a hand (HAND) or wrist (WR), and the markers that move most, " + guessed +
                  ", are not hands: " + why;
  }
  return out;
}

/// The hand markers `guess_hands` chooses; throws its reason when it refuses the guess.
template <std::floating_point Real>
std::vector<index_type> hand_markers(const clip<Real>& c, const std::vector<std::string>& names = {},
                                     axis vertical_axis = axis::z) {
  auto choice = guess_hands(c, names, vertical_axis);
  gapless::detail::expects(choice.refused.empty(), [&] {
    return "hand_markers: " + choice.refused + "; name the hand markers (the hands option)";
  });
  return std::move(choice.markers);
}

/// The trunk markers of a take when `names` is empty: the Plug-in-Gait trunk and pelvis
/// markers present (`plug_in_gait_trunk`: C7, T10, CLAV, STRN, RBAK, LSHO, RSHO, LASI, RASI,
/// LPSI, RPSI, SACR, with or without a "Subject:" prefix), else the quarter of the markers (at least 3) with the shortest path —
/// the ones that move least are the body, not the hands. With `names` given, exactly those.
template <std::floating_point Real>
std::vector<index_type> trunk_markers(const clip<Real>& c, const std::vector<std::string>& names = {}) {
  if (!names.empty()) return detail::indices_of(c, names);
  std::vector<index_type> found;
  for (index_type m = 0; m < c.markers(); ++m)
    if (std::find(std::begin(plug_in_gait_trunk), std::end(plug_in_gait_trunk), marker_label(c.marker_name(m))) !=
        std::end(plug_in_gait_trunk))
      found.push_back(m);
  if (found.size() >= 2) return found;
  gapless::detail::expects(c.markers() > 0, [] { return std::string("trunk_markers: the clip has no markers"); });
  return detail::by_path_length(c, std::max<std::size_t>(3, static_cast<std::size_t>(c.markers()) / 4), true);
}

} // namespace gapless::markers
