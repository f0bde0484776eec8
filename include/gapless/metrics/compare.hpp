// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// How far a spliced sign-language sentence is from the same sentence signed naturally:
/// position errors after linear time normalisation and along a DTW alignment, durations, peak
/// speed and smoothness (SPARC, LDLJ) of chosen markers, and the drift of distances that should
/// stay rigid. DTW alone hides timing errors, so the report gives the time-normalised error and
/// the duration error beside it.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/metrics/dtw.hpp"
#include "gapless/metrics/smoothness.hpp"

namespace gapless::metrics {

/// The length (mm) of a 3-D trajectory `xyz` (frames × 3, any Eigen expression such as
/// `clip.marker(m)`): Σ |p[i+1] − p[i]| over the consecutive rows that are both valid (a step
/// touching a gap is left out, not bridged). 0 for fewer than 2 rows. O(frames).
template <class Derived>
double path_length(const Eigen::MatrixBase<Derived>& xyz) {
  gapless::detail::expects(xyz.cols() == 3, [&] {
    return "path_length: the trajectory has " + std::to_string(xyz.cols()) + " columns; expected 3 (x, y, z)";
  });
  double length = 0;
  for (index_type r = 1; r < xyz.rows(); ++r) {
    const double step = (xyz.row(r) - xyz.row(r - 1)).template cast<double>().norm();
    if (!std::isnan(step)) length += step;
  }
  return length;
}

/// Clip `c` resampled linearly to `frames` frames spanning the same motion: output row k is
/// input row x = k·(n−1)/(frames−1) interpolated between rows ⌊x⌋ and ⌊x⌋+1 (row x itself when
/// x is whole, so `frames == n` copies exactly). An interpolated sample next to a gap is a gap.
/// The time base (rate, first frame) is kept: the result is the same motion replayed faster or
/// slower, ready to lay over a take of `frames` frames. Preconditions: `c` and `frames` have at
/// least 2 frames. O(frames × markers).
template <std::floating_point Real>
clip<Real> time_normalised(const clip<Real>& c, index_type frames) {
  gapless::detail::expects(c.frames() >= 2, [&] {
    return "time_normalised: the clip has " + std::to_string(c.frames()) + " frames; at least 2 are needed";
  });
  gapless::detail::expects(frames >= 2, [&] {
    return "time_normalised: " + std::to_string(frames) + " frames requested; at least 2 are needed";
  });
  const index_type n = c.frames();
  typename clip<Real>::matrix out(frames, c.data().cols());
  for (index_type k = 0; k < frames; ++k) {
    const double x = double(k) * double(n - 1) / double(frames - 1);
    const auto below = std::min(static_cast<index_type>(x), n - 1);
    const double w = x - double(below);
    if (w == 0)
      out.row(k) = c.data().row(below);
    else
      out.row(k) = ((1 - w) * c.data().row(below).template cast<double>() +
                    w * c.data().row(below + 1).template cast<double>()).template cast<Real>();
  }
  clip<Real> normalised(c.marker_names(), std::move(out), c.time());
  normalised.set_roles(c.roles());
  return normalised;
}

/// The errors of one marker (matched by name) between a spliced and a natural take.
struct marker_error {
  std::string marker;
  double mean_mm = 0;     ///< mean 3-D distance after time normalisation (spliced resampled to the natural frame count)
  double max_mm = 0;      ///< largest such distance
  double dtw_mean_mm = 0; ///< mean 3-D distance over the pairs of the DTW path (all markers aligned together)
  double path_length_spliced_mm = 0, path_length_natural_mm = 0;
  index_type frames_compared = 0;     ///< time-normalised frames where the marker is valid in both
  index_type path_pairs_compared = 0; ///< DTW path pairs where the marker is valid in both
};

/// What `compare` looks at.
struct compare_options {
  /// Markers whose speed gives the peak speed, SPARC and LDLJ (e.g. the hands); empty: the
  /// marker with the longest path in the natural take.
  std::vector<std::string> speed_markers{};
  /// Marker pairs whose distance should stay constant; empty: every pair within
  /// `rigid_max_distance_mm` (mean, natural take) whose distance varies by less than
  /// `rigid_max_variation` (std/mean, natural take), at most `rigid_max_pairs`, the least
  /// varying first.
  std::vector<std::pair<std::string, std::string>> rigid_pairs{};
  index_type dtw_band = 0; ///< Sakoe–Chiba band of the alignment (`dtw`), 0 = none
  double rigid_max_distance_mm = 300;
  double rigid_max_variation = 0.02;
  std::size_t rigid_max_pairs = 200;
};

namespace detail {

inline constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

/// Sum, maximum and count of the non-NaN values added.
struct running_error {
  double sum = 0, max = 0;
  index_type count = 0;
  void add(double d) {
    if (std::isnan(d)) return;
    sum += d;
    max = std::max(max, d);
    ++count;
  }
  double mean() const { return count ? sum / double(count) : not_a_number; }
};

/// The markers of both clips, by name: common ones in the natural take's order with their
/// indices in each, and those only one clip has.
struct marker_match {
  std::vector<std::string> common, only_in_spliced, only_in_natural;
  std::vector<index_type> in_spliced, in_natural;
};

template <std::floating_point Real>
marker_match match_markers(const clip<Real>& spliced, const clip<Real>& natural) {
  marker_match match;
  // Positions only: model outputs (angles, forces, ...) have no error in mm.
  for (index_type n = 0; n < natural.markers(); ++n) {
    if (!natural.is_position(n)) continue;
    const auto& name = natural.marker_name(n);
    if (const auto m = spliced.find_marker(name); m && spliced.is_position(*m)) {
      match.common.push_back(name);
      match.in_spliced.push_back(*m);
      match.in_natural.push_back(*natural.find_marker(name));
    } else {
      match.only_in_natural.push_back(name);
    }
  }
  for (index_type m = 0; m < spliced.markers(); ++m)
    if (spliced.is_position(m) && !natural.find_marker(spliced.marker_name(m)))
      match.only_in_spliced.push_back(spliced.marker_name(m));
  return match;
}

/// The preconditions of every comparison: two clips of ≥ 2 frames at one rate, with at least
/// one marker name in common.
template <std::floating_point Real>
marker_match comparable_markers(const clip<Real>& spliced, const clip<Real>& natural) {
  for (const auto* c : {&spliced, &natural})
    gapless::detail::expects(c->frames() >= 2 && c->markers() >= 1, [&] {
      return std::string("compare: the ") + (c == &spliced ? "spliced" : "natural") + " clip has " +
             std::to_string(c->frames()) + " frames and " + std::to_string(c->markers()) +
             " markers; at least 2 frames and 1 marker are needed";
    });
  gapless::detail::expects(spliced.rate() == natural.rate(), [&] {
    return "compare: the spliced clip is at " + std::to_string(spliced.rate()) +
           " Hz and the natural one at " + std::to_string(natural.rate()) + " Hz; resample one to the other's rate";
  });
  auto match = match_markers(spliced, natural);
  gapless::detail::expects(!match.common.empty(), [&] {
    return "compare: no marker name is in both clips (the spliced clip's first is \"" + spliced.marker_names().front() +
           "\", the natural's \"" + natural.marker_names().front() + "\")";
  });
  return match;
}

/// The indices in (spliced, natural) of marker `name`, which both must have.
template <std::floating_point Real>
std::pair<index_type, index_type> marker_in_both(std::string_view role, const std::string& name,
                                                 const clip<Real>& spliced, const clip<Real>& natural) {
  const auto s = spliced.find_marker(name), n = natural.find_marker(name);
  gapless::detail::expects(s && n, [&] {
    return "compare: " + std::string(role) + " \"" + name + "\" is not a marker of the " +
           (!s && !n ? "spliced or the natural" : !s ? "spliced" : "natural") + " clip";
  });
  return {*s, *n};
}

template <std::floating_point Real>
double distance(const clip<Real>& a, index_type row_a, index_type marker_a, const clip<Real>& b, index_type row_b,
                index_type marker_b) {
  return (a.position(row_a, marker_a).template cast<double>() - b.position(row_b, marker_b).template cast<double>()).norm();
}

/// Bridges the interior NaN runs of `v` linearly and returns [first, last + 1) of its valid
/// samples (first == last when there is none).
inline std::pair<std::size_t, std::size_t> bridge_interior_gaps(std::vector<double>& v) {
  std::size_t first = 0;
  while (first < v.size() && std::isnan(v[first])) ++first;
  std::size_t end = v.size();
  while (end > first && std::isnan(v[end - 1])) --end;
  for (std::size_t k = first; k < end; ++k) {
    if (!std::isnan(v[k])) continue;
    std::size_t next = k;
    while (std::isnan(v[next])) ++next;
    const double a = v[k - 1], b = v[next], span = double(next - (k - 1));
    for (std::size_t r = k; r < next; ++r) v[r] = a + (b - a) * double(r - (k - 1)) / span;
    k = next;
  }
  return {first, end};
}

/// The DTW features of `c`: the channels of `markers` side by side, interior gaps bridged
/// linearly and leading or trailing gaps holding the nearest valid sample.
template <std::floating_point Real>
Eigen::MatrixXd dtw_features(const clip<Real>& c, const std::vector<index_type>& markers) {
  Eigen::MatrixXd out(c.frames(), 3 * static_cast<index_type>(markers.size()));
  for (std::size_t k = 0; k < markers.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      const auto channel = c.channel_span(markers[k], static_cast<axis>(a));
      std::vector<double> v(channel.begin(), channel.end());
      const auto [first, end] = bridge_interior_gaps(v);
      std::fill(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(first), v[first]);
      std::fill(v.begin() + static_cast<std::ptrdiff_t>(end), v.end(), v[end - 1]);
      out.col(3 * static_cast<index_type>(k) + a) = Eigen::Map<const Eigen::VectorXd>(v.data(), c.frames());
    }
  return out;
}

template <std::floating_point Real>
bool has_valid_sample(const clip<Real>& c, index_type m) {
  for (index_type r = 0; r < c.frames(); ++r)
    if (!c.is_gap(r, m)) return true;
  return false;
}

/// Distances (mm) between markers a and b of `c`, frame by frame, NaN where either is missing.
template <std::floating_point Real>
std::vector<double> pair_distances(const clip<Real>& c, index_type a, index_type b) {
  std::vector<double> d(static_cast<std::size_t>(c.frames()));
  for (index_type r = 0; r < c.frames(); ++r) d[static_cast<std::size_t>(r)] = distance(c, r, a, c, r, b);
  return d;
}

/// Mean and coefficient of variation (population standard deviation / mean) of the non-NaN
/// values; count 0 when there is none.
struct spread {
  double mean = 0, variation = 0;
  index_type count = 0;
};

inline spread spread_of(const std::vector<double>& values) {
  spread s;
  double sum = 0, sum_squares = 0;
  for (const double v : values)
    if (!std::isnan(v)) sum += v, ++s.count;
  if (s.count == 0) return s;
  s.mean = sum / double(s.count);
  for (const double v : values)
    if (!std::isnan(v)) sum_squares += (v - s.mean) * (v - s.mean);
  s.variation = std::sqrt(sum_squares / double(s.count)) / s.mean;
  return s;
}

/// Peak speed, SPARC and LDLJ of marker `m` of `c`: the speed profile with leading and trailing
/// gaps trimmed and interior gaps bridged linearly.
struct speed_summary {
  double peak_speed = 0, sparc = 0, ldlj = 0;
};

template <std::floating_point Real>
speed_summary smoothness_of(const clip<Real>& c, index_type m, const char* which) {
  std::vector<double> speed = speed_profile(c.marker(m), c.rate());
  const auto [first, end] = bridge_interior_gaps(speed);
  const std::span<const double> valid(speed.data() + first, end - first);
  gapless::detail::expects(valid.size() >= 3, [&] {
    return "compare: speed marker \"" + c.marker_name(m) + "\" has " + std::to_string(valid.size()) +
           " valid speed samples in the " + which + " clip; at least 3 are needed";
  });
  speed_summary s;
  for (const double v : valid) s.peak_speed = std::max(s.peak_speed, v);
  gapless::detail::expects(s.peak_speed > 0, [&] {
    return "compare: speed marker \"" + c.marker_name(m) + "\" does not move in the " + which +
           " clip; smoothness needs movement";
  });
  s.sparc = sparc(valid, c.rate());
  s.ldlj = ldlj(valid, c.rate());
  return s;
}

/// A pair of markers whose distance should stay constant: their indices in the spliced clip
/// and their mean distance in the natural take.
struct rigid_pair {
  index_type spliced_a = 0, spliced_b = 0;
  double natural_mean = 0;
  std::pair<std::string, std::string> names;
};

/// The pairs the caller named; each marker must be in both clips and the two seen together in
/// the natural take.
template <std::floating_point Real>
std::vector<rigid_pair> named_rigid_pairs(const clip<Real>& spliced, const clip<Real>& natural,
                                          const std::vector<std::pair<std::string, std::string>>& named) {
  std::vector<rigid_pair> pairs;
  for (const auto& names : named) {
    const auto pair_name = [&] { return "rigid pair (\"" + names.first + "\", \"" + names.second + "\")"; };
    const auto [sa, na] = marker_in_both("rigid-pair marker", names.first, spliced, natural);
    const auto [sb, nb] = marker_in_both("rigid-pair marker", names.second, spliced, natural);
    gapless::detail::expects(sa != sb, [&] { return "compare: " + pair_name() + " joins a marker to itself"; });
    const auto in_natural = spread_of(pair_distances(natural, na, nb));
    gapless::detail::expects(in_natural.count > 0, [&] {
      return "compare: the markers of " + pair_name() + " are never valid together in the natural clip";
    });
    pairs.push_back({sa, sb, in_natural.mean, names});
  }
  return pairs;
}

/// Every pair of common markers at most `rigid_max_distance_mm` apart (mean) whose distance
/// varies by less than `rigid_max_variation` (std/mean) in the natural take, the least varying
/// `rigid_max_pairs`. O(markers² × frames).
template <std::floating_point Real>
std::vector<rigid_pair> rigid_pairs_of_natural(const clip<Real>& natural, const marker_match& match,
                                               const compare_options& options) {
  std::vector<std::pair<double, rigid_pair>> candidates; // (variation, pair)
  for (std::size_t p = 0; p < match.common.size(); ++p)
    for (std::size_t q = p + 1; q < match.common.size(); ++q) {
      const auto s = spread_of(pair_distances(natural, match.in_natural[p], match.in_natural[q]));
      if (s.count < 2 || s.mean <= 0 || s.mean > options.rigid_max_distance_mm || s.variation >= options.rigid_max_variation)
        continue;
      candidates.push_back({s.variation, {match.in_spliced[p], match.in_spliced[q], s.mean, {match.common[p], match.common[q]}}});
    }
  std::stable_sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<rigid_pair> pairs;
  for (std::size_t k = 0; k < std::min(candidates.size(), options.rigid_max_pairs); ++k)
    pairs.push_back(candidates[k].second);
  return pairs;
}

} // namespace detail

/// The per-marker errors of `spliced` against `natural`, for the markers both have (matched by
/// name, in the natural take's order):
/// - `mean_mm`, `max_mm`: 3-D distance between `time_normalised(spliced, natural.frames())` and
///   `natural`, frame by frame;
/// - `dtw_mean_mm`: 3-D distance between spliced row i and natural row j over the pairs (i, j)
///   of one DTW alignment (`dtw` with `dtw_band`) of all the markers stacked as the feature
///   vector (3 channels per marker valid somewhere in both clips; for the alignment only, gaps
///   are bridged linearly inside and held at the ends);
/// - both path lengths (`path_length`).
/// Gaps are skipped: only samples valid in both count (`frames_compared`, `path_pairs_compared`);
/// a marker never valid in both has NaN errors. Preconditions: both clips have ≥ 2 frames and
/// one rate, and share a marker name. O(n·m·markers) for the alignment.
template <std::floating_point Real>
std::vector<marker_error> marker_errors(const clip<Real>& spliced, const clip<Real>& natural, index_type dtw_band = 0) {
  const auto match = detail::comparable_markers(spliced, natural);
  std::vector<index_type> aligned_spliced, aligned_natural;
  for (std::size_t k = 0; k < match.common.size(); ++k)
    if (detail::has_valid_sample(spliced, match.in_spliced[k]) && detail::has_valid_sample(natural, match.in_natural[k])) {
      aligned_spliced.push_back(match.in_spliced[k]);
      aligned_natural.push_back(match.in_natural[k]);
    }
  gapless::detail::expects(!aligned_spliced.empty(), [&] {
    return "compare: no marker has a valid sample in both clips (" + std::to_string(match.common.size()) +
           " markers in common)";
  });
  const auto warp =
      dtw(detail::dtw_features(spliced, aligned_spliced), detail::dtw_features(natural, aligned_natural), dtw_band);
  const auto normalised = time_normalised(spliced, natural.frames());
  std::vector<marker_error> errors;
  for (std::size_t k = 0; k < match.common.size(); ++k) {
    const index_type s = match.in_spliced[k], n = match.in_natural[k];
    detail::running_error direct, along;
    for (index_type r = 0; r < natural.frames(); ++r) direct.add(detail::distance(normalised, r, s, natural, r, n));
    for (const auto& [i, j] : warp.path) along.add(detail::distance(spliced, i, s, natural, j, n));
    errors.push_back({match.common[k], direct.mean(), direct.count ? direct.max : detail::not_a_number, along.mean(),
                      path_length(spliced.marker(s)), path_length(natural.marker(n)), direct.count, along.count});
  }
  return errors;
}

/// The comparison of a spliced take with a natural one (`compare`).
struct compare_report {
  std::vector<marker_error> markers; ///< per marker both clips have (`marker_errors`)
  double mean_mm = 0, max_mm = 0;    ///< over all markers and frames after time normalisation
  double dtw_mean_mm = 0;            ///< over all markers and pairs of the DTW path
  double duration_spliced_s = 0, duration_natural_s = 0; ///< frames / rate
  double duration_error_s = 0;                           ///< spliced − natural
  double peak_speed_spliced = 0, peak_speed_natural = 0; ///< mm/s, the highest over the speed markers
  double peak_speed_ratio = 0;                           ///< spliced / natural
  double sparc_spliced = 0, sparc_natural = 0, ldlj_spliced = 0, ldlj_natural = 0; ///< means over speed markers
  /// Mean over rigid pairs and spliced frames of |d_spliced(t) − mean d_natural|; 0 without pairs.
  double rigidity_drift_mm = 0;
  std::vector<std::string> only_in_spliced, only_in_natural, speed_markers_used;
  std::vector<std::pair<std::string, std::string>> rigid_pairs_used;
};

/// Compares `spliced` with `natural`, the same sentence signed naturally. Markers are matched
/// by name; those only one clip has are listed, not compared. The report pools `marker_errors`
/// over markers (every valid sample counts once); gives durations (frames / rate); peak speed
/// (`speed_profile`) and mean SPARC and LDLJ (Balasubramanian et al. 2015, `sparc`, `ldlj`) of
/// the speed markers in each clip at its own timing (speed profiles trimmed of leading and
/// trailing gaps, interior gaps bridged linearly); and the rigidity drift of the rigid pairs
/// (frames where both markers are valid). DTW alone hides timing errors (a slowed take aligns
/// perfectly), which is why the time-normalised error and the duration error stand beside it.
/// Preconditions: both clips have ≥ 2 frames, one rate and a marker name in common; named speed
/// markers and rigid pairs exist in both, a named pair joins two markers seen together in the
/// natural take. Errors name the marker or value. O(n·m·markers + markers²·frames).
template <std::floating_point Real>
compare_report compare(const clip<Real>& spliced, const clip<Real>& natural, const compare_options& options = {}) {
  compare_report report;
  report.markers = marker_errors(spliced, natural, options.dtw_band);
  const auto match = detail::match_markers(spliced, natural);
  report.only_in_spliced = match.only_in_spliced;
  report.only_in_natural = match.only_in_natural;

  double direct_sum = 0, along_sum = 0;
  index_type direct_count = 0, along_count = 0;
  for (const auto& e : report.markers) {
    if (e.frames_compared > 0) {
      direct_sum += e.mean_mm * double(e.frames_compared);
      report.max_mm = std::max(report.max_mm, e.max_mm);
    }
    if (e.path_pairs_compared > 0) along_sum += e.dtw_mean_mm * double(e.path_pairs_compared);
    direct_count += e.frames_compared;
    along_count += e.path_pairs_compared;
  }
  report.mean_mm = direct_count ? direct_sum / double(direct_count) : detail::not_a_number;
  report.dtw_mean_mm = along_count ? along_sum / double(along_count) : detail::not_a_number;

  report.duration_spliced_s = double(spliced.frames()) / spliced.rate();
  report.duration_natural_s = double(natural.frames()) / natural.rate();
  report.duration_error_s = report.duration_spliced_s - report.duration_natural_s;

  report.speed_markers_used = options.speed_markers;
  if (report.speed_markers_used.empty()) {
    const auto longest = std::max_element(report.markers.begin(), report.markers.end(), [](const auto& a, const auto& b) {
      return a.path_length_natural_mm < b.path_length_natural_mm;
    });
    report.speed_markers_used.push_back(longest->marker);
  }
  const double share = 1.0 / double(report.speed_markers_used.size());
  for (const auto& name : report.speed_markers_used) {
    const auto [s, n] = detail::marker_in_both("speed marker", name, spliced, natural);
    const auto in_spliced = detail::smoothness_of(spliced, s, "spliced");
    const auto in_natural = detail::smoothness_of(natural, n, "natural");
    report.peak_speed_spliced = std::max(report.peak_speed_spliced, in_spliced.peak_speed);
    report.peak_speed_natural = std::max(report.peak_speed_natural, in_natural.peak_speed);
    report.sparc_spliced += share * in_spliced.sparc;
    report.sparc_natural += share * in_natural.sparc;
    report.ldlj_spliced += share * in_spliced.ldlj;
    report.ldlj_natural += share * in_natural.ldlj;
  }
  report.peak_speed_ratio = report.peak_speed_spliced / report.peak_speed_natural;

  const auto pairs = options.rigid_pairs.empty() ? detail::rigid_pairs_of_natural(natural, match, options)
                                                 : detail::named_rigid_pairs(spliced, natural, options.rigid_pairs);
  detail::running_error drift;
  for (const auto& pair : pairs) {
    report.rigid_pairs_used.push_back(pair.names);
    for (const double d : detail::pair_distances(spliced, pair.spliced_a, pair.spliced_b))
      drift.add(std::abs(d - pair.natural_mean));
  }
  report.rigidity_drift_mm = drift.count ? drift.mean() : 0.0;
  return report;
}

} // namespace gapless::metrics
