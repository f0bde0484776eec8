// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Residual analysis (Winter): choosing a low-pass cutoff from the data.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "gapless/core/error.hpp"

namespace gapless::filter {

/// The cutoff grid and the stretch of it taken as "noise only".
struct residual_analysis_options {
  double min_cutoff_hz = 0.5;        ///< first cutoff tried
  double step_hz = 0.5;              ///< spacing of the cutoffs tried
  double max_fraction_of_rate = 0.4; ///< last cutoff tried = this × rate (below Nyquist)
  /// The residual of the cutoffs from this fraction of the rate up to the last is fitted by a
  /// straight line: there the filter passes (nearly) all the signal, and what it removes is
  /// noise, whose residual falls linearly to zero at Nyquist for white noise.
  double noise_from_fraction_of_rate = 0.2;
};

/// What residual analysis found.
struct residual_analysis_result {
  double cutoff_hz = 0;          ///< where the residual curve meets the noise level
  double noise_rms = 0;          ///< the noise line's value at 0 Hz: the estimated noise (RMS)
  double noise_line_slope = 0;   ///< of the fitted noise line, per Hz
  std::vector<double> cutoffs_hz;
  std::vector<double> residual_rms; ///< R(fc) for each cutoff
};

/// Winter's residual analysis (D. A. Winter, Biomechanics and Motor Control of Human
/// Movement, 4th ed., 2009, §3.4.4.3): for each cutoff fc of a grid, low-pass the signal and
/// take the residual R(fc) = sqrt(mean((x − x̂_fc)²)) over all `channels` together (e.g. the
/// x, y, z of one marker). Fit a line to R over the high cutoffs (noise only), extrapolate it
/// to 0 Hz: its intercept `a` estimates the noise. The chosen cutoff is where R(fc) falls to
/// `a` (linear interpolation on the grid): below it the filter removes signal as well as noise.
///
/// `lowpass(channel, fc)` returns the low-passed channel (same length); gapless's callers pass
/// a zero-phase Butterworth (`filter::filtfilt` with `butterworth_lowpass`). Channels must be
/// free of gaps and of equal length. Complexity: one filter pass per channel per cutoff.
template <std::floating_point Real, class Lowpass>
residual_analysis_result residual_analysis(std::span<const std::span<const Real>> channels, double rate_hz,
                                           Lowpass&& lowpass, const residual_analysis_options& o = {}) {
  gapless::detail::expects(!channels.empty(), [] { return std::string("residual_analysis: no channel given"); });
  gapless::detail::expects(std::isfinite(rate_hz) && rate_hz > 0,
                           [&] { return "residual_analysis: rate " + std::to_string(rate_hz) + " Hz is not positive"; });
  const double last = o.max_fraction_of_rate * rate_hz;
  gapless::detail::expects(o.step_hz > 0 && o.min_cutoff_hz > 0 && o.min_cutoff_hz < last &&
                               o.max_fraction_of_rate < 0.5 && o.noise_from_fraction_of_rate * rate_hz < last,
                           [&] {
                             return "residual_analysis: the cutoff grid " + std::to_string(o.min_cutoff_hz) + " to " +
                                    std::to_string(last) + " Hz in steps of " + std::to_string(o.step_hz) +
                                    " Hz is empty or reaches Nyquist (" + std::to_string(rate_hz / 2) + " Hz)";
                           });
  residual_analysis_result r;
  std::size_t samples = 0;
  for (const auto& c : channels) samples += c.size();
  for (double fc = o.min_cutoff_hz; fc <= last + 1e-9; fc += o.step_hz) {
    double sum = 0;
    for (const auto& c : channels) {
      const std::vector<Real> smooth = lowpass(c, fc);
      for (std::size_t i = 0; i < c.size(); ++i) {
        const double d = double(c[i]) - double(smooth[i]);
        sum += d * d;
      }
    }
    r.cutoffs_hz.push_back(fc);
    r.residual_rms.push_back(std::sqrt(sum / double(samples)));
  }
  // Least-squares line through the noise-only stretch.
  double sf = 0, sr = 0, sff = 0, sfr = 0, n = 0;
  for (std::size_t i = 0; i < r.cutoffs_hz.size(); ++i) {
    if (r.cutoffs_hz[i] < o.noise_from_fraction_of_rate * rate_hz) continue;
    const double f = r.cutoffs_hz[i], y = r.residual_rms[i];
    sf += f, sr += y, sff += f * f, sfr += f * y, n += 1;
  }
  const double denominator = n * sff - sf * sf;
  r.noise_line_slope = n >= 2 && denominator > 0 ? (n * sfr - sf * sr) / denominator : 0.0;
  r.noise_rms = n > 0 ? (sr - r.noise_line_slope * sf) / n : r.residual_rms.back();
  // First cutoff at which the residual has fallen to the noise level.
  r.cutoff_hz = r.cutoffs_hz.back();
  for (std::size_t i = 0; i < r.residual_rms.size(); ++i) {
    if (r.residual_rms[i] > r.noise_rms) continue;
    if (i == 0) {
      r.cutoff_hz = r.cutoffs_hz[0];
    } else {
      const double r0 = r.residual_rms[i - 1], r1 = r.residual_rms[i];
      const double f0 = r.cutoffs_hz[i - 1], f1 = r.cutoffs_hz[i];
      r.cutoff_hz = r0 == r1 ? f1 : f0 + (r0 - r.noise_rms) * (f1 - f0) / (r0 - r1);
    }
    break;
  }
  return r;
}

} // namespace gapless::filter
