// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Everything in gapless.

#include "gapless/core.hpp"
