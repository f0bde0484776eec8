// SPDX-License-Identifier: MIT
#pragma once
// The skeleton work of `gapless skeleton` and `gapless bvh`: which template, calibration and
// inverse kinematics. skeleton_solve.cpp is the one file of the tool that compiles
// skeleton::calibrate and skeleton::solve_motion (docs/design/build_time.md).

#include <string>
#include <vector>

#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/ik.hpp>
#include <gapless/skeleton/template.hpp>

namespace gapless::cli {

/// The markers of `t` (not its optional ones) that `take` does not have as positions (matched as calibrate matches
/// them: by label, without case or "Subject:" prefix), in the template's order.
std::vector<std::string> missing_markers(const skeleton::skeleton_template& t, const clip<double>& take);

/// `--template proposed`: the template skeleton::propose_template makes from the take's rigid
/// clusters (docs/reference/skeleton_propose.md).
inline constexpr const char* proposed_template_name = "proposed";

/// The template `--template` names: a built-in name, "proposed" (from `take`'s rigid clusters;
/// its report on stderr), or a JSON file (skeleton_json.hpp). When `option` is empty, the first
/// built-in template whose markers `take` (read from `file`) all has and sees in some frame;
/// none: a proposed one, with a note on stderr saying what every built-in template lacks.
skeleton::skeleton_template choose_template(const std::string& option, const clip<double>* take, const std::string& file);

/// calibrate(t, take) with the tool's options; `reference_row` −1 for calibrate's choice.
/// The library's refusals come back as usage_error (saying so when `t` was proposed).
skeleton::calibration<double> calibrate_take(const skeleton::skeleton_template& t, const clip<double>& take,
                                             index_type reference_row);

/// solve_motion(b, take) with the default inverse-kinematics options.
skeleton::motion<double> solve_take(const skeleton::body<double>& b, const clip<double>& take);

} // namespace gapless::cli
