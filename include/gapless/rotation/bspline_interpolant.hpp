// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The cumulative cubic B-spline on SO(3) of Kim, Kim & Shin (1995).

#include <array>
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "gapless/rotation/concepts.hpp"
#include "gapless/rotation/detail/knots.hpp"
#include "gapless/rotation/quaternion.hpp"

namespace gapless::rotation {

namespace detail {

/// The four cubic B-spline basis functions that are non-zero on the span [U[2], U[3]] of the
/// six knots U[0..5], with their first and second derivatives at v: ders[d][r] is the d-th
/// derivative of the r-th of them (Piegl & Tiller, The NURBS Book, 2nd ed., algorithm A2.3).
template <std::floating_point Real>
std::array<std::array<Real, 4>, 3> cubic_basis(const std::array<Real, 6>& U, Real v) noexcept {
  constexpr int p = 3, span = 2, n = 2;
  Real ndu[p + 1][p + 1], left[p + 1], right[p + 1], a[2][p + 1];
  ndu[0][0] = 1;
  for (int j = 1; j <= p; ++j) {
    left[j] = v - U[static_cast<std::size_t>(span + 1 - j)];
    right[j] = U[static_cast<std::size_t>(span + j)] - v;
    Real saved = 0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const Real temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  std::array<std::array<Real, 4>, 3> ders{};
  for (int j = 0; j <= p; ++j) ders[0][static_cast<std::size_t>(j)] = ndu[j][p];
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1;
    for (int k = 1; k <= n; ++k) {
      Real d = 0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = r - 1 <= pk ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      ders[static_cast<std::size_t>(k)][static_cast<std::size_t>(r)] = d;
      std::swap(s1, s2);
    }
  }
  Real factor = p;
  for (std::size_t k = 1; k <= n; ++k) {
    for (auto& value : ders[k]) value *= factor;
    factor *= Real(p - static_cast<int>(k));
  }
  return ders;
}

} // namespace detail

/// The cumulative cubic B-spline on SO(3) (Kim, Kim & Shin 1995, "A general construction
/// scheme for unit quaternion curves with simple high order derivatives", SIGGRAPH '95,
/// eq. 4–6) with the knots qᵢ as control points: on [tᵢ, tᵢ₊₁]
///   q(t) = qᵢ₋₁ · Π_{j=1..3} exp(B̃ⱼ(t)·ωᵢ₊ⱼ₋₁),  ωₖ = log(qₖ₋₁⁻¹qₖ),
/// with the cumulative basis B̃ⱼ = Σ_{l≥j} Nᵢ₋₁₊ₗ of the cubic B-spline basis Nₖ whose
/// breakpoints are the knot times (Nₖ is centred on tₖ; for even spacing B̃₁ = (5 + 3u − 3u² +
/// u³)/6, B̃₂ = (1 + 3u + 3u² − 2u³)/6, B̃₃ = u³/6). C² in t for any spacing; it approximates:
/// it does not pass through the knots (for even spacing q(tᵢ) is near the blend
/// (qᵢ₋₁ + 4qᵢ + qᵢ₊₁)/6).
///
/// End handling: one phantom control point at each end continues the end piece's rotation,
/// q₋₁ = q₀q₁⁻¹q₀ and qₙ = qₙ₋₁qₙ₋₂⁻¹qₙ₋₁ (so ω₀ = ω₁ and ωₙ = ωₙ₋₁), and two phantom
/// breakpoints at each end continue the end spacing. Hence a constant angular velocity
/// (knots exp(t·w) at evenly spaced t) is reproduced exactly over the whole range [t₀, tₙ₋₁],
/// and the curve starts and ends at q₀ and qₙ₋₁ whenever the end pieces turn at a constant
/// rate. With uneven spacing a constant rate is reproduced only up to the offset between tₖ
/// and the Greville abscissa (tₖ₋₁ + tₖ + tₖ₊₁)/3.
///
/// Angular velocity and acceleration are analytic (`detail::exp_product`: the derivative of
/// a product of exponentials with fixed axes). Outside [t₀, tₙ₋₁] the end pieces' polynomials
/// are extended. Construction O(n), evaluation O(log n), no allocation.
template <std::floating_point Real = double>
class bspline_interpolant {
public:
  using value_type = Real;
  struct options {};
  static constexpr std::size_t minimum_points = 2;
  static constexpr const char* name = "cumulative B-spline";

  bspline_interpolant(std::vector<Real> t, std::vector<quaternion<Real>> q, options = {})
      : t_(std::move(t)), q_(std::move(q)) {
    detail::prepare_knots(t_, q_, minimum_points, name);
    const std::size_t n = t_.size();
    // Control points P₋₁ … Pₙ stored at index k + 1; breakpoints τ₋₂ … τₙ₊₁ at index k + 2.
    control_.resize(n + 2);
    control_[0] = (q_[0] * q_[1].conjugate() * q_[0]).normalized();
    for (std::size_t k = 0; k < n; ++k) control_[k + 1] = q_[k];
    control_[n + 1] = (q_[n - 1] * q_[n - 2].conjugate() * q_[n - 1]).normalized();
    for (std::size_t k = 1; k < control_.size(); ++k)
      if (control_[k].dot(control_[k - 1]) < 0) control_[k].coeffs() = -control_[k].coeffs();
    omega_.resize(n + 2);
    omega_[0] = vector3<Real>::Zero();
    for (std::size_t k = 1; k < control_.size(); ++k)
      omega_[k] = log(quaternion<Real>(control_[k - 1].conjugate() * control_[k]));
    breaks_.resize(n + 4);
    const Real first = t_[1] - t_[0], last = t_[n - 1] - t_[n - 2];
    breaks_[0] = t_[0] - Real(2) * first;
    breaks_[1] = t_[0] - first;
    for (std::size_t k = 0; k < n; ++k) breaks_[k + 2] = t_[k];
    breaks_[n + 2] = t_[n - 1] + last;
    breaks_[n + 3] = t_[n - 1] + Real(2) * last;
  }

  quaternion<Real> operator()(Real v) const noexcept { return state(v).value; }
  vector3<Real> angular_velocity(Real v) const noexcept { return state(v).velocity; }
  vector3<Real> angular_acceleration(Real v) const noexcept { return state(v).acceleration; }

  std::span<const Real> knots() const noexcept { return t_; }
  /// The knot rotations (the control points), normalised and sign-continuous.
  std::span<const quaternion<Real>> rotations() const noexcept { return q_; }

private:
  detail::kinematics<Real> state(Real v) const noexcept {
    const std::size_t i = detail::piece<Real>(t_, v);
    std::array<Real, 6> U;
    for (std::size_t k = 0; k < 6; ++k) U[k] = breaks_[i + k]; // τᵢ₋₂ … τᵢ₊₃
    const auto N = detail::cubic_basis(U, v);                   // of Nᵢ₋₁ … Nᵢ₊₂
    std::array<Real, 3> b, db, ddb;
    for (std::size_t j = 0; j < 3; ++j) {
      b[j] = db[j] = ddb[j] = 0;
      for (std::size_t l = j + 1; l < 4; ++l) {
        b[j] += N[0][l];
        db[j] += N[1][l];
        ddb[j] += N[2][l];
      }
    }
    // ωᵢ, ωᵢ₊₁, ωᵢ₊₂ are stored at i + 1 … i + 3; Pᵢ₋₁ at i.
    return detail::exp_product<Real, 3>(control_[i], {omega_[i + 1], omega_[i + 2], omega_[i + 3]}, b, db, ddb);
  }

  std::vector<Real> t_;
  std::vector<quaternion<Real>> q_;
  std::vector<quaternion<Real>> control_;
  std::vector<vector3<Real>> omega_;
  std::vector<Real> breaks_;
};

} // namespace gapless::rotation
