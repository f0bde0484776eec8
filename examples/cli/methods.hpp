// SPDX-License-Identifier: MIT
#pragma once
// The fill methods and filter paddings by name, and the fill report as text: shared by
// `gapless fill`, `gapless filter` and `gapless clean`.

#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gapless/fill/channelwise.hpp>
#include <gapless/fill/report.hpp>
#include <gapless/filter/filtfilt.hpp>
#include <gapless/skeleton/skeleton.hpp>

#include "cli.hpp"
#include "common/split.hpp"

namespace gapless::cli {

/// Marker or method names from a comma-separated option value.
inline std::vector<std::string> split_names(const std::string& list) { return gapless::examples::split_list(list); }

/// The fill methods `fill_named` knows, for --help, checks and errors.
inline const std::vector<std::string> fill_method_names{"linear", "pchip",   "spline", "natural-spline", "akima",
                                                        "makima", "catmull-rom", "quintic", "pattern", "rigid",
                                                        "pca",    "affine",  "auto"};

/// Throws usage_error unless `donors` suit the fill method `name`: none, or one for pattern,
/// three or more for rigid, two or more for affine; none for the other methods.
inline void check_donor_count(const std::string& name, const std::vector<std::string>& donors) {
  if (donors.empty()) return;
  if (name != "pattern" && name != "rigid" && name != "affine")
    throw usage_error("--donors applies to --method pattern, rigid or affine, not " + name);
  const std::size_t n = donors.size();
  if (name == "pattern" && n != 1)
    throw usage_error("--method pattern takes one donor, got " + std::to_string(n));
  if (name == "rigid" && n < 3)
    throw usage_error("--method rigid needs at least 3 donors (a rigid body needs at least 3 markers), got " +
                      std::to_string(n));
  if (name == "affine" && n < 2)
    throw usage_error("--method affine needs at least 2 donors (an affine combination of one marker is that marker), got " +
                      std::to_string(n));
}

/// Fills the gaps of `c` with the method named `name` (`donors` for pattern, rigid and
/// affine). Defined in methods.cpp, the one file of the tool that compiles the fill methods.
fill::fill_result<double> fill_named(const std::string& name, const std::vector<std::string>& donors, const clip<double>& c,
                                     const fill::fill_options& options);

/// Fills the gaps of `c` knowing the calibrated skeleton `body`: `name` "kinematic" is the
/// kinematic fill alone, "auto" the automatic fill with the kinematic candidate, any other
/// name as `fill_named`; then every fill is checked against the body's bone lengths
/// (`fill::check_against_body`). Defined in methods.cpp.
fill::fill_result<double> fill_with_skeleton(const std::string& name, const std::vector<std::string>& donors,
                                             const skeleton::body<double>& body, const clip<double>& c,
                                             const fill::fill_options& options);

inline const std::map<std::string, fill::edge_policy> edge_names{
    {"leave", fill::edge_policy::leave}, {"hold", fill::edge_policy::hold}, {"extrapolate", fill::edge_policy::extrapolate}};

/// The report's summary, then a line per gap left (and per filled gap under `list_filled`, per
/// flagged fill always), in the library's words (fill::summary, fill::describe).
inline void print_fill_report(std::ostream& os, const clip<double>& c, const fill::fill_report& report, bool list_filled) {
  os << fill::summary(report) << '\n';
  for (const auto& g : report.gaps)
    if (g.outcome != fill::gap_outcome::filled || list_filled || !g.implausibility.empty())
      os << "  " << fill::describe(g, c.first_frame()) << '\n';
}

/// The filtfilt padding named on the command line or in a config: "matlab" or "scipy".
inline filter::padding_policy padding_of(const std::string& name) {
  if (name == "scipy") return filter::padding::scipy{};
  if (name != "matlab") throw usage_error("padding must be matlab or scipy, got \"" + name + "\"");
  return filter::padding::matlab{};
}

} // namespace gapless::cli
