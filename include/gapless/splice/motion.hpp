// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What splicing measures on a take: which markers are the hands and the trunk, the hands'
/// speed and height, and the take cut into single movements (speed minimum to speed minimum)
/// from which durations and arch heights are learned.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <concepts>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/metrics/compare.hpp"
#include "gapless/metrics/smoothness.hpp"

namespace gapless::splice {

/// A sign: a whole take and the rows [begin, end) of it that are the sign itself. The rows
/// outside are context (the movement from and back to rest) that a transition may read.
template <std::floating_point Real>
struct sign {
  clip<Real> take;
  index_type begin = 0;
  index_type end = 0;

  index_type frames() const noexcept { return end - begin; }
};

/// The whole take as the sign (no trimming).
template <std::floating_point Real>
sign<Real> whole_take(clip<Real> take) {
  const index_type n = take.frames();
  return {std::move(take), 0, n};
}

namespace detail {

/// `v` with `digits` decimals, for notes and reports.
inline std::string fixed(double v, int digits = 1) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

/// The median of the finite values of `v` (the upper one of an even count); NaN for none.
inline double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

inline std::string upper(std::string_view s) {
  std::string out(s);
  for (char& ch : out) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return out;
}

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

namespace detail {

/// The name without a "Subject:" prefix, upper-cased.
inline std::string marker_label(const std::string& full) {
  const auto colon = full.rfind(':');
  return upper(colon == std::string::npos ? full : full.substr(colon + 1));
}

/// The body part a marker's label names when it is not the end of an arm ("head", "trunk",
/// "leg", "elbow or upper arm"; Plug-in-Gait, Vicon and Qualisys conventions), else empty.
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

/// Whether marker m has at least two valid frames.
template <std::floating_point Real>
bool has_data(const clip<Real>& c, index_type m) {
  index_type valid = 0;
  for (index_type r = 0; r < c.frames() && valid < 2; ++r) valid += c.is_gap(r, m) ? 0 : 1;
  return valid >= 2;
}

} // namespace detail

/// The hand markers of a take. With `names` given, exactly those (`given`; throws naming a
/// marker the take lacks). Else, among the markers with at least two valid frames: those whose
/// name (after any "Subject:" prefix) contains HAND in at most 6 letters (RHAND, LHAND of the
/// thesis; LIHAND, ROHAND of Vicon's finger sets), else WR in at most 5 (wrist markers RWRA,
/// LIWR, …) (`by_name`); else the two with the longest path (`by_movement`). A guess by
/// movement is refused (`refused` says why) when a guessed marker is named like a marker that
/// is not at the end of an arm (head RFHD, leg LTH2 or LKNE, trunk C7, elbow; `non_hand_part`)
/// or is among the highest tenth (at least the highest one) of the markers by median height
/// along `vertical_axis`: the head, not a hand. A take with no marker of two valid frames is
/// refused too. O(frames × markers).
template <std::floating_point Real>
hand_choice guess_hands(const clip<Real>& c, const std::vector<std::string>& names = {}, int vertical_axis = 2) {
  gapless::detail::expects(vertical_axis >= 0 && vertical_axis <= 2, [&] {
    return "guess_hands: vertical_axis " + std::to_string(vertical_axis) + " is not 0, 1 or 2";
  });
  if (!names.empty()) return {detail::indices_of(c, names), hands_rule::given, {}};
  std::vector<index_type> with_data;
  for (index_type m = 0; m < c.markers(); ++m)
    if (detail::has_data(c, m)) with_data.push_back(m);
  if (with_data.empty())
    return {{}, hands_rule::by_movement, "no marker of the take's " + std::to_string(c.markers()) +
                                             " has two valid frames: there are no hands to find"};
  // Short names only, so that model outputs stored as points (LWristAngles, RHandPower) are
  // not taken for markers.
  for (const auto& [key, longest] : {std::pair<std::string_view, std::size_t>{"HAND", 6}, {"WR", 5}}) {
    std::vector<index_type> found;
    for (index_type m : with_data)
      if (const std::string l = detail::marker_label(c.marker_name(m)); l.size() <= longest && l.find(key) != std::string::npos)
        found.push_back(m);
    if (!found.empty()) return {found, hands_rule::by_name, {}};
  }
  std::vector<std::pair<double, index_type>> lengths, heights;
  for (index_type m : with_data) {
    lengths.emplace_back(metrics::path_length(c.marker(m)), m);
    std::vector<double> h;
    h.reserve(static_cast<std::size_t>(c.frames()));
    for (index_type r = 0; r < c.frames(); ++r) h.push_back(double(c.data()(r, 3 * m + vertical_axis)));
    heights.emplace_back(detail::median(std::move(h)), m);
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
    if (const auto part = detail::non_hand_part(detail::marker_label(name)); !part.empty())
      why += (why.empty() ? "" : "; ") + name + " is named like a " + std::string(part) + " marker";
    else if (heights.size() >= 4)
      for (std::size_t i = 0; i < highest; ++i)
        if (heights[i].second == m)
          why += (why.empty() ? "" : "; ") + name + " is among the highest markers of the body (median height " +
                 detail::fixed(heights[i].first) + " mm)";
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
                                     int vertical_axis = 2) {
  auto choice = guess_hands(c, names, vertical_axis);
  gapless::detail::expects(choice.refused.empty(), [&] {
    return "hand_markers: " + choice.refused + "; name the hand markers (the hands option)";
  });
  return std::move(choice.markers);
}

/// The trunk markers of a take when `names` is empty: the Plug-in-Gait trunk and pelvis
/// markers present (C7, T10, CLAV, STRN, RBAK, LSHO, RSHO, LASI, RASI, LPSI, RPSI, SACR),
/// else the quarter of the markers (at least 3) with the shortest path — the ones that move
/// least are the body, not the hands. With `names` given, exactly those.
template <std::floating_point Real>
std::vector<index_type> trunk_markers(const clip<Real>& c, const std::vector<std::string>& names = {}) {
  if (!names.empty()) return detail::indices_of(c, names);
  static constexpr std::string_view trunk[] = {"C7",   "T10",  "CLAV", "STRN", "RBAK", "LSHO",
                                               "RSHO", "LASI", "RASI", "LPSI", "RPSI", "SACR"};
  std::vector<index_type> found;
  for (index_type m = 0; m < c.markers(); ++m)
    if (std::find(std::begin(trunk), std::end(trunk), detail::upper(c.marker_name(m))) != std::end(trunk))
      found.push_back(m);
  if (found.size() >= 2) return found;
  gapless::detail::expects(c.markers() > 0, [] { return std::string("trunk_markers: the clip has no markers"); });
  return detail::by_path_length(c, std::max<std::size_t>(3, static_cast<std::size_t>(c.markers()) / 4), true);
}

/// The hands' speed (mm/s) at every row: the fastest of `hands`, each by
/// `metrics::speed_profile` (central differences, one-sided at the ends), smoothed by a centred moving average over `smoothing_s` seconds
/// (an odd number of frames, at least 1). Rows where no hand is valid are NaN before
/// smoothing and are skipped by the average.
template <std::floating_point Real>
std::vector<double> hand_speed(const clip<Real>& c, const std::vector<index_type>& hands, double smoothing_s = 0.05) {
  const index_type n = c.frames();
  std::vector<double> raw(static_cast<std::size_t>(n), std::nan(""));
  if (n < 2) return raw;
  for (index_type m : hands) {
    const std::vector<double> v = metrics::speed_profile(c.marker(m), c.rate());
    for (std::size_t r = 0; r < raw.size(); ++r)
      if (std::isfinite(v[r]) && !(v[r] <= raw[r])) raw[r] = v[r];
  }
  const index_type half = std::max<index_type>(0, static_cast<index_type>(std::lround(smoothing_s * c.rate())) / 2);
  std::vector<double> out(raw.size(), std::nan(""));
  for (index_type r = 0; r < n; ++r) {
    double sum = 0;
    int count = 0;
    for (index_type k = std::max<index_type>(r - half, 0); k <= std::min<index_type>(r + half, n - 1); ++k)
      if (std::isfinite(raw[static_cast<std::size_t>(k)])) sum += raw[static_cast<std::size_t>(k)], ++count;
    if (count) out[static_cast<std::size_t>(r)] = sum / count;
  }
  return out;
}

/// The hands' height at every row: the highest of `hands` along `vertical_axis` (0, 1, 2 =
/// x, y, z; C3D labs use +z); NaN where no hand is valid.
template <std::floating_point Real>
std::vector<double> hand_height(const clip<Real>& c, const std::vector<index_type>& hands, int vertical_axis = 2) {
  std::vector<double> out(static_cast<std::size_t>(c.frames()), std::nan(""));
  for (index_type r = 0; r < c.frames(); ++r)
    for (index_type m : hands) {
      const double h = double(c.data()(r, 3 * m + vertical_axis));
      if (std::isfinite(h) && !(h <= out[static_cast<std::size_t>(r)])) out[static_cast<std::size_t>(r)] = h;
    }
  return out;
}

/// One movement of a hand between two speed minima: what duration models and arch heights
/// are learned from.
struct movement {
  index_type begin = 0, end = 0; ///< rows of the two speed minima
  double distance_mm = 0;        ///< straight-line distance the hand moved, begin to end
  double seconds = 0;            ///< (end − begin) / rate
  double arch_mm = 0;            ///< largest distance of the path from the straight line
  double peak_speed_mm_s = 0;
};

/// The take cut into movements of marker `hand`: between consecutive local minima of its
/// smoothed speed (`hand_speed` over `smoothing_s`) whose peak in between exceeds
/// `min_peak_mm_s` and whose straight distance is at least `min_distance_mm`. Shaking in
/// place (a peak below the threshold) does not split a movement. O(frames).
template <std::floating_point Real>
std::vector<movement> movements(const clip<Real>& c, index_type hand, double min_peak_mm_s = 100.0,
                                double min_distance_mm = 20.0, double smoothing_s = 0.05) {
  const std::vector<double> s = hand_speed(c, {hand}, smoothing_s);
  const index_type n = c.frames();
  // Valleys of the speed: a minimum, or a flat run of equal minima from `enter` to `leave`.
  // A movement runs from one valley's leave to the next valley's enter.
  auto at = [&](index_type r) { return std::isfinite(s[std::size_t(r)]) ? s[std::size_t(r)] : 0.0; };
  // The take's ends are valleys too: down to the first rise, and back from the last fall.
  index_type first_rise = 0, last_fall = std::max<index_type>(n - 1, 0);
  while (first_rise + 1 < n && at(first_rise + 1) <= at(first_rise)) ++first_rise;
  while (last_fall > first_rise && at(last_fall - 1) <= at(last_fall)) --last_fall;
  std::vector<std::pair<index_type, index_type>> valleys{{0, first_rise}};
  for (index_type r = first_rise + 1; r < last_fall; ++r) {
    if (!(at(r) < at(r - 1))) continue;
    index_type q = r;
    while (q + 1 < n && at(q + 1) == at(r)) ++q;
    if (q + 1 < n && at(q + 1) > at(r) && q < last_fall) valleys.emplace_back(r, q);
    r = q;
  }
  if (last_fall > first_rise) valleys.emplace_back(last_fall, n - 1);
  std::vector<movement> out;
  for (std::size_t i = 1; i < valleys.size(); ++i) {
    const index_type b = valleys[i - 1].second, e = valleys[i].first;
    double peak = 0;
    for (index_type r = b; r <= e; ++r)
      if (std::isfinite(s[std::size_t(r)])) peak = std::max(peak, s[std::size_t(r)]);
    if (peak < min_peak_mm_s) continue;
    const auto p0 = c.position(b, hand), p1 = c.position(e, hand);
    if (!p0.allFinite() || !p1.allFinite()) continue;
    movement mv{b, e, double((p1 - p0).norm()), double(e - b) / c.rate(), 0, peak};
    if (mv.distance_mm < min_distance_mm) continue;
    const auto chord = ((p1 - p0) / (p1 - p0).norm()).eval();
    for (index_type r = b; r <= e; ++r) {
      const auto p = c.position(r, hand);
      if (!p.allFinite()) continue;
      const auto off = (p - p0).eval();
      mv.arch_mm = std::max(mv.arch_mm, double((off - chord * off.dot(chord)).norm()));
    }
    out.push_back(mv);
  }
  return out;
}

} // namespace gapless::splice
