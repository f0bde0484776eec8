// SPDX-License-Identifier: MIT
// gapless fill --method M [--donors A,B,C] [--markers A,B] [--max-gap FRAMES]
//              [--edges leave|hold|extrapolate] [--min-valid N] [--list] IN.c3d OUT.c3d
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gapless/fill.hpp>
#include <gapless/interp.hpp>

#include "cli.hpp"

namespace gapless::cli {

namespace {

std::vector<std::string> split_names(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// Calls `fn` with the method named `name` (`donors` for pattern and rigid).
template <class Fn>
auto with_method(const std::string& name, const std::vector<std::string>& donors, Fn&& fn) {
  using namespace gapless::interp;
  using fill::channelwise;
  if (!donors.empty() && name != "pattern" && name != "rigid")
    throw usage_error("--donors applies to --method pattern or rigid, not " + name);
  if (name == "pattern") {
    if (donors.size() > 1) throw usage_error("pattern fill takes one donor, got " + std::to_string(donors.size()));
    return fn(fill::pattern{.donor = donors.empty() ? std::string() : donors[0]});
  }
  if (name == "rigid") return fn(fill::rigid_body{.donors = donors});
  if (name == "pca") return fn(fill::pca{});
  if (name == "auto") return fn(fill::automatic{});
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

void print_fill_report(std::ostream& os, const clip<double>& c, const fill::fill_report& report, bool list_filled) {
  os << "method " << report.method << ": filled " << report.filled_gaps() << " gaps (" << report.filled_frames()
     << " marker-frames); left " << report.left_gaps() << " gaps (" << report.left_frames() << " marker-frames)\n";
  for (const auto& g : report.gaps) {
    const bool filled = g.outcome == fill::gap_outcome::filled;
    if (filled && !list_filled) continue;
    os << (filled ? "  filled " : "  left   ") << g.marker << " frames " << c.frame_number(g.gap.begin) << "-"
       << c.frame_number(g.gap.end - 1) << " (" << g.gap.size() << " frames, " << to_string(g.gap.kind)
       << "): " << (filled ? (g.note.empty() ? std::string("filled") : g.note) : std::string(to_string(g.outcome)))
       << '\n';
  }
}

} // namespace

void add_fill(CLI::App& app) {
  struct options {
    std::string in, out, method = "spline", edges = "leave", donors, markers;
    index_type max_gap = std::numeric_limits<index_type>::max();
    index_type min_valid = 2;
    bool list = false;
  };
  auto o = std::make_shared<options>();
  auto* sub = app.add_subcommand("fill", "Fill marker gaps: channel by channel with a 1-D interpolant, or from other markers");
  sub->add_option("--method", o->method,
                  "Interpolant (linear, pchip, spline, natural-spline, akima, makima, catmull-rom, quintic) or "
                  "multi-marker method (pattern, rigid, pca, auto)")
      ->check(CLI::IsMember({"linear", "pchip", "spline", "natural-spline", "akima", "makima", "catmull-rom", "quintic",
                             "pattern", "rigid", "pca", "auto"}))
      ->capture_default_str();
  sub->add_option("--donors", o->donors, "Donor markers: one for pattern, three or more for rigid (default: chosen per gap)");
  sub->add_option("--markers", o->markers, "Fill only these markers, comma-separated (default: all)");
  sub->add_flag("--list", o->list, "List every gap filled and what filled it");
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
    const fill::fill_options options{.max_gap_frames = o->max_gap,
                                     .edges = edge_names.at(o->edges),
                                     .min_valid_samples = o->min_valid,
                                     .markers = split_names(o->markers)};
    const auto before = report_gaps(rec.points);
    auto result = with_method(o->method, split_names(o->donors),
                              [&](const auto& method) { return fill_gaps(rec.points, method, options); });
    std::cout << "before: " << before.total_gaps() << " gaps, " << before.total_missing() << " missing marker-frames\n";
    print_fill_report(std::cout, rec.points, result.report, o->list);
    rec.points = std::move(result.filled);
    const auto after = report_gaps(rec.points);
    std::cout << "after:  " << after.total_gaps() << " gaps, " << after.total_missing() << " missing marker-frames\n";
    save(rec, o->in, o->out);
    std::cout << "wrote " << o->out << '\n';
  });
}

} // namespace gapless::cli
