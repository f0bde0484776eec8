// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Two small helpers the rooms share: the median of the finite values of a list, and a number
/// with fixed decimals for notes, reports and error messages. (They moved here from
/// `splice/motion.hpp` when the hand and trunk rules moved to `markers/`, which uses them too.)

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace gapless::detail {

/// `v` with `digits` decimals, for notes and reports.
inline std::string fixed(double v, int digits = 1) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

/// The median of the finite values of `v` (the upper one of an even count); NaN for none.
inline double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

} // namespace gapless::detail
