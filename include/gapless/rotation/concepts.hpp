// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What every rotation interpolant of gapless provides, as a concept.

#include <Eigen/Geometry>

#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

namespace gapless::rotation {

/// A rotation interpolant over knots (tᵢ, qᵢ), t strictly increasing, built as
/// `F(std::vector<Real> t, std::vector<Eigen::Quaternion<Real>> q, typename F::options)`:
/// - `f(t)`, the unit quaternion at t (outside [t₀, tₙ₋₁] the end pieces are extended);
/// - `f.angular_velocity(t)` and `f.angular_acceleration(t)`, in the world (space) frame, in
///   radians per unit of t (and per unit of t squared);
/// - `f.knots()`, the times; `F::minimum_points`, the fewest knots it accepts; `F::name`.
/// The input quaternions are normalised and made sign-continuous at construction, so results
/// do not depend on the sign of any input. Interpolants are regular value types: copies are
/// deep, `const` use is thread-safe and evaluation does not allocate.
template <class F>
concept rotation_interpolant = std::copyable<F> && std::floating_point<typename F::value_type> &&
    std::constructible_from<F, std::vector<typename F::value_type>,
                            std::vector<Eigen::Quaternion<typename F::value_type>>, typename F::options> &&
    requires(const F& f, typename F::value_type t) {
      { f(t) } -> std::same_as<Eigen::Quaternion<typename F::value_type>>;
      { f.angular_velocity(t) } -> std::same_as<Eigen::Matrix<typename F::value_type, 3, 1>>;
      { f.angular_acceleration(t) } -> std::same_as<Eigen::Matrix<typename F::value_type, 3, 1>>;
      { f.knots() } -> std::convertible_to<std::span<const typename F::value_type>>;
      { F::minimum_points } -> std::convertible_to<std::size_t>;
      { F::name } -> std::convertible_to<const char*>;
    };

} // namespace gapless::rotation
