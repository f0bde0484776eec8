// SPDX-License-Identifier: MIT
// gapless view IN.c3d [IN2.c3d] -o OUT.html [--labels A,B] [--annotations SPLICE.json]
//              [--links A-B,C-D] [--trail SECONDS] [--title T] [--vertical auto|x|y|z]
//              [--skeleton NAME|TEMPLATE.json|SKELETON.json]
// — one self-contained HTML page that plays the takes side by side as stick figures (at 100,
// 50 or 25 % speed), with the transitions of a spliced sentence marked on the timeline, and
// the skeleton's bones beside the markers when one is given.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <gapless/markers.hpp>

#include "checks.hpp"
#include "cli.hpp"
#include "json_text.hpp"
#include "segment.hpp"
#include "view.hpp"
#include "view_bones.hpp"
#include "methods.hpp"
#include "view/player_html.hpp" // generated from examples/view/player.html

namespace gapless::cli {

namespace {

using markers::marker_pair;
using markers::detail::upper; // one upper-casing for marker names, as the markers room matches them

/// An event of the take on the timeline: the EVENT group's (frame 1 at 0 s) and the header
/// table's (its times from the first frame stored), in the file's frame numbers.
struct take_event {
  long frame = 0;
  std::string label, context, description, source;
};

std::vector<take_event> events_of_take(const c3d::recording& rec) {
  std::vector<take_event> out;
  for (const auto& [frame, e, from_header] : c3d::events_with_frames(rec))
    out.push_back({frame, e.label, e.context, e.description, from_header ? "header" : "EVENT"});
  return out;
}

/// One take as the page shows it.
struct take {
  std::string file, label;
  c3d::recording rec;
  std::vector<index_type> shown;    ///< clip point indices in the page: every point
  std::vector<std::string> names;   ///< their names
  std::vector<index_type> hidden;   ///< into `shown`: model outputs and axis points, hidden until asked for
  std::set<marker_pair> links;      ///< into `shown`
  std::size_t rule_links = 0, rigid_links = 0;
  std::vector<index_type> trail;    ///< into `shown`
  std::size_t model_outputs = 0, axis_points = 0;
  std::vector<take_event> events;
  std::optional<bone_tracks> bones; ///< --skeleton
};

take load_take(const std::string& file) {
  take t;
  t.file = file;
  t.rec = load(file);
  const auto& c = t.rec.points;
  if (c.frames() == 0) throw usage_error("\"" + file + "\" has no frames");
  for (index_type m = 0; m < c.markers(); ++m) {
    t.shown.push_back(m);
    t.names.push_back(c.marker_name(m));
  }
  if (t.shown.empty()) throw usage_error("\"" + file + "\" has no markers to show");
  // Hidden: the model's outputs (angles, forces, moments, powers: not positions) and its
  // segment axis points (PELO, PELA, ...: positions of the model, not of the body).
  std::vector<bool> hidden(t.names.size(), false);
  for (std::size_t i = 0; i < t.names.size(); ++i)
    if (!c.is_position(t.shown[i])) hidden[i] = true, ++t.model_outputs;
  for (index_type i : markers::virtual_axis_points(t.names))
    if (!hidden[std::size_t(i)]) hidden[std::size_t(i)] = true, ++t.axis_points;
  // Links by name among the visible markers; those no rule names joined by rigid distances.
  std::vector<index_type> visible;
  std::vector<std::string> visible_names;
  for (std::size_t i = 0; i < t.names.size(); ++i)
    if (hidden[i]) t.hidden.push_back(static_cast<index_type>(i));
    else visible.push_back(static_cast<index_type>(i)), visible_names.push_back(t.names[i]);
  std::set<index_type> linked;
  for (const auto& [a, b] : markers::stick_figure_links(visible_names)) {
    const index_type i = visible[std::size_t(a)], j = visible[std::size_t(b)];
    t.links.insert(std::minmax(i, j));
    linked.insert(i), linked.insert(j);
  }
  t.rule_links = t.links.size();
  std::vector<index_type> loose, anchors; // clip indices (shown is every point, in order)
  for (index_type i : visible) (linked.contains(i) ? anchors : loose).push_back(t.shown[std::size_t(i)]);
  for (const auto& pair : markers::rigid_links(c, loose, anchors)) t.links.insert(pair);
  t.rigid_links = t.links.size() - t.rule_links;
  // Trails follow the hands; none when the take's guess of hands is refused (not hands).
  const auto hands = guess_hands(c);
  for (index_type m : hands.refused.empty() ? hands.markers : std::vector<index_type>{})
    if (auto it = std::find(t.shown.begin(), t.shown.end(), m); it != t.shown.end())
      t.trail.push_back(static_cast<index_type>(it - t.shown.begin()));
  t.events = events_of_take(t.rec);
  return t;
}

/// Adds the `--links` pairs ("A-B": full names, or names without the "Subject:" prefix, linked
/// within each subject). A name may hold '-': every split is tried. Throws naming a marker no
/// take has.
void add_user_links(std::vector<take>& takes, const std::string& list) {
  auto files = [&] {
    std::string s = takes[0].file;
    if (takes.size() > 1) s += " or " + takes[1].file;
    return s;
  };
  auto add = [&](const std::string& a, const std::string& b) {
    const auto la = markers::label_parts(a), lb = markers::label_parts(b);
    bool added = false;
    for (auto& t : takes)
      for (const auto& [subject, markers] : markers::by_subject(t.names)) {
        if ((!la.subject.empty() && la.subject != subject) || (!lb.subject.empty() && lb.subject != subject)) continue;
        const auto ia = markers.find(la.base), ib = markers.find(lb.base);
        if (ia != markers.end() && ib != markers.end() && ia->second != ib->second) {
          t.links.insert(std::minmax(ia->second, ib->second));
          added = true;
        }
      }
    return added;
  };
  auto known = [&](const std::string& name) {
    const auto l = markers::label_parts(name);
    for (const auto& t : takes)
      for (const auto& [subject, markers] : markers::by_subject(t.names))
        if ((l.subject.empty() || l.subject == subject) && markers.contains(l.base)) return true;
    return false;
  };
  for (const auto& item : split_names(list)) {
    bool added = false;
    std::size_t first_dash = std::string::npos;
    for (std::size_t d = item.find('-'); d != std::string::npos && !added; d = item.find('-', d + 1)) {
      if (first_dash == std::string::npos) first_dash = d;
      if (d > 0 && d + 1 < item.size()) added = add(item.substr(0, d), item.substr(d + 1));
    }
    if (added) continue;
    if (first_dash == std::string::npos || first_dash == 0 || first_dash + 1 == item.size())
      throw usage_error("--links: \"" + item + "\" is not A-B (two marker names joined by '-')");
    const std::string a = item.substr(0, first_dash), b = item.substr(first_dash + 1);
    for (const auto& name : {a, b})
      if (!known(name)) {
        std::vector<std::string> all;
        for (const auto& t : takes)
          for (const auto& n : t.names)
            if (std::find(all.begin(), all.end(), n) == all.end()) all.push_back(n);
        throw usage_error("--links " + item + ": no marker " + name + " in " + files() +
                          (all.empty() ? std::string() : "; nearest: " + joined(nearest_names(all, name))));
      }
    throw usage_error("--links " + item + ": no take has both markers");
  }
}

/// The vertical axis: the axis along which the head is clearly above the trunk and pelvis
/// when the names say which markers those are (markers::detect_vertical), else the file's
/// POINT:Y_SCREEN, else z.
markers::vertical_choice detect_vertical(const take& t) {
  std::optional<markers::vertical_choice> y_screen;
  if (const auto* p = t.rec.find_parameter("POINT", "Y_SCREEN"); p && p->type == c3d::parameter_type::character) {
    const std::string s = upper(p->as_string());
    for (int a = 0; a < 3; ++a)
      if (s == std::string("+") + "XYZ"[a] || s == std::string(1, "XYZ"[a])) {
        y_screen = markers::vertical_choice{static_cast<axis>(a), "POINT:Y_SCREEN " + p->as_string()};
        break;
      }
  }
  return markers::detect_vertical(t.rec.points, y_screen);
}

/// A rate as people write it ("100", "107.5").
std::string hz(double rate) {
  std::ostringstream s;
  s << rate;
  return s.str();
}

/// A sign or transition of a spliced sentence, in the first take's frame numbers.
struct part {
  std::string kind, name;
  long first_frame = 0, last_frame = 0;
};

/// The parts of `gapless splice --annotations` output, checked against the spliced take.
std::vector<part> read_annotations(const std::string& file, const take& spliced) {
  std::vector<part> out;
  for (const auto& p : read_sentence_parts(file, spliced.rec.points, spliced.file))
    out.push_back({p.kind,
                   p.kind == "sign" ? "sign " + std::to_string(p.index + 1)
                                    : "transition (sign " + std::to_string(p.index + 1) + " to " + std::to_string(p.index + 2) + ")",
                   p.first_frame, p.last_frame});
  return out;
}

/// `mm` to 0.1 mm, shortest form ("1234.5", "-3", "0.2").
void append_tenths(std::string& out, double mm) {
  long long tenths = std::llround(mm * 10.0);
  if (tenths < 0) out += '-', tenths = -tenths;
  std::array<char, 24> buffer{};
  const auto end = std::to_chars(buffer.data(), buffer.data() + buffer.size(), tenths / 10).ptr;
  out.append(buffer.data(), end);
  if (tenths % 10 != 0) out += '.', out += static_cast<char>('0' + tenths % 10);
}

/// Frame-major x, y, z of `count` points per frame over `frames` frames, `at(frame, point)`
/// giving each point, in 0.1 mm, null in gaps (and for values beyond 1000 km, which no
/// recording means and which would not round to an integer type).
template <class At>
std::string track_json(index_type frames, std::size_t count, At at) {
  std::string out;
  out.reserve(static_cast<std::size_t>(frames) * count * 21 + 2);
  out += '[';
  bool first = true;
  for (index_type r = 0; r < frames; ++r)
    for (std::size_t m = 0; m < count; ++m) {
      const Eigen::Vector3d p = at(r, m);
      const bool gap = !p.allFinite() || p.cwiseAbs().maxCoeff() > 1e9;
      for (int a = 0; a < 3; ++a) {
        if (!first) out += ',';
        first = false;
        if (gap) out += "null";
        else append_tenths(out, p(a));
      }
    }
  out += ']';
  return out;
}

/// Every shown marker of `t` (track_json).
std::string positions_json(const take& t) {
  const auto& c = t.rec.points;
  return track_json(c.frames(), t.shown.size(), [&](index_type r, std::size_t m) { return Eigen::Vector3d(c.position(r, t.shown[m])); });
}

/// The joints of `b` (track_json).
std::string joints_json(const bone_tracks& b, index_type frames) {
  const std::size_t joints = b.joints.size();
  return track_json(frames, joints, [&](index_type r, std::size_t j) {
    return Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(b.positions.data() + (static_cast<std::size_t>(r) * joints + j) * 3));
  });
}

std::string dump(const nlohmann::json& j) { return json_text(j, -1, true); }

/// The page's data block: JSON safe inside <script> ('<' escaped, so no "</script>").
std::string data_json(const std::vector<take>& takes, const std::vector<part>& parts, const std::string& title,
                      axis vertical, double trail_seconds) {
  std::string out = "{\"title\":" + dump(title) + ",\"rate\":" + dump(takes[0].rec.points.rate()) +
                    ",\"vertical\":" + std::to_string(static_cast<int>(vertical)) + ",\"trail_seconds\":" + dump(trail_seconds) +
                    ",\"parts\":[";
  for (std::size_t i = 0; i < parts.size(); ++i)
    out += (i ? "," : "") + dump({{"kind", parts[i].kind},
                                  {"name", parts[i].name},
                                  {"first_frame", parts[i].first_frame},
                                  {"last_frame", parts[i].last_frame}});
  out += "],\"takes\":[";
  for (std::size_t i = 0; i < takes.size(); ++i) {
    const auto& t = takes[i];
    nlohmann::json links = nlohmann::json::array();
    for (const auto& [a, b] : t.links) links.push_back({a, b});
    out += std::string(i ? "," : "") + "{\"label\":" + dump(t.label) +
           ",\"first_frame\":" + std::to_string(t.rec.points.first_frame()) +
           ",\"frames\":" + std::to_string(t.rec.points.frames()) + ",\"names\":" + dump(t.names) +
           ",\"links\":" + dump(links) + ",\"hidden\":" + dump(t.hidden) + ",\"trail\":" + dump(t.trail);
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : t.events)
      events.push_back({{"frame", e.frame}, {"label", e.label}, {"context", e.context}, {"description", e.description},
                        {"source", e.source}});
    out += ",\"events\":" + dump(events) + ",\"positions\":" + positions_json(t);
    if (t.bones) {
      nlohmann::json bones = nlohmann::json::array();
      for (const auto& [a, b] : t.bones->bones) bones.push_back({a, b});
      out += ",\"skeleton\":{\"name\":" + dump(t.bones->skeleton) + ",\"joints\":" + dump(t.bones->joints) + ",\"bones\":" + dump(bones) +
             ",\"positions\":" + joints_json(*t.bones, t.rec.points.frames()) + "}";
    }
    out += "}";
  }
  out += "]}";
  std::string safe;
  safe.reserve(out.size());
  for (char ch : out)
    if (ch == '<') safe += "\\u003c";
    else safe += ch;
  return safe;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char ch : s)
    switch (ch) {
    case '&': out += "&amp;"; break;
    case '<': out += "&lt;"; break;
    case '>': out += "&gt;"; break;
    case '"': out += "&quot;"; break;
    default: out += ch;
    }
  return out;
}

/// The template with its one `key` replaced by `value`.
void fill_in(std::string& page, std::string_view key, const std::string& value) {
  const auto at = page.find(key);
  if (at == std::string::npos || page.find(key, at + key.size()) != std::string::npos)
    throw std::logic_error("view/player.html must hold " + std::string(key) + " exactly once");
  page.replace(at, key.size(), value);
}

} // namespace

void write_view(const view_request& r, std::ostream& log) {
  std::vector<std::string> inputs{r.in};
  if (!r.in2.empty()) inputs.push_back(r.in2);
  check_files({r.in, r.in2, r.annotations}, {r.out});
  refuse_to_overwrite(r.skeleton, r.out); // a skeleton or template file; a built-in name is no file
  std::vector<take> takes;
  for (const auto& in : inputs) takes.push_back(load_take(in));
  if (takes.size() == 2 && takes[0].rec.points.rate() != takes[1].rec.points.rate())
    throw usage_error(takes[0].file + " is at " + hz(takes[0].rec.points.rate()) + " Hz and " + takes[1].file +
                      " at " + hz(takes[1].rec.points.rate()) + " Hz; the player needs one rate for both");
  const auto labels = split_names(r.labels);
  if (!r.labels.empty() && labels.size() != takes.size())
    throw usage_error("--labels names " + std::to_string(labels.size()) + " takes but " + std::to_string(takes.size()) +
                      " are given");
  std::string default_title;
  for (std::size_t i = 0; i < takes.size(); ++i) {
    takes[i].label = labels.empty() ? std::filesystem::path(takes[i].file).filename().string() : labels[i];
    default_title += (i ? " vs " : "") + takes[i].label;
  }
  add_user_links(takes, r.links);
  if (!r.skeleton.empty())
    for (auto& t : takes) t.bones = track_bones(r.skeleton, t.rec.points, t.file);
  const auto parts = r.annotations.empty() ? std::vector<part>{} : read_annotations(r.annotations, takes[0]);
  const markers::vertical_choice up =
      r.vertical == "auto" ? detect_vertical(takes[0]) : markers::vertical_choice{axis_named(r.vertical), "--vertical"};
  const std::string title = r.title.empty() ? default_title : r.title;

  std::string page(generated::player_html);
  fill_in(page, "@GAPLESS_TITLE@", html_escape(title));
  fill_in(page, "@GAPLESS_DATA@", data_json(takes, parts, title, up.vertical, r.trail));
  std::ofstream file(r.out, std::ios::binary);
  file << page;
  file.close();
  if (!file) throw usage_error("cannot write \"" + r.out + "\"");

  std::ostringstream size;
  size << std::fixed << std::setprecision(1) << double(page.size()) / 1e6 << " MB";
  log << "wrote " << r.out << " (" << size.str() << "): " << takes.size()
            << (takes.size() == 1 ? " take" : " takes") << " at " << takes[0].rec.points.rate()
            << " Hz, vertical axis " << "xyz"[static_cast<int>(up.vertical)] << " (" << up.reason << ")\n";
  for (const auto& t : takes) {
    log << "  " << t.label << ": " << t.rec.points.frames() << " frames, " << t.names.size() << " markers, "
              << t.links.size() << " links";
    if (t.rigid_links) log << " (" << t.rigid_links << " of them from rigid distances)";
    log << ", " << t.events.size() << (t.events.size() == 1 ? " event" : " events") << ", trails on";
    for (index_type m : t.trail) log << ' ' << t.names[std::size_t(m)];
    if (t.trail.empty()) log << " nothing";
    log << '\n';
    if (t.model_outputs || t.axis_points)
      log << "    hidden until asked for: " << t.model_outputs << " model outputs, " << t.axis_points << " axis points\n";
    if (t.bones)
      log << "    skeleton " << t.bones->skeleton << " (" << t.bones->source << "): " << t.bones->joints.size() << " joints, "
          << t.bones->bones.size() << " bones, marker residual " << std::fixed << std::setprecision(1) << t.bones->median_rms_mm
          << " mm RMS per frame (median)\n" << std::defaultfloat;
  }
  if (!parts.empty())
    log << "  " << parts.size() << " parts from " << r.annotations << ", "
              << std::count_if(parts.begin(), parts.end(), [](const part& p) { return p.kind == "transition"; })
              << " of them transitions\n";
}

} // namespace gapless::cli
