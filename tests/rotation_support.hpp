// SPDX-License-Identifier: MIT
#pragma once
// What the rotation tests share (tests/rotation_test.cpp, tests/rotation_minimum_jerk_test.cpp):
// conversions from the golden tables, the distance between two rotations, and the uneven,
// irregularly turning knots both run their properties on.
#include <gapless/rotation/quaternion.hpp>

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

namespace gapless_test::rotation {

using gapless::rotation::quaternion;
using gapless::rotation::vector3;

template <class Real>
constexpr bool is_double = sizeof(Real) >= sizeof(double);

/// Distance between two rotations as quaternions, up to the sign.
template <class Real>
Real distance(const quaternion<Real>& a, const quaternion<Real>& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

template <class Real>
quaternion<Real> from_wxyz(const double* q) {
  return quaternion<Real>(Real(q[0]), Real(q[1]), Real(q[2]), Real(q[3]));
}

template <class Real>
vector3<Real> from_xyz(const double* v) {
  return vector3<Real>(Real(v[0]), Real(v[1]), Real(v[2]));
}

template <class Real>
vector3<Real> vec(double x, double y, double z) {
  return vector3<Real>(Real(x), Real(y), Real(z));
}

/// Uneven knots and rotations turning irregularly: a wrist through a sign.
template <class Real>
std::vector<Real> uneven_times() {
  return {Real(0.0), Real(0.3), Real(0.75), Real(1.0), Real(1.6), Real(1.9), Real(2.5), Real(2.8)};
}
template <class Real>
std::vector<quaternion<Real>> wandering_rotations() {
  std::vector<quaternion<Real>> q;
  const double r[][3] = {{0.1, 0.2, -0.1}, {0.5, -0.3, 0.4}, {0.9, 0.1, 0.8},  {1.4, -0.6, 0.2},
                         {0.8, -1.2, -0.5}, {0.2, -0.9, -1.1}, {-0.4, 0.3, -1.6}, {-1.1, 0.8, -0.9}};
  for (const auto& v : r) q.push_back(gapless::rotation::exp(from_xyz<Real>(v)));
  return q;
}

/// Points inside every piece (away from the knots `t`).
template <class Real>
std::vector<Real> probes(std::span<const Real> t) {
  std::vector<Real> p;
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    for (Real u : {Real(0.1), Real(0.37), Real(0.5), Real(0.81)}) p.push_back(t[i] + u * (t[i + 1] - t[i]));
  return p;
}

} // namespace gapless_test::rotation
