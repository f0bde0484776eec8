// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Transition policies: how the frames between two signs are made. Each policy is a small
/// value type with `transition(a, b, frames)`, returning `frames` rows × (3 × markers) of
/// positions in a's marker order (b has the same markers in the same order; `concatenate`
/// sees to that). Time runs in frames: a's last sign row is t = −1, b's first is t = frames.
/// A channel a policy cannot make (too few valid context samples) stays NaN.

#include <Eigen/Core>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/interp/concepts.hpp"
#include "gapless/interp/cubic_spline.hpp"
#include "gapless/interp/quintic_hermite.hpp"
#include "gapless/splice/motion.hpp"
#include "gapless/splice/sign.hpp"

namespace gapless::splice {

/// A transition policy for clips of scalar `Real`: `transition(a, b, frames)` makes the
/// frames × 3·markers between sign a's last row and b's first, and `name` (a static
/// constant of the policy type, or a member of a policy chosen at run time such as
/// `any_transition`) says what made them in the sentence's notes.
template <class P, class Real>
concept transition_policy = std::floating_point<Real> && std::copyable<P> &&
    requires(const P& p, const sign<Real>& a, const sign<Real>& b, index_type frames) {
      { p.transition(a, b, frames) } -> std::same_as<typename clip<Real>::matrix>;
      { p.name } -> std::convertible_to<std::string_view>;
    };

/// The name of policy `p`, for notes and reports.
template <class P>
std::string policy_name(const P& p) {
  return std::string(std::string_view(p.name));
}

namespace detail {

template <std::floating_point Real>
typename clip<Real>::matrix unmade(const sign<Real>& a, index_type frames) {
  return clip<Real>::matrix::Constant(frames, a.take.data().cols(), std::numeric_limits<Real>::quiet_NaN());
}

/// The context knots of one channel (column `col`) across the junction: the valid samples
/// among a's last `context` sign rows (t = −context … −1) and b's first `context` sign rows
/// (t = frames … frames + context − 1); `context` = 0 takes every sign row.
template <class T, std::floating_point Real>
void junction_knots(const sign<Real>& a, const sign<Real>& b, index_type col, index_type context, index_type frames,
                    std::vector<T>& t, std::vector<T>& x) {
  t.clear();
  x.clear();
  const index_type ka = context > 0 ? std::min(context, a.frames()) : a.frames();
  const index_type kb = context > 0 ? std::min(context, b.frames()) : b.frames();
  for (index_type r = a.end - ka; r < a.end; ++r)
    if (const Real v = a.take.data()(r, col); !std::isnan(v)) t.push_back(T(r - a.end)), x.push_back(T(v));
  for (index_type r = b.begin; r < b.begin + kb; ++r)
    if (const Real v = b.take.data()(r, col); !std::isnan(v)) t.push_back(T(frames + r - b.begin)), x.push_back(T(v));
}

/// Weight of b's side at transition frame i of n: 10s³ − 15s⁴ + 6s⁵ with s = (i + 1)/(n + 1),
/// the minimum-jerk profile, so blends start and end with the weight at rest.
inline double fade_weight(index_type i, index_type n) {
  const double s = double(i + 1) / double(n + 1);
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

/// The junction's end points of marker m: a's last sign row and b's first.
template <std::floating_point Real>
std::pair<Eigen::Vector3d, Eigen::Vector3d> junction_ends(const sign<Real>& a, const sign<Real>& b, index_type m) {
  return {a.take.position(a.end - 1, m).template cast<double>(), b.take.position(b.begin, m).template cast<double>()};
}

/// Position, velocity and acceleration (per frame) at row `at` of column `col`, from the
/// least-squares quadratic through the valid samples of rows [first, last] (time measured
/// from `at`); the position is the sample itself, so the transition meets it exactly. With 3
/// rows this is the raw one-sided finite difference; more rows average the noise out. Empty
/// when fewer than 3 samples are valid or the sample at `at` is a gap.
template <std::floating_point Real>
std::optional<interp::endpoint_state<double>> local_state(const clip<Real>& c, index_type col, index_type at,
                                                         index_type first, index_type last) {
  const double x0 = double(c.data()(at, col));
  if (std::isnan(x0)) return std::nullopt;
  Eigen::Matrix<double, Eigen::Dynamic, 3> design(last - first + 1, 3);
  Eigen::VectorXd y(last - first + 1);
  index_type n = 0;
  for (index_type r = first; r <= last; ++r)
    if (const double v = double(c.data()(r, col)); !std::isnan(v)) {
      const double t = double(r - at);
      design.row(n) << 1.0, t, t * t;
      y(n++) = v;
    }
  if (n < 3) return std::nullopt;
  const Eigen::Vector3d q = design.topRows(n).colPivHouseholderQr().solve(y.head(n));
  return interp::endpoint_state<double>{x0, q(1), 2 * q(2)};
}

/// ∫ (x‴)² dt of the quintic Hermite piece over [0, h] between two states (exact: 3-point
/// Gauss–Legendre on the square of a quadratic).
inline double jerk_cost(double h, const interp::endpoint_state<double>& s0, const interp::endpoint_state<double>& s1) {
  const double A = s1.position - s0.position - h * s0.velocity - 0.5 * h * h * s0.acceleration;
  const double B = h * (s1.velocity - s0.velocity - h * s0.acceleration);
  const double C = h * h * (s1.acceleration - s0.acceleration);
  const double c3 = 10 * A - 4 * B + 0.5 * C, c4 = -15 * A + 7 * B - C, c5 = 6 * A - 3 * B + 0.5 * C;
  const double nodes[3] = {0.5 - std::sqrt(0.15), 0.5, 0.5 + std::sqrt(0.15)}, weights[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double u = nodes[i], j = 6 * c3 + 24 * c4 * u + 60 * c5 * u * u;
    sum += weights[i] * j * j;
  }
  return sum / std::pow(h, 5);
}

/// The arch via point of one marker: the chord's midpoint, lifted perpendicular to the chord
/// along the vertical by `ratio` × the chord's length.
inline Eigen::Vector3d arch_point(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double ratio, axis vertical_axis) {
  const Eigen::Vector3d chord = p1 - p0;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  up(static_cast<int>(vertical_axis)) = 1;
  const double length = chord.norm();
  if (length > 0) up -= chord * (up.dot(chord) / (length * length));
  const double n = up.norm();
  return 0.5 * (p0 + p1) + (n > 1e-9 ? Eigen::Vector3d(up / n * ratio * length) : Eigen::Vector3d::Zero());
}

} // namespace detail

namespace detail {

/// `F` per coordinate over each channel's `junction_knots`, plus, where `via(m)` gives a
/// point for marker m, that point as one more knot in the middle of the transition
/// (t = (frames − 1)/2). Channels with fewer knots than `F::minimum_points` stay NaN.
template <interp::buildable_interpolant F, std::floating_point Real, class ViaPoint>
typename clip<Real>::matrix interpolate_junction(const sign<Real>& a, const sign<Real>& b, index_type frames,
                                                 index_type context, const typename F::options& options, ViaPoint via) {
  using T = typename F::value_type;
  auto out = unmade(a, frames);
  std::vector<T> t, x, at(static_cast<std::size_t>(frames)), y(static_cast<std::size_t>(frames));
  for (index_type i = 0; i < frames; ++i) at[std::size_t(i)] = T(i);
  const T middle = T(frames - 1) / 2;
  for (index_type m = 0; m < a.take.markers(); ++m) {
    const std::optional<Eigen::Vector3d> point = via(m);
    for (int axis = 0; axis < 3; ++axis) {
      const index_type col = 3 * m + axis;
      junction_knots(a, b, col, context, frames, t, x);
      if (point && point->allFinite() && frames >= 1) {
        const auto pos = std::upper_bound(t.begin(), t.end(), middle) - t.begin();
        t.insert(t.begin() + pos, middle);
        x.insert(x.begin() + pos, T((*point)(axis)));
      }
      if (t.size() < F::minimum_points) continue;
      const F f(t, x, options);
      f.evaluate(at, y, interp::derivative::value);
      for (index_type i = 0; i < frames; ++i) out(i, col) = Real(y[std::size_t(i)]);
    }
  }
  return out;
}

} // namespace detail

/// The thesis's method (ch. 3.3): `[first; zeros(gap); second]`, then the interpolant `F` per
/// coordinate over the valid samples of `context_frames` sign rows on each side (0 = every
/// row of both signs). Any `interp::buildable_interpolant`: linear, pchip, cubic_spline,
/// akima, makima, catmull_rom, quintic_spline. O(context) per channel.
template <interp::buildable_interpolant F>
struct interpolated {
  static constexpr const char* name = F::name;
  index_type context_frames = 0;
  typename F::options options{};

  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    return detail::interpolate_junction<F>(a, b, frames, context_frames, options,
                                           [](index_type) { return std::optional<Eigen::Vector3d>{}; });
  }
};

/// The thesis's best-looking transition (ch. 3.3, "spline … through a precalculated arch"):
/// the interpolant `F` (a not-a-knot cubic spline by default) over `context_frames` sign rows
/// on each side and one via point in the middle of the transition, lifted above the
/// straight path by `arch_ratio` × the distance the marker travels (perpendicular to its
/// chord, along the vertical). `fit_arch_ratio` learns the ratio from natural movement.
template <interp::buildable_interpolant F = interp::cubic_spline<double>>
struct arched {
  static constexpr const char* name = "arched spline";
  index_type context_frames = 0;
  double arch_ratio = 0.1;
  axis vertical_axis = axis::z;
  typename F::options options{};

  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    return detail::interpolate_junction<F>(a, b, frames, context_frames, options, [&](index_type m) {
      const auto [p0, p1] = detail::junction_ends(a, b, m);
      return std::optional<Eigen::Vector3d>(detail::arch_point(p0, p1, arch_ratio, vertical_axis));
    });
  }
};

/// The minimum-jerk transition (Flash & Hogan 1985): per coordinate, the quintic matching
/// position, velocity and acceleration at a's last sign row and b's first, the derivatives
/// taken from a least-squares quadratic over `derivative_frames` sign rows at each end (3 =
/// raw finite differences; more is robust to marker noise). With `via_arch_ratio`, the path
/// passes through the arch point of `arched` at the middle of the transition, with the
/// velocity and acceleration there that minimise the total jerk of the two pieces.
struct minimum_jerk {
  static constexpr const char* name = "minimum jerk";
  index_type derivative_frames = 9;
  std::optional<double> via_arch_ratio = std::nullopt;
  axis vertical_axis = axis::z;

  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    gapless::detail::expects(derivative_frames >= 3, [&] {
      return "minimum_jerk: derivative_frames = " + std::to_string(derivative_frames) + "; need at least 3";
    });
    auto out = detail::unmade(a, frames);
    const double t1 = double(frames); // a's end at t = −1, b's start at t = frames
    for (index_type m = 0; m < a.take.markers(); ++m) {
      const auto [p0, p1] = detail::junction_ends(a, b, m);
      const Eigen::Vector3d via = via_arch_ratio ? detail::arch_point(p0, p1, *via_arch_ratio, vertical_axis)
                                                 : Eigen::Vector3d::Constant(std::nan(""));
      for (int axis = 0; axis < 3; ++axis) {
        const index_type col = 3 * m + axis;
        const index_type wa = std::min(derivative_frames, a.frames()), wb = std::min(derivative_frames, b.frames());
        const auto s0 = detail::local_state(a.take, col, a.end - 1, a.end - wa, a.end - 1);
        auto s1 = detail::local_state(b.take, col, b.begin, b.begin, b.begin + wb - 1);
        if (!s0 || !s1) continue;
        if (!via.allFinite()) {
          const auto q = interp::minimum_jerk(-1.0, t1, *s0, *s1);
          for (index_type i = 0; i < frames; ++i) out(i, col) = Real(q(double(i)));
          continue;
        }
        const double tm = (t1 - 1) / 2, h0 = tm + 1, h1 = t1 - tm;
        auto cost = [&](double v, double acc) {
          const interp::endpoint_state<double> sv{via(axis), v, acc};
          return detail::jerk_cost(h0, *s0, sv) + detail::jerk_cost(h1, sv, *s1);
        };
        // The cost is a quadratic in (v, acc): read its coefficients off six values, solve.
        const double c = cost(0, 0), g1 = (cost(1, 0) - cost(-1, 0)) / 2, g2 = (cost(0, 1) - cost(0, -1)) / 2;
        const double h11 = (cost(1, 0) + cost(-1, 0)) / 2 - c, h22 = (cost(0, 1) + cost(0, -1)) / 2 - c;
        const double h12 = cost(1, 1) - c - g1 - g2 - h11 - h22;
        Eigen::Matrix2d hessian;
        hessian << 2 * h11, h12, h12, 2 * h22;
        const Eigen::Vector2d best = hessian.ldlt().solve(Eigen::Vector2d(-g1, -g2));
        const interp::quintic_hermite<double> q({-1.0, tm, t1}, {s0->position, via(axis), s1->position},
                                                {s0->velocity, best(0), s1->velocity},
                                                {s0->acceleration, best(1), s1->acceleration});
        for (index_type i = 0; i < frames; ++i) out(i, col) = Real(q(double(i)));
      }
    }
    return out;
  }
};

/// Cross-fade of overlapping windows, as motion graphs blend clips (Kovar, Gleicher & Pighin
/// 2002): a's own continuation after its sign (its take's rows after `end`) fades into b's
/// own lead-in (the rows before b's `begin`), with the weight 10s³ − 15s⁴ + 6s⁵ of
/// s = (i + 1)/(frames + 1). Past the end (start) of a take its last (first) row is held.
struct cross_fade {
  static constexpr const char* name = "cross-fade";

  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    auto out = detail::unmade(a, frames);
    for (index_type i = 0; i < frames; ++i) {
      const index_type ra = std::min(a.end + i, a.take.frames() - 1);
      const index_type rb = std::max<index_type>(b.begin - frames + i, 0);
      const double w = detail::fade_weight(i, frames);
      for (index_type col = 0; col < out.cols(); ++col)
        out(i, col) = Real((1 - w) * double(a.take.data()(ra, col)) + w * double(b.take.data()(rb, col)));
    }
    return out;
  }
};

/// The arch ratio natural movement has: the median over `moves` of each movement's largest
/// distance from its straight line divided by its length (0 when there are none).
inline double fit_arch_ratio(const std::vector<movement>& moves) {
  std::vector<double> ratios;
  for (const auto& mv : moves)
    if (mv.distance_mm > 0) ratios.push_back(mv.arch_mm / mv.distance_mm);
  return ratios.empty() ? 0.0 : detail::median(std::move(ratios));
}

} // namespace gapless::splice
