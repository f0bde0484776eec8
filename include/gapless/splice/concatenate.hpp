// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// `concatenate`: signs into a sentence, with a transition between each pair, and a record
/// of where every output frame comes from.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/markers/hands.hpp"
#include "gapless/splice/align.hpp"
#include "gapless/splice/duration.hpp"
#include "gapless/splice/motion.hpp"
#include "gapless/splice/sign.hpp"
#include "gapless/splice/transition.hpp"

namespace gapless::splice {

struct concatenate_options {
  /// Carry each sign onto the one before it (`aligned`) before making the transition.
  bool align = true;
  align_options alignment{};
  /// Hands whose travel the duration model sees; empty = `markers::hand_markers`' rule.
  std::vector<std::string> hands = {};
  /// A hand within this height (mm) of its lowest point in its take at a's end or b's start
  /// is resting there: it is leaving or joining the sentence (a sign of both hands next to one
  /// of one hand), moves at its own pace and does not set the duration — unless every hand
  /// rests. 0: every hand counts.
  double resting_lift_mm = 50;
  /// A leaving or joining hand (resting at b's start or at a's end, as `resting_lift_mm` says)
  /// moves on its own duration, the duration model's for its own travel, when that is longer
  /// than the junction's: a leaving hand goes on moving into the next sign, a joining one starts
  /// during the previous sign, as a signer's free hand does. The markers that go with it are those
  /// nearer to it than to any other hand at both ends of the junction that travel at least
  /// `own_timing_min_travel_mm` across it (its wrist, elbow, fingers). The overlap is at most half
  /// the sign's frames. false: every marker ends the transition together.
  bool resting_hands_own_timing = false;
  double own_timing_min_travel_mm = 20;
  /// The longest transition (s) a duration model may ask for; a longer one is refused before
  /// any frame is made, naming the junction, the travel and the duration asked for. The
  /// thesis's rule (30 frames per 200 mm at 100 Hz) gives 1.5 s for a metre of hand travel,
  /// about the most a hand crosses between two signs; 3 s is twice that (reference page).
  double max_transition_seconds = 3;
  /// A transition the policy leaves unmade (NaN) for a marker valid at both ends of the
  /// junction is made by minimum jerk instead (`fall_back`, with a note), or refused (`fail`).
  enum class unmade_rule { fall_back, fail } when_unmade = unmade_rule::fall_back;
};

enum class part_kind { sign, transition };

/// A stretch of the sentence: sign `index` (its rows begin … end), or the transition from
/// sign `index` to sign `index + 1`.
struct part {
  part_kind kind = part_kind::sign;
  std::size_t index = 0;
  index_type begin = 0, end = 0; ///< output rows [begin, end)
};

/// Where an output frame comes from: row `row` of sign `sign`'s take, or (sign = −1) a
/// transition.
struct frame_source {
  int sign = -1;
  index_type row = -1;
  friend bool operator==(const frame_source&, const frame_source&) = default;
};

/// A sentence: the clip, its parts in order, one source per frame, and notes on each junction.
template <std::floating_point Real>
struct sentence {
  gapless::clip<Real> clip;
  std::vector<part> parts;
  std::vector<frame_source> sources;
  std::vector<std::string> notes;
};

namespace detail {

/// Whether hand marker `m` rests at `row` of the sign's take: within `o.resting_lift_mm` of
/// its lowest valid height in the take.
template <std::floating_point Real>
bool rests_at(const sign<Real>& s, index_type row, index_type m, const concatenate_options& o) {
  if (!(o.resting_lift_mm > 0) || s.take.is_gap(row, m)) return false;
  const auto heights = s.take.channel(m, o.alignment.vertical_axis);
  Real lowest = std::numeric_limits<Real>::infinity();
  for (index_type r = 0; r < heights.size(); ++r)
    if (!std::isnan(heights(r))) lowest = std::min(lowest, heights(r));
  return double(heights(row) - lowest) < o.resting_lift_mm;
}

/// Remakes, in `made` (the frames × 3·markers transition from a to b), every marker in
/// `markers` by `minimum_jerk` (derivatives over 9 sign rows), or where that cannot (fewer than
/// 3 valid rows at an end) by the straight path from a's last sign row to b's first with the
/// minimum-jerk profile 10s³ − 15s⁴ + 6s⁵ (rest to rest). Each marker must be valid at both
/// ends. Returns how many took the straight path.
template <std::floating_point Real>
std::size_t make_unmade(typename clip<Real>::matrix& made, const sign<Real>& a, const sign<Real>& b,
                        const std::vector<index_type>& markers) {
  const index_type frames = made.rows();
  const auto jerk = minimum_jerk{}.transition(a, b, frames);
  std::size_t straight = 0;
  for (index_type m : markers) {
    const auto block = jerk.middleCols(3 * m, 3);
    if (block.array().isFinite().all()) {
      made.middleCols(3 * m, 3) = block;
      continue;
    }
    ++straight;
    const auto [p0, p1] = junction_ends(a, b, m);
    for (index_type i = 0; i < frames; ++i)
      made.block(i, 3 * m, 1, 3) = (p0 + (p1 - p0) * fade_weight(i, frames)).transpose().template cast<Real>();
  }
  return straight;
}

/// One hand's own timing at a junction (concatenate_options::resting_hands_own_timing): the
/// markers that move with it, its own frames, and whether it leaves (rests at b's start) or
/// joins (rests at a's end).
struct own_timing {
  std::vector<index_type> markers;
  index_type frames = 0;
  bool leaving = true;
};

/// The hands at the junction from a to b (`frames` long) that rest at one end and whose own
/// travel asks `duration` for more frames than `frames`, with the markers that go with them.
template <std::floating_point Real, class Duration>
std::vector<own_timing> own_timings(const sign<Real>& a, const sign<Real>& b, index_type frames, const std::vector<index_type>& hands,
                                    const Duration& duration, const concatenate_options& o) {
  std::vector<own_timing> out;
  if (!o.resting_hands_own_timing) return out;
  for (index_type h : hands) {
    const auto [h0, h1] = junction_ends(a, b, h);
    if (!h0.allFinite() || !h1.allFinite()) continue;
    const bool rests_a = rests_at(a, a.end - 1, h, o), rests_b = rests_at(b, b.begin, h, o);
    if (rests_a == rests_b) continue; // moving at both ends, or resting at both
    const sign<Real>& longer = rests_b ? b : a;
    const index_type own = std::min(duration.frames(junction{(h1 - h0).norm(), a.take.rate()}), frames + longer.frames() / 2);
    if (own <= frames) continue;
    own_timing t{{}, own, rests_b};
    for (index_type m = 0; m < a.take.markers(); ++m) {
      const auto [p0, p1] = junction_ends(a, b, m);
      if (!p0.allFinite() || !p1.allFinite() || (p1 - p0).norm() < o.own_timing_min_travel_mm) continue;
      bool nearest = true;
      for (index_type g : hands) {
        if (g == h) continue;
        const auto [g0, g1] = junction_ends(a, b, g);
        if ((g0.allFinite() && (p0 - g0).norm() < (p0 - h0).norm()) || (g1.allFinite() && (p1 - g1).norm() < (p1 - h1).norm()))
          nearest = false;
      }
      if (nearest) t.markers.push_back(m);
    }
    out.push_back(std::move(t));
  }
  return out;
}

inline std::string name_list(const std::vector<std::string>& names, const std::vector<index_type>& markers,
                             std::size_t shown = 6) {
  std::string out;
  for (std::size_t i = 0; i < markers.size() && i < shown; ++i)
    out += (i ? ", " : "") + names[static_cast<std::size_t>(markers[i])];
  if (markers.size() > shown) out += ", … (" + std::to_string(markers.size()) + " in all)";
  return out;
}

} // namespace detail

/// The signs in order, each (when `options.align`) carried onto the previous one, with the
/// frames `duration` gives and `transition` makes between each pair. Markers are the first
/// sign's, in its order; every later sign must have them all (by name; extra markers are
/// dropped). The output's rate is the signs' rate, its first frame 1. With `align` off and
/// whole takes (`whole_take`) the output is exactly the first take's frames, the transition
/// frames, the second take's frames, and so on — unless `resting_hands_own_timing` moves a
/// leaving or joining hand's markers into the sign next to its junction (a note says so).
/// A transition never leaves a hole: a marker valid at a's last sign row and b's first that the
/// policy leaves NaN in any transition frame is made by minimum jerk (`make_unmade`), and the
/// junction's note says so (or, with `when_unmade = fail`, that is an error naming the markers).
/// Throws on no signs, an empty sign, different rates, a missing marker (named), or a duration
/// longer than `max_transition_seconds` (checked for every junction before any frame is made).
template <std::floating_point Real, class Transition, duration_model Duration>
  requires transition_policy<Transition, Real>
sentence<Real> concatenate(std::span<const sign<Real>> signs, const Transition& transition, const Duration& duration,
                           const concatenate_options& o = {}) {
  using gapless::detail::expects;
  expects(!signs.empty(), [] { return std::string("concatenate: no signs"); });
  const auto& names = signs[0].take.marker_names();
  std::vector<sign<Real>> ready;
  ready.reserve(signs.size());
  for (std::size_t i = 0; i < signs.size(); ++i) {
    const auto& s = signs[i];
    expects(0 <= s.begin && s.begin < s.end && s.end <= s.take.frames(), [&] {
      return "concatenate: sign " + std::to_string(i + 1) + " has rows [" + std::to_string(s.begin) + ", " +
             std::to_string(s.end) + ") of a take of " + std::to_string(s.take.frames()) +
             " frames; expected a non-empty range inside it";
    });
    expects(s.take.rate() == signs[0].take.rate(), [&] {
      return "concatenate: sign " + std::to_string(i + 1) + " is at " + detail::fixed(s.take.rate(), 3) +
             " Hz, sign 1 at " + detail::fixed(signs[0].take.rate(), 3) + " Hz; resample one first";
    });
    for (const auto& n : names)
      expects(s.take.find_marker(n).has_value(),
              [&] { return "concatenate: sign " + std::to_string(i + 1) + " has no marker \"" + n + "\" of sign 1"; });
    sign<Real> same{s.take.marker_names() == names ? s.take : s.take.select_markers(names), s.begin, s.end};
    ready.push_back(i > 0 && o.align ? aligned(ready.back(), same, o.alignment) : std::move(same));
  }
  const auto hands = markers::hand_markers(ready[0].take, o.hands, o.alignment.vertical_axis);
  const double rate = ready[0].take.rate();
  expects(std::isfinite(o.max_transition_seconds) && o.max_transition_seconds > 0, [&] {
    return "concatenate: max_transition_seconds = " + std::to_string(o.max_transition_seconds) +
           "; expected a finite number of seconds > 0";
  });
  const double longest_frames = std::floor(o.max_transition_seconds * rate);
  const index_type max_frames = longest_frames >= 4611686018427387904.0 ? std::numeric_limits<index_type>::max()
                                                                        : static_cast<index_type>(longest_frames);

  std::vector<index_type> gaps(ready.size(), 0);
  std::vector<std::vector<detail::own_timing>> own(ready.size());
  std::vector<std::string> notes;
  index_type total = ready[0].frames();
  for (std::size_t i = 1; i < ready.size(); ++i) {
    double travel = 0, resting_travel = 0;
    bool seen = false, counted = false;
    std::string resting;
    for (index_type m : hands) {
      const auto [p0, p1] = detail::junction_ends(ready[i - 1], ready[i], m);
      if (!p0.allFinite() || !p1.allFinite()) continue;
      const double d = (p1 - p0).norm();
      expects(std::isfinite(d), [&] {
        return "concatenate: junction " + std::to_string(i) + ": " + names[static_cast<std::size_t>(m)] +
               " travels " + std::to_string(d) + " mm; expected a finite distance (coordinates near the largest double?)";
      });
      seen = true;
      if (detail::rests_at(ready[i - 1], ready[i - 1].end - 1, m, o) || detail::rests_at(ready[i], ready[i].begin, m, o)) {
        resting += (resting.empty() ? "" : ", ") + names[static_cast<std::size_t>(m)];
        resting_travel = std::max(resting_travel, d);
      } else {
        travel = std::max(travel, d);
        counted = true;
      }
    }
    const bool all_rest = seen && !counted;
    if (all_rest) travel = resting_travel;
    const index_type n = duration.frames(junction{travel, rate});
    expects(n >= 0, [&] { return "concatenate: the duration model gave " + std::to_string(n) + " frames"; });
    expects(n <= max_frames, [&] {
      return "concatenate: junction " + std::to_string(i) + ": the hands travel " + detail::fixed(travel) +
             " mm and the duration model asks for " + std::to_string(n) + " frames (" +
             detail::fixed(double(n) / rate, 2) + " s at " + detail::fixed(rate, 3) + " Hz); the longest transition is " +
             detail::fixed(o.max_transition_seconds, 2) + " s (" + std::to_string(max_frames) +
             (max_frames == 1 ? " frame" : " frames") + ", max_transition_seconds)";
    });
    gaps[i] = n;
    total += n + ready[i].frames();
    notes.push_back("junction " + std::to_string(i) + ": " +
                    (seen ? "hands travel " + detail::fixed(travel) + " mm" : std::string("no hand marker valid at both ends")) +
                    (!resting.empty() && !all_rest ? " (" + resting + " resting at one end, not counted)" : "") + "; " +
                    std::to_string(n) + " frames of " + policy_name(transition));
    own[i] = detail::own_timings(ready[i - 1], ready[i], n, hands, duration, o);
    for (const auto& t : own[i])
      notes.push_back("junction " + std::to_string(i) + ": " + detail::name_list(names, t.markers) + " on their own timing: " +
                      std::to_string(t.frames) + " frames, " + std::to_string(t.frames - n) + (t.leaving ? " into sign " : " from the end of sign ") +
                      std::to_string(t.leaving ? i + 1 : i));
  }

  sentence<Real> out{gapless::clip<Real>(names, total, time_base{ready[0].take.rate(), 1}), {}, {}, std::move(notes)};
  out.clip.set_roles(ready[0].take.roles());
  out.sources.reserve(static_cast<std::size_t>(total));
  index_type row = 0;
  for (std::size_t i = 0; i < ready.size(); ++i) {
    if (i > 0) {
      const index_type n = gaps[i];
      if (n > 0) {
        auto made = transition.transition(ready[i - 1], ready[i], n);
        std::vector<index_type> unmade, missing;
        for (index_type m = 0; m < static_cast<index_type>(names.size()); ++m) {
          const auto [p0, p1] = detail::junction_ends(ready[i - 1], ready[i], m);
          if (made.middleCols(3 * m, 3).array().isFinite().all()) continue;
          (p0.allFinite() && p1.allFinite() ? unmade : missing).push_back(m);
        }
        const std::string junction_text = "junction " + std::to_string(i) + ": ";
        if (!unmade.empty()) {
          expects(o.when_unmade == concatenate_options::unmade_rule::fall_back, [&] {
            return "concatenate: " + junction_text + policy_name(transition) + " made no transition for " +
                   std::to_string(unmade.size()) + " markers valid at both ends (" + detail::name_list(names, unmade) +
                   "): too little valid movement around the junction for it";
          });
          const std::size_t straight = detail::make_unmade(made, ready[i - 1], ready[i], unmade);
          out.notes.push_back(junction_text + policy_name(transition) + " could not make " + std::to_string(unmade.size()) +
                              " markers valid at both ends (" + detail::name_list(names, unmade) +
                              "): made by minimum jerk instead" +
                              (straight ? " (" + std::to_string(straight) +
                                              " of them, with fewer than 3 valid frames at an end, on the straight "
                                              "path rest to rest)"
                                        : std::string()));
        }
        if (!missing.empty())
          out.notes.push_back(junction_text + detail::name_list(names, missing) + " left as gaps (" +
                              std::to_string(missing.size()) + (missing.size() == 1 ? " marker" : " markers") +
                              " missing at the end of sign " + std::to_string(i) + " or the start of sign " +
                              std::to_string(i + 1) + ")");
        out.clip.data().middleRows(row, n) = made;
      }
      out.parts.push_back({part_kind::transition, i - 1, row, row + n});
      out.sources.insert(out.sources.end(), static_cast<std::size_t>(n), frame_source{});
      row += n;
    }
    const auto& s = ready[i];
    out.clip.data().middleRows(row, s.frames()) = s.take.data().middleRows(s.begin, s.frames());
    out.parts.push_back({part_kind::sign, i, row, row + s.frames()});
    for (index_type r = s.begin; r < s.end; ++r) out.sources.push_back({static_cast<int>(i), r});
    row += s.frames();
  }
  // Hands on their own timing: the transition remade over their own frames, from a's end (or
  // as many rows before it) to b's start (or as many rows after it), for their markers only.
  for (std::size_t i = 1; i < ready.size(); ++i)
    for (const auto& t : own[i]) {
      const index_type n = gaps[i], extra = t.frames - n;
      const auto& tp = out.parts[2 * i - 1];
      const sign<Real>& a = ready[i - 1];
      const sign<Real>& b = ready[i];
      const auto made = t.leaving ? transition.transition(a, sign<Real>{b.take, b.begin + extra, b.end}, t.frames)
                                  : transition.transition(sign<Real>{a.take, a.begin, a.end - extra}, b, t.frames);
      const index_type first = t.leaving ? tp.begin : tp.begin - extra;
      for (index_type m : t.markers) {
        const auto block = made.middleCols(3 * m, 3);
        if (block.array().isFinite().all()) out.clip.data().block(first, 3 * m, t.frames, 3) = block;
      }
    }
  return out;
}

/// `concatenate` over a vector or initializer list of signs.
template <std::floating_point Real, class Transition, duration_model Duration>
  requires transition_policy<Transition, Real>
sentence<Real> concatenate(const std::vector<sign<Real>>& signs, const Transition& transition, const Duration& duration,
                           const concatenate_options& o = {}) {
  return concatenate(std::span<const sign<Real>>(signs), transition, duration, o);
}

} // namespace gapless::splice
