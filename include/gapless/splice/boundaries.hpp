// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Where a sign starts and ends in a take recorded from and back to a rest pose, and the cut
/// of the take at those boundaries.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/markers/hands.hpp"
#include "gapless/splice/motion.hpp"
#include "gapless/splice/sign.hpp"

namespace gapless::splice {

/// An axis-aligned box in the clip's coordinates (mm).
struct box {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(-1e300);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(1e300);
  bool contains(const Eigen::Vector3d& p) const { return (p.array() >= min.array()).all() && (p.array() <= max.array()).all(); }
};

/// What every boundary rule shares: which hands, how their movement is found, which way is up.
struct boundary_options {
  /// Hand markers by name; empty = `markers::hand_markers`' rule (names with HAND, else WR).
  std::vector<std::string> hands = {};
  /// Hysteresis on the smoothed hand speed, as fractions of its peak in the take: the hands
  /// certainly move above `start_fraction`, are still again below `stop_fraction`.
  double start_fraction = 0.2;
  double stop_fraction = 0.05;
  /// Floor of both thresholds (mm/s), so marker jitter in a still take is not movement.
  double min_speed_mm_s = 30.0;
  /// Moving-average length of the speed (s).
  double smoothing_s = 0.05;
  /// A take whose hands rise less than this above rest has no lift to cut at: the sign is the
  /// whole movement (for the rules that cut at a lift).
  double min_lift_mm = 50.0;
  axis vertical_axis = axis::z; ///< up (C3D labs: +z)
  /// Manual rows [first, second) of the sign: overrides every rule.
  std::optional<std::pair<index_type, index_type>> manual = {};
};

/// What a boundary rule is given: the take, its hands, their speed and height per row, and
/// the movement `find_sign_boundaries` found from them (the rows from rest to rest).
template <std::floating_point Real>
struct boundary_context {
  const clip<Real>& take;
  std::span<const index_type> hands;
  std::span<const double> speed;  ///< the hands' smoothed speed per row (mm/s; NaN where unknown)
  std::span<const double> height; ///< the hands' height per row along `vertical_axis` (mm)
  index_type onset = 0, offset = 0; ///< the movement: rows [onset, offset], both included
  double rest_height_mm = 0;        ///< median height outside the movement
  double lift_mm = 0;               ///< the highest rise above rest during the movement
  double peak_speed_mm_s = 0;       ///< the highest speed in the take
  const boundary_options& options;
};

/// A rule's decision: the sign's rows [begin, end) and why, one line per step, with frame
/// numbers.
struct boundary_cut {
  index_type begin = 0, end = 0;
  std::vector<std::string> notes;
};

/// A boundary rule for clips of scalar `Real`: `cut(context)` decides the sign inside the
/// movement, and `name` says which rule decided (in `sign_boundaries::rule`). The library's
/// rules are `speed_minima` (the default) and `signing_space`; a user's rule is any type
/// with the same two members.
template <class R, class Real>
concept boundary_rule = std::floating_point<Real> && requires(const R& r, const boundary_context<Real>& c) {
  { r.cut(c) } -> std::same_as<boundary_cut>;
  { r.name } -> std::convertible_to<std::string_view>;
};

/// What `find_sign_boundaries` found, and why.
struct sign_boundaries {
  index_type begin = 0, end = 0;                   ///< the sign: rows [begin, end)
  index_type movement_begin = 0, movement_end = 0; ///< the hands leave rest / are still again
  double rest_height_mm = 0, peak_lift_mm = 0, peak_speed_mm_s = 0;
  std::vector<std::string> hands;
  markers::hands_rule hands_chosen = markers::hands_rule::given; ///< how `hands` were chosen (`markers::guess_hands`)
  std::string rule; ///< the rule that decided: its name, "manual", or "none" (no movement)
  std::vector<std::string> notes; ///< one line per decision, with frame numbers
};

namespace detail {

inline std::string frame_text(long frame) { return "frame " + std::to_string(frame); }

/// From `from`, walks in direction `step` (±1) over a rise, if any, then down the fall to the
/// lowest point of `s` before it rises again; stops at `limit` or a NaN. A rise or a fall
/// counts only once it exceeds `tolerance`, so the ripples marker jitter puts on a hand's
/// speed neither end the climb nor the fall early.
inline index_type walk_to_minimum(std::span<const double> s, index_type from, index_type limit, index_type step,
                                  double tolerance) {
  auto at = [&](index_type r) { return s[static_cast<std::size_t>(r)]; };
  index_type r = from;
  double high = at(r);
  while (r != limit && std::isfinite(at(r + step)) && at(r + step) > high - tolerance) {
    r += step;
    high = std::max(high, at(r));
  }
  index_type lowest = r;
  while (r != limit && std::isfinite(at(r + step)) && at(r + step) <= at(lowest) + tolerance) {
    r += step;
    if (at(r) <= at(lowest)) lowest = r;
  }
  return lowest;
}

/// The whole movement as the sign, with the reason.
template <std::floating_point Real>
boundary_cut whole_movement(const boundary_context<Real>& c, std::string why) {
  return {c.onset, c.offset + 1, {std::move(why)}};
}

/// The whole movement when the hands rise less than `min_lift_mm`, else nothing.
template <std::floating_point Real>
std::optional<boundary_cut> too_little_lift(const boundary_context<Real>& c) {
  if (c.lift_mm >= c.options.min_lift_mm) return std::nullopt;
  return whole_movement(c, "the hands rise only " + fixed(c.lift_mm) + " mm above rest (less than " +
                               fixed(c.options.min_lift_mm) + " mm): no lift to cut at; the sign is the whole movement");
}

/// The first and last rows of the movement where `inside(row)`; nullopt when there is none.
template <std::floating_point Real, class Inside>
std::optional<std::pair<index_type, index_type>> rows_inside(const boundary_context<Real>& c, Inside inside) {
  index_type first = -1, last = -1;
  for (index_type r = c.onset; r <= c.offset; ++r)
    if (inside(r)) {
      if (first < 0) first = r;
      last = r;
    }
  if (first < 0) return std::nullopt;
  return std::pair{first, last};
}

/// Rows where the hands are lifted at least `fraction` of the peak lift above rest.
template <std::floating_point Real>
auto lifted(const boundary_context<Real>& c, double fraction) {
  return [&c, fraction](index_type r) {
    const double v = c.height[std::size_t(r)];
    return std::isfinite(v) && v - c.rest_height_mm >= fraction * c.lift_mm;
  };
}

template <std::floating_point Real>
std::string lifted_text(const boundary_context<Real>& c, double fraction) {
  return "lifted " + fixed(fraction * c.lift_mm) + " mm above rest (" + fixed(fraction, 2) + " of the peak lift " +
         fixed(c.lift_mm) + " mm)";
}

template <std::floating_point Real>
std::string rows_text(const boundary_context<Real>& c, index_type first, index_type last) {
  return frame_text(c.take.frame_number(first)) + " to " + frame_text(c.take.frame_number(last));
}

/// The hands of `take` after checking it (two frames at least, a vertical axis of x, y or z,
/// a guess `markers::guess_hands` does not refuse); `who` names the caller in the errors.
template <std::floating_point Real>
markers::hand_choice checked_hands(const clip<Real>& take, const boundary_options& o, const char* who) {
  using gapless::detail::expects;
  const index_type n = take.frames();
  expects(n >= 2, [&] { return std::string(who) + ": the take has " + std::to_string(n) + " frames; need at least 2"; });
  const int vertical = static_cast<int>(o.vertical_axis);
  expects(vertical >= 0 && vertical <= 2,
          [&] { return std::string(who) + ": vertical_axis " + std::to_string(vertical) + " is not x, y or z"; });
  auto choice = markers::guess_hands(take, o.hands, o.vertical_axis);
  expects(choice.refused.empty(),
          [&] { return std::string(who) + ": " + choice.refused + "; name the hand markers (the hands option)"; });
  return choice;
}

/// The peak of the hands' smoothed speed `s`; throws when no row has one (the hands have no
/// two consecutive valid frames).
template <std::floating_point Real>
double measured_peak(const clip<Real>& take, const markers::hand_choice& choice, std::span<const double> s, const char* who) {
  double peak = 0;
  bool measured = false;
  for (double v : s)
    if (std::isfinite(v)) peak = std::max(peak, v), measured = true;
  gapless::detail::expects(measured, [&] {
    return std::string(who) + ": the hands (" + choice.describe(take) + ") have no two consecutive valid frames in the take's " +
           std::to_string(take.frames()) +
           " frames: no speed to find the sign by (fill the gaps first, name other hands, or give the range)";
  });
  return peak;
}

/// The hysteresis thresholds of the movement (mm/s): the hands certainly move above `high`
/// and are still again below `low`, fractions of the peak speed with a floor.
struct speed_thresholds {
  double high = 0, low = 0;
};
inline speed_thresholds movement_thresholds(double peak, const boundary_options& o) {
  return {std::max(o.start_fraction * peak, o.min_speed_mm_s), std::max(o.stop_fraction * peak, 0.5 * o.min_speed_mm_s)};
}

/// The first and last rows where the speed `s` exceeds `high` (NaN rows never do); −1, −1 when
/// none does.
inline std::pair<index_type, index_type> fast_rows(std::span<const double> s, double high) {
  index_type first = -1, last = -1;
  for (index_type r = 0; r < static_cast<index_type>(s.size()); ++r)
    if (std::isfinite(s[std::size_t(r)]) && s[std::size_t(r)] > high) {
      if (first < 0) first = r;
      last = r;
    }
  return {first, last};
}

} // namespace detail

/// The default rule: the sign is the stretch between the end of the lift out of rest and the
/// start of the drop back — the speed minima where the hands arrive in, and leave, the
/// signing space (lifted `space_fraction` of their peak lift above rest).
struct speed_minima {
  static constexpr const char* name = "speed minima";
  /// The hands are in signing space when lifted at least this fraction of their highest
  /// lift above the rest height.
  double space_fraction = 0.3;
  /// A rise or fall of the speed smaller than this fraction of its peak is a ripple (marker
  /// jitter), not the end of the lift or the start of the drop.
  double ripple_fraction = 0.05;

  template <std::floating_point Real>
  boundary_cut cut(const boundary_context<Real>& c) const {
    if (auto whole = detail::too_little_lift(c)) return *whole;
    const auto in = detail::rows_inside(c, detail::lifted(c, space_fraction));
    if (!in) return detail::whole_movement(c, "the hands never enter the signing space; the sign is the whole movement");
    const auto [first_in, last_in] = *in;
    boundary_cut out{0, 0, {"hands " + detail::lifted_text(c, space_fraction) + " from " +
                            detail::rows_text(c, first_in, last_in)}};
    const double tolerance = ripple_fraction * c.peak_speed_mm_s;
    const index_type begin = detail::walk_to_minimum(c.speed, first_in, last_in, +1, tolerance);
    const index_type last = detail::walk_to_minimum(c.speed, last_in, begin, -1, tolerance);
    if (last - begin + 1 < std::max<index_type>(3, static_cast<index_type>(std::lround(0.1 * c.take.rate())))) {
      // No stillness inside the signing space to end the lift at (one sweep up and down, as
      // in a jump): the sign is the whole time in signing space.
      out.begin = first_in;
      out.end = last_in + 1;
      out.notes.push_back("no speed minimum between the lift and the drop leaves a sign of 0.1 s or more; the sign "
                          "is the whole time in signing space");
      return out;
    }
    out.begin = begin;
    out.end = last + 1;
    out.notes.push_back("sign: from the speed minimum ending the lift, " + detail::frame_text(c.take.frame_number(begin)) +
                        ", to the one starting the drop, " + detail::frame_text(c.take.frame_number(last)));
    return out;
  }
};

/// The thesis's signing-space rule (ch. 3.3): the sign is the frames where a hand is inside
/// the signing space, first to last. The space is the box `space` when given, else "lifted
/// `space_fraction` of the peak lift above rest".
struct signing_space {
  static constexpr const char* name = "signing space";
  std::optional<box> space = {};
  double space_fraction = 0.3;

  template <std::floating_point Real>
  boundary_cut cut(const boundary_context<Real>& c) const {
    std::optional<std::pair<index_type, index_type>> in;
    std::string space_text;
    if (space) {
      in = detail::rows_inside(c, [&](index_type r) {
        for (index_type m : c.hands) {
          const Eigen::Vector3d p = c.take.position(r, m).template cast<double>();
          if (p.allFinite() && space->contains(p)) return true;
        }
        return false;
      });
      space_text = "inside the signing-space box";
    } else {
      if (auto whole = detail::too_little_lift(c)) return *whole;
      in = detail::rows_inside(c, detail::lifted(c, space_fraction));
      space_text = detail::lifted_text(c, space_fraction);
    }
    if (!in) return detail::whole_movement(c, "the hands never enter the signing space; the sign is the whole movement");
    const auto [first_in, last_in] = *in;
    return {first_in, last_in + 1,
            {"signing space: hands " + space_text + " from " + detail::rows_text(c, first_in, last_in)}};
  }
};

/// The boundaries of the sign in `take`: the hands' movement from rest to rest (onset and
/// offset from their smoothed speed with hysteresis), then `rule` decides the sign inside it.
/// Every threshold is relative to the take itself, so a slow and a fast signer are cut alike.
/// A take without movement above the thresholds comes back whole, with a note saying so.
/// O(frames × hands). Throws on a manual range outside the take, hand names the take lacks,
/// a guess of hands that `markers::guess_hands` refuses (a take of only gaps among them), or
/// (without a manual range) hands that have no two consecutive valid frames to measure a
/// speed from.
template <std::floating_point Real, class Rule>
  requires boundary_rule<Rule, Real>
sign_boundaries find_sign_boundaries(const clip<Real>& take, const Rule& rule, const boundary_options& o = {}) {
  using gapless::detail::expects;
  sign_boundaries out;
  const index_type n = take.frames();
  const auto choice = detail::checked_hands(take, o, "find_sign_boundaries");
  const auto& hands = choice.markers;
  for (index_type m : hands) out.hands.push_back(take.marker_name(m));
  out.hands_chosen = choice.rule;
  out.begin = out.movement_begin = 0;
  out.end = out.movement_end = n;
  if (o.manual) {
    const index_type b = o.manual->first, e = o.manual->second; // named, so lambdas may capture them (C++20 bindings: not before clang 16)
    expects(0 <= b && b < e && e <= n, [&] {
      return "find_sign_boundaries: manual rows [" + std::to_string(b) + ", " + std::to_string(e) +
             ") are not a non-empty range inside the take's " + std::to_string(n) + " frames";
    });
    out.begin = b;
    out.end = e;
    out.rule = "manual";
    out.notes.push_back("manual: " + detail::frame_text(take.frame_number(b)) + " to " +
                        detail::frame_text(take.frame_number(e - 1)));
    return out;
  }

  const std::vector<double> s = hand_speed(take, hands, o.smoothing_s);
  const std::vector<double> h = hand_height(take, hands, o.vertical_axis);
  const double peak = detail::measured_peak(take, choice, s, "find_sign_boundaries");
  out.peak_speed_mm_s = peak;
  const detail::speed_thresholds thresholds = detail::movement_thresholds(peak, o);
  const double high = thresholds.high, low = thresholds.low;
  auto speed = [&](index_type r) { return std::isfinite(s[std::size_t(r)]) ? s[std::size_t(r)] : 0.0; };
  const auto fast = detail::fast_rows(s, high);
  const index_type first_fast = fast.first, last_fast = fast.second; // named: lambdas capture them
  if (first_fast < 0) {
    out.rule = "none";
    out.notes.push_back("no movement: the hands' speed never exceeds " + detail::fixed(high) +
                        " mm/s; the whole take is the sign");
    return out;
  }
  index_type onset = first_fast, offset = last_fast;
  while (onset > 0 && speed(onset - 1) >= low) --onset;
  while (offset + 1 < n && speed(offset + 1) >= low) ++offset;
  out.movement_begin = onset;
  out.movement_end = offset + 1;
  out.notes.push_back("movement: " + detail::frame_text(take.frame_number(onset)) + " to " +
                      detail::frame_text(take.frame_number(offset)) + " (hand speed above " + detail::fixed(low) +
                      " mm/s around the stretch above " + detail::fixed(high) + " mm/s; peak " +
                      detail::fixed(peak) + " mm/s)");

  // Rest height: the hands outside the movement (or where it starts, if it fills the take).
  std::vector<double> rest;
  for (index_type r = 0; r < n; ++r)
    if (r < onset || r > offset) rest.push_back(h[std::size_t(r)]);
  out.rest_height_mm = rest.size() >= 3 ? detail::median(rest) : h[std::size_t(onset)];
  double lift = 0;
  for (index_type r = onset; r <= offset; ++r)
    if (std::isfinite(h[std::size_t(r)])) lift = std::max(lift, h[std::size_t(r)] - out.rest_height_mm);
  out.peak_lift_mm = lift;

  const boundary_context<Real> context{take, hands, s, h, onset, offset, out.rest_height_mm, lift, peak, o};
  boundary_cut cut = rule.cut(context);
  expects(onset <= cut.begin && cut.begin < cut.end && cut.end <= offset + 1, [&] {
    return "find_sign_boundaries: rule \"" + std::string(std::string_view(rule.name)) + "\" cut rows [" +
           std::to_string(cut.begin) + ", " + std::to_string(cut.end) + "), not a non-empty range inside the movement [" +
           std::to_string(onset) + ", " + std::to_string(offset + 1) + ")";
  });
  out.begin = cut.begin;
  out.end = cut.end;
  out.rule = std::string(std::string_view(rule.name));
  for (auto& note : cut.notes) out.notes.push_back(std::move(note));
  return out;
}

/// `find_sign_boundaries` with the default rule, `speed_minima`.
template <std::floating_point Real>
sign_boundaries find_sign_boundaries(const clip<Real>& take, const boundary_options& o = {}) {
  return find_sign_boundaries(take, speed_minima{}, o);
}

/// The take cut to its sign plus `context_frames` rows on each side (fewer where the take
/// ends), as a `sign` whose [begin, end) are the boundaries' rows in the cut clip.
template <std::floating_point Real>
sign<Real> trim(const clip<Real>& take, const sign_boundaries& b, index_type context_frames = 0) {
  gapless::detail::expects(0 <= b.begin && b.begin < b.end && b.end <= take.frames() && context_frames >= 0, [&] {
    return "trim: boundaries [" + std::to_string(b.begin) + ", " + std::to_string(b.end) + ") with " +
           std::to_string(context_frames) + " context frames do not fit the take's " + std::to_string(take.frames()) +
           " frames";
  });
  const index_type first = std::max<index_type>(0, b.begin - context_frames);
  const index_type last = std::min<index_type>(take.frames(), b.end + context_frames);
  return {take.sub_clip(first, last), b.begin - first, b.end - first};
}

} // namespace gapless::splice
