// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless splice: signs into sentences — sign boundaries, trimming, alignment, duration
/// models, transition policies (and `any_transition`, one chosen at run time) and `concatenate`.

#include "gapless/splice/align.hpp"
#include "gapless/splice/all_signs.hpp"
#include "gapless/splice/matched_signs.hpp"
#include "gapless/splice/any_transition.hpp"
#include "gapless/splice/automatic.hpp"
#include "gapless/splice/boundaries.hpp"
#include "gapless/splice/concatenate.hpp"
#include "gapless/splice/duration.hpp"
#include "gapless/splice/fallback.hpp"
#include "gapless/splice/motion.hpp"
#include "gapless/splice/rigid_projected.hpp"
#include "gapless/splice/sign.hpp"
#include "gapless/splice/transition.hpp"
