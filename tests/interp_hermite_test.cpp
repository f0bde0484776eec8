// SPDX-License-Identifier: MIT
// The Hermite family of gapless::interp: linear, pchip, akima, makima, catmull_rom and
// catmull_rom_curve. Properties first, then golden values from SciPy / NumPy / Octave / Boost
// (tests/golden/generate_interp_hermite.py).
#include <doctest/doctest.h>

#include <gapless/interp.hpp>

#include "golden/interp_hermite_golden.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace gi = gapless::interp;
namespace golden = gapless::golden::interp_hermite;

namespace {

static_assert(gi::buildable_interpolant<gi::linear<float>> && gi::buildable_interpolant<gi::linear<double>>);
static_assert(gi::buildable_interpolant<gi::pchip<float>> && gi::buildable_interpolant<gi::pchip<double>>);
static_assert(gi::buildable_interpolant<gi::akima<float>> && gi::buildable_interpolant<gi::akima<double>>);
static_assert(gi::buildable_interpolant<gi::makima<float>> && gi::buildable_interpolant<gi::makima<double>>);
static_assert(gi::buildable_interpolant<gi::catmull_rom<float>> &&
              gi::buildable_interpolant<gi::catmull_rom<double>>);
static_assert(gi::pchip<>::support_radius == 2 && gi::akima<>::support_radius == 3 &&
              gi::makima<>::support_radius == 3 && gi::catmull_rom<>::support_radius == 2);

/// Per-type tolerances.
template <class Real>
struct tolerance;
template <>
struct tolerance<double> {
  static constexpr double golden = 1e-12;       // against the references, relative to the array's largest entry
  static constexpr double first_difference = 1e-7;  // derivative vs central difference, relative to scale
  static constexpr double second_difference = 1e-5;
  static constexpr double step = 1e-4;          // finite-difference step, relative to the piece width
};
template <>
struct tolerance<float> {
  static constexpr double golden = 1e-5;
  static constexpr double first_difference = 2e-3;
  static constexpr double second_difference = 3e-2;
  static constexpr double step = 2e-2;
};

template <class Real>
constexpr Real epsilon = std::numeric_limits<Real>::epsilon();

template <class Real>
std::vector<Real> to_real(std::span<const double> v) {
  std::vector<Real> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), [](double d) { return static_cast<Real>(d); });
  return out;
}

/// Non-uniform knots with wiggly data: the battery every interpolant runs.
template <class Real>
std::vector<Real> sample_knots() {
  return {Real(0), Real(0.4), Real(1.1), Real(1.5), Real(2.75), Real(3), Real(4.2), Real(5), Real(6.5)};
}
template <class Real>
std::vector<Real> sample_values() {
  return {Real(1), Real(1.8), Real(0.2), Real(-0.6), Real(0.9), Real(2.5), Real(2.4), Real(-1.2), Real(0.3)};
}

/// Calls visit(std::type_identity<F>{}) for every 1-D interpolant of this header family.
template <class Real, class Visitor>
void for_each_interpolant(Visitor&& visit) {
  visit(std::type_identity<gi::linear<Real>>{});
  visit(std::type_identity<gi::pchip<Real>>{});
  visit(std::type_identity<gi::akima<Real>>{});
  visit(std::type_identity<gi::makima<Real>>{});
  visit(std::type_identity<gi::catmull_rom<Real>>{});
}

template <class F>
constexpr bool is_cubic = !std::is_same_v<F, gi::linear<typename F::value_type>>;

/// Largest |v| in an array (the scale golden comparisons are relative to).
double largest(std::span<const double> v) {
  double m = 0;
  for (double d : v) m = std::max(m, std::abs(d));
  return m;
}

/// Checks got[k] against want[k] within tol · max(max|want|, floor).
template <class Real>
void check_against(std::span<const Real> got, std::span<const double> want, double tol, const char* what,
                   double floor = 1e-300) {
  REQUIRE(got.size() == want.size());
  const double bound = tol * std::max(largest(want), floor);
  double worst = 0;
  std::size_t worst_index = 0;
  for (std::size_t k = 0; k < got.size(); ++k) {
    const double error = std::abs(double(got[k]) - want[k]);
    if (error > worst) {
      worst = error;
      worst_index = k;
    }
  }
  INFO(std::string(what) << ": worst error " << worst << " at sample " << worst_index << " (bound " << bound << ")");
  CHECK(worst <= bound);
}

template <class F>
std::vector<typename F::value_type> evaluate_all(const F& f, std::span<const typename F::value_type> points,
                                                 gi::derivative d) {
  std::vector<typename F::value_type> out(points.size());
  f.evaluate(points, out, d);
  return out;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Properties

TEST_CASE_TEMPLATE("hermite family: values at the knots are the data, bit for bit", Real, float, double) {
  for_each_interpolant<Real>([](auto tag) {
    using F = typename decltype(tag)::type;
    INFO(std::string(F::name));
    const auto t = sample_knots<Real>();
    const auto x = sample_values<Real>();
    const F f(t, x);
    for (std::size_t i = 0; i < t.size(); ++i) CHECK(f(t[i]) == x[i]);
    CHECK(std::equal(f.knots().begin(), f.knots().end(), t.begin(), t.end()));
    CHECK(std::equal(f.values().begin(), f.values().end(), x.begin(), x.end()));
    const auto at_knots = evaluate_all(f, std::span<const Real>(t), gi::derivative::value);
    CHECK(at_knots == x);
  });
}

TEST_CASE_TEMPLATE("hermite family: straight lines are reproduced on non-uniform knots", Real, float, double) {
  for_each_interpolant<Real>([](auto tag) {
    using F = typename decltype(tag)::type;
    INFO(std::string(F::name));
    const Real a = Real(-1.25), b = Real(0.75);
    const auto t = sample_knots<Real>();
    std::vector<Real> x;
    for (Real v : t) x.push_back(a + b * v);
    const F f(t, x);
    const Real scale = Real(8);
    // Inside, and outside (the end pieces are extended).
    for (Real v = Real(-1); v <= Real(7.5); v += Real(0.0625)) {
      CAPTURE(v);
      CHECK(std::abs(f(v) - (a + b * v)) <= Real(64) * epsilon<Real> * scale);
      CHECK(std::abs(f.prime(v) - b) <= Real(64) * epsilon<Real> * scale);
      CHECK(std::abs(f.double_prime(v)) <= Real(512) * epsilon<Real> * scale);
    }
  });
}

TEST_CASE_TEMPLATE("hermite family: constant data give exactly that constant", Real, float, double) {
  for_each_interpolant<Real>([](auto tag) {
    using F = typename decltype(tag)::type;
    INFO(std::string(F::name));
    const auto t = sample_knots<Real>();
    const std::vector<Real> x(t.size(), Real(3.7));
    const F f(t, x);
    for (Real v = Real(-1); v <= Real(7.5); v += Real(0.1)) {
      CHECK(f(v) == Real(3.7));
      CHECK(f.prime(v) == Real(0));
    }
  });
}

TEST_CASE_TEMPLATE("hermite family: prime and double_prime agree with central differences", Real, float, double) {
  for_each_interpolant<Real>([](auto tag) {
    using F = typename decltype(tag)::type;
    INFO(std::string(F::name));
    const auto t = sample_knots<Real>();
    const auto x = sample_values<Real>();
    const F f(t, x);
    // Scales: largest |x|, largest secant, largest secant over the narrowest piece.
    Real secant = 0, narrowest = t[1] - t[0];
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      secant = std::max(secant, std::abs((x[i + 1] - x[i]) / (t[i + 1] - t[i])));
      narrowest = std::min(narrowest, t[i + 1] - t[i]);
    }
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      const Real width = t[i + 1] - t[i];
      const Real h = Real(tolerance<Real>::step) * width;
      for (Real where : {Real(0.25), Real(0.5), Real(0.8)}) {
        const Real v = t[i] + where * width;
        CAPTURE(v);
        const Real first = (f(v + h) - f(v - h)) / (Real(2) * h);
        const Real second = (f(v + h) - Real(2) * f(v) + f(v - h)) / (h * h);
        const Real slope_difference = (f.prime(v + h) - f.prime(v - h)) / (Real(2) * h);
        CHECK(std::abs(f.prime(v) - first) <= Real(tolerance<Real>::first_difference) * secant * Real(4));
        CHECK(std::abs(f.double_prime(v) - second) <=
              Real(tolerance<Real>::second_difference) * secant / narrowest * Real(4));
        CHECK(std::abs(f.double_prime(v) - slope_difference) <=
              Real(tolerance<Real>::first_difference) * secant / narrowest * Real(4));
      }
    }
  });
}

TEST_CASE_TEMPLATE("hermite family: continuity at the interior knots (C1 for the cubics)", Real, float, double) {
  for_each_interpolant<Real>([](auto tag) {
    using F = typename decltype(tag)::type;
    INFO(std::string(F::name));
    const auto t = sample_knots<Real>();
    const auto x = sample_values<Real>();
    const F f(t, x);
    const Real delta = std::is_same_v<Real, float> ? Real(1e-4) : Real(1e-9);
    for (std::size_t i = 1; i + 1 < t.size(); ++i) {
      CAPTURE(i);
      const Real left = f(t[i] - delta), right = f(t[i] + delta);
      CHECK(std::abs(left - x[i]) <= Real(8) * delta + Real(8) * epsilon<Real>);
      CHECK(std::abs(right - x[i]) <= Real(8) * delta + Real(8) * epsilon<Real>);
      if constexpr (is_cubic<F>) {
        // f'' is linear on each piece, so the slopes on either side differ by at most
        // δ·(|f''(t − δ)| + |f''(t + δ)|) plus rounding.
        const Real bound = delta * (std::abs(f.double_prime(t[i] - delta)) + std::abs(f.double_prime(t[i] + delta))) *
                               Real(1.01) +
                           Real(512) * epsilon<Real>;
        CHECK(std::abs(f.prime(t[i] - delta) - f.prime(t[i] + delta)) <= bound);
        CHECK(std::abs(f.prime(t[i] - delta) - f.slopes()[i]) <= bound);
        CHECK(f.prime(t[i]) == f.slopes()[i]);
      }
    }
  });
}

TEST_CASE_TEMPLATE("hermite family: batch evaluate equals pointwise calls", Real, float, double) {
  for_each_interpolant<Real>([](auto tag) {
    using F = typename decltype(tag)::type;
    INFO(std::string(F::name));
    const auto t = sample_knots<Real>();
    const F f(t, sample_values<Real>());
    std::vector<Real> sorted;
    for (Real v = Real(-0.75); v <= Real(7.25); v += Real(0.05)) sorted.push_back(v);
    sorted.insert(sorted.end(), t.begin(), t.end()); // the knots themselves, exactly
    std::sort(sorted.begin(), sorted.end());
    std::vector<Real> unsorted = sorted;
    std::reverse(unsorted.begin(), unsorted.end());
    for (const auto& points : {sorted, unsorted}) {
      const auto values = evaluate_all(f, std::span<const Real>(points), gi::derivative::value);
      const auto firsts = evaluate_all(f, std::span<const Real>(points), gi::derivative::first);
      const auto seconds = evaluate_all(f, std::span<const Real>(points), gi::derivative::second);
      for (std::size_t k = 0; k < points.size(); ++k) {
        CAPTURE(points[k]);
        CHECK(values[k] == f(points[k]));
        CHECK(firsts[k] == f.prime(points[k]));
        CHECK(seconds[k] == f.double_prime(points[k]));
      }
    }
    std::vector<Real> too_small(3);
    CHECK_THROWS_WITH_AS(f.evaluate(std::span<const Real>(sorted), too_small, gi::derivative::value),
                         doctest::Contains("room for 3 results"), gapless::invalid_argument);
  });
}

TEST_CASE_TEMPLATE("hermite family: two knots give the straight line", Real, float, double) {
  for_each_interpolant<Real>([](auto tag) {
    using F = typename decltype(tag)::type;
    INFO(std::string(F::name));
    static_assert(F::minimum_points == 2);
    const F f({Real(1), Real(3)}, {Real(2), Real(-1)});
    for (Real v = Real(0); v <= Real(4); v += Real(0.25)) {
      CHECK(std::abs(f(v) - (Real(2) - Real(1.5) * (v - Real(1)))) <= Real(16) * epsilon<Real>);
      CHECK(std::abs(f.prime(v) + Real(1.5)) <= Real(16) * epsilon<Real>);
    }
  });
}

TEST_CASE_TEMPLATE("hermite family: bad knots name the index and the value", Real, float, double) {
  for_each_interpolant<Real>([](auto tag) {
    using F = typename decltype(tag)::type;
    INFO(std::string(F::name));
    using V = std::vector<Real>;
    const Real nan = std::numeric_limits<Real>::quiet_NaN(), inf = std::numeric_limits<Real>::infinity();
    const V x4{Real(1), Real(2), Real(3), Real(4)};
    CHECK_THROWS_WITH_AS(F(V{0, 1, Real(0.5), 2}, x4), doctest::Contains("t[2] = 0.5 follows t[1] = 1"),
                         gapless::invalid_argument);
    CHECK_THROWS_WITH_AS(F(V{0, 1, 1, 2}, x4), doctest::Contains("t[2] = 1 follows t[1] = 1"),
                         gapless::invalid_argument);
    CHECK_THROWS_WITH_AS(F(V{0, nan, 1, 2}, x4), doctest::Contains("t[1] = nan"), gapless::invalid_argument);
    CHECK_THROWS_WITH_AS(F(V{0, 1, 2, inf}, x4), doctest::Contains("t[3] = inf"), gapless::invalid_argument);
    CHECK_THROWS_WITH_AS(F(V{0, 1, 2, 3}, V{1, 2, inf, 4}), doctest::Contains("x[2] = inf"),
                         gapless::invalid_argument);
    CHECK_THROWS_WITH_AS(F(V{0, 1, 2, 3}, V{nan, 2, 3, 4}), doctest::Contains("x[0] = nan"),
                         gapless::invalid_argument);
    CHECK_THROWS_WITH_AS(F(V{0}, V{1}), doctest::Contains("at least 2 knots, got 1"), gapless::invalid_argument);
    CHECK_THROWS_WITH_AS(F(V{}, V{}), doctest::Contains("got 0"), gapless::invalid_argument);
    CHECK_THROWS_WITH_AS(F(V{0, 1, 2}, x4), doctest::Contains("3 knots but 4 values"), gapless::invalid_argument);
    const std::string prefix = std::string(F::name) + ": ";
    CHECK_THROWS_WITH_AS(F(V{0, 1, Real(0.5), 2}, x4), doctest::Contains(prefix.c_str()), gapless::invalid_argument);
  });
}

TEST_CASE_TEMPLATE("pchip preserves monotone data; akima does not promise to", Real, float, double) {
  const std::vector<Real> t{Real(0), Real(0.3), Real(1), Real(1.6), Real(1.7), Real(2.5), Real(3.2), Real(4), Real(6)};
  const std::vector<Real> rising{Real(0), Real(0.01), Real(0.01), Real(0.02), Real(10), Real(10), Real(10.5),
                                 Real(12), Real(12)};
  for (const bool flip : {false, true}) {
    std::vector<Real> x = rising;
    if (flip)
      for (Real& v : x) v = -v;
    for (const auto end : {gi::pchip_end_slope::three_point, gi::pchip_end_slope::one_sided_difference}) {
      const gi::pchip<Real> f(t, x, {.end_slope = end});
      std::vector<Real> points;
      for (int k = 0; k <= 1200; ++k) points.push_back(Real(6) * Real(k) / Real(1200));
      const auto y = evaluate_all(f, std::span<const Real>(points), gi::derivative::value);
      for (std::size_t k = 0; k + 1 < y.size(); ++k) {
        CAPTURE(points[k]);
        const Real slack = Real(4) * epsilon<Real> * Real(12);
        if (flip)
          CHECK(y[k + 1] <= y[k] + slack);
        else
          CHECK(y[k + 1] >= y[k] - slack);
      }
      CHECK(*std::max_element(y.begin(), y.end()) <= std::max(x.front(), x.back()));
      CHECK(*std::min_element(y.begin(), y.end()) >= std::min(x.front(), x.back()));
    }
  }
  // The same data make Akima's cubic overshoot the last plateau (to about 12.5): this is why
  // pchip, not Akima, is the monotone choice.
  const gi::akima<Real> a(t, rising);
  Real highest = a(Real(0));
  for (Real v = Real(0); v <= Real(6); v += Real(0.005)) highest = std::max(highest, a(v));
  CHECK(highest > Real(12.4));
}

TEST_CASE_TEMPLATE("pchip: slopes follow Fritsch-Carlson and the chosen end formula", Real, float, double) {
  // Uniform knots, secants 1, 2, -1, -1: harmonic mean 4/3 at knot 1, 0 at the sign change.
  const std::vector<Real> t{0, 1, 2, 3, 4}, x{0, 1, 3, 2, 1};
  const gi::pchip<Real> f(t, x);
  CHECK(std::abs(f.slopes()[1] - Real(4) / Real(3)) <= Real(4) * epsilon<Real>);
  CHECK(f.slopes()[2] == Real(0));
  CHECK(f.slopes()[3] == Real(-1));
  // Three-point end: ((2+1)·1 − 1·2)/2 = 0.5; right end ((2+1)(−1) − (−1))/2 = −1.
  CHECK(f.slopes()[0] == Real(0.5));
  CHECK(f.slopes()[4] == Real(-1));
  const gi::pchip<Real> boost_like(t, x, {.end_slope = gi::pchip_end_slope::one_sided_difference});
  CHECK(boost_like.slopes()[0] == Real(1));
  CHECK(boost_like.slopes()[4] == Real(-1));
  // Three-point end with a sign change and |d| > 3|δ0|: clipped to 3δ0.
  const gi::pchip<Real> clipped({0, 1, Real(1.1)}, {0, 1, 0});
  CHECK(std::abs(clipped.slopes()[0] - Real(3)) <= Real(4) * epsilon<Real>);
  // Three-point end whose sign differs from δ0: 0.
  const gi::pchip<Real> zero({0, 1, 2}, {0, 1, 5});
  CHECK(zero.slopes()[0] == Real(0));
}

TEST_CASE_TEMPLATE("catmull_rom: tangents, tension and its bounds", Real, float, double) {
  const std::vector<Real> t{0, Real(0.5), Real(2), Real(2.5), 4}, x{1, 2, Real(-1), Real(0.5), 3};
  const gi::catmull_rom<Real> f(t, x);
  // m_i = (x[i+1] − x[i−1]) / (t[i+1] − t[i−1]); one-sided differences at the ends.
  CHECK(f.slopes()[0] == Real(2));
  CHECK(std::abs(f.slopes()[1] - Real(-1)) <= Real(2) * epsilon<Real>);
  CHECK(std::abs(f.slopes()[2] - Real(-0.75)) <= Real(2) * epsilon<Real>);
  CHECK(std::abs(f.slopes()[3] - Real(2)) <= Real(2) * epsilon<Real>);
  CHECK(std::abs(f.slopes()[4] - Real(2.5) / Real(1.5)) <= Real(2) * epsilon<Real>);
  const gi::catmull_rom<Real> half(t, x, {.tension = Real(0.5)});
  for (std::size_t i = 0; i < t.size(); ++i) CHECK(half.slopes()[i] == Real(0.5) * f.slopes()[i]);
  // Tension 1: zero slopes, so the midpoint of each piece is the mean of its ends.
  const gi::catmull_rom<Real> stiff(t, x, {.tension = Real(1)});
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    CHECK(stiff.slopes()[i] == Real(0));
    CHECK(std::abs(stiff((t[i] + t[i + 1]) / 2) - (x[i] + x[i + 1]) / 2) <= Real(8) * epsilon<Real>);
  }
  CHECK_THROWS_WITH_AS(gi::catmull_rom<Real>(t, x, {.tension = Real(1.5)}), doctest::Contains("tension 1.5"),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS(gi::catmull_rom<Real>(t, x, {.tension = Real(-0.25)}), doctest::Contains("tension -0.25"),
                       gapless::invalid_argument);
  CHECK_THROWS_WITH_AS(gi::catmull_rom<Real>(t, x, {.tension = std::numeric_limits<Real>::quiet_NaN()}),
                       doctest::Contains("tension nan is outside [0, 1]"), gapless::invalid_argument);
}

TEST_CASE_TEMPLATE("catmull_rom on uniform knots is the uniform Catmull-Rom curve (thesis eq. 2.5-2.6)", Real, float,
                   double) {
  // With phantom points reflected through the ends, the curve's tangents are ½(P[i+1] − P[i−1])
  // inside and P[1] − P[0] at the ends: the same cubic as the 1-D interpolant on t = 0, 1, 2, ...
  const std::vector<Real> x{Real(0.5), Real(2), Real(1.25), Real(-1), Real(0), Real(3), Real(2.5)};
  std::vector<Real> t;
  std::vector<Eigen::Matrix<Real, 1, 1>> points;
  for (std::size_t i = 0; i < x.size(); ++i) {
    t.push_back(Real(i));
    points.push_back(Eigen::Matrix<Real, 1, 1>(x[i]));
  }
  const gi::catmull_rom<Real> f(t, x);
  using curve = gi::catmull_rom_curve<Real, 1>;
  const curve c(points, {.parameterization = gi::catmull_rom_parameterization::uniform,
                         .ends = gi::catmull_rom_ends::reflected});
  CHECK(c.max_parameter() == Real(6));
  for (Real s = 0; s <= Real(6); s += Real(0.125)) {
    CAPTURE(s);
    CHECK(std::abs(c(s)[0] - f(s)) <= Real(32) * epsilon<Real> * Real(3));
    CHECK(std::abs(c.prime(s)[0] - f.prime(s)) <= Real(64) * epsilon<Real> * Real(3));
    CHECK(std::abs(c.double_prime(s)[0] - f.double_prime(s)) <= Real(256) * epsilon<Real> * Real(3));
  }
}

TEST_CASE_TEMPLATE("catmull_rom_curve: through the points, C1, derivatives, errors", Real, float, double) {
  using curve = gi::catmull_rom_curve<Real, 3>;
  using point = typename curve::point;
  std::vector<point> p;
  for (std::size_t i = 0; i < std::size(golden::curve_points) / 3; ++i)
    p.push_back(point(Real(golden::curve_points[3 * i]), Real(golden::curve_points[3 * i + 1]),
                      Real(golden::curve_points[3 * i + 2])));
  const Real scale = Real(40);
  for (const auto parameterization : {gi::catmull_rom_parameterization::uniform,
                                      gi::catmull_rom_parameterization::centripetal,
                                      gi::catmull_rom_parameterization::chordal}) {
    for (const auto ends : {gi::catmull_rom_ends::wrap_around, gi::catmull_rom_ends::closed,
                            gi::catmull_rom_ends::reflected}) {
      CAPTURE(static_cast<int>(parameterization));
      CAPTURE(static_cast<int>(ends));
      const curve c(p, {.parameterization = parameterization, .ends = ends});
      REQUIRE(c.points().size() == p.size());
      CHECK(c.parameter_at_point(0) == Real(0));
      for (std::size_t i = 0; i < p.size(); ++i) {
        CHECK(c.points()[i] == p[i]);
        CHECK((c(c.parameter_at_point(i)) - p[i]).norm() <= Real(64) * epsilon<Real> * scale);
      }
      if (ends == gi::catmull_rom_ends::closed)
        CHECK((c(c.max_parameter()) - p[0]).norm() <= Real(64) * epsilon<Real> * scale);
      else
        CHECK(c.max_parameter() == c.parameter_at_point(p.size() - 1));
      const Real span = c.max_parameter();
      const Real delta = span * (std::is_same_v<Real, float> ? Real(1e-4) : Real(1e-9));
      for (std::size_t i = 1; i + 1 < p.size(); ++i) {
        const Real s = c.parameter_at_point(i);
        const point jump = c.prime(s - delta) - c.prime(s + delta);
        CHECK(jump.norm() <= delta * (c.double_prime(s - delta).norm() + c.double_prime(s + delta).norm()) * Real(1.01) +
                                 Real(256) * epsilon<Real> * c.prime(s).norm());
      }
      const Real h = span * Real(tolerance<Real>::step) / Real(10);
      for (Real where : {Real(0.03), Real(0.31), Real(0.55), Real(0.77), Real(0.96)}) {
        const Real s = where * span;
        const point first = (c(s + h) - c(s - h)) / (Real(2) * h);
        const point second = (c.prime(s + h) - c.prime(s - h)) / (Real(2) * h);
        CHECK((c.prime(s) - first).norm() <= Real(tolerance<Real>::first_difference) * Real(100) * c.prime(s).norm());
        CHECK((c.double_prime(s) - second).norm() <=
              Real(tolerance<Real>::first_difference) * Real(100) * (c.double_prime(s).norm() + c.prime(s).norm()));
      }
    }
  }
  // A straight, evenly spaced line is a straight line again, at the right speed.
  std::vector<point> line;
  for (int i = 0; i < 6; ++i) line.push_back(point(Real(2 * i), Real(-i), Real(0.5) * Real(i)));
  const curve straight(line, {.parameterization = gi::catmull_rom_parameterization::uniform,
                              .ends = gi::catmull_rom_ends::reflected});
  for (Real s = 0; s <= Real(5); s += Real(0.25)) {
    CHECK((straight(s) - point(Real(2) * s, -s, Real(0.5) * s)).norm() <= Real(64) * epsilon<Real> * Real(10));
    CHECK((straight.prime(s) - point(Real(2), Real(-1), Real(0.5))).norm() <= Real(64) * epsilon<Real> * Real(10));
  }

  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  CHECK_THROWS_WITH_AS(curve(std::vector<point>(p.begin(), p.begin() + 3)),
                       doctest::Contains("at least 4 points for these ends, got 3"), gapless::invalid_argument);
  CHECK_NOTHROW(curve(std::vector<point>(p.begin(), p.begin() + 2), {.ends = gi::catmull_rom_ends::reflected}));
  auto with_nan = p;
  with_nan[2][1] = nan;
  CHECK_THROWS_WITH_AS(curve{with_nan}, doctest::Contains("P[2] has coordinate 1 = nan"), gapless::invalid_argument);
  auto repeated = p;
  repeated[3] = repeated[2];
  CHECK_THROWS_WITH_AS(curve{repeated}, doctest::Contains("between P[2] and P[3]"), gapless::invalid_argument);
  // Uniform knots do not look at distances (|ΔP|^0 = 1), as in Boost.
  CHECK_NOTHROW(curve(repeated, {.parameterization = gi::catmull_rom_parameterization::uniform}));
  auto loop = p;
  loop.back() = loop.front();
  CHECK_THROWS_WITH_AS(curve{loop}, doctest::Contains("P[6] (wrapping around) and P[0]"), gapless::invalid_argument);
  CHECK_NOTHROW(curve(loop, {.ends = gi::catmull_rom_ends::reflected}));
}

// ---------------------------------------------------------------------------------------------
// Golden values

namespace {

struct data_set {
  const char* name;
  std::span<const double> t, x, points;
  std::span<const double> numpy_linear, octave_linear;
  std::span<const double> scipy_pchip[3], octave_pchip;
  std::span<const double> scipy_akima[3];
  std::span<const double> boost_makima[2], boost_pchip[2];
};

#define GAPLESS_GOLDEN_SET(N)                                                                                       \
  data_set {                                                                                                        \
#N, golden::N##_t, golden::N##_x, golden::N##_points, golden::N##_numpy_linear_value,                           \
        golden::N##_octave_linear_value,                                                                            \
        {golden::N##_scipy_pchip_value, golden::N##_scipy_pchip_first, golden::N##_scipy_pchip_second},             \
        golden::N##_octave_pchip_value,                                                                             \
        {golden::N##_scipy_akima_value, golden::N##_scipy_akima_first, golden::N##_scipy_akima_second},             \
        {golden::N##_boost_makima_value, golden::N##_boost_makima_first},                                           \
        {golden::N##_boost_pchip_value, golden::N##_boost_pchip_first},                                             \
  }

const data_set golden_sets[] = {GAPLESS_GOLDEN_SET(smooth), GAPLESS_GOLDEN_SET(flat), GAPLESS_GOLDEN_SET(step)};

#undef GAPLESS_GOLDEN_SET

template <class F>
void check_golden(const F& f, std::span<const typename F::value_type> points, std::span<const std::span<const double>> want,
                  const char* reference) {
  using Real = typename F::value_type;
  static constexpr gi::derivative order[] = {gi::derivative::value, gi::derivative::first, gi::derivative::second};
  for (std::size_t d = 0; d < want.size(); ++d) {
    const auto got = evaluate_all(f, points, order[d]);
    const std::string what = std::string(F::name) + " vs " + reference + ", derivative " + std::to_string(d);
    check_against<Real>(got, want[d], tolerance<Real>::golden, what.c_str());
  }
}

} // namespace

TEST_CASE_TEMPLATE("golden: linear = numpy.interp = Octave interp1 'linear'", Real, float, double) {
  for (const auto& set : golden_sets) {
    INFO(std::string(set.name));
    const gi::linear<Real> f(to_real<Real>(set.t), to_real<Real>(set.x));
    const auto p = to_real<Real>(set.points);
    check_golden(f, p, std::span<const std::span<const double>>(&set.numpy_linear, 1), "numpy.interp");
    check_golden(f, p, std::span<const std::span<const double>>(&set.octave_linear, 1), "Octave interp1 linear");
  }
}

TEST_CASE_TEMPLATE("golden: pchip = SciPy PchipInterpolator = Octave pchip; one-sided ends = Boost pchip", Real,
                   float, double) {
  for (const auto& set : golden_sets) {
    INFO(std::string(set.name));
    const auto p = to_real<Real>(set.points);
    const gi::pchip<Real> f(to_real<Real>(set.t), to_real<Real>(set.x));
    check_golden(f, p, set.scipy_pchip, "SciPy PchipInterpolator");
    check_golden(f, p, std::span<const std::span<const double>>(&set.octave_pchip, 1), "Octave interp1 pchip");
    const gi::pchip<Real> b(to_real<Real>(set.t), to_real<Real>(set.x),
                            {.end_slope = gi::pchip_end_slope::one_sided_difference});
    check_golden(b, p, set.boost_pchip, "Boost pchip");
  }
}

TEST_CASE_TEMPLATE("golden: akima = SciPy Akima1DInterpolator", Real, float, double) {
  for (const auto& set : golden_sets) {
    INFO(std::string(set.name));
    const gi::akima<Real> f(to_real<Real>(set.t), to_real<Real>(set.x));
    check_golden(f, to_real<Real>(set.points), set.scipy_akima, "SciPy Akima1DInterpolator");
  }
}

TEST_CASE_TEMPLATE("golden: makima = Boost makima", Real, float, double) {
  for (const auto& set : golden_sets) {
    INFO(std::string(set.name));
    const gi::makima<Real> f(to_real<Real>(set.t), to_real<Real>(set.x));
    check_golden(f, to_real<Real>(set.points), set.boost_makima, "Boost makima");
  }
}

TEST_CASE_TEMPLATE("golden: catmull_rom_curve = Boost catmull_rom (alpha 0, 1/2, 1; open and closed)", Real, float,
                   double) {
  using curve = gi::catmull_rom_curve<Real, 3>;
  using point = typename curve::point;
  std::vector<point> p;
  for (std::size_t i = 0; i < std::size(golden::curve_points) / 3; ++i)
    p.push_back(point(Real(golden::curve_points[3 * i]), Real(golden::curve_points[3 * i + 1]),
                      Real(golden::curve_points[3 * i + 2])));
  struct configuration {
    const char* name;
    gi::catmull_rom_parameterization parameterization;
    gi::catmull_rom_ends ends;
    double max_parameter;
    std::span<const double> parameter, value, first, second;
  };
  using P = gi::catmull_rom_parameterization;
  using E = gi::catmull_rom_ends;
  const configuration configurations[] = {
      {"uniform", P::uniform, E::wrap_around, golden::curve_uniform_max_parameter, golden::curve_uniform_parameter,
       golden::curve_uniform_value, golden::curve_uniform_first, golden::curve_uniform_second},
      {"centripetal", P::centripetal, E::wrap_around, golden::curve_centripetal_max_parameter,
       golden::curve_centripetal_parameter, golden::curve_centripetal_value, golden::curve_centripetal_first, golden::curve_centripetal_second},
      {"chordal", P::chordal, E::wrap_around, golden::curve_chordal_max_parameter, golden::curve_chordal_parameter,
       golden::curve_chordal_value, golden::curve_chordal_first, golden::curve_chordal_second},
      {"centripetal closed", P::centripetal, E::closed, golden::curve_centripetal_closed_max_parameter,
       golden::curve_centripetal_closed_parameter, golden::curve_centripetal_closed_value,
       golden::curve_centripetal_closed_first, golden::curve_centripetal_closed_second},
  };
  for (const auto& config : configurations) {
    INFO(std::string(config.name));
    const curve c(p, {.parameterization = config.parameterization, .ends = config.ends});
    CHECK(std::abs(double(c.max_parameter()) - config.max_parameter) <= tolerance<Real>::golden * config.max_parameter);
    for (std::size_t i = 0; i < p.size(); ++i)
      CHECK(std::abs(double(c.parameter_at_point(i)) - config.parameter[config.parameter.size() - p.size() + i]) <=
            tolerance<Real>::golden * config.max_parameter);
    // The second derivative jumps at the points and the reference takes the segment to the
    // right; in float a point's parameter may round to the left of it, so float compares the
    // second derivative away from the points only.
    const std::span<const double> knots = config.parameter.last(p.size());
    auto near_a_point = [&](double s) {
      return std::any_of(knots.begin(), knots.end(), [&](double k) {
        return std::is_same_v<Real, float> && std::abs(s - k) <= 1e-6 * config.max_parameter;
      });
    };
    std::vector<Real> value, first, second;
    std::vector<double> second_wanted;
    for (std::size_t k = 0; k < config.parameter.size(); ++k) {
      const Real s = Real(config.parameter[k]);
      const point v = c(s), d = c.prime(s), dd = c.double_prime(s);
      value.insert(value.end(), v.data(), v.data() + 3);
      first.insert(first.end(), d.data(), d.data() + 3);
      if (near_a_point(config.parameter[k])) continue;
      second.insert(second.end(), dd.data(), dd.data() + 3);
      second_wanted.insert(second_wanted.end(), config.second.begin() + std::ptrdiff_t(3 * k),
                           config.second.begin() + std::ptrdiff_t(3 * k + 3));
    }
    check_against<Real>(value, config.value, tolerance<Real>::golden, "value");
    check_against<Real>(first, config.first, tolerance<Real>::golden, "prime");
    check_against<Real>(second, second_wanted, tolerance<Real>::golden, "double_prime");
  }
}
