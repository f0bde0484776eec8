// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Movement smoothness from a speed profile: the spectral arc length SPARC and the log
/// dimensionless jerk LDLJ of Balasubramanian, Melendez-Calderon, Roby-Brami & Burdet, "On the
/// analysis of movement smoothness", J NeuroEng Rehabil 12:112 (2015), computed exactly as the
/// authors' reference code (github.com/siva82kb/SPARC, scripts/smoothness.py) computes them.

#include <Eigen/Core>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/metrics/detail/spectrum.hpp"

namespace gapless::metrics {

namespace detail {

inline void check_rate(const char* what, double rate_hz) {
  gapless::detail::expects(std::isfinite(rate_hz) && rate_hz > 0, [&] {
    return std::string(what) + ": rate " + std::to_string(rate_hz) + " Hz is not a positive frame rate";
  });
}

/// A speed profile for SPARC or LDLJ: at least `min_samples` samples, none NaN or infinite.
inline void check_speed(const char* what, std::span<const double> speed, std::size_t min_samples, double rate_hz) {
  check_rate(what, rate_hz);
  gapless::detail::expects(speed.size() >= min_samples, [&] {
    return std::string(what) + ": the speed profile has " + std::to_string(speed.size()) + " samples; at least " +
           std::to_string(min_samples) + " are needed";
  });
  const auto bad = std::find_if(speed.begin(), speed.end(), [](double v) { return !std::isfinite(v); });
  gapless::detail::expects(bad == speed.end(), [&] {
    return std::string(what) + ": speed sample " + std::to_string(bad - speed.begin()) + " is " + std::to_string(*bad) +
           "; bridge or trim gaps first (every sample must be finite)";
  });
}

/// max |v|, which must not be 0.
inline double peak_speed(const char* what, std::span<const double> speed) {
  double peak = 0;
  for (const double v : speed) peak = std::max(peak, std::abs(v));
  gapless::detail::expects(peak > 0, [&] {
    return std::string(what) + ": the speed profile is zero everywhere; smoothness is undefined for no movement";
  });
  return peak;
}

} // namespace detail

/// The speed (mm/s) of a 3-D trajectory `xyz` (frames × 3, any Eigen expression such as
/// `clip.marker(m)`) sampled at `rate_hz`: |p[i+1] − p[i−1]|·rate/2 inside, first-order
/// one-sided |p[1] − p[0]|·rate and |p[n−1] − p[n−2]|·rate at the ends (numpy.gradient's
/// default). Gaps: the speed is NaN at a gap row and at the rows whose difference uses one.
/// Computed in double whatever the scalar. Preconditions: 3 columns, at least 2 rows, a positive
/// rate. O(frames).
template <class Derived>
std::vector<double> speed_profile(const Eigen::MatrixBase<Derived>& xyz, double rate_hz) {
  detail::check_rate("speed_profile", rate_hz);
  gapless::detail::expects(xyz.cols() == 3, [&] {
    return "speed_profile: the trajectory has " + std::to_string(xyz.cols()) + " columns; expected 3 (x, y, z)";
  });
  const index_type n = xyz.rows();
  gapless::detail::expects(n >= 2, [&] {
    return "speed_profile: the trajectory has " + std::to_string(n) + " frames; at least 2 are needed";
  });
  const auto p = [&](index_type r) -> Eigen::Vector3d { return xyz.row(r).transpose().template cast<double>(); };
  std::vector<double> speed(static_cast<std::size_t>(n));
  for (index_type r = 0; r < n; ++r) {
    const index_type lo = std::max<index_type>(r - 1, 0), hi = std::min<index_type>(r + 1, n - 1);
    const double v = (p(hi) - p(lo)).norm() * rate_hz / double(hi - lo);
    // A gap at lo or hi makes v NaN already.
    speed[static_cast<std::size_t>(r)] = p(r).hasNaN() ? std::numeric_limits<double>::quiet_NaN() : v;
  }
  return speed;
}

/// Options of `sparc`, named and defaulted as the reference code's `sparc(movement, fs,
/// padlevel=4, fc=10.0, amp_th=0.05)`.
struct sparc_options {
  int pad_level = 4;                  ///< zero-pad to 2^(ceil(log2 N) + pad_level) samples; 0 … 20
  double cutoff_hz = 10.0;            ///< highest frequency considered
  double amplitude_threshold = 0.05;  ///< band edges: first and last bin ≥ this (normalised magnitude), in (0, 1]
};

/// SPARC, the spectral arc length of a speed profile (Balasubramanian et al. 2015;
/// reference code `sparc`): the magnitude |V(f)| of the FFT of `speed` zero-padded to
/// 2^(ceil(log2 N) + pad_level) bins f_k = k·rate/nfft is normalised by its maximum; of the
/// bins with f_k ≤ cutoff, those from the first to the last with |V| ≥ amplitude_threshold form
/// the band [f_a, f_b]; SPARC = −Σ sqrt(((f_{k+1} − f_k)/(f_b − f_a))² + (V_{k+1} − V_k)²) over
/// it. Dimensionless, ≤ 0, closer to 0 is smoother (≈ −1.4 for a bell-shaped profile); 0 when
/// the band is a single bin. The Gaussian exp(−5t²), t ∈ [−1, 1) at 100 Hz gives −1.41403 (the
/// authors' docstring). Preconditions: at least 2 samples, all finite and not all 0; a positive
/// rate; options in range. O(nfft log nfft) with nfft < 2N·2^pad_level.
inline double sparc(std::span<const double> speed, double rate_hz, sparc_options options = {}) {
  detail::check_speed("sparc", speed, 2, rate_hz);
  gapless::detail::expects(options.pad_level >= 0 && options.pad_level <= 20, [&] {
    return "sparc: pad_level " + std::to_string(options.pad_level) + " is outside 0 … 20";
  });
  gapless::detail::expects(options.cutoff_hz > 0, [&] {
    return "sparc: cutoff_hz " + std::to_string(options.cutoff_hz) + " is not a positive frequency";
  });
  gapless::detail::expects(options.amplitude_threshold > 0 && options.amplitude_threshold <= 1, [&] {
    return "sparc: amplitude_threshold " + std::to_string(options.amplitude_threshold) + " is outside (0, 1]";
  });
  detail::peak_speed("sparc", speed);
  const std::size_t nfft = std::bit_ceil(speed.size()) << options.pad_level;
  std::vector<double> magnitude = detail::magnitude_spectrum(speed, nfft);
  const double peak = *std::max_element(magnitude.begin(), magnitude.end());
  for (double& m : magnitude) m /= peak;
  const double step = rate_hz / double(nfft);
  const auto frequency = [&](std::size_t k) { return double(k) * step; };
  std::size_t band_end = 0; // bins [0, band_end) have f ≤ cutoff
  while (band_end < nfft && frequency(band_end) <= options.cutoff_hz) ++band_end;
  std::size_t first = band_end, last = 0;
  for (std::size_t k = 0; k < band_end; ++k)
    if (magnitude[k] >= options.amplitude_threshold) {
      first = std::min(first, k);
      last = k;
    }
  gapless::detail::expects(first < band_end, [&] {
    return "sparc: no spectral bin up to " + std::to_string(options.cutoff_hz) + " Hz reaches the amplitude threshold " +
           std::to_string(options.amplitude_threshold) + "; is the input a speed profile?";
  });
  const double width = frequency(last) - frequency(first);
  double arc = 0;
  for (std::size_t k = first; k < last; ++k) {
    const double df = (frequency(k + 1) - frequency(k)) / width, dm = magnitude[k + 1] - magnitude[k];
    arc += std::sqrt(df * df + dm * dm);
  }
  return -arc;
}

/// LDLJ, the log dimensionless jerk of a speed profile (Balasubramanian et al. 2015;
/// reference code `log_dimensionless_jerk` on speed): with dt = 1/rate, T = N·dt,
/// v_peak = max |v| and the jerk taken as the second difference of the speed,
/// j_k = (v[k+2] − 2v[k+1] + v[k])/dt², k = 0 … N−3, and its integral as the rectangle sum
/// Σ j_k²·dt:  LDLJ = −ln(T³/v_peak² · Σ j_k²·dt). Dimensionless, higher (closer to 0) is
/// smoother; +∞ for a profile without curvature. The Gaussian exp(−5t²), t ∈ [−1, 1) at 100 Hz
/// gives −5.81636 (the authors' docstring); a finely sampled minimum-jerk profile tends to
/// −ln(720/1.875²) ≈ −5.322. Preconditions: at least 3 samples, all finite and not all 0; a
/// positive rate. O(N).
inline double ldlj(std::span<const double> speed, double rate_hz) {
  detail::check_speed("ldlj", speed, 3, rate_hz);
  const double peak = detail::peak_speed("ldlj", speed);
  const double dt = 1.0 / rate_hz, duration = double(speed.size()) * dt;
  double jerk_squared = 0;
  for (std::size_t k = 0; k + 2 < speed.size(); ++k) {
    const double jerk = ((speed[k + 2] - speed[k + 1]) - (speed[k + 1] - speed[k])) / (dt * dt);
    jerk_squared += jerk * jerk;
  }
  return -std::log(duration * duration * duration / (peak * peak) * jerk_squared * dt);
}

} // namespace gapless::metrics
