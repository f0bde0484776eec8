// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Every sign of a take recorded many signs to a take: signs separated by rests (the hands
/// drop between them) and signs that flow into each other through transitions (a sentence).

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/markers/hands.hpp"
#include "gapless/splice/boundaries.hpp"
#include "gapless/splice/motion.hpp"

namespace gapless::splice {

/// How `find_all_signs` cuts a take into signs. Every speed is relative to the take (or to
/// the rest-to-rest stretch being cut), so slow and fast signers are cut alike.
struct all_signs_options {
  /// Hands, hysteresis, smoothing, minimum lift, vertical axis — as `find_sign_boundaries`
  /// (`manual` is refused: a manual range is one sign, `find_sign_boundaries`' business).
  boundary_options boundaries = {};
  /// The rule that cuts the signing out of each rest-to-rest stretch.
  speed_minima rule = {};
  /// A rest between signs: the hands below the movement's stop threshold (every hand marker
  /// valid) at least this long (s), and below the signing space (`rule.space_fraction` of the lift above rest).
  double min_rest_s = 0.3;
  /// A speed valley inside the signing: the speed rises at least this fraction of the
  /// stretch's peak speed on both sides of its minimum (its prominence).
  double valley_prominence = 0.05;
  /// A movement between two valleys is a transition between signs when its peak speed is at
  /// least this many times the peak of each movement next to it.
  double transition_contrast = 1.3;
  /// No sign shorter than this (s): a transition that would leave one is not taken.
  double min_sign_s = 0.2;
};

/// One sign of a take.
struct found_sign {
  index_type begin = 0, end = 0; ///< rows [begin, end)
  /// How clearly the sign is separated from its neighbours: the smaller of its two sides'.
  /// A side that is a rest or the take's end counts 1; a side that is a transition counts
  /// 1 − (the larger peak speed of the two movements next to the transition) / (the
  /// transition's peak speed): 0 when the transition is no faster than the signing around it,
  /// near 1 when the signs either side are slow next to it. A transition is taken only from
  /// 1 − 1 / `transition_contrast` (0.23 at the default), so thresholding higher keeps the
  /// clearer cuts.
  double confidence = 1;
  std::vector<std::string> notes; ///< how each end was found, with frame numbers
  std::string name = {};          ///< the gloss, when known (`match_signs`); empty from `find_all_signs`
};

/// Every sign `find_all_signs` found, and why.
struct all_signs {
  std::vector<found_sign> signs; ///< in order, not overlapping; empty for a take without movement
  std::vector<std::string> hands;
  markers::hands_rule hands_chosen = markers::hands_rule::given; ///< how `hands` were chosen (`markers::guess_hands`)
  double peak_speed_mm_s = 0;     ///< the hands' peak smoothed speed in the take
  std::vector<std::string> notes; ///< the rests and stretches found, with frame numbers
};

namespace detail {

/// The movements of `s` over rows [first, last]: the valleys (prominent local minima, both
/// ends included) and each movement's peak between two consecutive valleys.
struct valleys_and_peaks {
  std::vector<index_type> valleys;
  std::vector<double> peaks; ///< peaks[i]: the highest speed between valleys[i] and valleys[i + 1]
};

/// The local minima of `s` inside (first, last) whose prominence — the smaller of the highest
/// speeds reached on each side before the speed falls below the minimum again (or the range
/// ends) — is at least `prominence`; `first` and `last` are valleys too. NaN rows are never a
/// minimum and never a peak. O((last − first) × valley width).
inline valleys_and_peaks prominent_valleys(std::span<const double> s, index_type first, index_type last, double prominence) {
  auto at = [&](index_type r) { return s[static_cast<std::size_t>(r)]; };
  auto finite = [&](index_type r) { return std::isfinite(at(r)); };
  valleys_and_peaks out;
  out.valleys.push_back(first);
  for (index_type r = first + 1; r < last; ++r) {
    if (!finite(r) || !finite(r - 1) || !(at(r) < at(r - 1))) continue;
    index_type q = r; // a flat bottom r … q
    while (q + 1 < last && finite(q + 1) && at(q + 1) == at(r)) ++q;
    if (!finite(q + 1) || !(at(q + 1) > at(r))) continue;
    double left = at(r), right = at(r);
    for (index_type k = r - 1; k >= first && !(finite(k) && at(k) < at(r)); --k)
      if (finite(k)) left = std::max(left, at(k));
    for (index_type k = q + 1; k <= last && !(finite(k) && at(k) < at(r)); ++k)
      if (finite(k)) right = std::max(right, at(k));
    if (std::min(left, right) - at(r) >= prominence) out.valleys.push_back((r + q) / 2);
    r = q;
  }
  out.valleys.push_back(last);
  for (std::size_t i = 0; i + 1 < out.valleys.size(); ++i) {
    double peak = 0;
    for (index_type r = out.valleys[i]; r <= out.valleys[i + 1]; ++r)
      if (finite(r)) peak = std::max(peak, at(r));
    out.peaks.push_back(peak);
  }
  return out;
}

/// The hands `o` chooses in `take` (checked as `find_sign_boundaries` checks them), written
/// into `out` with their peak speed, and the hands' smoothed speed row by row.
template <std::floating_point Real>
std::pair<markers::hand_choice, std::vector<double>> hands_and_speed(const clip<Real>& take, const boundary_options& o,
                                                                     all_signs& out, const char* who) {
  auto choice = checked_hands(take, o, who);
  for (index_type m : choice.markers) out.hands.push_back(take.marker_name(m));
  out.hands_chosen = choice.rule;
  std::vector<double> s = hand_speed(take, choice.markers, o.smoothing_s);
  out.peak_speed_mm_s = measured_peak(take, choice, s, who);
  return {std::move(choice), std::move(s)};
}

} // namespace detail

/// Every sign of `take`, a take of many signs: signs with rests between them (rest → sign →
/// rest → sign → rest), signs flowing into each other through transitions (a sentence), or
/// both.
///
/// 1. The hands, their smoothed speed and the movements with hysteresis as
///    `find_sign_boundaries` (`boundary_options`), over the whole take.
/// 2. Rests: a stillness between two movements (speed below the stop threshold, every hand
///    marker valid: a hand in a gap is not known to rest) of at least `min_rest_s`, with the hands below the signing space (their median height there less
///    than `rule.space_fraction` of the lift above the rest height — the median height outside
///    the movements). A shorter or higher stillness is a hold inside the signing.
/// 3. The take is cut in the middle of every rest into rest-to-rest stretches, and
///    `find_sign_boundaries(stretch, rule)` finds the signing in each: from the speed minimum
///    that ends the lift to the one that starts the drop. A take of one stretch gives exactly
///    `find_sign_boundaries(take, rule)`'s [begin, end).
/// 4. Transitions inside the signing: the speed valleys (local minima with a prominence of at
///    least `valley_prominence` of the stretch's peak speed) cut it into movements; a
///    movement that is not the first or last is a transition when its peak speed is at least
///    `transition_contrast` times the peak of each movement next to it (the hands travel
///    faster between signs than within them: Fitts-like epenthesis, Kita, van Gijn & van der
///    Hulst 1998; the thesis, ch. 3.3, saw transitions of under 30 frames). The sign before
///    ends at the transition's first valley (included), the next starts at its last. The
///    clearest transitions are taken first, and none that would leave a sign shorter than
///    `min_sign_s`.
///
/// A take without movement above the thresholds has no sign (`signs` empty, with a note).
/// O(frames × hands) plus the valleys' walks. Throws (`gapless::invalid_argument`) as
/// `find_sign_boundaries` does (fewer than 2 frames, a vertical axis other than x, y or z,
/// unknown or refused hands, hands with no two consecutive valid frames), and on a manual
/// range or options out of their ranges, naming the value.
template <std::floating_point Real>
all_signs find_all_signs(const clip<Real>& take, const all_signs_options& o = {}) {
  using gapless::detail::expects;
  const char* who = "find_all_signs";
  expects(!o.boundaries.manual, [] {
    return std::string("find_all_signs: a manual range is one sign; use find_sign_boundaries for it");
  });
  expects(o.min_rest_s > 0 && std::isfinite(o.min_rest_s),
          [&] { return "find_all_signs: min_rest_s " + detail::fixed(o.min_rest_s, 3) + " is not a positive time"; });
  expects(o.min_sign_s >= 0 && std::isfinite(o.min_sign_s),
          [&] { return "find_all_signs: min_sign_s " + detail::fixed(o.min_sign_s, 3) + " is not a time of 0 or more"; });
  expects(o.valley_prominence >= 0 && o.valley_prominence < 1, [&] {
    return "find_all_signs: valley_prominence " + detail::fixed(o.valley_prominence, 3) + " is not in [0, 1)";
  });
  expects(o.transition_contrast >= 1 && std::isfinite(o.transition_contrast), [&] {
    return "find_all_signs: transition_contrast " + detail::fixed(o.transition_contrast, 3) + " is below 1";
  });
  all_signs out;
  const index_type n = take.frames();
  const auto hands_speed = detail::hands_and_speed(take, o.boundaries, out, who);
  const auto& choice = hands_speed.first; // named, not bound: lambdas capture them
  const std::vector<double>& s = hands_speed.second;
  const std::vector<double> h = hand_height(take, choice.markers, o.boundaries.vertical_axis);
  const detail::speed_thresholds thresholds = detail::movement_thresholds(out.peak_speed_mm_s, o.boundaries);
  const double high = thresholds.high, low = thresholds.low;
  auto speed = [&](index_type r) { return std::isfinite(s[std::size_t(r)]) ? s[std::size_t(r)] : 0.0; };
  const auto fast = detail::fast_rows(s, high);
  const index_type first_fast = fast.first, last_fast = fast.second; // named: lambdas capture them
  if (first_fast < 0) {
    out.notes.push_back("no movement: the hands' speed never exceeds " + detail::fixed(high) + " mm/s; no sign");
    return out;
  }

  // 2. Rests: runs below `low` of `min_rest_s` or more (the take's still ends included, for
  // the rest height), low enough; only those between the first and last fast rows cut.
  const index_type min_rest = std::max<index_type>(1, static_cast<index_type>(std::lround(o.min_rest_s * take.rate())));
  // A row where a hand is missing is not known to rest: the speed there is the other hands'.
  auto resting_row = [&](index_type r) {
    if (speed(r) >= low) return false;
    for (index_type m : choice.markers)
      if (!take.position(r, m).allFinite()) return false;
    return true;
  };
  std::vector<std::pair<index_type, index_type>> still; // [first, last], both included
  for (index_type r = 0; r < n; ++r) {
    if (!resting_row(r)) continue;
    index_type last = r;
    while (last + 1 < n && resting_row(last + 1)) ++last;
    if (last - r + 1 >= min_rest) still.emplace_back(r, last);
    r = last;
  }
  auto heights = [&](index_type first, index_type last) {
    std::vector<double> out_h;
    for (index_type r = first; r <= last; ++r)
      if (std::isfinite(h[std::size_t(r)])) out_h.push_back(h[std::size_t(r)]);
    return out_h;
  };
  std::vector<double> resting;
  for (const auto& [first, last] : still) {
    const auto more = heights(first, last);
    resting.insert(resting.end(), more.begin(), more.end());
  }
  const double rest_height = resting.size() >= 3 ? detail::median(resting) : h[std::size_t(first_fast)];
  double lift = 0;
  for (index_type r = first_fast; r <= last_fast; ++r)
    if (std::isfinite(h[std::size_t(r)])) lift = std::max(lift, h[std::size_t(r)] - rest_height);
  std::vector<index_type> cuts{0}; // the stretches: rows [cuts[i], cuts[i + 1])
  for (const auto& [first, last] : still) {
    if (first <= first_fast || last >= last_fast) continue;
    const auto at_rest = heights(first, last);
    const double above = at_rest.empty() ? 0.0 : detail::median(at_rest) - rest_height;
    if (lift >= o.boundaries.min_lift_mm && above >= o.rule.space_fraction * lift) continue; // a hold up in signing space
    cuts.push_back((first + last + 1) / 2);
    out.notes.push_back("rest: " + detail::frame_text(take.frame_number(first)) + " to " +
                        detail::frame_text(take.frame_number(last)) + " (" + detail::fixed(double(last - first + 1) / take.rate(), 2) +
                        " s below " + detail::fixed(low) + " mm/s, hands " + detail::fixed(above) + " mm above rest)");
  }
  cuts.push_back(n);

  // 3. The signing in each stretch, and 4. the transitions inside it.
  boundary_options stretch_options = o.boundaries;
  stretch_options.hands = out.hands;
  const index_type min_sign = static_cast<index_type>(std::lround(o.min_sign_s * take.rate()));
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const index_type from = cuts[k], to = cuts[k + 1];
    if (std::none_of(s.begin() + from, s.begin() + to, [&](double v) { return v > high; })) continue; // still: nothing to cut
    const sign_boundaries b = from == 0 && to == n ? find_sign_boundaries(take, o.rule, stretch_options)
                                                   : find_sign_boundaries(take.sub_clip(from, to), o.rule, stretch_options);
    if (b.rule == "none") continue;
    const index_type begin = from + b.begin, end = from + b.end;
    // Between rests, a movement that does not lift the hands (an adjustment at rest, the jump
    // where two takes were joined) or is shorter than a sign is no sign; a take without rests
    // is one stretch, cut as find_sign_boundaries cuts it.
    if (cuts.size() > 2 && (b.peak_lift_mm < o.boundaries.min_lift_mm || end - begin < std::max<index_type>(min_sign, 1))) {
      out.notes.push_back("movement " + detail::frame_text(take.frame_number(begin)) + " to " +
                          detail::frame_text(take.frame_number(end - 1)) + " is no sign: the hands rise " +
                          detail::fixed(b.peak_lift_mm) + " mm above rest (a sign lifts them " +
                          detail::fixed(o.boundaries.min_lift_mm) + " mm or more) for " + std::to_string(end - begin) + " frames");
      continue;
    }
    out.notes.push_back("signing: " + detail::frame_text(take.frame_number(begin)) + " to " +
                        detail::frame_text(take.frame_number(end - 1)) + " (" + b.rule + ", peak " +
                        detail::fixed(b.peak_speed_mm_s) + " mm/s)");
    // Transitions, clearest first: a movement between two valleys of the hands' speed that is
    // `transition_contrast` times as fast as the movements either side.
    struct transition {
      index_type last = 0, next = 0; ///< the valleys: the sign before ends at `last`, the next begins at `next`
      double peak = 0, around = 0, confidence = 0;
    };
    std::vector<transition> candidates;
    const auto v = detail::prominent_valleys(s, begin, end - 1, o.valley_prominence * b.peak_speed_mm_s);
    for (std::size_t i = 1; i + 1 < v.peaks.size(); ++i) {
      const double around = std::max(v.peaks[i - 1], v.peaks[i + 1]);
      if (v.peaks[i] > 0 && v.peaks[i] >= o.transition_contrast * around)
        candidates.push_back({v.valleys[i], v.valleys[i + 1], v.peaks[i], around, 1 - around / v.peaks[i]});
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const transition& a, const transition& c) { return a.confidence > c.confidence; });
    std::vector<transition> taken;
    for (const transition& t : candidates) {
      // The signs either side of `t` among those taken so far must stay long enough.
      index_type before = begin, after = end;
      for (const transition& u : taken) {
        if (u.last < t.last) before = std::max(before, u.next);
        else after = std::min(after, u.last + 1);
      }
      if (t.last + 1 - before >= std::max<index_type>(min_sign, 1) &&
          after - t.next >= std::max<index_type>(min_sign, 1))
        taken.push_back(t);
    }
    std::sort(taken.begin(), taken.end(), [](const transition& a, const transition& c) { return a.last < c.last; });
    const std::string start_why = k == 0 ? "the speed minimum ending the lift" : "the speed minimum ending the lift after the rest";
    found_sign sign{begin, 0, 1.0, {"begins at " + detail::frame_text(take.frame_number(begin)) + ": " + start_why}};
    for (const transition& t : taken) {
      const index_type last = t.last, next = t.next;
      const std::string why = "the transition " + detail::frame_text(take.frame_number(last)) + " to " +
                              detail::frame_text(take.frame_number(next)) + " (peak " + detail::fixed(t.peak) + " mm/s, " +
                              detail::fixed(t.peak / t.around, 2) + " times the movements either side; confidence " +
                              detail::fixed(t.confidence, 2) + ")";
      sign.end = last + 1;
      sign.confidence = std::min(sign.confidence, t.confidence);
      sign.notes.push_back("ends at " + detail::frame_text(take.frame_number(last)) + ": " + why);
      out.signs.push_back(std::move(sign));
      sign = found_sign{next, 0, t.confidence, {"begins at " + detail::frame_text(take.frame_number(next)) + ": " + why}};
    }
    sign.end = end;
    sign.notes.push_back("ends at " + detail::frame_text(take.frame_number(end - 1)) + ": the speed minimum starting the drop");
    out.signs.push_back(std::move(sign));
  }
  return out;
}

} // namespace gapless::splice
