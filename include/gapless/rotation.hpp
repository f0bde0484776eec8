// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless rotation: unit quaternions (exp / log, slerp, squad, Euler angles) and the rotation
/// interpolants over (t, q) knots.

#include "gapless/rotation/concepts.hpp"
#include "gapless/rotation/quaternion.hpp"

#include "gapless/rotation/bspline_interpolant.hpp"
#include "gapless/rotation/c2_spline_interpolant.hpp"
#include "gapless/rotation/euler_lerp_interpolant.hpp"
#include "gapless/rotation/minimum_jerk_interpolant.hpp"
#include "gapless/rotation/slerp_interpolant.hpp"
#include "gapless/rotation/squad_interpolant.hpp"
