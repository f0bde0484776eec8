// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Rigid-body fill: a missing marker moves with three or more donor markers as one rigid
/// body; the pose of the donors is fitted per frame by least squares (Kabsch).
///
/// Sources: Vicon Nexus's Rigid Body fill (Vicon FAQ "What Gap Filling Algorithms are used
/// Nexus 2?": the selected trajectories are assumed to move as a rigid body and the gap is
/// filled as if the marker were part of it; the pipeline operation uses as many donors as it
/// can, the manual one three). The pose is the least-squares rotation of W. Kabsch, "A solution
/// for the best rotation to relate two sets of vectors", Acta Cryst. A32 (1976) 922–923, in
/// the SVD form I. Söderkvist & P.-Å. Wedin, "Determining the movements of the skeleton using
/// well-configured markers", J. Biomech. 26(12) (1993) 1473–1477, gave for marker clusters
/// (geometry/rigid.hpp; Horn 1987 for the centroid form). The thesis filled knuckle markers
/// this way (§3.2.4.2). The automatic donor choice is gapless's own.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/fill/detail/across_markers.hpp"
#include "gapless/fill/predicted.hpp"
#include "gapless/fill/report.hpp"
#include "gapless/geometry/rigid.hpp"

namespace gapless::fill {

/// Rigid-body fill from the named `donors` (three or more markers of one segment), or, when
/// `donors` is empty, from up to `max_donors` donors chosen for every gap: the markers valid
/// over the gap and its boundary rows whose distance to the missing marker varies least
/// around the gap (standard deviation over up to `detail::context_rows(gap)` rows per side),
/// skipping a candidate that would leave the first three nearly collinear; a fourth or later
/// donor only when its variation is at most 2 × the third's + 0.5 mm.
///
/// `fill_gaps(raw, rigid_body{})` (predicted.hpp): the filled positions meet the valid samples
/// at both ends of an interior gap exactly: the marker's place in the donors' frame is
/// interpolated between the two ends rather than frozen at one. Gaps where
/// fewer than three donors are valid over the gap and its boundary rows are declined (NaN,
/// `method_declined`); edge gaps (under `hold` or `extrapolate`) keep the place the marker
/// has in the donors' frame at their one boundary.
///
/// Throws `gapless::invalid_argument` for an explicit donor list of fewer than three markers,
/// with an unknown name, or naming a marker twice.
struct rigid_body {
  std::vector<std::string> donors = {};
  index_type max_donors = 4;
  static constexpr const char* name = "rigid body";
};

namespace detail {

/// Standard deviation (mm) of the distance between markers f and d near gap g, or +inf when
/// they share fewer than 3 rows there.
template <class Real>
double distance_variation(const clip<Real>& c, index_type f, index_type d, const gap& g) {
  const auto sides = shared_context(c, f, d, g);
  std::vector<index_type> rows = sides.before;
  rows.insert(rows.end(), sides.after.begin(), sides.after.end());
  if (rows.size() < 3) return std::numeric_limits<double>::infinity();
  double sum = 0, sum2 = 0;
  for (const index_type r : rows) {
    const double v = double((c.position(r, f) - c.position(r, d)).norm());
    sum += v;
    sum2 += v * v;
  }
  const double n = double(rows.size()), mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

/// Distance of p from the line through a and b.
template <class Point>
double distance_to_line(const Point& p, const Point& a, const Point& b) {
  const Point ab = b - a;
  const double len = double(ab.norm());
  if (len == 0) return double((p - a).norm());
  return double(ab.cross(p - a).norm()) / len;
}

/// The rigid-body rebuild of marker m over `rows` from `donors` (all valid over rows): the
/// marker's coordinates in the donors' frame are taken at each boundary row it has and
/// interpolated linearly across the gap, then carried by the donors' pose at every row.
template <class Real>
std::vector<typename clip<Real>::point> rigid_prediction(const clip<Real>& raw, index_type m, const gap& g,
                                                         const gap_rows& rows, const std::vector<index_type>& donors) {
  using point = typename clip<Real>::point;
  using cloud = Eigen::Matrix<Real, 3, Eigen::Dynamic>;
  const auto donors_at = [&](index_type r) {
    cloud c(3, static_cast<index_type>(donors.size()));
    for (std::size_t i = 0; i < donors.size(); ++i) c.col(static_cast<index_type>(i)) = raw.position(r, donors[i]);
    return c;
  };
  const bool before = g.begin > 0, after = g.end < raw.frames();
  const cloud reference = donors_at(before ? g.begin - 1 : g.end);
  // The marker in the reference pose of the donors, seen from each boundary.
  const point local_before = before ? raw.position(g.begin - 1, m) : point::Zero();
  const point local_after =
      after ? point(geometry::fit_rigid<Real>(reference, donors_at(g.end)).inverse()(raw.position(g.end, m))) : point::Zero();
  std::vector<point> out;
  out.reserve(static_cast<std::size_t>(rows.size()));
  const Real span = Real(g.end - (g.begin - 1));
  for (index_type r = rows.lo; r <= rows.hi; ++r) {
    point local = before ? local_before : local_after;
    if (before && after) {
      const Real w = Real(r - (g.begin - 1)) / span;
      local = (Real(1) - w) * local_before + w * local_after;
    }
    out.push_back(geometry::fit_rigid<Real>(reference, donors_at(r))(local));
  }
  return out;
}

} // namespace detail

namespace detail {

/// The rigid-body rebuild of a gap of `raw` (see `rigid_body`), as the callable
/// `(m, gap, rows) → optional<prediction>` of a predictor. Throws `gapless::invalid_argument`
/// for a bad donor list (see `rigid_body`).
template <class Real>
auto rigid_predictor(const clip<Real>& raw, const rigid_body& method) {
  const auto given = marker_indices(raw, method.donors, "rigid-body fill");
  gapless::detail::expects(given.empty() || given.size() >= 3, [&] {
    return "rigid-body fill: " + std::to_string(given.size()) + " donors given; a rigid body needs at least 3";
  });
  expect_distinct(method.donors, "rigid-body fill");
  gapless::detail::expects(given.size() > 0 || method.max_donors >= 3, [&] {
    return "rigid-body fill: max_donors = " + std::to_string(method.max_donors) + "; a rigid body needs at least 3";
  });
  return [&raw, given, max_donors = method.max_donors](index_type m, const gap& g, const gap_rows& rows) -> std::optional<prediction<Real>> {
    std::vector<index_type> donors;
    if (!given.empty()) {
      for (const index_type d : given)
        if (d != m && valid_over(raw, d, rows.lo, rows.hi)) donors.push_back(d);
      if (donors.size() < given.size() - (std::find(given.begin(), given.end(), m) != given.end() ? 1 : 0))
        return std::nullopt; // a given donor is missing: the segment is incomplete
    } else {
      std::vector<std::pair<double, index_type>> ranked;
      for (index_type d = 0; d < raw.markers(); ++d) {
        if (d == m || !valid_over(raw, d, rows.lo, rows.hi)) continue;
        const double score = distance_variation(raw, m, d, g);
        if (std::isfinite(score)) ranked.emplace_back(score, d);
      }
      std::sort(ranked.begin(), ranked.end());
      const index_type at = g.begin > 0 ? g.begin - 1 : g.end;
      double third = 0; // beyond three, a donor must be about as rigid as the third
      for (const auto& [score, d] : ranked) {
        if (static_cast<index_type>(donors.size()) >= max_donors) break;
        if (donors.size() >= 3 && score > 2 * third + 0.5) break;
        const auto p = raw.position(at, d);
        if (donors.size() == 1 && (p - raw.position(at, donors[0])).norm() < Real(1)) continue;
        if (donors.size() == 2) {
          const auto a = raw.position(at, donors[0]), b = raw.position(at, donors[1]);
          if (distance_to_line(p, a, b) < std::max(1.0, 0.1 * double((b - a).norm()))) continue;
        }
        donors.push_back(d);
        if (donors.size() == 3) third = score;
      }
    }
    if (donors.size() < 3) return std::nullopt;
    return prediction<Real>{rigid_prediction(raw, m, g, rows, donors), {}, std::move(donors)};
  };
}

} // namespace detail

/// The rigid-body rebuild of a gap, as a predictor (predicted.hpp).
template <class Real>
auto predictor(const clip<Real>& raw, const rigid_body& method, const fill_options& = {}) {
  return detail::rigid_predictor(raw, method);
}

/// "rigid body (automatic donors)" or "rigid body (given donors)", for the report.
inline std::string method_label(const rigid_body& method) {
  return method.donors.empty() ? "rigid body (automatic donors)" : "rigid body (given donors)";
}

} // namespace gapless::fill
