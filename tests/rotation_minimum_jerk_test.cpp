// SPDX-License-Identifier: MIT
// rotation::minimum_jerk_interpolant (rotation/minimum_jerk_interpolant.hpp): the concept and its
// checks, unit norm, through the knots, sign invariance, a constant angular velocity reproduced,
// the rates against finite differences of the value, continuity where the one-sided estimates
// agree (and not elsewhere), the 2- and 3-knot cases, and golden values from an independent
// SciPy / NumPy implementation (tests/golden/generate_rotation_minimum_jerk.py).
#include <doctest/doctest.h>

#include <gapless/rotation.hpp>

#include "golden/rotation_minimum_jerk_golden.hpp"
#include "rotation_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace rot = gapless::rotation;
using rot::minimum_jerk_interpolant;
using rot::quaternion;
using rot::vector3;
namespace golden = gapless_golden::rotation_minimum_jerk;

namespace {

using namespace gapless_test::rotation;

// World angular velocity by central differences of the value with one Richardson step,
// log(q(t+h)·q(t−h)⁻¹)/2h; the acceleration by the same differences of that velocity. Every
// value read lies within 2h of t.
template <class Real, class F>
vector3<Real> velocity_difference(const F& f, Real t, Real h) {
  const auto d = [&](Real e) { return vector3<Real>(rot::log(quaternion<Real>(f(t + e) * f(t - e).conjugate())) / (Real(2) * e)); };
  return (Real(4) * d(h / 2) - d(h)) / Real(3);
}
template <class Real, class F>
vector3<Real> acceleration_difference(const F& f, Real t, Real h) {
  const auto d = [&](Real e) { return vector3<Real>((velocity_difference(f, t + e, h) - velocity_difference(f, t - e, h)) / (Real(2) * e)); };
  return (Real(4) * d(h / 2) - d(h)) / Real(3);
}

// The jump of g at a knot from one-sided limits (tests/rotation_test.cpp): J(e) = g(t+e) −
// g(t−e) ≈ jump + 2e·g', so 2J(e) − J(2e) removes the smooth part to first order.
template <class Real, class G>
Real one_sided_jump(const G& g, Real t, Real e) {
  const vector3<Real> j1 = g(t + e) - g(t - e), j2 = g(t + 2 * e) - g(t - 2 * e);
  return (Real(2) * j1 - j2).norm();
}
template <class Real>
Real jump_step() {
  return is_double<Real> ? Real(1e-6) : Real(2e-3);
}

} // namespace

TEST_CASE_TEMPLATE("minimum_jerk_interpolant: the concept, its name and its checks", Real, float, double) {
  using F = minimum_jerk_interpolant<Real>;
  static_assert(rot::rotation_interpolant<F>);
  CHECK(F::minimum_points == 2);
  CHECK(std::string(F::name) == "minimum jerk");
  CHECK(typename F::options{}.derivative_knots == 9);
  const std::vector<Real> t{Real(0), Real(1), Real(2)};
  const std::vector<quaternion<Real>> q(3, quaternion<Real>::Identity());
  CHECK_THROWS_AS(F({Real(0)}, {quaternion<Real>::Identity()}), gapless::invalid_argument);
  CHECK_THROWS_AS(F(t, q, {.derivative_knots = 1}), gapless::invalid_argument);
  CHECK_THROWS_AS(F(t, q, {.derivative_knots = -3}), gapless::invalid_argument);
  CHECK_THROWS_AS(F({Real(0), Real(0), Real(1)}, q), gapless::invalid_argument);
  CHECK_NOTHROW(F(t, q, {.derivative_knots = 2}));
  const F f(t, q);
  CHECK(f.knots().size() == 3);
  CHECK(f.rotations().size() == 3);
}

TEST_CASE_TEMPLATE("minimum_jerk_interpolant: unit norm, through the knots, sign invariance, rates against differences", Real,
                   float, double) {
  const Real tol = is_double<Real> ? Real(1e-12) : Real(1e-5);
  const std::vector<Real> t = uneven_times<Real>();
  const std::vector<quaternion<Real>> q = wandering_rotations<Real>();
  for (const int k : {2, 3, 5, 9}) {
    CAPTURE(k);
    const minimum_jerk_interpolant<Real> f(t, q, {.derivative_knots = k});
    const std::vector<Real> inside = probes<Real>(f.knots());
    for (Real v : inside) CHECK(std::abs(f(v).norm() - 1) < tol * 10);
    for (Real v : {t.front() - Real(0.2), t.back() + Real(0.3)}) CHECK(std::abs(f(v).norm() - 1) < tol * 10);
    for (std::size_t i = 0; i < t.size(); ++i) CHECK(distance(f(t[i]), q[i]) < tol * 10);
    // The sign (and norm) of any input does not matter.
    std::vector<quaternion<Real>> flipped = q;
    for (std::size_t i = 1; i < flipped.size(); i += 2) flipped[i].coeffs() = -flipped[i].coeffs();
    flipped[0].coeffs() *= Real(3);
    flipped[3].coeffs() *= Real(-0.5);
    const minimum_jerk_interpolant<Real> g(t, flipped, {.derivative_knots = k});
    for (Real v : inside) {
      CHECK(distance(f(v), g(v)) < tol);
      CHECK((f.angular_velocity(v) - g.angular_velocity(v)).norm() < tol * 100);
      CHECK((f.angular_acceleration(v) - g.angular_acceleration(v)).norm() < tol * 1000);
    }
    // World rates against central differences of the value; the world rates are the body
    // ones turned by the rotation.
    const Real h = is_double<Real> ? Real(1e-3) : Real(1e-2); // the probes are 0.025 or more from a knot
    const Real fd_tol = is_double<Real> ? Real(1e-8) : Real(1e-3);
    Real worst_w = 0, worst_a = 0;
    for (Real v : inside) {
      CAPTURE(v);
      const vector3<Real> w = f.angular_velocity(v), a = f.angular_acceleration(v);
      const Real ew = (w - velocity_difference(f, v, h)).norm() / std::max(Real(1), w.norm());
      const Real ea = (a - acceleration_difference(f, v, h)).norm() / std::max(Real(1), a.norm());
      CHECK(ew < fd_tol);
      CHECK(ea < Real(10) * fd_tol);
      worst_w = std::max(worst_w, ew);
      worst_a = std::max(worst_a, ea);
      CHECK((w - f(v) * f.body_angular_velocity(v)).norm() < tol * 10 * std::max(Real(1), w.norm()));
      CHECK((a - f(v) * f.body_angular_acceleration(v)).norm() < tol * 10 * std::max(Real(1), a.norm()));
    }
    MESSAGE("derivative_knots " << k << ": rates vs differences, relative " << worst_w << " (velocity), " << worst_a
                                << " (acceleration)");
  }
}

TEST_CASE_TEMPLATE("minimum_jerk_interpolant: a constant angular velocity is reproduced on any spacing", Real, float, double) {
  const Real tol = is_double<Real> ? Real(1e-12) : Real(2e-5);
  const quaternion<Real> q0 = rot::exp(vec<Real>(0.3, -0.2, 0.5));
  const vector3<Real> rate = vec<Real>(0.7, -1.1, 0.4); // body frame; under 2.6 rad over the widest window
  const vector3<Real> world = q0 * rate;
  for (const bool even : {true, false})
    for (const int k : {2, 3, 9}) {
      CAPTURE(even);
      CAPTURE(k);
      std::vector<Real> t;
      for (int i = 0; i < 10; ++i) t.push_back(even ? Real(0.22) * Real(i) : Real(0.22) * Real(i) + Real(0.07) * Real(i % 3));
      std::vector<quaternion<Real>> q;
      for (Real v : t) q.push_back(quaternion<Real>(q0 * rot::exp(vector3<Real>(v * rate))));
      const minimum_jerk_interpolant<Real> f(t, q, {.derivative_knots = k});
      std::vector<Real> points = probes<Real>(f.knots());
      points.insert(points.end(), t.begin(), t.end());
      points.push_back(t.front() - Real(0.1)); // the end quintics, extended
      points.push_back(t.back() + Real(0.1));
      Real worst = 0;
      for (Real v : points) {
        CAPTURE(v);
        const Real e = distance(f(v), quaternion<Real>(q0 * rot::exp(vector3<Real>(v * rate))));
        CHECK(e < tol * 10);
        worst = std::max(worst, e);
        CHECK((f.angular_velocity(v) - world).norm() < tol * 100);
        CHECK((f.body_angular_velocity(v) - rate).norm() < tol * 100);
        CHECK(f.angular_acceleration(v).norm() < tol * 1000);
      }
      // The same motion written with a world-frame rate: exp(t·ω_w)·q0.
      std::vector<quaternion<Real>> qw;
      for (Real v : t) qw.push_back(quaternion<Real>(rot::exp(vector3<Real>(v * world)) * q0));
      const minimum_jerk_interpolant<Real> fw(t, qw, {.derivative_knots = k});
      for (Real v : points) CHECK((fw.angular_velocity(v) - world).norm() < tol * 100);
      if (k == 9) MESSAGE("constant rate, " << std::string(even ? "even" : "uneven") << " knots: largest value error " << worst);
    }
}

TEST_CASE_TEMPLATE("minimum_jerk_interpolant: exact and C2 where the one-sided fits are exact, C0 where they are not", Real,
                   float, double) {
  // A turn about a fixed axis by an angle quadratic in t: in the chart of every knot the other
  // knots lie on a quadratic, so every fit with 3 or more knots is exact. Pieces with at least
  // 3 knots on both sides reproduce the motion, and at knots with 3 or more on both sides the
  // curve is C2. Where a side has 2 knots (the difference quotient, a = 0) it is not.
  const Real tol = is_double<Real> ? Real(1e-10) : Real(1e-4);
  const quaternion<Real> q0 = rot::exp(vec<Real>(-0.4, 0.1, 0.6));
  const vector3<Real> axis = vec<Real>(0.48, -0.6, 0.64); // unit
  const auto angle = [](Real v) { return Real(0.3) + Real(0.8) * v - Real(0.45) * v * v; };
  const auto truth = [&](Real v) { return quaternion<Real>(q0 * rot::exp(vector3<Real>(angle(v) * axis))); };
  std::vector<Real> t{Real(0.0), Real(0.3), Real(0.62), Real(0.9), Real(1.3), Real(1.55), Real(1.9), Real(2.2), Real(2.5), Real(2.8)};
  std::vector<quaternion<Real>> q;
  for (Real v : t) q.push_back(truth(v));
  const std::size_t n = t.size();
  const minimum_jerk_interpolant<Real> f(t, q);
  for (std::size_t i = 2; i + 4 <= n; ++i) // pieces 2 … n − 4
    for (Real u : {Real(0), Real(0.2), Real(0.5), Real(0.9)}) {
      const Real v = t[i] + u * (t[i + 1] - t[i]);
      CAPTURE(v);
      CHECK(distance(f(v), truth(v)) < tol);
      CHECK((f.angular_velocity(v) - q0 * vector3<Real>((Real(0.8) - Real(0.9) * v) * axis)).norm() < tol * 10);
      CHECK((f.angular_acceleration(v) - q0 * vector3<Real>(Real(-0.9) * axis)).norm() < tol * 100);
    }
  const Real e = jump_step<Real>(), small = is_double<Real> ? Real(1e-7) : Real(2e-2);
  for (std::size_t j = 2; j + 3 <= n; ++j) { // knots 2 … n − 3
    CAPTURE(j);
    CHECK(one_sided_jump([&](Real v) { return f.angular_velocity(v); }, t[j], e) < small);
    CHECK(one_sided_jump([&](Real v) { return f.angular_acceleration(v); }, t[j], e) < small * 10);
  }
  // Knot 1: piece 0 reads its end rates from knots 1, 2, … (exact), piece 1 its start rates from
  // knots 1, 0 (the difference quotient, a = 0): the acceleration jumps by the whole |θ''| = 0.9.
  const Real jump = one_sided_jump([&](Real v) { return f.angular_acceleration(v); }, t[1], e);
  CHECK(jump == doctest::Approx(0.9).epsilon(is_double<Real> ? 1e-6 : 5e-2));
  // With 2 derivative knots no side is exact: the two pieces at knot 4 take its velocity from
  // the forward and the backward difference, which differ by |θ''|·(t₅ − t₃)/2 ≈ 0.29.
  const minimum_jerk_interpolant<Real> f2(t, q, {.derivative_knots = 2});
  const Real jump2 = one_sided_jump([&](Real v) { return f2.angular_velocity(v); }, t[4], e);
  CHECK(jump2 == doctest::Approx(Real(0.45) * (t[5] - t[3])).epsilon(is_double<Real> ? 1e-6 : 5e-2));
}

TEST_CASE("minimum_jerk_interpolant: in general the rates jump at the knots, by the fits' error") {
  // Not C1 in general: on irregular data the two pieces at a knot estimate its velocity from
  // different knots. On a smooth curve sampled ever more densely the jump shrinks as the fits'
  // error does, about h² for the quadratic fits.
  const auto wander = [](double v) {
    return quaternion<double>(rot::exp(vector3<double>(std::sin(v), 0.5 * std::cos(2 * v), 0.3 * v * v)) *
                              rot::exp(vector3<double>(0.2 * v, -0.1, 0.4 * std::sin(3 * v))));
  };
  const auto largest_jump = [&](double h) {
    std::vector<double> t;
    std::vector<quaternion<double>> q;
    for (int i = 0; i * h <= 2.0 + 1e-12; ++i) {
      t.push_back(i * h);
      q.push_back(wander(i * h));
    }
    const minimum_jerk_interpolant<double> f(t, q);
    double worst = 0;
    for (std::size_t j = 2; j + 3 <= t.size(); ++j)
      worst = std::max(worst, one_sided_jump([&](double v) { return f.angular_velocity(v); }, t[j], 1e-7));
    return worst;
  };
  const double coarse = largest_jump(0.1), fine = largest_jump(0.05), finer = largest_jump(0.025);
  MESSAGE("largest angular-velocity jump at interior knots: " << coarse << " (h = 0.1), " << fine << " (0.05), " << finer
                                                               << " (0.025)");
  CHECK(coarse > 1e-4); // not C1
  CHECK(coarse / fine > 3);
  CHECK(fine / finer > 3);
  // The irregular wrist of the other tests: a visible jump.
  std::vector<double> even;
  for (int i = 0; i < 8; ++i) even.push_back(0.4 * i);
  const minimum_jerk_interpolant<double> w(even, wandering_rotations<double>());
  CHECK(one_sided_jump([&](double v) { return w.angular_velocity(v); }, even[3], 1e-6) > 0.01);
}

TEST_CASE_TEMPLATE("minimum_jerk_interpolant: two knots are slerp; three knots", Real, float, double) {
  const Real tol = is_double<Real> ? Real(1e-12) : Real(1e-5);
  const quaternion<Real> a = rot::exp(vec<Real>(0.2, -0.4, 0.1)), b = rot::exp(vec<Real>(-0.9, 0.3, 1.2));
  const Real t0 = Real(0.5), t1 = Real(1.75);
  const minimum_jerk_interpolant<Real> two({t0, t1}, {a, b});
  const rot::slerp_interpolant<Real> slerp({t0, t1}, {a, b});
  const vector3<Real> r0 = rot::log(quaternion<Real>(a.conjugate() * b));
  for (Real u : {Real(-0.1), Real(0), Real(0.3), Real(0.5), Real(0.9), Real(1), Real(1.2)}) {
    const Real v = t0 + u * (t1 - t0);
    CHECK(distance(two(v), slerp(v)) < tol * 10);
    CHECK((two.angular_velocity(v) - a * vector3<Real>(r0 / (t1 - t0))).norm() < tol * 10);
    CHECK(two.angular_acceleration(v).norm() < tol * 100);
  }
  // Three knots: piece 0 starts at its chord rate and ends with the difference of knots 1 and 2
  // (in knot 0's chart); piece 1 starts with the difference of knots 1 and 0 (in knot 1's chart:
  // the chord rate of piece 0) and ends at its own chord rate. Every start has a = 0.
  const quaternion<Real> c = rot::exp(vec<Real>(-0.5, 0.9, 0.4));
  const Real t2 = Real(2.3);
  const minimum_jerk_interpolant<Real> three({t0, t1, t2}, {a, b, c});
  const vector3<Real> chord0 = a * vector3<Real>(r0 / (t1 - t0));
  const vector3<Real> chord1 = b * vector3<Real>(rot::log(quaternion<Real>(b.conjugate() * c)) / (t2 - t1));
  CHECK(distance(three(t0), a) < tol * 10);
  CHECK(distance(three(t1), b) < tol * 10);
  CHECK(distance(three(t2), c) < tol * 10);
  CHECK((three.angular_velocity(t0) - chord0).norm() < tol * 10);
  CHECK((three.angular_velocity(t1) - chord0).norm() < tol * 10); // piece 1 at its start
  CHECK((three.angular_velocity(t2) - chord1).norm() < tol * 10);
  CHECK(three.angular_acceleration(t0).norm() < tol * 10);
  CHECK(three.angular_acceleration(t1).norm() < tol * 10);
  // Piece 0 at its end: the rotation-vector rate (x₂ − x₁)/(t₂ − t₁) in knot 0's chart.
  const vector3<Real> x1 = rot::log(quaternion<Real>(a.conjugate() * b)), x2 = rot::log(quaternion<Real>(a.conjugate() * c));
  const Real e = is_double<Real> ? Real(1e-7) : Real(1e-3);
  const vector3<Real> rd_end = (x2 - x1) / (t2 - t1);
  const vector3<Real> body_end = three.body_angular_velocity(t1 - e);
  const vector3<Real> expected = rot::detail::rotvec_dot_to_rate(x1) * rd_end;
  CHECK((body_end - expected).norm() < (is_double<Real> ? Real(1e-6) : Real(1e-2)) * std::max(Real(1), expected.norm()));
  // With three knots no side has more than two: derivative_knots = 2 is the same curve.
  const minimum_jerk_interpolant<Real> three2({t0, t1, t2}, {a, b, c}, {.derivative_knots = 2});
  for (Real v : {Real(0.7), Real(1.3), Real(2.0)}) CHECK(distance(three(v), three2(v)) < tol);
}

TEST_CASE_TEMPLATE("minimum_jerk_interpolant: golden values from an independent SciPy / NumPy construction", Real, float, double) {
  const Real tol = is_double<Real> ? Real(1e-12) : Real(1e-4);
  Real worst_value = 0, worst_velocity = 0, worst_acceleration = 0;
  for (const auto& c : golden::jerk_cases) {
    CAPTURE(c.name);
    std::vector<Real> t;
    std::vector<quaternion<Real>> q;
    for (std::size_t i = 0; i < c.knots; ++i) {
      t.push_back(Real(c.t[i]));
      q.push_back(from_wxyz<Real>(c.q + 4 * i));
    }
    const minimum_jerk_interpolant<Real> f(t, q, {.derivative_knots = c.derivative_knots});
    for (std::size_t k = 0; k < c.count; ++k) {
      const Real v = Real(c.points[k]);
      CAPTURE(v);
      const vector3<Real> w = from_xyz<Real>(c.velocity + 3 * k), a = from_xyz<Real>(c.acceleration + 3 * k);
      const Real e_value = distance(f(v), from_wxyz<Real>(c.value + 4 * k));
      const Real e_velocity = (f.angular_velocity(v) - w).norm() / std::max(Real(1), w.norm());
      const Real e_acceleration = (f.angular_acceleration(v) - a).norm() / std::max(Real(1), a.norm());
      CHECK(e_value < tol);
      CHECK(e_velocity < tol);
      CHECK(e_acceleration < tol * 10);
      worst_value = std::max(worst_value, e_value);
      worst_velocity = std::max(worst_velocity, e_velocity);
      worst_acceleration = std::max(worst_acceleration, e_acceleration);
    }
  }
  MESSAGE("largest differences from the SciPy construction: value " << worst_value << ", velocity " << worst_velocity
                                                                      << ", acceleration " << worst_acceleration);
}
