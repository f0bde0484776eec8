// SPDX-License-Identifier: MIT
// gapless fill --method M [--donors A,B,C] [--markers A,B] [--max-gap FRAMES] [--template NAME|FILE]
//              [--edges leave|hold|extrapolate] [--min-valid N] [--list] [--dry-run] IN.c3d[@FIRST:LAST] [OUT.c3d]
// gapless fill [options] DIR -o OUTDIR [--jobs N] [--report FILE.json] [--overwrite]   (batch.hpp)
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "batch.hpp"
#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "methods.hpp"
#include "skeleton_solve.hpp"
#include "take_report.hpp"

namespace gapless::cli {

namespace {

void check_kinematic_template(const fill_args& o) {
  if (o.method == "kinematic" && o.template_name.empty())
    throw usage_error("--method kinematic needs --template NAME|FILE (the skeleton it fills from)");
}

/// `gapless fill IN OUT` on one take, its report to `log` (and to `details` when given); in a
/// batch the reader's notes go to `log` too.
take_numbers fill_take(const fill_args& o, const std::string& in, const std::string& out, std::ostream& log, bool batch,
                       take_report* details = nullptr) {
  check_files({in}, {out});
  check_donor_count(o.method, split_names(o.donors));
  auto rec = batch ? load_into_log(in, log) : load(in);
  const auto donors = resolve_markers(rec.points, split_names(o.donors), "--donors", in);
  const fill::fill_options options{.max_gap_frames = o.max_gap,
                                   .edges = edge_names.at(o.edges),
                                   .min_valid_samples = o.min_valid,
                                   .markers = resolve_markers(rec.points, split_names(o.markers), "--markers", in),
                                   .plausibility = {.keep_implausible = o.keep_implausible}};
  const auto before = report_gaps(rec.points);
  check_kinematic_template(o);
  fill::fill_result<double> result;
  if (o.template_name.empty()) {
    result = fill_named(o.method, donors, rec.points, options);
  } else {
    const auto t = choose_template(o.template_name, &rec.points, in);
    const auto calibration = calibrate_take(t, rec.points, -1);
    log << "skeleton: " << t.name << " calibrated to the take, marker RMS " << calibration.rms_mm << " mm\n";
    if (details)
      details->add("skeleton", t.name + " calibrated to the take", {{"marker_rms_mm", calibration.rms_mm}});
    result = fill_with_skeleton(o.method, donors, calibration.skeleton, rec.points, options);
  }
  log << "before: " << before.total_gaps() << " gaps, " << before.total_missing() << " missing marker-frames\n";
  print_fill_report(log, rec.points, result.report, o.list);
  if (details) details->add("fill", result.report, rec.points);
  changed_samples changed(rec.points);
  changed.note(rec.points, result.clip);
  rec.points = std::move(result.clip);
  changed.mark(rec);
  const auto after = report_gaps(rec.points);
  log << "after:  " << after.total_gaps() << " gaps, " << after.total_missing() << " missing marker-frames\n";
  const take_numbers numbers{.gaps_before = before.total_gaps(), .gaps_after = after.total_gaps(),
                             .missing_before = before.total_missing(), .missing_after = after.total_missing(),
                             .spikes = std::nullopt};
  if (o.dry_run) {
    log << "dry run: nothing written" << (out.empty() ? "" : " (not " + out + ")") << '\n';
    return numbers;
  }
  save(rec, in, out);
  log << "wrote " << out << '\n';
  return numbers;
}

} // namespace

void run_fill(const fill_args& o) {
  if (const batch_request batch{"fill", o.in, o.out, o.batch.output_dir, o.batch.report, o.batch.jobs, o.batch.overwrite, o.batch.json}; is_batch(batch)) {
    if (o.dry_run) throw usage_error("--dry-run takes one file, not the folder \"" + o.in + "\"");
    check_donor_count(o.method, split_names(o.donors));
    check_kinematic_template(o);
    run_batch(batch, [&o](const std::string& in, const std::string& out, std::ostream& log) {
      return fill_take(o, in, out, log, true);
    });
    return;
  }
  if (o.out.empty() && !o.dry_run) throw usage_error("OUT is required (the file to write), unless --dry-run");
  check_files({o.in}, {o.out, o.batch.report});
  run_reported(o.dry_run ? "fill --dry-run" : "fill", o.in, o.dry_run ? "" : o.out, o.batch.json, o.batch.report,
               [&o](std::ostream& log, take_report* details) { return fill_take(o, o.in, o.out, log, false, details); });
}

} // namespace gapless::cli
