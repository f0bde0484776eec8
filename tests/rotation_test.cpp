// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <gapless/rotation.hpp>

#include "golden/rotation_golden.hpp"
#include "rotation_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

using gapless::rotation::bspline_interpolant;
using gapless::rotation::c2_spline_interpolant;
using gapless::rotation::euler_lerp_interpolant;
using gapless::rotation::euler_order;
using gapless::rotation::quaternion;
using gapless::rotation::slerp_interpolant;
using gapless::rotation::squad_interpolant;
using gapless::rotation::vector3;
namespace rot = gapless::rotation;
namespace golden = gapless_golden::rotation;

namespace {

using namespace gapless_test::rotation;

// Knots sampled from q(t) = q0·exp(t·w): a constant angular velocity (world frame: q0·w).
template <class Real>
std::vector<quaternion<Real>> constant_rate(const std::vector<Real>& t, const quaternion<Real>& q0,
                                            const vector3<Real>& w) {
  std::vector<quaternion<Real>> q;
  for (Real v : t) q.push_back(quaternion<Real>(q0 * rot::exp(vector3<Real>(v * w))));
  return q;
}

// World angular velocity by a central difference of the curve.
template <class Real, class F>
vector3<Real> velocity_difference(const F& f, Real t, Real h) {
  return rot::log(quaternion<Real>(f(t + h) * f(t - h).conjugate())) / (Real(2) * h);
}

} // namespace

TEST_CASE_TEMPLATE("rotation: the policies are rotation interpolants", Real, float, double) {
  static_assert(rot::rotation_interpolant<slerp_interpolant<Real>>);
  static_assert(rot::rotation_interpolant<squad_interpolant<Real>>);
  static_assert(rot::rotation_interpolant<euler_lerp_interpolant<Real>>);
  static_assert(rot::rotation_interpolant<bspline_interpolant<Real>>);
  static_assert(rot::rotation_interpolant<c2_spline_interpolant<Real>>);
  CHECK(slerp_interpolant<Real>::minimum_points == 2);
  CHECK_THROWS_AS(slerp_interpolant<Real>({Real(0), Real(0)}, {quaternion<Real>::Identity(), quaternion<Real>::Identity()}),
                  gapless::invalid_argument);
  CHECK_THROWS_AS(c2_spline_interpolant<Real>({Real(0)}, {quaternion<Real>::Identity()}), gapless::invalid_argument);
  CHECK_THROWS_AS(squad_interpolant<Real>({Real(0), Real(1)}, {quaternion<Real>::Identity(), quaternion<Real>(0, 0, 0, 0)}),
                  gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("rotation: exp and log round trip, tiny angles and near pi", Real, float, double) {
  const Real tol = is_double<Real> ? Real(1e-14) : Real(2e-6);
  const Real pi = std::numbers::pi_v<Real>;
  const vector3<Real> axis = vector3<Real>(Real(0.3), Real(-0.5), Real(0.8)).normalized();
  for (Real angle : {Real(0), Real(1e-9), Real(1e-7), Real(1e-4), Real(0.02), Real(0.5), Real(2), Real(3),
                     pi - Real(1e-3), pi - (is_double<Real> ? Real(1e-7) : Real(1e-3))}) {
    CAPTURE(angle);
    const vector3<Real> r = angle * axis;
    const quaternion<Real> q = rot::exp(r);
    CHECK(std::abs(q.norm() - 1) < tol);
    const vector3<Real> back = rot::log(q);
    // Relative for small angles; near pi the axis direction of the quaternion carries it.
    CHECK((back - r).norm() <= tol * std::max(angle, Real(1)) + (angle > 3 ? Real(10) * tol : Real(0)));
    if (angle > 0) CHECK(std::abs(back.norm() - angle) <= tol * angle * Real(4));
    // log takes the shorter way: −q has the same rotation vector.
    CHECK((rot::log(quaternion<Real>(-q.coeffs())) - r).norm() <= tol * std::max(angle, Real(1)) * Real(10));
  }
  // Beyond pi, log returns the shorter rotation: 2π − θ about −axis.
  const vector3<Real> beyond = rot::log(rot::exp(vector3<Real>(Real(4) * axis)));
  CHECK((beyond + (Real(2) * pi - Real(4)) * axis).norm() < Real(100) * tol);
  // Golden: SciPy from_rotvec.
  for (std::size_t k = 0; k < golden::rotvec_count; ++k) {
    const quaternion<Real> q = rot::exp(from_xyz<Real>(golden::rotvec_input + 3 * k));
    CHECK(distance(q, from_wxyz<Real>(golden::rotvec_quaternion + 4 * k)) < tol);
    const vector3<Real> v = rot::log(from_wxyz<Real>(golden::rotvec_quaternion + 4 * k));
    CHECK((v - from_xyz<Real>(golden::rotvec_input + 3 * k)).norm() <= Real(4) * tol * std::max(v.norm(), Real(1e-9)) + (k == 4 ? Real(10) * tol : Real(0)));
  }
}

TEST_CASE_TEMPLATE("rotation: slerp and nlerp at tiny and near-antipodal angles", Real, float, double) {
  const Real tol = is_double<Real> ? Real(1e-14) : Real(1e-6);
  const quaternion<Real> q0 = rot::exp(vector3<Real>(Real(0.2), Real(-0.4), Real(0.1)));
  const vector3<Real> w(Real(0.6), Real(0.0), Real(-0.8));
  const Real pi = std::numbers::pi_v<Real>;
  for (Real angle : {Real(0), Real(1e-7), Real(1e-3), Real(1), pi - Real(1e-6), pi, pi + Real(1e-6)}) {
    CAPTURE(angle);
    const quaternion<Real> q1 = q0 * rot::exp(vector3<Real>(angle * w));
    for (Real h : {Real(0), Real(0.25), Real(0.5), Real(1)}) {
      for (const quaternion<Real>& target : {q1, quaternion<Real>(-q1.coeffs())}) {
        const quaternion<Real> s = rot::slerp(q0, target, h);
        const quaternion<Real> n = rot::nlerp(q0, target, h);
        REQUIRE(std::isfinite(s.norm()));
        REQUIRE(std::isfinite(n.norm()));
        CHECK(std::abs(s.norm() - 1) < tol);
        CHECK(std::abs(n.norm() - 1) < tol);
        if (angle < 3) { // the shorter way is unique: slerp is q0·exp(h·angle·w)
          CHECK(distance(s, quaternion<Real>(q0 * rot::exp(vector3<Real>(h * angle * w)))) < Real(4) * tol);
        }
      }
    }
  }
  // The squad arcs are taken as given; an exactly antipodal pair stays finite.
  const quaternion<Real> s = rot::squad(q0, quaternion<Real>(-q0.coeffs()), q0, q0, Real(0.3));
  CHECK(std::abs(s.norm() - 1) < tol);
}

TEST_CASE_TEMPLATE("rotation: Euler angles in the 12 orders, round trip, gimbal lock and SciPy", Real, float, double) {
  const Real tol = is_double<Real> ? Real(1e-13) : Real(2e-5);
  const Real pi = std::numbers::pi_v<Real>;
  for (euler_order order : rot::every_euler_order) {
    CAPTURE(rot::euler_name(order));
    const bool proper = rot::is_proper_euler(order);
    for (const vector3<Real>& a : {vec<Real>(0.3, 0.4, -0.5), vec<Real>(-2.5, 1.2, 3.0), vec<Real>(1.0, -1.4, 0.2)}) {
      vector3<Real> angles = a;
      if (proper) angles(1) = std::abs(angles(1)) + Real(0.1);
      const quaternion<Real> q = rot::from_euler(angles, order);
      CHECK(std::abs(q.norm() - 1) < tol);
      CHECK((rot::to_euler(q, order) - angles).norm() < tol);
      CHECK((rot::to_euler(quaternion<Real>(-q.coeffs()), order) - angles).norm() < tol);
    }
    // Gimbal lock: the third angle is 0 and the rotation is kept.
    for (Real middle : proper ? std::vector<Real>{Real(0), pi} : std::vector<Real>{pi / 2, -pi / 2}) {
      const quaternion<Real> q = rot::from_euler(vector3<Real>(Real(0.7), middle, Real(0.3)), order);
      const vector3<Real> angles = rot::to_euler(q, order);
      REQUIRE(angles.allFinite());
      CHECK(angles(2) == 0);
      CHECK(distance(rot::from_euler(angles, order), q) < tol);
    }
  }
  Real worst = 0;
  for (const auto& c : golden::euler_cases) {
    CAPTURE(c.order);
    const auto order = static_cast<euler_order>(&c - golden::euler_cases);
    REQUIRE(std::string(rot::euler_name(order)) == c.order);
    for (std::size_t k = 0; k < c.count; ++k) {
      const Real e = distance(rot::from_euler(from_xyz<Real>(c.angles + 3 * k), order), from_wxyz<Real>(c.quaternion + 4 * k));
      worst = std::max(worst, e);
      CHECK(e < tol);
    }
    for (std::size_t k = 0; k < c.as_count; ++k) {
      CAPTURE(k);
      const quaternion<Real> q = from_wxyz<Real>(c.input + 4 * k);
      const vector3<Real> angles = rot::to_euler(q, order);
      const vector3<Real> expected = from_xyz<Real>(c.output + 3 * k);
      if (k < 8) {
        worst = std::max(worst, (angles - expected).norm());
        CHECK((angles - expected).norm() < tol * Real(10));
      } else { // locked: the same rotation, the third angle 0 (float may round off the lock)
        CHECK(distance(rot::from_euler(angles, order), q.normalized()) < Real(2e-7) + tol); // the lock threshold
        if (is_double<Real>) CHECK((angles - expected).norm() < Real(1e-6));
      }
    }
  }
  CHECK(worst < tol * Real(10));
}

TEST_CASE_TEMPLATE("rotation: Euler lerp interpolates the angles, gimbal lock included", Real, float, double) {
  const vector3<Real> a0(Real(0.2), Real(0.1), Real(-0.3)), a1(Real(0.8), Real(-0.5), Real(0.4));
  const quaternion<Real> q0 = rot::from_euler(a0, euler_order::zyx), q1 = rot::from_euler(a1, euler_order::zyx);
  const quaternion<Real> mid = rot::euler_lerp(q0, q1, Real(0.5), euler_order::zyx);
  CHECK(distance(mid, rot::from_euler(vector3<Real>((a0 + a1) / 2), euler_order::zyx)) < Real(1e-5));
  // Through the lock the curve stays finite and unit.
  const Real pi = std::numbers::pi_v<Real>;
  const euler_lerp_interpolant<Real> f({0, 1, 2}, {rot::from_euler(vec<Real>(0.3, 1.2, 0.1), euler_order::xyz),
                                                    rot::from_euler(vector3<Real>(Real(0.5), pi / 2, Real(0.2)), euler_order::xyz),
                                                    rot::from_euler(vec<Real>(0.9, 1.3, -0.2), euler_order::xyz)},
                                       {.order = euler_order::xyz});
  for (Real t = 0; t <= Real(2); t += Real(0.05)) {
    CHECK(std::abs(f(t).norm() - 1) < Real(1e-5));
    CHECK(f.angular_velocity(t).allFinite());
  }
}

namespace {

template <class F>
void check_policy(bool interpolates, bool exact_on_constant_rate) {
  using Real = typename F::value_type;
  const Real tol = is_double<Real> ? Real(1e-12) : Real(1e-5);
  const std::vector<Real> t = uneven_times<Real>();
  const std::vector<quaternion<Real>> q = wandering_rotations<Real>();
  const F f(t, q, {});
  // Unit norm everywhere, through the knots.
  for (Real v : probes<Real>(t)) CHECK(std::abs(f(v).norm() - 1) < tol * 10);
  if (interpolates)
    for (std::size_t i = 0; i < t.size(); ++i) CHECK(distance(f(t[i]), q[i]) < tol * 10);
  // Invariant to flipping the sign of any input.
  std::vector<quaternion<Real>> flipped = q;
  for (std::size_t i = 1; i < flipped.size(); i += 2) flipped[i].coeffs() = -flipped[i].coeffs();
  flipped[0].coeffs() *= Real(3); // and to the norm
  const F g(t, flipped, {});
  for (Real v : probes<Real>(t)) {
    CHECK(distance(f(v), g(v)) < tol);
    CHECK((f.angular_velocity(v) - g.angular_velocity(v)).norm() < tol * 100);
  }
  // Angular velocity against a central difference of the curve; acceleration against a
  // central difference of the velocity (inside pieces).
  const Real h = is_double<Real> ? Real(1e-5) : Real(2e-3);
  const Real fd_tol = is_double<Real> ? Real(1e-6) : Real(2e-2);
  for (Real v : probes<Real>(t)) {
    CAPTURE(v);
    const vector3<Real> w = f.angular_velocity(v);
    CHECK((w - velocity_difference(f, v, h)).norm() < fd_tol * std::max(Real(1), w.norm()));
    const vector3<Real> a = f.angular_acceleration(v);
    const vector3<Real> a_fd = (f.angular_velocity(v + h) - f.angular_velocity(v - h)) / (Real(2) * h);
    CHECK((a - a_fd).norm() < Real(20) * fd_tol * std::max(Real(1), a.norm()));
  }
  // Constant angular velocity, evenly spaced knots (and uneven ones, except for the B-spline).
  const quaternion<Real> q0 = rot::exp(vector3<Real>(Real(0.3), Real(-0.2), Real(0.5)));
  const vector3<Real> rate(Real(0.7), Real(-1.1), Real(0.4));
  for (bool even : {true, false}) {
    std::vector<Real> times;
    for (int i = 0; i < 9; ++i) times.push_back(even ? Real(0.25) * Real(i) : Real(0.25) * Real(i) + Real(0.07) * Real(i % 3));
    const F c(times, constant_rate(times, q0, rate), {});
    // Squad's tangents and the B-spline's Greville offsets reproduce a constant rate only on
    // evenly spaced knots.
    const bool exact = exact_on_constant_rate && (even || !(std::is_same_v<F, bspline_interpolant<Real>> ||
                                                            std::is_same_v<F, squad_interpolant<Real>>));
    if (!exact) continue;
    CAPTURE(even);
    const vector3<Real> world = q0 * rate;
    for (Real v : probes<Real>(times)) {
      CHECK(distance(c(v), quaternion<Real>(q0 * rot::exp(vector3<Real>(v * rate)))) < tol);
      CHECK((c.angular_velocity(v) - world).norm() < (std::is_same_v<F, squad_interpolant<Real>> ? Real(1e3) : Real(10)) * tol);
      CHECK(c.angular_acceleration(v).norm() < (std::is_same_v<F, squad_interpolant<Real>> ? Real(1e5) : Real(100)) * tol);
    }
  }
}

// The jump of g at a knot from one-sided limits: J(e) = g(t+e) − g(t−e) ≈ jump + 2e·g', so
// 2J(e) − J(2e) removes the smooth part to first order.
template <class Real, class G>
Real one_sided_jump(const G& g, Real t) {
  const Real e = is_double<Real> ? Real(1e-6) : Real(2e-3);
  const vector3<Real> j1 = g(t + e) - g(t - e), j2 = g(t + 2 * e) - g(t - 2 * e);
  return (Real(2) * j1 - j2).norm();
}

// The jumps of angular velocity and acceleration at the interior knots, from one-sided limits
// (the rates just left and right of the knot, on evenly spaced knots).
template <class F>
std::pair<typename F::value_type, typename F::value_type> knot_jumps() {
  using Real = typename F::value_type;
  std::vector<Real> t;
  for (int i = 0; i < 8; ++i) t.push_back(Real(0.4) * Real(i));
  const F f(t, wandering_rotations<Real>(), {});
  Real jump_velocity = 0, jump_acceleration = 0;
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    jump_velocity = std::max(jump_velocity, one_sided_jump([&](Real v) { return f.angular_velocity(v); }, t[i]));
    jump_acceleration = std::max(jump_acceleration, one_sided_jump([&](Real v) { return f.angular_acceleration(v); }, t[i]));
  }
  return {jump_velocity, jump_acceleration};
}

} // namespace

TEST_CASE_TEMPLATE("rotation: properties of every policy", Real, float, double) {
  SUBCASE("slerp") { check_policy<slerp_interpolant<Real>>(true, true); }
  SUBCASE("squad") { check_policy<squad_interpolant<Real>>(true, true); }
  SUBCASE("euler_lerp") { check_policy<euler_lerp_interpolant<Real>>(true, false); }
  SUBCASE("bspline") { check_policy<bspline_interpolant<Real>>(false, true); }
  SUBCASE("c2_spline") { check_policy<c2_spline_interpolant<Real>>(true, true); }
}

TEST_CASE_TEMPLATE("rotation: continuity order at the knots", Real, float, double) {
  const Real small = is_double<Real> ? Real(1e-7) : Real(2e-2);
  const auto [slerp_v, slerp_a] = knot_jumps<slerp_interpolant<Real>>();
  CHECK(slerp_v > Real(0.1)); // C0: the angular velocity jumps
  const auto [squad_v, squad_a] = knot_jumps<squad_interpolant<Real>>();
  CHECK(squad_v < small); // C1
  CHECK(squad_a > Real(0.1)); // not C2
  const auto [euler_v, euler_a] = knot_jumps<euler_lerp_interpolant<Real>>();
  CHECK(euler_v > Real(0.1));
  const auto [bspline_v, bspline_a] = knot_jumps<bspline_interpolant<Real>>();
  CHECK(bspline_v < small);
  CHECK(bspline_a < small * 10); // C2
  const auto [c2_v, c2_a] = knot_jumps<c2_spline_interpolant<Real>>();
  CHECK(c2_v < small);
  CHECK(c2_a < small * 10); // C2
  // The B-spline is C2 for uneven knots too.
  const bspline_interpolant<Real> b(uneven_times<Real>(), wandering_rotations<Real>());
  for (Real v : b.knots().subspan(1, b.knots().size() - 2)) {
    CHECK(one_sided_jump([&](Real x) { return b.angular_velocity(x); }, v) < small);
    CHECK(one_sided_jump([&](Real x) { return b.angular_acceleration(x); }, v) < small * 10);
  }
}

TEST_CASE_TEMPLATE("rotation: golden values from SciPy 1.10 Slerp and RotationSpline", Real, float, double) {
  const Real tol = is_double<Real> ? Real(1e-10) : Real(2e-4);
  Real worst_value = 0, worst_rate = 0, worst_acceleration = 0, worst_slerp = 0;
  for (const auto& c : golden::spline_cases) {
    CAPTURE(c.name);
    std::vector<Real> t;
    std::vector<quaternion<Real>> q;
    for (std::size_t i = 0; i < c.knots; ++i) {
      t.push_back(Real(c.t[i]));
      q.push_back(from_wxyz<Real>(c.q + 4 * i));
    }
    const slerp_interpolant<Real> s(t, q);
    const c2_spline_interpolant<Real> f(t, q);
    for (std::size_t k = 0; k < c.count; ++k) {
      const Real v = Real(c.points[k]);
      CAPTURE(v);
      const Real scale = std::max(Real(1), from_xyz<Real>(c.rate + 3 * k).norm());
      const Real scale2 = std::max(Real(1), from_xyz<Real>(c.acceleration + 3 * k).norm());
      const Real clamped = std::clamp(v, t.front(), t.back());
      const Real e_slerp = distance(s(clamped), from_wxyz<Real>(c.slerp + 4 * k));
      const Real e_value = distance(f(v), from_wxyz<Real>(c.value + 4 * k));
      const Real e_rate = (f.body_angular_velocity(v) - from_xyz<Real>(c.rate + 3 * k)).norm() / scale;
      const Real e_acc = (f.body_angular_acceleration(v) - from_xyz<Real>(c.acceleration + 3 * k)).norm() / scale2;
      CHECK(e_slerp < tol);
      CHECK(e_value < tol);
      CHECK(e_rate < tol);
      CHECK(e_acc < tol * 10);
      // The world-frame rates are the body ones turned by the rotation.
      CHECK((f.angular_velocity(v) - f(v) * from_xyz<Real>(c.rate + 3 * k)).norm() < tol * scale);
      CHECK((f.angular_acceleration(v) - f(v) * from_xyz<Real>(c.acceleration + 3 * k)).norm() < tol * 10 * scale2);
      worst_slerp = std::max(worst_slerp, e_slerp);
      worst_value = std::max(worst_value, e_value);
      worst_rate = std::max(worst_rate, e_rate);
      worst_acceleration = std::max(worst_acceleration, e_acc);
    }
  }
  // Shown with --success: the largest differences from SciPy.
  CHECK(worst_slerp < tol);
  CHECK(worst_value < tol);
  CHECK(worst_rate < tol);
  CHECK(worst_acceleration < tol * 10);
}
