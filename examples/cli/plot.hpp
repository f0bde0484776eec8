// SPDX-License-Identifier: MIT
#pragma once
// `gapless plot` as a function, for `gapless demo`.

#include <string>
#include <vector>

namespace gapless::cli {

/// What `gapless plot` is asked: its options, by the same names.
struct plot_request {
  std::vector<std::string> in;
  std::string out, kind = "trajectories", markers, raw, annotations, labels, range, title;
  std::string time = "seconds"; ///< the time axis of trajectories: seconds, frames or both
  std::string vertical = "auto"; ///< the up of the paths' projections: auto, x, y or z
};

/// Draws the figure `r` asks for into `r.out`; returns what it drew ("trajectories of 2
/// markers from 2 takes"). Throws usage_error on bad input, as the command does.
std::string write_plot(const plot_request& r);

} // namespace gapless::cli
