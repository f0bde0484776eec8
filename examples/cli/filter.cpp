// SPDX-License-Identifier: MIT
// gapless filter [--despike] [--hampel K[,NSIGMA]] [--lowpass HZ | --auto-cutoff | --smooth gcv|mse|VARIANCE]
//                [--order N] [--padding matlab|scipy] [--bridge] [--threads N] IN.c3d OUT.c3d
// gapless filter [options] DIR -o OUTDIR [--jobs N] [--report FILE.json] [--overwrite]   (batch.hpp)
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gapless/fill/bridge.hpp>
#include <gapless/filter.hpp>

#include "batch.hpp"
#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "filters.hpp"
#include "methods.hpp"
#include "take_report.hpp"

namespace gapless::cli {

namespace {

filter::hampel_options parse_hampel(const std::string& text) {
  filter::hampel_options h;
  std::istringstream s(text);
  char comma = 0;
  if (!(s >> h.half_window) || h.half_window < 0 || (s >> comma && (comma != ',' || !(s >> h.sigmas) || h.sigmas < 0)) ||
      !s.eof() || !std::isfinite(h.sigmas))
    throw usage_error("--hampel takes K or K,NSIGMA (e.g. 5 or 5,3), got \"" + text + "\"");
  return h;
}

/// The error variance of `--smooth VARIANCE`: a finite number above 0 (mm^2).
double given_variance(const std::string& text) {
  char* end = nullptr;
  const double variance = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(variance > 0) || !std::isfinite(variance))
    throw usage_error("--smooth takes gcv, mse or an error variance in mm^2 (a finite number above 0), got \"" + text + "\"");
  return variance;
}

/// The longest valid run of marker `m`: [begin, end).
std::pair<index_type, index_type> longest_run(const clip<double>& c, index_type m) {
  std::pair<index_type, index_type> best{0, 0};
  index_type row = 0;
  const auto consider = [&](index_type b, index_type e) {
    if (e - b > best.second - best.first) best = {b, e};
  };
  for (const gap& g : find_gaps(c, m)) {
    consider(row, g.begin);
    row = g.end;
  }
  consider(row, c.frames());
  return best;
}

struct marker_line {
  index_type spikes = 0, skipped = 0;
  std::string cutoff = "-";
};

/// The checks of the options that need no recording (before the first file of a batch).
void check_filter_options(const filter_args& o) {
  const int lowpass_modes = int(o.lowpass.has_value()) + int(o.auto_cutoff) + int(!o.smooth.empty());
  if (lowpass_modes > 1) throw usage_error("choose one of --lowpass, --auto-cutoff and --smooth");
  if (lowpass_modes == 0 && o.hampel.empty() && !o.despike)
    throw usage_error("nothing to do: give --despike, --hampel, --lowpass, --auto-cutoff or --smooth");
  if (!o.hampel.empty()) parse_hampel(o.hampel);
  if (!o.smooth.empty() && o.smooth != "gcv" && o.smooth != "mse") given_variance(o.smooth);
}

/// `gapless filter IN OUT` on one take, its report to `log` (and to `details` when given); in
/// a batch the reader's notes go to `log` too.
take_numbers filter_take(const filter_args& o, const std::string& in_file, const std::string& out_file, std::ostream& log,
                         bool batch, take_report* details = nullptr) {
  check_files({in_file}, {out_file});
  check_filter_options(o);
  const auto settings = o.hampel.empty() ? filter::hampel_options{} : parse_hampel(o.hampel);
  auto rec = batch ? load_into_log(in_file, log) : load(in_file);
  clip<double>& c = rec.points;
  const auto before = report_gaps(c);
  changed_samples changed(c); // for the residual words
  if (o.lowpass) check_lowpass_cutoff("--lowpass", o.order, *o.lowpass, c.rate());
  const filter::clip_filter_options clip_options{.threads = o.threads};
  // Every stage sees either each valid run on its own or, with --bridge, the gaps of up to
  // 60 frames filled by a spline (and put back after).
  const auto stage = [&](const clip<double>& in, auto&& clip_filter) {
    return o.bridge ? fill::bridged(in, clip_filter) : clip_filter(in);
  };
  std::vector<marker_line> lines(static_cast<std::size_t>(c.markers()));
  const auto count_skipped = [&](const filter::filter_report& report) {
    for (const auto& s : report.skipped) ++lines[static_cast<std::size_t>(s.marker_index)].skipped;
  };

  const auto count_spikes = [&](const char* step, filter::filter_result<double>&& result) {
    for (const auto& r : result.report.replaced) ++lines[static_cast<std::size_t>(r.marker_index)].spikes;
    log << result.report.filter << ": replaced " << result.report.replaced.size() << " samples\n";
    if (details) details->add(step, result.report, c);
    changed.note(c, result.clip);
    c = std::move(result.clip);
  };
  if (o.despike)
    count_spikes("despike", stage(c, [&](const clip<double>& in) { return remove_spikes(in, clip_options); }));
  if (!o.hampel.empty()) {
    count_spikes("hampel", stage(c, [&](const clip<double>& in) { return hampel(in, settings, clip_options); }));
  }
  const auto padding = padding_of(o.padding);
  if (o.lowpass) {
    const auto lowpass = filter::butterworth_lowpass<double>(o.order, *o.lowpass, c.rate());
    auto [out, report] = stage(c, [&](const clip<double>& in) { return filtfilt(in, lowpass, padding, clip_options); });
    for (auto& l : lines) {
      std::ostringstream s;
      s << *o.lowpass << " Hz";
      l.cutoff = s.str();
    }
    count_skipped(report);
    if (details) details->add("lowpass", report, c);
    changed.note(c, out);
    c = std::move(out);
  } else if (o.auto_cutoff) {
    for (index_type m = 0; m < c.markers(); ++m) {
      if (!c.is_position(m)) {
        lines[static_cast<std::size_t>(m)].cutoff = "(model output)";
        continue;
      }
      const auto [b, e] = longest_run(c, m);
      const auto lowpass_at = [&](std::span<const double> x, double fc) {
        return filter::filtfilt(x, filter::butterworth_lowpass<double>(o.order, fc, c.rate()), padding);
      };
      std::vector<std::span<const double>> channels;
      for (int a = 0; a < 3; ++a)
        channels.push_back(c.channel_span(m, static_cast<axis>(a)).subspan(static_cast<std::size_t>(b), static_cast<std::size_t>(e - b)));
      const auto probe = filter::butterworth_lowpass<double>(o.order, 0.4 * c.rate(), c.rate());
      if (static_cast<std::size_t>(e - b) < filter::minimum_length(probe, padding)) {
        lines[static_cast<std::size_t>(m)].cutoff = "(too short)";
        continue;
      }
      const auto analysis = filter::residual_analysis<double>(channels, c.rate(), lowpass_at);
      const std::vector<std::string> name{c.marker_name(m)};
      const auto lowpass = filter::butterworth_lowpass<double>(o.order, analysis.cutoff_hz, c.rate());
      const clip<double> one = c.select_markers(name);
      auto [out, report] = stage(one, [&](const clip<double>& in) { return filtfilt(in, lowpass, padding, clip_options); });
      changed.note(one, out, m);
      c.marker(m) = out.marker(0);
      std::ostringstream s;
      s << std::fixed << std::setprecision(1) << analysis.cutoff_hz << " Hz";
      lines[static_cast<std::size_t>(m)].cutoff = s.str();
      lines[static_cast<std::size_t>(m)].skipped += static_cast<index_type>(report.skipped.size());
    }
    if (details)
      details->add("auto-cutoff", "each marker low-passed at the cutoff of its residual analysis (Winter), on its longest "
                                  "valid run; the cutoffs are in markers");
  } else if (!o.smooth.empty()) {
    filter::smoothing_spline<double>::options spline;
    if (o.smooth == "gcv") {
      spline.smoothing = filter::generalized_cross_validation{};
    } else if (o.smooth == "mse") {
      // Every channel pooled, model outputs too, as the command always has.
      const auto estimate = filter::noise_variance(c, {.model_outputs = true});
      if (!estimate) throw usage_error("--smooth mse: no three consecutive valid samples to estimate the noise from");
      const double variance = *estimate;
      log << "noise variance estimated from second differences: " << variance << " mm^2\n";
      if (details)
        details->add("noise variance", "estimated from second differences, every channel pooled", {{"variance_mm2", variance}});
      spline.smoothing = filter::predicted_mse{.variance = variance};
    } else {
      spline.smoothing = filter::given_variance{.variance = given_variance(o.smooth)};
    }
    auto [out, report] = stage(c, [&](const clip<double>& in) { return filter::smooth(in, spline, clip_options); });
    for (auto& l : lines) l.cutoff = "spline (" + o.smooth + ")";
    count_skipped(report);
    if (details) details->add("smooth", report, c);
    changed.note(c, out);
    c = std::move(out);
  }

  std::size_t width = 6;
  for (const auto& n : c.marker_names()) width = std::max(width, n.size());
  log << std::left << std::setw(static_cast<int>(width)) << "marker" << std::right << std::setw(8) << "spikes"
      << std::setw(16) << "low-pass" << std::setw(14) << "runs skipped" << '\n';
  index_type spikes = 0;
  for (index_type m = 0; m < c.markers(); ++m) {
    const auto& l = lines[static_cast<std::size_t>(m)];
    log << std::left << std::setw(static_cast<int>(width)) << c.marker_name(m) << std::right << std::setw(8) << l.spikes
        << std::setw(16) << l.cutoff << std::setw(14) << l.skipped << '\n';
    if (details) details->add_marker(c.marker_name(m), l.spikes, l.cutoff, l.skipped);
    spikes += l.spikes;
  }
  if (const auto outputs = model_outputs(c); !outputs.empty())
    log << left_alone_text(outputs).substr(2) << " (the filters work on markers)\n";
  changed.mark(rec);
  save(rec, in_file, out_file);
  log << "wrote " << out_file << '\n';
  const auto after = report_gaps(c);
  return {.gaps_before = before.total_gaps(), .gaps_after = after.total_gaps(), .missing_before = before.total_missing(),
          .missing_after = after.total_missing(), .spikes = spikes};
}

} // namespace

void run_filter(const filter_args& o) {
  if (const batch_request batch{"filter", o.in, o.out, o.batch.output_dir, o.batch.report, o.batch.jobs, o.batch.overwrite, o.batch.json}; is_batch(batch)) {
    check_filter_options(o);
    run_batch(batch, [&o](const std::string& in, const std::string& out, std::ostream& log) {
      return filter_take(o, in, out, log, true);
    });
    return;
  }
  if (o.out.empty()) throw usage_error("OUT is required (the file to write)");
  check_files({o.in}, {o.out, o.batch.report});
  run_reported("filter", o.in, o.out, o.batch.json, o.batch.report,
               [&o](std::ostream& log, take_report* details) { return filter_take(o, o.in, o.out, log, false, details); });
}

} // namespace gapless::cli
