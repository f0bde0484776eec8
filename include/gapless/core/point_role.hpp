// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What a point of a clip is: a marker, a virtual marker, or a model output stored as a point.

#include <cstdint>
#include <optional>
#include <string_view>

namespace gapless {

/// The role of a point. Motion-capture files store more than markers as 3-D points: joint
/// angles, forces, moments and powers that a biomechanical model computed (Plug-in-Gait), and
/// scalars. C3D names them in the parameters POINT:ANGLES, FORCES, MOMENTS, POWERS, SCALARS and
/// REACTIONS (the convention of Vicon, BTK and ezc3d); every point not listed there is a marker.
///
/// Markers and virtual markers are positions in millimetres: every stage of gapless works on
/// them. Model outputs are not positions (an angle in degrees has no floor, no speed in mm/s and
/// no rigid neighbours): every stage leaves them alone unless told otherwise, and says so.
enum class point_role : std::uint8_t {
  marker,         ///< a physical marker seen by the cameras (mm)
  virtual_marker, ///< a position computed from other markers (mm), e.g. a joint centre
  angle,          ///< a model's joint or segment angles (degrees, POINT:ANGLE_UNITS)
  force,          ///< a model's joint forces (POINT:FORCE_UNITS)
  moment,         ///< a model's joint moments (POINT:MOMENT_UNITS)
  power,          ///< a model's joint powers (POINT:POWER_UNITS)
  scalar,         ///< any other model output (POINT:SCALAR_UNITS)
  reaction        ///< ground reaction forces (POINT:REACTIONS)
};

/// The roles in order, for loops and tables.
inline constexpr point_role all_point_roles[] = {point_role::marker, point_role::virtual_marker, point_role::angle,
                                                 point_role::force,  point_role::moment,         point_role::power,
                                                 point_role::scalar, point_role::reaction};

/// True for markers and virtual markers: positions in millimetres.
constexpr bool is_position(point_role r) noexcept { return r == point_role::marker || r == point_role::virtual_marker; }

/// A word for messages and reports ("marker", "virtual marker", "angle", ...).
constexpr std::string_view to_string(point_role r) noexcept {
  switch (r) {
  case point_role::marker: return "marker";
  case point_role::virtual_marker: return "virtual marker";
  case point_role::angle: return "angle";
  case point_role::force: return "force";
  case point_role::moment: return "moment";
  case point_role::power: return "power";
  case point_role::scalar: return "scalar";
  case point_role::reaction: return "reaction";
  }
  return "marker";
}

/// The C3D parameter of group POINT that lists the points of a model-output role ("ANGLES",
/// ...), or nothing for markers and virtual markers.
constexpr std::optional<std::string_view> c3d_list_parameter(point_role r) noexcept {
  switch (r) {
  case point_role::angle: return "ANGLES";
  case point_role::force: return "FORCES";
  case point_role::moment: return "MOMENTS";
  case point_role::power: return "POWERS";
  case point_role::scalar: return "SCALARS";
  case point_role::reaction: return "REACTIONS";
  default: return std::nullopt;
  }
}

/// The C3D parameter of group POINT that gives the unit of a model-output role
/// ("ANGLE_UNITS", ...), or nothing.
constexpr std::optional<std::string_view> c3d_unit_parameter(point_role r) noexcept {
  switch (r) {
  case point_role::angle: return "ANGLE_UNITS";
  case point_role::force: return "FORCE_UNITS";
  case point_role::moment: return "MOMENT_UNITS";
  case point_role::power: return "POWER_UNITS";
  case point_role::scalar: return "SCALAR_UNITS";
  case point_role::reaction: return "FORCE_UNITS";
  default: return std::nullopt;
  }
}

} // namespace gapless
