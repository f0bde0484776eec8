// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Label swaps decided by the body: where two labels' inverse-kinematics residuals break
/// together (or one breaks beside a marker that is not seen), the frame is solved again with
/// the two labels exchanged, and the labels are exchanged over the runs of frames where the
/// exchanged fit is clearly the better one — also where a swap starts or ends inside a gap of
/// one of the two markers, which the continuity test of `markers::repair_labels` cannot see.
///
/// The thesis (§3.2.3) corrected such errors by hand. Testing labelling hypotheses by how well
/// a skeleton fits them is the principle of model-based labelling (Herda et al. 2001, "Using
/// skeleton-based tracking to increase the reliability of optical motion capture", Human
/// Movement Science 20); the per-frame exchange test, its margins and runs here follow no
/// published method (docs/reference/skeleton_labels.md).

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/markers/relabel.hpp"
#include "gapless/skeleton/ik.hpp"
#include "gapless/skeleton/skeleton.hpp"

namespace gapless::skeleton {

/// Thresholds of `skeleton::repair_labels`. The defaults are conservative: the untouched real
/// recordings (a sign-language take with full-body-fingers-83, three Plug-in-Gait takes) come
/// back unchanged (tests/skeleton_labels_test.cpp).
struct ik_relabel_options {
  /// A marker breaks at a frame when its residual (labels as they are) is at least
  /// max(`break_mm`, `break_factor` × its typical residual: the lower quartile over the take,
  /// which a label wrong over half the take does not raise).
  double break_mm = 8;
  double break_factor = 3;
  /// Candidate pairs at a frame: a breaking marker and another that is not seen or does not
  /// fit either (its residual above the `accept` bound below), whose model position is within
  /// this of the breaking marker's observed one (mm).
  double max_pair_distance_mm = 150;
  /// ... and whose segments are at most this many steps apart in the tree (0: the same
  /// segment; 1: parent and child; 2: siblings, such as two fingers of a hand).
  int max_segment_steps = 2;
  /// A frame supports the exchange when the robust cost of the exchanged fit (all markers,
  /// the IK's Cauchy loss at its scale, mm²) is lower by at least `margin`, and each of the
  /// two labels it sees fits within max(`accept_mm`, `accept_factor` × its typical residual);
  /// it opposes it when the cost is higher by `margin`, or when the labels as they are fit
  /// within that bound. (At the default 10 mm scale, one marker 6.5 mm off costs about 20.)
  double margin = 20;
  double accept_mm = 6;
  double accept_factor = 3;
  /// A run (frames without an opposing one) is exchanged when at least this many of its
  /// frames support the exchange; it runs from the first supporting frame to the last.
  index_type min_frames = 5;
  /// Frames tested on either side of the candidate frames.
  index_type pad_frames = 10;
  /// Rounds of solve, decide, exchange (a round that exchanges nothing ends the repair).
  int passes = 2;
  /// Inverse kinematics of the labels as they are (`solve_motion`, which `threads` speeds up)
  /// and of every exchanged frame.
  ik_options ik{};
};

namespace detail {

/// The IK's robust cost of residuals `r` (mm, NaN: not seen) at the loss's scale.
template <class Row>
double robust_cost(const Row& r, const ik_options& o) {
  const double s = o.scale_mm;
  double sum = 0;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    const double d = double(r[i]);
    if (!std::isfinite(d)) continue;
    switch (o.robust) {
    case loss::squared: sum += d * d / 2; break;
    case loss::huber: sum += d <= s ? d * d / 2 : s * (d - s / 2); break;
    case loss::cauchy: sum += s * s / 2 * std::log1p(d * d / (s * s)); break;
    }
  }
  return sum;
}

/// The lower quartile of the finite values of `v` (0 for none): a marker's typical residual
/// even when its label is wrong over half the take.
inline double lower_quartile(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return 0;
  const auto at = v.begin() + std::ptrdiff_t(v.size() / 4);
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

/// A run of frames [begin, end) over which body markers `a` and `b` (a < b) should exchange
/// labels, and the cost it saves.
struct exchange_run {
  index_type a = 0, b = 0;
  index_type begin = 0, end = 0;
  double gain = 0;
};

/// One round: the runs to exchange in `c` given its motion `m` (labels as they are).
template <std::floating_point Real>
std::vector<exchange_run> find_exchanges(const body<Real>& b, const clip<Real>& c, const motion<Real>& m,
                                         const ik_relabel_options& o) {
  const index_type frames = c.frames(), k = b.marker_count();
  const auto& col = m.columns;
  std::vector<double> threshold(static_cast<std::size_t>(k)), accept(static_cast<std::size_t>(k));
  for (index_type i = 0; i < k; ++i) {
    std::vector<double> r(static_cast<std::size_t>(frames));
    for (index_type f = 0; f < frames; ++f) r[static_cast<std::size_t>(f)] = double(m.residual_mm(f, i));
    const double typical = lower_quartile(std::move(r));
    threshold[static_cast<std::size_t>(i)] = std::max(o.break_mm, o.break_factor * typical);
    accept[static_cast<std::size_t>(i)] = std::max(o.accept_mm, o.accept_factor * typical);
  }
  const auto seen = [&](index_type f, index_type i) { return std::isfinite(m.residual_mm(f, i)); };
  const auto breaks = [&](index_type f, index_type i) {
    return seen(f, i) && double(m.residual_mm(f, i)) >= threshold[static_cast<std::size_t>(i)];
  };

  // Steps between segments in the tree, and the candidate frames per pair (a < b).
  const auto depth = [&](index_type j) {
    int d = 0;
    for (; j > 0; j = b.joints[static_cast<std::size_t>(j)].parent) ++d;
    return d;
  };
  const auto steps = [&](index_type x, index_type y) {
    int n = 0;
    for (int dx = depth(x), dy = depth(y); x != y; ++n) {
      if (dx >= dy) { x = b.joints[static_cast<std::size_t>(x)].parent; --dx; }
      else { y = b.joints[static_cast<std::size_t>(y)].parent; --dy; }
    }
    return n;
  };
  std::vector<char> near_in_tree(static_cast<std::size_t>(k * k));
  for (index_type i = 0; i < k; ++i)
    for (index_type j = 0; j < k; ++j)
      near_in_tree[static_cast<std::size_t>(i * k + j)] =
          steps(b.markers[static_cast<std::size_t>(i)].segment, b.markers[static_cast<std::size_t>(j)].segment) <= o.max_segment_steps;
  std::vector<std::vector<index_type>> candidates(static_cast<std::size_t>(k * k));
  std::vector<geometry::rigid_transform<Real>> frames_of;
  for (index_type f = 0; f < frames; ++f) {
    bool any = false;
    for (index_type i = 0; i < k && !any; ++i) any = breaks(f, i);
    if (!any) continue;
    segment_frames(b, m.poses[static_cast<std::size_t>(f)], frames_of);
    for (index_type i = 0; i < k; ++i) {
      if (!breaks(f, i)) continue;
      const vec3<Real> observed = c.position(f, col[static_cast<std::size_t>(i)]);
      for (index_type j = 0; j < k; ++j) {
        if (j == i || !near_in_tree[static_cast<std::size_t>(i * k + j)] || (seen(f, j) && double(m.residual_mm(f, j)) <= accept[static_cast<std::size_t>(j)])) continue;
        const auto& mk = b.markers[static_cast<std::size_t>(j)];
        const vec3<Real> model = frames_of[static_cast<std::size_t>(mk.segment)](mk.offset);
        if (double((observed - model).norm()) > o.max_pair_distance_mm) continue;
        auto& list = candidates[static_cast<std::size_t>(std::min(i, j) * k + std::max(i, j))];
        if (list.empty() || list.back() != f) list.push_back(f);
      }
    }
  }

  std::vector<exchange_run> runs;
  ik_solver<Real> solver(b, o.ik);
  Eigen::Matrix<Real, 3, Eigen::Dynamic> targets;
  std::vector<Real> residual(static_cast<std::size_t>(k));
  enum class verdict { neutral, support, oppose };
  std::vector<verdict> says;
  std::vector<double> gains;
  for (index_type a = 0; a < k; ++a)
    for (index_type bb = a + 1; bb < k; ++bb) {
      const auto& list = candidates[static_cast<std::size_t>(a * k + bb)];
      for (std::size_t w = 0; w < list.size();) {
        // A window: the candidate frames closer than two pads, padded.
        std::size_t last = w;
        while (last + 1 < list.size() && list[last + 1] - list[last] <= 2 * o.pad_frames) ++last;
        const index_type begin = std::max<index_type>(0, list[w] - o.pad_frames);
        const index_type end = std::min(frames, list[last] + o.pad_frames + 1);
        w = last + 1;
        says.assign(static_cast<std::size_t>(end - begin), verdict::neutral);
        gains.assign(static_cast<std::size_t>(end - begin), 0.0);
        for (index_type f = begin; f < end; ++f) {
          const bool sa = seen(f, a), sb = seen(f, bb);
          if (!sa && !sb) continue; // nothing to exchange: neutral
          const auto slot = static_cast<std::size_t>(f - begin);
          // The labels as they are fit: opposed.
          if ((!sa || double(m.residual_mm(f, a)) <= accept[static_cast<std::size_t>(a)]) &&
              (!sb || double(m.residual_mm(f, bb)) <= accept[static_cast<std::size_t>(bb)])) {
            says[slot] = verdict::oppose;
            continue;
          }
          marker_targets(c, col, f, targets);
          targets.col(a).swap(targets.col(bb));
          pose<Real> p = m.poses[static_cast<std::size_t>(f)];
          solver.solve(targets, p, residual);
          const double keep = robust_cost(m.residual_mm.row(f), o.ik);
          const double exchanged = robust_cost(Eigen::Map<const Eigen::Matrix<Real, Eigen::Dynamic, 1>>(residual.data(), k), o.ik);
          const double gain = keep - exchanged;
          const auto fits = [&](index_type i) {
            const Real r = residual[static_cast<std::size_t>(i)];
            return !std::isfinite(r) || double(r) <= accept[static_cast<std::size_t>(i)];
          };
          if (gain <= -o.margin) says[slot] = verdict::oppose;
          else if (gain >= o.margin && fits(a) && fits(bb)) says[slot] = verdict::support;
          gains[slot] = gain;
        }
        // Runs: stretches without an opposing frame, from the first supporting frame to the last.
        for (index_type f = begin; f < end;) {
          index_type first = -1, final = -1, support = 0;
          double gain = 0;
          for (; f < end && says[static_cast<std::size_t>(f - begin)] != verdict::oppose; ++f)
            if (says[static_cast<std::size_t>(f - begin)] == verdict::support) {
              if (first < 0) first = f;
              final = f;
              ++support;
              gain += gains[static_cast<std::size_t>(f - begin)];
            }
          if (support >= o.min_frames) runs.push_back({a, bb, first, final + 1, gain});
          ++f; // past the opposing frame
        }
      }
    }

  // The strongest runs first; a run sharing a marker and frames with a stronger one is dropped.
  std::sort(runs.begin(), runs.end(), [](const exchange_run& x, const exchange_run& y) { return x.gain > y.gain; });
  std::vector<exchange_run> kept;
  for (const auto& r : runs) {
    const bool clash = std::any_of(kept.begin(), kept.end(), [&](const exchange_run& q) {
      const bool shares = q.a == r.a || q.a == r.b || q.b == r.a || q.b == r.b;
      return shares && q.begin < r.end && r.begin < q.end;
    });
    if (!clash) kept.push_back(r);
  }
  return kept;
}

} // namespace detail

/// Finds and corrects label swaps in `take` by inverse kinematics of the calibrated body `b`
/// (see `ik_relabel_options`), typically after `markers::repair_labels`: swaps whose start or
/// end falls inside a gap of one of the two markers, and a label carrying another marker's
/// trajectory while that marker's own label is missing (the data moves to the right label;
/// the wrong one becomes a gap).
///
/// Each round solves the take's motion with the labels as they are (`solve_motion`); where a
/// marker's residual breaks (`break_mm`, `break_factor`) beside a marker that also breaks or
/// is not seen (`max_pair_distance_mm`), each frame around it is solved again from its pose
/// with the two labels exchanged — a new solve, since a segment carrying one marker (a
/// finger's hinge) follows whatever that marker's label is given, and the residuals of one
/// solve cannot tell which label is right. Frames where the exchanged fit's robust cost is
/// lower by `margin` and the exchanged labels fit support the exchange; runs of at least
/// `min_frames` supporting frames not interrupted by an opposing one are exchanged, the
/// strongest first, one per marker at a time. Every exchange is reported as a
/// `label_change::kind::swap` of the take's columns over [begin, end). Valid samples only move
/// between labels; only the body's markers are touched.
///
/// Cost: `passes` × `solve_motion` of the take, plus one warm-started solve per tested frame
/// and candidate pair. Throws when a marker of `b` is not a position in `take` (naming them),
/// or on options out of range.
template <std::floating_point Real>
markers::relabel_result<Real> repair_labels(const body<Real>& b, const clip<Real>& take, const ik_relabel_options& o = {}) {
  gapless::detail::expects(o.break_mm > 0 && o.break_factor >= 0 && o.max_pair_distance_mm > 0 && o.margin > 0 &&
                               o.accept_mm > 0 && o.accept_factor >= 0 && o.min_frames >= 1 && o.pad_frames >= 0 &&
                               o.passes >= 1 && o.max_segment_steps >= 0,
                           [&] {
                             return "skeleton::repair_labels: expected break_mm, max_pair_distance_mm, margin and accept_mm "
                                    "> 0, break_factor and accept_factor >= 0, min_frames >= 1, pad_frames >= 0, passes >= 1, max_segment_steps >= 0";
                           });
  validate(b);
  const auto columns = marker_columns(b, take);
  std::string missing;
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] < 0) missing += (missing.empty() ? "" : ", ") + b.markers[i].name;
  gapless::detail::expects(missing.empty(), [&] {
    return "skeleton::repair_labels: the take has no marker " + missing + " of skeleton '" + b.name +
           "'; calibrate the body on this marker set";
  });
  markers::relabel_result<Real> out{take, {}};
  clip<Real>& c = out.clip;
  if (c.frames() == 0) return out;
  for (int pass = 0; pass < o.passes; ++pass) {
    const motion<Real> m = solve_motion(b, c, o.ik);
    const auto runs = detail::find_exchanges(b, c, m, o);
    if (runs.empty()) break;
    for (const auto& r : runs) {
      const index_type ca = columns[static_cast<std::size_t>(r.a)], cb = columns[static_cast<std::size_t>(r.b)];
      for (index_type f = r.begin; f < r.end; ++f) {
        const typename clip<Real>::point pa = c.position(f, ca), pb = c.position(f, cb);
        c.set_position(f, ca, pb);
        c.set_position(f, cb, pa);
      }
      out.report.changes.push_back(
          {markers::label_change::kind::swap, c.marker_name(ca), c.marker_name(cb), ca, cb, r.begin, r.end});
    }
  }
  std::sort(out.report.changes.begin(), out.report.changes.end(), [](const markers::label_change& x, const markers::label_change& y) {
    return x.begin != y.begin ? x.begin < y.begin : x.marker_index < y.marker_index;
  });
  return out;
}

} // namespace gapless::skeleton
