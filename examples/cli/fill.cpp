// SPDX-License-Identifier: MIT
// gapless fill --method M [--donors A,B,C] [--markers A,B] [--max-gap FRAMES] [--template NAME|FILE]
//              [--edges leave|hold|extrapolate] [--min-valid N] [--list] [--dry-run] IN.c3d[@FIRST:LAST] [OUT.c3d]
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "methods.hpp"
#include "skeleton_solve.hpp"

namespace gapless::cli {

void run_fill(const fill_args& o) {
  if (o.out.empty() && !o.dry_run) throw usage_error("OUT is required (the file to write), unless --dry-run");
  check_files({o.in}, {o.out});
  check_donor_count(o.method, split_names(o.donors));
  auto rec = load(o.in);
  const auto donors = resolve_markers(rec.points, split_names(o.donors), "--donors", o.in);
  const fill::fill_options options{.max_gap_frames = o.max_gap,
                                   .edges = edge_names.at(o.edges),
                                   .min_valid_samples = o.min_valid,
                                   .markers = resolve_markers(rec.points, split_names(o.markers), "--markers", o.in),
                                   .plausibility = {.keep_implausible = o.keep_implausible}};
  const auto before = report_gaps(rec.points);
  if (o.method == "kinematic" && o.template_name.empty())
    throw usage_error("--method kinematic needs --template NAME|FILE (the skeleton it fills from)");
  fill::fill_result<double> result;
  if (o.template_name.empty()) {
    result = fill_named(o.method, donors, rec.points, options);
  } else {
    const auto t = choose_template(o.template_name, &rec.points, o.in);
    const auto calibration = calibrate_take(t, rec.points, -1);
    std::cout << "skeleton: " << t.name << " calibrated to the take, marker RMS " << calibration.rms_mm << " mm\n";
    result = fill_with_skeleton(o.method, donors, calibration.skeleton, rec.points, options);
  }
  std::cout << "before: " << before.total_gaps() << " gaps, " << before.total_missing() << " missing marker-frames\n";
  print_fill_report(std::cout, rec.points, result.report, o.list);
  changed_samples changed(rec.points);
  changed.note(rec.points, result.clip);
  rec.points = std::move(result.clip);
  changed.mark(rec);
  const auto after = report_gaps(rec.points);
  std::cout << "after:  " << after.total_gaps() << " gaps, " << after.total_missing() << " missing marker-frames\n";
  if (o.dry_run) {
    std::cout << "dry run: nothing written" << (o.out.empty() ? "" : " (not " + o.out + ")") << '\n';
    return;
  }
  save(rec, o.in, o.out);
  std::cout << "wrote " << o.out << '\n';
}

} // namespace gapless::cli
