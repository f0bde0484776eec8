// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// PCA gap filling after Gløersen & Federolf (2016), "Predicting missing marker trajectories
/// in human motion data using marker intercorrelations", PLoS ONE 11(3): e0152616 — their
/// reconstruction strategy R2 (one marker at a time), with distance weights.
///
/// The 2016 method extends P. A. Federolf (2013), "A novel approach to solve the 'missing
/// marker problem' in marker-based motion analysis that exploits the segment coordination
/// patterns in multi-limb motion data", PLoS ONE 8(10): e78689 (principal component analyses
/// relating a marker with gaps to the gap-free markers, its missing coordinates rebuilt through
/// a series of coordinate transformations). The defaults are the 2016 paper's; where this code
/// departs from the authors' MATLAB code (published with the 2016 paper as supporting
/// information), see docs/reference/fill_pca.md.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/fill/detail/across_markers.hpp"
#include "gapless/fill/predicted.hpp"
#include "gapless/fill/report.hpp"

namespace gapless::fill {

/// The PCA method and the paper's parameters (defaults as published).
///
/// `fill_gaps(raw, pca{})` (predicted.hpp): for each marker with gaps, the principal
/// components of the normalised, distance-weighted coordinates over the complete frames, and
/// its missing coordinates rebuilt from the other markers through them. Gaps of markers with
/// too few complete frames, or fewer than two other markers to learn from, are declined
/// (NaN, `method_declined`). With `blend_ends` (the default) the filled trajectory meets the
/// valid samples at both ends of an interior gap; edge gaps keep the offset at their one
/// boundary.
struct pca {
  /// σ of the distance weights exp(−d²/(2σ²)), d the mean distance to the missing marker (mm).
  double weight_scale_mm = 200;
  /// Weight of the missing marker's own coordinates.
  double missing_marker_weight = 0.02;
  /// Other markers with gaps farther than this × the mean distance to the missing marker are
  /// left out (R2's distal threshold).
  double distal_threshold = 0.5;
  /// Principal components kept: the fewest whose singular values sum to this fraction.
  double min_cumulative_sv = 0.99;
  /// Remove the reconstruction's mismatch at both ends of a gap, blended linearly across it,
  /// so that the filled trajectory meets the valid samples (not in the paper, whose fill jumps
  /// at the gap ends by the reconstruction error there).
  bool blend_ends = true;
  /// Complete frames the principal components need at least.
  index_type min_complete_frames = 10;
  /// Only the nearest this many other markers enter the model (0: every marker, as in the
  /// paper). Markers beyond 3σ = 600 mm weigh less than 1.2 % anyway; fewer markers make the
  /// model much cheaper (the automatic fill uses 15).
  index_type neighbours = 0;
  static constexpr const char* name = "pca";
};

namespace detail {

/// Everything R2 needs of a clip: the data less the mean trajectory of the complete markers,
/// in double, and the mean distance between every pair of markers.
struct pca_frame {
  Eigen::MatrixXd centred;   ///< frames × 3M
  Eigen::MatrixXd mean_path; ///< frames × 3 (zero when no marker is complete)
  Eigen::MatrixXd distance;  ///< M × M mean distances from the markers to fill (NaN when never valid together or not asked)
  std::vector<std::vector<unsigned char>> missing; ///< [marker][row], 1 where missing
  std::vector<bool> gapped;                        ///< [marker]: missing anywhere
};

template <class Real>
pca_frame make_pca_frame(const clip<Real>& raw, const std::vector<bool>& to_fill) {
  const index_type n = raw.frames(), markers = raw.markers();
  pca_frame f;
  f.centred = raw.data().template cast<double>();
  f.mean_path = Eigen::MatrixXd::Zero(n, 3);
  f.missing.assign(static_cast<std::size_t>(markers), std::vector<unsigned char>(static_cast<std::size_t>(n), 0));
  f.gapped.assign(static_cast<std::size_t>(markers), false);
  index_type complete = 0;
  for (index_type m = 0; m < markers; ++m) {
    const double *x = f.centred.col(3 * m).data(), *y = f.centred.col(3 * m + 1).data(), *z = f.centred.col(3 * m + 2).data();
    auto& miss = f.missing[static_cast<std::size_t>(m)];
    unsigned char any = 0;
    for (index_type r = 0; r < n; ++r) {
      const unsigned char gap = static_cast<unsigned char>(int(std::isnan(x[r])) | int(std::isnan(y[r])) | int(std::isnan(z[r])));
      miss[static_cast<std::size_t>(r)] = gap;
      any |= gap;
    }
    f.gapped[static_cast<std::size_t>(m)] = any != 0;
    if (!any) {
      f.mean_path += f.centred.middleCols(3 * m, 3);
      ++complete;
    }
  }
  if (complete > 0) f.mean_path /= double(complete);
  for (index_type m = 0; m < markers; ++m) f.centred.middleCols(3 * m, 3) -= f.mean_path;
  // Mean distances over at most ~500 evenly spaced rows (as the authors' code samples them).
  const index_type step = std::max<index_type>(1, n / 500);
  f.distance = Eigen::MatrixXd::Constant(markers, markers, std::nan(""));
  for (index_type a = 0; a < markers; ++a) {
    if (!to_fill[std::size_t(a)]) continue;
    const auto& miss_a = f.missing[std::size_t(a)];
    const double *ax = f.centred.col(3 * a).data(), *ay = f.centred.col(3 * a + 1).data(), *az = f.centred.col(3 * a + 2).data();
    for (index_type b = 0; b < markers; ++b) {
      if (to_fill[std::size_t(b)] && b < a) continue;
      const auto& miss_b = f.missing[std::size_t(b)];
      const double *bx = f.centred.col(3 * b).data(), *by = f.centred.col(3 * b + 1).data(), *bz = f.centred.col(3 * b + 2).data();
      double sum = 0;
      index_type count = 0;
      for (index_type r = 0; r < n; r += step)
        if (!miss_a[std::size_t(r)] && !miss_b[std::size_t(r)]) {
          const double dx = ax[r] - bx[r], dy = ay[r] - by[r], dz = az[r] - bz[r];
          sum += std::sqrt(dx * dx + dy * dy + dz * dz);
          ++count;
        }
      f.distance(a, b) = f.distance(b, a) = count > 0 ? sum / double(count) : std::nan("");
    }
  }
  return f;
}

/// R2 for marker `i`: its positions (mean path added back) at `rows`, or nullopt when the
/// components cannot be formed (fewer than two other markers usable, or too few complete
/// frames). A template (on the matrix type, always Eigen::MatrixXd) only so that it is compiled
/// where a PCA fill is instantiated: as an inline function its eigensolver cost every file
/// including this header 6 s of compiler time (docs/design/build_time.md).
template <class Matrix = Eigen::MatrixXd>
std::optional<Matrix> pca_reconstruct(const pca_frame& f, index_type i, const std::vector<index_type>& rows, const pca& o,
                                      std::string* why = nullptr) {
  using Vector = Eigen::Matrix<typename Matrix::Scalar, Eigen::Dynamic, 1>;
  using RowVector = Eigen::Matrix<typename Matrix::Scalar, 1, Eigen::Dynamic>;
  const index_type n = f.centred.rows(), markers = f.centred.cols() / 3;
  const auto& miss_i = f.missing[std::size_t(i)];
  // The mean distance from i to the others decides which gapped markers are too far.
  double mean_distance = 0;
  index_type known = 0;
  for (index_type j = 0; j < markers; ++j)
    if (std::isfinite(f.distance(i, j))) mean_distance += f.distance(i, j), ++known;
  mean_distance = known > 0 ? mean_distance / double(known) : 0;
  std::vector<index_type> kept; // markers used, i first
  kept.push_back(i);
  for (index_type j = 0; j < markers; ++j) {
    if (j == i || !std::isfinite(f.distance(i, j))) continue;
    const auto& miss_j = f.missing[std::size_t(j)];
    if (f.gapped[std::size_t(j)]) {
      if (f.distance(i, j) > o.distal_threshold * mean_distance) continue;
      bool overlaps = false;
      for (index_type r = 0; r < n && !overlaps; ++r) overlaps = miss_i[std::size_t(r)] && miss_j[std::size_t(r)];
      if (overlaps) continue;
    }
    kept.push_back(j);
  }
  if (o.neighbours > 0 && static_cast<index_type>(kept.size()) > o.neighbours + 1) {
    std::sort(kept.begin() + 1, kept.end(), [&](index_type a, index_type b) { return f.distance(i, a) < f.distance(i, b); });
    kept.resize(static_cast<std::size_t>(o.neighbours + 1));
  }
  if (kept.size() < 3) { // fewer than two other markers to learn from
    if (why)
      *why = "fewer than two other markers are usable (seen with it, and not missing while it is), " +
             std::to_string(kept.size() - 1) + " found";
    return std::nullopt;
  }
  const auto cols = static_cast<index_type>(3 * kept.size());
  std::vector<index_type> complete;
  for (index_type r = 0; r < n; ++r) {
    bool ok = true;
    for (const index_type j : kept) ok = ok && !f.missing[std::size_t(j)][std::size_t(r)];
    if (ok) complete.push_back(r);
  }
  if (static_cast<index_type>(complete.size()) < std::max<index_type>(o.min_complete_frames, 2)) {
    if (why)
      *why = std::to_string(complete.size()) + " frames have it and its " + std::to_string(kept.size() - 1) +
             " nearest markers all seen; " + std::to_string(std::max<index_type>(o.min_complete_frames, 2)) +
             " are needed to learn the components";
    return std::nullopt;
  }

  Vector weight(cols);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const double d = f.distance(i, kept[k]);
    weight.segment(3 * index_type(k), 3).setConstant(k == 0 ? o.missing_marker_weight
                                                             : std::exp(-d * d / (2 * o.weight_scale_mm * o.weight_scale_mm)));
  }
  const auto nc = static_cast<index_type>(complete.size());
  Matrix data(nc, cols);
  for (std::size_t k = 0; k < kept.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      const double* from = f.centred.col(3 * kept[k] + a).data();
      double* to = data.col(3 * index_type(k) + a).data();
      for (index_type r = 0; r < nc; ++r) to[r] = from[complete[std::size_t(r)]];
    }
  const RowVector mean = data.colwise().mean();
  RowVector sd = ((data.rowwise() - mean).colwise().squaredNorm() / double(nc)).cwiseSqrt();
  for (index_type c = 0; c < cols; ++c)
    if (sd[c] == 0) sd[c] = 1;
  const RowVector scale = weight.transpose().cwiseQuotient(sd); // normalised · weighted
  const Matrix normal = (data.rowwise() - mean).array().rowwise() * scale.array();
  // Principal vectors of the complete data, and of the same data with i's columns zeroed (its
  // covariance is the complete one with i's rows and columns zeroed).
  Matrix cov = Matrix::Zero(cols, cols);
  cov.template selfadjointView<Eigen::Lower>().rankUpdate(normal.transpose(), 1.0 / double(std::max<index_type>(nc - 1, 1)));
  cov = cov.template selfadjointView<Eigen::Lower>();
  Matrix cov_zero = cov;
  cov_zero.topRows(3).setZero();
  cov_zero.leftCols(3).setZero();
  const Eigen::SelfAdjointEigenSolver<Matrix> full(cov), zero(cov_zero);
  const auto components = [&](const Vector& eigenvalues) { // ascending → count from the top
    const Vector sv = eigenvalues.cwiseMax(0).cwiseSqrt().reverse();
    const double total = sv.sum();
    double running = 0;
    for (index_type k = 0; k < sv.size(); ++k)
      if ((running += sv[k]) >= o.min_cumulative_sv * total) return k + 1;
    return sv.size();
  };
  const index_type k = std::max(components(full.eigenvalues()), components(zero.eigenvalues()));
  const Matrix vn = full.eigenvectors().rightCols(k), vz = zero.eigenvectors().rightCols(k);

  // The rows to rebuild, with i's columns zeroed (and any other missing value at its mean).
  Matrix query = Matrix::Zero(static_cast<index_type>(rows.size()), cols);
  for (std::size_t q = 0; q < rows.size(); ++q)
    for (std::size_t kk = 1; kk < kept.size(); ++kk) {
      if (f.missing[std::size_t(kept[kk])][std::size_t(rows[q])]) continue;
      for (int a = 0; a < 3; ++a) {
        const index_type c = 3 * index_type(kk) + a;
        query(index_type(q), c) = (f.centred(rows[q], 3 * kept[kk] + a) - mean[c]) * scale[c];
      }
    }
  // Scores in the zeroed basis, carried into the complete basis (x·Vz·Vzᵀ·Vn·Vnᵀ).
  const Matrix rebuilt = query * vz * (vz.transpose() * vn) * vn.transpose();
  Matrix out(static_cast<index_type>(rows.size()), 3);
  for (std::size_t q = 0; q < rows.size(); ++q)
    for (int a = 0; a < 3; ++a)
      out(index_type(q), a) = mean[a] + rebuilt(index_type(q), a) / scale[a] + f.mean_path(rows[q], a);
  return out;
}

} // namespace detail

namespace detail {

/// The PCA rebuild of a gap of `raw` (see `pca`), as the callable `(m, gap, rows) →
/// optional<prediction>` of a predictor. The model of a
/// marker is built at the first call for it, from `raw` as it is then, and rebuilds every gap
/// of that marker; `to_fill` names the markers whose distances are needed. Nothing is
/// computed before the first call.
template <class Real>
auto pca_predictor(const clip<Real>& raw, const pca& method, const std::vector<bool>& to_fill) {
  gapless::detail::expects(method.weight_scale_mm > 0 && method.missing_marker_weight > 0 &&
                               method.min_cumulative_sv > 0 && method.min_cumulative_sv <= 1,
                           [&] {
                             return "pca fill: expected weight_scale_mm > 0, missing_marker_weight > 0 and 0 < "
                                    "min_cumulative_sv <= 1; got " +
                                    std::to_string(method.weight_scale_mm) + ", " +
                                    std::to_string(method.missing_marker_weight) + ", " +
                                    std::to_string(method.min_cumulative_sv);
                           });
  struct state {
    std::optional<pca_frame> frame; // built at the first call: a predictor never asked costs nothing
    std::vector<bool> to_fill;
    index_type marker = -1;
    std::optional<Eigen::MatrixXd> rebuilt;
    std::string why;
    std::map<index_type, index_type> row_of;
  };
  auto cache = std::make_shared<state>();
  cache->to_fill = to_fill;
  return [&raw, method, cache](index_type m, const gap&, const gap_rows& rows) -> std::optional<prediction<Real>> {
    state& st = *cache;
    if (m != st.marker) { // one reconstruction per marker, of all its gap rows and their boundary rows
      st.marker = m;
      st.row_of.clear();
      std::vector<index_type> wanted;
      for (const gap& h : find_gaps(raw, m)) {
        const auto s = prediction_rows(h, raw.frames());
        for (index_type r = s.lo; r <= s.hi; ++r)
          if (st.row_of.emplace(r, static_cast<index_type>(wanted.size())).second) wanted.push_back(r);
      }
      if (!st.frame) st.frame = make_pca_frame(raw, st.to_fill);
      st.rebuilt = pca_reconstruct(*st.frame, m, wanted, method, &st.why);
    }
    if (!st.rebuilt) return prediction<Real>{{}, st.why}; // declined, saying why
    prediction<Real> p;
    for (index_type r = rows.lo; r <= rows.hi; ++r)
      p.positions.push_back(st.rebuilt->row(st.row_of.at(r)).transpose().template cast<Real>());
    if (!method.blend_ends) // keep the paper's values: make the blend a no-op at the ends
      for (index_type r : {rows.lo, rows.hi})
        if (!raw.is_gap(r, m)) p.positions[static_cast<std::size_t>(r - rows.lo)] = raw.position(r, m);
    return p;
  };
}

} // namespace detail

/// The PCA rebuild of a gap, as a predictor (predicted.hpp); the markers `options` selects are
/// the ones whose distances the model needs.
template <class Real>
auto predictor(const clip<Real>& raw, const pca& method, const fill_options& options = {}) {
  return detail::pca_predictor(raw, method, detail::selected_markers(raw, options));
}

} // namespace gapless::fill
