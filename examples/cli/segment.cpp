// SPDX-License-Identifier: MIT
// gapless segment IN.c3d [--rule speed|space] [--hands A,B] [--range FIRST:LAST]
//                 [--space-fraction F] [--vertical x|y|z] [--json]
// — where the sign starts and ends in a take recorded from and back to rest, and why.
#include <charconv>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "checks.hpp"
#include "cli.hpp"
#include "json_text.hpp"
#include "methods.hpp"
#include "segment.hpp"

namespace gapless::cli {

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
  // Two whole numbers around one ':', nothing else ("1:2:3", "1:2x" and "1:" are refused).
  const auto colon = range.find(':');
  long first = 0, last = 0;
  const auto whole = [](std::string_view text, long& value) {
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    return !text.empty() && error == std::errc() && end == text.data() + text.size();
  };
  if (colon == std::string::npos || !whole(std::string_view(range).substr(0, colon), first) ||
      !whole(std::string_view(range).substr(colon + 1), last))
    throw usage_error("--range \"" + range + "\" is not FIRST:LAST (two frame numbers of the file, e.g. 100:250)");
  if (first > last)
    throw usage_error("--range " + range + " is reversed: the first frame " + std::to_string(first) +
                      " comes after the last " + std::to_string(last) + " (write " + std::to_string(last) + ":" +
                      std::to_string(first) + ")");
  const long begin = first - take.first_frame(), end = last - take.first_frame() + 1;
  if (begin < 0 || end > take.frames() || begin >= end)
    throw usage_error("--range " + range + " is outside the take's frames " + std::to_string(take.first_frame()) + ":" +
                      std::to_string(take.frame_number(take.frames() - 1)));
  return {begin, end};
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

void run_segment(const segment_args& o) {
  check_files({o.file}, {});
  const auto rec = load(o.file);
  const auto& take = rec.points;
  const auto bo = o.bounds.options(take);
  if (const auto choice = guess_hands(take, bo.hands, bo.vertical_axis); !choice.refused.empty())
    throw usage_error(o.file + ": " + choice.refused + "; name the hand markers with --hands");
  const auto b = find_sign_boundaries(take, o.bounds);
  if (o.json) {
    auto j = boundaries_json(take, b);
    j["file"] = o.file;
    std::cout << json_text(j, 2) << '\n';
    return;
  }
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
