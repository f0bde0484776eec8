// SPDX-License-Identifier: MIT
// gapless fill --method M [--donors A,B,C] [--markers A,B] [--max-gap FRAMES]
//              [--edges leave|hold|extrapolate] [--min-valid N] [--list] IN.c3d OUT.c3d
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "checks.hpp"
#include "cli.hpp"
#include "methods.hpp"

namespace gapless::cli {

void add_fill(CLI::App& app) {
  struct options {
    std::string in, out, method = "spline", edges = "leave", donors, markers;
    index_type max_gap = 200; // as gapless clean; see docs/howto/fill.md for Nexus's and QTM's
    index_type min_valid = 2;
    bool list = false, keep_implausible = false;
  };
  auto o = std::make_shared<options>();
  auto* sub = app.add_subcommand("fill", "Fill marker gaps: channel by channel with a 1-D interpolant, or from other markers");
  sub->add_option("--method", o->method,
                  "Interpolant (linear, pchip, spline, natural-spline, akima, makima, catmull-rom, quintic) or "
                  "multi-marker method (pattern, rigid, pca, affine, auto)")
      ->check(CLI::IsMember({"linear", "pchip", "spline", "natural-spline", "akima", "makima", "catmull-rom", "quintic",
                             "pattern", "rigid", "pca", "affine", "auto"}))
      ->capture_default_str();
  sub->add_option("--donors", o->donors, "Donor markers: one for pattern, three or more for rigid, two or more for affine (default: chosen per gap)");
  sub->add_option("--markers", o->markers, "Fill only these markers, comma-separated (default: all)");
  sub->add_flag("--list", o->list, "List every gap filled and what filled it");
  sub->add_option("--max-gap", o->max_gap, "Longest gap to fill, in frames (longer gaps stay and are reported)")
      ->check(whole_number("frames", 0))
      ->capture_default_str();
  sub->add_flag("--keep-implausible", o->keep_implausible,
                "Keep fills that fail the plausibility check (speed, acceleration, reach, rigid neighbours) and flag them, "
                "instead of leaving those gaps");
  sub->add_option("--edges", o->edges, "Gaps at the start or end: leave, hold or extrapolate")
      ->check(CLI::IsMember({"leave", "hold", "extrapolate"}))
      ->capture_default_str();
  sub->add_option("--min-valid", o->min_valid, "Leave markers with fewer valid frames than this")
      ->check(whole_number("frames", 0))
      ->capture_default_str();
  sub->add_option("IN", o->in, "C3D file to read")->required();
  sub->add_option("OUT", o->out, "C3D file to write (never the input)")->required();
  sub->callback([o] {
    check_files({o->in}, {o->out});
    check_donor_count(o->method, split_names(o->donors));
    auto rec = load(o->in);
    const auto donors = resolve_markers(rec.points, split_names(o->donors), "--donors", o->in);
    const fill::fill_options options{.max_gap_frames = o->max_gap,
                                     .edges = edge_names.at(o->edges),
                                     .min_valid_samples = o->min_valid,
                                     .markers = resolve_markers(rec.points, split_names(o->markers), "--markers", o->in),
                                     .plausibility = {.keep_implausible = o->keep_implausible}};
    const auto before = report_gaps(rec.points);
    auto result = fill_named(o->method, donors, rec.points, options);
    std::cout << "before: " << before.total_gaps() << " gaps, " << before.total_missing() << " missing marker-frames\n";
    print_fill_report(std::cout, rec.points, result.report, o->list);
    changed_samples changed(rec.points);
    changed.note(rec.points, result.filled);
    rec.points = std::move(result.filled);
    changed.mark(rec);
    const auto after = report_gaps(rec.points);
    std::cout << "after:  " << after.total_gaps() << " gaps, " << after.total_missing() << " missing marker-frames\n";
    save(rec, o->in, o->out);
    std::cout << "wrote " << o->out << '\n';
  });
}

} // namespace gapless::cli
