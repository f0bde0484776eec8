// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Unit quaternions as rotations: exp and log (rotation vector ↔ quaternion), nlerp, slerp,
/// squad with Shoemake's intermediate quaternions, and Euler angles in the 12 intrinsic orders
/// with their linear interpolation.
///
/// Conventions (docs/reference/rotation.md): Hamilton quaternions as Eigen stores them
/// (w + xi + yj + zk, ij = k), active rotations (q rotates a vector v to q v q*), and q and −q
/// are the same rotation. A rotation vector r = θ·axis has the angle θ in radians.

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <numbers>

namespace gapless::rotation {

/// The stored form of a rotation: Eigen's unit quaternion.
template <std::floating_point Real>
using quaternion = Eigen::Quaternion<Real>;

/// A rotation vector, an angular velocity or an angular acceleration.
template <std::floating_point Real>
using vector3 = Eigen::Matrix<Real, 3, 1>;

namespace detail {

/// Below this argument the functions with a removable singularity at 0 use their Taylor series
/// (to the x⁴ term, whose remainder is under the type's rounding there).
template <std::floating_point Real>
constexpr Real series_threshold() noexcept {
  return std::numeric_limits<Real>::epsilon() < Real(1e-10) ? Real(1e-3) : Real(3e-2);
}

/// sin(x)/x, exact at 0.
template <std::floating_point Real>
Real sinc(Real x) noexcept {
  if (std::abs(x) < series_threshold<Real>()) {
    const Real x2 = x * x;
    return Real(1) - x2 / Real(6) * (Real(1) - x2 / Real(20));
  }
  return std::sin(x) / x;
}

/// Slerp along the great arc from q0 to q1 as given, without choosing the shorter of q1 and −q1
/// (Shoemake 1985): squad's inner and outer slerps, whose endpoints must not be flipped. Stable
/// as the arc goes to 0 (sinc form); when q1 ≈ −q0 (the arc of 4-D angle π is not unique) it
/// turns about the plane of q0 and a fixed quaternion orthogonal to it, and stays finite.
template <std::floating_point Real>
quaternion<Real> slerp_arc(const quaternion<Real>& q0, const quaternion<Real>& q1, Real h) noexcept {
  const Real chord = (q1.coeffs() - q0.coeffs()).norm();
  const Real sum = (q1.coeffs() + q0.coeffs()).norm();
  const Real omega = Real(2) * std::atan2(chord, sum); // the 4-D angle between q0 and q1, in [0, π]
  quaternion<Real> out;
  if (sum < std::sqrt(std::numeric_limits<Real>::epsilon())) {
    const quaternion<Real> orthogonal(-q0.x(), q0.w(), -q0.z(), q0.y());
    out.coeffs() = std::cos(h * omega) * q0.coeffs() + std::sin(h * omega) * orthogonal.coeffs();
  } else {
    const Real s = sinc(omega);
    const Real a = (Real(1) - h) * sinc((Real(1) - h) * omega) / s;
    const Real b = h * sinc(h * omega) / s;
    out.coeffs() = a * q0.coeffs() + b * q1.coeffs();
  }
  out.normalize();
  return out;
}

} // namespace detail

/// The unit quaternion of rotation vector r: exp(r) = (cos(θ/2), sin(θ/2)·r/θ), θ = |r|.
/// Below a small θ the factor sin(θ/2)/θ is its Taylor series, so r = 0 gives the identity
/// and tiny angles keep full relative precision. Any finite r (θ > 2π wraps around).
template <class Derived>
quaternion<typename Derived::Scalar> exp(const Eigen::MatrixBase<Derived>& r) {
  using Real = typename Derived::Scalar;
  const vector3<Real> v = r;
  const Real half = Real(0.5) * v.norm();
  const Real factor = Real(0.5) * detail::sinc(half);
  quaternion<Real> q;
  q.w() = std::cos(half);
  q.vec() = factor * v;
  return q;
}

/// The rotation vector of q (any non-zero quaternion; its norm is ignored), the shorter way:
/// angle θ = 2·atan2(|v|, |w|) ∈ [0, π] after q is replaced by −q when w < 0. For small
/// |v|/w the factor θ/|v| is the series of 2·atan(x)/(x·w), so tiny angles (1e-9) keep full
/// relative precision; near π, atan2 stays well conditioned (at exactly π the sign of the axis
/// is the one q carries).
template <std::floating_point Real>
vector3<Real> log(const quaternion<Real>& q) {
  const Real sign = q.w() < 0 ? Real(-1) : Real(1);
  const Real w = sign * q.w();
  const vector3<Real> v = sign * q.vec();
  const Real s = v.norm();
  Real factor;
  if (s < detail::series_threshold<Real>() * w) {
    const Real x2 = (s / w) * (s / w);
    factor = Real(2) / w * (Real(1) - x2 * (Real(1) / Real(3) - x2 / Real(5)));
  } else {
    factor = Real(2) * std::atan2(s, w) / s;
  }
  return factor * v;
}

/// Normalised linear interpolation, the shorter way: normalise((1 − h)·q0 + h·q1'), q1' = ±q1
/// with q0·q1' ≥ 0. Not constant speed. Preconditions: unit q0, q1.
template <std::floating_point Real>
quaternion<Real> nlerp(const quaternion<Real>& q0, const quaternion<Real>& q1, Real h) {
  const Real sign = q0.dot(q1) < 0 ? Real(-1) : Real(1);
  quaternion<Real> out;
  out.coeffs() = (Real(1) - h) * q0.coeffs() + (sign * h) * q1.coeffs();
  out.normalize();
  return out;
}

/// Spherical linear interpolation (Shoemake 1985), the shorter way: q1 is replaced by −q1 when
/// q0·q1 < 0, then slerp(q0, q1, h) = [sin((1 − h)Ω)·q0 + sin(hΩ)·q1] / sin Ω, with the 4-D
/// angle Ω = 2·atan2(|q1 − q0|, |q1 + q0|) ∈ [0, π/2] (accurate for tiny Ω, where acos is not).
/// Written with sinc, so Ω → 0 goes smoothly to the linear blend (no division by ~0), and since
/// Ω ≤ π/2 after the flip, inputs that are nearly antipodal as quaternions (the same rotation)
/// or as rotations (a half turn apart) give finite unit results. h outside [0, 1] extrapolates
/// along the same great circle. Preconditions: unit q0, q1.
template <std::floating_point Real>
quaternion<Real> slerp(const quaternion<Real>& q0, const quaternion<Real>& q1, Real h) noexcept {
  quaternion<Real> target = q1;
  if (q0.dot(q1) < 0) target.coeffs() = -q1.coeffs();
  return detail::slerp_arc(q0, target, h);
}

/// Shoemake's intermediate quaternion at key q between its neighbours (Shoemake 1987; the
/// thesis, eq. 2.10, in rotation vectors): s = q·exp(−(log(q⁻¹q_next) + log(q⁻¹q_previous))/4).
/// Preconditions: unit quaternions.
template <std::floating_point Real>
quaternion<Real> squad_intermediate(const quaternion<Real>& previous, const quaternion<Real>& q,
                                    const quaternion<Real>& next) {
  const quaternion<Real> inverse = q.conjugate();
  const vector3<Real> sum = log(quaternion<Real>(inverse * next)) + log(quaternion<Real>(inverse * previous));
  return quaternion<Real>(q * exp(vector3<Real>(Real(-0.25) * sum))).normalized();
}

/// Spherical quadrangle interpolation (Shoemake 1987; the thesis, eq. 2.9):
/// squad(q0, q1, s0, s1, h) = slerp(slerp(q0, q1, h), slerp(s0, s1, h), 2h(1 − h)).
/// The three slerps follow the arcs as given (no shortest-path flip, which would break the
/// curve's continuity): q0, q1, s0, s1 must be sign-continuous (q0·q1 ≥ 0), as
/// `squad_interpolant` makes them. Preconditions: unit quaternions.
template <std::floating_point Real>
quaternion<Real> squad(const quaternion<Real>& q0, const quaternion<Real>& q1, const quaternion<Real>& s0,
                       const quaternion<Real>& s1, Real h) noexcept {
  return detail::slerp_arc(detail::slerp_arc(q0, q1, h), detail::slerp_arc(s0, s1, h), Real(2) * h * (Real(1) - h));
}

// --- Euler angles -----------------------------------------------------------------------------

/// The 12 intrinsic Euler-angle orders: 6 Tait–Bryan (three different axes) and 6 proper
/// Euler (first axis = third axis). `xyz` means q = q_x(a)·q_y(b)·q_z(c) — rotate about x,
/// then about the new y, then about the newest z — which is SciPy's upper-case
/// `Rotation.from_euler('XYZ', [a, b, c])` (and extrinsic 'zyx' with the angles reversed).
enum class euler_order : int { xyz, xzy, yxz, yzx, zxy, zyx, xyx, xzx, yxy, yzy, zxz, zyz };

/// Every order, for loops.
inline constexpr std::array<euler_order, 12> every_euler_order = {
    euler_order::xyz, euler_order::xzy, euler_order::yxz, euler_order::yzx, euler_order::zxy, euler_order::zyx,
    euler_order::xyx, euler_order::xzx, euler_order::yxy, euler_order::yzy, euler_order::zxz, euler_order::zyz};

/// The axes (0 = x, 1 = y, 2 = z) of an order, in the order they are applied.
constexpr std::array<int, 3> euler_axes(euler_order order) noexcept {
  constexpr std::array<std::array<int, 3>, 12> table = {{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1},
                                                          {2, 1, 0}, {0, 1, 0}, {0, 2, 0}, {1, 0, 1}, {1, 2, 1},
                                                          {2, 0, 2}, {2, 1, 2}}};
  return table[static_cast<std::size_t>(order)];
}

/// SciPy's name of an order: "XYZ", …, "ZYZ" (upper case: intrinsic).
constexpr const char* euler_name(euler_order order) noexcept {
  constexpr std::array<const char*, 12> names = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX",
                                                 "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"};
  return names[static_cast<std::size_t>(order)];
}

/// True for the proper Euler orders (xyx, …, zyz).
constexpr bool is_proper_euler(euler_order order) noexcept {
  const auto a = euler_axes(order);
  return a[0] == a[2];
}

/// The quaternion of intrinsic Euler angles (a, b, c) in radians: q = q_A(a)·q_B(b)·q_C(c) for
/// order ABC, q_X(φ) = (cos(φ/2), sin(φ/2)·e_X). Equals SciPy `Rotation.from_euler(name, angles)`
/// with the upper-case name (up to the sign of the quaternion).
template <class Derived>
quaternion<typename Derived::Scalar> from_euler(const Eigen::MatrixBase<Derived>& angles, euler_order order) {
  using Real = typename Derived::Scalar;
  const auto axes = euler_axes(order);
  quaternion<Real> q = quaternion<Real>::Identity();
  for (int k = 0; k < 3; ++k) {
    const Real half = Real(0.5) * angles(k);
    quaternion<Real> factor(std::cos(half), 0, 0, 0);
    factor.vec()(axes[static_cast<std::size_t>(k)]) = std::sin(half);
    q = q * factor;
  }
  return q;
}

/// The intrinsic Euler angles (a, b, c) of q (any non-zero quaternion) in `order`, as SciPy
/// `Rotation.as_euler(name)` with the upper-case name: a, c ∈ [−π, π]; b ∈ [−π/2, π/2]
/// (Tait–Bryan) or [0, π] (proper Euler). Computed directly from the quaternion (Bernardes &
/// Viollet 2022, "Quaternion to Euler angles conversion: a direct, general and computationally
/// efficient method", PLoS ONE 17(11): e0276302), which is well conditioned for b everywhere.
/// At gimbal lock (b within 1e-7 of its singular value, or a few float epsilons for float) only
/// a ± c is defined: the third angle c is set to 0 and the first carries the whole turn, as
/// SciPy does (SciPy also warns; this function does not).
template <std::floating_point Real>
vector3<Real> to_euler(const quaternion<Real>& q, euler_order order) {
  constexpr Real pi = std::numbers::pi_v<Real>;
  // The extrinsic sequence of the paper is the intrinsic one reversed (angles reversed too).
  const auto user = euler_axes(order);
  const int i = user[2], j = user[1];
  const bool proper = user[0] == user[2];
  const int k = proper ? 3 - i - j : user[0];
  const Real sign = Real((i - j) * (j - k) * (k - i) / 2);
  const auto component = [&](int axis) { return q.vec()(axis); };
  Real a, b, c, d;
  if (proper) {
    a = q.w();
    b = component(i);
    c = component(j);
    d = component(k) * sign;
  } else {
    a = q.w() - component(j);
    b = component(i) + component(k) * sign;
    c = component(j) + q.w();
    d = component(k) * sign - component(i);
  }
  Real e1, e2, e3; // extrinsic angles: about axis i, j, k
  e2 = Real(2) * std::atan2(std::hypot(c, d), std::hypot(a, b));
  const Real lock = std::max(Real(1e-7), Real(16) * std::numeric_limits<Real>::epsilon());
  const bool lock_zero = std::abs(e2) <= lock, lock_pi = std::abs(e2 - pi) <= lock;
  const Real half_sum = std::atan2(b, a), half_difference = std::atan2(d, c);
  if (!lock_zero && !lock_pi) {
    e1 = half_sum - half_difference;
    e3 = half_sum + half_difference;
  } else {
    // The intrinsic third angle (the extrinsic first) is set to 0.
    e1 = 0;
    e3 = lock_zero ? Real(2) * half_sum : Real(2) * half_difference;
  }
  if (!proper) {
    e3 *= sign;
    e2 -= pi / Real(2);
  }
  vector3<Real> angles(e3, e2, e1);
  for (int n = 0; n < 3; ++n) {
    if (angles(n) < -pi) angles(n) += Real(2) * pi;
    else if (angles(n) > pi) angles(n) -= Real(2) * pi;
  }
  return angles;
}

/// Linear interpolation of Euler angles, (1 − h)·a0 + h·a1, angle by angle.
template <std::floating_point Real>
vector3<Real> euler_lerp(const vector3<Real>& a0, const vector3<Real>& a1, Real h) {
  return (Real(1) - h) * a0 + h * a1;
}

/// The rotation at h along the linear interpolation of the Euler angles of q0 and q1 in
/// `order`: each angle of q1 is moved by a multiple of 2π to within π of q0's, the angles are
/// lerped and turned back into a quaternion. This is what animation tools did before
/// quaternions: it depends on the order, is not constant speed, and near gimbal lock (b near
/// ±π/2, or 0 and π for proper orders) a small rotation can swing a and c by large amounts —
/// shown honestly, not hidden.
template <std::floating_point Real>
quaternion<Real> euler_lerp(const quaternion<Real>& q0, const quaternion<Real>& q1, Real h, euler_order order) {
  constexpr Real two_pi = Real(2) * std::numbers::pi_v<Real>;
  const vector3<Real> a0 = to_euler(q0, order);
  vector3<Real> a1 = to_euler(q1, order);
  for (int n = 0; n < 3; ++n) a1(n) -= two_pi * std::round((a1(n) - a0(n)) / two_pi);
  return from_euler(euler_lerp(a0, a1, h), order);
}

} // namespace gapless::rotation
