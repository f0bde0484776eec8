// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <gapless/interp/cubic_spline.hpp>
#include <gapless/interp/quintic_hermite.hpp>
#include <gapless/interp/quintic_spline.hpp>

#include "golden/interp_spline_golden.hpp"
#include "golden/quintic_hermite_golden.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

using gapless::interp::clamped;
using gapless::interp::cubic_spline;
using gapless::interp::derivative;
using gapless::interp::endpoint_state;
using gapless::interp::minimum_jerk;
using gapless::interp::natural;
using gapless::interp::not_a_knot;
using gapless::interp::quintic_hermite;
using gapless::interp::quintic_spline;
using gapless::interp::second_derivative;

namespace {

template <class Real>
constexpr Real eps = std::numeric_limits<Real>::epsilon();

// Non-uniform knots, like a marker channel with a few dropped frames.
template <class Real>
std::vector<Real> uneven_knots() {
  return {Real(-1.0), Real(-0.35), Real(0.2), Real(1.4), Real(1.9), Real(2.05), Real(3.3), Real(4.0), Real(5.2), Real(5.6)};
}

template <class Real, class F>
std::vector<Real> sample(const std::vector<Real>& t, F f) {
  std::vector<Real> x;
  for (Real v : t) x.push_back(f(v));
  return x;
}

template <class Real>
std::vector<Real> wiggly_values(const std::vector<Real>& t) {
  return sample(t, [](Real v) { return std::sin(Real(1.3) * v) + Real(0.25) * v * v - Real(0.5); });
}

// Points inside each piece and a little outside the knots.
template <class Real>
std::vector<Real> probe_points(std::span<const Real> t) {
  std::vector<Real> p;
  const Real span = t.back() - t.front();
  p.push_back(t.front() - Real(0.1) * span);
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    for (Real u : {Real(0.13), Real(0.5), Real(0.91)}) p.push_back(t[i] + u * (t[i + 1] - t[i]));
  p.push_back(t.back() + Real(0.1) * span);
  return p;
}

template <class Real>
std::vector<typename cubic_spline<Real>::boundary_condition> every_cubic_boundary(Real left, Real right) {
  return {not_a_knot{}, natural{}, clamped<Real>{left, right}, second_derivative<Real>{left, right}};
}

template <class Real>
std::string boundary_name(const typename cubic_spline<Real>::boundary_condition& bc) {
  static const char* names[] = {"not_a_knot", "natural", "clamped", "second_derivative"};
  return names[bc.index()];
}

// Derivatives 0 … 5 of piece p of a quintic_spline at offset s from its left breakpoint.
template <class Real>
Real piece_derivative(const quintic_spline<Real>& q, std::size_t piece, Real s, int order) {
  const auto c = q.coefficients().subspan(piece * 6, 6);
  Real sum = 0;
  for (int r = 5; r >= order; --r) {
    Real falling = 1;
    for (int j = 0; j < order; ++j) falling *= Real(r - j);
    sum = sum * s + falling * c[static_cast<std::size_t>(r)];
  }
  return sum;
}

// Largest |a − b| over the entries, relative to the largest |b| (for the Boost golden values).
template <class Real>
double worst_relative(std::span<const Real> got, const double* want, std::size_t count) {
  double scale = 0, worst = 0;
  for (std::size_t i = 0; i < count; ++i) scale = std::max(scale, std::fabs(want[i]));
  for (std::size_t i = 0; i < count; ++i)
    worst = std::max(worst, std::fabs(static_cast<double>(got[i]) - want[i]) / scale);
  return worst;
}

} // namespace

TEST_CASE_TEMPLATE("splines: concepts", Real, float, double) {
  static_assert(gapless::interp::buildable_interpolant<cubic_spline<Real>>);
  static_assert(gapless::interp::buildable_interpolant<quintic_spline<Real>>);
  static_assert(gapless::interp::interpolant<quintic_hermite<Real>>);
  static_assert(!gapless::interp::buildable_interpolant<quintic_hermite<Real>>);
  static_assert(cubic_spline<Real>::minimum_points == 2);
  static_assert(cubic_spline<Real>::support_radius == 32);
  static_assert(quintic_spline<Real>::minimum_points == 6);
  CHECK(std::string(cubic_spline<Real>::name) == "cubic spline");
  CHECK(std::string(quintic_spline<Real>::name) == "quintic spline");
}

TEST_CASE_TEMPLATE("cubic_spline: exact at the knots, every boundary", Real, float, double) {
  const auto t = uneven_knots<Real>();
  const auto x = wiggly_values(t);
  for (const auto& bc : every_cubic_boundary<Real>(Real(0.3), Real(-0.7))) {
    CAPTURE(boundary_name<Real>(bc));
    const cubic_spline<Real> s(t, x, {.boundary = bc});
    REQUIRE(s.knots().size() == t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      CHECK(s(t[i]) == x[i]);
      CHECK(s.values()[i] == x[i]);
      CHECK(s.knots()[i] == t[i]);
    }
  }
}

TEST_CASE_TEMPLATE("cubic_spline: straight lines are reproduced with every boundary", Real, float, double) {
  const Real slope = Real(-1.75), offset = Real(3.5);
  const auto line = [&](Real v) { return offset + slope * v; };
  for (std::size_t n : {2u, 3u, 4u, 10u}) {
    auto t = uneven_knots<Real>();
    t.resize(n);
    const auto x = sample(t, line);
    const std::vector<typename cubic_spline<Real>::boundary_condition> boundaries = {
        not_a_knot{}, natural{}, clamped<Real>{slope, slope}, second_derivative<Real>{0, 0}};
    for (const auto& bc : boundaries) {
      CAPTURE(n);
      CAPTURE(boundary_name<Real>(bc));
      const cubic_spline<Real> s(t, x, {.boundary = bc});
      for (Real v : probe_points<Real>(t)) {
        const Real tolerance = Real(64) * eps<Real> * (std::fabs(offset) + std::fabs(slope * v) + 1);
        CHECK(std::fabs(s(v) - line(v)) <= tolerance);
        CHECK(std::fabs(s.prime(v) - slope) <= Real(256) * eps<Real> * std::fabs(slope) * Real(n));
        CHECK(std::fabs(s.double_prime(v)) <= Real(1024) * eps<Real> * std::fabs(slope) * Real(n));
      }
    }
  }
}

TEST_CASE_TEMPLATE("cubic_spline: cubics are reproduced by not-a-knot, clamped and second_derivative", Real, float,
                   double) {
  const auto cubic = [](Real v) { return Real(0.4) + v * (Real(-1.1) + v * (Real(0.6) + v * Real(-0.15))); };
  const auto cubic_prime = [](Real v) { return Real(-1.1) + v * (Real(1.2) + v * Real(-0.45)); };
  const auto cubic_double_prime = [](Real v) { return Real(1.2) - Real(0.9) * v; };
  const auto t = uneven_knots<Real>();
  const auto x = sample(t, cubic);
  const std::vector<typename cubic_spline<Real>::boundary_condition> boundaries = {
      not_a_knot{}, clamped<Real>{cubic_prime(t.front()), cubic_prime(t.back())},
      second_derivative<Real>{cubic_double_prime(t.front()), cubic_double_prime(t.back())}};
  const Real tolerance = Real(2000) * eps<Real>;
  for (const auto& bc : boundaries) {
    CAPTURE(boundary_name<Real>(bc));
    const cubic_spline<Real> s(t, x, {.boundary = bc});
    for (Real v : probe_points<Real>(t)) {
      CAPTURE(v);
      CHECK(std::fabs(s(v) - cubic(v)) <= tolerance * (1 + std::fabs(cubic(v))));
      CHECK(std::fabs(s.prime(v) - cubic_prime(v)) <= tolerance * (1 + std::fabs(cubic_prime(v))));
      CHECK(std::fabs(s.double_prime(v) - cubic_double_prime(v)) <= tolerance * (1 + std::fabs(cubic_double_prime(v))));
    }
  }
  // Not-a-knot also needs only 4 knots for it: a single cubic.
  const std::vector<Real> t4(t.begin(), t.begin() + 4);
  const cubic_spline<Real> s4(t4, sample(t4, cubic));
  for (Real v : probe_points<Real>(t4)) CHECK(std::fabs(s4(v) - cubic(v)) <= tolerance * (1 + std::fabs(cubic(v))));
  // The natural spline cannot: its ends are straight.
  const cubic_spline<Real> loose(t, x, {.boundary = natural{}});
  CHECK(std::fabs(loose.double_prime(t.front())) <= tolerance);
  CHECK(std::fabs(loose(Real(-0.7)) - cubic(Real(-0.7))) > Real(1e-3));
}

TEST_CASE_TEMPLATE("cubic_spline: end conditions hold", Real, float, double) {
  const auto t = uneven_knots<Real>();
  const auto x = wiggly_values(t);
  const Real a = Real(0.3), b = Real(-0.7);
  const Real tolerance = Real(500) * eps<Real>;
  const cubic_spline<Real> nat(t, x, {.boundary = natural{}});
  CHECK(std::fabs(nat.double_prime(t.front())) <= tolerance * 10);
  CHECK(std::fabs(nat.double_prime(t.back())) <= tolerance * 10);
  const cubic_spline<Real> cl(t, x, {.boundary = clamped<Real>{a, b}});
  CHECK(cl.prime(t.front()) == a);
  CHECK(cl.prime(t.back()) == b);
  CHECK(cl.slopes().front() == a);
  const cubic_spline<Real> sd(t, x, {.boundary = second_derivative<Real>{a, b}});
  CHECK(std::fabs(sd.double_prime(t.front()) - a) <= tolerance * 10);
  CHECK(std::fabs(sd.double_prime(t.back()) - b) <= tolerance * 10);

  // Not-a-knot: the third derivative does not jump at t[1] and t[n-2]; it does elsewhere.
  const cubic_spline<Real> nak(t, x);
  const auto third_jump = [&](std::size_t i) {
    // s'' is linear on each piece, so a difference quotient inside a piece is its s''' exactly
    // up to rounding.
    const Real hl = t[i] - t[i - 1], hr = t[i + 1] - t[i];
    const Real left = (nak.double_prime(t[i] - Real(0.25) * hl) - nak.double_prime(t[i] - Real(0.75) * hl)) / (Real(0.5) * hl);
    const Real right = (nak.double_prime(t[i] + Real(0.75) * hr) - nak.double_prime(t[i] + Real(0.25) * hr)) / (Real(0.5) * hr);
    return std::fabs(left - right) / (std::fabs(left) + std::fabs(right));
  };
  const Real jump_tolerance = std::is_same_v<Real, float> ? Real(2e-3) : Real(1e-10);
  CHECK(third_jump(1) <= jump_tolerance);
  CHECK(third_jump(t.size() - 2) <= jump_tolerance);
  CHECK(third_jump(3) > Real(1e-2));
}

TEST_CASE_TEMPLATE("cubic_spline: C2 at the interior knots", Real, float, double) {
  const auto t = uneven_knots<Real>();
  const auto x = wiggly_values(t);
  for (const auto& bc : every_cubic_boundary<Real>(Real(0.3), Real(-0.7))) {
    CAPTURE(boundary_name<Real>(bc));
    const cubic_spline<Real> s(t, x, {.boundary = bc});
    for (std::size_t i = 1; i + 1 < t.size(); ++i) {
      CAPTURE(i);
      const Real hl = t[i] - t[i - 1], hr = t[i + 1] - t[i];
      // Left limits from piece i−1, right limits from piece i (cubic, quadratic and linear
      // functions extrapolated to the knot from inside their pieces).
      const Real before = t[i] - Real(0.5) * hl, after = t[i] + Real(0.5) * hr;
      const Real third_left = (s.double_prime(before) - s.double_prime(t[i - 1] + Real(0.25) * hl)) / (Real(0.25) * hl);
      const Real third_right = (s.double_prime(t[i] + Real(0.75) * hr) - s.double_prime(after)) / (Real(0.25) * hr);
      const Real second_left = s.double_prime(before) + Real(0.5) * hl * third_left;
      const Real second_right = s.double_prime(after) - Real(0.5) * hr * third_right;
      CHECK(std::fabs(second_left - second_right) <= Real(2e3) * eps<Real> * (1 + std::fabs(second_right)));
      const Real slope_left = s.prime(before) + Real(0.5) * hl * s.double_prime(before) + Real(0.125) * hl * hl * third_left;
      CHECK(std::fabs(slope_left - s.slopes()[i]) <= Real(2e3) * eps<Real> * (1 + std::fabs(s.slopes()[i])));
    }
  }
}

TEST_CASE_TEMPLATE("splines: prime and double_prime agree with finite differences", Real, float, double) {
  const auto t = uneven_knots<Real>();
  const auto x = wiggly_values(t);
  const cubic_spline<Real> cubic(t, x);
  const quintic_spline<Real> quintic(t, x);
  const quintic_spline<Real> quintic_natural(t, x, {.ends = natural{}});
  const Real h = std::is_same_v<Real, float> ? Real(2e-3) : Real(1e-5);
  const Real tolerance = std::is_same_v<Real, float> ? Real(2e-2) : Real(1e-7);
  const auto check = [&](const auto& f) {
    for (Real v : probe_points<Real>(t)) {
      CAPTURE(v);
      const Real fd1 = (f(v + h) - f(v - h)) / (Real(2) * h);
      const Real fd2 = (f.prime(v + h) - f.prime(v - h)) / (Real(2) * h);
      CHECK(std::fabs(f.prime(v) - fd1) <= tolerance * (1 + std::fabs(fd1)));
      CHECK(std::fabs(f.double_prime(v) - fd2) <= tolerance * (1 + std::fabs(fd2)));
    }
  };
  check(cubic);
  check(quintic);
  check(quintic_natural);
  const auto v = sample(t, [](Real s) { return std::cos(s); });
  const auto a = sample(t, [](Real s) { return -std::sin(s); });
  check(quintic_hermite<Real>(t, x, v, a));
}

TEST_CASE_TEMPLATE("splines: batch evaluation equals pointwise evaluation", Real, float, double) {
  const auto t = uneven_knots<Real>();
  const auto x = wiggly_values(t);
  auto points = probe_points<Real>(t);
  points.insert(points.end(), t.begin(), t.end());
  std::sort(points.begin(), points.end());
  std::vector<Real> out(points.size());
  const auto check = [&](const auto& f) {
    for (derivative d : {derivative::value, derivative::first, derivative::second}) {
      f.evaluate(points, out, d);
      for (std::size_t k = 0; k < points.size(); ++k) {
        CAPTURE(points[k]);
        const Real one = d == derivative::value ? f(points[k]) : d == derivative::first ? f.prime(points[k]) : f.double_prime(points[k]);
        CHECK(out[k] == one);
      }
    }
  };
  for (const auto& bc : every_cubic_boundary<Real>(Real(0.3), Real(-0.7))) check(cubic_spline<Real>(t, x, {.boundary = bc}));
  check(quintic_spline<Real>(t, x));
  check(quintic_spline<Real>(t, x, {.ends = natural{}}));
  check(quintic_hermite<Real>(t, x, x, x));
}

TEST_CASE_TEMPLATE("cubic_spline: 2 and 3 points behave as MATLAB spline and SciPy CubicSpline", Real, float, double) {
  const Real tolerance = Real(64) * eps<Real>;
  const std::vector<Real> t2 = {Real(1), Real(3)}, x2 = {Real(2), Real(-1)};
  for (const auto& bc : std::vector<typename cubic_spline<Real>::boundary_condition>{not_a_knot{}, natural{}}) {
    const cubic_spline<Real> line(t2, x2, {.boundary = bc});
    CHECK(line.slopes()[0] == Real(-1.5));
    CHECK(line.slopes()[1] == Real(-1.5));
    CHECK(line(Real(2)) == Real(0.5));
    CHECK(line(Real(5)) == Real(-4));
    CHECK(line.double_prime(Real(1.7)) == Real(0));
  }
  const cubic_spline<Real> hermite(t2, x2, {.boundary = clamped<Real>{Real(1), Real(0)}});
  CHECK(hermite.prime(Real(1)) == Real(1));
  CHECK(hermite.prime(Real(3)) == Real(0));
  // The cubic Hermite piece at its middle: (x0 + x1)/2 + h·(m0 − m1)/8 = 0.5 + 2·1/8.
  CHECK(std::fabs(hermite(Real(2)) - Real(0.75)) <= tolerance);

  // Three points, not-a-knot: the parabola through them, everywhere (also outside).
  const std::vector<Real> t3 = {Real(0), Real(1.5), Real(2.25)}, x3 = {Real(1), Real(3), Real(2.5)};
  const auto parabola = [&](Real v) {
    // Lagrange form.
    return x3[0] * (v - t3[1]) * (v - t3[2]) / ((t3[0] - t3[1]) * (t3[0] - t3[2])) +
           x3[1] * (v - t3[0]) * (v - t3[2]) / ((t3[1] - t3[0]) * (t3[1] - t3[2])) +
           x3[2] * (v - t3[0]) * (v - t3[1]) / ((t3[2] - t3[0]) * (t3[2] - t3[1]));
  };
  const Real curvature = Real(2) * (x3[0] / ((t3[0] - t3[1]) * (t3[0] - t3[2])) + x3[1] / ((t3[1] - t3[0]) * (t3[1] - t3[2])) +
                                    x3[2] / ((t3[2] - t3[0]) * (t3[2] - t3[1])));
  const cubic_spline<Real> p(t3, x3);
  for (Real v : probe_points<Real>(t3)) {
    CAPTURE(v);
    CHECK(std::fabs(p(v) - parabola(v)) <= Real(16) * tolerance * (1 + std::fabs(parabola(v))));
    CHECK(std::fabs(p.double_prime(v) - curvature) <= Real(16) * tolerance * std::fabs(curvature));
  }
  // Three points, natural: straight ends, and not the parabola.
  const cubic_spline<Real> n3(t3, x3, {.boundary = natural{}});
  CHECK(std::fabs(n3.double_prime(t3[0])) <= Real(16) * tolerance);
  CHECK(std::fabs(n3.double_prime(t3[2])) <= Real(16) * tolerance);
  CHECK(std::fabs(n3(Real(0.75)) - parabola(Real(0.75))) > Real(1e-2));
}

TEST_CASE_TEMPLATE("splines: golden values from SciPy 1.10", Real, float, double) {
  namespace golden = gapless_golden::interp_spline;
  constexpr bool is_float = std::is_same_v<Real, float>;
  // Relative tolerances, inside [t₀, tₙ₋₁] and outside it, against the largest reference
  // magnitude of the case and derivative, floored at the derivative's natural size
  // max|x| / (tₙ₋₁ − t₀)^order (a line's second derivatives are all zero). In double everything
  // agrees to 1e-12, except extrapolation of the natural quintic spline: its end quintics are
  // fixed by s''' = s'''' = 0 and a fifth-degree coefficient known to ~1e-12 relative only, so
  // 20 % of the span outside the data SciPy itself is ~1e-11 off the exact (rational
  // arithmetic) solution, as are we. In float the quintic loses more digits.
  const auto tolerance = [&](const golden::spline_case& c, bool inside) {
    const bool natural_quintic = c.degree == 5 && c.end == golden::boundary::natural;
    if (!is_float) return natural_quintic && !inside ? 1e-10 : 1e-12;
    if (c.degree == 3) return inside ? 1e-5 : 1e-4;
    if (!natural_quintic) return inside ? 5e-5 : 2e-3;
    return inside ? 1e-3 : 5e-2;
  };
  double worst[2][3] = {{0, 0, 0}, {0, 0, 0}};
  for (const auto& c : golden::cases) {
    CAPTURE(std::string(c.name));
    const std::vector<Real> t(c.t, c.t + c.knots), x(c.x, c.x + c.knots);
    const std::vector<Real> points(c.points, c.points + c.count);
    for (std::size_t k = 0; k < c.count; ++k) REQUIRE(static_cast<double>(points[k]) == c.points[k]);
    double largest_value = 0;
    for (std::size_t i = 0; i < c.knots; ++i) largest_value = std::max(largest_value, std::fabs(c.x[i]));
    const double span = c.t[c.knots - 1] - c.t[0];
    std::vector<Real> out(c.count);
    const double* want[3] = {c.value, c.first, c.second};
    const auto compare = [&](const auto& f) {
      for (int d = 0; d < 3; ++d) {
        CAPTURE(d);
        f.evaluate(points, out, static_cast<derivative>(d));
        double scale = largest_value / std::pow(span, d);
        for (std::size_t k = 0; k < c.count; ++k) scale = std::max(scale, std::fabs(want[d][k]));
        for (std::size_t k = 0; k < c.count; ++k) {
          const bool inside = c.points[k] >= c.t[0] && c.points[k] <= c.t[c.knots - 1];
          const double error = std::fabs(static_cast<double>(out[k]) - want[d][k]) / scale;
          CAPTURE(c.points[k]);
          CHECK(error <= tolerance(c, inside));
          double& w = worst[inside ? 0 : 1][d];
          w = std::max(w, error);
        }
      }
    };
    const Real left = static_cast<Real>(c.left), right = static_cast<Real>(c.right);
    if (c.degree == 3) {
      typename cubic_spline<Real>::boundary_condition bc = not_a_knot{};
      switch (c.end) {
      case golden::boundary::not_a_knot: bc = not_a_knot{}; break;
      case golden::boundary::natural: bc = natural{}; break;
      case golden::boundary::clamped: bc = clamped<Real>{left, right}; break;
      case golden::boundary::second_derivative: bc = second_derivative<Real>{left, right}; break;
      }
      compare(cubic_spline<Real>(t, x, {.boundary = bc}));
    } else {
      REQUIRE(c.degree == 5);
      typename quintic_spline<Real>::end_condition ends = not_a_knot{};
      if (c.end == golden::boundary::natural) ends = natural{};
      compare(quintic_spline<Real>(t, x, {.ends = ends}));
    }
  }
  MESSAGE("worst relative error vs SciPy inside the knots: value " << worst[0][0] << ", first " << worst[0][1]
          << ", second " << worst[0][2] << "; outside: value " << worst[1][0] << ", first " << worst[1][1]
          << ", second " << worst[1][2]);
}

TEST_CASE_TEMPLATE("quintic_spline: exact at knots, reproduces quintics, C4 at the breakpoints", Real, float, double) {
  const auto t = uneven_knots<Real>();
  const auto x = wiggly_values(t);
  const quintic_spline<Real> q(t, x);
  const quintic_spline<Real> qn(t, x, {.ends = natural{}});
  const Real tolerance = Real(2000) * eps<Real>;
  for (std::size_t i = 0; i < t.size(); ++i) {
    CHECK(std::fabs(q(t[i]) - x[i]) <= tolerance * (1 + std::fabs(x[i])));
    CHECK(std::fabs(qn(t[i]) - x[i]) <= tolerance * (1 + std::fabs(x[i])));
  }
  // Breakpoint knots are exact; not-a-knot drops t[1], t[2], t[n-3], t[n-2] as breakpoints.
  CHECK(q.breakpoints().size() == t.size() - 4);
  CHECK(qn.breakpoints().size() == t.size());
  for (Real b : q.breakpoints()) {
    const auto i = static_cast<std::size_t>(std::find(t.begin(), t.end(), b) - t.begin());
    REQUIRE(i < t.size());
    CHECK(q(b) == x[i]);
  }

  // C⁴: derivatives 0 … 4 of the left piece at its right end equal the right piece's.
  for (const quintic_spline<Real>* s : {&q, &qn}) {
    const auto b = s->breakpoints();
    Real jump5 = 0;
    for (std::size_t p = 1; p + 1 < b.size(); ++p) {
      for (int order = 0; order <= 5; ++order) {
        const Real left = piece_derivative(*s, p - 1, b[p] - b[p - 1], order);
        const Real right = piece_derivative(*s, p, Real(0), order);
        CAPTURE(p);
        CAPTURE(order);
        if (order <= 4)
          CHECK(std::fabs(left - right) <= Real(20) * tolerance * (1 + std::fabs(right)));
        else
          jump5 = std::max(jump5, std::fabs(left - right));
      }
    }
    CHECK(jump5 > Real(1e-2)); // the fifth derivative does jump: the spline is not one polynomial
  }
  // Natural end conditions: s''' = s'''' = 0 at both ends.
  const auto nb = qn.breakpoints();
  const std::size_t last = nb.size() - 2;
  for (int order : {3, 4}) {
    CHECK(std::fabs(piece_derivative(qn, 0, Real(0), order)) <= Real(100) * tolerance);
    CHECK(std::fabs(piece_derivative(qn, last, nb[last + 1] - nb[last], order)) <= Real(1000) * tolerance);
  }

  const auto quintic = [](Real v) {
    return Real(0.5) + v * (Real(-0.8) + v * (Real(0.3) + v * (Real(0.2) + v * (Real(-0.07) + v * Real(0.006)))));
  };
  const auto quintic_prime = [](Real v) {
    return Real(-0.8) + v * (Real(0.6) + v * (Real(0.6) + v * (Real(-0.28) + v * Real(0.03))));
  };
  const auto quintic_double_prime = [](Real v) { return Real(0.6) + v * (Real(1.2) + v * (Real(-0.84) + v * Real(0.12))); };
  const Real reproduce = std::is_same_v<Real, float> ? Real(5e-4) : Real(1e-11);
  for (std::size_t n : {6u, 7u, 10u}) {
    std::vector<Real> tn(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n));
    const quintic_spline<Real> exact(tn, sample(tn, quintic));
    for (Real v : probe_points<Real>(tn)) {
      CAPTURE(n);
      CAPTURE(v);
      CHECK(std::fabs(exact(v) - quintic(v)) <= reproduce * (1 + std::fabs(quintic(v))));
      CHECK(std::fabs(exact.prime(v) - quintic_prime(v)) <= reproduce * (1 + std::fabs(quintic_prime(v))));
      CHECK(std::fabs(exact.double_prime(v) - quintic_double_prime(v)) <=
            reproduce * (1 + std::fabs(quintic_double_prime(v))));
    }
  }
  // The natural quintic spline reproduces quadratics (its ends have s''' = 0).
  const auto quadratic = [](Real v) { return Real(1.5) - Real(0.4) * v + Real(0.35) * v * v; };
  const quintic_spline<Real> quad(t, sample(t, quadratic), {.ends = natural{}});
  for (Real v : probe_points<Real>(t)) CHECK(std::fabs(quad(v) - quadratic(v)) <= reproduce * (1 + std::fabs(quadratic(v))));
}

TEST_CASE_TEMPLATE("quintic_hermite: meets values and derivatives, reproduces quintics, matches Boost", Real, float,
                   double) {
  const auto t = uneven_knots<Real>();
  const auto f = [](Real v) { return Real(0.2) + v * (Real(1.1) + v * (Real(-0.5) + v * (Real(0.15) + v * (Real(0.02) - v * Real(0.004))))); };
  const auto fp = [](Real v) { return Real(1.1) + v * (Real(-1.0) + v * (Real(0.45) + v * (Real(0.08) - v * Real(0.02)))); };
  const auto fpp = [](Real v) { return Real(-1.0) + v * (Real(0.9) + v * (Real(0.24) - v * Real(0.08))); };
  const quintic_hermite<Real> q(t, sample(t, f), sample(t, fp), sample(t, fpp));
  for (std::size_t i = 0; i < t.size(); ++i) {
    CHECK(q(t[i]) == f(t[i]));
    CHECK(q.prime(t[i]) == fp(t[i]));
    CHECK(q.double_prime(t[i]) == fpp(t[i]));
  }
  for (Real v : probe_points<Real>(t)) {
    CAPTURE(v);
    // Extrapolation 10 % of the span beyond the end piece (u ≈ 2.6, u⁵ ≈ 120) costs float digits.
    const bool inside = v >= t.front() && v <= t.back();
    const Real tolerance = std::is_same_v<Real, float> ? Real(inside ? 2e-4 : 2e-2) : Real(1e-12);
    CHECK(std::fabs(q(v) - f(v)) <= tolerance * (1 + std::fabs(f(v))));
    CHECK(std::fabs(q.prime(v) - fp(v)) <= tolerance * (1 + std::fabs(fp(v))));
    CHECK(std::fabs(q.double_prime(v) - fpp(v)) <= tolerance * (1 + std::fabs(fpp(v))));
  }

  namespace golden = gapless_golden::quintic_hermite;
  const auto to = [](std::span<const double> v) { return std::vector<Real>(v.begin(), v.end()); };
  const quintic_hermite<Real> boost_case(to(golden::t), to(golden::x), to(golden::dxdt), to(golden::d2xdt2));
  const auto points = to(golden::points);
  std::vector<Real> out(points.size());
  const double* want[3] = {golden::value, golden::first, golden::second};
  const double golden_tolerance = std::is_same_v<Real, float> ? 1e-5 : 1e-13;
  for (int d = 0; d < 3; ++d) {
    boost_case.evaluate(points, out, static_cast<derivative>(d));
    const double error = worst_relative<Real>(out, want[d], points.size());
    CAPTURE(d);
    CHECK(error <= golden_tolerance);
    MESSAGE("worst relative error vs Boost quintic_hermite, derivative " << d << ": " << error);
  }
}

TEST_CASE_TEMPLATE("minimum_jerk: end states met exactly, the classic 10s³ − 15s⁴ + 6s⁵ profile", Real, float, double) {
  const Real t0 = Real(0.5), t1 = Real(1.3), x0 = Real(120), x1 = Real(-40);
  const auto rest = minimum_jerk<Real>(t0, t1, {x0, 0, 0}, {x1, 0, 0});
  CHECK(rest(t0) == x0);
  CHECK(rest(t1) == x1);
  CHECK(rest.prime(t0) == 0);
  CHECK(rest.prime(t1) == 0);
  CHECK(rest.double_prime(t0) == 0);
  CHECK(rest.double_prime(t1) == 0);
  const Real duration = t1 - t0;
  const Real tolerance = Real(64) * eps<Real>;
  for (int k = 0; k <= 40; ++k) {
    const Real s = Real(k) / Real(40);
    const Real v = t0 + s * duration;
    const Real shape = s * s * s * (Real(10) + s * (Real(-15) + s * Real(6)));
    const Real speed = Real(30) * s * s * (Real(1) - s) * (Real(1) - s) / duration;
    const Real acceleration = Real(60) * s * (Real(1) + s * (Real(-3) + s * Real(2))) / (duration * duration);
    CAPTURE(s);
    CHECK(std::fabs(rest(v) - (x0 + (x1 - x0) * shape)) <= tolerance * std::fabs(x1 - x0));
    CHECK(std::fabs(rest.prime(v) - (x1 - x0) * speed) <= tolerance * std::fabs(x1 - x0) / duration * 4);
    CHECK(std::fabs(rest.double_prime(v) - (x1 - x0) * acceleration) <=
          tolerance * std::fabs(x1 - x0) / (duration * duration) * 16);
  }
  // Peak speed 1.875·distance/duration at the middle.
  CHECK(std::fabs(rest.prime(t0 + duration / 2) - Real(1.875) * (x1 - x0) / duration) <=
        tolerance * std::fabs(x1 - x0) / duration * 4);

  // Moving ends: position, velocity and acceleration are met exactly at both ends.
  const endpoint_state<Real> start{Real(10), Real(-35), Real(400)}, end{Real(55), Real(80), Real(-250)};
  const auto moving = minimum_jerk(t0, t1, start, end);
  CHECK(moving(t0) == start.position);
  CHECK(moving.prime(t0) == start.velocity);
  CHECK(moving.double_prime(t0) == start.acceleration);
  CHECK(moving(t1) == end.position);
  CHECK(moving.prime(t1) == end.velocity);
  CHECK(moving.double_prime(t1) == end.acceleration);
  CHECK(moving.knots().size() == 2);
}

TEST_CASE_TEMPLATE("splines: bad knots name the index and the value", Real, float, double) {
  using gapless::invalid_argument;
  const std::vector<Real> repeated = {Real(0), Real(1), Real(1), Real(2), Real(3), Real(4), Real(5)};
  const std::vector<Real> x7(7, Real(1));
  CHECK_THROWS_WITH_AS(cubic_spline<Real>(repeated, x7), doctest::Contains("t[2] = 1 follows t[1] = 1"), invalid_argument);
  CHECK_THROWS_WITH_AS(quintic_spline<Real>(repeated, x7), doctest::Contains("t[2] = 1 follows t[1] = 1"),
                       invalid_argument);
  std::vector<Real> bad = x7;
  bad[4] = std::numeric_limits<Real>::quiet_NaN();
  const std::vector<Real> t7 = {Real(0), Real(1), Real(2), Real(3), Real(4), Real(5), Real(6)};
  CHECK_THROWS_WITH_AS(cubic_spline<Real>(t7, bad), doctest::Contains("x[4] = nan"), invalid_argument);
  CHECK_THROWS_WITH_AS(quintic_spline<Real>(t7, bad, {.ends = natural{}}), doctest::Contains("x[4] = nan"),
                       invalid_argument);
  CHECK_THROWS_WITH_AS(cubic_spline<Real>({Real(1)}, {Real(2)}), doctest::Contains("needs at least 2 knots, got 1"),
                       invalid_argument);
  const std::vector<Real> t5(t7.begin(), t7.begin() + 5), x5(5, Real(0));
  CHECK_THROWS_WITH_AS(quintic_spline<Real>(t5, x5), doctest::Contains("needs at least 6 knots, got 5"),
                       invalid_argument);
  CHECK_THROWS_WITH_AS(cubic_spline<Real>(t7, x5), doctest::Contains("7 knots but 5 values"), invalid_argument);

  std::vector<Real> slopes(7, Real(0)), curvatures(7, Real(0));
  slopes[3] = std::numeric_limits<Real>::infinity();
  CHECK_THROWS_WITH_AS(quintic_hermite<Real>(t7, x7, slopes, curvatures),
                       doctest::Contains("first derivative dxdt[3] = inf at t = 3"), invalid_argument);
  CHECK_THROWS_WITH_AS(quintic_hermite<Real>(t7, x7, x7, x5), doctest::Contains("7 knots but 5 entries"),
                       invalid_argument);
  CHECK_THROWS_WITH_AS(quintic_hermite<Real>(repeated, x7, x7, x7), doctest::Contains("t[2] = 1"), invalid_argument);
  CHECK_THROWS_WITH_AS(minimum_jerk<Real>(Real(2), Real(1), {}, {}), doctest::Contains("t[1] = 1 follows t[0] = 2"),
                       invalid_argument);
}
