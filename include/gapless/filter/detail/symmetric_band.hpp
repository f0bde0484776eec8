// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Symmetric positive definite band matrices: LDLᵀ factorisation, solves, and the central band
/// of the inverse (Hutchinson & de Hoog 1985), for the smoothing splines.

#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace gapless::filter::detail {

/// An n × n symmetric band matrix with half-bandwidth b, stored by rows as its upper band:
/// `(i, s)` is the element (i, i + s), s = 0 … b. After `factorize()` the same storage holds
/// A = Uᵀ·D·U with U unit upper triangular (its strict band in the s > 0 entries) and D
/// diagonal (in the s = 0 entries): the band Cholesky factorisation without square roots
/// (Golub & Van Loan, Matrix Computations, 4th ed., alg. 4.3.5 in band form), O(n·b²).
template <class C>
class symmetric_band {
public:
  symmetric_band() = default;
  symmetric_band(std::size_t n, std::size_t b) : n_(n), b_(b), a_(n * (b + 1), C(0)) {}

  std::size_t size() const noexcept { return n_; }
  std::size_t half_bandwidth() const noexcept { return b_; }
  C& operator()(std::size_t i, std::size_t s) noexcept { return a_[i * (b_ + 1) + s]; }
  C operator()(std::size_t i, std::size_t s) const noexcept { return a_[i * (b_ + 1) + s]; }

  /// Factorises in place. Returns false when a pivot is not positive and finite (the matrix is
  /// not numerically positive definite); the storage is then unspecified.
  bool factorize() noexcept {
    for (std::size_t j = 0; j < n_; ++j) {
      const std::size_t k0 = j >= b_ ? j - b_ : 0;
      C d = (*this)(j, 0);
      for (std::size_t k = k0; k < j; ++k) {
        const C u = (*this)(k, j - k);
        d -= u * u * (*this)(k, 0);
      }
      if (!(d > C(0)) || !std::isfinite(d)) return false;
      (*this)(j, 0) = d;
      for (std::size_t s = 1; s <= b_ && j + s < n_; ++s) {
        C v = (*this)(j, s);
        const std::size_t lo = j + s >= b_ ? j + s - b_ : 0;
        for (std::size_t k = (lo > k0 ? lo : k0); k < j; ++k)
          v -= (*this)(k, j - k) * (*this)(k, j + s - k) * (*this)(k, 0);
        (*this)(j, s) = v / d;
      }
    }
    return true;
  }

  /// Solves A·x = rhs in place (after `factorize()`), O(n·b).
  void solve(std::span<C> x) const noexcept {
    for (std::size_t j = 0; j < n_; ++j) {
      C v = x[j];
      for (std::size_t k = j >= b_ ? j - b_ : 0; k < j; ++k) v -= (*this)(k, j - k) * x[k];
      x[j] = v;
    }
    for (std::size_t j = 0; j < n_; ++j) x[j] /= (*this)(j, 0);
    for (std::size_t j = n_; j-- > 0;) {
      C v = x[j];
      for (std::size_t s = 1; s <= b_ && j + s < n_; ++s) v -= (*this)(j, s) * x[j + s];
      x[j] = v;
    }
  }

  /// The central band (|i − j| ≤ b) of A⁻¹, from the factors (after `factorize()`), written
  /// into `inverse` (same size and half-bandwidth). Hutchinson & de Hoog (1985, Numer. Math.
  /// 47, 99–106): Σ = A⁻¹ satisfies Σ = D⁻¹·U⁻ᵀ + (I − U)·Σ, so from the last row upwards
  ///   Σᵢ,ᵢ₊ₛ = −Σₖ Uᵢ,ᵢ₊ₖ·Σᵢ₊ₖ,ᵢ₊ₛ (s = b … 1),  Σᵢ,ᵢ = 1/Dᵢ − Σₖ Uᵢ,ᵢ₊ₖ·Σᵢ,ᵢ₊ₖ,
  /// which only reads band entries already computed. O(n·b²).
  void inverse_band(symmetric_band& inverse) const noexcept {
    const auto sigma = [&inverse](std::size_t i, std::size_t j) { return i <= j ? inverse(i, j - i) : inverse(j, i - j); };
    for (std::size_t i = n_; i-- > 0;) {
      const std::size_t reach = (n_ - 1 - i) < b_ ? n_ - 1 - i : b_;
      for (std::size_t s = reach; s >= 1; --s) {
        C v = 0;
        for (std::size_t k = 1; k <= reach; ++k) v -= (*this)(i, k) * sigma(i + k, i + s);
        inverse(i, s) = v;
      }
      C d = C(1) / (*this)(i, 0);
      for (std::size_t k = 1; k <= reach; ++k) d -= (*this)(i, k) * inverse(i, k);
      inverse(i, 0) = d;
    }
  }

private:
  std::size_t n_ = 0, b_ = 0;
  std::vector<C> a_;
};

} // namespace gapless::filter::detail
