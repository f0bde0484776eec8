// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless fill: gap filling of whole clips, channel by channel or across markers. The
/// kinematic fill is included on its own (`gapless/fill/kinematic.hpp`): it brings the inverse
/// kinematics of skeleton/ik.hpp, which a file that does not fill from a skeleton should not
/// pay for in compile time.

#include "gapless/fill/affine.hpp"
#include "gapless/fill/auto.hpp"
#include "gapless/fill/body_plausibility.hpp"
#include "gapless/fill/bridge.hpp"
#include "gapless/fill/channelwise.hpp"
#include "gapless/fill/common.hpp"
#include "gapless/fill/pattern.hpp"
#include "gapless/fill/pca.hpp"
#include "gapless/fill/predicted.hpp"
#include "gapless/fill/report.hpp"
#include "gapless/fill/rigid.hpp"
#include "gapless/fill/virtual_marker.hpp"
