// SPDX-License-Identifier: MIT
#pragma once
// The transition policies by name: shared by `gapless splice` and the demo. The policies are
// made in transitions.cpp, behind splice::any_transition, so that `concatenate` is compiled
// once for the whole tool (docs/design/build_time.md).

#include <string>
#include <vector>

#include <gapless/splice/any_transition.hpp>

#include "cli.hpp"

namespace gapless::cli {

/// The names `transition_named` knows, for --help and errors.
inline const std::vector<std::string> transition_names{
    "linear", "pchip",  "spline",        "akima",        "makima",       "catmull-rom", "quintic",
    "arched", "minimum-jerk", "minimum-jerk-via", "cross-fade", "motion-match", "auto"};

/// Settings of the named policies: `context` sign frames for the interpolants (0 = every
/// frame), the arch ratio of arched and minimum-jerk-via.
struct transition_settings {
  index_type context = 0;
  double arch_ratio = 0.1;
  bool rigid = false; ///< wrap the policy in splice::rigid_projected
};

/// The transition policy named `name`; throws usage_error for a name not in transition_names.
splice::any_transition<double> transition_named(const std::string& name, const transition_settings& s);

} // namespace gapless::cli
