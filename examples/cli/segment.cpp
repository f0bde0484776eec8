// SPDX-License-Identifier: MIT
// gapless segment IN.c3d [--all [--min-confidence C]] [--rule speed|space] [--hands A,B] [--range FIRST:LAST]
//                 [--space-fraction F] [--vertical x|y|z] [--events OUT.c3d] [--json]
// — where the sign (or, with --all, every sign) starts and ends in a take, and why;
// gapless split IN.c3d -o DIR — one take per sign.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "checks.hpp"
#include "cli.hpp"
#include "json_text.hpp"
#include "methods.hpp"
#include "segment.hpp"

namespace gapless::cli {

namespace {

/// Throws usage_error unless the take's hands can be guessed (or are given).
void check_hands(const clip<double>& take, const boundary_settings& s, const std::string& file) {
  const auto bo = s.options(take);
  if (const auto choice = guess_hands(take, bo.hands, bo.vertical_axis); !choice.refused.empty())
    throw usage_error(file + ": " + choice.refused + "; name the hand markers with --hands");
}

/// `files` and the files of the --signs takes.
std::vector<std::string> with_sign_takes(std::vector<std::string> files, const std::vector<std::string>& signs) {
  for (const auto& s : signs) files.push_back(file_of(s));
  return files;
}

} // namespace

splice::boundary_options boundary_settings::options(const clip<double>& take) const {
  splice::boundary_options o;
  o.hands = resolve_markers(take, split_names(hands), "--hands", "the take");
  o.vertical_axis = axis_named(vertical);
  if (!range.empty()) o.manual = rows_of_range(range, take);
  return o;
}

nlohmann::json sentence_json(const splice::sentence<double>& s, const std::vector<std::string>& takes,
                             const std::vector<splice::sign<double>>& signs) {
  nlohmann::json parts = nlohmann::json::array(), sources = nlohmann::json::array();
  for (const auto& p : s.parts)
    parts.push_back({{"kind", p.kind == splice::part_kind::sign ? "sign" : "transition"},
                     {"index", p.index},
                     {"first_frame", s.clip.frame_number(p.begin)},
                     {"last_frame", s.clip.frame_number(p.end - 1)},
                     {"frames", p.end - p.begin}});
  for (const auto& f : s.sources)
    sources.push_back(f.sign < 0 ? nlohmann::json(nullptr)
                                 : nlohmann::json{{"take", takes[std::size_t(f.sign)]},
                                                  {"frame", signs[std::size_t(f.sign)].take.frame_number(f.row)}});
  return {{"rate_hz", s.clip.rate()}, {"parts", parts}, {"sources", sources}, {"notes", s.notes}};
}

std::vector<sentence_part> read_sentence_parts(const std::string& path, const clip<double>& take,
                                               const std::string& take_file) {
  std::ifstream in(path);
  if (!in) throw usage_error("cannot read \"" + path + "\": no such file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw usage_error("\"" + path + "\" is not valid JSON (the error is at byte " + std::to_string(e.byte) + ")");
  }
  if (!j.is_object() || !j.contains("parts") || !j["parts"].is_array())
    throw usage_error("\"" + path + "\" has no \"parts\" array (write one with gapless splice --annotations)");
  if (j.contains("rate_hz") && j["rate_hz"].is_number() && j["rate_hz"].get<double>() != take.rate())
    throw usage_error("\"" + path + "\" is at " + json_text(j["rate_hz"].get<double>()) + " Hz but " +
                      take_file + " at " + json_text(take.rate()) + " Hz: annotations of another sentence?");
  const long first = take.first_frame(), last = take.frame_number(take.frames() - 1);
  std::vector<sentence_part> out;
  long signs = 0, transitions = 0;
  for (const auto& p : j["parts"]) {
    const auto kind = p.is_object() && p.contains("kind") && p["kind"].is_string() ? p["kind"].get<std::string>() : "";
    if ((kind != "sign" && kind != "transition") || !p.contains("first_frame") || !p["first_frame"].is_number_integer() ||
        !p.contains("last_frame") || !p["last_frame"].is_number_integer())
      throw usage_error("\"" + path + "\": part " + json_text(p) +
                        " is not {\"kind\": \"sign\" or \"transition\", \"first_frame\": N, \"last_frame\": N}");
    sentence_part x{kind, kind == "sign" ? signs++ : transitions++, p["first_frame"].get<long>(), p["last_frame"].get<long>()};
    if (p.contains("index") && p["index"].is_number_integer()) x.index = p["index"].get<long>();
    if (x.last_frame == x.first_frame - 1) continue; // a transition of no frames
    if (x.first_frame > x.last_frame || x.first_frame < first || x.last_frame > last)
      throw usage_error(kind + " " + std::to_string(x.index + 1) + " of \"" + path + "\" (frames " +
                        std::to_string(x.first_frame) + ":" + std::to_string(x.last_frame) + ") is outside " + take_file +
                        "'s frames " + std::to_string(first) + ":" + std::to_string(last) +
                        "; the annotations belong to another take");
    out.push_back(std::move(x));
  }
  return out;
}

std::pair<index_type, index_type> rows_of_range(const std::string& range, const clip<double>& take) {
  const frame_range r = parse_frame_range(range, "--range " + range);
  const long first_frame = take.first_frame(), last_frame = take.frame_number(take.frames() - 1);
  const long first = r.first.value_or(first_frame), last = r.last.value_or(last_frame);
  if (take.frames() == 0 || first < first_frame || last > last_frame || first > last)
    throw usage_error("--range " + range + " is outside the take's frames " + std::to_string(first_frame) + ":" +
                      std::to_string(last_frame));
  return {first - first_frame, last - first_frame + 1};
}

axis axis_named(const std::string& name) { return name == "x" ? axis::x : name == "y" ? axis::y : axis::z; }

markers::hand_choice guess_hands(const clip<double>& take, const std::vector<std::string>& names, axis vertical_axis) {
  return markers::guess_hands(take, names, vertical_axis);
}

splice::sign_boundaries find_sign_boundaries(const clip<double>& take, const boundary_settings& s) {
  const auto o = s.options(take);
  if (s.rule == "space") return splice::find_sign_boundaries(take, splice::signing_space{.space_fraction = s.space_fraction}, o);
  return splice::find_sign_boundaries(take, splice::speed_minima{.space_fraction = s.space_fraction}, o);
}

splice::all_signs find_all_signs(const clip<double>& take, const boundary_settings& s, double min_confidence,
                                 const std::vector<std::string>& sign_takes) {
  if (!s.range.empty()) throw usage_error("--range gives one sign by hand; --all and --signs find every sign (give one or the other)");
  splice::all_signs found;
  if (sign_takes.empty()) {
    if (s.rule != "speed")
      throw usage_error("--all cuts every sign with the speed rule (rests, then transitions by hand speed); leave out --rule " +
                        s.rule + ", or give the glosses' takes with --signs");
    splice::all_signs_options o;
    o.boundaries = s.options(take);
    o.rule.space_fraction = s.space_fraction;
    found = splice::find_all_signs(take, o);
  } else {
    std::vector<splice::sign_template<double>> templates;
    std::vector<std::string> described;
    for (const auto& argument : sign_takes) {
      const take_path path = parse_take_path(argument);
      auto rec = load_whole(argument);
      std::pair<index_type, index_type> rows;
      std::string how;
      if (path.ranged()) {
        rows = rows_of(path, rec.points);
        how = "as given";
      } else {
        check_hands(rec.points, s, path.file);
        const auto b = find_sign_boundaries(rec.points, s);
        rows = {b.begin, b.end};
        how = "by the " + s.rule + " rule";
      }
      const std::string name = std::filesystem::path(path.file).stem().string();
      described.push_back("template " + std::to_string(templates.size() + 1) + ", " + name + ": " + path.file + " frames " +
                          std::to_string(rec.points.frame_number(rows.first)) + " to " +
                          std::to_string(rec.points.frame_number(rows.second - 1)) + " (" + how + ")");
      templates.push_back({name, {std::move(rec.points), rows.first, rows.second}});
    }
    splice::match_options o;
    o.boundaries = s.options(take);
    try {
      found = splice::match_signs(take, std::span<const splice::sign_template<double>>(templates), o);
    } catch (const invalid_argument& e) {
      throw usage_error(e.what());
    }
    found.notes.insert(found.notes.begin(), described.begin(), described.end());
  }
  if (min_confidence > 0) {
    const auto before = found.signs.size();
    std::erase_if(found.signs, [&](const splice::found_sign& f) { return f.confidence < min_confidence; });
    if (found.signs.size() < before)
      found.notes.push_back(std::to_string(before - found.signs.size()) + " of " + std::to_string(before) +
                            " signs left out: confidence below " + number_text(min_confidence));
  }
  return found;
}

nlohmann::json all_signs_json(const clip<double>& take, const splice::all_signs& a) {
  nlohmann::json signs = nlohmann::json::array();
  for (const auto& f : a.signs)
    signs.push_back({{"name", f.name.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.name)},
                     {"first_frame", take.frame_number(f.begin)},
                     {"last_frame", take.frame_number(f.end - 1)},
                     {"begin_row", f.begin},
                     {"end_row", f.end},
                     {"frames", f.end - f.begin},
                     {"confidence", f.confidence},
                     {"notes", f.notes}});
  return {{"signs", signs},
          {"hands", a.hands},
          {"hands_rule", hands_rule_name(a.hands_chosen)},
          {"peak_speed_mm_s", a.peak_speed_mm_s},
          {"notes", a.notes}};
}

std::string hands_rule_name(markers::hands_rule r) {
  return r == markers::hands_rule::given ? "given" : r == markers::hands_rule::by_name ? "by name" : "by movement";
}

nlohmann::json boundaries_json(const clip<double>& take, const splice::sign_boundaries& b) {
  return {{"first_frame", take.frame_number(b.begin)},
          {"last_frame", take.frame_number(b.end - 1)},
          {"begin_row", b.begin},
          {"end_row", b.end},
          {"movement_first_frame", take.frame_number(b.movement_begin)},
          {"movement_last_frame", take.frame_number(b.movement_end - 1)},
          {"rest_height_mm", b.rest_height_mm},
          {"peak_lift_mm", b.peak_lift_mm},
          {"peak_speed_mm_s", b.peak_speed_mm_s},
          {"hands", b.hands},
          {"hands_rule", hands_rule_name(b.hands_chosen)},
          {"rule", b.rule},
          {"notes", b.notes}};
}

namespace {

/// `rec` with the signs as events of the EVENT group ("Sign start" and "Sign end" at each sign's
/// first and last frame, context General, after the events the file had), written to `out`.
void write_sign_events(c3d::recording rec, const std::vector<std::pair<index_type, index_type>>& signs,
                       const std::vector<double>& confidence, const std::vector<std::string>& names, const std::string& in,
                       const std::string& out, std::ostream& log) {
  auto events = c3d::events_of(rec);
  const auto& c = rec.points;
  for (std::size_t k = 0; k < signs.size(); ++k) {
    const std::string gloss = k < names.size() && !names[k].empty() ? names[k] + ": " : "";
    const std::string what = gloss + "sign " + std::to_string(k + 1) + " of " + std::to_string(signs.size()) + " (gapless segment" +
                             (confidence.empty() ? std::string(")") : ", confidence " + number_text(confidence[k]) + ")");
    events.push_back({"General", "Sign start", what, "", c3d::seconds_of_frame(c.frame_number(signs[k].first), c.rate())});
    events.push_back({"General", "Sign end", what, "", c3d::seconds_of_frame(c.frame_number(signs[k].second - 1), c.rate())});
  }
  c3d::set_events(rec, events);
  save(rec, in, out);
  log << "wrote " << out << ": a copy of the take with " << 2 * signs.size() << " sign events (Sign start, Sign end)\n";
}

void print_all_signs(const clip<double>& take, const splice::all_signs& a) {
  std::cout << "signs:    " << a.signs.size() << '\n';
  for (std::size_t k = 0; k < a.signs.size(); ++k) {
    const auto& f = a.signs[k];
    std::cout << "  " << std::setw(3) << k + 1 << (f.name.empty() ? "" : "  " + f.name) << "  frames " << take.frame_number(f.begin)
              << " to " << take.frame_number(f.end - 1)
              << " (" << f.end - f.begin << " frames, " << std::fixed << std::setprecision(2) << double(f.end - f.begin) / take.rate()
              << " s)  confidence " << f.confidence << '\n';
  }
  std::cout << "hands:    " << joined(a.hands) << " (" << hands_rule_name(a.hands_chosen) << ")\nwhy:\n";
  for (const auto& n : a.notes) std::cout << "  " << n << '\n';
  for (std::size_t k = 0; k < a.signs.size(); ++k)
    for (const auto& n : a.signs[k].notes) std::cout << "  sign " << k + 1 << ": " << n << '\n';
}

} // namespace

void run_segment(const segment_args& o) {
  check_files(with_sign_takes({o.file}, o.signs), {o.events, o.report});
  if (o.min_confidence > 0 && !o.all && o.signs.empty())
    throw usage_error("--min-confidence goes with --all or --signs (one sign has no neighbours to be told from)");
  const auto rec = load(o.file);
  const auto& take = rec.points;
  check_hands(take, o.bounds, o.file);
  if (o.all || !o.signs.empty()) {
    const auto a = find_all_signs(take, o.bounds, o.min_confidence, o.signs);
    if (o.json || !o.report.empty()) {
      auto j = all_signs_json(take, a);
      j["file"] = o.file;
      emit_report(std::move(j), "segment --all", o.json, o.report);
    }
    if (!o.json) {
      std::cout << "file:     " << o.file << '\n';
      print_all_signs(take, a);
    }
    if (!o.events.empty()) {
      std::vector<std::pair<index_type, index_type>> rows;
      std::vector<double> confidence;
      std::vector<std::string> names;
      for (const auto& f : a.signs) rows.emplace_back(f.begin, f.end), confidence.push_back(f.confidence), names.push_back(f.name);
      write_sign_events(rec, rows, confidence, names, o.file, o.events, o.json ? std::cerr : std::cout);
    }
    return;
  }
  const auto b = find_sign_boundaries(take, o.bounds);
  if (!o.events.empty()) write_sign_events(rec, {{b.begin, b.end}}, {}, {}, o.file, o.events, o.json ? std::cerr : std::cout);
  if (o.json || !o.report.empty()) {
    auto j = boundaries_json(take, b);
    j["file"] = o.file;
    emit_report(std::move(j), "segment", o.json, o.report);
  }
  if (o.json) return;
  std::cout << "file:     " << o.file << '\n'
            << "sign:     frames " << take.frame_number(b.begin) << " to " << take.frame_number(b.end - 1) << " ("
            << b.end - b.begin << " frames, " << std::fixed << std::setprecision(2)
            << double(b.end - b.begin) / take.rate() << " s)\n"
            << "movement: frames " << take.frame_number(b.movement_begin) << " to "
            << take.frame_number(b.movement_end - 1) << '\n'
            << "hands:    ";
  for (std::size_t i = 0; i < b.hands.size(); ++i) std::cout << (i ? ", " : "") << b.hands[i];
  std::cout << " (" << hands_rule_name(b.hands_chosen) << ")\nwhy:\n";
  for (const auto& n : b.notes) std::cout << "  " << n << '\n';
}

} // namespace gapless::cli

namespace gapless::cli {

void run_split(const split_args& o) {
  check_files(with_sign_takes({o.in}, o.signs), {});
  check_output_folder(o.dir);
  const auto whole = load_whole(o.in);
  const take_path in = parse_take_path(o.in);
  const auto [from, to] = rows_of(in, whole.points);
  const auto rec = in.ranged() ? c3d::cut(whole, from, to) : whole;
  const auto& take = rec.points;
  check_hands(take, o.bounds, o.in);
  const auto a = find_all_signs(take, o.bounds, o.min_confidence, o.signs);
  if (a.signs.empty()) throw usage_error(o.in + ": no sign found (the hands never move faster than the thresholds); nothing written");
  std::filesystem::create_directories(o.dir);
  const std::string stem = std::filesystem::path(in.file).stem().string();
  const int width = a.signs.size() >= 100 ? 3 : 2;
  std::cout << o.in << ": " << a.signs.size() << (a.signs.size() == 1 ? " sign" : " signs") << '\n';
  for (std::size_t k = 0; k < a.signs.size(); ++k) {
    const auto& f = a.signs[k];
    const index_type begin = std::max<index_type>(0, f.begin - o.context) + from;
    const index_type end = std::min<index_type>(take.frames(), f.end + o.context) + from;
    std::ostringstream name;
    name << stem << '.' << std::setw(width) << std::setfill('0') << k + 1 << (f.name.empty() ? "" : "." + f.name) << ".c3d";
    const auto out = (std::filesystem::path(o.dir) / name.str()).string();
    check_files({}, {out});
    c3d::cut_report report;
    save(c3d::cut(whole, begin, end, &report), o.in, out);
    std::cout << "  " << out << ": frames " << report.first_frame << " to " << report.last_frame << " (sign "
              << take.frame_number(f.begin) << " to " << take.frame_number(f.end - 1) << ", confidence " << std::fixed
              << std::setprecision(2) << f.confidence << ")\n";
  }
}

} // namespace gapless::cli
