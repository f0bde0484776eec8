// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Squad (spherical quadrangle) interpolation through rotation knots.

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "gapless/rotation/concepts.hpp"
#include "gapless/rotation/detail/knots.hpp"
#include "gapless/rotation/quaternion.hpp"

namespace gapless::rotation {

/// Squad through knots (tᵢ, qᵢ) (Shoemake 1987; the thesis, eq. 2.9–2.10): on [tᵢ, tᵢ₊₁] with
/// u = (t − tᵢ)/(tᵢ₊₁ − tᵢ), q(t) = squad(qᵢ, qᵢ₊₁, sᵢ, sᵢ₊₁, u), with Shoemake's intermediate
/// quaternions sᵢ = qᵢ·exp(−(log(qᵢ⁻¹qᵢ₊₁) + log(qᵢ⁻¹qᵢ₋₁))/4) at the interior knots and
/// s₀ = q₀, sₙ₋₁ = qₙ₋₁ at the ends (the end pieces start and end without the neighbour they
/// lack). Passes through the knots; C¹ for evenly spaced knots (the tangent at a knot is built
/// in u, so with uneven spacing the angular velocity jumps by the ratio of the two widths).
///
/// Angular velocity and acceleration are numerical (`detail::numerical_velocity`: central
/// differences of the piece's own formula with one Richardson step; the piece to the right of
/// a knot is used at the knot): about 1e-10 relative in double and 1e-4 in float.
/// Outside [t₀, tₙ₋₁] the end pieces' formula is extended. Construction O(n), evaluation
/// O(log n) (the rates about 8 and 32 evaluations), no allocation.
template <std::floating_point Real = double>
class squad_interpolant {
public:
  using value_type = Real;
  struct options {};
  static constexpr std::size_t minimum_points = 2;
  static constexpr const char* name = "squad";

  squad_interpolant(std::vector<Real> t, std::vector<quaternion<Real>> q, options = {})
      : t_(std::move(t)), q_(std::move(q)) {
    detail::prepare_knots(t_, q_, minimum_points, name);
    const std::size_t n = t_.size();
    s_ = q_;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      s_[i] = squad_intermediate(q_[i - 1], q_[i], q_[i + 1]);
      if (s_[i].dot(q_[i]) < 0) s_[i].coeffs() = -s_[i].coeffs();
    }
  }

  quaternion<Real> operator()(Real v) const noexcept { return on_piece(detail::piece<Real>(t_, v), v); }
  vector3<Real> angular_velocity(Real v) const {
    const std::size_t i = detail::piece<Real>(t_, v);
    return detail::numerical_velocity([&](Real x) { return on_piece(i, x); }, v, t_[i + 1] - t_[i]);
  }
  vector3<Real> angular_acceleration(Real v) const {
    const std::size_t i = detail::piece<Real>(t_, v);
    return detail::numerical_acceleration([&](Real x) { return on_piece(i, x); }, v, t_[i + 1] - t_[i]);
  }

  std::span<const Real> knots() const noexcept { return t_; }
  /// The knot rotations, normalised and sign-continuous.
  std::span<const quaternion<Real>> rotations() const noexcept { return q_; }
  /// The intermediate quaternions sᵢ.
  std::span<const quaternion<Real>> intermediates() const noexcept { return s_; }

private:
  quaternion<Real> on_piece(std::size_t i, Real v) const noexcept {
    return squad(q_[i], q_[i + 1], s_[i], s_[i + 1], (v - t_[i]) / (t_[i + 1] - t_[i]));
  }

  std::vector<Real> t_;
  std::vector<quaternion<Real>> q_;
  std::vector<quaternion<Real>> s_;
};

} // namespace gapless::rotation
