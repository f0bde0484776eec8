// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Filters applied to whole clips without spreading gaps: every valid run of every marker is
/// filtered on its own, runs too short for the filter are left as they are and reported, and
/// the work is shared among threads by marker. (To filter across gaps, `fill::bridged` fills
/// them first and puts them back after.)

#include <algorithm>
#include <concepts>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/detail/threads.hpp"
#include "gapless/core/error.hpp"
#include "gapless/core/gaps.hpp"
#include "gapless/core/result.hpp"
#include "gapless/filter/filtfilt.hpp"
#include "gapless/filter/hampel.hpp"
#include "gapless/filter/smoothing_spline.hpp"
#include "gapless/filter/spikes.hpp"
#include "gapless/filter/sos.hpp"

namespace gapless::filter {

/// Options shared by the clip filters.
struct clip_filter_options {
  /// Threads to share the markers among (1 = the calling thread only).
  unsigned threads = 1;
  /// Filter model outputs too (angles, forces, moments, powers: points that are not
  /// positions, see `point_role`). Off, they are copied as they are and listed in the
  /// report's `left_alone`.
  bool model_outputs = false;
};

/// A valid run that a filter left as it was.
struct skipped_run {
  std::string marker;
  index_type marker_index = 0;
  index_type begin = 0, end = 0; ///< rows [begin, end)
  std::string reason;
};

/// A sample a despiking filter replaced.
struct replaced_sample {
  std::string marker;
  index_type marker_index = 0;
  index_type row = 0;
  gapless::axis axis = gapless::axis::x;
};

/// What a clip filter did.
struct filter_report {
  std::string filter;
  index_type filtered_runs = 0;
  index_type bridged_gaps = 0; ///< gaps `fill::bridged` filled for the filter (0 otherwise)
  std::vector<skipped_run> skipped;
  std::vector<replaced_sample> replaced;
  /// Points not filtered because they are model outputs (see `clip_filter_options::model_outputs`).
  std::vector<std::string> left_alone{};
};

/// A filtered clip (`.clip`) and the filter's report (`.report`): the shape every clip stage
/// returns (core/result.hpp).
template <std::floating_point Real>
using filter_result = gapless::result<Real, filter_report>;

namespace detail {

/// One marker's valid runs of at least `minimum_length` rows, and the shorter ones.
struct marker_runs {
  std::vector<std::pair<index_type, index_type>> kept, short_runs;
};

inline marker_runs valid_runs(const std::vector<gap>& gaps, index_type frames, index_type minimum_length) {
  marker_runs runs;
  index_type row = 0;
  const auto add = [&](index_type b, index_type e) {
    if (e <= b) return;
    (e - b >= minimum_length ? runs.kept : runs.short_runs).emplace_back(b, e);
  };
  for (const gap& g : gaps) {
    add(row, g.begin);
    row = g.end;
  }
  add(row, frames);
  return runs;
}

} // namespace detail

/// Applies `run_filter` to every valid run of every marker of `in`.
///
/// `run_filter(inputs, outputs, replaced)` writes into `outputs[c]` the filtered `inputs[c]`
/// — runs of equal length, several channels at once so that it can work across them (all the
/// coordinates of all a thread's markers that share the same rows) — and appends to
/// `replaced[c]` the indices, within the run, of samples it replaced (despiking filters;
/// others leave them empty). Inputs and outputs never overlap. It is called from several
/// threads when `options.threads > 1`, on disjoint data.
/// Runs shorter than `minimum_length` are skipped and reported. The output has exactly the
/// input's frames, time base and gaps.
template <std::floating_point Real, class RunFilter>
filter_result<Real> filter_valid_runs(const clip<Real>& in, std::string name, index_type minimum_length,
                                      RunFilter&& run_filter, const clip_filter_options& options = {}) {
  gapless::detail::expects(options.threads >= 1, [] { return std::string("clip_filter_options: threads must be at least 1"); });
  // The output starts uninitialised: each thread writes its own markers, the filtered runs
  // straight from the filter and the rest (gaps, skipped runs) copied, so every sample is
  // read once and written once.
  filter_result<Real> result{clip<Real>(in.marker_names(), typename clip<Real>::matrix(in.frames(), in.data().cols()), in.time()),
                             {std::move(name), 0, 0, {}, {}, {}}};
  clip<Real>& out = result.clip;
  out.set_roles(in.roles());

  const auto thread_count = static_cast<index_type>(std::min<index_type>(options.threads, std::max<index_type>(in.markers(), 1)));
  std::vector<detail::marker_runs> runs(static_cast<std::size_t>(in.markers()));
  std::vector<std::vector<replaced_sample>> replaced(static_cast<std::size_t>(thread_count));
  std::vector<index_type> filtered_runs(static_cast<std::size_t>(thread_count), 0);
  // Markers are dealt to threads in contiguous blocks; each thread groups its runs by rows.
  gapless::detail::run_parts(thread_count, [&](index_type part) {
    const index_type first = in.markers() * part / thread_count, last = in.markers() * (part + 1) / thread_count;
    for (index_type m = first; m < last; ++m) {
      auto& r = runs[static_cast<std::size_t>(m)];
      if (in.is_position(m) || options.model_outputs)
        r = detail::valid_runs(find_gaps(in, m), in.frames(), minimum_length);
      index_type row = 0; // copy what no filter writes: the rows between kept runs
      const auto copy_until = [&](index_type end) {
        if (end > row) out.data().block(row, 3 * m, end - row, 3) = in.data().block(row, 3 * m, end - row, 3);
      };
      for (const auto& [b, e] : r.kept) {
        copy_until(b);
        row = e;
      }
      copy_until(in.frames());
    }
    struct lane {
      index_type marker;
      int axis;
    };
    std::map<std::pair<index_type, index_type>, std::vector<lane>> groups;
    for (index_type m = first; m < last; ++m)
      for (const auto& run : runs[static_cast<std::size_t>(m)].kept) {
        auto& g = groups[run];
        for (int a = 0; a < 3; ++a) g.push_back({m, a});
        ++filtered_runs[static_cast<std::size_t>(part)];
      }
    std::vector<std::span<const Real>> inputs;
    std::vector<std::span<Real>> outputs;
    std::vector<std::vector<index_type>> changed;
    for (const auto& [rows, lanes] : groups) {
      inputs.clear();
      outputs.clear();
      const auto offset = static_cast<std::size_t>(rows.first), length = static_cast<std::size_t>(rows.second - rows.first);
      for (const lane& l : lanes) {
        inputs.push_back(in.channel_span(l.marker, static_cast<axis>(l.axis)).subspan(offset, length));
        outputs.push_back(out.channel_span(l.marker, static_cast<axis>(l.axis)).subspan(offset, length));
      }
      changed.assign(lanes.size(), {});
      run_filter(std::span<const std::span<const Real>>(inputs), std::span<const std::span<Real>>(outputs),
                 std::span<std::vector<index_type>>(changed));
      for (std::size_t c = 0; c < lanes.size(); ++c)
        for (const index_type i : changed[c])
          replaced[static_cast<std::size_t>(part)].push_back(
              {in.marker_name(lanes[c].marker), lanes[c].marker, rows.first + i, static_cast<axis>(lanes[c].axis)});
    }
  });

  // Reports in marker order.
  for (index_type m = 0; m < in.markers(); ++m)
    if (!in.is_position(m) && !options.model_outputs) result.report.left_alone.push_back(in.marker_name(m));
  for (index_type m = 0; m < in.markers(); ++m)
    for (const auto& [b, e] : runs[static_cast<std::size_t>(m)].short_runs)
      result.report.skipped.push_back({in.marker_name(m), m, b, e,
                                       "run of " + std::to_string(e - b) + " frames is shorter than the " +
                                           std::to_string(minimum_length) + " the filter needs"});
  for (index_type part = 0; part < thread_count; ++part) {
    result.report.filtered_runs += filtered_runs[static_cast<std::size_t>(part)];
    for (auto& r : replaced[static_cast<std::size_t>(part)]) result.report.replaced.push_back(std::move(r));
  }
  std::stable_sort(result.report.replaced.begin(), result.report.replaced.end(),
                   [](const replaced_sample& a, const replaced_sample& b) {
                     return a.marker_index != b.marker_index ? a.marker_index < b.marker_index : a.row < b.row;
                   });
  return result;
}

/// Zero-phase filtering of a whole clip: `filtfilt(run, filter, padding)` on every valid run
/// of every channel (all the channels sharing a run are filtered together by
/// `filtfilt_many`). Runs shorter than `minimum_length(filter, padding)` are left and reported.
template <std::floating_point Real>
filter_result<Real> filtfilt(const clip<Real>& in, const sos<Real>& filter, const padding_policy& padding = padding::matlab{},
                             const clip_filter_options& options = {}) {
  const auto minimum = static_cast<index_type>(minimum_length(filter, padding));
  return filter_valid_runs(
      in, "filtfilt (" + std::to_string(filter.size()) + " sections)", minimum,
      [&](std::span<const std::span<const Real>> inputs, std::span<const std::span<Real>> outputs,
          std::span<std::vector<index_type>>) { filtfilt_many(inputs, outputs, filter, padding); },
      options);
}

namespace detail {

/// Runs a one-channel despiker (returning `.filtered` and `.replaced`, as `hampel_result` and
/// `spike_result` do) on every valid run.
template <class Real, class Despike>
filter_result<Real> despike_runs(const clip<Real>& in, std::string name, Despike&& despike,
                                 const clip_filter_options& options) {
  return filter_valid_runs(
      in, std::move(name), 1,
      [&](std::span<const std::span<const Real>> inputs, std::span<const std::span<Real>> outputs,
          std::span<std::vector<index_type>> replaced) {
        for (std::size_t c = 0; c < inputs.size(); ++c) {
          auto r = despike(inputs[c]);
          std::copy(r.filtered.begin(), r.filtered.end(), outputs[c].begin());
          replaced[c] = std::move(r.replaced);
        }
      },
      options);
}

} // namespace detail

/// Hampel despiking of a whole clip (MATLAB `hampel` on every valid run of every channel);
/// the report lists every sample replaced. On real recordings plain Hampel also replaces
/// samples of fast genuine movement; `remove_spikes` is the despiker to use there.
template <std::floating_point Real>
filter_result<Real> hampel(const clip<Real>& in, const hampel_options& hampel_settings,
                           const clip_filter_options& options = {}) {
  return detail::despike_runs(
      in, "hampel (k = " + std::to_string(hampel_settings.half_window) + ")",
      [&](std::span<const Real> x) { return filter::hampel(x, hampel_settings); }, options);
}

/// Spike removal of a whole clip with the local-cubic residual detector (`remove_spikes` on
/// every valid run of every channel); the report lists every sample replaced.
template <std::floating_point Real>
filter_result<Real> remove_spikes(const clip<Real>& in, const spike_options& spike_settings = {},
                                  const clip_filter_options& options = {}) {
  return detail::despike_runs(
      in, "remove_spikes (k = " + std::to_string(spike_settings.half_window) + ")",
      [&](std::span<const Real> x) { return filter::remove_spikes(x, spike_settings); }, options);
}

/// Smoothing-spline filtering of a whole clip: every valid run of every channel replaced by
/// its smoothing spline's values (`filter::smooth` over t in seconds, so λ and variances are
/// in mm and s). Runs shorter than 2·m samples (4 for cubic, 6 for quintic) are left and
/// reported. `smooth<spline_order::quintic>(clip, ...)` for the quintic.
template <spline_order Order = spline_order::cubic, std::floating_point Real>
filter_result<Real> smooth(const clip<Real>& in, const smoothing_options<Real>& spline_options,
                           const clip_filter_options& options = {}) {
  constexpr index_type minimum = 2 * static_cast<index_type>(Order);
  const double rate = in.rate();
  return filter_valid_runs(
      in, "smoothing spline", minimum,
      [&](std::span<const std::span<const Real>> inputs, std::span<const std::span<Real>> outputs,
          std::span<std::vector<index_type>>) {
        if (inputs.empty()) return;
        std::vector<Real> t(inputs[0].size());
        for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<Real>(double(i) / rate);
        for (std::size_t c = 0; c < inputs.size(); ++c) {
          const auto fitted = filter::smooth<Order>(t, std::vector<Real>(inputs[c].begin(), inputs[c].end()), spline_options);
          std::copy(fitted.begin(), fitted.end(), outputs[c].begin());
        }
      },
      options);
}

} // namespace gapless::filter
