// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A small SVG 1.1 writer for the example programs: a document builder (rect, line, circle,
/// polyline, text, group), XML escaping, fixed-precision numbers, "nice" axis ticks and the
/// two polyline thinnings a plot of a long take needs. Output is deterministic: the same calls
/// give the same bytes (numbers through std::to_chars, no locale, no clock).

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gapless::examples::svg {

/// A point in the document's user units (pixels; y grows downwards).
struct point {
  double x = 0;
  double y = 0;
};

/// `text` with the five XML special characters as entities, so that it can stand in element
/// content and in attribute values. Characters XML 1.0 forbids (C0 controls other than tab,
/// line feed and carriage return) and bytes that are not well-formed UTF-8 (a Latin-1 marker
/// label, say) become '?', so that any input gives a well-formed document.
inline std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = byte(i);
    if (c < 0x80) {
      switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += (c < 0x20 && c != '\t' && c != '\n' && c != '\r') ? '?' : static_cast<char>(c);
      }
      ++i;
      continue;
    }
    // A UTF-8 sequence: lead byte, then continuation bytes 80..BF, with the second byte's
    // range narrowed after E0, ED, F0 and F4 (no overlong forms, surrogates or code points
    // above U+10FFFF; RFC 3629, section 4).
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) length = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
      length = 3;
      if (c == 0xE0) low = 0xA0;
      if (c == 0xED) high = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      length = 4;
      if (c == 0xF0) low = 0x90;
      if (c == 0xF4) high = 0x8F;
    }
    bool well_formed = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; well_formed && k < length; ++k) {
      const unsigned char next = byte(i + k);
      well_formed = k == 1 ? (next >= low && next <= high) : (next >= 0x80 && next <= 0xBF);
    }
    if (well_formed) {
      out.append(text.substr(i, length));
      i += length;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

/// `value` with at most `decimals` (0 to 100) digits after the point, trailing zeros and a
/// trailing point removed, never "-0": 12.5, 100, -0.25. Locale-independent. Precondition:
/// `value` is finite (a non-finite value prints as 0).
inline std::string number(double value, int decimals = 2) {
  if (!std::isfinite(value)) return "0";
  char buffer[512]; // room for any finite double with up to 100 decimals
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, std::clamp(decimals, 0, 100));
  std::string out(buffer, result.ptr);
  if (out.find('.') != std::string::npos) {
    while (out.back() == '0') out.pop_back();
    if (out.back() == '.') out.pop_back();
  }
  if (out == "-0") out = "0";
  return out;
}

/// Axis ticks: the multiples of `step` inside [lo, hi], and the decimals that print them.
struct tick_set {
  std::vector<double> values;
  double step = 0;
  int decimals = 0;
};

/// Ticks at a 1-2-5 step (1, 2 or 5 times a power of ten) giving about `count` intervals over
/// [lo, hi] (the order of lo and hi does not matter); every multiple of the step inside the
/// interval, computed as integer × step so that they print exactly. lo == hi gives the one
/// value; a non-finite bound gives no ticks. O(count).
inline tick_set nice_ticks(double lo, double hi, int count) {
  tick_set t;
  if (!std::isfinite(lo) || !std::isfinite(hi)) return t;
  if (lo > hi) std::swap(lo, hi);
  if (lo == hi) {
    t.values.push_back(lo);
    return t;
  }
  const double raw = (hi - lo) / std::max(count, 1);
  int exponent = static_cast<int>(std::floor(std::log10(raw)));
  const double fraction = raw / std::pow(10.0, exponent);
  int multiple = fraction < 1.5 ? 1 : fraction < 3 ? 2 : fraction < 7 ? 5 : 10;
  if (multiple == 10) {
    multiple = 1;
    ++exponent;
  }
  // k × multiple × 10^exponent, dividing by an exact power of ten for negative exponents so
  // that 0.1, 0.2, 0.3 come out as the doubles those literals denote.
  const auto value = [&](double k) {
    return exponent < 0 ? k * multiple / std::pow(10.0, -exponent) : k * multiple * std::pow(10.0, exponent);
  };
  t.step = value(1);
  t.decimals = std::max(0, -exponent);
  const double slack = 1e-9 * t.step;
  for (double k = std::ceil((lo - slack) / t.step); value(k) <= hi + slack; ++k) t.values.push_back(value(k) + 0.0);
  return t;
}

/// A polyline whose points run left to right (a time series in pixels), thinned to at most
/// four points per `column_width` column: the first, lowest, highest and last of each column
/// with more than four, in their original order. What is drawn at that resolution does not
/// change, spikes included (the M4 aggregation of Jugel et al., "M4: a visualization-oriented
/// time series data aggregation", PVLDB 7(10), 2014). O(n).
inline std::vector<point> thin_by_column(std::span<const point> points, double column_width = 1.0) {
  std::vector<point> out;
  out.reserve(std::min<std::size_t>(points.size(), 4096));
  for (std::size_t begin = 0; begin < points.size();) {
    const double column = std::floor(points[begin].x / column_width);
    std::size_t end = begin + 1;
    while (end < points.size() && std::floor(points[end].x / column_width) == column) ++end;
    if (end - begin <= 4) {
      out.insert(out.end(), points.begin() + static_cast<std::ptrdiff_t>(begin),
                 points.begin() + static_cast<std::ptrdiff_t>(end));
    } else {
      std::size_t lowest = begin, highest = begin;
      for (std::size_t i = begin; i < end; ++i) {
        if (points[i].y < points[lowest].y) lowest = i;
        if (points[i].y > points[highest].y) highest = i;
      }
      std::size_t keep[4] = {begin, std::min(lowest, highest), std::max(lowest, highest), end - 1};
      for (std::size_t k = 0; k < 4; ++k)
        if (k == 0 || keep[k] != keep[k - 1]) out.push_back(points[keep[k]]);
    }
    begin = end;
  }
  return out;
}

/// A polyline in any direction (a path in a plane) without the points closer than
/// `min_distance` to the last one kept; the first and last points always stay. O(n).
inline std::vector<point> thin_by_distance(std::span<const point> points, double min_distance = 0.5) {
  std::vector<point> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!out.empty() && i + 1 < points.size() &&
        std::hypot(points[i].x - out.back().x, points[i].y - out.back().y) < min_distance)
      continue;
    out.push_back(points[i]);
  }
  return out;
}

/// How a shape is painted. Empty strings and defaults are left out of the output.
struct style {
  std::string class_name{};  ///< the class attribute (for tests and style sheets)
  std::string fill = "none"; ///< a colour or "none"
  std::string stroke = "none";
  double stroke_width = 1;
  std::string dash{};        ///< stroke-dasharray, e.g. "6 3"
  double opacity = 1;
  bool round = false;        ///< round line caps and joins (a one-point run shows as a dot)
};

/// How a text is set.
struct text_style {
  std::string class_name{};
  double size = 11;              ///< font size in user units
  std::string anchor = "start";  ///< start, middle or end
  std::string fill = "#222";
  bool bold = false;
  double rotate = 0;             ///< degrees clockwise about the text's anchor point
};

/// An SVG 1.1 document, built element by element in drawing order (later on top).
/// Coordinates are user units (pixels) printed with `decimals` decimals; text is escaped.
class document {
public:
  document(double width, double height, int decimals = 2) : width_(width), height_(height), decimals_(decimals) {}

  /// A <title> for what is being built: the document (call first) or the open group.
  void title(std::string_view text) { body_ += "<title>" + escape(text) + "</title>\n"; }

  /// Opens a <g>; everything up to the matching end_group() is inside it.
  void begin_group(std::string_view class_name = {}, std::string_view title_text = {}) {
    body_ += "<g";
    if (!class_name.empty()) body_ += " class=\"" + escape(class_name) + "\"";
    body_ += ">\n";
    ++open_groups_;
    if (!title_text.empty()) title(title_text);
  }
  void end_group() {
    if (open_groups_ == 0) return;
    body_ += "</g>\n";
    --open_groups_;
  }

  void rect(double x, double y, double width, double height, const style& s = {}) {
    body_ += "<rect";
    attribute("x", x);
    attribute("y", y);
    attribute("width", std::max(width, 0.0));
    attribute("height", std::max(height, 0.0));
    paint(s);
    body_ += "/>\n";
  }

  void line(double x1, double y1, double x2, double y2, const style& s = {}) {
    body_ += "<line";
    attribute("x1", x1);
    attribute("y1", y1);
    attribute("x2", x2);
    attribute("y2", y2);
    paint(s);
    body_ += "/>\n";
  }

  void circle(double cx, double cy, double r, const style& s = {}) {
    body_ += "<circle";
    attribute("cx", cx);
    attribute("cy", cy);
    attribute("r", r);
    paint(s);
    body_ += "/>\n";
  }

  /// One connected <polyline> through `points`.
  void polyline(std::span<const point> points, const style& s = {}) {
    body_ += "<polyline points=\"";
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (i) body_ += ' ';
      pair(points[i]);
    }
    body_ += '"';
    paint(s);
    body_ += "/>\n";
  }

  /// A polyline broken into runs, as one <path>: "M x,y x,y ..." per run, so that nothing is
  /// drawn between one run's end and the next one's start. A one-point run is drawn as a
  /// zero-length segment (a dot with `style::round`); empty runs are skipped.
  void polyline_runs(std::span<const std::vector<point>> runs, const style& s = {}) {
    body_ += "<path d=\"";
    bool first = true;
    for (const auto& run : runs) {
      if (run.empty()) continue;
      if (!first) body_ += ' ';
      first = false;
      body_ += 'M';
      pair(run[0]);
      for (std::size_t i = 1; i < run.size(); ++i) {
        body_ += ' ';
        pair(run[i]);
      }
      if (run.size() == 1) {
        body_ += ' ';
        pair(run[0]);
      }
    }
    body_ += '"';
    paint(s);
    body_ += "/>\n";
  }

  void text(double x, double y, std::string_view content, const text_style& s = {}) {
    body_ += "<text";
    if (!s.class_name.empty()) body_ += " class=\"" + escape(s.class_name) + "\"";
    attribute("x", x);
    attribute("y", y);
    attribute("font-size", s.size);
    if (s.anchor != "start") body_ += " text-anchor=\"" + escape(s.anchor) + "\"";
    if (s.bold) body_ += " font-weight=\"bold\"";
    body_ += " fill=\"" + escape(s.fill) + "\"";
    if (s.rotate != 0)
      body_ += " transform=\"rotate(" + number(s.rotate, decimals_) + ' ' + number(x, decimals_) + ' ' +
               number(y, decimals_) + ")\"";
    body_ += '>' + escape(content) + "</text>\n";
  }

  /// The whole document: XML declaration, <svg> with xmlns, version, width, height and
  /// viewBox, the elements, and closing tags for any group still open.
  std::string str() const {
    const std::string w = number(width_, decimals_), h = number(height_, decimals_);
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
                      w + "\" height=\"" + h + "\" viewBox=\"0 0 " + w + ' ' + h +
                      "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
    out += body_;
    for (int i = 0; i < open_groups_; ++i) out += "</g>\n";
    out += "</svg>\n";
    return out;
  }

private:
  void attribute(std::string_view name, double value) {
    body_ += ' ';
    body_ += name;
    body_ += "=\"" + number(value, decimals_) + '"';
  }
  void pair(const point& p) {
    body_ += number(p.x, decimals_);
    body_ += ',';
    body_ += number(p.y, decimals_);
  }
  void paint(const style& s) {
    if (!s.class_name.empty()) body_ += " class=\"" + escape(s.class_name) + "\"";
    body_ += " fill=\"" + escape(s.fill) + "\"";
    if (s.stroke != "none") {
      body_ += " stroke=\"" + escape(s.stroke) + "\"";
      if (s.stroke_width != 1) attribute("stroke-width", s.stroke_width);
      if (!s.dash.empty()) body_ += " stroke-dasharray=\"" + escape(s.dash) + "\"";
      if (s.round) body_ += " stroke-linecap=\"round\" stroke-linejoin=\"round\"";
    }
    if (s.opacity != 1) attribute("opacity", s.opacity);
  }

  double width_, height_;
  int decimals_;
  int open_groups_ = 0;
  std::string body_;
};

} // namespace gapless::examples::svg
