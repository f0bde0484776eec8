// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// IIR filter designs as second-order sections: Butterworth and Chebyshev type II, low-pass,
/// high-pass, band-pass and band-stop, orders 1 to 10, with SciPy 1.10's coefficients.
///
/// The path is SciPy's `iirfilter(..., output='sos')`: analog prototype (zeros, poles, gain),
/// frequency transformation to the pre-warped edge(s), bilinear transform, then `zpk2sos` with
/// pairing 'nearest'. Everything is computed in double and rounded to `Real` at the end.

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <concepts>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "gapless/core/error.hpp"
#include "gapless/filter/sos.hpp"

namespace gapless::filter {

namespace detail {

using complex = std::complex<double>;

/// Zeros, poles and gain of a transfer function, SciPy's (z, p, k).
struct zpk {
  std::vector<complex> z, p;
  double k = 1.0;
};

enum class band { lowpass, highpass, bandpass, bandstop };

/// SciPy `buttap(N)`: poles −exp(jπm / 2N), m = −N+1, −N+3, …, N−1; no zeros; gain 1.
/// Butterworth, "On the theory of filter amplifiers", Wireless Engineer 7, 1930.
inline zpk butterworth_prototype(int n) {
  zpk f;
  for (int m = -n + 1; m < n; m += 2)
    f.p.push_back(-std::exp(complex(0.0, std::numbers::pi * m / (2.0 * n))));
  return f;
}

/// SciPy `cheb2ap(N, rs)`: zeros j / sin(mπ / 2N) (m = 0 left out), Butterworth poles warped by
/// sinh μ / cosh μ and inverted, μ = asinh(1/ε) / N, ε = 1 / sqrt(10^(rs/10) − 1); the gain makes
/// H(0) = 1. The edge frequency is where the gain first reaches −rs dB.
inline zpk chebyshev2_prototype(int n, double rs_db) {
  zpk f;
  const double de = 1.0 / std::sqrt(std::pow(10.0, 0.1 * rs_db) - 1.0);
  const double mu = std::asinh(1.0 / de) / n;
  for (int m = -n + 1; m < n; m += 2) {
    if (m == 0) continue;
    f.z.push_back(-std::conj(complex(0.0, 1.0) / std::sin(m * std::numbers::pi / (2.0 * n))));
  }
  for (int m = -n + 1; m < n; m += 2) {
    const complex b = -std::exp(complex(0.0, std::numbers::pi * m / (2.0 * n)));
    f.p.push_back(1.0 / complex(std::sinh(mu) * b.real(), std::cosh(mu) * b.imag()));
  }
  complex num = 1.0, den = 1.0;
  for (const auto& p : f.p) num *= -p;
  for (const auto& z : f.z) den *= -z;
  f.k = (num / den).real();
  return f;
}

inline complex product_of(const std::vector<complex>& v, double shift, double sign) {
  complex r = 1.0;
  for (const auto& x : v) r *= shift + sign * x;
  return r;
}

/// SciPy `lp2lp_zpk`, `lp2hp_zpk`, `lp2bp_zpk`, `lp2bs_zpk`.
inline zpk transform(zpk f, band kind, double wo, double bw) {
  const std::size_t degree = f.p.size() - f.z.size();
  zpk r;
  switch (kind) {
  case band::lowpass:
    for (const auto& z : f.z) r.z.push_back(wo * z);
    for (const auto& p : f.p) r.p.push_back(wo * p);
    r.k = f.k * std::pow(wo, double(degree));
    break;
  case band::highpass:
    for (const auto& z : f.z) r.z.push_back(wo / z);
    for (const auto& p : f.p) r.p.push_back(wo / p);
    r.z.insert(r.z.end(), degree, complex(0.0));
    r.k = f.k * (product_of(f.z, 0.0, -1.0) / product_of(f.p, 0.0, -1.0)).real();
    break;
  case band::bandpass: {
    std::vector<complex> zl, pl;
    for (const auto& z : f.z) zl.push_back(z * bw / 2.0);
    for (const auto& p : f.p) pl.push_back(p * bw / 2.0);
    for (const auto& z : zl) r.z.push_back(z + std::sqrt(z * z - wo * wo));
    for (const auto& z : zl) r.z.push_back(z - std::sqrt(z * z - wo * wo));
    for (const auto& p : pl) r.p.push_back(p + std::sqrt(p * p - wo * wo));
    for (const auto& p : pl) r.p.push_back(p - std::sqrt(p * p - wo * wo));
    r.z.insert(r.z.end(), degree, complex(0.0));
    r.k = f.k * std::pow(bw, double(degree));
    break;
  }
  case band::bandstop: {
    std::vector<complex> zh, ph;
    for (const auto& z : f.z) zh.push_back((bw / 2.0) / z);
    for (const auto& p : f.p) ph.push_back((bw / 2.0) / p);
    for (const auto& z : zh) r.z.push_back(z + std::sqrt(z * z - wo * wo));
    for (const auto& z : zh) r.z.push_back(z - std::sqrt(z * z - wo * wo));
    for (const auto& p : ph) r.p.push_back(p + std::sqrt(p * p - wo * wo));
    for (const auto& p : ph) r.p.push_back(p - std::sqrt(p * p - wo * wo));
    r.z.insert(r.z.end(), degree, complex(0.0, wo));
    r.z.insert(r.z.end(), degree, complex(0.0, -wo));
    r.k = f.k * (product_of(f.z, 0.0, -1.0) / product_of(f.p, 0.0, -1.0)).real();
    break;
  }
  }
  return r;
}

/// SciPy `bilinear_zpk(z, p, k, fs=2)`: s → 2·fs·(z − 1)/(z + 1); zeros at infinity go to z = −1.
inline zpk bilinear(const zpk& f) {
  constexpr double fs2 = 4.0;
  const std::size_t degree = f.p.size() - f.z.size();
  zpk r;
  for (const auto& z : f.z) r.z.push_back((fs2 + z) / (fs2 - z));
  for (const auto& p : f.p) r.p.push_back((fs2 + p) / (fs2 - p));
  r.z.insert(r.z.end(), degree, complex(-1.0));
  r.k = f.k * (product_of(f.z, fs2, -1.0) / product_of(f.p, fs2, -1.0)).real();
  return r;
}

inline bool is_real(const complex& v) { return v.imag() == 0.0; }

/// SciPy `_cplxreal` followed by `np.concatenate`: one of each conjugate pair (positive
/// imaginary part, averaged with its partner), sorted by real part, then the real values.
inline std::vector<complex> conjugate_pairs_then_reals(std::vector<complex> z) {
  if (z.empty()) return z;
  const double tol = 100.0 * std::numeric_limits<double>::epsilon();
  std::stable_sort(z.begin(), z.end(), [](const complex& a, const complex& b) {
    if (a.real() != b.real()) return a.real() < b.real();
    return std::abs(a.imag()) < std::abs(b.imag());
  });
  std::vector<complex> zp, zn, out;
  std::vector<double> zr;
  for (const auto& v : z) {
    if (std::abs(v.imag()) <= tol * std::abs(v))
      zr.push_back(v.real());
    else if (v.imag() > 0)
      zp.push_back(v);
    else
      zn.push_back(v);
  }
  gapless::detail::expects(zp.size() == zn.size(), [] {
    return std::string("zpk2sos: a complex zero or pole has no conjugate partner");
  });
  // Runs of (nearly) equal real part are ordered by |imag|, so that partners line up.
  const auto by_imag = [](const complex& a, const complex& b) { return std::abs(a.imag()) < std::abs(b.imag()); };
  std::size_t i = 0;
  while (i + 1 < zp.size()) {
    if (zp[i + 1].real() - zp[i].real() <= tol * std::abs(zp[i])) {
      std::size_t stop = i + 1;
      while (stop + 1 < zp.size() && zp[stop + 1].real() - zp[stop].real() <= tol * std::abs(zp[stop])) ++stop;
      const auto first = std::ptrdiff_t(i), last = std::ptrdiff_t(stop + 1);
      std::stable_sort(zp.begin() + first, zp.begin() + last, by_imag);
      std::stable_sort(zn.begin() + first, zn.begin() + last, by_imag);
      i = stop + 1;
    } else {
      ++i;
    }
  }
  for (std::size_t k = 0; k < zp.size(); ++k) {
    gapless::detail::expects(std::abs(zp[k] - std::conj(zn[k])) <= tol * std::abs(zn[k]), [] {
      return std::string("zpk2sos: a complex zero or pole has no conjugate partner");
    });
    out.push_back((zp[k] + std::conj(zn[k])) / 2.0);
  }
  for (double r : zr) out.emplace_back(r, 0.0);
  return out;
}

/// Index of the element closest to the unit circle (SciPy's digital `idx_worst`, first one on a tie).
inline std::size_t closest_to_unit_circle(const std::vector<complex>& p, bool real_only) {
  std::size_t best = p.size();
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (real_only && !is_real(p[i])) continue;
    const double d = std::abs(1.0 - std::abs(p[i]));
    if (d < best_distance) best = i, best_distance = d;
  }
  return best;
}

enum class which { real, complex_only, any };

/// SciPy `_nearest_real_complex_idx`: the element of `from` nearest `to` among the real ones,
/// the complex ones or all.
inline std::size_t nearest(const std::vector<complex>& from, complex to, which w) {
  std::size_t best = from.size();
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (w == which::real && !is_real(from[i])) continue;
    if (w == which::complex_only && is_real(from[i])) continue;
    const double d = std::abs(from[i] - to);
    if (d < best_distance) best = i, best_distance = d;
  }
  gapless::detail::expects(best < from.size(), [] { return std::string("zpk2sos: no zero left to pair with a pole"); });
  return best;
}

inline complex take(std::vector<complex>& v, std::size_t i) {
  const complex x = v[i];
  v.erase(v.begin() + std::ptrdiff_t(i));
  return x;
}

/// Coefficients of Π (x − r) (numpy `poly`), real part, padded on the left to 3 entries.
inline std::array<double, 3> quadratic(std::span<const complex> roots) {
  std::array<complex, 3> c{complex(1.0), complex(0.0), complex(0.0)};
  std::size_t len = 1;
  for (const auto& r : roots) {
    std::array<complex, 3> n{};
    for (std::size_t i = 0; i < len; ++i) {
      n[i] += c[i];
      n[i + 1] += c[i] * (-r);
    }
    c = n;
    ++len;
  }
  std::array<double, 3> out{0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < len; ++i) out[3 - len + i] = c[i].real();
  return out;
}

inline std::array<double, 6> single_section(std::initializer_list<complex> zeros, std::initializer_list<complex> poles) {
  const auto b = quadratic(std::span<const complex>(zeros.begin(), zeros.size()));
  const auto a = quadratic(std::span<const complex>(poles.begin(), poles.size()));
  return {b[0], b[1], b[2], a[0], a[1], a[2]};
}

/// SciPy 1.10 `zpk2sos(z, p, k, pairing='nearest')` for a digital filter: poles closest to the
/// unit circle are paired with their nearest zeros and placed last; the gain goes to the first
/// section.
template <std::floating_point Real>
sos<Real> zpk_to_sos(zpk f) {
  auto& z = f.z;
  auto& p = f.p;
  if (z.empty() && p.empty()) {
    const std::array<Real, 6> row{Real(f.k), 0, 0, 1, 0, 0};
    return sos<Real>(std::span<const std::array<Real, 6>>(&row, 1));
  }
  if (z.size() < p.size()) z.insert(z.end(), p.size() - z.size(), complex(0.0));
  if (p.size() < z.size()) p.insert(p.end(), z.size() - p.size(), complex(0.0));
  const std::size_t sections = (p.size() + 1) / 2;
  if (p.size() % 2 == 1) {
    p.emplace_back(0.0);
    z.emplace_back(0.0);
  }
  z = conjugate_pairs_then_reals(std::move(z));
  p = conjugate_pairs_then_reals(std::move(p));
  const auto count_real = [](const std::vector<complex>& v) {
    return std::size_t(std::count_if(v.begin(), v.end(), [](const complex& x) { return is_real(x); }));
  };

  std::array<std::array<double, 6>, sos<Real>::max_sections> rows{};
  gapless::detail::expects(sections <= rows.size(), [&] {
    return "zpk2sos: " + std::to_string(sections) + " sections exceed the capacity of " + std::to_string(rows.size());
  });
  for (std::size_t si = sections; si-- > 0;) {
    const complex p1 = take(p, closest_to_unit_circle(p, false));
    if (is_real(p1) && count_real(p) == 0) {
      const complex z1 = take(z, nearest(z, p1, which::real));
      rows[si] = single_section({z1, complex(0.0)}, {p1, complex(0.0)});
    } else if (p.size() + 1 == z.size() && !is_real(p1) && count_real(p) == 1 && count_real(z) == 1) {
      const complex z1 = take(z, nearest(z, p1, which::complex_only));
      rows[si] = single_section({z1, std::conj(z1)}, {p1, std::conj(p1)});
    } else {
      const complex p2 = is_real(p1) ? take(p, closest_to_unit_circle(p, true)) : std::conj(p1);
      if (!z.empty()) {
        const complex z1 = take(z, nearest(z, p1, which::any));
        if (!is_real(z1)) {
          rows[si] = single_section({z1, std::conj(z1)}, {p1, p2});
        } else if (!z.empty()) {
          const complex z2 = take(z, nearest(z, p1, which::real));
          rows[si] = single_section({z1, z2}, {p1, p2});
        } else {
          rows[si] = single_section({z1}, {p1, p2});
        }
      } else {
        rows[si] = single_section({}, {p1, p2});
      }
    }
  }
  for (std::size_t c = 0; c < 3; ++c) rows[0][c] *= f.k;

  std::array<std::array<Real, 6>, sos<Real>::max_sections> rounded{};
  for (std::size_t s = 0; s < sections; ++s)
    for (std::size_t c = 0; c < 6; ++c) rounded[s][c] = Real(rows[s][c]);
  return sos<Real>(std::span<const std::array<Real, 6>>(rounded.data(), sections));
}

inline void check_order(const char* name, int order) {
  gapless::detail::expects(order >= 1 && order <= 10, [&] {
    return std::string(name) + ": order " + std::to_string(order) + " is outside 1 to 10";
  });
}

inline void check_rate(const char* name, double rate_hz) {
  gapless::detail::expects(std::isfinite(rate_hz) && rate_hz > 0.0, [&] {
    return std::string(name) + ": sampling rate " + number(rate_hz) + " Hz must be a positive finite number";
  });
}

inline void check_cutoff(const char* name, const char* what, double f_hz, double rate_hz) {
  const double nyquist = rate_hz / 2.0;
  gapless::detail::expects(std::isfinite(f_hz) && f_hz > 0.0 && f_hz < nyquist, [&] {
    return std::string(name) + ": " + what + " " + number(f_hz) + " Hz on a " + number(rate_hz) +
           " Hz stream must lie strictly between 0 and the Nyquist frequency " + number(nyquist) + " Hz";
  });
}

inline void check_attenuation(const char* name, double rs_db) {
  gapless::detail::expects(std::isfinite(rs_db) && rs_db > 0.0, [&] {
    return std::string(name) + ": stop-band attenuation " + number(rs_db) + " dB must be positive and finite";
  });
}

/// SciPy `iirfilter` for a digital filter: normalise to Nyquist, pre-warp
/// (ω_a = 4·tan(π·Wn / 2) for fs = 2), transform the prototype, bilinear transform, zpk2sos.
template <std::floating_point Real>
sos<Real> digital_design(zpk prototype, band kind, double f1_hz, double f2_hz, double rate_hz) {
  const auto warp = [&](double f_hz) {
    const double wn = 2.0 * f_hz / rate_hz;
    return 2.0 * 2.0 * std::tan(std::numbers::pi * wn / 2.0);
  };
  double wo = 0.0, bw = 0.0;
  if (kind == band::lowpass || kind == band::highpass) {
    wo = warp(f1_hz);
  } else {
    const double w1 = warp(f1_hz), w2 = warp(f2_hz);
    bw = w2 - w1;
    wo = std::sqrt(w1 * w2);
  }
  return zpk_to_sos<Real>(bilinear(transform(std::move(prototype), kind, wo, bw)));
}

inline void check_single(const char* name, int order, double f_hz, double rate_hz) {
  check_order(name, order);
  check_rate(name, rate_hz);
  check_cutoff(name, "cutoff", f_hz, rate_hz);
}

inline void check_band(const char* name, int order, double low_hz, double high_hz, double rate_hz) {
  check_order(name, order);
  check_rate(name, rate_hz);
  check_cutoff(name, "lower edge", low_hz, rate_hz);
  check_cutoff(name, "upper edge", high_hz, rate_hz);
  gapless::detail::expects(low_hz < high_hz, [&] {
    return std::string(name) + ": lower edge " + number(low_hz) + " Hz must be below the upper edge " +
           number(high_hz) + " Hz";
  });
}

} // namespace detail

/// Butterworth low-pass of `order` (1–10) with its −3 dB point at `cutoff_hz`, for a stream
/// sampled at `rate_hz`; ⌈order/2⌉ sections.
///
/// Equal to SciPy 1.10 `butter(order, cutoff_hz, 'lowpass', fs=rate_hz, output='sos')` (same
/// sections in the same order); MATLAB `[z,p,k] = butter(n, cutoff/(rate/2)); zp2sos(z,p,k)`
/// has the same poles and zeros. Butterworth, "On the theory of filter amplifiers", Wireless
/// Engineer 7 (1930) 536–541; bilinear transform with pre-warping of the cutoff.
/// Throws `gapless::invalid_argument` for an order outside 1–10 or a cutoff outside
/// (0, rate/2), naming the cutoff, the rate and the Nyquist frequency. O(order²).
template <std::floating_point Real = double>
[[nodiscard]] sos<Real> butterworth_lowpass(int order, double cutoff_hz, double rate_hz) {
  detail::check_single("butterworth_lowpass", order, cutoff_hz, rate_hz);
  return detail::digital_design<Real>(detail::butterworth_prototype(order), detail::band::lowpass, cutoff_hz, 0.0,
                                      rate_hz);
}

/// Butterworth high-pass, −3 dB at `cutoff_hz`. SciPy `butter(order, cutoff_hz, 'highpass',
/// fs=rate_hz, output='sos')`. Preconditions and errors as `butterworth_lowpass`.
template <std::floating_point Real = double>
[[nodiscard]] sos<Real> butterworth_highpass(int order, double cutoff_hz, double rate_hz) {
  detail::check_single("butterworth_highpass", order, cutoff_hz, rate_hz);
  return detail::digital_design<Real>(detail::butterworth_prototype(order), detail::band::highpass, cutoff_hz, 0.0,
                                      rate_hz);
}

/// Butterworth band-pass between `low_hz` and `high_hz` (−3 dB at both): 2·order poles,
/// `order` sections. SciPy `butter(order, [low_hz, high_hz], 'bandpass', fs=rate_hz,
/// output='sos')`. Throws also when low_hz ≥ high_hz.
template <std::floating_point Real = double>
[[nodiscard]] sos<Real> butterworth_bandpass(int order, double low_hz, double high_hz, double rate_hz) {
  detail::check_band("butterworth_bandpass", order, low_hz, high_hz, rate_hz);
  return detail::digital_design<Real>(detail::butterworth_prototype(order), detail::band::bandpass, low_hz, high_hz,
                                      rate_hz);
}

/// Butterworth band-stop between `low_hz` and `high_hz`: 2·order poles, `order` sections.
/// SciPy `butter(order, [low_hz, high_hz], 'bandstop', fs=rate_hz, output='sos')`.
template <std::floating_point Real = double>
[[nodiscard]] sos<Real> butterworth_bandstop(int order, double low_hz, double high_hz, double rate_hz) {
  detail::check_band("butterworth_bandstop", order, low_hz, high_hz, rate_hz);
  return detail::digital_design<Real>(detail::butterworth_prototype(order), detail::band::bandstop, low_hz, high_hz,
                                      rate_hz);
}

/// Chebyshev type II (inverse Chebyshev) low-pass: flat pass band, equiripple stop band at least
/// `stopband_attenuation_db` below the pass band from `edge_hz` on (the frequency where the gain
/// first reaches −rs dB; the −3 dB point lies below it). Arguments in SciPy's / MATLAB's order:
/// SciPy 1.10 `cheby2(order, rs, edge_hz, 'lowpass', fs=rate_hz, output='sos')`, MATLAB
/// `cheby2(n, Rs, Ws)`. Throws as `butterworth_lowpass`, and when rs ≤ 0. O(order²).
template <std::floating_point Real = double>
[[nodiscard]] sos<Real> chebyshev2_lowpass(int order, double stopband_attenuation_db, double edge_hz, double rate_hz) {
  detail::check_single("chebyshev2_lowpass", order, edge_hz, rate_hz);
  detail::check_attenuation("chebyshev2_lowpass", stopband_attenuation_db);
  return detail::digital_design<Real>(detail::chebyshev2_prototype(order, stopband_attenuation_db),
                                      detail::band::lowpass, edge_hz, 0.0, rate_hz);
}

/// Chebyshev type II high-pass, stop band below `edge_hz`. SciPy `cheby2(order, rs, edge_hz,
/// 'highpass', fs=rate_hz, output='sos')`.
template <std::floating_point Real = double>
[[nodiscard]] sos<Real> chebyshev2_highpass(int order, double stopband_attenuation_db, double edge_hz, double rate_hz) {
  detail::check_single("chebyshev2_highpass", order, edge_hz, rate_hz);
  detail::check_attenuation("chebyshev2_highpass", stopband_attenuation_db);
  return detail::digital_design<Real>(detail::chebyshev2_prototype(order, stopband_attenuation_db),
                                      detail::band::highpass, edge_hz, 0.0, rate_hz);
}

/// Chebyshev type II band-pass with stop-band edges `low_hz` and `high_hz` (2·order poles).
/// SciPy `cheby2(order, rs, [low_hz, high_hz], 'bandpass', fs=rate_hz, output='sos')`.
template <std::floating_point Real = double>
[[nodiscard]] sos<Real> chebyshev2_bandpass(int order, double stopband_attenuation_db, double low_hz, double high_hz,
                                            double rate_hz) {
  detail::check_band("chebyshev2_bandpass", order, low_hz, high_hz, rate_hz);
  detail::check_attenuation("chebyshev2_bandpass", stopband_attenuation_db);
  return detail::digital_design<Real>(detail::chebyshev2_prototype(order, stopband_attenuation_db),
                                      detail::band::bandpass, low_hz, high_hz, rate_hz);
}

/// Chebyshev type II band-stop with stop band [low_hz, high_hz] (2·order poles).
/// SciPy `cheby2(order, rs, [low_hz, high_hz], 'bandstop', fs=rate_hz, output='sos')`.
template <std::floating_point Real = double>
[[nodiscard]] sos<Real> chebyshev2_bandstop(int order, double stopband_attenuation_db, double low_hz, double high_hz,
                                            double rate_hz) {
  detail::check_band("chebyshev2_bandstop", order, low_hz, high_hz, rate_hz);
  detail::check_attenuation("chebyshev2_bandstop", stopband_attenuation_db);
  return detail::digital_design<Real>(detail::chebyshev2_prototype(order, stopband_attenuation_db),
                                      detail::band::bandstop, low_hz, high_hz, rate_hz);
}

} // namespace gapless::filter
