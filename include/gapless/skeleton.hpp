// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless skeleton: the body inside the markers — joints, segments and poses with forward
/// kinematics, templates of marker sets, calibration (functional joint centres: SCoRE, SARA,
/// sphere and circle fits), inverse kinematics per frame, and label swaps decided by it.

#include "gapless/skeleton/calibrate.hpp"
#include "gapless/skeleton/functional.hpp"
#include "gapless/skeleton/ik.hpp"
#include "gapless/skeleton/labels.hpp"
#include "gapless/skeleton/skeleton.hpp"
#include "gapless/skeleton/template.hpp"
