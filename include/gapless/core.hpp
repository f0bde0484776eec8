// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless core: the clip container, time base, units, gap map, distances, errors and the
/// result shape of the clip stages.

#include "gapless/core/clip.hpp"
#include "gapless/core/distance.hpp"
#include "gapless/core/error.hpp"
#include "gapless/core/gaps.hpp"
#include "gapless/core/point_role.hpp"
#include "gapless/core/result.hpp"
#include "gapless/core/units.hpp"
#include "gapless/core/validated_blend.hpp"
