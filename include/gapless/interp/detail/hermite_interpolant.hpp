// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The one front class of the cubic Hermite family: a slope rule (pchip, Akima, makima,
/// Catmull–Rom, the cubic spline) over the shared evaluator `detail::cubic_hermite`, as Boost.Math
/// puts its thin pchip and makima classes over detail/cubic_hermite_detail.hpp. Each public
/// method is an alias of `hermite_interpolant` with its own rule.

#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/error.hpp"
#include "gapless/interp/concepts.hpp"
#include "gapless/interp/detail/cubic_hermite.hpp"
#include "gapless/interp/detail/knots.hpp"

namespace gapless::interp::detail {

/// What a slope rule for `hermite_interpolant<Real, Rule>` provides: its `options` (a
/// designated-initialiser struct), its `name` for messages and reports, its `support_radius`
/// for gap fillers, and `Rule::slopes(t, x, options)`, the slope at every knot of validated
/// knots t (strictly increasing, finite, at least 2) and values x (finite, as many).
template <class Rule, class Real>
concept hermite_slope_rule = std::copyable<typename Rule::options> &&
    requires(const std::vector<Real>& t, const std::vector<Real>& x, const typename Rule::options& o) {
      { Rule::name } -> std::convertible_to<const char*>;
      { Rule::support_radius } -> std::convertible_to<std::size_t>;
      { Rule::slopes(t, x, o) } -> std::same_as<std::vector<Real>>;
    };

/// The public member types a rule adds to its interpolant besides `options`: none, or the
/// cubic spline's `boundary_condition`.
template <class Rule>
struct rule_member_types {};
template <class Rule>
  requires requires { typename Rule::boundary_condition; }
struct rule_member_types<Rule> {
  using boundary_condition = typename Rule::boundary_condition;
};

/// Piecewise cubic Hermite interpolant through (t[i], x[i]) with the slopes m[i] that `Rule`
/// chooses, evaluated by `cubic_hermite` (exact at every knot; outside [t[0], t[n−1]] the end
/// cubics are extended). A `buildable_interpolant`; a regular value type.
/// Preconditions of the constructor (checked, `gapless::invalid_argument` whose message names
/// the method, the index and the value otherwise): t and x of equal length, at least 2
/// entries, all finite, t strictly increasing; and whatever `Rule` checks of its options.
/// Complexity: the rule's to build (O(n) for every rule here), O(log n) per point, O(n + m)
/// for m sorted points.
template <std::floating_point Real, class Rule>
  requires hermite_slope_rule<Rule, Real>
class hermite_interpolant : public rule_member_types<Rule> {
public:
  using value_type = Real;
  /// The rule's settings.
  using options = typename Rule::options;
  /// One cubic piece needs two knots; every rule handles two.
  static constexpr std::size_t minimum_points = 2;
  /// The rule's reach, for gap fillers (see the rule's `support_radius`).
  static constexpr std::size_t support_radius = Rule::support_radius;
  static constexpr const char* name = Rule::name;

  hermite_interpolant(std::vector<Real> t, std::vector<Real> x, options o = {}) {
    check_knots<Real>(name, t, x, minimum_points);
    std::vector<Real> m = Rule::slopes(t, x, o);
    curve_ = cubic_hermite<Real>(std::move(t), std::move(x), std::move(m));
  }

  Real operator()(Real v) const noexcept { return curve_(v); }
  Real prime(Real v) const noexcept { return curve_.prime(v); }
  Real double_prime(Real v) const noexcept { return curve_.double_prime(v); }
  /// Evaluates at `points` into `out` of the same size (checked). O(n + m) for sorted
  /// points; unsorted points are still answered correctly, at O(log n) each.
  void evaluate(std::span<const Real> points, std::span<Real> out, derivative d = derivative::value) const {
    gapless::detail::expects(points.size() == out.size(), [&] {
      return std::string(name) + ": evaluate got " + std::to_string(points.size()) + " points but room for " +
             std::to_string(out.size()) + " results; expected the same number";
    });
    curve_.evaluate(points, out, d);
  }
  std::span<const Real> knots() const noexcept { return curve_.knots(); }
  std::span<const Real> values() const noexcept { return curve_.values(); }
  /// The slopes at the knots, as the rule chose them.
  std::span<const Real> slopes() const noexcept { return curve_.slopes(); }

private:
  cubic_hermite<Real> curve_;
};

} // namespace gapless::interp::detail
