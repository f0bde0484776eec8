// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Piecewise linear interpolation of Euler angles through rotation knots.

#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

#include "gapless/rotation/concepts.hpp"
#include "gapless/rotation/detail/knots.hpp"
#include "gapless/rotation/quaternion.hpp"

namespace gapless::rotation {

/// Euler-angle lerp through knots (tᵢ, qᵢ): the knots' intrinsic Euler angles in
/// `options::order` (`to_euler`, SciPy's `as_euler` with the upper-case name), unwrapped so
/// that each angle moves by at most π from one knot to the next, interpolated linearly and
/// turned back by `from_euler`. Passes through the knots; C⁰. The baseline of the thesis
/// (chapter 2.3): it depends on the order, is not constant speed, and near gimbal lock a
/// small rotation between knots can swing the first and third angles by up to π.
///
/// With R = R_A(a)·R_B(b)·R_C(c) and the angles linear on a piece, the world angular velocity
/// is ω = ȧ·e_A + ḃ·R_A e_B + ċ·R_A R_B e_C and the angular acceleration
/// α = ḃ·(ȧe_A × R_A e_B) + ċ·(ω_AB × R_A R_B e_C), ω_AB = ȧe_A + ḃR_A e_B (analytic; the piece
/// to the right of a knot is used at the knot). Outside [t₀, tₙ₋₁] the end pieces are extended.
/// Construction O(n), evaluation O(log n), no allocation.
template <std::floating_point Real = double>
class euler_lerp_interpolant {
public:
  using value_type = Real;
  struct options {
    euler_order order = euler_order::xyz;
  };
  static constexpr std::size_t minimum_points = 2;
  static constexpr const char* name = "Euler lerp";

  euler_lerp_interpolant(std::vector<Real> t, std::vector<quaternion<Real>> q, options opts = {})
      : t_(std::move(t)), q_(std::move(q)), order_(opts.order) {
    detail::prepare_knots(t_, q_, minimum_points, name);
    constexpr Real two_pi = Real(2) * std::numbers::pi_v<Real>;
    angles_.resize(q_.size());
    for (std::size_t i = 0; i < q_.size(); ++i) {
      angles_[i] = to_euler(q_[i], order_);
      if (i > 0)
        for (int k = 0; k < 3; ++k)
          angles_[i](k) -= two_pi * std::round((angles_[i](k) - angles_[i - 1](k)) / two_pi);
    }
    const auto axes = euler_axes(order_);
    for (std::size_t k = 0; k < 3; ++k) axis_[k] = vector3<Real>::Unit(axes[k]);
  }

  quaternion<Real> operator()(Real v) const noexcept { return state(v).value; }
  vector3<Real> angular_velocity(Real v) const noexcept { return state(v).velocity; }
  vector3<Real> angular_acceleration(Real v) const noexcept { return state(v).acceleration; }

  std::span<const Real> knots() const noexcept { return t_; }
  /// The knot rotations, normalised and sign-continuous.
  std::span<const quaternion<Real>> rotations() const noexcept { return q_; }
  /// The unwrapped Euler angles at the knots.
  std::span<const vector3<Real>> angles() const noexcept { return angles_; }
  euler_order order() const noexcept { return order_; }

private:
  detail::kinematics<Real> state(Real v) const noexcept {
    const std::size_t i = detail::piece<Real>(t_, v);
    const Real width = t_[i + 1] - t_[i], u = (v - t_[i]) / width;
    const vector3<Real> rate = (angles_[i + 1] - angles_[i]) / width;
    const vector3<Real> angle = euler_lerp(angles_[i], angles_[i + 1], u);
    return detail::exp_product<Real, 3>(quaternion<Real>::Identity(), axis_, {angle(0), angle(1), angle(2)},
                                         {rate(0), rate(1), rate(2)}, {Real(0), Real(0), Real(0)});
  }

  std::vector<Real> t_;
  std::vector<quaternion<Real>> q_;
  euler_order order_;
  std::vector<vector3<Real>> angles_;
  std::array<vector3<Real>, 3> axis_;
};

} // namespace gapless::rotation
