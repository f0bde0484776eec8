// SPDX-License-Identifier: MIT
#pragma once
// Comma-separated lists on command lines, for every program in examples/.

#include <sstream>
#include <string>
#include <vector>

namespace gapless::examples {

/// "A,B,,C" → {"A", "B", "C"}: the non-empty items between commas.
inline std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

} // namespace gapless::examples
