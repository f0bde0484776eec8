// SPDX-License-Identifier: MIT
// gapless plot IN.c3d [IN2.c3d] -o OUT.svg [--kind trajectories|paths] [--markers A,B]
//              [--raw RAW.c3d] [--annotations SPLICE.json] [--labels "A,B"] [--range FIRST:LAST]
//              [--title T] [--time seconds|frames|both] [--vertical auto|x|y|z]
// — SVG figures: x, y, z of markers against time, or their 3D paths in three projections;
// up to two takes overlaid, gaps, filled samples and splice transitions marked.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gapless/markers.hpp>
#include <gapless/splice.hpp>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "plot.hpp"
#include "common/svg.hpp"
#include "methods.hpp"
#include "segment.hpp"

namespace gapless::cli {

namespace {

namespace svg = gapless::examples::svg;

using rows = std::pair<index_type, index_type>; // [begin, end)

// Colours of the first and second input (solid and dashed), filled samples and transitions.
constexpr const char* input_colours[] = {"#1f77b4", "#d95f02"};
constexpr const char* input_dashes[] = {"", "6 3"};
constexpr const char* filled_colour = "#1b9e77";
constexpr const char* transition_colour = "#7b3294";
constexpr const char* event_colour = "#b35806";
constexpr const char* axis_names[] = {"x", "y", "z"};
constexpr double band_opacity = 0.15;

struct take {
  std::string file, label;
  clip<double> points;
  std::vector<index_type> markers; // the chosen markers' indices in this take
};

/// A transition of the splice annotations, in rows of the first input.
struct transition {
  long number = 0; // 1 for the first transition
  rows span;
};

std::string hz(double rate) { return svg::number(rate, 3) + " Hz"; }

/// "1 marker", "2 markers".
std::string count_of(std::size_t n, const std::string& noun) { return std::to_string(n) + ' ' + noun + (n == 1 ? "" : "s"); }

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

/// The index of `name` in `c` (read from `file`): the shared name resolver (the "Subject:"
/// prefix may be left out; a wrong name gets the nearest names).
index_type marker_in(const clip<double>& c, const std::string& file, const std::string& name) {
  return resolve_marker(c, name, "--markers", file);
}

/// The marker names to draw: `list` (resolved in the first take), else a guess among the
/// markers that have data: the first take's hands (markers::guess_hands, which picks only
/// markers with data) unless that guess is refused, else the four markers with most valid
/// frames. A guess is said on stderr.
std::vector<std::string> chosen_markers(const take& first, const std::string& list) {
  if (auto names = split_names(list); !names.empty()) return resolve_markers(first.points, names, "--markers", first.file);
  const auto& c = first.points;
  if (c.markers() == 0) throw usage_error(first.file + " has no markers");
  std::vector<std::string> names, empty;
  const auto hands = guess_hands(c);
  if (hands.refused.empty())
    for (index_type m : hands.markers) (valid_frames(c, m) > 0 ? names : empty).push_back(c.marker_name(m));
  // The markers named like hands (or wrists) that have no data, which the guess passes over.
  for (const auto& [key, longest] : markers::hand_name_rules) {
    std::vector<std::string> named;
    for (index_type m = 0; m < c.markers(); ++m)
      if (const std::string l = markers::marker_label(c.marker_name(m)); l.size() <= longest && l.find(key) != std::string::npos)
        named.push_back(c.marker_name(m));
    if (named.empty()) continue;
    for (const auto& n : named)
      if (valid_frames(c, c.marker_index(n)) == 0 && std::find(empty.begin(), empty.end(), n) == empty.end()) empty.push_back(n);
    break;
  }
  std::string why = "the hand markers";
  if (names.empty()) {
    std::vector<std::pair<index_type, index_type>> valid; // valid frames, marker
    for (index_type m = 0; m < c.markers(); ++m)
      if (const index_type n = valid_frames(c, m); n > 0) valid.emplace_back(n, m);
    if (valid.empty()) throw usage_error(first.file + " has no marker with data: every sample is a gap");
    std::stable_sort(valid.begin(), valid.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t i = 0; i < valid.size() && i < 4; ++i) names.push_back(c.marker_name(valid[i].second));
    why = "the markers with most valid frames";
  }
  if (!empty.empty()) why += "; " + joined(empty) + (empty.size() == 1 ? " has" : " have") + " no data";
  std::cerr << "plotting " << joined(names) << " (chosen: " << why << "; set --markers)\n";
  return names;
}

/// The transitions of a `gapless splice --annotations` file, as rows of `first`.
std::vector<transition> read_transitions(const std::string& path, const take& first) {
  std::vector<transition> out;
  for (const auto& p : read_sentence_parts(path, first.points, first.file))
    if (p.kind == "transition")
      out.push_back({p.index + 1, {p.first_frame - first.points.first_frame(), p.last_frame - first.points.first_frame() + 1}});
  return out;
}

/// Runs of rows in `span` where marker `m` is missing (`missing` true) or valid.
std::vector<rows> runs(const clip<double>& c, index_type m, rows span, bool missing) {
  std::vector<rows> out;
  index_type next = span.first; // first row not yet covered by a valid run
  for (const gap& g : find_gaps(c, m)) {
    const index_type b = std::max(g.begin, span.first), e = std::min(g.end, span.second);
    if (b >= e) continue;
    if (missing) out.emplace_back(b, e);
    else if (next < b) out.emplace_back(next, b);
    next = e;
  }
  if (!missing && next < span.second) out.emplace_back(next, span.second);
  return out;
}

/// Lowest and highest valid value of channel `a` of each take's marker `k` in the rows shown.
std::pair<double, double> value_range(const std::vector<take>& takes, std::size_t k, int a,
                                      const std::vector<rows>& spans) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < takes.size(); ++i) {
    const auto& c = takes[i].points;
    const index_type m = takes[i].markers[k];
    for (const auto& [b, e] : runs(c, m, spans[i], false))
      for (index_type r = b; r < e; ++r) {
        const double v = c.data()(r, 3 * m + a);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  }
  if (lo > hi) return {-1.0, 1.0}; // nothing valid: an empty axis
  if (hi - lo < 1e-9) return {lo - 1.0, hi + 1.0};
  return {lo, hi};
}

/// A rectangle of the page and the data interval it shows on each axis.
struct frame {
  double left, top, width, height;
  double x_lo, x_hi, y_lo, y_hi;
  double px(double x) const { return left + (x - x_lo) / (x_hi - x_lo) * width; }
  double py(double y) const { return top + (y_hi - y) / (y_hi - y_lo) * height; }
};

const svg::text_style tick_label{.class_name = "tick-label", .size = 10, .fill = "#444"};

/// Background, grid, and tick labels (left; bottom when `bottom_labels`) of a plot area.
void draw_axes(svg::document& doc, const frame& f, int x_intervals, int y_intervals, bool bottom_labels, bool x_grid = true) {
  doc.rect(f.left, f.top, f.width, f.height, {.class_name = "plot-area", .fill = "#ffffff", .stroke = "#999999"});
  const auto xt = svg::nice_ticks(f.x_lo, f.x_hi, x_intervals), yt = svg::nice_ticks(f.y_lo, f.y_hi, y_intervals);
  const svg::style grid{.class_name = "grid", .stroke = "#e6e6e6"};
  for (double v : x_grid ? xt.values : std::vector<double>{}) {
    doc.line(f.px(v), f.top, f.px(v), f.top + f.height, grid);
    if (!bottom_labels) continue;
    auto s = tick_label;
    s.anchor = "middle";
    doc.text(f.px(v), f.top + f.height + 13, svg::number(v, xt.decimals), s);
  }
  for (double v : yt.values) {
    doc.line(f.left, f.py(v), f.left + f.width, f.py(v), grid);
    auto s = tick_label;
    s.anchor = "end";
    doc.text(f.left - 5, f.py(v) + 3.5, svg::number(v, yt.decimals), s);
  }
}

/// Frame numbers under a time axis (x in seconds from the take's first frame, numbered
/// `first_frame`): whole frames at nice steps, labels (class "frame-label") `below` pixels under
/// the plot area, and their grid lines when `grid`.
void draw_frame_ticks(svg::document& doc, const frame& f, long first_frame, double rate, double below, bool labels, bool grid) {
  const double lo = static_cast<double>(first_frame) + f.x_lo * rate, hi = static_cast<double>(first_frame) + f.x_hi * rate;
  auto ticks = svg::nice_ticks(lo, hi, 10);
  const svg::style grid_style{.class_name = "grid", .stroke = "#e6e6e6"};
  for (double v : ticks.values) {
    if (std::abs(v - std::round(v)) > 1e-9) continue; // steps under one frame: whole frames only
    const double x = f.px((v - static_cast<double>(first_frame)) / rate);
    if (grid) doc.line(x, f.top, x, f.top + f.height, grid_style);
    if (!labels) continue;
    auto s = tick_label;
    s.class_name = "frame-label";
    s.anchor = "middle";
    if (!grid) s.fill = "#777";
    doc.text(x, f.top + f.height + below, svg::number(v, 0), s);
  }
}

void draw_axis_titles(svg::document& doc, const frame& f, const std::string& x_title, const std::string& y_title,
                      double y_title_offset, double x_title_below = 28) {
  const svg::text_style s{.class_name = "axis-title", .size = 11, .anchor = "middle"};
  if (!x_title.empty()) doc.text(f.left + f.width / 2, f.top + f.height + x_title_below, x_title, s);
  auto rotated = s;
  rotated.rotate = -90;
  doc.text(f.left - y_title_offset, f.top + f.height / 2, y_title, rotated);
}

/// The legend: swatches and their labels in one row from (x, y), in a group closed on destruction.
class legend {
public:
  legend(svg::document& doc, double x, double y) : doc_(doc), x_(x), y_(y) { doc_.begin_group("legend"); }
  ~legend() { doc_.end_group(); }
  legend(const legend&) = delete;
  legend& operator=(const legend&) = delete;

  void line(const std::string& label, const std::string& colour, const std::string& dash, double width) {
    doc_.line(x_, y_ - 4, x_ + 24, y_ - 4, {.class_name = "legend-line", .stroke = colour, .stroke_width = width, .dash = dash});
    advance(24, label);
  }
  void band(const std::string& label, const std::string& colour) {
    doc_.rect(x_, y_ - 10, 16, 12, {.class_name = "legend-band", .fill = colour, .opacity = band_opacity});
    advance(16, label);
  }
  void mark(const std::string& label, const std::string& colour, bool square) {
    if (square) doc_.rect(x_ + 5, y_ - 7, 6, 6, {.class_name = "legend-mark", .fill = colour});
    else doc_.circle(x_ + 8, y_ - 4, 3, {.class_name = "legend-mark", .fill = colour});
    advance(16, label);
  }

private:
  void advance(double swatch, const std::string& label) {
    doc_.text(x_ + swatch + 5, y_, label, {.class_name = "legend-label", .size = 11});
    x_ += swatch + 5 + 6.2 * static_cast<double>(label.size()) + 18;
  }
  svg::document& doc_;
  double x_, y_;
};

/// Everything a figure shows.
struct figure {
  std::vector<take> takes;
  std::vector<std::string> markers;
  std::vector<rows> spans; // rows shown of each take (the first take's --range, the same rows of the second)
  std::optional<take> raw; // the first take before filling
  std::vector<transition> transitions;
  std::vector<c3d::framed_event> events; // the first take's C3D events
  std::string title;
  std::string time = "seconds"; // the time axis: seconds, frames or both
  axis vertical = axis::z;      // the paths' up
};

constexpr double page_top = 64, title_y = 26, legend_y = 48;

void draw_title_and_legend(svg::document& doc, const figure& fig, double left, bool paths) {
  doc.title(fig.title);
  doc.text(left, title_y, fig.title, {.class_name = "title", .size = 15, .bold = true});
  legend l(doc, left, legend_y);
  for (std::size_t i = 0; i < fig.takes.size(); ++i)
    l.line(fig.takes[i].label, input_colours[i], input_dashes[i], 1.5);
  if (paths) {
    l.mark("start", "#555555", false);
    l.mark("end", "#555555", true);
    if (!fig.transitions.empty()) l.line("transition", transition_colour, "", 3);
    return;
  }
  for (std::size_t i = 0; i < fig.takes.size(); ++i) {
    bool any = false;
    for (std::size_t k = 0; k < fig.markers.size() && !any; ++k)
      any = !runs(fig.takes[i].points, fig.takes[i].markers[k], fig.spans[i], true).empty();
    if (any) l.band("gap in " + fig.takes[i].label, input_colours[i]);
  }
  if (fig.raw) l.mark("filled (gap in " + file_name(fig.raw->file) + ")", filled_colour, false);
  if (!fig.transitions.empty()) l.band("transition", transition_colour);
  if (!fig.events.empty()) l.line("C3D event", event_colour, "2 2", 1);
}

// --- trajectories: x, y, z against time -----------------------------------------------------

constexpr double traj_width = 960, traj_left = 78, traj_right = 24, panel_height = 110, panel_gap = 10,
                 group_header = 22, group_bottom = 36, group_gap = 14;
/// The height of a marker's three panels: more under the last with two rows of time labels.
double group_height(const figure& fig) {
  return group_header + 3 * panel_height + 2 * panel_gap + group_bottom + (fig.time == "both" ? 14 : 0) + group_gap;
}

void draw_panel(svg::document& doc, const figure& fig, std::size_t k, int a, const frame& f) {
  const auto& first = fig.takes[0].points;
  const double dt = 1.0 / first.rate();
  const auto band = [&](rows r, const svg::style& s) {
    const double t0 = std::max(f.x_lo, first.seconds(r.first) - dt / 2),
                 t1 = std::min(f.x_hi, first.seconds(r.second - 1) + dt / 2);
    if (t1 > t0) doc.rect(f.px(t0), f.top, f.px(t1) - f.px(t0), f.height, s);
  };
  const bool seconds = fig.time != "frames";
  draw_axes(doc, f, 10, 4, a == 2 && seconds, seconds);
  if (fig.time != "seconds")
    draw_frame_ticks(doc, f, first.first_frame(), first.rate(), seconds ? 27 : 13, a == 2, !seconds);
  for (const auto& t : fig.transitions) {
    band(t.span, {.class_name = "transition", .fill = transition_colour, .opacity = band_opacity});
    if (a == 0 && t.span.second > fig.spans[0].first && t.span.first < fig.spans[0].second) {
      const double t_mid = (std::max(first.seconds(t.span.first), f.x_lo) + std::min(first.seconds(t.span.second - 1), f.x_hi)) / 2;
      doc.text(f.px(t_mid), f.top + 12, "transition " + std::to_string(t.number),
               {.class_name = "transition-label", .size = 10, .anchor = "middle", .fill = transition_colour});
    }
  }
  // The first take's events: a dotted line each, labelled over the top panel on up to three
  // rows, so that labels of events close together do not overlap.
  std::array<double, 3> row_end{};
  row_end.fill(-1e9);
  for (const auto& [frame, e, from_header] : fig.events) {
    const index_type row = frame - first.first_frame();
    if (row < fig.spans[0].first || row >= fig.spans[0].second) continue;
    const double x = f.px(first.seconds(row));
    doc.line(x, f.top, x, f.top + f.height, {.class_name = "event", .stroke = event_colour, .dash = "2 2"});
    if (a != 0) continue;
    const std::string label = (e.context.empty() ? "" : e.context + " ") + e.label;
    const double width = 5.2 * double(label.size()); // 9-unit sans serif, about
    for (std::size_t line = 0; line < row_end.size(); ++line)
      if (x + 2 > row_end[line] + 4) {
        doc.text(x + 2, f.top + f.height - 4 - 11 * double(line), label,
                 {.class_name = "event-label", .size = 9, .fill = event_colour});
        row_end[line] = x + 2 + width;
        break;
      }
  }
  for (std::size_t i = 0; i < fig.takes.size(); ++i) {
    const std::string n = std::to_string(i + 1);
    for (const auto& g : runs(fig.takes[i].points, fig.takes[i].markers[k], fig.spans[i], true))
      band(g, {.class_name = "gap input-" + n, .fill = input_colours[i], .opacity = band_opacity});
  }
  for (std::size_t i = 0; i < fig.takes.size(); ++i) {
    const auto& c = fig.takes[i].points;
    const index_type m = fig.takes[i].markers[k];
    std::vector<std::vector<svg::point>> lines;
    for (const auto& [b, e] : runs(c, m, fig.spans[i], false)) {
      std::vector<svg::point> run;
      run.reserve(static_cast<std::size_t>(e - b));
      for (index_type r = b; r < e; ++r) run.push_back({f.px(c.seconds(r)), f.py(c.data()(r, 3 * m + a))});
      lines.push_back(svg::thin_by_column(run));
    }
    doc.polyline_runs(lines, {.class_name = "trace input-" + std::to_string(i + 1), .stroke = input_colours[i],
                              .stroke_width = 1.3, .dash = input_dashes[i], .round = true});
  }
  if (fig.raw) {
    const auto& raw = fig.raw->points;
    const index_type m = fig.takes[0].markers[k], raw_m = fig.raw->markers[k];
    for (const auto& [b, e] : runs(first, m, fig.spans[0], false))
      for (index_type r = b; r < e; ++r) {
        const long raw_row = first.frame_number(r) - raw.first_frame();
        if (raw_row >= 0 && raw_row < raw.frames() && raw.is_gap(raw_row, raw_m))
          doc.circle(f.px(first.seconds(r)), f.py(first.data()(r, 3 * m + a)), 1.6,
                     {.class_name = "filled", .fill = filled_colour});
      }
  }
}

svg::document trajectories(const figure& fig) {
  const double height = page_top + group_height(fig) * static_cast<double>(fig.markers.size());
  svg::document doc(traj_width, height);
  draw_title_and_legend(doc, fig, traj_left, false);
  const auto& first = fig.takes[0].points;
  double t_lo = first.seconds(fig.spans[0].first), t_hi = first.seconds(fig.spans[0].second - 1);
  if (t_hi <= t_lo) t_hi = t_lo + 1.0 / first.rate();
  for (std::size_t k = 0; k < fig.markers.size(); ++k) {
    const double top = page_top + group_height(fig) * static_cast<double>(k);
    doc.begin_group("marker", fig.markers[k]);
    doc.text(traj_left, top + 15, fig.markers[k], {.class_name = "marker-name", .size = 13, .bold = true});
    for (int a = 0; a < 3; ++a) {
      const auto [lo, hi] = value_range(fig.takes, k, a, fig.spans);
      const double pad = 0.05 * (hi - lo);
      const frame f{traj_left, top + group_header + a * (panel_height + panel_gap), traj_width - traj_left - traj_right,
                    panel_height, t_lo, t_hi, lo - pad, hi + pad};
      doc.begin_group("panel", fig.markers[k] + " " + axis_names[a]);
      draw_panel(doc, fig, k, a, f);
      const std::string time_title = fig.time == "frames" ? "frame" : fig.time == "both" ? "time (s), frame below" : "time (s)";
      draw_axis_titles(doc, f, a == 2 ? time_title : "", std::string(axis_names[a]) + " (mm)", 58, fig.time == "both" ? 42 : 28);
      doc.end_group();
    }
    doc.end_group();
  }
  return doc;
}

// --- paths: three projections with equal aspect ---------------------------------------------

constexpr double proj_box = 260, proj_left = 66, proj_right = 18, proj_pad = 12, proj_bottom = 36, proj_gap = 18;
constexpr double proj_header = 40; // the marker's name, then the projections' titles
constexpr double proj_group_height = proj_header + proj_box + proj_bottom + proj_gap;
constexpr double paths_width = 2 * proj_pad + 3 * (proj_left + proj_box + proj_right);

struct projection {
  const char* name;
  int horizontal, vertical;
};

/// Front (across, up), side (depth, up) and top (across, depth) for `up` the vertical axis, the
/// other two taken in the right-handed turn after it: x and y for z up, z and x for y up.
std::array<projection, 3> projections_for(axis up) {
  const int v = static_cast<int>(up), across = (v + 1) % 3, depth = (v + 2) % 3;
  return {{{"front", across, v}, {"side", depth, v}, {"top", across, depth}}};
}

svg::document paths(const figure& fig) {
  const double height = page_top + proj_group_height * static_cast<double>(fig.markers.size());
  svg::document doc(paths_width, height);
  draw_title_and_legend(doc, fig, proj_pad + proj_left, true);
  for (std::size_t k = 0; k < fig.markers.size(); ++k) {
    const double top = page_top + proj_group_height * static_cast<double>(k);
    doc.begin_group("marker", fig.markers[k]);
    doc.text(proj_pad + proj_left, top + 15, fig.markers[k], {.class_name = "marker-name", .size = 13, .bold = true});
    // One scale (mm per pixel) for the marker's three projections: the largest extent fits.
    std::pair<double, double> range[3];
    double extent = 1.0;
    for (int a = 0; a < 3; ++a) {
      range[a] = value_range(fig.takes, k, a, fig.spans);
      extent = std::max(extent, range[a].second - range[a].first);
    }
    extent *= 1.08;
    const auto projections = projections_for(fig.vertical);
    for (std::size_t p = 0; p < projections.size(); ++p) {
      const auto& pr = projections[p];
      const double h_mid = (range[pr.horizontal].first + range[pr.horizontal].second) / 2,
                   v_mid = (range[pr.vertical].first + range[pr.vertical].second) / 2;
      const frame f{proj_pad + proj_left + static_cast<double>(p) * (proj_left + proj_box + proj_right),
                    top + proj_header, proj_box, proj_box, h_mid - extent / 2, h_mid + extent / 2,
                    v_mid - extent / 2, v_mid + extent / 2};
      const std::string h_name = axis_names[pr.horizontal], v_name = axis_names[pr.vertical];
      doc.begin_group("projection", fig.markers[k] + " " + pr.name + " (" + h_name + ", " + v_name + ")");
      draw_axes(doc, f, 5, 5, true);
      doc.text(f.left + f.width / 2, f.top - 7, std::string(pr.name) + " (" + h_name + ", " + v_name + ")",
               {.class_name = "projection-title", .size = 12, .anchor = "middle", .bold = true});
      const auto at = [&](const clip<double>& c, index_type m, index_type r) {
        return svg::point{f.px(c.data()(r, 3 * m + pr.horizontal)), f.py(c.data()(r, 3 * m + pr.vertical))};
      };
      const auto lines_of = [&](const clip<double>& c, index_type m, rows span) {
        std::vector<std::vector<svg::point>> lines;
        for (const auto& [b, e] : runs(c, m, span, false)) {
          std::vector<svg::point> run;
          for (index_type r = b; r < e; ++r) run.push_back(at(c, m, r));
          lines.push_back(svg::thin_by_distance(run));
        }
        return lines;
      };
      for (std::size_t i = 0; i < fig.takes.size(); ++i)
        doc.polyline_runs(lines_of(fig.takes[i].points, fig.takes[i].markers[k], fig.spans[i]),
                          {.class_name = "trace input-" + std::to_string(i + 1), .stroke = input_colours[i],
                           .stroke_width = 1.3, .dash = input_dashes[i], .round = true});
      for (const auto& t : fig.transitions) {
        // One row either side, so that the transition joins the signs around it.
        const rows span{std::max(t.span.first - 1, fig.spans[0].first), std::min(t.span.second + 1, fig.spans[0].second)};
        if (span.first < span.second)
          doc.polyline_runs(lines_of(fig.takes[0].points, fig.takes[0].markers[k], span),
                            {.class_name = "transition", .stroke = transition_colour, .stroke_width = 3,
                             .opacity = 0.8, .round = true});
      }
      for (std::size_t i = 0; i < fig.takes.size(); ++i) {
        const auto& c = fig.takes[i].points;
        const index_type m = fig.takes[i].markers[k];
        const auto valid = runs(c, m, fig.spans[i], false);
        if (valid.empty()) continue;
        const auto start = at(c, m, valid.front().first), end = at(c, m, valid.back().second - 1);
        doc.circle(start.x, start.y, 3.5, {.class_name = "start input-" + std::to_string(i + 1), .fill = input_colours[i],
                                           .stroke = "#ffffff"});
        doc.rect(end.x - 3, end.y - 3, 6, 6, {.class_name = "end input-" + std::to_string(i + 1), .fill = input_colours[i],
                                              .stroke = "#ffffff"});
      }
      draw_axis_titles(doc, f, h_name + " (mm)", v_name + " (mm)", 50);
      doc.end_group();
    }
    doc.end_group();
  }
  return doc;
}

/// The vertical axis of the paths: the axis along which the head is above the trunk when the
/// names say so (markers::detect_vertical), else the file's POINT:Y_SCREEN, else z.
markers::vertical_choice plot_vertical(const c3d::recording& rec) {
  std::optional<markers::vertical_choice> y_screen;
  if (const auto* p = rec.find_parameter("POINT", "Y_SCREEN"); p && p->type == c3d::parameter_type::character) {
    const std::string s = markers::detail::upper(p->as_string());
    for (int a = 0; a < 3; ++a)
      if (s == std::string("+") + "XYZ"[a] || s == std::string(1, "XYZ"[a]))
        y_screen = markers::vertical_choice{static_cast<axis>(a), "POINT:Y_SCREEN " + p->as_string()};
  }
  return markers::detect_vertical(rec.points, y_screen);
}

} // namespace

std::string write_plot(const plot_request& r) {
  std::vector<std::string> inputs = r.in;
  inputs.push_back(r.raw);
  inputs.push_back(r.annotations);
  check_files(inputs, {r.out});
  if (!r.raw.empty() && r.kind != "trajectories") throw usage_error("--raw applies to --kind trajectories");
  const auto labels = split_names(r.labels);
  if (!labels.empty() && labels.size() != r.in.size())
    throw usage_error("--labels gives " + count_of(labels.size(), "label") + " for " + count_of(r.in.size(), "input"));
  figure fig;
  std::optional<markers::vertical_choice> up;
  if (r.kind == "paths" && r.vertical != "auto") up = markers::vertical_choice{axis_named(r.vertical), "--vertical"};
  for (std::size_t i = 0; i < r.in.size(); ++i) {
    auto rec = load(r.in[i]);
    if (i == 0 && r.kind == "paths" && !up) up = plot_vertical(rec);
    if (i == 0) fig.events = c3d::events_with_frames(rec);
    fig.takes.push_back({r.in[i], labels.empty() ? file_name(r.in[i]) : labels[i], std::move(rec.points), {}});
  }
  if (!r.raw.empty()) fig.raw = take{r.raw, file_name(r.raw), load(r.raw).points, {}};
  const auto& first = fig.takes[0];
  for (const take* t : {fig.takes.size() > 1 ? &fig.takes[1] : nullptr, fig.raw ? &*fig.raw : nullptr})
    if (t && t->points.rate() != first.points.rate())
      throw usage_error(t->file + " is at " + hz(t->points.rate()) + " but " + first.file + " is at " +
                        hz(first.points.rate()) + "; plot takes of one frame rate");
  if (first.points.frames() == 0) throw usage_error(first.file + " has no frames");
  fig.markers = chosen_markers(first, r.markers);
  for (auto& t : fig.takes)
    for (const auto& name : fig.markers) t.markers.push_back(marker_in(t.points, t.file, name));
  if (fig.raw)
    for (const auto& name : fig.markers) fig.raw->markers.push_back(marker_in(fig.raw->points, fig.raw->file, name));
  const rows shown = r.range.empty() ? rows{0, first.points.frames()} : rows_of_range(r.range, first.points);
  for (const auto& t : fig.takes)
    fig.spans.emplace_back(std::min(shown.first, t.points.frames()), std::min(shown.second, t.points.frames()));
  if (!r.annotations.empty()) fig.transitions = read_transitions(r.annotations, first);
  fig.time = r.time;
  if (up) fig.vertical = up->vertical;
  fig.title = r.title;
  if (fig.title.empty())
    for (std::size_t i = 0; i < fig.takes.size(); ++i) fig.title += (i ? " vs " : "") + file_name(fig.takes[i].file);

  const auto doc = r.kind == "paths" ? paths(fig) : trajectories(fig);
  std::ofstream file(r.out, std::ios::binary);
  file << doc.str();
  if (!file) throw usage_error("cannot write \"" + r.out + "\"");
  return r.kind + " of " + count_of(fig.markers.size(), "marker") + " from " + count_of(fig.takes.size(), "take") +
         (up ? std::string(", vertical axis ") + axis_names[static_cast<int>(up->vertical)] + " (" + up->reason + ")" : "");
}

void run_plot(const plot_request& o) {
  const std::string drawn = write_plot(o); // before "wrote", so that a refusal prints nothing on stdout
  std::cout << "wrote " << o.out << ": " << drawn << '\n';
}

} // namespace gapless::cli
