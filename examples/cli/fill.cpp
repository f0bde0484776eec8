// SPDX-License-Identifier: MIT
// gapless fill --method M [--max-gap FRAMES] [--edges leave|hold|extrapolate] IN.c3d OUT.c3d
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include <gapless/fill.hpp>
#include <gapless/interp.hpp>

#include "cli.hpp"

namespace gapless::cli {

namespace {

/// Calls `fn` with the channel-wise method named `name`.
template <class Fn>
auto with_channelwise_method(const std::string& name, Fn&& fn) {
  using namespace gapless::interp;
  using fill::channelwise;
  if (name == "linear") return fn(channelwise<linear<double>>{});
  if (name == "pchip") return fn(channelwise<pchip<double>>{});
  if (name == "spline") return fn(channelwise<cubic_spline<double>>{});
  if (name == "natural-spline") return fn(channelwise<cubic_spline<double>>{{.boundary = natural{}}});
  if (name == "akima") return fn(channelwise<akima<double>>{});
  if (name == "makima") return fn(channelwise<makima<double>>{});
  if (name == "catmull-rom") return fn(channelwise<catmull_rom<double>>{});
  if (name == "quintic") return fn(channelwise<quintic_spline<double>>{});
  throw usage_error("unknown fill method \"" + name + "\"");
}

const std::map<std::string, fill::edge_policy> edge_names{
    {"leave", fill::edge_policy::leave}, {"hold", fill::edge_policy::hold}, {"extrapolate", fill::edge_policy::extrapolate}};

void print_fill_report(std::ostream& os, const clip<double>& c, const fill::fill_report& report) {
  os << "method " << report.method << ": filled " << report.filled_gaps() << " gaps (" << report.filled_frames()
     << " marker-frames); left " << report.left_gaps() << " gaps (" << report.left_frames() << " marker-frames)\n";
  for (const auto& g : report.gaps) {
    if (g.outcome == fill::gap_outcome::filled) continue;
    os << "  left  " << g.marker << " frames " << c.frame_number(g.gap.begin) << "-" << c.frame_number(g.gap.end - 1)
       << " (" << g.gap.size() << " frames, " << to_string(g.gap.kind) << "): " << to_string(g.outcome) << '\n';
  }
}

} // namespace

void add_fill(CLI::App& app) {
  struct options {
    std::string in, out, method = "spline", edges = "leave";
    index_type max_gap = std::numeric_limits<index_type>::max();
    index_type min_valid = 2;
  };
  auto o = std::make_shared<options>();
  auto* sub = app.add_subcommand("fill", "Fill marker gaps channel by channel with a 1-D interpolant");
  sub->add_option("--method", o->method, "Interpolant")
      ->check(CLI::IsMember({"linear", "pchip", "spline", "natural-spline", "akima", "makima", "catmull-rom", "quintic"}))
      ->capture_default_str();
  sub->add_option("--max-gap", o->max_gap, "Longest gap to fill, in frames (longer gaps stay and are reported)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--edges", o->edges, "Gaps at the start or end: leave, hold or extrapolate")
      ->check(CLI::IsMember({"leave", "hold", "extrapolate"}))
      ->capture_default_str();
  sub->add_option("--min-valid", o->min_valid, "Leave markers with fewer valid frames than this")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("IN", o->in, "C3D file to read")->required();
  sub->add_option("OUT", o->out, "C3D file to write (never the input)")->required();
  sub->callback([o] {
    refuse_to_overwrite(o->in, o->out);
    auto rec = load(o->in);
    const fill::fill_options options{
        .max_gap_frames = o->max_gap, .edges = edge_names.at(o->edges), .min_valid_samples = o->min_valid};
    const auto before = report_gaps(rec.points);
    auto result = with_channelwise_method(o->method, [&](const auto& method) { return fill_gaps(rec.points, method, options); });
    std::cout << "before: " << before.total_gaps() << " gaps, " << before.total_missing() << " missing marker-frames\n";
    print_fill_report(std::cout, rec.points, result.report);
    rec.points = std::move(result.filled);
    const auto after = report_gaps(rec.points);
    std::cout << "after:  " << after.total_gaps() << " gaps, " << after.total_missing() << " missing marker-frames\n";
    save(rec, o->in, o->out);
    std::cout << "wrote " << o->out << '\n';
  });
}

} // namespace gapless::cli
