// SPDX-License-Identifier: MIT
#pragma once
// Transitions in rotation space by name (splice::in_rotation_space over a calibrated body),
// for `gapless splice --space rotation` and the demo. Made in rotation_transitions.cpp, the
// one file of the tool that compiles them (docs/design/build_time.md).

#include <string>
#include <vector>

#include <gapless/skeleton/skeleton.hpp>
#include <gapless/splice/any_transition.hpp>

#include "transitions.hpp"

namespace gapless::cli {

/// The names `rotation_transition_named` knows: slerp, squad, Euler lerp in each of the 12
/// orders ("euler-zxy", ...), the cumulative B-spline, the C² rotation spline, minimum jerk
/// per joint, and auto.
const std::vector<std::string>& rotation_transition_names();

/// The rotation-space transition `name` over `body`: splice::in_rotation_space with that
/// rotation interpolant (the root by a not-a-knot cubic spline), `s.context` sign rows a side
/// (0: the interpolant's default), and the markers the body does not carry made by the
/// marker-space not-a-knot spline (splice::with_fallback). "auto" is splice::automatic with
/// the rotation-space C² spline and squad among its candidates. Throws usage_error for a name
/// not in rotation_transition_names() and for `s.rigid` (rotation space is rigid already).
splice::any_transition<double> rotation_transition_named(const std::string& name, const skeleton::body<double>& body,
                                                         const transition_settings& s);

} // namespace gapless::cli
