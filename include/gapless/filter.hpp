// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// gapless filter: IIR designs as second-order sections, zero-phase filtering with MATLAB and
/// SciPy padding, despiking (Hampel, moving median, acceleration threshold), smoothing
/// splines with GCV, residual analysis, and their gap-aware application to whole clips.

#include "gapless/filter/clip_filter.hpp"
#include "gapless/filter/design.hpp"
#include "gapless/filter/filtfilt.hpp"
#include "gapless/filter/hampel.hpp"
#include "gapless/filter/moving_median.hpp"
#include "gapless/filter/noise.hpp"
#include "gapless/filter/residual_analysis.hpp"
#include "gapless/filter/smoothing_spline.hpp"
#include "gapless/filter/sos.hpp"
#include "gapless/filter/spikes.hpp"
