// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Rigid transforms (rotation + translation) and their least-squares fit to corresponding
/// point sets (Kabsch 1976; Horn 1987 for the weighted centroid form).

#include <Eigen/Core>
#include <Eigen/SVD>

#include <cmath>
#include <concepts>
#include <limits>
#include <span>
#include <string>

#include "gapless/core/error.hpp"

namespace gapless::geometry {

/// x ↦ R·x + t with R a proper rotation (det R = +1).
template <std::floating_point Real>
struct rigid_transform {
  using vector = Eigen::Matrix<Real, 3, 1>;
  using matrix = Eigen::Matrix<Real, 3, 3>;

  matrix rotation = matrix::Identity();
  vector translation = vector::Zero();

  vector operator()(const vector& x) const { return rotation * x + translation; }
  /// The inverse transform: x ↦ Rᵀ·(x − t).
  rigid_transform inverse() const { return {rotation.transpose(), -(rotation.transpose() * translation)}; }
  /// This after `first`: x ↦ this(first(x)).
  rigid_transform operator*(const rigid_transform& first) const {
    return {rotation * first.rotation, rotation * first.translation + translation};
  }
};

/// The rigid transform T minimising Σᵢ wᵢ·‖T(fromᵢ) − toᵢ‖² over the columns of `from` and
/// `to` (3 × n each, n ≥ 3 for a unique rotation; with fewer, or with collinear points, the
/// rotation about the degenerate axis is the one the SVD returns). Kabsch's SVD of the
/// weighted cross-covariance, with the sign of the smallest singular direction flipped when
/// needed so that the result is a rotation, never a reflection. Weights default to 1.
///
/// Points that are not finite, or so far out that their cross-covariance overflows (1e30 mm
/// in float), have no fit: the transform returned is all NaN.
///
/// Throws `gapless::invalid_argument` when the sets differ in size, are empty, or a weight
/// is negative, NaN, or all weights are zero.
template <std::floating_point Real>
rigid_transform<Real> fit_rigid(const Eigen::Matrix<Real, 3, Eigen::Dynamic>& from,
                                const Eigen::Matrix<Real, 3, Eigen::Dynamic>& to, std::span<const Real> weights = {}) {
  using vector = typename rigid_transform<Real>::vector;
  using matrix = typename rigid_transform<Real>::matrix;
  const auto n = from.cols();
  gapless::detail::expects(n > 0 && to.cols() == n, [&] {
    return "fit_rigid: " + std::to_string(n) + " source points and " + std::to_string(to.cols()) +
           " target points; expected the same number, at least 1";
  });
  gapless::detail::expects(weights.empty() || static_cast<Eigen::Index>(weights.size()) == n, [&] {
    return "fit_rigid: " + std::to_string(weights.size()) + " weights for " + std::to_string(n) + " points";
  });
  Real total = 0;
  vector from_mean = vector::Zero(), to_mean = vector::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Real w = weights.empty() ? Real(1) : weights[static_cast<std::size_t>(i)];
    gapless::detail::expects(std::isfinite(w) && w >= 0, [&] {
      return "fit_rigid: weight " + std::to_string(i) + " is " + std::to_string(double(w)) + "; expected a finite weight >= 0";
    });
    total += w;
    from_mean += w * from.col(i);
    to_mean += w * to.col(i);
  }
  gapless::detail::expects(total > 0, [] { return std::string("fit_rigid: every weight is zero"); });
  from_mean /= total;
  to_mean /= total;
  matrix h = matrix::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Real w = weights.empty() ? Real(1) : weights[static_cast<std::size_t>(i)];
    h.noalias() += w * (from.col(i) - from_mean) * (to.col(i) - to_mean).transpose();
  }
  if (!h.allFinite()) { // Eigen's SVD would refuse it and leave U and V unset
    rigid_transform<Real> none;
    none.rotation.setConstant(std::numeric_limits<Real>::quiet_NaN());
    none.translation.setConstant(std::numeric_limits<Real>::quiet_NaN());
    return none;
  }
  const Eigen::JacobiSVD<matrix> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  matrix d = matrix::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) d(2, 2) = -1;
  rigid_transform<Real> t;
  t.rotation = svd.matrixV() * d * svd.matrixU().transpose();
  t.translation = to_mean - t.rotation * from_mean;
  return t;
}

} // namespace gapless::geometry
