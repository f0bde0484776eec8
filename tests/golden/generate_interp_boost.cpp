// SPDX-License-Identifier: MIT
// Reference values from Boost.Math 1.74 for tests/interp_hermite_test.cpp: makima and pchip
// (values and first derivatives) on the 1-D data sets, and catmull_rom on 3-D points for
// alpha 0, 1/2, 1 (open) and 1/2 (closed): values, and first and second derivatives of the
// cubic through Boost's values (Boost 1.74's catmull_rom::prime is inconsistent with its
// values; see curve() below).
//
// Not part of the build. Compile it by hand, then let the Python generator feed it the data
// sets on stdin and splice its output into tests/golden/interp_hermite_golden.hpp:
//
//   g++ -std=c++17 -O2 tests/golden/generate_interp_boost.cpp -o build/generate_interp_boost
//   /usr/bin/python3 tests/golden/generate_interp_hermite.py --boost build/generate_interp_boost
//
// Input (whitespace separated): a count of 1-D data sets, then per set: name n m, n knots,
// n values, m evaluation points; then the curve: n, and n points of 3 coordinates, then the
// number of samples per curve. Output: C++ constexpr arrays, 17 significant digits.
// Boost 1.74 pchip.hpp calls unqualified isnan; <math.h> puts it in the global namespace.
#include <math.h>

#include <array>
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <boost/math/interpolators/catmull_rom.hpp>
#include <boost/math/interpolators/makima.hpp>
#include <boost/math/interpolators/pchip.hpp>

namespace {

void print_array(const std::string& name, const std::vector<double>& v) {
  std::printf("inline constexpr double %s[] = {", name.c_str());
  for (std::size_t i = 0; i < v.size(); ++i) std::printf("%s%s%.17g", i ? "," : "", i % 4 ? " " : "\n    ", v[i]);
  std::printf("};\n");
}

template <class Interpolator>
void one_dimensional(const std::string& prefix, const std::vector<double>& t, const std::vector<double>& x,
                     const std::vector<double>& points) {
  auto tc = t, xc = x;
  const Interpolator f(std::move(tc), std::move(xc));
  std::vector<double> value, first;
  for (double v : points) {
    value.push_back(f(v));
    first.push_back(f.prime(v));
  }
  print_array(prefix + "_value", value);
  print_array(prefix + "_first", first);
}

/// Derivatives of order 1 and 2 at s of the cubic through (nodes[k], values[k]), k = 0..3,
/// from the Lagrange form (exact for a cubic up to rounding).
std::array<double, 2> cubic_derivatives(const std::array<double, 4>& nodes, const std::array<double, 4>& values,
                                        double s) {
  double first = 0, second = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    double denominator = 1;
    for (std::size_t m = 0; m < 4; ++m)
      if (m != k) denominator *= nodes[k] - nodes[m];
    double d1 = 0, d2 = 0;
    for (std::size_t m = 0; m < 4; ++m) {
      if (m == k) continue;
      double product = 1;
      for (std::size_t p = 0; p < 4; ++p)
        if (p != k && p != m) product *= s - nodes[p];
      d1 += product;
      for (std::size_t p = m + 1; p < 4; ++p) {
        if (p == k) continue;
        for (std::size_t q = 0; q < 4; ++q)
          if (q != k && q != m && q != p) d2 += 2 * (s - nodes[q]);
      }
    }
    first += values[k] * d1 / denominator;
    second += values[k] * d2 / denominator;
  }
  return {first, second};
}

/// Values of boost::math::catmull_rom, and its first and second derivatives. Boost 1.74's own
/// prime() disagrees with finite differences of its operator() (in prime(), B1 is blended with
/// the weights of [s_i, s_{i+1}] instead of [s_{i-1}, s_{i+1}]), so the derivatives are those
/// of the cubic through four Boost values strictly inside the sample's segment: each segment
/// of the curve is a cubic polynomial in s, so this is exact up to rounding.
void curve(const std::string& prefix, const std::vector<std::array<double, 3>>& points, bool closed, double alpha,
           std::size_t samples) {
  auto copy = points;
  const boost::math::catmull_rom<std::array<double, 3>> c(std::move(copy), closed, alpha);
  // Segment ends: the parameters of the points, then (closed) the return to P[0].
  std::vector<double> knots;
  for (std::size_t i = 0; i < points.size(); ++i) knots.push_back(c.parameter_at_point(i));
  if (closed) knots.push_back(c.max_parameter());
  // Samples cover [0, max] (open) or [0, max) (closed: Boost 1.74 reads past its knots at max),
  // plus the parameter of every point.
  std::vector<double> s;
  const double last = closed ? double(samples - 1) / double(samples) : 1.0;
  for (std::size_t k = 0; k < samples; ++k) s.push_back(c.max_parameter() * (last * (double(k) / double(samples - 1))));
  for (std::size_t i = 0; i < points.size(); ++i) s.push_back(c.parameter_at_point(i));
  std::vector<double> value, first, second;
  for (double v : s) {
    const auto p = c(v);
    value.insert(value.end(), p.begin(), p.end());
    std::size_t segment = 0;
    while (segment + 2 < knots.size() && knots[segment + 1] <= v) ++segment;
    const double a = knots[segment], b = knots[segment + 1];
    std::array<double, 4> nodes{};
    std::array<std::array<double, 4>, 3> at{};
    for (std::size_t k = 0; k < 4; ++k) {
      nodes[k] = a + (b - a) * (0.125 + 0.25 * double(k));
      const auto q = c(nodes[k]);
      for (std::size_t j = 0; j < 3; ++j) at[j][k] = q[j];
    }
    for (std::size_t j = 0; j < 3; ++j) {
      const auto d = cubic_derivatives(nodes, at[j], v);
      first.push_back(d[0]);
      second.push_back(d[1]);
    }
  }
  std::printf("inline constexpr double %s_max_parameter = %.17g;\n", prefix.c_str(), c.max_parameter());
  print_array(prefix + "_parameter", s);
  print_array(prefix + "_value", value);
  print_array(prefix + "_first", first);
  print_array(prefix + "_second", second);
}

} // namespace

int main() {
  std::size_t sets = 0;
  std::cin >> sets;
  for (std::size_t k = 0; k < sets; ++k) {
    std::string name;
    std::size_t n = 0, m = 0;
    std::cin >> name >> n >> m;
    std::vector<double> t(n), x(n), points(m);
    for (auto& v : t) std::cin >> v;
    for (auto& v : x) std::cin >> v;
    for (auto& v : points) std::cin >> v;
    one_dimensional<boost::math::interpolators::makima<std::vector<double>>>(name + "_boost_makima", t, x, points);
    one_dimensional<boost::math::interpolators::pchip<std::vector<double>>>(name + "_boost_pchip", t, x, points);
  }
  std::size_t n = 0, samples = 0;
  std::cin >> n;
  std::vector<std::array<double, 3>> points(n);
  for (auto& p : points) std::cin >> p[0] >> p[1] >> p[2];
  std::cin >> samples;
  if (!std::cin) {
    std::fprintf(stderr, "generate_interp_boost: malformed input\n");
    return 1;
  }
  curve("curve_uniform", points, false, 0.0, samples);
  curve("curve_centripetal", points, false, 0.5, samples);
  curve("curve_chordal", points, false, 1.0, samples);
  curve("curve_centripetal_closed", points, true, 0.5, samples);
  return 0;
}
