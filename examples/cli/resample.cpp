// SPDX-License-Identifier: MIT
// gapless resample IN.c3d OUT.c3d --rate HZ [--max-gap FRAMES] [--cutoff HZ]
// — every point (markers and model outputs) at another frame rate: gaps bridged by the spline
// only where `gapless fill` would fill them, low-passed first when going down, then a cubic
// spline through each valid run evaluated at the new frames' times.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <vector>

#include <gapless/filter/design.hpp>
#include <gapless/interp/cubic_spline.hpp>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "filters.hpp"
#include "methods.hpp"

namespace gapless::cli {

namespace {

/// The time of a clip's first frame (frame 1 at 0 s).
double seconds_of_first(const clip<double>& c) { return double(c.first_frame() - 1) / c.rate(); }

/// The times (s, frame 1 at 0 s) of the new frames inside the old ones' span: the first new
/// frame number and their count.
struct new_frames {
  long first = 1;
  index_type count = 0;
};

new_frames frames_at(const clip<double>& c, double rate) {
  const double t0 = seconds_of_first(c), t1 = t0 + double(c.frames() - 1) / c.rate();
  const long first = static_cast<long>(std::ceil(t0 * rate - 1e-9)) + 1;
  const double first_t = double(first - 1) / rate;
  const auto count = static_cast<index_type>(std::floor((t1 - first_t) * rate + 1e-9)) + 1;
  return {first, std::max<index_type>(count, 0)};
}

} // namespace

void run_resample(const resample_args& o) {
  check_files({o.in}, {o.out});
  auto rec = load(o.in);
  const auto& c = rec.points;
  const double from = c.rate(), to = o.rate;
  if (c.frames() < 2) throw usage_error(o.in + " has " + std::to_string(c.frames()) + " frames; resampling needs 2 or more");
  if (o.cutoff && !(to < from)) throw usage_error("--cutoff is the anti-aliasing low-pass of going down; " + o.in + " is at " +
                                                  number_text(from) + " Hz and --rate " + number_text(to) + " Hz is not lower");
  // 1. Gaps: bridged where gapless fill (not-a-knot spline, its plausibility check) would fill them.
  fill::fill_options fill_options;
  fill_options.max_gap_frames = o.max_gap;
  auto filled = fill_named("spline", {}, c, fill_options);
  const auto before = report_gaps(c), bridged = report_gaps(filled.clip);
  std::cout << "gaps: " << before.total_gaps() - bridged.total_gaps() << " of " << before.total_gaps()
            << " bridged by the spline (as gapless fill --method spline --max-gap " << o.max_gap << " would fill them), "
            << bridged.total_gaps() << " kept as gaps\n";
  clip<double> source = std::move(filled.clip);
  // 2. Going down: a zero-phase Butterworth low-pass below the new Nyquist frequency.
  if (to < from) {
    const double cutoff = o.cutoff.value_or(0.4 * to);
    check_lowpass_cutoff("--cutoff", 4, cutoff, from);
    if (!(cutoff < 0.5 * to))
      throw usage_error("--cutoff " + number_text(cutoff) + " Hz is not below the new Nyquist frequency " + number_text(0.5 * to) +
                        " Hz: the resampled take would alias");
    auto low = filtfilt(source, filter::butterworth_lowpass<double>(4, cutoff, from), filter::padding::matlab{});
    std::cout << "anti-aliasing: zero-phase Butterworth low-pass, order 4, " << number_text(cutoff) << " Hz (below the new Nyquist "
              << number_text(0.5 * to) << " Hz)";
    if (!low.report.skipped.empty())
      std::cout << "; " << low.report.skipped.size() << " runs too short to filter kept as they are";
    std::cout << '\n';
    source = std::move(low.clip);
  }
  // 3. The new frames, each point's valid runs through a cubic spline (not-a-knot) at their times.
  const auto nf = frames_at(source, to);
  if (nf.count < 1) throw usage_error(o.in + " is too short for a frame at " + number_text(to) + " Hz");
  // The analog samples stay at their rate when it is a whole multiple of the new one.
  const double analog_rate = rec.analog_rate();
  const double per_frame = analog_rate / to;
  index_type count = nf.count;
  bool keep_analog = false;
  if (rec.analog.cols() > 0) {
    keep_analog = std::abs(per_frame - std::round(per_frame)) < 1e-9 && std::round(per_frame) >= 1;
    if (keep_analog) count = std::min<index_type>(count, rec.analog.rows() / static_cast<index_type>(std::round(per_frame)));
  }
  clip<double> out(source.marker_names(), count, time_base{to, nf.first});
  out.set_roles([&] {
    std::vector<point_role> roles;
    for (index_type m = 0; m < source.markers(); ++m) roles.push_back(source.role(m));
    return roles;
  }());
  const double t0 = seconds_of_first(source);
  std::vector<double> t, x, at, value;
  for (index_type m = 0; m < source.markers(); ++m)
    for (const auto& run : filter::detail::valid_runs(find_gaps(source, m), source.frames(), 1).kept) {
      const double run_first = t0 + double(run.first) / from, run_last = t0 + double(run.second - 1) / from;
      // The new frames whose times fall inside the run.
      const auto k0 = std::max<index_type>(0, static_cast<index_type>(std::ceil((run_first - double(nf.first - 1) / to) * to - 1e-9)));
      const auto k1 = std::min<index_type>(count - 1, static_cast<index_type>(std::floor((run_last - double(nf.first - 1) / to) * to + 1e-9)));
      if (k1 < k0) continue;
      at.clear();
      for (index_type k = k0; k <= k1; ++k) at.push_back(std::clamp(double(nf.first - 1 + k) / to, run_first, run_last));
      value.resize(at.size());
      for (int a = 0; a < 3; ++a) {
        const auto ch = source.channel_span(m, static_cast<axis>(a));
        if (run.second - run.first == 1) {
          std::fill(value.begin(), value.end(), ch[std::size_t(run.first)]);
        } else {
          t.clear();
          x.clear();
          for (index_type r = run.first; r < run.second; ++r) t.push_back(t0 + double(r) / from), x.push_back(ch[std::size_t(r)]);
          interp::cubic_spline<double>(t, x).evaluate(at, value);
        }
        auto target = out.channel_span(m, static_cast<axis>(a));
        for (std::size_t i = 0; i < value.size(); ++i) target[std::size_t(k0) + i] = value[i];
      }
    }
  // Header events count from the first frame stored, which moved.
  const double shift = seconds_of_first(out) - t0;
  for (auto& e : rec.events) e.time_seconds = static_cast<float>(std::max(0.0, double(e.time_seconds) - shift));
  // The analog data start at the first point frame's time: kept only when that did not move.
  keep_analog = keep_analog && std::abs(shift) <= 1e-9;
  const Eigen::Index analog_channels = rec.analog.cols();
  // The recording as read (labels, descriptions, parameters, events), with the new points.
  auto written = recording_of(std::move(out));
  written.labels = std::move(rec.labels);
  written.descriptions = std::move(rec.descriptions);
  written.groups = std::move(rec.groups);
  written.parameters = std::move(rec.parameters);
  written.events = std::move(rec.events);
  written.units = rec.units;
  if (keep_analog) {
    written.analog_per_frame = static_cast<int>(std::round(per_frame));
    written.analog = rec.analog.topRows(count * written.analog_per_frame);
  }
  if (!keep_analog && analog_channels > 0) {
    c3d::set_parameter(written, c3d::parameter::from_integers("ANALOG", "USED", {0}, {}));
    std::cout << "analog: not written (" << analog_channels << " channels at " << number_text(analog_rate)
              << " Hz): their rate is not a whole multiple of " << number_text(to) << " Hz, or the first frame's time moved\n";
  }
  save(written, o.in, o.out);
  const auto after = report_gaps(written.points);
  std::cout << "wrote " << o.out << ": " << written.points.frames() << " frames at " << number_text(to) << " Hz (was "
            << c.frames() << " at " << number_text(from) << " Hz), first frame " << written.points.first_frame() << "; "
            << after.total_gaps() << " gaps; every sample is computed (residual 0)\n";
}

} // namespace gapless::cli
