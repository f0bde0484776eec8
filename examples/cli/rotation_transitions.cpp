// SPDX-License-Identifier: MIT
// Rotation-space transitions by name (rotation_transitions.hpp).
#include "rotation_transitions.hpp"

#include <algorithm>
#include <cctype>

#include <gapless/interp/cubic_spline.hpp>
#include <gapless/rotation/bspline_interpolant.hpp>
#include <gapless/rotation/c2_spline_interpolant.hpp>
#include <gapless/rotation/euler_lerp_interpolant.hpp>
#include <gapless/rotation/minimum_jerk_interpolant.hpp>
#include <gapless/rotation/slerp_interpolant.hpp>
#include <gapless/rotation/squad_interpolant.hpp>
#include <gapless/splice/automatic.hpp>
#include <gapless/splice/fallback.hpp>
#include <gapless/splice/rotation_space.hpp>

namespace gapless::cli {

namespace {

namespace rot = gapless::rotation;
using markers_spline = splice::interpolated<interp::cubic_spline<double>>;

std::string euler_method(rot::euler_order order) {
  std::string out = "euler-";
  for (const char* c = rot::euler_name(order); *c; ++c) out += char(std::tolower(static_cast<unsigned char>(*c)));
  return out;
}

/// in_rotation_space<R> over `body`, `context` rows a side (0: R's default), the markers the
/// body lacks by the marker-space spline.
template <class R>
splice::with_fallback<splice::in_rotation_space<R>, markers_spline> in_rotation(const skeleton::body<double>& body, index_type context,
                                                                               typename R::options options = {}) {
  splice::in_rotation_space<R> p{.body = body, .rotation_options = options};
  if (context > 0) p.context_frames = context;
  return {.primary = std::move(p)};
}

} // namespace

const std::vector<std::string>& rotation_transition_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out{"slerp", "squad"};
    for (const auto order : rot::every_euler_order) out.push_back(euler_method(order));
    out.insert(out.end(), {"bspline", "c2", "minimum-jerk", "auto"});
    return out;
  }();
  return names;
}

splice::any_transition<double> rotation_transition_named(const std::string& name, const skeleton::body<double>& body,
                                                         const transition_settings& s) {
  if (s.rigid) throw usage_error("--rigid: a transition in rotation space keeps every segment rigid already; drop --rigid");
  if (name == "slerp") return in_rotation<rot::slerp_interpolant<double>>(body, s.context);
  if (name == "squad") return in_rotation<rot::squad_interpolant<double>>(body, s.context);
  if (name == "bspline") return in_rotation<rot::bspline_interpolant<double>>(body, s.context);
  if (name == "c2") return in_rotation<rot::c2_spline_interpolant<double>>(body, s.context);
  if (name == "minimum-jerk") return in_rotation<rot::minimum_jerk_interpolant<double>>(body, s.context);
  for (const auto order : rot::every_euler_order)
    if (name == euler_method(order)) return in_rotation<rot::euler_lerp_interpolant<double>>(body, s.context, {.order = order});
  if (name == "auto")
    return splice::automatic{}.with(in_rotation<rot::c2_spline_interpolant<double>>(body, s.context),
                                    in_rotation<rot::squad_interpolant<double>>(body, s.context));
  throw usage_error("unknown rotation-space method \"" + name + "\"");
}

} // namespace gapless::cli
