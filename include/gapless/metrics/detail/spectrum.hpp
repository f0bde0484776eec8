// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The magnitude spectrum of a zero-padded real signal, by an iterative radix-2 FFT
/// (Cooley & Tukey 1965), for SPARC. Internal.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

namespace gapless::metrics::detail {

/// |X_k|, k = 0 … nfft−1, of the DFT X_k = Σ x_n e^(−2πi kn/nfft) of `x` zero-padded to `nfft`
/// samples (as numpy.fft.fft(x, nfft)). `nfft` must be a power of two ≥ x.size(). The twiddle
/// factors come from one table of e^(−2πi k/nfft), each computed directly, so the rounding error
/// stays O(ε log nfft). O(nfft log nfft).
inline std::vector<double> magnitude_spectrum(std::span<const double> x, std::size_t nfft) {
  std::vector<std::complex<double>> a(nfft);
  std::copy(x.begin(), x.end(), a.begin());
  for (std::size_t i = 1, j = 0; i < nfft; ++i) { // bit-reversal permutation
    std::size_t bit = nfft >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  std::vector<std::complex<double>> twiddle(nfft / 2);
  for (std::size_t k = 0; k < twiddle.size(); ++k)
    twiddle[k] = std::polar(1.0, -2.0 * std::numbers::pi * double(k) / double(nfft));
  for (std::size_t length = 2; length <= nfft; length <<= 1) {
    const std::size_t half = length / 2, stride = nfft / length;
    for (std::size_t start = 0; start < nfft; start += length)
      for (std::size_t k = 0; k < half; ++k) {
        const std::complex<double> u = a[start + k], v = a[start + k + half] * twiddle[k * stride];
        a[start + k] = u + v;
        a[start + k + half] = u - v;
      }
  }
  std::vector<double> magnitude(nfft);
  std::transform(a.begin(), a.end(), magnitude.begin(), [](const std::complex<double>& c) { return std::abs(c); });
  return magnitude;
}

} // namespace gapless::metrics::detail
