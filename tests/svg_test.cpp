// SPDX-License-Identifier: MIT
// The examples' SVG writer: 1-2-5 axis ticks, XML escaping, numbers that print the same
// everywhere, the polyline thinnings, and a document that is well-formed SVG 1.1.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/svg.hpp"

namespace svg = gapless::examples::svg;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

} // namespace

TEST_CASE("nice_ticks: steps of 1, 2 or 5 times a power of ten, every multiple inside the interval") {
  auto t = svg::nice_ticks(0, 10, 5);
  CHECK(t.step == 2);
  CHECK(t.values == std::vector<double>{0, 2, 4, 6, 8, 10});
  CHECK(t.decimals == 0);

  t = svg::nice_ticks(-3.7, 12.2, 4); // raw step 3.975 → 5
  CHECK(t.step == 5);
  CHECK(t.values == std::vector<double>{0, 5, 10});

  t = svg::nice_ticks(12.2, -3.7, 4); // the order of the bounds does not matter
  CHECK(t.values == std::vector<double>{0, 5, 10});

  t = svg::nice_ticks(0.013, 0.087, 3); // raw step 0.0247 → 0.02, printed with 2 decimals
  CHECK(t.step == 0.02);
  CHECK(t.decimals == 2);
  CHECK(t.values == std::vector<double>{0.02, 0.04, 0.06, 0.08}); // exactly the literals
  CHECK(svg::number(t.values[2], t.decimals) == "0.06");

  t = svg::nice_ticks(0, 5.99, 10); // raw step 0.599 → 0.5
  CHECK(t.step == 0.5);
  CHECK(t.values.size() == 12);
  CHECK(t.values.back() == 5.5);

  t = svg::nice_ticks(1002, 1598, 4); // raw step 149 → 100 (fraction 1.49)
  CHECK(t.step == 100);
  CHECK(t.values.front() == 1100);
  CHECK(t.values.back() == 1500);

  t = svg::nice_ticks(0, 9.5, 1); // raw step 9.5 → 10: rounds up to the next power of ten
  CHECK(t.step == 10);
  CHECK(t.values == std::vector<double>{0});
}

TEST_CASE("nice_ticks: a tick at zero is +0, bounds that are ticks are included, degenerate input") {
  const auto t = svg::nice_ticks(-1, 1, 4);
  CHECK(t.values == std::vector<double>{-1, -0.5, 0, 0.5, 1});
  CHECK_FALSE(std::signbit(t.values[2]));
  CHECK(svg::nice_ticks(3, 3, 5).values == std::vector<double>{3});
  CHECK(svg::nice_ticks(NAN, 3, 5).values.empty());
  CHECK(svg::nice_ticks(0, INFINITY, 5).values.empty());
  CHECK(svg::nice_ticks(0, 1, 0).values == std::vector<double>{0, 1}); // count below 1 counts as 1
}

TEST_CASE("escape: the five XML special characters become entities") {
  CHECK(svg::escape("a<b & \"c\" 'd'>") == "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  CHECK(svg::escape("Fingers2a:LIHAND") == "Fingers2a:LIHAND");
  CHECK(svg::escape("&amp;") == "&amp;amp;"); // escaped once more, never left as an entity
  CHECK(svg::escape("") == "");
}

TEST_CASE("escape: well-formed UTF-8 stays, forbidden controls and stray bytes become '?'") {
  CHECK(svg::escape("x\xe2\x80\x93z") == "x\xe2\x80\x93z");         // en dash
  CHECK(svg::escape("\xf0\x9f\x98\x80") == "\xf0\x9f\x98\x80");    // a 4-byte character
  CHECK(svg::escape("tab\there\nnew") == "tab\there\nnew");
  CHECK(svg::escape(std::string("a\x01" "b\x1f", 4)) == "a?b?");
  CHECK(svg::escape(std::string("\0", 1)) == "?");
  CHECK(svg::escape("M\xfcller") == "M?ller");          // Latin-1 ü
  CHECK(svg::escape("\xc3") == "?");                    // truncated sequence
  CHECK(svg::escape("\xc0\xaf") == "??");               // overlong '/'
  CHECK(svg::escape("\xed\xa0\x80") == "???");          // a UTF-16 surrogate
  CHECK(svg::escape("\xf4\x90\x80\x80") == "????");     // above U+10FFFF
}

TEST_CASE("number: fixed decimals, no trailing zeros, no negative zero") {
  CHECK(svg::number(12.5) == "12.5");
  CHECK(svg::number(100) == "100");
  CHECK(svg::number(-0.25) == "-0.25");
  CHECK(svg::number(1.005, 2) == "1"); // 1.005 is 1.00499999... as a double
  CHECK(svg::number(2.675, 1) == "2.7");
  CHECK(svg::number(-0.001) == "0");
  CHECK(svg::number(-0.0) == "0");
  CHECK(svg::number(1234567.891, 0) == "1234568");
  CHECK(svg::number(NAN) == "0");
  CHECK(svg::number(-1e300, 2).size() == 302); // the largest magnitudes fit
}

TEST_CASE("thin_by_column keeps first, lowest, highest and last of a crowded column") {
  std::vector<svg::point> points;
  for (int i = 0; i < 100; ++i) points.push_back({i * 0.01, i == 37 ? 50.0 : i == 61 ? -20.0 : 0.0});
  const auto thin = svg::thin_by_column(points); // all in column 0
  REQUIRE(thin.size() == 4);
  CHECK(thin[0].x == points[0].x);
  CHECK(thin[1].y == 50);  // the spike, in time order
  CHECK(thin[2].y == -20);
  CHECK(thin[3].x == points[99].x);
  // Columns with four points or fewer are left alone.
  const std::vector<svg::point> sparse{{0, 1}, {0.5, 2}, {1, 3}, {1.5, 4}, {2, 5}};
  CHECK(svg::thin_by_column(sparse).size() == sparse.size());
}

TEST_CASE("thin_by_distance drops points closer than the distance, keeps both ends") {
  const std::vector<svg::point> points{{0, 0}, {0.1, 0}, {0.2, 0}, {1, 0}, {1.1, 0}};
  const auto thin = svg::thin_by_distance(points, 0.5);
  REQUIRE(thin.size() == 3);
  CHECK(thin[0].x == 0);
  CHECK(thin[1].x == 1);
  CHECK(thin[2].x == 1.1);
}

TEST_CASE("document: an SVG 1.1 root with size and viewBox, escaped text, groups closed") {
  svg::document doc(200, 100.5);
  doc.title("a < b");
  doc.begin_group("panel", "RHAND x");
  doc.rect(1, 2, 3, 4, {.class_name = "gap", .fill = "#ff0000", .opacity = 0.25});
  doc.line(0, 0, 10, 10, {.stroke = "#000", .dash = "4 2"});
  doc.circle(5, 5, 1.5, {.fill = "#00f"});
  const std::vector<svg::point> line{{0, 0}, {1.234, 5.678}};
  doc.polyline(line, {.stroke = "#000"});
  const std::vector<std::vector<svg::point>> runs{{{0, 0}, {1, 1}}, {}, {{5, 5}}};
  doc.polyline_runs(runs, {.class_name = "trace", .stroke = "#000", .round = true});
  doc.text(10, 20, "x & \"y\"", {.anchor = "middle", .rotate = -90});
  const auto s = doc.str(); // one group left open: str() closes it
  CHECK(s.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0) == 0);
  CHECK(s.find("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"200\" height=\"100.5\" "
               "viewBox=\"0 0 200 100.5\"") != std::string::npos);
  CHECK(s.find("<title>a &lt; b</title>") != std::string::npos);
  CHECK(s.find("<rect x=\"1\" y=\"2\" width=\"3\" height=\"4\" class=\"gap\" fill=\"#ff0000\" opacity=\"0.25\"/>") !=
        std::string::npos);
  CHECK(s.find("stroke-dasharray=\"4 2\"") != std::string::npos);
  CHECK(s.find("points=\"0,0 1.23,5.68\"") != std::string::npos);
  CHECK(s.find("d=\"M0,0 1,1 M5,5 5,5\"") != std::string::npos); // empty run skipped, one point a dot
  CHECK(s.find(">x &amp; &quot;y&quot;</text>") != std::string::npos);
  CHECK(s.find("transform=\"rotate(-90 10 20)\"") != std::string::npos);
  CHECK(count(s, "<g") == count(s, "</g>"));
  CHECK(s.substr(s.size() - 7) == "</svg>\n");
  CHECK(doc.str() == s); // the same document, the same bytes
}
