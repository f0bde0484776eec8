// SPDX-License-Identifier: MIT
// Skeleton templates, calibrated bodies and calibration reports as JSON (skeleton_json.hpp).
#include "skeleton_json.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "json_text.hpp"

namespace gapless::cli {

namespace {

using json = nlohmann::json;
using ordered = nlohmann::ordered_json;
namespace sk = skeleton;

/// A JSON value in a message: its text, cut after 40 characters.
std::string shown(const json& v) {
  std::string text = json_text(v, -1, true);
  if (text.size() > 40) text = text.substr(0, 40) + "...";
  return text;
}

/// Where a value sits, for messages: "template t.json: segment 3 \"RightHand\": \"axes\"".
struct place {
  std::string text;
  [[noreturn]] void fail(const std::string& what) const { throw usage_error(text + ": " + what); }
  place operator/(const std::string& field) const { return {text + ": \"" + field + "\""}; }
};

const json& member(const json& object, const char* key, const place& where) {
  if (!object.contains(key)) where.fail(std::string("\"") + key + "\" is missing");
  return object.at(key);
}

std::string string_of(const json& v, const place& where) {
  if (!v.is_string()) where.fail("must be a string, got " + shown(v));
  return v.get<std::string>();
}

double number_of(const json& v, const place& where) {
  if (!v.is_number()) where.fail("must be a number, got " + shown(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) where.fail("must be a finite number, got " + shown(v));
  return x;
}

bool bool_of(const json& v, const place& where) {
  if (!v.is_boolean()) where.fail("must be true or false, got " + shown(v));
  return v.get<bool>();
}

std::vector<std::string> names_of(const json& v, const place& where) {
  if (!v.is_array()) where.fail("must be an array of marker names, got " + shown(v));
  std::vector<std::string> out;
  for (const auto& e : v) {
    if (!e.is_string() || e.get<std::string>().empty())
      where.fail("must be an array of marker names (non-empty strings), got " + shown(e) + " in it");
    out.push_back(e.get<std::string>());
  }
  return out;
}

std::array<double, 3> direction_of(const json& v, const place& where, const char* what) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    where.fail(std::string("must be ") + what + ", [x, y, z] (three numbers), got " + shown(v));
  std::array<double, 3> out{};
  for (std::size_t a = 0; a < 3; ++a) {
    out[a] = v[a].get<double>();
    if (!std::isfinite(out[a])) where.fail(std::string("must be ") + what + " of finite numbers, got " + shown(v));
  }
  return out;
}

/// The joint kind `v` names (skeleton::detail::parse_kind reads it); an unknown one is refused
/// naming `where`.
sk::joint_kind kind_of(const json& v, const place& where) {
  const std::string kind = string_of(v, where);
  try {
    return sk::detail::parse_kind(kind, where.text);
  } catch (const gapless::invalid_argument&) {
    where.fail("must be free, ball, saddle, hinge or fixed, got " + shown(v));
  }
}

/// The index of the joint of `b` named `name` (body::joint_index); refused naming `where` and
/// what the name must be (`must`).
index_type joint_of(const sk::body<double>& b, const std::string& name, const place& where, const char* must) {
  try {
    return b.joint_index(name);
  } catch (const gapless::invalid_argument&) {
    where.fail("names \"" + name + "\", which is not " + must);
  }
}

/// Refuses fields of `object` that are not in `known` (a typo is an error, not a default).
void only_fields(const json& object, std::initializer_list<const char*> known, const place& where) {
  for (const auto& item : object.items()) {
    bool ok = false;
    std::string list;
    for (const char* k : known) {
      ok = ok || item.key() == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!ok) where.fail("unknown field \"" + item.key() + "\"; expected " + list);
  }
}

ordered direction_json(const std::array<double, 3>& d) { return ordered::array({d[0], d[1], d[2]}); }
ordered vector_json(const Eigen::Vector3d& v) { return ordered::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3d vector_of(const json& v, const place& where, const char* what) {
  const auto d = direction_of(v, where, what);
  return {d[0], d[1], d[2]};
}

/// A double for JSON: null when it is not finite (JSON has no NaN).
ordered number_or_null(double v) { return std::isfinite(v) ? ordered(v) : ordered(nullptr); }

/// Whether `v` prints on one line: no object inside, and short.
bool one_line(const ordered& v, const std::string& text) {
  if (v.is_object() && !v.empty()) return false;
  if (v.is_array())
    for (const auto& e : v)
      if (e.is_object()) return false;
  return text.size() <= 100;
}

/// `v` on one line, with ", " between array elements.
std::string flat(const ordered& v) {
  if (!v.is_array()) return v.dump(-1, ' ', false, ordered::error_handler_t::replace);
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + flat(v[i]);
  return out + "]";
}

void print(std::string& out, const ordered& v, int depth) {
  const std::string text = flat(v);
  if (!(v.is_object() || v.is_array()) || v.empty() || one_line(v, text)) {
    out += v.is_object() && v.empty() ? "{}" : text;
    return;
  }
  const std::string inner(static_cast<std::size_t>(2 * (depth + 1)), ' ');
  out += v.is_object() ? "{\n" : "[\n";
  bool first = true;
  if (v.is_object()) {
    for (const auto& item : v.items()) {
      out += (first ? "" : ",\n") + inner + ordered(item.key()).dump() + ": ";
      print(out, item.value(), depth + 1);
      first = false;
    }
  } else {
    for (const auto& e : v) {
      out += (first ? "" : ",\n") + inner;
      print(out, e, depth + 1);
      first = false;
    }
  }
  out += "\n" + std::string(static_cast<std::size_t>(2 * depth), ' ') + (v.is_object() ? "}" : "]");
}

std::string file_text(const std::string& path, const char* what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw usage_error("cannot read the " + std::string(what) + " \"" + path + "\"");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

json parse_file(const std::string& path, const char* what) {
  const std::string text = file_text(path, what);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // The line and column of the byte nlohmann names (1-based; it counts from 1 too).
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') ++line, column = 1;
      else ++column;
    }
    throw usage_error(std::string(what) + " \"" + path + "\" is not valid JSON (the error is at line " + std::to_string(line) +
                      ", column " + std::to_string(column) + ")");
  }
}

} // namespace

// --- templates ------------------------------------------------------------------------------

ordered template_to_json(const sk::skeleton_template& t) {
  ordered segments = ordered::array();
  for (const auto& s : t.segments) {
    ordered axes = ordered::array(), limits = ordered::array();
    for (const auto& a : s.axes) axes.push_back(direction_json(a));
    for (const auto& l : s.limits_deg) limits.push_back(ordered::array({l[0], l[1]}));
    ordered seg = ordered::object();
    seg["name"] = s.name;
    seg["parent"] = s.parent;
    seg["kind"] = s.kind;
    seg["markers"] = s.markers;
    seg["centre"] = s.centre;
    seg["centre_offset_mm"] = direction_json(s.centre_offset_mm);
    seg["functional"] = s.functional;
    seg["axes"] = axes;
    seg["limits_deg"] = limits;
    seg["optional_markers"] = s.optional_markers;
    segments.push_back(seg);
  }
  ordered frame = ordered::object();
  frame["left"] = t.frame.left;
  frame["right"] = t.frame.right;
  frame["lower"] = t.frame.lower;
  frame["upper"] = t.frame.upper;
  ordered out = ordered::object();
  out["name"] = t.name;
  out["segments"] = segments;
  out["frame"] = frame;
  return out;
}

sk::skeleton_template template_from_json(const json& j, const std::string& source) {
  const place top{"template " + source};
  if (!j.is_object()) top.fail("must be a JSON object {\"name\", \"segments\", \"frame\"}, got " + shown(j));
  only_fields(j, {"name", "segments", "frame"}, top);
  sk::skeleton_template t;
  t.name = string_of(member(j, "name", top), top / "name");
  const json& segments = member(j, "segments", top);
  if (!segments.is_array() || segments.empty())
    (top / "segments").fail("must be a non-empty array of segments, root first, got " + shown(segments));
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const json& s = segments[i];
    const place at{top.text + ": segment " + std::to_string(i + 1)};
    if (!s.is_object()) at.fail("must be an object {\"name\", \"parent\", \"kind\", \"markers\", ...}, got " + shown(s));
    sk::segment_template seg;
    seg.name = string_of(member(s, "name", at), at / "name");
    if (seg.name.empty()) (at / "name").fail("must not be empty");
    const place here{at.text + " \"" + seg.name + "\""};
    only_fields(s, {"name", "parent", "kind", "markers", "centre", "centre_offset_mm", "functional", "axes", "limits_deg",
                    "optional_markers"},
                here);
    if (s.contains("parent")) seg.parent = string_of(s["parent"], here / "parent");
    if (s.contains("kind")) seg.kind = sk::kind_name(kind_of(s["kind"], here / "kind"));
    if (s.contains("markers")) seg.markers = names_of(s["markers"], here / "markers");
    if (s.contains("centre")) seg.centre = names_of(s["centre"], here / "centre");
    if (s.contains("centre_offset_mm"))
      seg.centre_offset_mm = direction_of(s["centre_offset_mm"], here / "centre_offset_mm", "an offset in mm in body axes");
    if (s.contains("functional")) seg.functional = bool_of(s["functional"], here / "functional");
    if (s.contains("axes")) {
      const place a = here / "axes";
      if (!s["axes"].is_array()) a.fail("must be an array of directions [x, y, z] in body axes, got " + shown(s["axes"]));
      for (const auto& d : s["axes"]) {
        const auto axis = direction_of(d, a, "an array of directions in body axes");
        if (std::hypot(axis[0], axis[1], axis[2]) < 1e-9) a.fail("holds a zero direction; an axis needs a length");
        seg.axes.push_back(axis);
      }
    }
    if (s.contains("limits_deg")) {
      const place l = here / "limits_deg";
      if (!s["limits_deg"].is_array()) l.fail("must be an array of [lower, upper] pairs in degrees, got " + shown(s["limits_deg"]));
      for (const auto& pair : s["limits_deg"]) {
        if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number() || !pair[1].is_number())
          l.fail("must be an array of [lower, upper] pairs in degrees, got " + shown(pair) + " in it");
        const std::array<double, 2> limit{pair[0].get<double>(), pair[1].get<double>()};
        if (!std::isfinite(limit[0]) || !std::isfinite(limit[1]) || limit[0] > limit[1])
          l.fail("must hold pairs [lower, upper] of finite degrees with lower <= upper, got " + shown(pair));
        seg.limits_deg.push_back(limit);
      }
    }
    if (s.contains("optional_markers")) seg.optional_markers = names_of(s["optional_markers"], here / "optional_markers");
    t.segments.push_back(seg);
  }
  const json& frame = member(j, "frame", top);
  const place f = top / "frame";
  if (!frame.is_object()) f.fail("must be an object {\"left\", \"right\", \"lower\", \"upper\"} of marker names, got " + shown(frame));
  only_fields(frame, {"left", "right", "lower", "upper"}, f);
  t.frame.left = names_of(member(frame, "left", f), f / "left");
  t.frame.right = names_of(member(frame, "right", f), f / "right");
  t.frame.lower = names_of(member(frame, "lower", f), f / "lower");
  t.frame.upper = names_of(member(frame, "upper", f), f / "upper");
  for (const auto* list : {&t.frame.left, &t.frame.right, &t.frame.lower, &t.frame.upper})
    if (list->empty()) f.fail("\"left\", \"right\", \"lower\" and \"upper\" each need at least one marker name");
  return t;
}

sk::skeleton_template read_template_file(const std::string& path) {
  return template_from_json(parse_file(path, "template"), path);
}

// --- bodies ---------------------------------------------------------------------------------

ordered body_to_json(const sk::body<double>& b) {
  constexpr double degree = std::numbers::pi / 180;
  ordered joints = ordered::array();
  for (const auto& j : b.joints) {
    ordered axes = ordered::array(), limits = ordered::array();
    const int angles = j.kind == sk::joint_kind::saddle ? 2 : j.kind == sk::joint_kind::hinge ? 1 : 0;
    for (int a = 0; a < angles; ++a) axes.push_back(vector_json(j.axes[static_cast<std::size_t>(a)]));
    const int limited = j.kind == sk::joint_kind::ball ? 1 : angles;
    bool any = false;
    for (int a = 0; a < limited; ++a) {
      const auto k = static_cast<std::size_t>(a);
      any = any || std::isfinite(j.lower[k]) || std::isfinite(j.upper[k]);
    }
    if (any)
      for (int a = 0; a < limited; ++a) {
        const auto k = static_cast<std::size_t>(a);
        limits.push_back(ordered::array({number_or_null(j.lower[k] / degree), number_or_null(j.upper[k] / degree)}));
      }
    ordered o = ordered::object();
    o["name"] = j.name;
    o["parent"] = j.parent < 0 ? ordered(nullptr) : ordered(b.joints[static_cast<std::size_t>(j.parent)].name);
    o["kind"] = sk::kind_name(j.kind);
    o["offset_mm"] = vector_json(j.offset);
    o["axes"] = axes;
    o["limits_deg"] = limits;
    joints.push_back(o);
  }
  ordered markers = ordered::array();
  for (const auto& m : b.markers) {
    ordered o = ordered::object();
    o["name"] = m.name;
    o["segment"] = b.joints[static_cast<std::size_t>(m.segment)].name;
    o["offset_mm"] = vector_json(m.offset);
    o["weight"] = m.weight;
    markers.push_back(o);
  }
  ordered out = ordered::object();
  out["name"] = b.name;
  out["units"] = "mm";
  out["axes"] = "segment frames are the body frame of the reference pose: x to the subject's right, y forward, z up";
  out["joints"] = joints;
  out["markers"] = markers;
  return out;
}

sk::body<double> body_from_json(const json& j, const std::string& source) {
  constexpr double degree = std::numbers::pi / 180;
  const place top{"skeleton " + source + ": \"skeleton\""};
  if (!j.is_object()) top.fail("must be an object {\"name\", \"joints\", \"markers\"}, got " + shown(j));
  sk::body<double> b;
  b.name = string_of(member(j, "name", top), top / "name");
  if (j.contains("units") && string_of(j["units"], top / "units") != "mm")
    (top / "units").fail("must be \"mm\", got " + shown(j["units"]));
  const json& joints = member(j, "joints", top);
  if (!joints.is_array() || joints.empty()) (top / "joints").fail("must be a non-empty array of joints, root first");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const json& o = joints[i];
    const place at{top.text + ": joint " + std::to_string(i + 1)};
    if (!o.is_object()) at.fail("must be an object, got " + shown(o));
    sk::joint<double> jt;
    jt.name = string_of(member(o, "name", at), at / "name");
    const place here{at.text + " \"" + jt.name + "\""};
    jt.kind = kind_of(member(o, "kind", here), here / "kind");
    const json& parent = member(o, "parent", here);
    if (!parent.is_null())
      jt.parent = joint_of(b, string_of(parent, here / "parent"), here / "parent", "a joint listed before it");
    jt.offset = vector_of(member(o, "offset_mm", here), here / "offset_mm", "an offset in mm in the parent's frame");
    if (o.contains("axes")) {
      if (!o["axes"].is_array() || o["axes"].size() > 2) (here / "axes").fail("must be an array of at most two directions");
      for (std::size_t a = 0; a < o["axes"].size(); ++a) jt.axes[a] = vector_of(o["axes"][a], here / "axes", "an array of unit directions");
    }
    if (o.contains("limits_deg")) {
      const place l = here / "limits_deg";
      if (!o["limits_deg"].is_array() || o["limits_deg"].size() > 2) l.fail("must be an array of at most two [lower, upper] pairs");
      for (std::size_t a = 0; a < o["limits_deg"].size(); ++a) {
        const json& pair = o["limits_deg"][a];
        if (!pair.is_array() || pair.size() != 2) l.fail("must hold [lower, upper] pairs (null: no limit), got " + shown(pair));
        jt.lower[a] = pair[0].is_null() ? -std::numeric_limits<double>::infinity() : number_of(pair[0], l) * degree;
        jt.upper[a] = pair[1].is_null() ? std::numeric_limits<double>::infinity() : number_of(pair[1], l) * degree;
      }
    }
    b.joints.push_back(jt);
  }
  const json& markers = member(j, "markers", top);
  if (!markers.is_array()) (top / "markers").fail("must be an array of markers");
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const json& o = markers[i];
    const place at{top.text + ": marker " + std::to_string(i + 1)};
    if (!o.is_object()) at.fail("must be an object, got " + shown(o));
    sk::segment_marker<double> m;
    m.name = string_of(member(o, "name", at), at / "name");
    const place here{at.text + " \"" + m.name + "\""};
    m.segment = joint_of(b, string_of(member(o, "segment", here), here / "segment"), here / "segment", "a joint of the skeleton");
    m.offset = vector_of(member(o, "offset_mm", here), here / "offset_mm", "an offset in mm in the segment's frame");
    if (o.contains("weight")) m.weight = number_of(o["weight"], here / "weight");
    b.markers.push_back(m);
  }
  try {
    sk::validate(b);
  } catch (const std::exception& e) {
    throw usage_error("skeleton " + source + ": " + e.what());
  }
  return b;
}

// --- calibrations ---------------------------------------------------------------------------

std::string decided_by(const sk::joint_calibration& j) {
  if (j.method.starts_with("root")) return "root";
  if (j.method.starts_with("markers") || j.method.find("declined") != std::string::npos) return "rule";
  return "functional";
}

ordered calibration_to_json(const sk::calibration<double>& c, const sk::skeleton_template& t, const std::string& source,
                            index_type take_first_frame) {
  ordered joints = ordered::array();
  for (const auto& j : c.joints) {
    ordered o = ordered::object();
    o["joint"] = j.joint;
    o["decided_by"] = decided_by(j);
    o["method"] = j.method;
    o["frames"] = j.frames;
    o["rms_mm"] = number_or_null(j.rms_mm);
    o["condition"] = number_or_null(j.condition);
    o["declined"] = j.declined.empty() ? ordered(nullptr) : ordered(j.declined);
    o["refined_mm"] = j.refined_mm;
    joints.push_back(o);
  }
  ordered markers = ordered::array();
  for (const auto& m : c.markers) {
    ordered o = ordered::object();
    o["marker"] = m.marker;
    o["segment"] = m.segment;
    o["frames"] = m.frames;
    o["rms_mm"] = number_or_null(m.rms_mm);
    markers.push_back(o);
  }
  ordered report = ordered::object();
  report["reference_row"] = c.reference_row;
  report["reference_frame"] = c.reference_row + take_first_frame;
  report["frames_used"] = c.frames_used;
  report["first_rms_mm"] = c.first_rms_mm;
  report["rms_mm"] = c.rms_mm;
  report["rounds"] = c.rounds;
  report["notes"] = c.notes;
  report["joints"] = joints;
  report["markers"] = markers;
  ordered out = ordered::object();
  out["format"] = "gapless skeleton 1";
  out["source"] = source;
  out["template"] = template_to_json(t);
  out["skeleton"] = body_to_json(c.skeleton);
  out["calibration"] = report;
  return out;
}

std::string skeleton_json_text(const ordered& j) {
  std::string out;
  print(out, j, 0);
  return out + "\n";
}

std::string template_file_text(const sk::skeleton_template& t) { return skeleton_json_text(template_to_json(t)); }

std::string calibration_file_text(const sk::calibration<double>& c, const sk::skeleton_template& t, const std::string& source,
                                  index_type take_first_frame) {
  return skeleton_json_text(calibration_to_json(c, t, source, take_first_frame));
}

sk::body<double> read_skeleton_file(const std::string& path) { return skeleton_file_body(parse_file(path, "skeleton file"), path); }

sk::body<double> skeleton_file_body(const json& j, const std::string& path) {
  if (!j.is_object() || !j.contains("format") || j["format"] != "gapless skeleton 1" || !j.contains("skeleton"))
    throw usage_error("skeleton file \"" + path + "\" is not a file that gapless skeleton wrote (no \"format\": \"gapless skeleton 1\" "
                      "and \"skeleton\"); write one with gapless skeleton IN.c3d -o SKELETON.json");
  return body_from_json(j["skeleton"], path);
}

} // namespace gapless::cli
