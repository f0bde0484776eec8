// SPDX-License-Identifier: MIT
// The fill methods by name: the one file of the tool that compiles them (fill, clean and the
// demo call fill_named), see docs/design/build_time.md.
#include "methods.hpp"

#include <gapless/fill.hpp>
#include <gapless/fill/kinematic.hpp>
#include <gapless/interp.hpp>

namespace gapless::cli {

fill::fill_result<double> fill_named(const std::string& name, const std::vector<std::string>& donors, const clip<double>& c,
                                     const fill::fill_options& options) {
  using namespace gapless::interp;
  using fill::channelwise;
  check_donor_count(name, donors);
  const auto run = [&](const auto& method) { return fill::fill_gaps(c, method, options); };
  if (name == "pattern") return run(fill::pattern{.donor = donors.empty() ? std::string() : donors[0]});
  if (name == "rigid") return run(fill::rigid_body{.donors = donors});
  if (name == "pca") return run(fill::pca{});
  if (name == "affine") return run(fill::affine{.donors = donors});
  if (name == "auto") return run(fill::automatic{});
  if (name == "linear") return run(channelwise<linear<double>>{});
  if (name == "pchip") return run(channelwise<pchip<double>>{});
  if (name == "spline") return run(channelwise<cubic_spline<double>>{});
  if (name == "natural-spline") return run(channelwise<cubic_spline<double>>{{.boundary = natural{}}});
  if (name == "akima") return run(channelwise<akima<double>>{});
  if (name == "makima") return run(channelwise<makima<double>>{});
  if (name == "catmull-rom") return run(channelwise<catmull_rom<double>>{});
  if (name == "quintic") return run(channelwise<quintic_spline<double>>{});
  throw usage_error("unknown fill method \"" + name + "\"");
}

fill::fill_result<double> fill_with_skeleton(const std::string& name, const std::vector<std::string>& donors,
                                             const skeleton::body<double>& body, const clip<double>& c,
                                             const fill::fill_options& options) {
  const fill::kinematic<double> kinematic{body};
  auto result = name == "kinematic" ? fill::fill_gaps(c, kinematic, options)
                : name == "auto"    ? fill::fill_gaps(c, fill::automatic{}.with(kinematic), options)
                                    : fill_named(name, donors, c, options);
  fill::check_against_body(body, c, result, {.keep_implausible = options.plausibility.keep_implausible});
  return result;
}

} // namespace gapless::cli
