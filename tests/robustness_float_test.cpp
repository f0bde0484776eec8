// SPDX-License-Identifier: MIT
// Hostile clips through every fill, filter, splice, geometry and metrics entry point, in
// float; robustness_test.cpp (double) runs the same battery in the other scalar (the battery is
// robustness.hpp). Random clips from a fixed seed: NaN patterns, all-NaN markers, one valid
// sample, constants, inf, 1- and 2-frame clips, no markers, huge values, denormals,
// duplicated frames. Nothing may crash or throw anything but gapless::invalid_argument;
// fillers never change a valid sample, report every gap and leave the gaps they do not fill
// NaN; filters keep the length, the time base and the gaps. `make test` runs it under the
// asan preset too.
#include "robustness.hpp"

using Real = float;
constexpr const char* type = "float";

TEST_CASE("robustness (float): hostile clips through the channel-wise fills") { robustness::channelwise_batteries<Real>(type); }

TEST_CASE("robustness (float): hostile clips through the fills across markers") { robustness::across_marker_batteries<Real>(type); }

TEST_CASE("robustness (float): hostile clips through label repair and virtual markers") {
  robustness::relabel_and_virtual_batteries<Real>(type);
}

TEST_CASE("robustness (float): hostile clips through the clip filters and residual analysis") {
  robustness::filter_batteries<Real>(type);
  robustness::residual_battery<Real>(type);
}

TEST_CASE("robustness (float): hostile clips through floor and heading") { robustness::geometry_battery<Real>(type); }

TEST_CASE("robustness (float): hostile takes through boundaries, alignment, every transition and duration model") {
  robustness::splice_batteries<Real>(type);
}

TEST_CASE("robustness (float): hostile clips through compare") { robustness::compare_battery<Real>(type); }
