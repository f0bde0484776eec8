// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Duration models: how many frames a transition gets. A model is a small value type with
/// `frames(junction)`; the junction says how far the hands travel and at what rate.

#include <algorithm>
#include <cmath>
#include <concepts>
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

namespace duration {

/// Always `count` frames.
struct fixed {
  index_type count = 30;
  index_type frames(const junction&) const noexcept { return count; }
};

/// The thesis's rule (ch. 3.3): `frames_per_distance` frames per `distance_mm` of hand travel
/// at `reference_rate_hz` (30 frames per 200 mm at 100 Hz), scaled to the clip's rate; at
/// least `minimum` frames.
struct distance_rate {
  double frames_per_distance = 30;
  double distance_mm = 200;
  double reference_rate_hz = 100;
  index_type minimum = 1;
  index_type frames(const junction& j) const noexcept {
    const double f = frames_per_distance * j.distance_mm / distance_mm * j.rate_hz / reference_rate_hz;
    return std::max(minimum, static_cast<index_type>(std::lround(f)));
  }
};

/// A Fitts-like law (Fitts 1954; its "Shannon" form, MacKenzie 1992): the movement takes
/// T = a + b·log2(1 + D/c) seconds for a travel of D mm, so duration grows less than linearly
/// with distance. The movement from a's last sign row to b's first spans frames + 1 frame
/// intervals, so frames = round(T × rate) − 1, at least `minimum`. `fit_fitts` learns a, b, c.
struct fitts {
  double a_s = 0.1;
  double b_s = 0.1;
  double c_mm = 100;
  index_type minimum = 1;
  double seconds(double distance_mm) const noexcept { return a_s + b_s * std::log2(1 + distance_mm / c_mm); }
  index_type frames(const junction& j) const noexcept {
    return std::max(minimum, static_cast<index_type>(std::lround(seconds(j.distance_mm) * j.rate_hz)) - 1);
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
