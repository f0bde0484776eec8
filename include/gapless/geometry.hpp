// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless geometry: rigid transforms and their fit to point sets; floor, heading, units.

#include "gapless/geometry/frame.hpp"
#include "gapless/geometry/rigid.hpp"
