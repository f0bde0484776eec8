// SPDX-License-Identifier: MIT
#pragma once
// The transition policies and duration models by name: shared by `gapless splice` and the
// demo.

#include <string>
#include <vector>

#include <gapless/interp.hpp>
#include <gapless/splice.hpp>

#include "cli.hpp"

namespace gapless::cli {

/// The names `with_transition` knows, for --help and errors.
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

/// Calls `fn` with the transition policy named `name`.
template <class Fn>
auto with_transition(const std::string& name, const transition_settings& s, Fn&& fn) {
  using namespace gapless::interp;
  auto call = [&](auto policy) {
    if (s.rigid) return fn(splice::rigid_projected<decltype(policy)>{.inner = policy});
    return fn(policy);
  };
  if (name == "linear") return call(splice::interpolated<linear<double>>{.context_frames = s.context});
  if (name == "pchip") return call(splice::interpolated<pchip<double>>{.context_frames = s.context});
  if (name == "spline") return call(splice::interpolated<cubic_spline<double>>{.context_frames = s.context});
  if (name == "akima") return call(splice::interpolated<akima<double>>{.context_frames = s.context});
  if (name == "makima") return call(splice::interpolated<makima<double>>{.context_frames = s.context});
  if (name == "catmull-rom") return call(splice::interpolated<catmull_rom<double>>{.context_frames = s.context});
  if (name == "quintic")
    return call(splice::interpolated<quintic_spline<double>>{.context_frames = s.context > 0 ? s.context : 48});
  if (name == "arched") return call(splice::arched<>{.context_frames = s.context, .arch_ratio = s.arch_ratio});
  if (name == "minimum-jerk") return call(splice::minimum_jerk{});
  if (name == "minimum-jerk-via") return call(splice::minimum_jerk{.via_arch_ratio = s.arch_ratio});
  if (name == "cross-fade") return call(splice::cross_fade{});
  if (name == "motion-match") return call(splice::motion_matched{});
  if (name == "auto") return call(splice::automatic{});
  throw usage_error("unknown transition method \"" + name + "\"");
}

} // namespace gapless::cli
