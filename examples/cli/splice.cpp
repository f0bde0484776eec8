// SPDX-License-Identifier: MIT
// gapless splice [--method M] [--frames N | --duration fixed|distance|fitts] [--max-transition S]
//                [--context K] [--arch R] [--no-trim] [--no-align] [--rotate] [--rigid] [--hands A,B]
//                [--space markers|rotation] [--template T] [--range FIRST:LAST ...] [--annotations FILE.json]
//                A.c3d B.c3d [C.c3d ...] -o OUT.c3d
// — signs recorded one by one into one sentence, with a transition between each pair, made
// from the markers or (--space rotation) from a skeleton calibrated to the first take.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <gapless/splice.hpp>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "json_text.hpp"
#include "methods.hpp"
#include "rotation_transitions.hpp"
#include "segment.hpp"
#include "skeleton_solve.hpp"
#include "transitions.hpp"

namespace gapless::cli {

namespace {

/// The name a sign goes by in the sentence's events: its file's stem and, for a take given with a
/// range, that range ("cat", "story@120:480").
std::string sign_name(const std::string& argument) {
  const take_path t = parse_take_path(argument);
  std::string name = std::filesystem::path(t.file).stem().string();
  if (t.ranged()) name += "@" + (t.first ? std::to_string(*t.first) : "") + ":" + (t.last ? std::to_string(*t.last) : "");
  return name;
}

/// The sentence's parts as events (a sign's name at its first frame; "Transition start" and
/// "Transition end" at a transition's first and last frame), then every take's own events at
/// the sentence frame their frame went to. Events whose frame the sentence does not keep are
/// left out and said on `log`.
std::vector<c3d::trial_event> sentence_events(const splice::sentence<double>& s, const std::vector<std::string>& in,
                                              const std::vector<splice::sign<double>>& signs,
                                              const std::vector<std::vector<c3d::framed_event>>& own, const std::string& method,
                                              std::ostream& log) {
  const auto& c = s.clip;
  const double rate = c.rate();
  std::vector<c3d::trial_event> out;
  const auto at = [&](index_type row) { return c3d::seconds_of_frame(c.frame_number(row), rate); };
  for (const auto& p : s.parts) {
    if (p.end <= p.begin) continue; // a transition of no frames
    if (p.kind == splice::part_kind::sign) {
      out.push_back({"General", sign_name(in[p.index]),
                     "sign " + std::to_string(p.index + 1) + " of " + std::to_string(in.size()) + ": " + in[p.index] + ", " +
                         std::to_string(p.end - p.begin) + " frames",
                     "", at(p.begin)});
    } else {
      const std::string what = "transition " + std::to_string(p.index + 1) + ": " + sign_name(in[p.index]) + " to " +
                               sign_name(in[p.index + 1]) + ", " + std::to_string(p.end - p.begin) + " frames (" + method + ")";
      out.push_back({"General", "Transition start", what, "", at(p.begin)});
      out.push_back({"General", "Transition end", what, "", at(p.end - 1)});
    }
  }
  for (std::size_t k = 0; k < own.size(); ++k) {
    if (own[k].empty()) continue;
    // The sentence row each of the take's frames went to (the first, if several).
    std::vector<index_type> row_of(std::size_t(signs[k].take.frames()), -1);
    for (index_type r = 0; r < index_type(s.sources.size()); ++r)
      if (const auto& src = s.sources[std::size_t(r)]; src.sign == int(k) && row_of[std::size_t(src.row)] < 0)
        row_of[std::size_t(src.row)] = r;
    std::vector<std::string> dropped;
    for (const auto& e : own[k]) {
      const long row = e.frame - signs[k].take.first_frame();
      if (row >= 0 && row < signs[k].take.frames() && row_of[std::size_t(row)] >= 0) {
        out.push_back(e.event);
        if (e.from_header) out.back().context = "General"; // the header's table has no context
        out.back().seconds = at(row_of[std::size_t(row)]);
      } else {
        dropped.push_back(e.event.label + " at frame " + std::to_string(e.frame));
      }
    }
    log << in[k] << ": " << own[k].size() - dropped.size() << " of its " << own[k].size()
        << " events kept at their new frames";
    if (!dropped.empty()) log << "; left out, their frames are not in the sentence: " << joined(dropped);
    log << '\n';
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.seconds < b.seconds; });
  return out;
}

/// What the sentence does not carry from the takes, in one line each (analog, force plates).
void say_what_is_dropped(const std::vector<c3d::recording>& recs, const std::vector<std::string>& in, std::ostream& log) {
  std::vector<std::string> analog, plates;
  for (std::size_t k = 0; k < recs.size(); ++k) {
    if (recs[k].analog.cols() > 0) analog.push_back(in[k] + " (" + std::to_string(recs[k].analog.cols()) + " channels)");
    if (const auto* p = recs[k].find_parameter("FORCE_PLATFORM", "USED"); p && !p->as_integers().empty() && p->as_integers()[0] > 0)
      plates.push_back(in[k] + " (" + std::to_string(p->as_integers()[0]) + ")");
  }
  if (!analog.empty())
    log << "not written: the analog data of " << joined(analog)
        << " — a transition has no samples to give it, and cut analog would not line up with its forces\n";
  if (!plates.empty())
    log << "not written: the force plates of " << joined(plates)
        << " — each take's plates stand where it was recorded, and the sentence moves the takes\n";
}

/// Every hand's movements in every take: what the Fitts law and the arch ratio learn from.
std::vector<splice::movement> natural_movements(const std::vector<splice::sign<double>>& signs,
                                                const std::vector<std::string>& hands) {
  std::vector<splice::movement> out;
  for (const auto& s : signs)
    for (index_type h : markers::hand_markers(s.take, hands)) {
      const auto m = splice::movements(s.take, h);
      out.insert(out.end(), m.begin(), m.end());
    }
  return out;
}

/// The hands `concatenate` and the boundaries use in `take` (read from `file`), printed; a
/// usage_error naming --hands when the guess makes no sense.
void print_hands(const clip<double>& take, const std::string& file, const std::vector<std::string>& hands, axis vertical) {
  const auto choice = guess_hands(take, hands, vertical);
  if (!choice.refused.empty()) throw usage_error(file + ": " + choice.refused + "; name the hand markers with --hands");
  std::cout << file << ": hands " << choice.describe(take) << '\n';
}

/// --method against --space, before any work.
void check_method(const splice_args& o) {
  const bool rotation = o.space == "rotation";
  const auto& names = rotation ? rotation_transition_names() : transition_names;
  if (std::find(names.begin(), names.end(), o.method) == names.end())
    throw usage_error("--method " + o.method + " is not a method " + (rotation ? "in rotation space" : "in marker space") +
                      (rotation ? "; with --space rotation the methods are " : "; add --space rotation for it, or use one of ") +
                      joined(names));
  if (rotation && o.rigid) throw usage_error("--rigid: a transition in rotation space keeps every segment rigid already; drop --rigid");
  if (!rotation && !o.template_name.empty())
    throw usage_error("--template " + o.template_name + ": a template is only used with --space rotation");
}

/// The skeleton of --space rotation: `o.template_name` (or the built-in template that fits,
/// else a proposed one) calibrated to the first take; what it lacks of each take, printed.
skeleton::body<double> rotation_body(const splice_args& o, const std::vector<c3d::recording>& recs) {
  const auto t = choose_template(o.template_name, &recs[0].points, o.in[0]);
  const auto cal = calibrate_take(t, recs[0].points, -1);
  std::cout << "skeleton: " << t.name << " calibrated on " << o.in[0] << ": " << cal.skeleton.joint_count() << " joints, "
            << cal.skeleton.marker_count() << " markers, marker RMS " << splice::detail::fixed(cal.rms_mm, 2) << " mm\n";
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const auto& take = recs[i].points;
    const auto columns = skeleton::marker_columns(cal.skeleton, take);
    if (std::all_of(columns.begin(), columns.end(), [](index_type c) { return c < 0; }))
      throw usage_error("\"" + o.in[i] + "\" has none of the " + std::to_string(columns.size()) + " markers of the skeleton calibrated on \"" +
                        o.in[0] + "\"; splice takes of one subject and marker set, or use --space markers");
    std::vector<std::string> others;
    for (index_type m = 0; m < take.markers(); ++m)
      if (take.is_position(m) && std::find(columns.begin(), columns.end(), m) == columns.end()) others.push_back(take.marker_name(m));
    if (!others.empty())
      std::cout << o.in[i] << ": " << others.size() << " markers not on the skeleton (" << joined(others)
                << "): their transitions are made in marker space (not-a-knot spline)\n";
  }
  return cal.skeleton;
}

} // namespace

double default_max_transition_seconds() { return splice::concatenate_options{}.max_transition_seconds; }

void run_splice(const splice_args& o) {
  // With --json the report is stdout's only text: the log goes to stderr.
  struct log_to_stderr {
    std::streambuf* saved = nullptr;
    explicit log_to_stderr(bool on) : saved(on ? std::cout.rdbuf(std::cerr.rdbuf()) : nullptr) {}
    ~log_to_stderr() { restore(); }
    void restore() {
      if (saved) std::cout.rdbuf(saved);
      saved = nullptr;
    }
    log_to_stderr(const log_to_stderr&) = delete;
    log_to_stderr& operator=(const log_to_stderr&) = delete;
  } redirect(o.json);
  check_method(o);
  std::error_code ec;
  const bool template_file = !o.template_name.empty() && std::filesystem::exists(o.template_name, ec);
  auto inputs = o.in;
  if (template_file) inputs.push_back(o.template_name);
  check_files(inputs, {o.out, o.annotations, o.report});
  if (!o.ranges.empty() && o.ranges.size() != 1 && o.ranges.size() != o.in.size())
    throw usage_error(std::to_string(o.ranges.size()) + " --range options for " + std::to_string(o.in.size()) +
                      " takes; give one for every take or one per take");
  std::vector<c3d::recording> recs;
  for (const auto& in : o.in) recs.push_back(load(in));
  std::vector<std::vector<c3d::framed_event>> own; // each take's events, kept at their new frames
  for (const auto& rec : recs) own.push_back(c3d::events_with_frames(rec));
  say_what_is_dropped(recs, o.in, std::cout);
  const double rate = recs[0].points.rate();
  if (o.frames > 0 && double(o.frames) > std::floor(o.max_transition * rate))
    throw usage_error("--frames " + std::to_string(o.frames) + " is " + splice::detail::fixed(double(o.frames) / rate, 2) +
                      " s at " + o.in[0] + "'s " + splice::detail::fixed(rate, 3) + " Hz; the longest transition is " +
                      splice::detail::fixed(o.max_transition, 2) + " s (" +
                      std::to_string(static_cast<long long>(std::floor(o.max_transition * rate))) +
                      " frames; --max-transition)");
  const auto hands = resolve_markers(recs[0].points, split_names(o.bounds.hands), "--hands", o.in[0]);
  const axis vertical = o.bounds.options(recs[0].points).vertical_axis;
  for (std::size_t i = 0; i < recs.size(); ++i) print_hands(recs[i].points, o.in[i], hands, vertical);
  std::optional<skeleton::body<double>> body;
  if (o.space == "rotation") body = rotation_body(o, recs);
  std::vector<splice::sign<double>> signs;
  nlohmann::json found = nlohmann::json::array();
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const auto& in = o.in[i];
    auto& rec = recs[i];
    if (o.no_trim) {
      signs.push_back(splice::whole_take(std::move(rec.points)));
      std::cout << in << ": whole take, " << signs.back().frames() << " frames\n";
      continue;
    }
    auto bounds = o.bounds;
    if (!o.ranges.empty()) bounds.range = o.ranges[o.ranges.size() == 1 ? 0 : i];
    const auto b = find_sign_boundaries(rec.points, bounds);
    std::cout << in << ": sign at frames " << rec.points.frame_number(b.begin) << " to "
              << rec.points.frame_number(b.end - 1) << " (" << b.end - b.begin << " frames)\n";
    auto j = boundaries_json(rec.points, b);
    j["file"] = in;
    found.push_back(std::move(j));
    // The rest of the take stays as context that cross-fades and validation may read.
    signs.push_back(splice::trim(rec.points, b, rec.points.frames()));
  }
  recs.clear();
  // The takes' own hand movements, which the arch ratio and the Fitts law learn from.
  const auto moves = natural_movements(signs, hands);
  transition_settings ts{.context = o.context, .arch_ratio = o.arch, .rigid = o.rigid};
  if (!o.arch_given && (o.method == "arched" || o.method == "minimum-jerk-via")) {
    ts.arch_ratio = splice::fit_arch_ratio(moves);
    std::cout << "arch ratio " << std::setprecision(3) << ts.arch_ratio << " (median of the takes' movements)\n";
  }
  splice::concatenate_options co;
  co.align = !o.no_align;
  co.alignment.rotate_about_vertical = o.rotate;
  co.alignment.vertical_axis = o.bounds.options(signs[0].take).vertical_axis;
  co.hands = hands;
  co.max_transition_seconds = o.max_transition;
  co.resting_hands_own_timing = o.own_timing;
  const auto duration = [&]() -> splice::any_duration {
    if (o.frames >= 0) return splice::duration::fixed{o.frames};
    if (o.duration == "fixed") return splice::duration::fixed{};
    if (o.duration == "distance") return splice::duration::distance_rate{};
    if (moves.size() < 3)
      throw usage_error("--duration fitts: the takes have " + std::to_string(moves.size()) +
                        " hand movements; need 3 to fit the law (use --duration distance)");
    const auto fit = splice::fit_fitts(moves);
    std::cout << "Fitts law T = " << fit.law.a_s << " + " << fit.law.b_s << " log2(1 + D / " << fit.law.c_mm
              << " mm) s, fitted to " << fit.samples << " movements (rms " << fit.rms_s << " s)\n";
    return fit.law;
  }();
  const auto transition = body ? rotation_transition_named(o.method, *body, ts) : transition_named(o.method, ts);
  const auto s = concatenate_signs(signs, transition, duration, co);
  for (const auto& n : s.notes) std::cout << n << '\n';
  auto out = recording_of(s.clip);
  const auto events = sentence_events(s, o.in, signs, own, o.method, std::cout);
  c3d::set_events(out, events);
  save(out, o.in[0], o.out);
  std::cout << "wrote " << o.out << ": " << s.clip.frames() << " frames (" << std::fixed << std::setprecision(2)
            << double(s.clip.frames()) / s.clip.rate() << " s), " << s.clip.markers() << " markers, " << events.size()
            << " events\n";
  auto j = sentence_json(s, o.in, signs);
  j["output"] = o.out;
  j["method"] = o.method;
  j["space"] = o.space;
  j["boundaries"] = found;
  if (!o.annotations.empty()) {
    std::ofstream file(o.annotations);
    file << json_text(j, 2) << '\n';
    if (!file) throw usage_error("cannot write \"" + o.annotations + "\"");
  }
  if (o.json || !o.report.empty()) {
    nlohmann::json written = nlohmann::json::array();
    for (const auto& e : events)
      written.push_back({{"frame", c3d::frame_of_event(e.seconds, s.clip.rate())},
                         {"time_s", e.seconds},
                         {"context", e.context},
                         {"label", e.label},
                         {"description", e.description}});
    j["events"] = std::move(written);
    j["frames"] = s.clip.frames();
    j["markers"] = s.clip.markers();
    j.erase("sources"); // one per frame: in --annotations, not in the report
    std::cout.flush();
    redirect.restore();
    emit_report(std::move(j), "splice", o.json, o.report);
  }
}

} // namespace gapless::cli
