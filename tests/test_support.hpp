// SPDX-License-Identifier: MIT
#pragma once
// Helpers shared by the tests: where the real recordings are, and the fillers' contract.

#include <doctest/doctest.h>

#include <gapless/core.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>

namespace gapless::testing {

/// True in the AddressSanitizer build, where work runs some 20 times slower: the tests that
/// calibrate skeletons on real recordings run a smaller share of them there (the release
/// build runs them all and checks their numbers).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool sanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool sanitized = true;
#else
inline constexpr bool sanitized = false;
#endif
#else
inline constexpr bool sanitized = false;
#endif

/// The folder of the shared real C3D recordings (GAPLESS_C3D_DATA_DIR, set by CMake).
inline const std::filesystem::path& real_data_dir() {
  static const std::filesystem::path dir{GAPLESS_C3D_DATA_DIR};
  return dir;
}

/// True when the real recordings are there; otherwise says, visibly, that the test skips.
inline bool have_real_data() {
  if (std::filesystem::is_directory(real_data_dir())) return true;
  MESSAGE("SKIPPED: the real recordings are absent (" << real_data_dir().string() << ")");
  return false;
}

/// Every coordinate that was valid in `raw` is bit-identical in `filled`.
template <class Real>
bool valid_samples_unchanged(const clip<Real>& raw, const clip<Real>& filled) {
  for (index_type i = 0; i < raw.data().size(); ++i) {
    const Real a = raw.data().data()[i], b = filled.data().data()[i];
    if (!std::isnan(a) && std::memcmp(&a, &b, sizeof(Real)) != 0) return false;
  }
  return true;
}

/// Same frames, markers and samples, bit for bit (NaN equal to NaN).
template <class Real>
bool same_bits(const clip<Real>& a, const clip<Real>& b) {
  if (a.frames() != b.frames() || a.markers() != b.markers()) return false;
  for (index_type i = 0; i < a.data().size(); ++i) {
    const Real x = a.data().data()[i], y = b.data().data()[i];
    if (std::isnan(x) && std::isnan(y)) continue;
    if (std::memcmp(&x, &y, sizeof(Real)) != 0) return false;
  }
  return true;
}

} // namespace gapless::testing
