// SPDX-License-Identifier: MIT
// Editing a recording: the EVENT group (trial events as Vicon Nexus and Mokka write them),
// cutting it to a range of its frames, keeping some of its points.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "c3d/c3d.hpp"

namespace gapless::c3d {

namespace {

/// The strings of EVENT:NAME, or none; at least `used` of them when the parameter is there.
std::vector<std::string> event_strings(const recording& rec, std::string_view name, std::size_t used, bool required) {
  const parameter* p = rec.find_parameter("EVENT", name);
  if (!p) {
    detail::expects(!required || used == 0, [&] {
      return "EVENT:USED is " + std::to_string(used) + " but the file has no EVENT:" + std::string(name);
    });
    return std::vector<std::string>(used);
  }
  auto values = p->as_strings();
  detail::expects(values.size() >= used || !required, [&] {
    return "EVENT:" + std::string(name) + " holds " + std::to_string(values.size()) + " entries but EVENT:USED is " +
           std::to_string(used);
  });
  values.resize(used);
  return values;
}

/// Floats [whole minutes, seconds] for a time in seconds: the seconds keep float's precision
/// within the minute, as Nexus stores them.
std::pair<float, float> minutes_seconds(double seconds) {
  const double minutes = std::floor(seconds / 60.0);
  return {static_cast<float>(minutes), static_cast<float>(seconds - 60.0 * minutes)};
}

} // namespace

std::vector<trial_event> events_of(const recording& rec) {
  const parameter* used_p = rec.find_parameter("EVENT", "USED");
  if (!used_p || used_p->data.empty()) return {};
  const auto used_values = used_p->as_unsigned();
  const std::size_t used = used_values.empty() ? 0 : used_values.front();
  if (used == 0) return {};
  const parameter* times = rec.find_parameter("EVENT", "TIMES");
  detail::expects(times != nullptr, [&] { return "EVENT:USED is " + std::to_string(used) + " but the file has no EVENT:TIMES"; });
  const auto t = times->as_floats();
  // TIMES is (2, USED): minutes and seconds per event; Nexus also writes it flat (2 · USED)
  // in that order. A file with one time per event, (1, USED) or (USED), is read as seconds.
  const auto& d = times->dimensions;
  const bool pairs = (d.size() >= 2 && d[0] == 2) || (d.size() <= 1 && t.size() >= 2 * used);
  detail::expects(t.size() >= (pairs ? 2 : 1) * used, [&] {
    return "EVENT:TIMES holds " + std::to_string(t.size()) + " values but EVENT:USED is " + std::to_string(used) +
           (pairs ? " (two per event: minutes, seconds)" : "");
  });
  const auto labels = event_strings(rec, "LABELS", used, true);
  const auto contexts = event_strings(rec, "CONTEXTS", used, false);
  const auto descriptions = event_strings(rec, "DESCRIPTIONS", used, false);
  const auto subjects = event_strings(rec, "SUBJECTS", used, false);
  std::vector<trial_event> out(used);
  for (std::size_t e = 0; e < used; ++e) {
    out[e].label = labels[e];
    out[e].context = contexts[e];
    out[e].description = descriptions[e];
    out[e].subject = subjects[e];
    out[e].seconds = pairs ? 60.0 * double(t[2 * e]) + double(t[2 * e + 1]) : double(t[e]);
  }
  return out;
}

void set_events(recording& rec, const std::vector<trial_event>& events) {
  detail::expects(events.size() <= 65535, [&] {
    return "set_events: " + std::to_string(events.size()) + " events; EVENT:USED holds at most 65 535";
  });
  std::vector<std::string> contexts, labels, descriptions, subjects;
  std::vector<float> times;
  std::vector<std::int16_t> icons, flags;
  for (std::size_t e = 0; e < events.size(); ++e) {
    const auto& ev = events[e];
    detail::expects(std::isfinite(ev.seconds) && ev.seconds >= 0, [&] {
      return "set_events: event " + std::to_string(e + 1) + " (\"" + ev.label + "\") is at " + std::to_string(ev.seconds) +
             " s; expected a finite time ≥ 0 (frame 1 is 0 s)";
    });
    for (const std::string* text : {&ev.context, &ev.label, &ev.description, &ev.subject})
      detail::expects(text->size() <= 255, [&] {
        return "set_events: event " + std::to_string(e + 1) + " has a text of " + std::to_string(text->size()) +
               " characters; C3D strings hold at most 255";
      });
    contexts.push_back(ev.context);
    labels.push_back(ev.label);
    descriptions.push_back(ev.description);
    subjects.push_back(ev.subject);
    const auto [minutes, seconds] = minutes_seconds(ev.seconds);
    times.push_back(minutes);
    times.push_back(seconds);
    icons.push_back(0);
    flags.push_back(0);
  }
  const int n = static_cast<int>(events.size());
  set_parameter(rec, parameter::from_integers("EVENT", "USED", {static_cast<std::int16_t>(static_cast<std::uint16_t>(n))}, {}));
  set_parameter(rec, parameter::from_strings("EVENT", "CONTEXTS", contexts));
  set_parameter(rec, parameter::from_strings("EVENT", "LABELS", labels));
  set_parameter(rec, parameter::from_strings("EVENT", "DESCRIPTIONS", descriptions));
  set_parameter(rec, parameter::from_strings("EVENT", "SUBJECTS", subjects));
  set_parameter(rec, parameter::from_floats("EVENT", "TIMES", times, {2, n}));
  set_parameter(rec, parameter::from_integers("EVENT", "ICON_IDS", icons, {n}));
  set_parameter(rec, parameter::from_integers("EVENT", "GENERIC_FLAGS", flags, {n}));
}

std::vector<framed_event> events_with_frames(const recording& rec) {
  std::vector<framed_event> out;
  const double rate = rec.points.rate();
  for (auto& e : events_of(rec)) out.push_back({frame_of_event(e.seconds, rate), std::move(e), false});
  for (const auto& e : rec.events)
    out.push_back({rec.points.first_frame() + std::lround(double(e.time_seconds) * rate),
                   trial_event{"", e.label, "", "", double(e.time_seconds)}, true});
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.frame < b.frame; });
  return out;
}

long frame_of_event(double seconds, double rate_hz) { return std::lround(seconds * rate_hz) + 1; }

double seconds_of_frame(long frame, double rate_hz) { return double(frame - 1) / rate_hz; }

recording cut(const recording& rec, Eigen::Index begin, Eigen::Index end, cut_report* report) {
  const Eigen::Index frames = rec.points.frames();
  detail::expects(0 <= begin && begin < end && end <= frames, [&] {
    return "cut: rows [" + std::to_string(begin) + ", " + std::to_string(end) + ") are not a non-empty range of the " +
           std::to_string(frames) + " frames";
  });
  recording out;
  out.points = rec.points.sub_clip(begin, end);
  const Eigen::Index n = end - begin;
  if (rec.residuals.size() > 0) out.residuals = rec.residuals.middleRows(begin, n);
  if (rec.camera_masks.size() > 0) out.camera_masks = rec.camera_masks.middleRows(begin, n);
  out.analog_per_frame = rec.analog_per_frame;
  if (rec.analog.cols() > 0)
    out.analog = rec.analog.middleRows(begin * rec.analog_per_frame, n * rec.analog_per_frame);
  else
    out.analog.resize(0, rec.analog.cols());
  out.labels = rec.labels;
  out.descriptions = rec.descriptions;
  out.units = rec.units;
  out.processor = rec.processor;
  out.point_scale = rec.point_scale;
  out.max_interpolation_gap = rec.max_interpolation_gap;
  out.groups = rec.groups;
  out.parameters = rec.parameters;
  out.warnings = rec.warnings;

  cut_report r;
  r.frames_before = static_cast<long>(frames);
  r.first_frame = out.points.first_frame();
  r.last_frame = out.points.frame_number(n - 1);
  const double rate = rec.points.rate();
  // The header's events count from the first frame stored: they move with it.
  const double shift = double(begin) / rate, length = double(n) / rate;
  for (const event& e : rec.events) {
    const double t = double(e.time_seconds) - shift;
    if (t >= -0.5 / rate && t < length - 0.5 / rate) {
      out.events.push_back(e);
      out.events.back().time_seconds = static_cast<float>(std::max(0.0, t));
      ++r.header_events_kept;
    } else {
      ++r.header_events_dropped;
    }
  }
  // The EVENT group's times count from frame 1: they stay, and only those outside go.
  if (rec.find_parameter("EVENT", "USED")) {
    std::vector<trial_event> kept;
    const auto all = events_of(rec);
    for (const auto& e : all) {
      const long f = frame_of_event(e.seconds, rate);
      if (f >= r.first_frame && f <= r.last_frame) kept.push_back(e);
    }
    r.events_kept = kept.size();
    r.events_dropped = all.size() - kept.size();
    if (r.events_dropped > 0) set_events(out, kept);
  }
  if (report) *report = r;
  return out;
}

recording select_points(const recording& rec, const std::vector<Eigen::Index>& keep) {
  const Eigen::Index points = rec.points.markers(), frames = rec.points.frames();
  std::set<Eigen::Index> seen;
  for (const Eigen::Index m : keep)
    detail::expects(m >= 0 && m < points && seen.insert(m).second, [&] {
      return "select_points: point " + std::to_string(m) + " is not one of the " + std::to_string(points) +
             " points, or is given twice";
    });
  const auto n = static_cast<Eigen::Index>(keep.size());
  std::vector<std::string> names;
  std::vector<point_role> roles;
  for (const Eigen::Index m : keep) names.push_back(rec.points.marker_name(m)), roles.push_back(rec.points.role(m));
  clip<double>::matrix data(frames, 3 * n);
  for (Eigen::Index k = 0; k < n; ++k) data.middleCols(3 * k, 3) = rec.points.data().middleCols(3 * keep[std::size_t(k)], 3);
  recording out = rec;
  out.points = clip<double>(names, std::move(data), rec.points.time());
  out.points.set_roles(roles);
  const auto column = [&](const auto& matrix) {
    std::decay_t<decltype(matrix)> picked(matrix.rows(), n);
    for (Eigen::Index k = 0; k < n; ++k) picked.col(k) = matrix.col(keep[std::size_t(k)]);
    return picked;
  };
  if (rec.residuals.cols() == points) out.residuals = column(rec.residuals);
  if (rec.camera_masks.cols() == points) out.camera_masks = column(rec.camera_masks);
  out.labels.clear();
  out.descriptions.clear();
  for (const Eigen::Index m : keep) {
    const auto i = std::size_t(m);
    out.labels.push_back(i < rec.labels.size() ? rec.labels[i] : rec.points.marker_name(m));
    out.descriptions.push_back(i < rec.descriptions.size() ? rec.descriptions[i] : "");
  }
  return out;
}

} // namespace gapless::c3d
