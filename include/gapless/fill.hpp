// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless fill: gap filling of whole clips.

#include "gapless/fill/bridge.hpp"
#include "gapless/fill/channelwise.hpp"
#include "gapless/fill/report.hpp"
