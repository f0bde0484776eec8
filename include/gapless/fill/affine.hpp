// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Affine-combination fill: the missing marker as a fixed affine combination of nearby
/// markers (weights summing to one), learned by least squares on the rows around the gap.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/distance.hpp"
#include "gapless/fill/detail/across_markers.hpp"
#include "gapless/fill/predicted.hpp"
#include "gapless/fill/report.hpp"

namespace gapless::fill {

/// The affine-combination method. A point that moves rigidly with four or more non-coplanar
/// markers is, at every frame, the same affine combination Σ wᵢ·dᵢ (Σ wᵢ = 1) of them, whatever
/// the body's pose; with skin sliding and joints bending it is nearly so. The weights are the
/// least-squares fit over the rows around the gap where the marker and its donors are all
/// valid, with a ridge term for nearly coplanar donors.
///
/// `fill_gaps(raw, affine{})` (predicted.hpp): interior gaps meet the valid samples at both
/// ends (the mismatch is blended out linearly); edge gaps keep their one boundary's offset.
/// Gaps with fewer than two donors valid over the gap and its boundary rows (or a given donor
/// missing there), or fewer than max(donors, 10) training rows, are declined (NaN,
/// `method_declined`). Throws `gapless::invalid_argument` for an unknown donor name or bad
/// options.
struct affine {
  /// The donors by name; empty: for every gap, the `max_donors` markers nearest to the missing
  /// one (mean distance over the clip) that are valid over the gap and its boundary rows,
  /// passing over any that would cost more than 30 % of the training rows left.
  std::vector<std::string> donors = {};
  index_type max_donors = 15;
  /// Training rows on each side of the gap: clamp(`context_gaps` × the gap's length,
  /// `min_context_rows`, `max_context_rows`).
  index_type context_gaps = 6;
  index_type min_context_rows = 100;
  index_type max_context_rows = 1000;
  /// Ridge regularisation, relative to the mean diagonal of the normal equations.
  double ridge = 1e-4;
  static constexpr const char* name = "affine";
};

namespace detail {

/// The affine rebuild of a gap of `raw` (see `affine`), as the callable
/// `(m, gap, rows) → optional<prediction>` of a predictor. The markers'
/// nearness order is computed at the first call for each marker.
template <class Real>
auto affine_predictor(const clip<Real>& raw, const affine& method) {
  const auto given = marker_indices(raw, method.donors, "affine fill");
  expect_distinct(method.donors, "affine fill");
  gapless::detail::expects(method.max_donors >= 2 && method.ridge >= 0 && method.min_context_rows >= 1 &&
                               method.max_context_rows >= method.min_context_rows,
                           [&] {
                             return "affine fill: max_donors = " + std::to_string(method.max_donors) + ", ridge = " +
                                    std::to_string(method.ridge) + ", context rows " +
                                    std::to_string(method.min_context_rows) + "–" +
                                    std::to_string(method.max_context_rows) +
                                    "; expected max_donors >= 2, ridge >= 0 and 1 <= min_context_rows <= max_context_rows";
                           });
  struct state {
    index_type marker = -1;
    std::vector<index_type> nearest;
  };
  auto cache = std::make_shared<state>();
  return [&raw, method, given, cache](index_type m, const gap& g, const gap_rows& rows) -> std::optional<prediction<Real>> {
    const index_type context =
        std::clamp<index_type>(method.context_gaps * g.size(), method.min_context_rows, method.max_context_rows);
    const index_type lo = std::max<index_type>(0, g.begin - context), hi = std::min<index_type>(raw.frames(), g.end + context);
    std::vector<index_type> train; // rows where the marker and every donor are valid
    for (index_type r = lo; r < hi; ++r)
      if ((r < g.begin || r >= g.end) && !raw.is_gap(r, m)) train.push_back(r);
    const auto keep_valid = [&](index_type d) {
      std::vector<index_type> kept;
      for (const index_type r : train)
        if (!raw.is_gap(r, d)) kept.push_back(r);
      return kept;
    };
    std::vector<index_type> donors;
    if (!given.empty()) {
      for (const index_type d : given)
        if (d != m) {
          if (!valid_over(raw, d, rows.lo, rows.hi)) return std::nullopt; // a given donor is missing too
          donors.push_back(d);
          train = keep_valid(d);
        }
    } else {
      if (cache->marker != m) {
        cache->marker = m;
        cache->nearest = nearest_markers(raw, m, std::max<index_type>(1, raw.frames() / 500));
      }
      // Nearest first; a donor that would cost more than 30 % of the training rows is passed over.
      for (const index_type d : cache->nearest) {
        if (static_cast<index_type>(donors.size()) >= method.max_donors) break;
        if (!valid_over(raw, d, rows.lo, rows.hi)) continue;
        auto kept = keep_valid(d);
        if (10 * kept.size() < 7 * train.size()) continue;
        donors.push_back(d);
        train = std::move(kept);
      }
    }
    if (donors.size() < 2) return std::nullopt;
    const auto k = static_cast<index_type>(donors.size()) - 1;
    const auto n = static_cast<index_type>(train.size());
    if (n < std::max<index_type>(k + 1, 10)) return std::nullopt;
    // Least squares over x, y and z stacked: (F − D₀) ≈ Σᵢ wᵢ·(Dᵢ − D₀).
    Eigen::MatrixXd design(3 * n, k);
    Eigen::VectorXd target(3 * n);
    for (int a = 0; a < 3; ++a) {
      const auto base = raw.channel_span(donors[0], static_cast<axis>(a));
      const auto f = raw.channel_span(m, static_cast<axis>(a));
      for (index_type q = 0; q < n; ++q) target[a * n + q] = double(f[std::size_t(train[std::size_t(q)])] - base[std::size_t(train[std::size_t(q)])]);
      for (index_type i = 0; i < k; ++i) {
        const auto d = raw.channel_span(donors[std::size_t(i + 1)], static_cast<axis>(a));
        double* col = design.col(i).data() + a * n;
        for (index_type q = 0; q < n; ++q) {
          const auto r = std::size_t(train[std::size_t(q)]);
          col[q] = double(d[r] - base[r]);
        }
      }
    }
    Eigen::MatrixXd normal(k, k);
    normal.setZero();
    normal.selfadjointView<Eigen::Lower>().rankUpdate(design.transpose());
    normal = normal.selfadjointView<Eigen::Lower>();
    const Eigen::VectorXd rhs = design.transpose() * target;
    normal.diagonal().array() += method.ridge * normal.diagonal().mean() + 1e-12;
    const Eigen::VectorXd w = normal.ldlt().solve(rhs);
    if (!w.allFinite()) return std::nullopt;
    prediction<Real> p{{}, {}, donors};
    p.positions.reserve(static_cast<std::size_t>(rows.size()));
    for (index_type r = rows.lo; r <= rows.hi; ++r) {
      const auto base = raw.position(r, donors[0]);
      typename clip<Real>::point q = base;
      for (index_type i = 0; i < k; ++i) q += Real(w[i]) * (raw.position(r, donors[std::size_t(i + 1)]) - base);
      p.positions.push_back(q);
    }
    return p;
  };
}

} // namespace detail

/// The affine rebuild of a gap, as a predictor (predicted.hpp).
template <class Real>
auto predictor(const clip<Real>& raw, const affine& method, const fill_options& = {}) {
  return detail::affine_predictor(raw, method);
}

/// "affine (automatic donors)" or "affine (given donors)", for the report.
inline std::string method_label(const affine& method) {
  return method.donors.empty() ? "affine (automatic donors)" : "affine (given donors)";
}

} // namespace gapless::fill
