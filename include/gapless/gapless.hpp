// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Everything in gapless. (Indices are `gapless::index_type`, Eigen's signed index: not
/// `index`, which POSIX already declares as a function in the global namespace.)

#include "gapless/core.hpp"
#include "gapless/interp.hpp"
#include "gapless/geometry.hpp"
#include "gapless/rotation.hpp"
#include "gapless/markers.hpp"
#include "gapless/fill.hpp"
#include "gapless/filter.hpp"
#include "gapless/skeleton.hpp"
#include "gapless/splice.hpp"
#include "gapless/metrics.hpp"
