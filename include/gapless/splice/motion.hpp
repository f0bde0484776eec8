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

/// The hand markers of a take, by name, when `names` is empty: markers whose name (after any
/// "Subject:" prefix) contains HAND in at most 6 letters (RHAND, LHAND of the thesis; LIHAND,
/// ROHAND of Vicon's finger sets), else WR in at most 5 (wrist markers RWRA, LIWR, …); a take
/// with neither gets the two markers with the longest path.
/// With `names` given, exactly those (throws naming a marker the take lacks).
template <std::floating_point Real>
std::vector<index_type> hand_markers(const clip<Real>& c, const std::vector<std::string>& names = {}) {
  if (!names.empty()) return detail::indices_of(c, names);
  // The name without a "Subject:" prefix; short names only, so that model outputs stored as
  // points (LWristAngles, RHandPower) are not taken for markers.
  auto label = [&](index_type m) {
    const std::string& full = c.marker_name(m);
    const auto colon = full.rfind(':');
    return detail::upper(colon == std::string::npos ? full : full.substr(colon + 1));
  };
  for (const auto& [key, longest] : {std::pair<std::string_view, std::size_t>{"HAND", 6}, {"WR", 5}}) {
    std::vector<index_type> found;
    for (index_type m = 0; m < c.markers(); ++m)
      if (const std::string l = label(m); l.size() <= longest && l.find(key) != std::string::npos) found.push_back(m);
    if (!found.empty()) return found;
  }
  gapless::detail::expects(c.markers() > 0, [] { return std::string("hand_markers: the clip has no markers"); });
  return detail::by_path_length(c, 2, false);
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
