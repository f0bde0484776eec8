// SPDX-License-Identifier: MIT
// The C3D codec: decoding and encoding per "The C3D File Format User Guide" (c3d.org).
#include "c3d/c3d.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cassert>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace gapless::c3d {

namespace {

constexpr std::uint64_t block_bytes = 512;
constexpr std::uint8_t data_format_key = 0x50; // 'P': frames of 3D points + analog samples
constexpr std::uint16_t event_label_key = 12345;
constexpr int max_header_events = 18;
/// The most points a file can have (header word 2 is 16 bits); also the most empty strings a
/// character parameter of string length 0 gives, and the most LABELS / DESCRIPTIONS read.
constexpr std::size_t max_points = 65535;

std::string trim_right(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}
std::string trim(std::string s) {
  s = trim_right(std::move(s));
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\0')) ++i;
  return s.substr(i);
}

// --- float formats ---------------------------------------------------------------------------

float ieee_from_bits(std::uint32_t bits) noexcept { return std::bit_cast<float>(bits); }

/// VAX F-float as stored by DEC files: two little-endian 16-bit words, the first holding sign,
/// 8-bit exponent (bias 128, mantissa 0.1f) and the top 7 mantissa bits. value = 1.f · 2^(e−129).
float vax_to_float(std::uint8_t b0, std::uint8_t b1, std::uint8_t b2, std::uint8_t b3) noexcept {
  const std::uint32_t high = std::uint32_t(b0) | (std::uint32_t(b1) << 8);
  const std::uint32_t low = std::uint32_t(b2) | (std::uint32_t(b3) << 8);
  const std::uint32_t sign = high >> 15;
  const std::uint32_t exponent = (high >> 7) & 0xffu;
  const std::uint32_t mantissa = ((high & 0x7fu) << 16) | low;
  if (exponent == 0) // zero, or the VAX "reserved operand" when the sign is set
    return sign ? std::numeric_limits<float>::quiet_NaN() : 0.0f;
  if (exponent > 2) return ieee_from_bits((sign << 31) | ((exponent - 2) << 23) | mantissa);
  const double magnitude = std::ldexp(1.0 + double(mantissa) / 8388608.0, int(exponent) - 129);
  return static_cast<float>(sign ? -magnitude : magnitude);
}

// --- reading ---------------------------------------------------------------------------------

/// Bounds-checked access to the file's bytes in the file's processor format. `bytes` holds the
/// file from byte 0: all of it (memory input), or the part loaded so far by `load_to` (a file
/// read from disk, whose data section is then read in chunks; see `read(path)`).
struct byte_source {
  std::span<const std::byte> bytes;
  std::string_view name;
  processor_type processor = processor_type::intel;
  std::uint64_t file_size = 0; ///< of the whole file, loaded or not
  /// Loads the file up to at least the given end (<= file_size) and returns all that is loaded.
  std::function<std::span<const std::byte>(std::uint64_t)> load_to;

  std::uint64_t size() const noexcept { return file_size; }

  [[noreturn]] void fail(std::uint64_t offset, const std::string& what) const { throw format_error(name, offset, what); }

  /// Throws unless [offset, offset + count) lies inside the file; then those bytes can be read.
  void need(std::uint64_t offset, std::uint64_t count, std::string_view what) {
    if (offset > size() || count > size() - offset)
      fail(offset, std::string(what) + " needs " + std::to_string(count) + " bytes but the file ends at byte " +
                       std::to_string(size()));
    hold(offset + count);
  }
  /// Makes the bytes before `end` (at most the file size, already checked) readable.
  void hold(std::uint64_t end) {
    assert(end <= size());
    if (end > bytes.size() && load_to) bytes = load_to(end);
  }

  std::uint8_t u8(std::uint64_t o) const noexcept {
    assert(o < bytes.size());
    return std::to_integer<std::uint8_t>(bytes[o]);
  }
  std::int8_t i8(std::uint64_t o) const noexcept { return static_cast<std::int8_t>(u8(o)); }
  std::uint16_t u16(std::uint64_t o) const noexcept {
    const std::uint16_t a = u8(o), b = u8(o + 1);
    return processor == processor_type::mips ? std::uint16_t((a << 8) | b) : std::uint16_t(a | (b << 8));
  }
  std::int16_t i16(std::uint64_t o) const noexcept { return static_cast<std::int16_t>(u16(o)); }
  float f32(std::uint64_t o) const noexcept {
    const std::uint8_t b0 = u8(o), b1 = u8(o + 1), b2 = u8(o + 2), b3 = u8(o + 3);
    switch (processor) {
    case processor_type::dec: return vax_to_float(b0, b1, b2, b3);
    case processor_type::mips:
      return ieee_from_bits((std::uint32_t(b0) << 24) | (std::uint32_t(b1) << 16) | (std::uint32_t(b2) << 8) | b3);
    case processor_type::intel: break;
    }
    return ieee_from_bits(std::uint32_t(b0) | (std::uint32_t(b1) << 8) | (std::uint32_t(b2) << 16) |
                          (std::uint32_t(b3) << 24));
  }
};

std::string quoted(std::string_view group_name, std::string_view name) {
  return std::string(group_name) + ":" + std::string(name);
}

/// Reads a description whose length byte would sit at `pos`, inside an entry ending at `end`.
std::string read_description(byte_source& src, std::uint64_t pos, std::uint64_t end, const std::string& what,
                             std::vector<std::string>& warnings) {
  if (pos >= end) {
    warnings.push_back(what + ": the description-length byte is missing (the next entry starts right after the data); "
                              "description taken as empty");
    return {};
  }
  src.hold(pos + 1);
  std::uint64_t length = src.u8(pos);
  const std::uint64_t room = end - pos - 1;
  if (length > room) {
    warnings.push_back(what + ": description of " + std::to_string(length) + " bytes cut to the " +
                       std::to_string(room) + " bytes before the next entry");
    length = room;
  }
  src.hold(pos + 1 + length);
  std::string text(length, ' ');
  for (std::uint64_t i = 0; i < length; ++i) text[i] = static_cast<char>(src.u8(pos + 1 + i));
  return text;
}

void parse_parameters(byte_source& src, std::uint64_t start, recording& rec) {
  std::unordered_map<int, std::string> group_names; // id -> name of the first group with that id
  std::uint64_t p = start;
  while (true) {
    if (p >= src.size()) src.fail(p, "the parameter section ends at the end of the file without a terminator");
    src.need(p, 2, "a parameter-section entry");
    const std::int8_t name_length = src.i8(p);
    const std::int8_t id = src.i8(p + 1);
    if (name_length == 0) break; // terminator
    if (id == 0) {
      rec.warnings.push_back("parameter section: entry at byte " + std::to_string(p) +
                             " has group id 0; taken as the end of the section");
      break;
    }
    const std::uint64_t n = static_cast<std::uint64_t>(name_length < 0 ? -name_length : name_length);
    src.need(p + 2, n + 2, "the name and offset of a parameter-section entry");
    std::string name(n, ' ');
    for (std::uint64_t i = 0; i < n; ++i) name[i] = static_cast<char>(src.u8(p + 2 + i));
    const std::uint64_t q = p + 2 + n; // the offset word
    const std::uint16_t offset = src.u16(q);
    const bool last = offset == 0;
    const std::uint64_t end = last ? src.size() : q + offset;
    if (end > src.size())
      src.fail(q, "entry \"" + name + "\" points to its successor at byte " + std::to_string(end) +
                      ", past the end of the file (" + std::to_string(src.size()) + " bytes)");
    if (id < 0) {
      group g;
      g.id = -int(id);
      g.name = name;
      g.locked = name_length < 0;
      g.description = read_description(src, q + 2, end, "group " + name, rec.warnings);
      group_names.emplace(g.id, g.name);
      rec.groups.push_back(std::move(g));
    } else {
      parameter prm;
      prm.group_id = id;
      prm.name = name;
      prm.locked = name_length < 0;
      std::uint64_t pos = q + 2;
      if (pos + 2 > end) src.fail(pos, "parameter \"" + name + "\" ends before its type and dimension bytes");
      src.hold(pos + 2);
      const std::int8_t type = src.i8(pos);
      if (type != -1 && type != 1 && type != 2 && type != 4)
        src.fail(pos, "parameter \"" + name + "\" has type byte " + std::to_string(type) + "; expected -1, 1, 2 or 4");
      prm.type = static_cast<parameter_type>(type);
      const std::uint64_t dims = src.u8(pos + 1);
      pos += 2;
      if (dims > end - pos) src.fail(pos, "parameter \"" + name + "\" has more dimension bytes than the entry holds");
      const std::uint64_t room = end - pos - dims;
      src.hold(pos + dims);
      for (std::uint64_t d = 0; d < dims; ++d) prm.dimensions.push_back(src.u8(pos + d));
      // The element count, saturated just above `room` so the product cannot overflow.
      std::uint64_t count = 1;
      if (std::find(prm.dimensions.begin(), prm.dimensions.end(), 0) != prm.dimensions.end())
        count = 0;
      else
        for (int dim : prm.dimensions) count = std::min(count * static_cast<std::uint64_t>(dim), room + 1);
      pos += dims;
      const std::uint64_t element = prm.element_size();
      if (count > room || count * element > room)
        src.fail(pos, "parameter \"" + name + "\" declares " + std::to_string(count) + " elements of " +
                          std::to_string(element) + " bytes but only " + std::to_string(room) +
                          " bytes remain before the next entry");
      src.hold(pos + count * element);
      prm.data.resize(static_cast<std::size_t>(count * element));
      for (std::uint64_t i = 0; i < count; ++i) {
        const std::uint64_t at = pos + i * element;
        std::uint8_t* out = prm.data.data() + i * element;
        if (element == 1) {
          out[0] = src.u8(at);
        } else if (element == 2) {
          const std::uint16_t v = src.u16(at);
          out[0] = std::uint8_t(v & 0xffu);
          out[1] = std::uint8_t(v >> 8);
        } else {
          const std::uint32_t v = std::bit_cast<std::uint32_t>(src.f32(at));
          for (int b = 0; b < 4; ++b) out[b] = std::uint8_t((v >> (8 * b)) & 0xffu);
        }
      }
      pos += count * element;
      std::string where = "parameter " + name;
      if (auto it = group_names.find(prm.group_id); it != group_names.end()) where = "parameter " + it->second + ":" + name;
      prm.description = read_description(src, pos, end, where, rec.warnings);
      rec.parameters.push_back(std::move(prm));
    }
    if (last) break;
    p = end;
  }
  for (parameter& prm : rec.parameters) {
    if (auto it = group_names.find(prm.group_id); it != group_names.end())
      prm.group = it->second;
    else
      rec.warnings.push_back("parameter " + prm.name + " refers to group id " + std::to_string(prm.group_id) +
                             ", which the file does not define");
  }
}

/// `p.as_strings()`, but no more than the first `limit` strings (a reader that needs the labels
/// of 3 points does not build the 65 535 a parameter may hold).
std::vector<std::string> strings_of(const parameter& p, std::size_t limit) {
  std::vector<std::string> out;
  if (p.type != parameter_type::character || limit == 0) return out;
  if (p.dimensions.empty()) {
    if (!p.data.empty()) out.push_back(trim_right(std::string(1, static_cast<char>(p.data[0]))));
    return out;
  }
  const std::size_t length = static_cast<std::size_t>(p.dimensions[0]);
  if (length == 0) {
    // No characters at all: one empty string per column, at most max_points, so
    // that a few dimension bytes ({0, 255, 255, 255, 255}) cannot ask for billions of strings.
    std::size_t count = 1;
    for (std::size_t d = 1; d < p.dimensions.size(); ++d)
      count = std::min(count * static_cast<std::size_t>(std::clamp(p.dimensions[d], 0, 255)), max_points);
    out.assign(std::min(count, limit), std::string());
    return out;
  }
  for (std::size_t at = 0; at + length <= p.data.size() && out.size() < limit; at += length)
    out.push_back(trim_right(std::string(reinterpret_cast<const char*>(p.data.data() + at), length)));
  return out;
}

/// The role of every point: those named in POINT:ANGLES, FORCES, MOMENTS, POWERS, SCALARS or
/// REACTIONS are model outputs of that kind, the rest markers.
std::vector<point_role> roles_of(const std::vector<parameter>& parameters, const std::vector<std::string>& labels) {
  std::vector<point_role> roles(labels.size(), point_role::marker);
  std::unordered_map<std::string, std::vector<std::size_t>> by_label;
  for (std::size_t m = 0; m < labels.size(); ++m)
    if (!labels[m].empty()) by_label[labels[m]].push_back(m);
  for (const point_role role : all_point_roles) {
    const auto list = c3d_list_parameter(role);
    if (!list) continue;
    for (const parameter& p : parameters) {
      if (p.group != "POINT" || p.name != *list || p.type != parameter_type::character) continue;
      for (const std::string& name : p.as_strings())
        if (auto it = by_label.find(name); it != by_label.end())
          for (const std::size_t m : it->second) roles[m] = role;
    }
  }
  return roles;
}

/// LABELS, LABELS2, LABELS3, ... of a group, concatenated (the first `limit` of them, at most
/// max_points: the reader and the writer ask for as many as there are points).
/// O(parameters + strings): the group's
/// parameters are indexed by name once (the first of a repeated name counts, as in
/// `recording::find_parameter`).
std::vector<std::string> numbered_strings(const std::vector<parameter>& parameters, std::string_view group_name,
                                          std::string_view base, std::size_t limit = max_points) {
  limit = std::min(limit, max_points);
  std::unordered_map<std::string_view, const parameter*> by_name;
  for (const parameter& p : parameters)
    if (p.group == group_name) by_name.emplace(p.name, &p);
  std::vector<std::string> out;
  for (int k = 1; out.size() < limit; ++k) {
    const std::string name = k == 1 ? std::string(base) : std::string(base) + std::to_string(k);
    const auto it = by_name.find(name);
    if (it == by_name.end()) break;
    // At most `limit` in all (no more than max_points: no file has more points, so no more are
    // ever used): parts of empty strings (dimensions {0, 255, 255}) cannot add up to billions.
    for (auto& s : strings_of(*it->second, limit - out.size())) {
      if (s.empty())
        out.emplace_back();
      else
        out.push_back(trim(std::move(s)));
    }
  }
  return out;
}

/// Marker names for the clip: empty labels become POINTn, repeats get _2, _3, ... (the smallest
/// suffix that is neither a label of the file nor a name given before). O(n log n): the search
/// for a repeated label's suffix resumes where the previous one for that label stopped (names
/// are only ever added, so every smaller suffix is still taken), and each name in `taken`
/// is skipped at most once per label it extends.
std::vector<std::string> unique_names(const std::vector<std::string>& labels, std::vector<std::string>* warnings) {
  std::unordered_set<std::string> taken(labels.begin(), labels.end()); // the labels, then every name given
  std::unordered_map<std::string, int> next_suffix;                    // repeated label -> first suffix to try
  std::unordered_set<std::string> used;
  std::vector<std::string> names;
  names.reserve(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    std::string name = labels[i];
    if (name.empty()) {
      name = "POINT" + std::to_string(i + 1);
      for (int k = 2; taken.count(name); ++k)
        name = "POINT" + std::to_string(i + 1) + "_" + std::to_string(k);
      if (warnings) warnings->push_back("point " + std::to_string(i + 1) + " has an empty label; named " + name);
    } else if (used.count(name)) {
      int& k = next_suffix.try_emplace(name, 2).first->second;
      std::string candidate = name + "_" + std::to_string(k);
      while (taken.count(candidate)) candidate = name + "_" + std::to_string(++k);
      ++k;
      if (warnings)
        warnings->push_back("point " + std::to_string(i + 1) + " repeats the label \"" + name + "\"; renamed " + candidate);
      name = candidate;
    }
    used.insert(name);
    taken.insert(name);
    names.push_back(std::move(name));
  }
  return names;
}

struct frame_range {
  std::uint64_t first = 1;
  std::uint64_t count = 0;
  std::string source;
};

} // namespace

// --- format_error, processor type ------------------------------------------------------------

format_error::format_error(std::string_view file, std::uint64_t offset, std::string_view what)
    : std::runtime_error(std::string(file) + ": byte " + std::to_string(offset) + ": " + std::string(what)),
      file_(file), offset_(offset) {}

std::string_view to_string(processor_type p) noexcept {
  switch (p) {
  case processor_type::intel: return "Intel";
  case processor_type::dec: return "DEC";
  case processor_type::mips: return "MIPS";
  }
  return "Intel";
}

// --- parameter -------------------------------------------------------------------------------

std::size_t parameter::element_size() const noexcept {
  const int t = static_cast<int>(type);
  return static_cast<std::size_t>(t < 0 ? -t : t);
}

std::size_t parameter::element_count() const noexcept {
  std::size_t n = 1;
  for (int d : dimensions) n *= static_cast<std::size_t>(d);
  return n;
}

std::vector<std::string> parameter::as_strings() const { return strings_of(*this, std::numeric_limits<std::size_t>::max()); }

std::string parameter::as_string() const {
  if (type != parameter_type::character) return {};
  return trim_right(std::string(reinterpret_cast<const char*>(data.data()), data.size()));
}

std::vector<float> parameter::as_floats() const {
  std::vector<float> out;
  const std::size_t size = element_size(), n = data.size() / size;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* b = data.data() + i * size;
    switch (type) {
    case parameter_type::character:
    case parameter_type::byte: out.push_back(float(b[0])); break;
    case parameter_type::integer: out.push_back(float(std::int16_t(std::uint16_t(b[0] | (b[1] << 8))))); break;
    case parameter_type::real:
      out.push_back(ieee_from_bits(std::uint32_t(b[0]) | (std::uint32_t(b[1]) << 8) | (std::uint32_t(b[2]) << 16) |
                                   (std::uint32_t(b[3]) << 24)));
      break;
    }
  }
  return out;
}

std::vector<std::int32_t> parameter::as_integers() const {
  std::vector<std::int32_t> out;
  if (type == parameter_type::real) {
    for (float f : as_floats()) {
      const double v = std::isnan(f) ? 0.0 : std::clamp(double(f), -2147483648.0, 2147483647.0);
      out.push_back(static_cast<std::int32_t>(v));
    }
    return out;
  }
  for (float f : as_floats()) out.push_back(static_cast<std::int32_t>(f)); // exact for int16 and bytes
  return out;
}

std::vector<std::uint32_t> parameter::as_unsigned() const {
  std::vector<std::uint32_t> out;
  if (type == parameter_type::integer) {
    for (std::size_t i = 0; i + 1 < data.size(); i += 2) out.push_back(std::uint32_t(data[i] | (data[i + 1] << 8)));
    return out;
  }
  for (std::int32_t v : as_integers()) out.push_back(v < 0 ? 0u : std::uint32_t(v));
  return out;
}

parameter parameter::from_integers(std::string group_name, std::string name, std::vector<std::int16_t> values,
                                   std::vector<int> dimensions) {
  parameter p;
  p.group = std::move(group_name);
  p.name = std::move(name);
  p.type = parameter_type::integer;
  p.dimensions = std::move(dimensions);
  detail::expects(p.element_count() == values.size(), [&] {
    return "parameter " + p.name + ": " + std::to_string(values.size()) + " values for dimensions holding " +
           std::to_string(p.element_count());
  });
  for (std::int16_t v : values) {
    const auto u = static_cast<std::uint16_t>(v);
    p.data.push_back(std::uint8_t(u & 0xffu));
    p.data.push_back(std::uint8_t(u >> 8));
  }
  return p;
}

parameter parameter::from_floats(std::string group_name, std::string name, std::vector<float> values,
                                 std::vector<int> dimensions) {
  parameter p;
  p.group = std::move(group_name);
  p.name = std::move(name);
  p.type = parameter_type::real;
  p.dimensions = std::move(dimensions);
  detail::expects(p.element_count() == values.size(), [&] {
    return "parameter " + p.name + ": " + std::to_string(values.size()) + " values for dimensions holding " +
           std::to_string(p.element_count());
  });
  for (float f : values) {
    const auto u = std::bit_cast<std::uint32_t>(f);
    for (int b = 0; b < 4; ++b) p.data.push_back(std::uint8_t((u >> (8 * b)) & 0xffu));
  }
  return p;
}

parameter parameter::from_strings(std::string group_name, std::string name, const std::vector<std::string>& values) {
  parameter p;
  p.group = std::move(group_name);
  p.name = std::move(name);
  p.type = parameter_type::character;
  std::size_t length = 0;
  for (const auto& v : values) length = std::max(length, v.size());
  detail::expects(length <= 255 && values.size() <= 255, [&] {
    return "parameter " + p.name + ": " + std::to_string(values.size()) + " strings of up to " +
           std::to_string(length) + " characters do not fit dimension bytes (at most 255 each)";
  });
  p.dimensions = {static_cast<int>(length), static_cast<int>(values.size())};
  for (const auto& v : values) {
    for (char c : v) p.data.push_back(static_cast<std::uint8_t>(c));
    p.data.insert(p.data.end(), length - v.size(), std::uint8_t(' '));
  }
  return p;
}

// --- recording -------------------------------------------------------------------------------

const parameter* recording::find_parameter(std::string_view group_name, std::string_view name) const noexcept {
  for (const parameter& p : parameters)
    if (p.group == group_name && p.name == name) return &p;
  return nullptr;
}

parameter* recording::find_parameter(std::string_view group_name, std::string_view name) noexcept {
  for (parameter& p : parameters)
    if (p.group == group_name && p.name == name) return &p;
  return nullptr;
}

// --- read ------------------------------------------------------------------------------------

namespace {

/// Where the data section is and how a frame is laid out, once the header and parameters are read.
struct data_layout {
  std::uint64_t offset = 0; ///< of the first frame in the file
  Eigen::Index frames = 0, markers = 0;
  std::uint32_t analog_per_frame = 0, channels = 0;
  std::uint64_t frame_bytes = 0;
  bool float_storage = true, analog_unsigned = false;
  float scale = -1.0f, abs_scale = 1.0f;
  std::vector<double> unit_scale; ///< per point: mm per file unit for markers, 1 for model outputs
};

/// Decodes frames [first, first + count) from `src`, the first of them at byte `at` of `src`
/// (which must hold count · frame_bytes bytes from there), into rows of `xyz` and of `rec`'s
/// residuals, camera masks and analog samples (all already sized for every frame).
void decode_frames(const byte_source& src, std::uint64_t at, Eigen::Index first, Eigen::Index count, const data_layout& d,
                   Eigen::MatrixXd& xyz, recording& rec) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index markers = d.markers;
  const float scale = d.scale, abs_scale = d.abs_scale;
  if (d.frame_bytes > 0) {
    for (Eigen::Index f = first; f < first + count; ++f) {
      std::uint64_t o = at + std::uint64_t(f - first) * d.frame_bytes;
      for (Eigen::Index m = 0; m < markers; ++m) {
        float x, y, z, residual = -1.0f;
        std::uint8_t mask = 0;
        bool valid;
        if (d.float_storage) {
          x = src.f32(o);
          y = src.f32(o + 4);
          z = src.f32(o + 8);
          const float w = src.f32(o + 12);
          o += 16;
          // The fourth word is the integer word as a float: negative (or, read as a signed
          // 16-bit word, >= 32768) means invalid.
          valid = w >= 0.0f && w < 32768.0f;
          if (valid) {
            const auto word = static_cast<std::uint32_t>(w);
            mask = static_cast<std::uint8_t>((word >> 8) & 0x7fu);
            residual = float(word & 0xffu) * abs_scale;
          }
        } else {
          x = float(src.i16(o)) * scale;
          y = float(src.i16(o + 2)) * scale;
          z = float(src.i16(o + 4)) * scale;
          const std::int16_t w = src.i16(o + 6);
          o += 8;
          valid = w >= 0;
          if (valid) {
            mask = static_cast<std::uint8_t>((w >> 8) & 0x7f);
            residual = float(w & 0xff) * abs_scale;
          }
        }
        if (valid && x == 0 && y == 0 && z == 0) valid = false;
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) valid = false;
        if (valid) {
          const double k = d.unit_scale[static_cast<std::size_t>(m)];
          xyz(f, 3 * m) = double(x) * k;
          xyz(f, 3 * m + 1) = double(y) * k;
          xyz(f, 3 * m + 2) = double(z) * k;
          rec.residuals(f, m) = residual;
          rec.camera_masks(f, m) = mask;
        } else {
          xyz(f, 3 * m) = xyz(f, 3 * m + 1) = xyz(f, 3 * m + 2) = nan;
          rec.residuals(f, m) = -1.0f;
          rec.camera_masks(f, m) = 0;
        }
      }
      for (std::uint32_t s = 0; s < d.analog_per_frame && d.channels > 0; ++s) {
        const Eigen::Index row = f * static_cast<Eigen::Index>(d.analog_per_frame) + static_cast<Eigen::Index>(s);
        for (std::uint32_t c = 0; c < d.channels; ++c) {
          float v;
          if (d.float_storage) {
            v = src.f32(o);
            o += 4;
          } else {
            v = d.analog_unsigned ? float(src.u16(o)) : float(src.i16(o));
            o += 2;
          }
          rec.analog(row, static_cast<Eigen::Index>(c)) = v;
        }
      }
    }
  }
}

/// Decodes the whole data section, given the layout, into the matrices (sized for it).
using data_reader = std::function<void(const data_layout&, Eigen::MatrixXd&, recording&)>;

/// The header section (block 1, c3d.org "The header section"): the words a reader needs. The
/// processor type, which decides how every word is read, comes first from the parameter
/// section's header.
struct header_words {
  std::uint8_t parameter_block = 0;
  std::uint64_t parameter_offset = 0; ///< of the parameter section's 4-byte header
  std::uint32_t points = 0, analog_words = 0, first = 0, last = 0, data_start = 0, analog_per_frame = 0;
  float scale = 0, rate = 0;
};

/// Reads the header words, the processor type and the header's events (into `rec`).
header_words read_header(byte_source& src, recording& rec) {
  header_words h;
  src.need(0, block_bytes, "the header");
  h.parameter_block = src.u8(0);
  if (h.parameter_block == 0) src.fail(0, "the parameter-section pointer (header byte 1) is 0; expected a block number >= 2");
  if (src.u8(1) != data_format_key)
    rec.warnings.push_back("header byte 2 is " + std::to_string(src.u8(1)) + ", not 0x50 ('P'); read as 3D point data");
  h.parameter_offset = (std::uint64_t(h.parameter_block) - 1) * block_bytes;
  src.need(h.parameter_offset, 4, "the parameter-section header");
  switch (src.u8(h.parameter_offset + 3)) {
  case 84: src.processor = processor_type::intel; break;
  case 85: src.processor = processor_type::dec; break;
  case 86: src.processor = processor_type::mips; break;
  default:
    src.fail(h.parameter_offset + 3, "processor type byte is " + std::to_string(src.u8(h.parameter_offset + 3)) +
                                         "; expected 84 (Intel), 85 (DEC) or 86 (MIPS)");
  }
  rec.processor = src.processor;

  // Header words (1-based word n at byte 2(n-1)).
  h.points = src.u16(2);
  h.analog_words = src.u16(4);
  h.first = src.u16(6);
  h.last = src.u16(8);
  rec.max_interpolation_gap = src.u16(10);
  h.scale = src.f32(12);
  h.data_start = src.u16(16);
  h.analog_per_frame = src.u16(18);
  h.rate = src.f32(20);

  const int count = src.i16(300);
  if (count < 0 || count > max_header_events)
    rec.warnings.push_back("header event count " + std::to_string(count) + " is outside 0..18; events ignored");
  else
    for (int e = 0; e < count; ++e) {
      event ev;
      ev.time_seconds = src.f32(304 + 4u * unsigned(e));
      ev.displayed = src.u8(376 + unsigned(e)) != 0;
      std::string label(4, ' ');
      for (unsigned c = 0; c < 4; ++c) label[c] = static_cast<char>(src.u8(396 + 4u * unsigned(e) + c));
      ev.label = trim_right(std::move(label));
      rec.events.push_back(std::move(ev));
    }
  return h;
}

/// The point scale: POINT:SCALE, else the header's copy. Its sign is the storage (negative:
/// floats, positive: integers times the scale).
float point_scale(const byte_source& src, const header_words& h, recording& rec) {
  float scale = h.scale;
  if (const parameter* p = rec.find_parameter("POINT", "SCALE"); p && p->element_count() >= 1 && !p->data.empty()) {
    const float s = p->as_floats().front();
    if (std::isfinite(s) && s != 0) {
      if ((s < 0) != (h.scale < 0))
        rec.warnings.push_back("POINT:SCALE " + std::to_string(s) + " and the header scale " +
                               std::to_string(h.scale) + " disagree in sign; POINT:SCALE used");
      scale = s;
    }
  }
  if (!std::isfinite(scale) || scale == 0)
    src.fail(12, "the point scale (POINT:SCALE and header words 7-8) is " + std::to_string(scale) +
                     "; expected a finite non-zero number");
  return scale;
}

/// The point rate: POINT:RATE when it is a positive number, else the header's.
float point_rate(const byte_source& src, const header_words& h, const recording& rec) {
  float rate = h.rate;
  if (const parameter* p = rec.find_parameter("POINT", "RATE"); p && !p->data.empty()) {
    const float r = p->as_floats().front();
    if (std::isfinite(r) && r > 0) rate = r;
  }
  if (!(std::isfinite(rate) && rate > 0))
    src.fail(20, "the point rate (POINT:RATE and header words 11-12) is " + std::to_string(rate) +
                     "; expected a positive number");
  return rate;
}

struct analog_layout {
  std::uint32_t per_frame = 0, channels = 0;
};

/// Analog samples per point frame and channels, from the header (what the data section was
/// written with); ANALOG:RATE / POINT:RATE when the header leaves the samples per frame 0.
analog_layout analog_of(const byte_source& src, const header_words& h, float rate, recording& rec) {
  std::uint32_t per_frame = h.analog_per_frame;
  if (h.analog_words > 0 && per_frame == 0) {
    if (const parameter* p = rec.find_parameter("ANALOG", "RATE"); p && !p->data.empty()) {
      const double ratio = double(p->as_floats().front()) / double(rate);
      if (ratio >= 1 && ratio <= 65535 && ratio == std::floor(ratio)) per_frame = std::uint32_t(ratio);
    }
    if (per_frame == 0)
      src.fail(18, "the header has " + std::to_string(h.analog_words) +
                       " analog words per frame but 0 samples per frame, and ANALOG:RATE / POINT:RATE is not a whole number");
  }
  if (per_frame > 0 && h.analog_words % per_frame != 0)
    src.fail(4, "the header's " + std::to_string(h.analog_words) + " analog words per frame are not a multiple of its " +
                    std::to_string(per_frame) + " samples per frame");
  const std::uint32_t channels = per_frame > 0 ? h.analog_words / per_frame : 0;
  if (const parameter* p = rec.find_parameter("ANALOG", "USED"); p && !p->data.empty() && p->as_unsigned().front() != channels)
    rec.warnings.push_back("ANALOG:USED is " + std::to_string(p->as_unsigned().front()) + " but the header gives " +
                           std::to_string(channels) + " channels; the header is used");
  return {per_frame, channels};
}

/// Frame range candidates, in order of preference (c3d.org: TRIAL first, then POINT:FRAMES,
/// then the header words 4-5).
std::vector<frame_range> frame_ranges(const byte_source& src, const header_words& h, const recording& rec) {
  std::vector<frame_range> ranges;
  const parameter* start = rec.find_parameter("TRIAL", "ACTUAL_START_FIELD");
  const parameter* stop = rec.find_parameter("TRIAL", "ACTUAL_END_FIELD");
  if (start && stop && start->type == parameter_type::integer && stop->type == parameter_type::integer) {
    const auto a = start->as_unsigned(), b = stop->as_unsigned();
    if (a.size() >= 2 && b.size() >= 2) {
      const std::uint64_t first = a[0] + (std::uint64_t(a[1]) << 16), last = b[0] + (std::uint64_t(b[1]) << 16);
      if (last >= first) ranges.push_back({first, last - first + 1, "TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD"});
    }
  }
  if (const parameter* p = rec.find_parameter("POINT", "FRAMES"); p && !p->data.empty())
    ranges.push_back({h.first, p->as_unsigned().front(), "POINT:FRAMES"});
  if (h.last >= h.first) ranges.push_back({h.first, h.last - h.first + 1, "header words 4-5"});
  if (ranges.empty())
    src.fail(6, "no frame count: header words 4-5 give first " + std::to_string(h.first) + " > last " +
                    std::to_string(h.last) + " and no POINT:FRAMES or TRIAL parameters");
  return ranges;
}

struct data_section {
  std::uint64_t offset = 0; ///< of the first frame
  frame_range range;
};

/// Where the data section starts and how many frames it holds: the first data-start candidate
/// (the header word 9, then POINT:DATA_START, read unsigned) after the parameter section from
/// which the first frame range that fits the file fits. Warns when the candidates disagree.
data_section locate_data(const byte_source& src, const header_words& h, const std::vector<frame_range>& ranges,
                         std::uint64_t frame_bytes, recording& rec) {
  std::vector<std::pair<std::uint64_t, std::string>> starts;
  starts.emplace_back(h.data_start, "header word 9");
  if (const parameter* p = rec.find_parameter("POINT", "DATA_START"); p && !p->data.empty())
    starts.emplace_back(p->as_unsigned().front(), "POINT:DATA_START");
  std::optional<std::pair<std::size_t, std::size_t>> chosen;
  std::uint64_t first_valid_offset = 0;
  bool any_valid_start = false;
  for (std::size_t s = 0; s < starts.size() && !chosen; ++s) {
    const std::uint64_t block = starts[s].first;
    if (block <= h.parameter_block) continue;
    const std::uint64_t offset = (block - 1) * block_bytes;
    if (!any_valid_start) first_valid_offset = offset;
    any_valid_start = true;
    if (offset > src.size()) continue;
    const std::uint64_t room = src.size() - offset;
    // A frame without points or analog holds no bytes; it counts as one, so that no count is
    // accepted that the file's size does not bound.
    for (std::size_t r = 0; r < ranges.size() && !chosen; ++r) {
      if (ranges[r].count <= room / std::max<std::uint64_t>(frame_bytes, 1)) chosen = std::make_pair(s, r);
    }
  }
  if (!any_valid_start)
    src.fail(16, "neither the header (block " + std::to_string(h.data_start) + ") nor POINT:DATA_START points to a data block after the parameter section (block " +
                     std::to_string(h.parameter_block) + ")");
  if (!chosen) {
    const frame_range& r = ranges.front();
    const std::uint64_t room = first_valid_offset < src.size() ? src.size() - first_valid_offset : 0;
    if (frame_bytes == 0)
      src.fail(first_valid_offset, "the data section (" + std::to_string(r.count) + " frames from " + r.source +
                                       ", with 0 points and 0 analog words per frame) runs past the end of the file: "
                                       "a frame without data counts as 1 byte, and " + std::to_string(room) +
                                       " bytes follow the data start (the file has " + std::to_string(src.size()) + " bytes)");
    src.fail(first_valid_offset, "the data section (" + std::to_string(r.count) + " frames x " + std::to_string(h.points) +
                                     " points and " + std::to_string(h.analog_words) + " analog words, " +
                                     std::to_string(frame_bytes) + " bytes per frame, from " + r.source + ") needs " +
                                     std::to_string(r.count * frame_bytes) + " bytes and runs past the end of the file (" +
                                     std::to_string(room) + " bytes follow the data start; the file has " +
                                     std::to_string(src.size()) + " bytes)");
  }
  const auto [start_index, range_index] = *chosen;
  for (std::size_t s = 0; s < starts.size(); ++s)
    if (s != start_index && starts[s].first != starts[start_index].first)
      rec.warnings.push_back(starts[s].second + " says the data starts at block " + std::to_string(starts[s].first) +
                             ", " + starts[start_index].second + " says block " +
                             std::to_string(starts[start_index].first) + "; " + starts[start_index].second +
                             " is used (it is after the parameters and the data fits the file)");
  const frame_range& range = ranges[range_index];
  for (std::size_t r = 0; r < ranges.size(); ++r)
    if (r != range_index && ranges[r].count != range.count)
      rec.warnings.push_back(ranges[r].source + " gives " + std::to_string(ranges[r].count) + " frames, " + range.source +
                             " gives " + std::to_string(range.count) + "; " + range.source + " is used");
  return {(starts[start_index].first - 1) * block_bytes, range};
}

/// POINT:UNITS (millimetres when absent, empty or unknown, with a warning for unknown).
length_unit point_units(recording& rec) {
  if (const parameter* p = rec.find_parameter("POINT", "UNITS"); p && p->type == parameter_type::character) {
    const std::string text = trim(p->as_string());
    if (!text.empty()) {
      try {
        return parse_length_unit(text);
      } catch (const gapless::invalid_argument&) {
        rec.warnings.push_back("POINT:UNITS \"" + text + "\" is not a known length unit; millimetres assumed");
      }
    }
  }
  return length_unit::millimetre;
}

/// The points' labels and descriptions (into `rec`, one per point), their names in the clip
/// (`unique_names`) and their roles.
std::pair<std::vector<std::string>, std::vector<point_role>> point_names(std::uint32_t points, recording& rec) {
  rec.labels = numbered_strings(rec.parameters, "POINT", "LABELS", points);
  if (rec.labels.size() < points && points > 0)
    rec.warnings.push_back("POINT:LABELS names " + std::to_string(rec.labels.size()) + " of " + std::to_string(points) +
                           " points; the others are named POINTn");
  rec.labels.resize(points);
  rec.descriptions = numbered_strings(rec.parameters, "POINT", "DESCRIPTIONS", points);
  rec.descriptions.resize(points);
  auto names = unique_names(rec.labels, &rec.warnings);
  return {std::move(names), roles_of(rec.parameters, rec.labels)};
}

/// The whole file, step by step as c3d.org lays it out: the header, the parameter section, the
/// layout of a frame that they give, the labels, then the data section (which `read_data`
/// decodes, from memory or from the file in chunks).
recording read_recording(byte_source& src, const data_reader& read_data) {
  recording rec;
  const header_words h = read_header(src, rec);
  parse_parameters(src, h.parameter_offset + 4, rec);

  const float scale = point_scale(src, h, rec);
  rec.point_scale = scale;
  const bool float_storage = scale < 0;
  if (const parameter* p = rec.find_parameter("POINT", "USED"); p && !p->data.empty() && p->as_unsigned().front() != h.points)
    rec.warnings.push_back("POINT:USED is " + std::to_string(p->as_unsigned().front()) + " but the header says " +
                           std::to_string(h.points) + " points; the header is used");
  const float rate = point_rate(src, h, rec);
  const analog_layout analog = analog_of(src, h, rate, rec);
  rec.analog_per_frame = static_cast<int>(analog.per_frame);
  const std::uint64_t frame_bytes = (4ull * h.points + h.analog_words) * (float_storage ? 4 : 2);
  const data_section data = locate_data(src, h, frame_ranges(src, h, rec), frame_bytes, rec);

  rec.units = point_units(rec);
  auto [names, roles] = point_names(h.points, rec);
  // Positions are converted to mm; model outputs (angles, forces, ...) keep their own unit.
  std::vector<double> unit_scale(h.points, millimetres_per(rec.units));
  for (std::size_t m = 0; m < h.points; ++m)
    if (!is_position(roles[m])) unit_scale[m] = 1.0;

  const auto frames = static_cast<Eigen::Index>(data.range.count);
  const auto markers = static_cast<Eigen::Index>(h.points);
  Eigen::MatrixXd xyz(frames, 3 * markers);
  rec.residuals.resize(frames, markers);
  rec.camera_masks.resize(frames, markers);
  rec.analog.resize(frames * static_cast<Eigen::Index>(analog.per_frame), static_cast<Eigen::Index>(analog.channels));
  const parameter* analog_format = rec.find_parameter("ANALOG", "FORMAT");
  const bool analog_unsigned = !float_storage && analog_format && trim(analog_format->as_string()) == "UNSIGNED";
  read_data(data_layout{data.offset, frames, markers, analog.per_frame, analog.channels, frame_bytes, float_storage,
                        analog_unsigned, scale, std::fabs(scale), unit_scale},
            xyz, rec);
  rec.points = gapless::clip<double>(std::move(names), std::move(xyz),
                                     time_base{double(rate), static_cast<long>(data.range.first)});
  rec.points.set_roles(roles);
  return rec;
}

} // namespace

recording read(std::span<const std::byte> bytes, std::string_view name_for_messages) {
  byte_source src{bytes, name_for_messages, processor_type::intel, bytes.size(), {}};
  return read_recording(src, [&](const data_layout& d, Eigen::MatrixXd& xyz, recording& rec) {
    decode_frames(src, d.offset, 0, d.frames, d, xyz, rec);
  });
}

recording read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in)
    throw std::filesystem::filesystem_error("cannot open C3D file", path,
                                            std::make_error_code(std::errc::no_such_file_or_directory));
  const std::streamoff size = in.tellg();
  if (size < 0)
    throw std::filesystem::filesystem_error("cannot read C3D file", path, std::make_error_code(std::errc::io_error));
  const std::string name = path.string();
  auto read_at = [&](std::uint64_t offset, std::byte* out, std::uint64_t count) {
    in.seekg(static_cast<std::streamoff>(offset));
    in.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(count));
    if (!in)
      throw std::filesystem::filesystem_error("cannot read C3D file", path, std::make_error_code(std::errc::io_error));
  };
  // The header and parameters are loaded as the parser asks for them (64 KiB at least at a
  // time); the data section is then decoded in chunks of about 4 MiB, so the file's bytes are
  // never all in memory beside the decoded data.
  std::vector<std::byte> head;
  byte_source src{{}, name, processor_type::intel, static_cast<std::uint64_t>(size), {}};
  src.load_to = [&](std::uint64_t end) {
    const std::uint64_t want = std::min<std::uint64_t>(src.file_size, std::max<std::uint64_t>({end, 2 * head.size(), 65536}));
    const std::size_t have = head.size();
    head.resize(static_cast<std::size_t>(want));
    read_at(have, head.data() + have, want - have);
    return std::span<const std::byte>(head);
  };
  return read_recording(src, [&](const data_layout& d, Eigen::MatrixXd& xyz, recording& rec) {
    if (d.frame_bytes == 0) return;
    constexpr std::uint64_t chunk_bytes = 4u << 20;
    const auto chunk_frames = static_cast<Eigen::Index>(std::max<std::uint64_t>(1, chunk_bytes / d.frame_bytes));
    std::vector<std::byte> chunk;
    for (Eigen::Index f = 0; f < d.frames; f += chunk_frames) {
      const Eigen::Index n = std::min(chunk_frames, d.frames - f);
      chunk.resize(static_cast<std::size_t>(std::uint64_t(n) * d.frame_bytes));
      read_at(d.offset + std::uint64_t(f) * d.frame_bytes, chunk.data(), chunk.size());
      const byte_source part{chunk, name, src.processor, chunk.size(), {}};
      decode_frames(part, 0, f, n, d, xyz, rec);
    }
  });
}

// --- write -----------------------------------------------------------------------------------

namespace {

/// Little-endian stores into bytes that are already there.
struct byte_sink {
  std::byte* bytes;

  void u8(std::size_t at, std::uint8_t v) { bytes[at] = std::byte{v}; }
  void u16(std::size_t at, std::uint16_t v) {
    u8(at, std::uint8_t(v & 0xffu));
    u8(at + 1, std::uint8_t(v >> 8));
  }
  void f32(std::size_t at, float f) {
    const auto v = std::bit_cast<std::uint32_t>(f);
    for (std::size_t b = 0; b < 4; ++b) u8(at + b, std::uint8_t((v >> (8 * b)) & 0xffu));
  }
};

/// The parameters being written: a copy of the recording's, with setters that replace a
/// parameter's value in place (keeping its description, lock and position) or append it.
struct parameter_set {
  std::vector<group> groups;
  std::vector<parameter> parameters;

  int group_id(const std::string& name) {
    for (const group& g : groups)
      if (g.name == name) return g.id;
    int id = 1;
    for (const group& g : groups) id = std::max(id, g.id + 1);
    for (const parameter& p : parameters) id = std::max(id, p.group_id + 1);
    detail::expects(id <= 127, [&] { return "cannot add group " + name + ": all 127 group ids are in use"; });
    groups.push_back({id, name, {}, false});
    return id;
  }
  parameter* find(std::string_view group_name, std::string_view name) {
    for (parameter& p : parameters)
      if (p.group == group_name && p.name == name) return &p;
    return nullptr;
  }
  void set(parameter value) {
    if (parameter* p = find(value.group, value.name)) {
      if (p->type == value.type && p->element_count() == value.element_count()) {
        p->data = std::move(value.data); // keep the file's dimensions ({2} or {1, 2} alike)
        return;
      }
      p->type = value.type;
      p->dimensions = std::move(value.dimensions);
      p->data = std::move(value.data);
      return;
    }
    value.group_id = group_id(value.group);
    parameters.push_back(std::move(value));
  }
  void erase(std::string_view group_name, std::string_view name) {
    std::erase_if(parameters, [&](const parameter& p) { return p.group == group_name && p.name == name; });
  }
  /// Strings as NAME, NAME2, NAME3, ... of at most 255 entries each; older extra parts removed.
  void set_numbered_strings(const std::string& group_name, const std::string& base, const std::vector<std::string>& values) {
    std::size_t part = 0;
    for (std::size_t at = 0; at < values.size() || part == 0; at += 255, ++part) {
      const std::string name = part == 0 ? base : base + std::to_string(part + 1);
      const auto end = std::min(values.size(), at + 255);
      set(parameter::from_strings(group_name, name,
                                  std::vector<std::string>(values.begin() + static_cast<std::ptrdiff_t>(at),
                                                           values.begin() + static_cast<std::ptrdiff_t>(end))));
    }
    for (std::size_t k = part + 1;; ++k) {
      const std::string name = base + std::to_string(k);
      if (!find(group_name, name)) break;
      erase(group_name, name);
    }
  }
};

std::int16_t word_of(std::uint64_t v) { return static_cast<std::int16_t>(static_cast<std::uint16_t>(v)); }

void check_entry_text(const std::string& name, const std::string& description) {
  detail::expects(!name.empty() && name.size() <= 127, [&] {
    return "parameter or group name \"" + name + "\" has " + std::to_string(name.size()) +
           " characters; C3D allows 1 to 127";
  });
  detail::expects(description.size() <= 255, [&] {
    return "description of \"" + name + "\" has " + std::to_string(description.size()) + " characters; C3D allows 255";
  });
}

/// The bytes of the parameter section after its 4-byte header (the last entry's offset is 0).
std::vector<std::uint8_t> encode_parameters(const parameter_set& set) {
  struct entry {
    std::vector<std::uint8_t> bytes;
    std::size_t offset_at = 0; // where the 16-bit offset to the next entry goes
  };
  std::vector<entry> entries;
  for (const group& g : set.groups) {
    check_entry_text(g.name, g.description);
    detail::expects(g.id >= 1 && g.id <= 127, [&] { return "group " + g.name + " has id " + std::to_string(g.id) + "; expected 1..127"; });
    std::vector<std::uint8_t> e;
    const auto n = static_cast<int>(g.name.size());
    e.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(g.locked ? -n : n)));
    e.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(-g.id)));
    e.insert(e.end(), g.name.begin(), g.name.end());
    e.push_back(0);
    e.push_back(0); // offset, patched below
    e.push_back(static_cast<std::uint8_t>(g.description.size()));
    e.insert(e.end(), g.description.begin(), g.description.end());
    entries.push_back({std::move(e), 2 + g.name.size()});
  }
  for (const parameter& p : set.parameters) {
    check_entry_text(p.name, p.description);
    detail::expects(p.group_id >= 1 && p.group_id <= 127, [&] {
      return "parameter " + p.name + " has group id " + std::to_string(p.group_id) + "; expected 1..127";
    });
    detail::expects(p.dimensions.size() <= 255, [&] { return "parameter " + p.name + " has more than 255 dimensions"; });
    for (int d : p.dimensions)
      detail::expects(d >= 0 && d <= 255, [&] {
        return "parameter " + p.name + " has dimension " + std::to_string(d) + "; C3D allows 0..255";
      });
    detail::expects(p.data.size() == p.element_count() * p.element_size(), [&] {
      return "parameter " + quoted(p.group, p.name) + " holds " + std::to_string(p.data.size()) + " bytes; its dimensions need " +
             std::to_string(p.element_count() * p.element_size());
    });
    std::vector<std::uint8_t> e;
    const auto n = static_cast<int>(p.name.size());
    e.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(p.locked ? -n : n)));
    e.push_back(static_cast<std::uint8_t>(p.group_id));
    e.insert(e.end(), p.name.begin(), p.name.end());
    e.push_back(0);
    e.push_back(0);
    e.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(p.type)));
    e.push_back(static_cast<std::uint8_t>(p.dimensions.size()));
    for (int d : p.dimensions) e.push_back(static_cast<std::uint8_t>(d));
    e.insert(e.end(), p.data.begin(), p.data.end());
    e.push_back(static_cast<std::uint8_t>(p.description.size()));
    e.insert(e.end(), p.description.begin(), p.description.end());
    entries.push_back({std::move(e), 2 + p.name.size()});
  }
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    auto& e = entries[i].bytes;
    const std::size_t offset_at = entries[i].offset_at;
    const std::size_t offset = e.size() - offset_at;
    detail::expects(offset <= 65535, [&] { return "a parameter entry of " + std::to_string(e.size()) + " bytes does not fit C3D's 16-bit offset"; });
    const std::uint16_t value = i + 1 == entries.size() ? 0 : static_cast<std::uint16_t>(offset);
    e[offset_at] = std::uint8_t(value & 0xffu);
    e[offset_at + 1] = std::uint8_t(value >> 8);
    out.insert(out.end(), e.begin(), e.end());
  }
  out.push_back(0); // terminator: an entry with a 0-length name
  out.push_back(0);
  return out;
}

/// POINT:SCALE as written: the recording's, positive, 1 when it has none.
float written_scale(const recording& rec) {
  const float scale = std::fabs(rec.point_scale);
  return std::isfinite(scale) && scale != 0 ? scale : 1.0f;
}

/// What `write` puts before the data, for a recording it has checked.
struct file_start {
  std::vector<std::byte> bytes; ///< header and parameter blocks: the data starts right after
  std::uint64_t frame_bytes = 1; ///< one frame of the data section (1 for a frame without points or analog)
  std::uint64_t total = 0;       ///< the file's size: whole 512-byte blocks
};

/// What the file written for a recording holds: its frames, points, analog channels and
/// samples per frame, the first and last frame numbers (0 for a negative first frame, which
/// `check_writable` refuses) and the point scale.
struct written_shape {
  Eigen::Index frames = 0, markers = 0, channels = 0, per_frame = 0;
  std::uint64_t first = 0, last = 0;
  float scale = 1;
};

written_shape shape_of(const recording& rec) {
  const auto& c = rec.points;
  written_shape w{c.frames(), c.markers(), rec.analog.cols(), static_cast<Eigen::Index>(rec.analog_per_frame), 0, 0,
                  written_scale(rec)};
  w.first = c.first_frame() < 0 ? 0u : std::uint64_t(c.first_frame());
  w.last = w.frames > 0 ? w.first + std::uint64_t(w.frames) - 1 : w.first;
  return w;
}

/// Throws, as `write` does, unless `rec` fits the format: residuals and camera masks the clip's
/// size (or none), analog rows for every frame, at most 65 535 points and analog words per
/// frame, frame numbers in 32 bits.
void check_writable(const recording& rec) {
  const auto& c = rec.points;
  const Eigen::Index frames = c.frames(), markers = c.markers();
  const Eigen::Index channels = rec.analog.cols();
  const bool have_residuals = rec.residuals.size() > 0, have_masks = rec.camera_masks.size() > 0;
  detail::expects(!have_residuals || (rec.residuals.rows() == frames && rec.residuals.cols() == markers), [&] {
    return "c3d::write: residuals are " + std::to_string(rec.residuals.rows()) + " x " + std::to_string(rec.residuals.cols()) +
           "; the clip needs " + std::to_string(frames) + " x " + std::to_string(markers) + " (or none)";
  });
  detail::expects(!have_masks || (rec.camera_masks.rows() == frames && rec.camera_masks.cols() == markers), [&] {
    return "c3d::write: camera masks are " + std::to_string(rec.camera_masks.rows()) + " x " +
           std::to_string(rec.camera_masks.cols()) + "; the clip needs " + std::to_string(frames) + " x " +
           std::to_string(markers) + " (or none)";
  });
  detail::expects(rec.analog_per_frame >= 0 && rec.analog_per_frame <= 65535, [&] {
    return "c3d::write: analog_per_frame " + std::to_string(rec.analog_per_frame) + " is outside 0..65535";
  });
  const auto per_frame = static_cast<Eigen::Index>(rec.analog_per_frame);
  detail::expects(channels == 0 || (per_frame >= 1 && rec.analog.rows() == frames * per_frame), [&] {
    return "c3d::write: analog has " + std::to_string(rec.analog.rows()) + " rows; " + std::to_string(frames) +
           " frames x " + std::to_string(per_frame) + " samples per frame need " + std::to_string(frames * per_frame);
  });
  detail::expects(markers <= 65535 && channels * per_frame <= 65535, [&] {
    return "c3d::write: " + std::to_string(markers) + " points and " + std::to_string(channels * per_frame) +
           " analog words per frame; the header holds at most 65535 of each";
  });
  const std::uint64_t last = shape_of(rec).last;
  detail::expects(c.first_frame() >= 0 && last <= 0xffffffffull, [&] {
    return "c3d::write: frames " + std::to_string(c.first_frame()) + ".." + std::to_string(last) +
           " do not fit C3D's unsigned 32-bit frame numbers";
  });
}

/// The parameters to write: the recording's, with what the new file needs updated (POINT:USED,
/// SCALE, RATE, FRAMES, the TRIAL range, UNITS, LABELS and the model-output lists, DESCRIPTIONS,
/// ANALOG:USED and RATE; POINT:DATA_START as 0, set once the size is known).
parameter_set parameters_to_write(const recording& rec) {
  const auto& c = rec.points;
  const auto [frames, markers, channels, per_frame, first, last, scale] = shape_of(rec);
  const float rate = static_cast<float>(c.rate());
  parameter_set set{rec.groups, rec.parameters};
  set.set(parameter::from_integers("POINT", "USED", {word_of(std::uint64_t(markers))}, {}));
  set.set(parameter::from_floats("POINT", "SCALE", {-scale}, {}));
  set.set(parameter::from_floats("POINT", "RATE", {rate}, {}));
  if (frames <= 65535)
    set.set(parameter::from_integers("POINT", "FRAMES", {word_of(std::uint64_t(frames))}, {}));
  else
    set.set(parameter::from_floats("POINT", "FRAMES", {static_cast<float>(frames)}, {}));
  if (set.find("TRIAL", "ACTUAL_START_FIELD") || set.find("TRIAL", "ACTUAL_END_FIELD") || last > 65535) {
    set.set(parameter::from_integers("TRIAL", "ACTUAL_START_FIELD", {word_of(first & 0xffffu), word_of(first >> 16)}, {2}));
    set.set(parameter::from_integers("TRIAL", "ACTUAL_END_FIELD", {word_of(last & 0xffffu), word_of(last >> 16)}, {2}));
  }
  {
    const parameter* units = set.find("POINT", "UNITS");
    bool same = false;
    if (units && units->type == parameter_type::character) {
      try {
        same = parse_length_unit(trim(units->as_string())) == rec.units;
      } catch (const gapless::invalid_argument&) {
        same = false;
      }
    }
    if (!same) set.set(parameter::from_strings("POINT", "UNITS", {std::string(to_string(rec.units))}));
  }
  {
    // The labels as stored when the clip still carries the names made from them (repeats and
    // empty labels survive); the clip's names when markers were renamed, added or removed.
    const bool clip_names_from_labels =
        rec.labels.size() == std::size_t(markers) && unique_names(rec.labels, nullptr) == c.marker_names();
    const std::vector<std::string>& labels = clip_names_from_labels ? rec.labels : c.marker_names();
    // Files may hold more labels than points; those stay (and need not be decoded).
    std::vector<std::string> stored = numbered_strings(set.parameters, "POINT", "LABELS", labels.size());
    const bool present = !stored.empty() || markers == 0;
    stored.resize(labels.size());
    if (!present || stored != labels) set.set_numbered_strings("POINT", "LABELS", labels);
    // The model-output lists (POINT:ANGLES, ...) from the clip's roles, where they differ.
    const std::unordered_set<std::string_view> label_set(labels.begin(), labels.end());
    for (const point_role role : all_point_roles) {
      const auto list = c3d_list_parameter(role);
      if (!list) continue;
      std::vector<std::string> named;
      for (Eigen::Index m = 0; m < markers; ++m)
        if (c.role(m) == role) named.push_back(labels[static_cast<std::size_t>(m)]);
      const parameter* stored_list = set.find("POINT", *list);
      if (named.empty() && !stored_list) continue;
      std::vector<std::string> before = stored_list ? stored_list->as_strings() : std::vector<std::string>{};
      std::vector<std::string> written = before; // names of this role among the points written
      std::erase_if(written, [&](const std::string& n) { return !label_set.contains(n); });
      if (written != named) set.set(parameter::from_strings("POINT", std::string(*list), named));
    }
  }
  {
    std::vector<std::string> descriptions = rec.descriptions,
                             stored = numbered_strings(set.parameters, "POINT", "DESCRIPTIONS", std::size_t(markers));
    descriptions.resize(std::size_t(markers));
    stored.resize(std::size_t(markers));
    if (descriptions != stored) set.set_numbered_strings("POINT", "DESCRIPTIONS", descriptions);
  }
  if (channels > 0 || set.find("ANALOG", "USED"))
    set.set(parameter::from_integers("ANALOG", "USED", {word_of(std::uint64_t(channels))}, {}));
  if (channels > 0 && !set.find("ANALOG", "RATE"))
    set.set(parameter::from_floats("ANALOG", "RATE", {static_cast<float>(c.rate() * double(per_frame))}, {}));
  set.set(parameter::from_integers("POINT", "DATA_START", {0}, {})); // the value is set once the size is known

  return set;
}

/// The header section (block 1) of a file whose data starts at block `data_start`.
void put_header(byte_sink out, const recording& rec, std::uint64_t first, std::uint64_t last, std::uint64_t data_start,
                float scale) {
  const auto& c = rec.points;
  const Eigen::Index markers = c.markers(), channels = rec.analog.cols();
  const auto per_frame = static_cast<Eigen::Index>(rec.analog_per_frame);
  const float rate = static_cast<float>(c.rate());
  out.u8(0, 2);
  out.u8(1, data_format_key);
  out.u16(2, static_cast<std::uint16_t>(markers));
  out.u16(4, static_cast<std::uint16_t>(channels * per_frame));
  out.u16(6, static_cast<std::uint16_t>(std::min<std::uint64_t>(first, 65535)));
  out.u16(8, static_cast<std::uint16_t>(std::min<std::uint64_t>(last, 65535)));
  out.u16(10, static_cast<std::uint16_t>(std::clamp(rec.max_interpolation_gap, 0, 65535)));
  out.f32(12, -scale);
  out.u16(16, static_cast<std::uint16_t>(data_start));
  out.u16(18, static_cast<std::uint16_t>(per_frame));
  out.f32(20, rate);
  out.u16(298, event_label_key);
  const auto events = std::min<std::size_t>(rec.events.size(), max_header_events);
  out.u16(300, static_cast<std::uint16_t>(events));
  for (std::size_t e = 0; e < events; ++e) {
    out.f32(304 + 4 * e, rec.events[e].time_seconds);
    out.u8(376 + e, static_cast<std::uint8_t>(rec.events[e].displayed ? 1 : 0));
    std::string label = rec.events[e].label.substr(0, 4);
    label.resize(4, ' ');
    for (std::size_t k = 0; k < 4; ++k) out.u8(396 + 4 * e + k, static_cast<std::uint8_t>(label[k]));
  }

}

/// The parameter section (from block 2): its 4-byte header, then the encoded entries.
void put_parameter_section(byte_sink out, std::uint64_t parameter_blocks, const std::vector<std::uint8_t>& parameter_bytes) {
  const std::size_t parameter_offset = block_bytes;
  out.u8(parameter_offset, 1);
  out.u8(parameter_offset + 1, data_format_key);
  out.u8(parameter_offset + 2, static_cast<std::uint8_t>(parameter_blocks));
  out.u8(parameter_offset + 3, static_cast<std::uint8_t>(processor_type::intel));
  for (std::size_t i = 0; i < parameter_bytes.size(); ++i) out.u8(parameter_offset + 4 + i, parameter_bytes[i]);

}

/// Checks `rec` and encodes its header and parameters (throws as `write`).
file_start encode_start(const recording& rec) {
  check_writable(rec);
  const auto [frames, markers, channels, per_frame, first, last, scale] = shape_of(rec);
  parameter_set set = parameters_to_write(rec);

  std::vector<std::uint8_t> parameter_bytes = encode_parameters(set);
  const std::uint64_t parameter_blocks = (4 + parameter_bytes.size() + block_bytes - 1) / block_bytes;
  detail::expects(parameter_blocks <= 255, [&] {
    return "c3d::write: the parameters need " + std::to_string(parameter_blocks) + " blocks; C3D allows 255";
  });
  const std::uint64_t data_start = 2 + parameter_blocks;
  set.set(parameter::from_integers("POINT", "DATA_START", {word_of(data_start)}, {}));
  parameter_bytes = encode_parameters(set); // same size: only a value changed

  const std::uint64_t frame_words = 4 * std::uint64_t(markers) + std::uint64_t(channels * per_frame);
  // A frame without points or analog is written as one zero byte: the reader accepts no more
  // frames than the bytes after the data start.
  const std::uint64_t data_bytes = std::uint64_t(frames) * std::max<std::uint64_t>(frame_words * 4, 1);
  const std::uint64_t total = ((data_start - 1) * block_bytes + data_bytes + block_bytes - 1) / block_bytes * block_bytes;
  file_start start;
  start.bytes.assign(static_cast<std::size_t>((data_start - 1) * block_bytes), std::byte{0});
  start.frame_bytes = std::max<std::uint64_t>(frame_words * 4, 1);
  start.total = total;
  byte_sink out{start.bytes.data()};

  put_header(out, rec, first, last, data_start, scale);
  put_parameter_section(out, parameter_blocks, parameter_bytes);
  return start;
}

/// Encodes frames [first, first + count) of a recording `encode_start` accepted into `data`
/// (count × frame_bytes zero bytes): float storage, gaps as zero coordinates with residual
/// word -1.
void encode_frames(const recording& rec, Eigen::Index first, Eigen::Index count, std::byte* data) {
  const auto& c = rec.points;
  const Eigen::Index markers = c.markers(), channels = rec.analog.cols();
  const auto per_frame = static_cast<Eigen::Index>(rec.analog_per_frame);
  if (4 * markers + channels * per_frame == 0) return; // a frame is one zero byte
  const bool have_residuals = rec.residuals.size() > 0, have_masks = rec.camera_masks.size() > 0;
  const float scale = written_scale(rec);
  const double mm_per_unit = millimetres_per(rec.units);
  byte_sink out{data};
  std::size_t o = 0;
  for (Eigen::Index f = first; f < first + count; ++f) {
    for (Eigen::Index m = 0; m < markers; ++m) {
      const double x = c.data()(f, 3 * m), y = c.data()(f, 3 * m + 1), z = c.data()(f, 3 * m + 2);
      if (std::isnan(x) || std::isnan(y) || std::isnan(z)) {
        out.f32(o + 12, -1.0f);
      } else {
        const double k = c.is_position(m) ? mm_per_unit : 1.0;
        out.f32(o, static_cast<float>(x / k));
        out.f32(o + 4, static_cast<float>(y / k));
        out.f32(o + 8, static_cast<float>(z / k));
        const float residual = have_residuals ? rec.residuals(f, m) : 0.0f;
        const std::uint8_t mask = have_masks ? static_cast<std::uint8_t>(rec.camera_masks(f, m) & 0x7fu) : 0;
        // A sample that was a gap in the file but is valid now (filled) is "processed": word 0.
        float word = 0.0f;
        if (residual >= 0.0f) {
          const double byte = std::clamp(std::round(double(residual) / double(scale)), 0.0, 255.0);
          word = static_cast<float>(double(mask) * 256.0 + byte);
        }
        out.f32(o + 12, word);
      }
      o += 16;
    }
    for (Eigen::Index s = 0; s < per_frame && channels > 0; ++s)
      for (Eigen::Index ch = 0; ch < channels; ++ch) {
        out.f32(o, rec.analog(f * per_frame + s, ch));
        o += 4;
      }
  }
}

} // namespace

std::vector<std::byte> write(const recording& rec) {
  file_start start = encode_start(rec);
  const std::size_t data_offset = start.bytes.size();
  std::vector<std::byte> bytes = std::move(start.bytes);
  bytes.resize(static_cast<std::size_t>(start.total), std::byte{0});
  encode_frames(rec, 0, rec.points.frames(), bytes.data() + data_offset);
  return bytes;
}

void write(const recording& rec, const std::filesystem::path& path) {
  const file_start start = encode_start(rec); // a recording the format cannot hold leaves the file alone
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    throw std::filesystem::filesystem_error("cannot create C3D file", path,
                                            std::make_error_code(std::errc::permission_denied));
  const auto put = [&](const std::byte* bytes, std::uint64_t size) {
    out.write(reinterpret_cast<const char*>(bytes), static_cast<std::streamsize>(size));
    if (!out)
      throw std::filesystem::filesystem_error("cannot write C3D file", path, std::make_error_code(std::errc::io_error));
  };
  put(start.bytes.data(), start.bytes.size());
  // The data in chunks of about 4 MiB: the file's bytes are never all in memory beside the
  // recording.
  const Eigen::Index frames = rec.points.frames();
  const auto chunk = static_cast<Eigen::Index>(std::max<std::uint64_t>(1, (std::uint64_t{4} << 20) / start.frame_bytes));
  std::vector<std::byte> buffer(static_cast<std::size_t>(std::min<std::uint64_t>(std::uint64_t(chunk), std::uint64_t(frames)) *
                                                         start.frame_bytes));
  for (Eigen::Index f = 0; f < frames; f += chunk) {
    const Eigen::Index n = std::min(chunk, frames - f);
    const std::uint64_t size = std::uint64_t(n) * start.frame_bytes;
    std::fill_n(buffer.begin(), static_cast<std::ptrdiff_t>(size), std::byte{0});
    encode_frames(rec, f, n, buffer.data());
    put(buffer.data(), size);
  }
  const std::uint64_t written = start.bytes.size() + std::uint64_t(frames) * start.frame_bytes;
  const std::vector<std::byte> padding(static_cast<std::size_t>(start.total - written), std::byte{0});
  put(padding.data(), padding.size());
}

void set_parameter(recording& rec, parameter value) {
  parameter_set set{std::move(rec.groups), std::move(rec.parameters)};
  set.set(std::move(value));
  rec.groups = std::move(set.groups);
  rec.parameters = std::move(set.parameters);
}

void erase_parameter(recording& rec, std::string_view group_name, std::string_view name) {
  std::erase_if(rec.parameters, [&](const parameter& p) { return p.group == group_name && p.name == name; });
}

std::string unit_of(const recording& rec, point_role role) {
  if (is_position(role)) return "mm";
  const auto name = c3d_unit_parameter(role);
  const parameter* p = name ? rec.find_parameter("POINT", *name) : nullptr;
  return p && p->type == parameter_type::character ? trim(p->as_string()) : std::string();
}

// --- analog scaling --------------------------------------------------------------------------

Eigen::MatrixXd analog_in_units(const recording& rec) {
  const Eigen::Index channels = rec.analog.cols();
  auto per_channel = [&](std::string_view name, double fallback) {
    std::vector<double> values(static_cast<std::size_t>(channels), fallback);
    if (const parameter* p = rec.find_parameter("ANALOG", name)) {
      const auto v = p->as_floats();
      for (std::size_t c = 0; c < values.size() && c < v.size(); ++c) values[c] = v[c];
    }
    return values;
  };
  const auto offset = per_channel("OFFSET", 0.0), scale = per_channel("SCALE", 1.0);
  double general = 1.0;
  if (const parameter* p = rec.find_parameter("ANALOG", "GEN_SCALE"); p && !p->data.empty()) general = p->as_floats().front();
  Eigen::MatrixXd out(rec.analog.rows(), channels);
  for (Eigen::Index c = 0; c < channels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    out.col(c) = ((rec.analog.col(c).cast<double>().array() - offset[k]) * (scale[k] * general)).matrix();
  }
  return out;
}

} // namespace gapless::c3d
