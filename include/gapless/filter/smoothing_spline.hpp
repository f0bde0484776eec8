// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Penalised smoothing splines of order 2m (cubic m = 2, quintic m = 3) in the spirit of
/// Woltring's GCVSPL (1986), with the smoothing chosen from a given λ, a given error variance,
/// generalised cross-validation, the true predicted mean-squared error or a given number of
/// degrees of freedom. O(n) per λ with band matrices.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "gapless/core/error.hpp"
#include "gapless/filter/detail/symmetric_band.hpp"
#include "gapless/interp/concepts.hpp"
#include "gapless/interp/cubic_spline.hpp"
#include "gapless/interp/detail/knots.hpp"
#include "gapless/interp/quintic_spline.hpp"

namespace gapless::filter {

/// The spline's order 2m: `cubic` (m = 2, penalty ∫ s''², degree 3) or `quintic` (m = 3,
/// penalty ∫ s'''², degree 5). The enumerator's value is m, GCVSPL's "half order" M.
enum class spline_order : int { cubic = 2, quintic = 3 };

/// Smoothing fixed by the caller: λ ≥ 0 in Σ wᵢ(xᵢ − s(tᵢ))² + λ ∫ (s⁽ᵐ⁾)² dt. For the cubic
/// this is SciPy's `make_smoothing_spline(t, x, w, lam)` λ and GCVSPL's p (mode 1). λ = 0
/// interpolates (the natural spline through the data).
struct given_lambda {
  double lambda = 0;
};

/// Smoothing chosen so that the residual variance equals a known error variance σ² of a
/// unit-weight sample: the smallest λ on the search range with
///   Σ wᵢ(xᵢ − s(tᵢ))² / (n − tr A(λ)) = σ²
/// (the left side is GCVSPL's "Gauss–Markov error variance" WK(6); the rule is the
/// discrepancy principle of Reinsch 1967 with the residual's degrees of freedom n − tr A in
/// place of n). If even the least-squares polynomial of degree m − 1 leaves less variance than
/// σ², the result is that polynomial's limit (the top of the search range).
struct given_variance {
  double variance = 0;
};

/// How `generalized_cross_validation` searches λ.
enum class gcv_search {
  /// A grid of half decades in λ over the whole useful range (from interpolation to the
  /// polynomial limit), then Brent's bounded minimisation in log λ around the best grid point,
  /// to ~1e-9 relative in λ: finds the global minimum on the grid's resolution.
  global,
  /// SciPy 1.10 `make_smoothing_spline(t, x)` exactly: Brent's bounded minimisation
  /// (`minimize_scalar(bounds=(0, n), method='Bounded')`, absolute tolerance 1e-5) in λ
  /// itself over [0, n]. Reproduces SciPy's λ, including where SciPy stops at a local
  /// minimum, at the bound n, or is only accurate to ±1e-5 (small λ, e.g. t in seconds).
  scipy_compatible,
};

/// Smoothing chosen by generalised cross-validation (Craven & Wahba 1979; GCVSPL mode 2):
/// λ minimises GCV(λ) = n·RSS / (n − tr A(λ))², RSS = Σ wᵢ(xᵢ − s(tᵢ))², A the influence
/// ("hat") matrix of the fit, tr A from the band of a matrix inverse (Hutchinson & de Hoog
/// 1985). For unit weights this is SciPy's criterion.
struct generalized_cross_validation {
  gcv_search search = gcv_search::global;
};

/// Smoothing chosen by the true predicted mean-squared error with a known error variance σ²
/// (Craven & Wahba 1979, the unbiased risk estimate; GCVSPL mode 3): λ minimises
///   R(λ) = RSS/n − σ²·(1 − 2·tr A(λ)/n),
/// whose expectation is (1/n)·Σ wᵢ(s(tᵢ) − f(tᵢ))² for the true signal f.
struct predicted_mse {
  double variance = 0;
};

/// Smoothing chosen by the effective number of degrees of freedom tr A(λ), between m (the
/// least-squares polynomial) and n (interpolation) (GCVSPL mode 4, which states n − tr A).
struct given_degrees_of_freedom {
  double degrees_of_freedom = 0;
};

/// How λ is chosen.
using smoothing_criterion =
    std::variant<given_lambda, given_variance, generalized_cross_validation, predicted_mse, given_degrees_of_freedom>;

namespace detail {

/// The penalised problem in Reinsch's form, generalised to order 2m (Reinsch 1967 for m = 2;
/// the divided-difference formulation of Lyche, Schumaker & Sepehrnoori 1983 and Woltring
/// 1986). The minimiser is the natural spline of degree 2m − 1 with knots tᵢ; with
///   D — the (n − m) × n matrix of m-th divided differences, (D g)ⱼ = [tⱼ, …, tⱼ₊ₘ] g,
///   P — the Gram matrix ∫ Mⱼ Mₖ / (m!)² of the order-m B-splines Mⱼ normalised to ∫ Mⱼ = 1
///       (Peano's kernel of the divided difference: (D s)ⱼ = (1/m!)·∫ Mⱼ s⁽ᵐ⁾, and the natural
///       spline's s⁽ᵐ⁾ lies in the span of the Mⱼ: s⁽ᵐ⁾ = Σ uⱼ Mⱼ / m!),
/// the fitted values are g = x − λ W⁻¹ Dᵀ u with (P + λ D W⁻¹ Dᵀ) u = D x, a symmetric
/// positive definite band system of half-bandwidth m. The residual's degrees of freedom are
/// n − tr A = λ·tr((P + λ D W⁻¹ Dᵀ)⁻¹ D W⁻¹ Dᵀ), computed directly (no cancellation near
/// λ = 0) from the central band of the inverse.
template <class C>
class penalized_natural_spline {
public:
  struct statistics {
    C lambda = 0;
    C rss = 0;          // Σ wᵢ (xᵢ − gᵢ)²
    C residual_dof = 0; // n − tr A
    bool ok = true;     // false when the band system was not numerically positive definite
  };

  penalized_natural_spline(std::vector<C> t, std::vector<C> x, std::vector<C> w, std::size_t m)
      : t_(std::move(t)), x_(std::move(x)), w_(std::move(w)), m_(m), rows_(t_.size() - m),
        d_(rows_ * (m + 1)), p_(rows_, m), c_(rows_, m), work_(rows_, m), inverse_(rows_, m), u_(rows_),
        dx_(rows_) {
    for (std::size_t j = 0; j < rows_; ++j)
      for (std::size_t k = 0; k <= m_; ++k) {
        C prod = 1;
        for (std::size_t l = 0; l <= m_; ++l)
          if (l != k) prod *= t_[j + k] - t_[j + l];
        d_[j * (m_ + 1) + k] = C(1) / prod;
      }
    for (std::size_t j = 0; j < rows_; ++j) {
      C v = 0;
      for (std::size_t k = 0; k <= m_; ++k) v += d_[j * (m_ + 1) + k] * x_[j + k];
      dx_[j] = v;
      for (std::size_t s = 0; s <= m_ && j + s < rows_; ++s) {
        C e = 0;
        for (std::size_t k = s; k <= m_; ++k) e += d_[j * (m_ + 1) + k] * d_[(j + s) * (m_ + 1) + k - s] / w_[j + k];
        c_(j, s) = e;
      }
    }
    build_gram();
    C trace_p = 0, trace_c = 0;
    for (std::size_t j = 0; j < rows_; ++j) {
      trace_p += p_(j, 0);
      trace_c += c_(j, 0);
    }
    scale_ = trace_p / trace_c;
  }

  std::size_t size() const noexcept { return t_.size(); }
  /// tr P / tr (D W⁻¹ Dᵀ): the λ at which both parts of the system weigh alike; the search
  /// ranges are relative to it, so they do not depend on the units of t and x.
  C scale() const noexcept { return scale_; }

  /// Solves for `lambda`; writes the fitted values when `fitted` is not empty. O(n·m²).
  statistics evaluate(C lambda, std::span<C> fitted = {}) {
    statistics st;
    st.lambda = lambda;
    if (lambda == C(0)) {
      if (!fitted.empty()) std::copy(x_.begin(), x_.end(), fitted.begin());
      return st;
    }
    for (std::size_t j = 0; j < rows_; ++j)
      for (std::size_t s = 0; s <= m_; ++s) work_(j, s) = p_(j, s) + lambda * c_(j, s);
    if (!work_.factorize()) {
      st.ok = false;
      return st;
    }
    std::copy(dx_.begin(), dx_.end(), u_.begin());
    work_.solve(u_);
    const std::size_t n = t_.size();
    for (std::size_t i = 0; i < n; ++i) {
      C v = 0; // (Dᵀ u)ᵢ
      const std::size_t j0 = i >= m_ ? i - m_ : 0, j1 = std::min(i, rows_ - 1);
      for (std::size_t j = j0; j <= j1; ++j) v += d_[j * (m_ + 1) + (i - j)] * u_[j];
      const C r = lambda * v / w_[i];
      st.rss += w_[i] * r * r;
      if (!fitted.empty()) fitted[i] = x_[i] - r;
    }
    work_.inverse_band(inverse_);
    C tr = 0;
    for (std::size_t j = 0; j < rows_; ++j) {
      tr += inverse_(j, 0) * c_(j, 0);
      for (std::size_t s = 1; s <= m_ && j + s < rows_; ++s) tr += C(2) * inverse_(j, s) * c_(j, s);
    }
    st.residual_dof = lambda * tr;
    st.ok = std::isfinite(st.rss) && std::isfinite(st.residual_dof);
    return st;
  }

private:
  // Normalised B-spline of order m (degree m − 1) on the knots t[j … j+m] at u (Cox–de Boor).
  C normalized_bspline(std::size_t j, C u) const noexcept {
    C n[4] = {0, 0, 0, 0}; // m ≤ 3
    for (std::size_t k = 0; k < m_; ++k) n[k] = (t_[j + k] <= u && u < t_[j + k + 1]) ? C(1) : C(0);
    for (std::size_t order = 2; order <= m_; ++order)
      for (std::size_t k = 0; k + order <= m_; ++k) {
        const C left = (u - t_[j + k]) / (t_[j + k + order - 1] - t_[j + k]);
        const C right = (t_[j + k + order] - u) / (t_[j + k + order] - t_[j + k + 1]);
        n[k] = left * n[k] + right * n[k + 1];
      }
    return n[0] * C(static_cast<int>(m_)) / (t_[j + m_] - t_[j]);
  }

  // P = G / (m!)², G exact by Gauss–Legendre with m nodes per interval (degree 2m − 2).
  void build_gram() {
    const C r3 = C(1) / std::sqrt(C(3)), r35 = std::sqrt(C(3) / C(5));
    const C nodes2[2] = {-r3, r3}, weights2[2] = {1, 1};
    const C nodes3[3] = {-r35, 0, r35}, weights3[3] = {C(5) / C(9), C(8) / C(9), C(5) / C(9)};
    const C* nodes = m_ == 2 ? nodes2 : nodes3;
    const C* weights = m_ == 2 ? weights2 : weights3;
    C factorial = 1;
    for (std::size_t k = 2; k <= m_; ++k) factorial *= C(static_cast<int>(k));
    const C norm = C(1) / (factorial * factorial);
    C values[3][3];
    for (std::size_t i = 0; i + 1 < t_.size(); ++i) {
      const std::size_t j0 = i + 1 >= m_ ? i + 1 - m_ : 0, j1 = std::min(i, rows_ - 1);
      if (j0 > j1) continue;
      const C half = (t_[i + 1] - t_[i]) / 2, mid = (t_[i + 1] + t_[i]) / 2;
      for (std::size_t q = 0; q < m_; ++q)
        for (std::size_t j = j0; j <= j1; ++j) values[q][j - j0] = normalized_bspline(j, mid + half * nodes[q]);
      for (std::size_t j = j0; j <= j1; ++j)
        for (std::size_t k = j; k <= j1; ++k) {
          C integral = 0;
          for (std::size_t q = 0; q < m_; ++q) integral += weights[q] * values[q][j - j0] * values[q][k - j0];
          p_(j, k - j) += norm * half * integral;
        }
    }
  }

  std::vector<C> t_, x_, w_;
  std::size_t m_, rows_;
  std::vector<C> d_; // divided-difference coefficients, m + 1 per row
  symmetric_band<C> p_, c_, work_, inverse_;
  std::vector<C> u_, dx_;
  C scale_ = 1;
};

/// Brent's bounded minimisation (Brent 1973, ch. 5; the exact steps of SciPy's
/// `optimize.minimize_scalar(method='Bounded')`, i.e. `fminbound`), with absolute tolerance
/// `xatol` and at most `max_evaluations` evaluations. Returns the best point found.
template <class F>
double bounded_brent(F&& f, double lower, double upper, double xatol, int max_evaluations = 500) {
  const double sqrt_eps = std::sqrt(2.2e-16);
  const double golden_mean = 0.5 * (3.0 - std::sqrt(5.0));
  double a = lower, b = upper;
  double fulc = a + golden_mean * (b - a);
  double nfc = fulc, xf = fulc;
  double rat = 0.0, e = 0.0;
  double x = xf;
  double fx = f(x);
  int evaluations = 1;
  double ffulc = fx, fnfc = fx;
  double xm = 0.5 * (a + b);
  double tol1 = sqrt_eps * std::abs(xf) + xatol / 3.0;
  double tol2 = 2.0 * tol1;
  const auto sign = [](double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); };
  while (std::abs(xf - xm) > (tol2 - 0.5 * (b - a))) {
    bool golden = true;
    if (std::abs(e) > tol1) {
      golden = false;
      double r = (xf - nfc) * (fx - ffulc);
      double q = (xf - fulc) * (fx - fnfc);
      double p = (xf - fulc) * q - (xf - nfc) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      r = e;
      e = rat;
      if (std::abs(p) < std::abs(0.5 * q * r) && p > q * (a - xf) && p < q * (b - xf)) {
        rat = p / q;
        x = xf + rat;
        if ((x - a) < tol2 || (b - x) < tol2) {
          const double si = sign(xm - xf) + ((xm - xf) == 0 ? 1.0 : 0.0);
          rat = tol1 * si;
        }
      } else {
        golden = true;
      }
    }
    if (golden) {
      e = xf >= xm ? a - xf : b - xf;
      rat = golden_mean * e;
    }
    const double si = sign(rat) + (rat == 0 ? 1.0 : 0.0);
    x = xf + si * std::max(std::abs(rat), tol1);
    const double fu = f(x);
    ++evaluations;
    if (fu <= fx) {
      if (x >= xf)
        a = xf;
      else
        b = xf;
      fulc = nfc;
      ffulc = fnfc;
      nfc = xf;
      fnfc = fx;
      xf = x;
      fx = fu;
    } else {
      if (x < xf)
        a = x;
      else
        b = x;
      if (fu <= fnfc || nfc == xf) {
        fulc = nfc;
        ffulc = fnfc;
        nfc = x;
        fnfc = fu;
      } else if (fu <= ffulc || fulc == xf || fulc == nfc) {
        fulc = x;
        ffulc = fu;
      }
    }
    xm = 0.5 * (a + b);
    tol1 = sqrt_eps * std::abs(xf) + xatol / 3.0;
    tol2 = 2.0 * tol1;
    if (evaluations >= max_evaluations) break;
  }
  return xf;
}

inline std::string smoothing_number(double v) { return interp::detail::number(v); }

} // namespace detail

/// How a smoothing spline is fitted: the criterion that chooses λ, and the samples' weights
/// (empty: all 1).
template <std::floating_point Real>
struct smoothing_options {
  smoothing_criterion smoothing = generalized_cross_validation{};
  std::vector<Real> weights = {};
};

/// A smoothing spline of order 2m through one channel: the minimiser over all functions with
/// square-integrable m-th derivative of
///   Σᵢ wᵢ·(xᵢ − s(tᵢ))² + λ·∫_{t₀}^{tₙ₋₁} (s⁽ᵐ⁾(t))² dt,
/// which is the natural spline of degree 2m − 1 with knots tᵢ (Schoenberg 1964; Reinsch
/// 1967). Scaling: the residual sum is not divided by n, weights are not squared; for the
/// cubic this is exactly SciPy 1.10 `make_smoothing_spline(t, x, w, lam)` and GCVSPL's p
/// (Woltring 1986, whose WK(4) is the same λ).
///
/// λ comes from `options::smoothing` (see the criteria above). Solved in Reinsch's band form
/// generalised to order 2m (see detail::penalized_natural_spline): O(n·m²) per λ; a search
/// evaluates ~40–80 λ. Every fit, statistic and search runs in double (long double for long
/// double data), whatever Real is; so is the stored curve, the natural cubic
/// (interp::cubic_spline, `natural{}`) or quintic (interp::quintic_spline, `natural{}`) spline
/// through the fitted values — which is the smoothing spline itself. Results are rounded to
/// Real.
/// Outside [t₀, tₙ₋₁] the end pieces are extended, as SciPy's `BSpline` does.
///
/// Weights: wᵢ ≥ 0 (empty: all 1). A sample with weight 0 is ignored: the spline is fitted
/// to the others, n counts only those, and s(tᵢ) is the spline's value there (outside the
/// weighted samples' range that is an end piece's extension).
///
/// Preconditions (gapless::invalid_argument otherwise): t, x (and weights) of equal length;
/// finite; t strictly increasing; at least 2m positive weights (GCVSPL's n ≥ 2m); criterion
/// values ≥ 0 (degrees of freedom within [m, n]).
///
/// The order is part of the type (`Order`, cubic by default; `quintic_smoothing_spline<Real>`
/// is the quintic), so evaluation calls the one curve it stores with no dispatch.
template <std::floating_point Real = double, spline_order Order = spline_order::cubic>
class smoothing_spline {
public:
  using value_type = Real;
  /// The arithmetic of fitting and searching.
  using compute_type = std::conditional_t<(sizeof(Real) < sizeof(double)), double, Real>;
  /// Construction options:
  /// `quintic_smoothing_spline<>(t, x, {.smoothing = predicted_mse{.variance = 0.25}})`.
  using options = smoothing_options<Real>;
  static constexpr const char* name = "smoothing spline";
  /// m, GCVSPL's half order: 2 for the cubic, 3 for the quintic.
  static constexpr std::size_t half_order = static_cast<std::size_t>(Order);

  smoothing_spline(std::vector<Real> t, std::vector<Real> x, options opts = {})
      : smoothing_spline(fit(std::move(t), std::move(x), opts)) {}

  Real operator()(Real v) const noexcept { return Real(curve_(compute_type(v))); }
  Real prime(Real v) const noexcept { return Real(curve_.prime(compute_type(v))); }
  Real double_prime(Real v) const noexcept { return Real(curve_.double_prime(compute_type(v))); }
  /// Evaluates s (or a derivative) at sorted `points` into `out` (same size), O(n + points)
  /// (O(points·log n) when Real is narrower than compute_type).
  void evaluate(std::span<const Real> points, std::span<Real> out,
                interp::derivative d = interp::derivative::value) const noexcept {
    if constexpr (std::is_same_v<Real, compute_type>) {
      curve_.evaluate(points, out, d);
    } else {
      for (std::size_t k = 0; k < points.size(); ++k) {
        const compute_type v = compute_type(points[k]);
        out[k] = Real(d == interp::derivative::value ? curve_(v)
                      : d == interp::derivative::first ? curve_.prime(v)
                                                       : curve_.double_prime(v));
      }
    }
  }

  std::span<const Real> knots() const noexcept { return t_; }
  /// The data the spline was built from.
  std::span<const Real> values() const noexcept { return x_; }
  /// s(tᵢ) at every knot (also those with weight 0). O(n).
  std::vector<Real> fitted() const {
    std::vector<Real> out(t_.size());
    evaluate(t_, out);
    return out;
  }

  static constexpr spline_order order() noexcept { return Order; }
  /// The λ used (given or chosen).
  double lambda() const noexcept { return lambda_; }
  /// Number of samples with positive weight: the n of every statistic below.
  std::size_t samples_used() const noexcept { return used_; }
  /// Effective degrees of freedom tr A(λ), in [m, n] (n for λ = 0).
  double degrees_of_freedom() const noexcept { return double(used_) - residual_dof_; }
  /// Σ wᵢ (xᵢ − s(tᵢ))² over the used samples.
  double residual_sum_of_squares() const noexcept { return rss_; }
  /// RSS / n (GCVSPL WK(2)).
  double mean_squared_residual() const noexcept { return rss_ / double(used_); }
  /// RSS / (n − tr A), the error variance estimate (GCVSPL WK(6)); empty when λ = 0.
  std::optional<double> residual_variance() const noexcept {
    if (!(residual_dof_ > 0)) return std::nullopt;
    return rss_ / residual_dof_;
  }
  /// n·RSS / (n − tr A)² (GCVSPL WK(1); SciPy's criterion for unit weights); empty when λ = 0.
  std::optional<double> gcv_score() const noexcept {
    if (!(residual_dof_ > 0)) return std::nullopt;
    return double(used_) * rss_ / (residual_dof_ * residual_dof_);
  }
  /// The unbiased estimate RSS/n − σ²·(1 − 2·tr A/n) of the true mean-squared error for a
  /// known error variance σ² (GCVSPL WK(5) in mode 3).
  double predicted_mse_estimate(double variance) const noexcept {
    const double n = double(used_);
    return rss_ / n - variance * (1.0 - 2.0 * degrees_of_freedom() / n);
  }

private:
  using system_type = detail::penalized_natural_spline<compute_type>;
  // The natural spline of degree 2m − 1 through the fitted values: the smoothing spline itself.
  using curve_type = std::conditional_t<Order == spline_order::cubic, interp::cubic_spline<compute_type>,
                                        interp::quintic_spline<compute_type>>;

  struct fit_result {
    std::vector<Real> t, x;
    std::size_t used;
    double lambda, rss, residual_dof;
    curve_type curve;
  };
  explicit smoothing_spline(fit_result r)
      : t_(std::move(r.t)), x_(std::move(r.x)), used_(r.used), lambda_(r.lambda), rss_(r.rss),
        residual_dof_(r.residual_dof), curve_(std::move(r.curve)) {}

  static fit_result fit(std::vector<Real> t, std::vector<Real> x, const options& opts) {
    constexpr std::size_t m = half_order;
    interp::detail::check_knots<Real>(name, t, x, 2);
    const std::size_t n_all = t.size();
    if (!opts.weights.empty() && opts.weights.size() != n_all)
      gapless::detail::fail(std::string(name) + ": " + std::to_string(opts.weights.size()) + " weights for " +
                            std::to_string(n_all) + " samples; expected one weight per sample (or none)");
    std::vector<compute_type> tc, xc, wc;
    for (std::size_t i = 0; i < n_all; ++i) {
      const Real w = opts.weights.empty() ? Real(1) : opts.weights[i];
      gapless::detail::expects(std::isfinite(w) && w >= Real(0), [&] {
        return std::string(name) + ": weight w[" + std::to_string(i) + "] = " + detail::smoothing_number(double(w)) +
               " at t = " + detail::smoothing_number(double(t[i])) + "; expected a finite weight >= 0";
      });
      if (w > Real(0)) {
        tc.push_back(compute_type(t[i]));
        xc.push_back(compute_type(x[i]));
        wc.push_back(compute_type(w));
      }
    }
    gapless::detail::expects(tc.size() >= 2 * m, [&] {
      return std::string(name) + ": the " + (m == 2 ? "cubic" : "quintic") + " smoothing spline needs at least " +
             std::to_string(2 * m) + " samples with positive weight, got " + std::to_string(tc.size());
    });
    std::vector<compute_type> used_t = tc;
    system_type system(std::move(tc), std::move(xc), std::move(wc), m);
    const std::size_t used = system.size();
    const compute_type lambda = std::visit([&](const auto& c) { return choose(system, m, c); }, opts.smoothing);
    std::vector<compute_type> g(used);
    const auto st = system.evaluate(lambda, g);
    gapless::detail::expects(st.ok, [&] {
      return std::string(name) + ": the band system is not numerically positive definite at lambda = " +
             detail::smoothing_number(double(lambda)) + "; expected a smaller lambda or better-spaced knots";
    });
    fit_result r{std::move(t), std::move(x), used, double(st.lambda), double(st.rss), double(st.residual_dof),
                 make_curve(std::move(used_t), std::move(g))};
    return r;
  }
  static curve_type make_curve(std::vector<compute_type> t, std::vector<compute_type> g) {
    if constexpr (Order == spline_order::cubic)
      return curve_type(std::move(t), std::move(g), {.boundary = interp::natural{}});
    else
      return curve_type(std::move(t), std::move(g), {.ends = interp::natural{}});
  }

  // The search range in log10(λ / scale): from near interpolation (10⁻⁶) to beyond the
  // polynomial limit (the lowest non-polynomial mode is damped once λ/scale ≫ n^(2m)).
  static std::pair<double, double> log_range(const system_type& s, std::size_t m) {
    const double top = 2.0 * double(m) * std::log10(double(s.size())) + 1.0;
    return {-6.0, top};
  }
  static compute_type at(const system_type& s, double log_ratio) {
    return s.scale() * compute_type(std::pow(10.0, log_ratio));
  }

  // Minimises `criterion` over log λ: half-decade grid, then bounded Brent around the best.
  template <class Criterion>
  static compute_type minimise(system_type& s, std::size_t m, Criterion&& criterion) {
    const auto [lo, hi] = log_range(s, m);
    const auto f = [&](double z) {
      const auto st = s.evaluate(at(s, z));
      const double v = st.ok ? criterion(st) : std::numeric_limits<double>::infinity();
      return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
    };
    const double step = 0.5;
    const int count = static_cast<int>(std::ceil((hi - lo) / step)) + 1;
    int best = 0;
    double best_value = std::numeric_limits<double>::infinity();
    for (int k = 0; k < count; ++k) {
      const double v = f(lo + step * k);
      if (v < best_value) {
        best_value = v;
        best = k;
      }
    }
    const double a = lo + step * std::max(best - 1, 0), b = lo + step * std::min(best + 1, count - 1);
    const double z = detail::bounded_brent(f, a, b, 1e-9);
    return f(z) <= best_value ? at(s, z) : at(s, lo + step * best);
  }

  // Smallest λ on the range where `excess` (increasing in λ, as a rule) turns ≥ 0: the first
  // sign change on the half-decade grid, then bisection in log λ.
  template <class Excess>
  static compute_type first_root(system_type& s, std::size_t m, Excess&& excess) {
    const auto [lo, hi] = log_range(s, m);
    const auto g = [&](double z) {
      const auto st = s.evaluate(at(s, z));
      return st.ok ? excess(st) : std::numeric_limits<double>::infinity();
    };
    const double step = 0.5;
    double a = lo;
    if (g(a) >= 0) return at(s, lo);
    double b = a;
    for (;;) {
      b = std::min(a + step, hi);
      if (g(b) >= 0) break;
      if (b >= hi) return at(s, hi);
      a = b;
    }
    for (int k = 0; k < 200 && b - a > 1e-12; ++k) {
      const double mid = 0.5 * (a + b);
      if (g(mid) >= 0)
        b = mid;
      else
        a = mid;
    }
    return at(s, 0.5 * (a + b));
  }

  static void check_value(const char* what, double v) {
    gapless::detail::expects(std::isfinite(v) && v >= 0, [&] {
      return std::string(name) + ": " + what + " = " + detail::smoothing_number(v) + "; expected a finite value >= 0";
    });
  }

  static compute_type choose(system_type&, std::size_t, const given_lambda& c) {
    check_value("given_lambda.lambda", c.lambda);
    return compute_type(c.lambda);
  }
  static compute_type choose(system_type& s, std::size_t m, const given_variance& c) {
    check_value("given_variance.variance", c.variance);
    const double variance = c.variance;
    return first_root(s, m, [variance](const auto& st) { return double(st.rss / st.residual_dof) - variance; });
  }
  static compute_type choose(system_type& s, std::size_t m, const generalized_cross_validation& c) {
    const double n = double(s.size());
    const auto gcv = [n](const auto& st) { return n * double(st.rss) / double(st.residual_dof * st.residual_dof); };
    if (c.search == gcv_search::global) return minimise(s, m, gcv);
    const auto f = [&](double lambda) {
      const auto st = s.evaluate(compute_type(lambda));
      const double v = st.ok ? gcv(st) : std::numeric_limits<double>::infinity();
      return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
    };
    return compute_type(detail::bounded_brent(f, 0.0, n, 1e-5));
  }
  static compute_type choose(system_type& s, std::size_t m, const predicted_mse& c) {
    check_value("predicted_mse.variance", c.variance);
    const double n = double(s.size()), variance = c.variance;
    return minimise(s, m, [n, variance](const auto& st) {
      const double trace = n - double(st.residual_dof);
      return double(st.rss) / n - variance * (1.0 - 2.0 * trace / n);
    });
  }
  static compute_type choose(system_type& s, std::size_t order_m, const given_degrees_of_freedom& c) {
    const double n = double(s.size()), m = double(order_m), dof = c.degrees_of_freedom;
    gapless::detail::expects(std::isfinite(dof) && dof >= m && dof <= n, [&] {
      return std::string(name) + ": given_degrees_of_freedom = " + detail::smoothing_number(dof) +
             "; expected a value in [" + detail::smoothing_number(m) + ", " + detail::smoothing_number(n) +
             "] (m and the number of weighted samples)";
    });
    if (dof == n) return compute_type(0);
    return first_root(s, order_m, [n, dof](const auto& st) { return dof - (n - double(st.residual_dof)); });
  }

  std::vector<Real> t_, x_;
  std::size_t used_ = 0;
  double lambda_ = 0, rss_ = 0, residual_dof_ = 0;
  curve_type curve_;
};

/// The quintic smoothing spline (m = 3), as Nexus's Woltring filter and GCVSPL's M = 3 use.
template <std::floating_point Real = double>
using quintic_smoothing_spline = smoothing_spline<Real, spline_order::quintic>;

/// The smoothing spline's values s(tᵢ) at the knots:
/// `smoothing_spline<Real, Order>(t, x, opts).fitted()` (`smooth<spline_order::quintic>(t, x)`
/// for the quintic). Same preconditions and cost as the constructor.
template <spline_order Order = spline_order::cubic, std::floating_point Real>
std::vector<Real> smooth(std::vector<Real> t, std::vector<Real> x, smoothing_options<Real> opts = {}) {
  return smoothing_spline<Real, Order>(std::move(t), std::move(x), std::move(opts)).fitted();
}

} // namespace gapless::filter
