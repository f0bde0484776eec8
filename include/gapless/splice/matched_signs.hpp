// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Every sign of a sentence whose glosses are known, by matching each sign's isolated take
/// (its template) along the sentence in order: the way to cut a sentence where the
/// transitions are no faster than the signs (`find_all_signs` cannot see them there).

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/markers/hands.hpp"
#include "gapless/splice/align.hpp"
#include "gapless/splice/all_signs.hpp"
#include "gapless/splice/boundaries.hpp"
#include "gapless/splice/motion.hpp"
#include "gapless/splice/sign.hpp"

namespace gapless::splice {

/// A gloss and one isolated performance of it: `example.take` rows [begin, end) are the sign
/// (as `find_sign_boundaries` cuts it, or by hand).
template <std::floating_point Real>
struct sign_template {
  std::string name;
  sign<Real> example;
};

/// How `match_signs` finds the templates in a sentence.
struct match_options {
  /// Hands, smoothing and vertical axis, as `find_sign_boundaries` (`manual` is refused). The
  /// hands are chosen in the sentence and found by name in every template.
  boundary_options boundaries = {};
  /// Markers that carry the body; empty = `markers::trunk_markers`' rule in the sentence.
  /// The hands are compared relative to them, so where the signer stands does not matter.
  std::vector<std::string> trunk = {};
  /// The sentence may sign a template at most this many times as slowly, or as fast: every
  /// template row is matched to one sentence row, consecutive template rows move on 1 to
  /// `max_stretch` sentence rows, or up to `max_squeeze` of them share one (1 to 8 each).
  index_type max_stretch = 2;
  index_type max_squeeze = 2;
  /// The hands' velocity counts beside their position, times this (s): a velocity off by
  /// 100 mm/s weighs as a position off by 50 mm at the default. Velocity does not change
  /// where the signer placed the sign (a few mm between takes, as large as a small sign's
  /// whole path), so it is what times the match; 0: positions only.
  double velocity_s = 0.5;
  /// A hand whose spread over the template's sign is less than this fraction of the most
  /// moving hand's is left out of the match: the sign keeps it still (at rest, or a base), so
  /// where it is tells nothing of the sign's timing, and in a sentence it may be on its way
  /// to or from the next two-handed sign.
  double still_hand = 0.25;
};

namespace detail {

/// Hand positions relative to the trunk, row by row: the hands' offsets from the trunk
/// markers' centroid, turned about the vertical by `turn` (radians). The centroid of a row
/// with trunk markers missing is the centroid of the take's mean trunk positions moved by the
/// valid markers' mean displacement, so that a marker dropping out does not jump it. 3·hands ×
/// frames; NaN where a hand (or every trunk marker) is missing.
template <std::floating_point Real>
Eigen::MatrixXd hands_on_trunk(const clip<Real>& c, const std::vector<index_type>& hands, const std::vector<index_type>& trunk,
                               const Eigen::Matrix3Xd& trunk_means, double turn, int vertical) {
  const index_type n = c.frames();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int valid_means = 0;
  for (index_type i = 0; i < trunk_means.cols(); ++i)
    if (trunk_means.col(i).allFinite()) centre += trunk_means.col(i), ++valid_means;
  if (valid_means) centre /= valid_means;
  const int u = (vertical + 1) % 3, w = (vertical + 2) % 3;
  const double cs = std::cos(turn), sn = std::sin(turn);
  Eigen::MatrixXd out(3 * static_cast<index_type>(hands.size()), n);
  for (index_type r = 0; r < n; ++r) {
    Eigen::Vector3d moved = Eigen::Vector3d::Zero();
    int count = 0;
    for (std::size_t i = 0; i < trunk.size(); ++i) {
      const Eigen::Vector3d p = c.position(r, trunk[i]).template cast<double>();
      const auto mean = trunk_means.col(static_cast<index_type>(i));
      if (p.allFinite() && mean.allFinite()) moved += p - mean, ++count;
    }
    for (std::size_t h = 0; h < hands.size(); ++h) {
      const Eigen::Vector3d p = c.position(r, hands[h]).template cast<double>();
      auto f = out.block<3, 1>(3 * static_cast<index_type>(h), r);
      if (!count || !p.allFinite()) {
        f.setConstant(nan);
        continue;
      }
      const Eigen::Vector3d d = p - (centre + moved / count);
      f = d;
      f(u) = cs * d(u) - sn * d(w);
      f(w) = sn * d(u) + cs * d(w);
    }
  }
  return out;
}

/// `positions` (3·hands × frames, `hands_on_trunk`) with each hand's velocity times `tau`
/// (s) beside it: 6·hands × frames, rows 6h … 6h + 2 the position of hand h, 6h + 3 … 6h + 5
/// its velocity (mm/s) × `tau` — a central difference over ±`half` rows, one-sided at the
/// ends, NaN where a row it needs is.
inline Eigen::MatrixXd with_velocity(const Eigen::MatrixXd& positions, double rate, double tau, index_type half) {
  const index_type hands = positions.rows() / 3, n = positions.cols();
  Eigen::MatrixXd out(6 * hands, n);
  for (index_type h = 0; h < hands; ++h)
    for (index_type r = 0; r < n; ++r) {
      const index_type a = std::max<index_type>(0, r - half), b = std::min<index_type>(n - 1, r + half);
      out.block<3, 1>(6 * h, r) = positions.block<3, 1>(3 * h, r);
      out.block<3, 1>(6 * h + 3, r) =
          b > a ? Eigen::Vector3d((positions.block<3, 1>(3 * h, b) - positions.block<3, 1>(3 * h, a)) * (rate * tau / double(b - a)))
                : Eigen::Vector3d::Zero();
    }
  return out;
}

} // namespace detail

/// The signs of `take`, a sentence of `glosses` in this order, each found by its template.
///
/// 1. Features: every hand's position relative to the trunk (`detail::hands_on_trunk`). Each
///    template is turned about the vertical so that its trunk faces as the sentence's does
///    (the 2-D Kabsch fit of the trunk markers' mean horizontal positions over each take, as
///    `alignment` turns a sign), so a signer who stood elsewhere or faced another way in the
///    isolated takes is matched alike.
/// 2. One dynamic programme over the sentence (a connected-template DTW, as in connected
///    word recognition): the sentence is free rows (the lift, transitions, the drop) and the
///    templates in order; every row of template k is matched to one sentence row, template
///    k's first row comes after template k − 1's last, and consecutive template rows move on
///    1 to `max_stretch` sentence rows or share one, up to `max_squeeze` of them (the slope
///    of the path stays within [1 / max_squeeze, max_stretch]). The cost is the sum over
///    template rows of the squared distance of the hands' features (mm²): position and
///    `velocity_s` × velocity (`detail::with_velocity`), over the hands the template moves
///    (`still_hand`). So a template costs the same number of terms however the sentence signs
///    it, and the rows between templates cost nothing. A hand missing in the sentence row or
///    the template row costs what the template's spread around its mean costs (as if it told
///    nothing).
/// 3. Each sign is the rows its template's path covers: from the sentence row matched to the
///    template's first row to the one matched to its last. Signs never overlap.
///
/// Each sign's confidence is 1 − (the match's RMS distance) / (the template's RMS spread of
/// the same features around their mean over the sign), at least 0: 1 is a perfect match, 0 is
/// no better than the sign's mean held still. The hands are chosen in the sentence (given, or
/// `markers::guess_hands`) and found by name in each template; the trunk markers are those
/// valid in the sentence and in every template. O(frames × Σ template rows × hands) time,
/// O(frames × Σ template rows) bytes. Throws (`gapless::invalid_argument`) naming the value on
/// no glosses, a template of no rows or out of its take, a rate that differs from the
/// sentence's, a hand marker missing from a template, no trunk marker shared, a sentence too
/// short for the templates, and as `find_sign_boundaries` does for the hands.
template <std::floating_point Real>
all_signs match_signs(const clip<Real>& take, std::span<const sign_template<Real>> glosses, const match_options& o = {}) {
  using gapless::detail::expects;
  const char* who = "match_signs";
  expects(!glosses.empty(), [] { return std::string("match_signs: no glosses: give the templates of the sentence's signs in order"); });
  expects(!o.boundaries.manual, [] { return std::string("match_signs: a manual range is one sign; use find_sign_boundaries for it"); });
  expects(o.max_stretch >= 1 && o.max_stretch <= 8,
          [&] { return "match_signs: max_stretch " + std::to_string(o.max_stretch) + " is not in 1 … 8"; });
  expects(o.max_squeeze >= 1 && o.max_squeeze <= 8,
          [&] { return "match_signs: max_squeeze " + std::to_string(o.max_squeeze) + " is not in 1 … 8"; });
  expects(o.velocity_s >= 0 && std::isfinite(o.velocity_s),
          [&] { return "match_signs: velocity_s " + detail::fixed(o.velocity_s, 3) + " is not a time of 0 or more"; });
  expects(o.still_hand >= 0 && o.still_hand <= 1,
          [&] { return "match_signs: still_hand " + detail::fixed(o.still_hand, 3) + " is not in [0, 1]"; });
  all_signs out;
  const index_type n = take.frames();
  const auto choice = detail::hands_and_speed(take, o.boundaries, out, who).first; // checks the hands, as find_sign_boundaries
  const int vertical = static_cast<int>(o.boundaries.vertical_axis);
  const index_type hands = static_cast<index_type>(choice.markers.size());
  const index_type half = std::max<index_type>(1, static_cast<index_type>(std::lround(0.02 * take.rate())));

  // The templates' checks, and the trunk markers valid in the sentence and in every template
  // (the same markers on both sides, or the centroids would differ by a constant).
  const auto chosen_trunk = markers::trunk_markers(take, o.trunk);
  std::string trunk_list;
  for (index_type m : chosen_trunk) trunk_list += (trunk_list.empty() ? "" : ", ") + take.marker_name(m);
  // usable[i]: chosen_trunk[i] is valid in the sentence and in every template so far; the
  // mean positions of every chosen trunk marker over each take (NaN where absent or invalid).
  const Eigen::Matrix3Xd sentence_means = detail::mean_positions(take, chosen_trunk, 0, n);
  std::vector<bool> usable(chosen_trunk.size());
  for (std::size_t i = 0; i < chosen_trunk.size(); ++i) usable[i] = sentence_means.col(index_type(i)).allFinite();
  std::vector<Eigen::Matrix3Xd> template_means;
  auto label = [&](std::size_t k) { return "template " + std::to_string(k + 1) + " (" + glosses[k].name + ")"; };
  for (std::size_t k = 0; k < glosses.size(); ++k) {
    const auto& ex = glosses[k].example;
    expects(ex.begin >= 0 && ex.begin < ex.end && ex.end <= ex.take.frames(), [&] {
      return "match_signs: " + label(k) + " has rows [" + std::to_string(ex.begin) + ", " + std::to_string(ex.end) +
             ") in a take of " + std::to_string(ex.take.frames()) + " frames; expected a sign of at least one row inside it";
    });
    expects(ex.take.rate() == take.rate(), [&] {
      return "match_signs: " + label(k) + " is at " + detail::fixed(ex.take.rate(), 3) + " Hz, the sentence at " +
             detail::fixed(take.rate(), 3) + " Hz; resample one first";
    });
    for (const auto& hand : out.hands)
      expects(ex.take.find_marker(hand).has_value(),
              [&] { return "match_signs: " + label(k) + " has no hand marker " + hand + " (the sentence's hands)"; });
    Eigen::Matrix3Xd means = Eigen::Matrix3Xd::Constant(3, index_type(chosen_trunk.size()), std::nan(""));
    std::vector<index_type> found_columns, found_markers;
    for (std::size_t i = 0; i < chosen_trunk.size(); ++i)
      if (const auto t = ex.take.find_marker(take.marker_name(chosen_trunk[i])))
        found_columns.push_back(index_type(i)), found_markers.push_back(*t);
    means(Eigen::all, found_columns) = detail::mean_positions(ex.take, found_markers, 0, ex.take.frames());
    bool any = false;
    for (std::size_t i = 0; i < chosen_trunk.size(); ++i) any |= usable[i] = usable[i] && means.col(index_type(i)).allFinite();
    expects(any, [&] { return "match_signs: no trunk marker (" + trunk_list + ") is valid in the sentence and in " + label(k); });
    template_means.push_back(std::move(means));
  }
  std::vector<index_type> trunk, trunk_columns; // the trunk markers used, and their columns of the means
  for (std::size_t i = 0; i < chosen_trunk.size(); ++i)
    if (usable[i]) trunk.push_back(chosen_trunk[i]), trunk_columns.push_back(index_type(i));
  const Eigen::Matrix3Xd trunk_means = sentence_means(Eigen::all, trunk_columns);
  const Eigen::MatrixXd f = detail::with_velocity(detail::hands_on_trunk(take, choice.markers, trunk, trunk_means, 0.0, vertical),
                                                  take.rate(), o.velocity_s, half);

  // 1. Each template's features over its sign, in the sentence's heading.
  struct prepared {
    Eigen::MatrixXd g;           ///< 6·hands × rows (`detail::with_velocity`)
    std::vector<double> spread2; ///< per hand: the mean squared distance of its features from their mean over the sign
    std::vector<double> weight;  ///< per hand: 1, or 0 for a hand the sign keeps still (`match_options::still_hand`)
    index_type first = 0; ///< the template's first row in the flattened state index
  };
  std::vector<prepared> ts;
  index_type states = 0;
  for (std::size_t k = 0; k < glosses.size(); ++k) {
    const auto& ex = glosses[k].example;
    std::vector<index_type> th, tt;
    for (const auto& hand : out.hands) th.push_back(*ex.take.find_marker(hand));
    for (index_type m : trunk) tt.push_back(*ex.take.find_marker(take.marker_name(m)));
    const Eigen::Matrix3Xd tm = template_means[k](Eigen::all, trunk_columns);
    const double turn = detail::vertical_turn(trunk_means, tm, vertical).angle;
    // The sign's rows and the `half` either side its velocity differences read, no more.
    const index_type from = std::max<index_type>(0, ex.begin - half), to = std::min(ex.take.frames(), ex.end + half);
    prepared p{detail::with_velocity(detail::hands_on_trunk(ex.take.sub_clip(from, to), th, tt, tm, turn, vertical), take.rate(),
                                     o.velocity_s, half)
                   .middleCols(ex.begin - from, ex.end - ex.begin),
               {}, {}, states};
    const Eigen::Index rows = p.g.cols();
    for (index_type h = 0; h < hands; ++h) {
      const auto& hand = out.hands[std::size_t(h)];
      Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
      int valid = 0;
      for (Eigen::Index r = 0; r < rows; ++r)
        if (p.g.template block<6, 1>(6 * h, r).allFinite()) mean += p.g.template block<6, 1>(6 * h, r), ++valid;
      expects(valid > 0, [&] { return "match_signs: " + label(k) + " has no valid row of " + hand + " in its sign"; });
      mean /= valid;
      double sum = 0;
      for (Eigen::Index r = 0; r < rows; ++r)
        if (p.g.template block<6, 1>(6 * h, r).allFinite()) sum += (p.g.template block<6, 1>(6 * h, r) - mean).squaredNorm();
      p.spread2.push_back(sum / valid);
    }
    const double largest = *std::max_element(p.spread2.begin(), p.spread2.end());
    for (double v : p.spread2) p.weight.push_back(largest > 0 && std::sqrt(v / largest) < o.still_hand ? 0.0 : 1.0);
    states += rows;
    ts.push_back(std::move(p));
  }
  expects(n >= index_type(ts.size()), [&] {
    return "match_signs: the sentence has " + std::to_string(n) + " frames, fewer than its " + std::to_string(ts.size()) + " signs";
  });

  // 2. The dynamic programme, sentence row by row. at(r, state): the least cost of a path
  // with that template row at sentence row r (a ring of the last `max_stretch` + 1 rows).
  // code[r][state] says how the path came there: 0, a template's first row (the previous
  // template ended at start_after[r][k]); b in 1 … max_stretch, the template's previous row is
  // at row r − b; 16 + c, c in 2 … max_squeeze, this row and the c − 1 before it are all at r
  // and the row before them at r − 1 (or none: the template begins at r).
  const double inf = std::numeric_limits<double>::infinity();
  const index_type stretch = o.max_stretch, squeeze = o.max_squeeze, keep = stretch + 1;
  std::vector<double> cost(std::size_t(keep * states), inf), here(std::size_t(states), inf);
  std::vector<std::uint8_t> code(std::size_t(n * states), 0);
  std::vector<double> best_end(ts.size(), inf); // template k's least end cost over the rows before r
  std::vector<index_type> best_row(ts.size(), -1);
  std::vector<index_type> start_after(std::size_t(n) * ts.size(), -1);
  auto at = [&](index_type r, index_type state) -> double& { return cost[std::size_t((r % keep) * states + state)]; };
  auto distance = [&](index_type r, const prepared& p, index_type j) {
    double d = 0;
    for (index_type h = 0; h < hands; ++h) {
      const auto a = f.block<6, 1>(6 * h, r);
      const auto b = p.g.template block<6, 1>(6 * h, j);
      const auto i = std::size_t(h);
      d += p.weight[i] * (a.allFinite() && b.allFinite() ? (a - b).squaredNorm() : p.spread2[i]);
    }
    return d;
  };
  for (index_type r = 0; r < n; ++r) {
    for (std::size_t k = 0; k < ts.size(); ++k) {
      const prepared& p = ts[k];
      const index_type rows = p.g.cols();
      const double start = k == 0 ? 0.0 : best_end[k - 1];
      start_after[std::size_t(r) * ts.size() + k] = k == 0 ? -1 : best_row[k - 1];
      double squeezed = 0; // the distances of the rows j − c + 1 … j − 1 at r
      for (index_type j = 0; j < rows; ++j) {
        const index_type state = p.first + j;
        here[std::size_t(state)] = distance(r, p, j);
        double before = j == 0 ? start : inf;
        std::uint8_t how = 0;
        for (index_type b = 1; j > 0 && b <= stretch && b <= r; ++b)
          if (const double c = at(r - b, state - 1); c < before) before = c, how = std::uint8_t(b);
        squeezed = 0;
        for (index_type c = 2; c <= squeeze && j - c >= -1; ++c) {
          squeezed += here[std::size_t(state - c + 1)];
          const double from = j - c == -1 ? start : r > 0 ? at(r - 1, state - c) : inf;
          if (from + squeezed < before) before = from + squeezed, how = std::uint8_t(16 + c);
        }
        code[std::size_t(r * states + state)] = how;
        at(r, state) = before + here[std::size_t(state)];
      }
    }
    // Ends at r become available to the next template's start at r + 1 and later. (Every
    // state of row r was written above, so the ring's slot of row r − keep is reused.)
    for (std::size_t k = 0; k < ts.size(); ++k)
      if (const double c = at(r, ts[k].first + ts[k].g.cols() - 1); c < best_end[k]) best_end[k] = c, best_row[k] = r;
  }
  const std::size_t last = ts.size() - 1;
  expects(best_row[last] >= 0 && std::isfinite(best_end[last]), [&] {
    return "match_signs: the sentence's " + std::to_string(n) + " frames are too few for its " + std::to_string(ts.size()) +
           " signs one after another";
  });

  // Back along the path: each template's first and last sentence row and its cost.
  struct span_found {
    index_type begin = 0, end = 0;
    double cost = 0;
  };
  std::vector<span_found> found(ts.size());
  index_type r = best_row[last];
  for (std::size_t k = ts.size(); k-- > 0;) {
    const prepared& p = ts[k];
    found[k].end = r + 1;
    double sum = 0;
    for (index_type j = p.g.cols() - 1; j >= 0;) {
      const std::uint8_t how = code[std::size_t(r * states + p.first + j)];
      if (how >= 16) {
        for (index_type q = 0; q < how - 16; ++q) sum += distance(r, p, j - q);
        j -= how - 16;
        if (j >= 0) --r;
      } else {
        sum += distance(r, p, j);
        if (how == 0) break;
        r -= how, --j;
      }
    }
    found[k].begin = r;
    found[k].cost = sum;
    if (k > 0) r = start_after[std::size_t(r) * ts.size() + k];
  }

  out.notes.push_back("matched " + std::to_string(ts.size()) + (ts.size() == 1 ? " template" : " templates") +
                      " in order along the sentence, the hands relative to the trunk (" + [&] {
                        std::string list;
                        for (index_type m : trunk) list += (list.empty() ? "" : ", ") + take.marker_name(m);
                        return list;
                      }() + ")");
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const auto& name = glosses[k].name;
    const prepared& p = ts[k];
    const index_type rows = p.g.cols();
    double spread2 = 0;
    std::string moving, still;
    for (std::size_t h = 0; h < p.spread2.size(); ++h) {
      spread2 += p.weight[h] * p.spread2[h];
      (p.weight[h] > 0 ? moving : still) += (p.weight[h] > 0 ? moving : still).empty() ? out.hands[h] : ", " + out.hands[h];
    }
    const double rms = std::sqrt(found[k].cost / double(rows)), spread = std::sqrt(spread2);
    found_sign one;
    one.name = name;
    one.begin = found[k].begin;
    one.end = found[k].end;
    one.confidence = spread > 0 ? std::max(0.0, 1 - rms / spread) : 0.0;
    one.notes.push_back("begins at " + detail::frame_text(take.frame_number(one.begin)) + " and ends at " +
                        detail::frame_text(take.frame_number(one.end - 1)) + ": where the template of " + name + " (" +
                        std::to_string(rows) + " frames) matches, RMS distance " + detail::fixed(rms) +
                        " mm against the template's spread of " + detail::fixed(spread) + " mm (" + moving + " compared" +
                        (still.empty() ? std::string() : "; " + still + " still in the template, left out") + ")");
    out.signs.push_back(std::move(one));
  }
  return out;
}

} // namespace gapless::splice
