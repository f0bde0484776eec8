// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless interp: the 1-D interpolants over (t, x) and the Catmull–Rom curve.

#include "gapless/interp/concepts.hpp"

#include "gapless/interp/akima.hpp"
#include "gapless/interp/catmull_rom.hpp"
#include "gapless/interp/linear.hpp"
#include "gapless/interp/makima.hpp"
#include "gapless/interp/pchip.hpp"

#if __has_include("gapless/interp/cubic_spline.hpp")
#include "gapless/interp/cubic_spline.hpp"
#endif
#if __has_include("gapless/interp/quintic_spline.hpp")
#include "gapless/interp/quintic_spline.hpp"
#endif
#if __has_include("gapless/interp/quintic_hermite.hpp")
#include "gapless/interp/quintic_hermite.hpp"
#endif
