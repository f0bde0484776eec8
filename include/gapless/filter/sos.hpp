// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Second-order sections (`sos`), the state of their cascade (`sos_state`), SciPy's
/// steady-state initial conditions (`sosfilt_zi`) and one-pass filtering (`sosfilt`).
///
/// A cascade of biquads in transposed direct form II, row for row the layout of SciPy's `sos`
/// array (b0 b1 b2 a0 a1 a2 with a0 = 1) and of MATLAB's `zp2sos` output. Design (design.hpp),
/// coefficients (`sos`), state (`sos_state`) and the filtering loops are separate, as in
/// iir1 / DSPFilters: the coefficients are an immutable value, the state is what moves.

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <concepts>
#include <cstddef>
#include <initializer_list>
#include <numbers>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "gapless/core/error.hpp"

namespace gapless::filter {

namespace detail {

/// A number for an error message, with up to ten significant digits (6, 0.25, 1e-07).
inline std::string number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

} // namespace detail

/// One second-order section H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²): one row of
/// SciPy's `sos` array. `a0` is kept for the row's shape and is always 1. A first-order
/// section has b2 = a2 = 0.
template <std::floating_point Real = double>
struct second_order_section {
  Real b0 = 1, b1 = 0, b2 = 0, a0 = 1, a1 = 0, a2 = 0;

  friend bool operator==(const second_order_section&, const second_order_section&) = default;
};

/// A cascade of 1 to `max_sections` second-order sections with a fixed capacity (no heap), as
/// returned by the designs in design.hpp.
///
/// Coefficients are those of SciPy's `output='sos'`: the overall gain sits in the first section
/// and the sections that hold the poles closest to the unit circle come last (SciPy
/// `zpk2sos`, pairing 'nearest'). Regular value type.
template <std::floating_point Real = double>
class sos {
public:
  using value_type = Real;
  using section = second_order_section<Real>;
  /// Enough for a band-pass or band-stop of order 10 (20 poles).
  static constexpr std::size_t max_sections = 10;

  /// The identity filter: one section 1 / 1.
  sos() = default;

  /// From rows b0 b1 b2 a0 a1 a2 (SciPy's `sos` array, MATLAB's `zp2sos`). Every row is
  /// divided by its a0. Throws `gapless::invalid_argument` for no rows, more than
  /// `max_sections` rows, a0 = 0 or a coefficient that is not finite.
  explicit sos(std::span<const std::array<Real, 6>> rows) {
    gapless::detail::expects(!rows.empty() && rows.size() <= max_sections, [&] {
      return "sos: needs 1 to " + std::to_string(max_sections) + " sections, got " + std::to_string(rows.size());
    });
    count_ = rows.size();
    for (std::size_t s = 0; s < rows.size(); ++s) {
      const auto& r = rows[s];
      for (std::size_t c = 0; c < 6; ++c)
        gapless::detail::expects(std::isfinite(r[c]), [&] {
          return "sos: coefficient " + std::to_string(c) + " of section " + std::to_string(s) + " is " +
                 detail::number(double(r[c])) + ", expected a finite number";
        });
      gapless::detail::expects(r[3] != Real(0), [&] {
        return "sos: a0 of section " + std::to_string(s) + " is 0; a section needs a0 != 0";
      });
      const Real a0 = r[3];
      sections_[s] = section{r[0] / a0, r[1] / a0, r[2] / a0, Real(1), r[4] / a0, r[5] / a0};
    }
  }

  sos(std::initializer_list<std::array<Real, 6>> rows)
      : sos(std::span<const std::array<Real, 6>>(rows.begin(), rows.size())) {}

  /// Number of sections.
  [[nodiscard]] std::size_t size() const noexcept { return count_; }

  [[nodiscard]] const section& operator[](std::size_t s) const noexcept { return sections_[s]; }

  [[nodiscard]] std::span<const section> sections() const noexcept { return {sections_.data(), count_}; }

  /// Order of the equivalent transfer function (b, a): 2·sections minus the first-order
  /// sections, counted as SciPy's `sosfiltfilt` does, min(#{b2 = 0}, #{a2 = 0}).
  [[nodiscard]] std::size_t order() const noexcept {
    std::size_t b2_zero = 0, a2_zero = 0;
    for (std::size_t s = 0; s < count_; ++s) {
      b2_zero += sections_[s].b2 == Real(0);
      a2_zero += sections_[s].a2 == Real(0);
    }
    return 2 * count_ - std::min(b2_zero, a2_zero);
  }

  /// Frequency response H(e^{jω}), ω = 2π·frequency_hz / rate_hz, evaluated in double.
  [[nodiscard]] std::complex<double> response(double frequency_hz, double rate_hz) const {
    const double w = 2.0 * std::numbers::pi * frequency_hz / rate_hz;
    const std::complex<double> z1 = std::polar(1.0, -w), z2 = z1 * z1;
    std::complex<double> h = 1.0;
    for (std::size_t s = 0; s < count_; ++s) {
      const auto& c = sections_[s];
      h *= (double(c.b0) + double(c.b1) * z1 + double(c.b2) * z2) / (1.0 + double(c.a1) * z1 + double(c.a2) * z2);
    }
    return h;
  }

  /// The gain at 0 Hz, Π (b0 + b1 + b2) / (1 + a1 + a2).
  [[nodiscard]] double dc_gain() const noexcept {
    double g = 1.0;
    for (std::size_t s = 0; s < count_; ++s) {
      const auto& c = sections_[s];
      g *= (double(c.b0) + double(c.b1) + double(c.b2)) / (1.0 + double(c.a1) + double(c.a2));
    }
    return g;
  }

  /// The same cascade with coefficients rounded to another scalar type.
  template <std::floating_point Other>
  [[nodiscard]] sos<Other> cast() const {
    std::array<std::array<Other, 6>, max_sections> rows{};
    for (std::size_t s = 0; s < count_; ++s) {
      const auto& c = sections_[s];
      rows[s] = {Other(c.b0), Other(c.b1), Other(c.b2), Other(1), Other(c.a1), Other(c.a2)};
    }
    return sos<Other>(std::span<const std::array<Other, 6>>(rows.data(), count_));
  }

  friend bool operator==(const sos& l, const sos& r) noexcept {
    return l.count_ == r.count_ && std::equal(l.sections_.begin(), l.sections_.begin() + std::ptrdiff_t(l.count_),
                                              r.sections_.begin());
  }

private:
  std::array<section, max_sections> sections_{};
  std::size_t count_ = 1;
};

/// The state of an `sos` cascade in transposed direct form II: two delay values per section,
/// (z[s][0], z[s][1]) exactly as SciPy's `zi` array of shape (sections, 2). Fixed capacity.
///
/// Default and `reset()` state is zero (the filter at rest). Regular value type.
template <std::floating_point Real = double>
class sos_state {
public:
  using value_type = Real;
  static constexpr std::size_t max_sections = sos<Real>::max_sections;

  sos_state() = default;

  /// A zero state for a cascade of `sections` sections (at most `max_sections`).
  explicit sos_state(std::size_t sections) : count_(sections) {
    gapless::detail::expects(sections >= 1 && sections <= max_sections, [&] {
      return "sos_state: needs 1 to " + std::to_string(max_sections) + " sections, got " + std::to_string(sections);
    });
  }

  /// A zero state shaped for `filter`.
  explicit sos_state(const sos<Real>& filter) : count_(filter.size()) {}

  /// Back to rest: every delay value 0. Idempotent.
  void reset() noexcept { z_ = {}; }

  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] std::array<Real, 2>& operator[](std::size_t s) noexcept { return z_[s]; }
  [[nodiscard]] const std::array<Real, 2>& operator[](std::size_t s) const noexcept { return z_[s]; }

  /// Every delay value multiplied by `factor` (SciPy's `zi * x[0]`).
  [[nodiscard]] sos_state scaled(Real factor) const noexcept {
    sos_state r = *this;
    for (std::size_t s = 0; s < count_; ++s) r.z_[s] = {z_[s][0] * factor, z_[s][1] * factor};
    return r;
  }

  friend bool operator==(const sos_state& l, const sos_state& r) noexcept {
    return l.count_ == r.count_ &&
           std::equal(l.z_.begin(), l.z_.begin() + std::ptrdiff_t(l.count_), r.z_.begin());
  }

private:
  std::array<std::array<Real, 2>, max_sections> z_{};
  std::size_t count_ = 1;
};

/// Steady-state initial conditions of the cascade for a unit step: the state the filter
/// would be in after an infinitely long input of 1. Filtering x from `sosfilt_zi(f).scaled(x[0])`
/// starts without a transient when x starts flat.
///
/// SciPy `sosfilt_zi` semantics: section s gets `lfilter_zi(b_s, a_s)` times the DC gain of
/// the sections before it. Per section the 2×2 system (I − Aᵀ) zi = b[1:] − a[1:]·b0 of
/// `lfilter_zi` is solved in closed form: zi0 = (B0 + B1) / (1 + a1 + a2), zi1 = B1 − a2·zi0.
/// Computed in double. Throws `gapless::invalid_argument` when a section has a pole at z = 1
/// (1 + a1 + a2 = 0), where no steady state exists. O(sections).
template <std::floating_point Real>
[[nodiscard]] sos_state<Real> sosfilt_zi(const sos<Real>& filter) {
  sos_state<Real> zi(filter);
  double scale = 1.0;
  for (std::size_t s = 0; s < filter.size(); ++s) {
    const auto& c = filter[s];
    const double b0 = double(c.b0), b1 = double(c.b1), b2 = double(c.b2), a1 = double(c.a1), a2 = double(c.a2);
    const double a_sum = 1.0 + a1 + a2;
    gapless::detail::expects(a_sum != 0.0, [&] {
      return "sosfilt_zi: section " + std::to_string(s) +
             " has a pole at z = 1 (1 + a1 + a2 = 0), so it has no steady state";
    });
    const double B0 = b1 - a1 * b0, B1 = b2 - a2 * b0;
    const double z0 = (B0 + B1) / a_sum;
    const double z1 = B1 - a2 * z0;
    zi[s] = {Real(scale * z0), Real(scale * z1)};
    scale *= (b0 + b1 + b2) / a_sum;
  }
  return zi;
}

namespace detail {

/// The per-sample loop of one cascade with a compile-time section count, so that the
/// coefficients and the state live in registers. Reads `in[0..n)` (or backwards from
/// `in[n-1]` when `Backward`), writes `out` in the same order (`in` may equal `out`).
/// The arithmetic is SciPy's `_sosfilt` line for line.
template <std::size_t S, bool Backward, class Real>
inline void cascade_fixed(const second_order_section<Real>* c, std::array<Real, 2>* state, const Real* in, Real* out,
                          std::size_t n) noexcept {
  Real b0[S], b1[S], b2[S], a1[S], a2[S], z0[S], z1[S];
#pragma GCC unroll 10
  for (std::size_t s = 0; s < S; ++s) {
    b0[s] = c[s].b0, b1[s] = c[s].b1, b2[s] = c[s].b2, a1[s] = c[s].a1, a2[s] = c[s].a2;
    z0[s] = state[s][0], z1[s] = state[s][1];
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = Backward ? n - 1 - k : k;
    Real v = in[i];
#pragma GCC unroll 10
    for (std::size_t s = 0; s < S; ++s) {
      const Real y = b0[s] * v + z0[s];
      z0[s] = b1[s] * v - a1[s] * y + z1[s];
      z1[s] = b2[s] * v - a2[s] * y;
      v = y;
    }
    out[i] = v;
  }
#pragma GCC unroll 10
  for (std::size_t s = 0; s < S; ++s) state[s] = {z0[s], z1[s]};
}

template <bool Backward, class Real>
inline void cascade(const sos<Real>& filter, sos_state<Real>& state, const Real* in, Real* out, std::size_t n) noexcept {
  const auto* c = filter.sections().data();
  auto* z = &state[0];
  switch (filter.size()) {
  case 1: cascade_fixed<1, Backward>(c, z, in, out, n); break;
  case 2: cascade_fixed<2, Backward>(c, z, in, out, n); break;
  case 3: cascade_fixed<3, Backward>(c, z, in, out, n); break;
  case 4: cascade_fixed<4, Backward>(c, z, in, out, n); break;
  case 5: cascade_fixed<5, Backward>(c, z, in, out, n); break;
  case 6: cascade_fixed<6, Backward>(c, z, in, out, n); break;
  case 7: cascade_fixed<7, Backward>(c, z, in, out, n); break;
  case 8: cascade_fixed<8, Backward>(c, z, in, out, n); break;
  case 9: cascade_fixed<9, Backward>(c, z, in, out, n); break;
  default: cascade_fixed<10, Backward>(c, z, in, out, n); break;
  }
}

template <class Real>
inline void expects_matching_state(const sos<Real>& filter, const sos_state<Real>& state, const char* where) {
  gapless::detail::expects(filter.size() == state.size(), [&] {
    return std::string(where) + ": the state has " + std::to_string(state.size()) + " sections but the filter has " +
           std::to_string(filter.size());
  });
}

} // namespace detail

/// Filters `x` in place through the cascade `filter`, starting from `state` and leaving in it
/// the state after the last sample, so consecutive blocks filter like one long signal. Data
/// first, then the filter, then the state (docs/design/decisions.md, "One order, one shape").
///
/// SciPy `sosfilt(sos, x, zi=state)` semantics (transposed direct form II per section).
/// Throws `gapless::invalid_argument` when `state` has another section count than `filter`.
/// O(n · sections), no allocation.
template <std::floating_point Real>
void sosfilt_in_place(std::span<Real> x, const sos<Real>& filter, sos_state<Real>& state) {
  detail::expects_matching_state(filter, state, "sosfilt");
  detail::cascade<false>(filter, state, x.data(), x.data(), x.size());
}

/// One pass of the cascade over `x` from `state` (updated to the final state, SciPy's `zf`).
/// SciPy `sosfilt(sos, x, zi=state)`. O(n · sections).
template <std::floating_point Real>
[[nodiscard]] std::vector<Real> sosfilt(std::span<const Real> x, const sos<Real>& filter, sos_state<Real>& state) {
  detail::expects_matching_state(filter, state, "sosfilt");
  std::vector<Real> y(x.size());
  detail::cascade<false>(filter, state, x.data(), y.data(), x.size());
  return y;
}

/// One pass of the cascade over `x` from rest (zero state): SciPy `sosfilt(sos, x)`,
/// MATLAB `sosfilt(sos, x)`. O(n · sections).
template <std::floating_point Real>
[[nodiscard]] std::vector<Real> sosfilt(std::span<const Real> x, const sos<Real>& filter) {
  sos_state<Real> state(filter);
  return sosfilt(x, filter, state);
}

/// `std::vector` overloads of `sosfilt` (template deduction does not convert a vector to a span).
template <std::floating_point Real>
[[nodiscard]] std::vector<Real> sosfilt(const std::vector<Real>& x, const sos<Real>& filter) {
  return sosfilt(std::span<const Real>(x), filter);
}

template <std::floating_point Real>
[[nodiscard]] std::vector<Real> sosfilt(const std::vector<Real>& x, const sos<Real>& filter, sos_state<Real>& state) {
  return sosfilt(std::span<const Real>(x), filter, state);
}

} // namespace gapless::filter
