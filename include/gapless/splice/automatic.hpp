// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Data-driven transitions: motion matching (borrow the most similar stretch of natural
/// movement) and `automatic`, which validates every candidate policy on the signs' own
/// movement and blends the best (core/validated_blend.hpp).

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/validated_blend.hpp"
#include "gapless/interp/akima.hpp"
#include "gapless/interp/cubic_spline.hpp"
#include "gapless/interp/quintic_spline.hpp"
#include "gapless/splice/sign.hpp"
#include "gapless/splice/transition.hpp"

namespace gapless::splice {

/// Motion matching (as motion graphs and in-betweening baselines do; Kovar, Gleicher &
/// Pighin 2002): among every stretch of `frames` + 2 rows of natural movement in the two
/// takes (a's and b's), the one whose displacement end to end best matches the junction's
/// (b's first sign row − a's last) and whose velocities at its ends best match the signs'
/// (weighted by `velocity_weight` × (frames + 1)², so both terms are in mm²), over the
/// channels valid at the junction, is copied, with the offsets at both ends blended out
/// (weight 10s³ − 15s⁴ + 6s⁵). Markers missing at the junction stay NaN. It shines on
/// repetitive movement (gait) and can be far off elsewhere: `automatic` keeps it only when
/// it validates. O((rows of both takes) × markers).
struct motion_matched {
  static constexpr const char* name = "motion matched";
  double velocity_weight = 1.0;

  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    auto out = detail::unmade(a, frames);
    const index_type cols = out.cols();
    if (frames < 1 || a.frames() < 2 || b.frames() < 2) return out;
    const Eigen::VectorXd a_end = a.take.data().row(a.end - 1).transpose().template cast<double>();
    const Eigen::VectorXd b_start = b.take.data().row(b.begin).transpose().template cast<double>();
    const Eigen::VectorXd target = b_start - a_end;
    const Eigen::VectorXd va = a_end - a.take.data().row(a.end - 2).transpose().template cast<double>();
    const Eigen::VectorXd vb = b.take.data().row(b.begin + 1).transpose().template cast<double>() - b_start;
    const double w = velocity_weight * double(frames + 1) * double(frames + 1);
    // Channels whose junction (ends and end velocities) is known are matched; the others,
    // a marker missing at the junction, stay NaN.
    std::vector<index_type> known;
    for (index_type k = 0; k < cols; ++k)
      if (std::isfinite(target(k) + va(k) + vb(k))) known.push_back(k);
    if (known.empty()) return out;
    double best = std::numeric_limits<double>::infinity();
    const clip<Real>* source = nullptr;
    index_type best_row = -1;
    for (const clip<Real>* c : {&a.take, &b.take}) {
      const auto& d = c->data();
      // Rows r−2 … r+frames+1 are read for the stretch r−1 … r+frames and its velocities.
      for (index_type r = 2; r + frames + 1 < c->frames(); ++r) {
        double cost = 0;
        for (std::size_t q = 0; q < known.size() && cost < best; ++q) {
          const index_type k = known[q];
          const double s0 = double(d(r - 1, k)), s1 = double(d(r + frames, k));
          const double disp = s1 - s0 - target(k);
          const double v0 = (double(d(r, k)) - double(d(r - 2, k))) / 2 - va(k);
          const double v1 = (double(d(r + frames + 1, k)) - double(d(r + frames - 1, k))) / 2 - vb(k);
          cost += disp * disp + w * (v0 * v0 + v1 * v1);
        }
        if (cost < best) best = cost, source = c, best_row = r; // NaN rows never win: NaN < best is false
      }
    }
    if (!source) return out;
    const auto& d = source->data();
    for (index_type i = 0; i < frames; ++i) {
      const double f = detail::fade_weight(i, frames);
      for (index_type k : known) {
        const double start_offset = a_end(k) - double(d(best_row - 1, k));
        const double end_offset = b_start(k) - double(d(best_row + frames, k));
        out(i, k) = Real(double(d(best_row + i, k)) + (1 - f) * start_offset + f * end_offset);
      }
    }
    return out;
  }
};

namespace detail {

/// The default candidates of `automatic`, as types.
using default_transition_candidates =
    std::tuple<interpolated<interp::cubic_spline<double>>, interpolated<interp::akima<double>>,
               interpolated<interp::quintic_spline<double>>, minimum_jerk, minimum_jerk, motion_matched>;

/// The candidates' settings when none are given: each policy's defaults, except in the default
/// list, where the quintic spline sees 48 sign rows and minimum jerk comes twice, with raw (3
/// rows) and smoothed (9 rows) end derivatives (docs/design/transitions.md has the measurements).
template <class Tuple>
Tuple initial_candidates() {
  if constexpr (std::is_same_v<Tuple, default_transition_candidates>)
    return {{}, {}, {.context_frames = 48}, {.derivative_frames = 3}, {.derivative_frames = 9}, {}};
  else
    return Tuple{};
}

} // namespace detail

/// The transition validated on the signs themselves, as `fill::automatic` is for gaps:
/// windows of the transition's length are cut out of the natural movement next to the
/// junction (`validation_windows` in all, alternately at the end of a and the start of b),
/// every candidate policy (`Candidates`, each a `transition_policy`) rebuilds them, and the
/// best `combine` candidates by mean squared error are blended with weights
/// 1 / (MSE + 1e-12 mm²) (where one leaves a sample NaN, the others make it); the ranking,
/// choice and mean are core/validated_blend.hpp's, shared with `fill::automatic`. When no
/// window fits (signs shorter than the transition), the first candidate alone. Costs about
/// validation_windows × the candidates' cost, plus the `combine` chosen ones once more.
///
/// `automatic` is the default list: not-a-knot spline, Akima and quintic spline over the
/// signs, minimum jerk with raw and with smoothed end derivatives, and motion matching. Add
/// a policy of your own with `automatic{}.with(mine{})`, or list your own candidates:
/// `automatic_of<A, B>{.candidates = {a, b}}`.
template <class... Candidates>
struct automatic_of {
  static constexpr const char* name = "auto";
  int validation_windows = 4;
  int combine = 3;
  std::tuple<Candidates...> candidates = detail::initial_candidates<std::tuple<Candidates...>>();

  /// The same policy with `more` candidates after these.
  template <class... More>
  automatic_of<Candidates..., More...> with(More... more) const {
    return {validation_windows, combine, std::tuple_cat(candidates, std::make_tuple(std::move(more)...))};
  }

  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    using matrix = typename clip<Real>::matrix;
    constexpr std::size_t count = sizeof...(Candidates);
    static_assert(count > 0, "automatic_of: give at least one candidate");
    static_assert((transition_policy<Candidates, Real> && ...), "automatic_of: every candidate must be a transition_policy");
    const index_type markers = a.take.markers();
    // squared[i](m): summed per-window mean squared error of candidate i on marker m; seen(m):
    // the windows in which marker m had truth.
    std::vector<Eigen::VectorXd> squared(count, Eigen::VectorXd::Zero(markers));
    Eigen::VectorXd seen = Eigen::VectorXd::Zero(markers);
    const index_type margin = std::max<index_type>(3, frames / 2);
    for (int j = 0; j < validation_windows; ++j) {
      // Window j: in a when j is even, in b when odd; the k-th of its side sits k windows in.
      const bool in_a = j % 2 == 0;
      const index_type depth = margin + (j / 2) * (frames + margin);
      const sign<Real>& s = in_a ? a : b;
      const index_type begin = in_a ? s.end - depth - frames : s.begin + depth;
      const index_type end = begin + frames;
      const index_type lo = in_a ? 0 : s.begin, hi = in_a ? s.end : s.take.frames();
      if (begin - lo < std::max<index_type>(frames, 6) || hi - end < 3) continue;
      const sign<Real> before{s.take.sub_clip(lo, begin), 0, begin - lo};
      const sign<Real> after{s.take.sub_clip(end, hi), 0, hi - end};
      const auto truth = s.take.data().middleRows(begin, frames);
      for_each_candidate(candidates, [&](std::size_t i, const auto& p) { score(p.transition(before, after, frames), truth, squared[i]); });
      for (index_type m = 0; m < markers; ++m)
        if (truth.middleCols(3 * m, 3).array().isFinite().rowwise().all().any()) seen(m) += 1;
    }
    // Candidates ranked by their error pooled over markers and windows. (Ranking each marker
    // by its own errors measured no better: docs/design/transitions.md.)
    std::vector<double> mse;
    if (seen.maxCoeff() > 0)
      for (std::size_t i = 0; i < count; ++i) mse.push_back(squared[i].sum() / seen.sum());
    std::vector<matrix> made(count);
    const auto make = [&](std::size_t k) {
      for_each_candidate(candidates, [&](std::size_t i, const auto& p) {
        if (i == k) made[i] = p.transition(a, b, frames);
      });
      return true;
    };
    const auto chosen = choose_blend(count, mse, static_cast<std::size_t>(combine), 1e-12, make);
    if (chosen.size() == 1) return made[chosen.front().candidate];
    matrix out = matrix::Constant(frames, 3 * markers, std::numeric_limits<Real>::quiet_NaN());
    for (index_type e = 0; e < out.size(); ++e)
      out.data()[e] = Real(blended_value(chosen, [&](std::size_t i) { return made[chosen[i].candidate].data()[e]; }));
    return out;
  }

private:
  /// Adds each marker's mean squared 3-D error of `made` against `truth` over the rows where
  /// the truth is valid to `squared`; a candidate that makes nothing there scores infinity.
  template <class Made, class Truth>
  static void score(const Made& made, const Truth& truth, Eigen::VectorXd& squared) {
    for (index_type m = 0; 3 * m + 2 < truth.cols(); ++m) {
      double sum = 0;
      index_type n = 0;
      for (index_type r = 0; r < truth.rows(); ++r) {
        double e = 0, t = 0;
        for (int k = 0; k < 3; ++k) {
          const double d = double(made(r, 3 * m + k)) - double(truth(r, 3 * m + k));
          e += d * d;
          t += double(truth(r, 3 * m + k));
        }
        if (!std::isfinite(t)) continue;
        sum += std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
        ++n;
      }
      if (n == 0) continue;
      squared(m) += sum / double(n);
    }
  }
};

/// The automatic transition with its default candidates (see `automatic_of`).
using automatic = automatic_of<interpolated<interp::cubic_spline<double>>, interpolated<interp::akima<double>>,
                               interpolated<interp::quintic_spline<double>>, minimum_jerk, minimum_jerk, motion_matched>;

} // namespace gapless::splice
