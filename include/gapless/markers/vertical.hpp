// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Which axis of a recording points up: the one along which the head markers are clearly
/// above the trunk, pelvis and leg markers, when the names say which markers those are.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/markers/names.hpp"

namespace gapless::markers {

/// The vertical axis `detect_vertical` chose, and why ("head above trunk", a hint's reason,
/// or "default").
struct vertical_choice {
  axis vertical = axis::z;
  std::string reason = "default";
};

/// The markers that are high on the body (head, neck, top of the sternum), by base name.
inline constexpr std::string_view head_markers[] = {"LFHD", "RFHD", "LBHD", "RBHD", "BHD", "ARIEL", "C7", "CLAV"};
/// The markers below them (trunk, pelvis, knees, feet), by base name.
inline constexpr std::string_view below_head_markers[] = {"STRN", "T10",  "LASI", "RASI", "LPSI",
                                                          "RPSI", "SACR", "LKNE", "RKNE", "LANK",
                                                          "RANK", "LHEE", "RHEE", "LTOE", "RTOE"};

/// The vertical axis of `c`: the axis along which the mean of the `head_markers` present is
/// above the mean of the `below_head_markers` (matched by upper-cased base name, positions
/// only), summed over up to 500 evenly spaced frames where both are seen, by more than twice
/// the difference along either other axis ("head above trunk"). Else `hint` when given (a
/// file's own statement, such as C3D's POINT:Y_SCREEN, which the reader knows), else z
/// ("default"). O(markers + 500 × the head and below-head markers present).
template <std::floating_point Real>
vertical_choice detect_vertical(const clip<Real>& c, const std::optional<vertical_choice>& hint = std::nullopt) {
  auto named = [](const auto& set, const std::string& base) {
    return std::find(std::begin(set), std::end(set), base) != std::end(set);
  };
  std::vector<index_type> up, down;
  for (index_type m = 0; m < c.markers(); ++m) {
    if (!c.is_position(m)) continue; // model outputs are not where the body is
    const auto base = label_parts(c.marker_name(m)).base;
    if (named(head_markers, base)) up.push_back(m);
    if (named(below_head_markers, base)) down.push_back(m);
  }
  auto mean_at = [&](index_type row, const std::vector<index_type>& markers) -> std::optional<Eigen::Vector3d> {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (index_type m : markers)
      if (!c.is_gap(row, m)) {
        sum += c.position(row, m).template cast<double>();
        ++n;
      }
    if (n == 0) return std::nullopt;
    return sum / n;
  };
  if (!up.empty() && !down.empty()) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    const index_type step = std::max<index_type>(1, c.frames() / 500);
    for (index_type r = 0; r < c.frames(); r += step)
      if (auto a = mean_at(r, up), b = mean_at(r, down); a && b) d += *a - *b;
    Eigen::Index most = 0;
    d.cwiseAbs().maxCoeff(&most);
    const double along = d(most), across = std::max(std::abs(d((most + 1) % 3)), std::abs(d((most + 2) % 3)));
    if (along > 0 && along > 2 * across) return {static_cast<axis>(most), "head above trunk"};
  }
  if (hint) return *hint;
  return {};
}

} // namespace gapless::markers
