// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Piecewise slerp through rotation knots.

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "gapless/rotation/concepts.hpp"
#include "gapless/rotation/detail/knots.hpp"
#include "gapless/rotation/quaternion.hpp"

namespace gapless::rotation {

/// Piecewise slerp (Shoemake 1985) through knots (tᵢ, qᵢ): on [tᵢ, tᵢ₊₁] with
/// u = (t − tᵢ)/(tᵢ₊₁ − tᵢ), q(t) = slerp(qᵢ, qᵢ₊₁, u) = qᵢ·exp(u·rᵢ), rᵢ = log(qᵢ⁻¹qᵢ₊₁).
/// Equal to SciPy `scipy.spatial.transform.Slerp`. C⁰: the angular velocity is constant on each
/// piece, ωᵢ = qᵢ·rᵢ/(tᵢ₊₁ − tᵢ) in the world frame (= log(qᵢ₊₁qᵢ⁻¹)/Δt), and jumps at the
/// knots (at a knot the piece to its right is used); the angular acceleration is 0. Outside
/// [t₀, tₙ₋₁] the end pieces are extended at their constant rate.
/// Construction O(n), evaluation O(log n), no allocation.
template <std::floating_point Real = double>
class slerp_interpolant {
public:
  using value_type = Real;
  struct options {};
  static constexpr std::size_t minimum_points = 2;
  static constexpr const char* name = "slerp";

  slerp_interpolant(std::vector<Real> t, std::vector<quaternion<Real>> q, options = {})
      : t_(std::move(t)), q_(std::move(q)) {
    detail::prepare_knots(t_, q_, minimum_points, name);
    rate_.resize(t_.size() - 1);
    for (std::size_t i = 0; i + 1 < t_.size(); ++i)
      rate_[i] = q_[i] * log(quaternion<Real>(q_[i].conjugate() * q_[i + 1])) / (t_[i + 1] - t_[i]);
  }

  quaternion<Real> operator()(Real v) const noexcept {
    const std::size_t i = detail::piece<Real>(t_, v);
    return slerp(q_[i], q_[i + 1], (v - t_[i]) / (t_[i + 1] - t_[i]));
  }
  vector3<Real> angular_velocity(Real v) const noexcept { return rate_[detail::piece<Real>(t_, v)]; }
  vector3<Real> angular_acceleration(Real) const noexcept { return vector3<Real>::Zero(); }

  std::span<const Real> knots() const noexcept { return t_; }
  /// The knot rotations, normalised and sign-continuous.
  std::span<const quaternion<Real>> rotations() const noexcept { return q_; }

private:
  std::vector<Real> t_;
  std::vector<quaternion<Real>> q_;
  std::vector<vector3<Real>> rate_;
};

} // namespace gapless::rotation
