// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless geometry: rigid transforms and their fit to point sets.

#include "gapless/geometry/rigid.hpp"
