// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless metrics: how a spliced take compares with a natural one — speed profiles, SPARC and
/// LDLJ smoothness, dynamic time warping, position errors, path lengths and rigidity drift.

#include "gapless/metrics/compare.hpp"
#include "gapless/metrics/dtw.hpp"
#include "gapless/metrics/smoothness.hpp"
