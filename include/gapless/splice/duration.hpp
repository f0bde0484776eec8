// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Duration models: how many frames a transition gets. A model is a small value type with
/// `frames(junction)`; the junction says how far the hands travel and at what rate.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/splice/motion.hpp"

namespace gapless::splice {

/// What a duration model sees of a junction between two signs.
struct junction {
  double distance_mm = 0; ///< the farthest any hand marker travels, a's end to b's start
  double rate_hz = 100;
};

/// A duration model: the number of frames inserted between a's last sign row and b's first.
template <class D>
concept duration_model = std::copyable<D> && requires(const D& d, const junction& j) {
  { d.frames(j) } -> std::convertible_to<index_type>;
};

namespace detail {

/// The frame count `f` (a model's real-valued result) rounded, at least `minimum`, without
/// overflow: a count beyond what `index_type` holds saturates at its maximum (which the
/// caller's maximum transition then refuses). Throws naming `model` and the junction's travel
/// when the travel is not a finite distance ≥ 0 or `f` is NaN.
inline index_type checked_frames(double f, index_type minimum, const junction& j, const char* model) {
  gapless::detail::expects(std::isfinite(j.distance_mm) && j.distance_mm >= 0 && std::isfinite(j.rate_hz) && j.rate_hz > 0,
                           [&] {
                             return std::string("duration::") + model + ": a hand travel of " +
                                    std::to_string(j.distance_mm) + " mm at " + std::to_string(j.rate_hz) +
                                    " Hz; expected a finite distance >= 0 and a finite rate > 0";
                           });
  gapless::detail::expects(!std::isnan(f), [&] {
    return std::string("duration::") + model + ": no duration for a travel of " + std::to_string(j.distance_mm) +
           " mm (the model's parameters give NaN)";
  });
  // 2^62 is exactly representable, below the largest index_type, and far beyond any clip.
  constexpr double largest = 4611686018427387904.0;
  const index_type n = f >= largest ? std::numeric_limits<index_type>::max()
                                    : static_cast<index_type>(std::llround(std::max(f, -1.0)));
  return std::max(minimum, n);
}

} // namespace detail

namespace duration {

/// Always `count` frames.
struct fixed {
  index_type count = 30;
  index_type frames(const junction&) const noexcept { return count; }
};

/// The thesis's rule (ch. 3.3): `frames_per_distance` frames per `distance_mm` of hand travel
/// at `reference_rate_hz` (30 frames per 200 mm at 100 Hz), scaled to the clip's rate; at
/// least `minimum` frames. A count too large for `index_type` saturates at its maximum (no
/// wrap-around); a travel that is NaN, infinite or negative throws.
struct distance_rate {
  double frames_per_distance = 30;
  double distance_mm = 200;
  double reference_rate_hz = 100;
  index_type minimum = 1;
  index_type frames(const junction& j) const {
    const double f = frames_per_distance * j.distance_mm / distance_mm * j.rate_hz / reference_rate_hz;
    return detail::checked_frames(f, minimum, j, "distance_rate");
  }
};

/// A Fitts-like law (Fitts 1954; its "Shannon" form, MacKenzie 1992): the movement takes
/// T = a + b·log2(1 + D/c) seconds for a travel of D mm, so duration grows less than linearly
/// with distance. The movement from a's last sign row to b's first spans frames + 1 frame
/// intervals, so frames = round(T × rate) − 1, at least `minimum` (saturating, and throwing on
/// a travel that is not finite and ≥ 0, as `distance_rate`). `fit_fitts` learns a, b, c.
struct fitts {
  double a_s = 0.1;
  double b_s = 0.1;
  double c_mm = 100;
  index_type minimum = 1;
  double seconds(double distance_mm) const noexcept { return a_s + b_s * std::log2(1 + distance_mm / c_mm); }
  index_type frames(const junction& j) const {
    return detail::checked_frames(seconds(j.distance_mm) * j.rate_hz - 1, minimum, j, "fitts");
  }
};

} // namespace duration

/// A fitted Fitts law and how well it fits.
struct fitts_fit {
  duration::fitts law;
  double rms_s = 0;       ///< root-mean-square residual of the durations (s)
  std::size_t samples = 0;
};

/// Least-squares fit of `duration::fitts` to movements (distance, seconds), e.g. the
/// `movements` of natural recordings: for each c, a and b are the linear least-squares
/// solution (b held ≥ 0: duration never shrinks with distance); c minimises the residual over
/// a log grid of 1 … 10⁴ mm refined by golden-section search. Needs at least 3 movements;
/// throws otherwise.
inline fitts_fit fit_fitts(const std::vector<movement>& moves) {
  gapless::detail::expects(moves.size() >= 3, [&] {
    return "fit_fitts: " + std::to_string(moves.size()) + " movements; need at least 3 to fit a, b and c";
  });
  auto solve = [&](double c) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(moves.size());
    for (const auto& mv : moves) {
      const double x = std::log2(1 + mv.distance_mm / c);
      sx += x, sy += mv.seconds, sxx += x * x, sxy += x * mv.seconds;
    }
    const double var = sxx - sx * sx / n;
    double b = var > 0 ? (sxy - sx * sy / n) / var : 0;
    b = std::max(b, 0.0);
    const double a = (sy - b * sx) / n;
    double ss = 0;
    for (const auto& mv : moves) {
      const double r = a + b * std::log2(1 + mv.distance_mm / c) - mv.seconds;
      ss += r * r;
    }
    return fitts_fit{{a, b, c, 1}, std::sqrt(ss / n), moves.size()};
  };
  double best_log = 0, best = solve(1).rms_s;
  for (int i = 1; i <= 80; ++i)
    if (const double lc = 4.0 * i / 80, r = solve(std::pow(10.0, lc)).rms_s; r < best) best = r, best_log = lc;
  double lo = std::max(0.0, best_log - 0.05), hi = std::min(4.0, best_log + 0.05);
  const double golden = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 40; ++it) {
    const double m1 = hi - golden * (hi - lo), m2 = lo + golden * (hi - lo);
    if (solve(std::pow(10.0, m1)).rms_s < solve(std::pow(10.0, m2)).rms_s) hi = m2;
    else lo = m1;
  }
  return solve(std::pow(10.0, (lo + hi) / 2));
}

} // namespace gapless::splice
