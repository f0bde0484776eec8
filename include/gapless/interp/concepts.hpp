// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What every 1-D interpolant of gapless provides, as concepts.

#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

namespace gapless::interp {

/// Which derivative a batch evaluation returns.
enum class derivative : int { value = 0, first = 1, second = 2 };

/// A 1-D interpolant over strictly increasing knots t[0] < ... < t[n-1]:
/// - `f(t)`, `f.prime(t)`, `f.double_prime(t)` at one point (outside [t0, tn-1] the end
///   pieces are extended: extrapolation);
/// - `f.evaluate(points, out, d)` over a sorted batch of points, in O(n + m);
/// - `f.knots()` and `f.values()`, the data it was built from.
/// Interpolants are regular value types: copies are deep and `const` use is thread-safe.
template <class F>
concept interpolant = std::copyable<F> && std::floating_point<typename F::value_type> &&
    requires(const F& f, typename F::value_type t, std::span<const typename F::value_type> points,
             std::span<typename F::value_type> out) {
      { f(t) } -> std::same_as<typename F::value_type>;
      { f.prime(t) } -> std::same_as<typename F::value_type>;
      { f.double_prime(t) } -> std::same_as<typename F::value_type>;
      f.evaluate(points, out, derivative::value);
      { f.knots() } -> std::convertible_to<std::span<const typename F::value_type>>;
      { f.values() } -> std::convertible_to<std::span<const typename F::value_type>>;
    };

/// An interpolant that can be built generically, as gap fillers and transition policies do:
/// `F(std::vector<Real> t, std::vector<Real> x, typename F::options)` plus
/// `F::minimum_points`, the fewest knots the method accepts, and `F::name`, the method's
/// name for reports.
template <class F>
concept buildable_interpolant = interpolant<F> &&
    std::constructible_from<F, std::vector<typename F::value_type>, std::vector<typename F::value_type>,
                            typename F::options> &&
    requires {
      { F::minimum_points } -> std::convertible_to<std::size_t>;
      { F::name } -> std::convertible_to<const char*>;
    };

} // namespace gapless::interp
