// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless markers: what the points are — marker names and the named sets (Plug-in-Gait trunk,
/// hand and wrist naming), hands and trunk by name or by movement, links for drawing a stick
/// figure, the vertical axis, and the repair of swapped and jumped labels.

#include "gapless/markers/hands.hpp"
#include "gapless/markers/links.hpp"
#include "gapless/markers/names.hpp"
#include "gapless/markers/relabel.hpp"
#include "gapless/markers/vertical.hpp"
