// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Dynamic time warping of two multichannel sequences (Sakoe & Chiba, "Dynamic programming
/// algorithm optimization for spoken word recognition", IEEE Trans. ASSP 26(1):43–49, 1978),
/// with the Euclidean local cost and an optional Sakoe–Chiba band.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"

namespace gapless::metrics {

/// The optimal warping path of `dtw` and its cost.
struct dtw_result {
  std::vector<std::pair<index_type, index_type>> path; ///< (row of a, row of b), from (0, 0) to (n−1, m−1)
  double total_cost = 0;                                ///< Σ of the local costs along the path
  double mean_cost = 0;                                 ///< total_cost / path.size()
};

namespace detail {

/// True when cell (i, j) of an n × m grid lies in the Sakoe–Chiba band of radius `band` around
/// the straight line from (0, 0) to (n−1, m−1), the distance measured along the shorter
/// sequence's axis: |j·(n−1) − i·(m−1)| ≤ band·(max(n, m) − 1), in exact integer arithmetic.
/// For n = m this is |i − j| ≤ band. `band` 0 means no band.
inline bool in_band(index_type i, index_type j, index_type n, index_type m, index_type band) {
  if (band <= 0) return true;
  const long long off = static_cast<long long>(j) * (n - 1) - static_cast<long long>(i) * (m - 1);
  return std::llabs(off) <= static_cast<long long>(band) * (std::max(n, m) - 1);
}

template <class Derived>
Eigen::MatrixXd checked_sequence(const Eigen::MatrixBase<Derived>& s, const char* name) {
  gapless::detail::expects(s.rows() > 0 && s.cols() > 0, [&] {
    return std::string("dtw: sequence ") + name + " is empty (" + std::to_string(s.rows()) + " rows × " +
           std::to_string(s.cols()) + " channels); both need at least one row and one channel";
  });
  Eigen::MatrixXd out = s.template cast<double>();
  for (index_type c = 0; c < out.cols(); ++c)
    for (index_type r = 0; r < out.rows(); ++r)
      gapless::detail::expects(std::isfinite(out(r, c)), [&] {
        return std::string("dtw: sequence ") + name + " has " + std::to_string(out(r, c)) + " at row " +
               std::to_string(r) + ", channel " + std::to_string(c) + "; fill gaps first (every sample must be finite)";
      });
  return out;
}

} // namespace detail

/// Dynamic time warping of `a` (n × d) and `b` (m × d), rows being time (Sakoe & Chiba 1978,
/// symmetric steps without slope weights): with the local cost c(i, j) = ‖a_i − b_j‖ (Euclidean
/// over the d channels), D(i, j) = c(i, j) + min(D(i−1, j−1), D(i−1, j), D(i, j−1)),
/// D(0, 0) = c(0, 0); the path is traced back from (n−1, m−1), preferring the diagonal, then
/// (i−1, j), then (i, j−1) on ties. `band` > 0 restricts the path to the Sakoe–Chiba band
/// `detail::in_band` defines (radius in rows of the shorter sequence, so any band ≥ 1 admits a
/// path for any n, m); 0 means none. Computed in double whatever the scalar. Preconditions: both
/// non-empty with the same number of channels, every sample finite (gaps are not skipped: fill
/// them first), band ≥ 0. O(n·m·d) time, n·m bytes for the path plus O(m) costs.
template <class DerivedA, class DerivedB>
dtw_result dtw(const Eigen::MatrixBase<DerivedA>& a, const Eigen::MatrixBase<DerivedB>& b, index_type band = 0) {
  gapless::detail::expects(band >= 0,
                           [&] { return "dtw: band " + std::to_string(band) + " is negative; 0 means no band"; });
  const Eigen::MatrixXd x = detail::checked_sequence(a, "a");
  const Eigen::MatrixXd yt = detail::checked_sequence(b, "b").transpose(); // d × m: one column per row of b
  gapless::detail::expects(x.cols() == yt.rows(), [&] {
    return "dtw: sequence a has " + std::to_string(x.cols()) + " channels and b has " + std::to_string(yt.rows()) +
           "; they must have the same number";
  });
  const index_type n = x.rows(), m = yt.cols();
  constexpr double infinity = std::numeric_limits<double>::infinity();
  enum step : std::uint8_t { diagonal, from_a, from_b }; // from (i−1, j−1), (i−1, j), (i, j−1)
  std::vector<std::uint8_t> steps(static_cast<std::size_t>(n * m), diagonal);
  std::vector<double> previous(static_cast<std::size_t>(m), infinity), current(static_cast<std::size_t>(m));
  for (index_type i = 0; i < n; ++i) {
    const Eigen::VectorXd xi = x.row(i).transpose();
    for (index_type j = 0; j < m; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (!detail::in_band(i, j, n, m, band)) {
        current[ju] = infinity;
        continue;
      }
      double best = (i == 0 && j == 0) ? 0.0 : infinity;
      std::uint8_t how = diagonal;
      if (i > 0 && j > 0) best = previous[ju - 1];
      if (i > 0 && previous[ju] < best) best = previous[ju], how = from_a;
      if (j > 0 && current[ju - 1] < best) best = current[ju - 1], how = from_b;
      current[ju] = best + (yt.col(j) - xi).norm();
      steps[static_cast<std::size_t>(i * m + j)] = how;
    }
    std::swap(previous, current);
  }
  dtw_result result;
  result.total_cost = previous[static_cast<std::size_t>(m - 1)];
  for (index_type i = n - 1, j = m - 1;;) {
    result.path.emplace_back(i, j);
    if (i == 0 && j == 0) break;
    switch (steps[static_cast<std::size_t>(i * m + j)]) {
    case diagonal: --i, --j; break;
    case from_a: --i; break;
    default: --j; break;
    }
  }
  std::reverse(result.path.begin(), result.path.end());
  result.mean_cost = result.total_cost / double(result.path.size());
  return result;
}

} // namespace gapless::metrics
