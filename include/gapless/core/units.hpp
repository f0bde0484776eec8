// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Length units. Inside gapless every coordinate is in millimetres; conversions happen at the
/// edges (readers, writers, user input).

#include <string>
#include <string_view>

#include "gapless/core/error.hpp"

namespace gapless {

enum class length_unit { millimetre, centimetre, metre };

/// How many millimetres one `unit` is.
constexpr double millimetres_per(length_unit unit) noexcept {
  switch (unit) {
  case length_unit::millimetre: return 1.0;
  case length_unit::centimetre: return 10.0;
  case length_unit::metre: return 1000.0;
  }
  return 1.0;
}

/// Parses the spellings found in C3D `POINT:UNITS` and in user input ("mm", "cm", "m", also
/// "millimetre(s)", "meters", ...); surrounding blanks are ignored, case is not.
inline length_unit parse_length_unit(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\0')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\0')) text.remove_suffix(1);
  std::string t(text);
  for (auto& c : t) c = static_cast<char>((c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : c);
  if (t == "mm" || t == "millimetre" || t == "millimetres" || t == "millimeter" || t == "millimeters")
    return length_unit::millimetre;
  if (t == "cm" || t == "centimetre" || t == "centimetres" || t == "centimeter" || t == "centimeters")
    return length_unit::centimetre;
  if (t == "m" || t == "metre" || t == "metres" || t == "meter" || t == "meters")
    return length_unit::metre;
  detail::fail("unknown length unit \"" + std::string(text) + "\"; expected mm, cm or m");
}

constexpr std::string_view to_string(length_unit unit) noexcept {
  switch (unit) {
  case length_unit::millimetre: return "mm";
  case length_unit::centimetre: return "cm";
  case length_unit::metre: return "m";
  }
  return "mm";
}

} // namespace gapless
