// SPDX-License-Identifier: MIT
// The C3D codec (examples/c3d): synthetic files built here, and the 33 real recordings of
// GAPLESS_C3D_DATA_DIR (skipped with a message when that folder is absent).
#include <doctest/doctest.h>

#include "c3d/c3d.hpp"
#include "fuzz/c3d_builder.hpp"
#include "fuzz/c3d_fuzz_check.hpp"

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace c3d = gapless::c3d;
using Index = Eigen::Index;

namespace {

const std::filesystem::path data_dir{GAPLESS_C3D_DATA_DIR};

bool have_data() { return std::filesystem::is_regular_file(data_dir / "Eb015pi.c3d"); }

#define GAPLESS_NEED_C3D_DATA()                                                                                        \
  do {                                                                                                                 \
    if (!have_data()) {                                                                                                \
      MESSAGE("skipped: the C3D recordings folder " << data_dir.string() << " is absent");                             \
      return;                                                                                                          \
    }                                                                                                                  \
  } while (false)

std::vector<std::byte> load_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(chars.size());
  std::memcpy(bytes.data(), chars.data(), chars.size());
  return bytes;
}

/// Same values bit for bit, NaN matching NaN.
template <class A, class B>
bool bitwise_equal(const A& a, const B& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Index j = 0; j < a.cols(); ++j)
    for (Index i = 0; i < a.rows(); ++i) {
      const auto x = a(i, j), y = b(i, j);
      if (std::isnan(x) && std::isnan(y)) continue;
      if (std::memcmp(&x, &y, sizeof x) != 0) return false;
    }
  return true;
}

Index count_gaps(const gapless::clip<double>& c) {
  Index n = 0;
  for (Index m = 0; m < c.markers(); ++m)
    for (Index r = 0; r < c.frames(); ++r) n += c.is_gap(r, m) ? 1 : 0;
  return n;
}

struct expected_file {
  const char* name;
  c3d::processor_type processor;
  bool float_storage;
  Index points;
  Index frames;
  double rate;
  Index analog_channels;
  double analog_rate;
  gapless::length_unit unit;
  double missing; // README 'miss', rounded to 4 decimals
};

constexpr auto intel = c3d::processor_type::intel, dec = c3d::processor_type::dec, mips = c3d::processor_type::mips;
constexpr auto mm = gapless::length_unit::millimetre, metre = gapless::length_unit::metre;

// The table of the README.md beside the recordings (GAPLESS_C3D_DATA_DIR).
const expected_file expected_files[] = {
    {"Eb015pi.c3d", intel, false, 26, 450, 50, 16, 200, mm, 0.0193},
    {"Eb015pr.c3d", intel, true, 26, 450, 50, 16, 200, mm, 0.0193},
    {"Eb015si.c3d", mips, false, 26, 450, 50, 16, 200, mm, 0.0193},
    {"Eb015sr.c3d", mips, true, 26, 450, 50, 16, 200, mm, 0.0193},
    {"Eb015vi.c3d", dec, false, 26, 450, 50, 16, 200, mm, 0.0193},
    {"Eb015vr.c3d", dec, true, 26, 450, 50, 16, 200, mm, 0.0193},
    {"TESTBPI.c3d", intel, false, 26, 450, 50, 16, 200, mm, 0.0193},
    {"TESTCPI.c3d", intel, false, 26, 450, 50, 16, 200, mm, 0.0193},
    {"TESTDPI.c3d", intel, false, 26, 450, 50, 16, 200, mm, 0.0193},
    {"sub_labels.c3d", dec, false, 114, 333, 60, 36, 1200, mm, 0.5483},
    {"golfswing.c3d", intel, true, 29, 514, 107.527, 8, 107.527, mm, 0.0},
    {"golfswing1.c3d", intel, true, 29, 513, 107.527, 8, 107.527, mm, 0.0},
    {"Walking_Hybrid_2.c3d", intel, true, 73, 541, 240, 16, 240, mm, 0.0903},
    {"Facial-Sing.c3d", intel, true, 38, 3000, 100, 0, 0, mm, 0.0326},
    {"bigparlove.c3d", intel, true, 205, 323, 200, 30, 1000, mm, 0.0272},
    {"ART-Human_hands_real_no6dof.c3d", intel, true, 61, 969, 60, 0, 0, mm, 0.0},
    {"ART-Human_2persons_integer.c3d", intel, false, 126, 972, 60, 0, 0, mm, 0.0},
    {"codamotion_gaitwands_20150204.c3d", intel, true, 23, 2001, 200, 48, 1000, mm, 0.2742},
    {"test1.c3d", intel, true, 40, 721, 128, 0, 0, metre, 0.0},
    {"Sample_Jump2.c3d", intel, true, 51, 264, 120, 16, 600, mm, 0.0},
    {"mocap36.c3d", intel, true, 36, 1380, 100, 0, 0, mm, 0.1659},
    {"shd01.c3d", intel, true, 27, 237, 250, 6, 1000, mm, 0.0},
    {"FunctionalLHip.c3d", dec, true, 74, 1577, 120, 36, 1080, mm, 0.5135},
    {"PiG_Motion-FlatFoot-Full.c3d", intel, true, 193, 315, 100, 38, 1000, mm, 0.0995},
    {"Vicon.c3d", intel, true, 51, 580, 100, 38, 2000, mm, 0.0103},
    {"Qualisys.c3d", intel, true, 55, 340, 200, 69, 2000, mm, 0.0},
    {"BTS.c3d", intel, true, 22, 675, 100, 44, 1000, mm, 0.5159},
    {"kinematics_basket_sprint.c3d", intel, true, 26, 3678, 120, 0, 0, metre, 0.3876},
    {"kinematics_racing_propulsion.c3d", intel, true, 41, 700, 69.993, 0, 0, metre, 0.2224},
    {"kinematics_tennis_serve.c3d", intel, true, 39, 1092, 50, 0, 0, metre, 0.0},
    {"kinematics_tennis_serve_nan.c3d", intel, true, 39, 1092, 50, 0, 0, metre, 0.0034},
    {"walking2.c3d", intel, true, 44, 1249, 250, 12, 2000, mm, 0.5016},
    {"M1_02_v2_gest1_sample0.c3d", intel, true, 83, 388, 120, 0, 0, mm, 0.0},
};

/// A small recording built in memory: 3 markers, `frames` frames, a few gaps, residuals,
/// camera masks, two analog channels at 4 samples per frame, one event.
c3d::recording synthetic_recording(Index frames, long first_frame, gapless::length_unit unit) {
  gapless::clip<double> points({"LFIN", "RFIN", "CLAV"}, frames, {120.0, first_frame});
  c3d::recording rec;
  rec.units = unit;
  rec.point_scale = -0.25f;
  rec.residuals.resize(frames, 3);
  rec.camera_masks.resize(frames, 3);
  for (Index r = 0; r < frames; ++r)
    for (Index m = 0; m < 3; ++m) {
      // Values a metre file stores exactly after the mm -> m -> mm trip (multiples of 1/8 mm
      // are not, so use values that are floats in metres).
      const float x = float(r % 1000) * 0.001f + float(m), y = -0.5f * float(m + 1), z = 1.25f + float(r % 7) * 0.01f;
      const double k = gapless::millimetres_per(unit);
      points.set_position(r, m, {double(x) * k, double(y) * k, double(z) * k});
      rec.residuals(r, m) = float((r + m) % 200) * 0.25f;
      rec.camera_masks(r, m) = static_cast<std::uint8_t>((r * 3 + m) % 128);
    }
  for (Index r = 5; r < std::min<Index>(frames, 9); ++r) {
    points.set_gap(r, 1);
    rec.residuals(r, 1) = -1.0f;
    rec.camera_masks(r, 1) = 0;
  }
  rec.points = std::move(points);
  rec.labels = {"LFIN", "RFIN", "CLAV"};
  rec.descriptions = {"left finger", "right finger", "clavicle"};
  rec.analog_per_frame = 4;
  rec.analog.resize(frames * 4, 2);
  for (Index i = 0; i < rec.analog.rows(); ++i) {
    rec.analog(i, 0) = float(i % 4096) - 2048.0f;
    rec.analog(i, 1) = 0.5f * float(i % 17);
  }
  rec.events = {{"RHS", 0.5f, true}, {"LTO", 1.25f, false}};
  return rec;
}

void check_same_recording(const c3d::recording& a, const c3d::recording& b) {
  CHECK(a.points.marker_names() == b.points.marker_names());
  CHECK(a.points.time() == b.points.time());
  CHECK(bitwise_equal(a.points.data(), b.points.data()));
  CHECK(bitwise_equal(a.residuals, b.residuals));
  CHECK(a.camera_masks == b.camera_masks);
  CHECK(bitwise_equal(a.analog, b.analog));
  CHECK(a.analog_per_frame == b.analog_per_frame);
  CHECK(a.labels == b.labels);
  CHECK(a.descriptions == b.descriptions);
  CHECK(a.units == b.units);
  CHECK(a.events == b.events);
  CHECK(a.max_interpolation_gap == b.max_interpolation_gap);
}

} // namespace

// --- without the recordings ------------------------------------------------------------------

TEST_CASE("c3d: parameter values convert between their stored and decoded forms") {
  const auto words = c3d::parameter::from_integers("POINT", "DATA_START", {188, -1, 2}, {3});
  CHECK(words.data.size() == 6);
  CHECK(words.as_integers() == std::vector<std::int32_t>{188, -1, 2});
  CHECK(words.as_unsigned() == std::vector<std::uint32_t>{188, 65535, 2}); // counts are unsigned words
  CHECK(words.as_floats() == std::vector<float>{188.0f, -1.0f, 2.0f});

  const auto reals = c3d::parameter::from_floats("ANALOG", "OFFSET", {-2.75f, 3.0f}, {2});
  CHECK(reals.as_floats() == std::vector<float>{-2.75f, 3.0f});
  CHECK(reals.as_integers() == std::vector<std::int32_t>{-2, 3});

  const auto text = c3d::parameter::from_strings("POINT", "LABELS", {"LFIN", "RFIN2", ""});
  CHECK(text.dimensions == std::vector<int>{5, 3});
  CHECK(text.as_strings() == std::vector<std::string>{"LFIN", "RFIN2", ""});
  CHECK(text.as_integers().size() == 15);

  CHECK_THROWS_AS(c3d::parameter::from_integers("POINT", "USED", {1, 2}, {}), gapless::invalid_argument);
  CHECK_THROWS_AS(c3d::parameter::from_strings("POINT", "LABELS", std::vector<std::string>(256, "A")),
                  gapless::invalid_argument);
}

TEST_CASE("c3d: a synthetic recording survives write -> read, in mm and in metres") {
  for (auto unit : {gapless::length_unit::millimetre, gapless::length_unit::metre, gapless::length_unit::centimetre}) {
    CAPTURE(to_string(unit));
    const auto rec = synthetic_recording(40, 7, unit);
    const auto bytes = c3d::write(rec);
    CHECK(bytes.size() % 512 == 0);
    const auto back = c3d::read(bytes, "synthetic");
    CHECK(back.processor == c3d::processor_type::intel);
    CHECK(back.float_storage());
    CHECK(back.point_scale == -0.25f);
    CHECK(back.warnings.empty());
    check_same_recording(rec, back);
    CHECK(back.find_parameter("POINT", "UNITS")->as_string() == to_string(unit));
    CHECK(back.find_parameter("POINT", "USED")->as_unsigned() == std::vector<std::uint32_t>{3});
    CHECK(back.find_parameter("ANALOG", "USED")->as_unsigned() == std::vector<std::uint32_t>{2});
    CHECK(back.find_parameter("ANALOG", "RATE")->as_floats() == std::vector<float>{480.0f});
    CHECK(back.analog_rate() == doctest::Approx(480.0));
    // Writing what was read gives the same bytes.
    CHECK(c3d::write(back) == bytes);
  }
}

TEST_CASE("c3d: EVENT group events survive write -> read, and the file holds them as Nexus writes them") {
  auto rec = synthetic_recording(300, 1, gapless::length_unit::millimetre);
  CHECK(c3d::events_of(rec).empty());
  const std::vector<c3d::trial_event> events = {
      {"General", "cat", "sign 1 of 2", "", 0.0},
      {"Left", "Foot Strike", "", "Subject", 1.5},
      {"General", "Transition start", "a longer description, past four characters", "", 75.25}, // past a minute
  };
  c3d::set_events(rec, events);
  const auto back = c3d::read(c3d::write(rec), "events");
  const auto read_back = c3d::events_of(back);
  REQUIRE(read_back.size() == 3);
  for (std::size_t e = 0; e < 3; ++e) {
    CAPTURE(e);
    CHECK(read_back[e].context == events[e].context);
    CHECK(read_back[e].label == events[e].label);
    CHECK(read_back[e].description == events[e].description);
    CHECK(read_back[e].subject == events[e].subject);
    CHECK(read_back[e].seconds == doctest::Approx(events[e].seconds).epsilon(1e-7));
  }
  // TIMES is (2, USED): whole minutes, then the seconds within the minute.
  const auto* times = back.find_parameter("EVENT", "TIMES");
  REQUIRE(times != nullptr);
  CHECK(times->dimensions == std::vector<int>{2, 3});
  CHECK(times->as_floats() == std::vector<float>{0, 0, 0, 1.5f, 1, 15.25f});
  CHECK(back.find_parameter("EVENT", "USED")->as_unsigned() == std::vector<std::uint32_t>{3});
  CHECK(back.events == rec.events); // the header's table is another thing, left alone
  // Frame 1 is 0 s.
  CHECK(c3d::frame_of_event(0.0, 120) == 1);
  CHECK(c3d::frame_of_event(1.5, 120) == 181);
  CHECK(c3d::seconds_of_frame(181, 120) == doctest::Approx(1.5));
  // Setting fewer events shortens every list; none leaves USED = 0.
  c3d::set_events(rec, {events[1]});
  CHECK(c3d::events_of(c3d::read(c3d::write(rec), "one")) == std::vector<c3d::trial_event>{events[1]});
  c3d::set_events(rec, {});
  CHECK(c3d::events_of(c3d::read(c3d::write(rec), "none")).empty());
  CHECK_THROWS_WITH_AS(c3d::set_events(rec, {{"General", "x", "", "", -1.0}}),
                       doctest::Contains("expected a finite time ≥ 0 (frame 1 is 0 s)"), gapless::invalid_argument);
  // A file that says more events than it lists is an error naming the parameter.
  c3d::set_events(rec, events);
  c3d::set_parameter(rec, c3d::parameter::from_integers("EVENT", "USED", {5}, {}));
  CHECK_THROWS_WITH_AS(c3d::events_of(rec), doctest::Contains("EVENT:TIMES holds 6 values but EVENT:USED is 5"),
                       gapless::invalid_argument);
}

TEST_CASE("c3d: cut keeps the frames asked for, their analog samples and the events among them") {
  auto rec = synthetic_recording(300, 11, gapless::length_unit::millimetre); // frames 11..310 at 120 Hz
  const double rate = 120;
  c3d::set_events(rec, {{"General", "early", "", "", c3d::seconds_of_frame(20, rate)},
                        {"General", "inside", "", "", c3d::seconds_of_frame(150, rate)},
                        {"General", "late", "", "", c3d::seconds_of_frame(300, rate)}});
  rec.events = {{"A", float(100.0 / rate), true}, {"B", float(250.0 / rate), true}}; // frames 111 and 261
  c3d::cut_report report;
  const auto out = c3d::cut(rec, 100, 200, &report); // rows 100..199: frames 111..210
  CHECK(report.first_frame == 111);
  CHECK(report.last_frame == 210);
  CHECK(report.frames_before == 300);
  CHECK(report.events_kept == 1);
  CHECK(report.events_dropped == 2);
  CHECK(report.header_events_kept == 1);
  CHECK(report.header_events_dropped == 1);
  CHECK(out.points.first_frame() == 111);
  CHECK(out.points.frames() == 100);
  CHECK(bitwise_equal(out.points.data(), rec.points.sub_clip(100, 200).data()));
  CHECK(bitwise_equal(out.residuals, Eigen::MatrixXf(rec.residuals.middleRows(100, 100))));
  CHECK(out.camera_masks == rec.camera_masks.middleRows(100, 100));
  CHECK(bitwise_equal(out.analog, Eigen::MatrixXf(rec.analog.middleRows(400, 400))));
  // The EVENT group's time stays (frame 1 is 0 s); the header's moves with the first frame.
  const auto back = c3d::read(c3d::write(out), "cut");
  const auto kept = c3d::events_of(back);
  REQUIRE(kept.size() == 1);
  CHECK(kept[0].label == "inside");
  CHECK(c3d::frame_of_event(kept[0].seconds, rate) == 150);
  REQUIRE(back.events.size() == 1);
  CHECK(back.events[0].label == "A");
  CHECK(back.points.first_frame() + std::lround(double(back.events[0].time_seconds) * rate) == 111);
  CHECK(back.points.first_frame() == 111);
  CHECK_THROWS_AS(c3d::cut(rec, 10, 10), gapless::invalid_argument);
  CHECK_THROWS_AS(c3d::cut(rec, 0, 301), gapless::invalid_argument);
}

TEST_CASE("c3d: more than 65535 frames go through TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD") {
  const Index frames = 70000;
  auto rec = synthetic_recording(frames, 3, gapless::length_unit::millimetre);
  const auto bytes = c3d::write(rec);
  const auto back = c3d::read(bytes, "long");
  REQUIRE(back.points.frames() == frames);
  CHECK(back.points.first_frame() == 3);
  check_same_recording(rec, back);
  const auto* start = back.find_parameter("TRIAL", "ACTUAL_START_FIELD");
  const auto* end = back.find_parameter("TRIAL", "ACTUAL_END_FIELD");
  REQUIRE(start);
  REQUIRE(end);
  CHECK(start->as_unsigned() == std::vector<std::uint32_t>{3, 0});
  const std::uint32_t last = 3 + 70000 - 1;
  CHECK(end->as_unsigned() == std::vector<std::uint32_t>{last & 0xffffu, last >> 16});
  // The header's 16-bit frame words cannot hold the range; they are capped.
  CHECK((std::to_integer<unsigned>(bytes[8]) | (std::to_integer<unsigned>(bytes[9]) << 8)) == 65535u);
  CHECK(back.find_parameter("POINT", "FRAMES")->as_floats() == std::vector<float>{70000.0f});

  // A first frame beyond 65535 too.
  auto late = synthetic_recording(10, 100000, gapless::length_unit::millimetre);
  const auto late_back = c3d::read(c3d::write(late), "late");
  CHECK(late_back.points.first_frame() == 100000);
  CHECK(late_back.points.frames() == 10);
}

TEST_CASE("c3d: the writer marks filled gaps as processed and gaps as residual -1") {
  auto rec = synthetic_recording(20, 1, gapless::length_unit::millimetre);
  REQUIRE(rec.points.is_gap(6, 1));
  rec.points.set_position(6, 1, {10.0, 20.0, 30.0}); // a filled gap: residual still -1
  rec.points.set_gap(0, 0);                          // a new gap: residual still >= 0
  const auto back = c3d::read(c3d::write(rec), "filled");
  CHECK_FALSE(back.points.is_gap(6, 1));
  CHECK(back.points.position(6, 1) == Eigen::Vector3d(10.0, 20.0, 30.0));
  CHECK(back.residuals(6, 1) == 0.0f);
  CHECK(back.camera_masks(6, 1) == 0);
  CHECK(back.points.is_gap(0, 0));
  CHECK(back.residuals(0, 0) == -1.0f);
  CHECK(back.points.is_gap(5, 1));

  // Without residuals and masks every valid sample is written as processed.
  rec.residuals.resize(0, 0);
  rec.camera_masks.resize(0, 0);
  const auto bare = c3d::read(c3d::write(rec), "bare");
  CHECK(bare.residuals(3, 2) == 0.0f);
  CHECK(bare.camera_masks(3, 2) == 0);
  CHECK(bitwise_equal(bare.points.data(), rec.points.data()));
}

TEST_CASE("c3d: renamed and removed markers rewrite the labels") {
  auto rec = synthetic_recording(12, 1, gapless::length_unit::millimetre);
  rec.points.rename_marker(2, "STRN");
  const auto back = c3d::read(c3d::write(rec), "renamed");
  CHECK(back.labels == std::vector<std::string>{"LFIN", "RFIN", "STRN"});
  CHECK(back.descriptions == rec.descriptions);

  // Duplicate labels as stored are kept when the clip still carries the names made from them.
  rec = synthetic_recording(12, 1, gapless::length_unit::millimetre);
  rec.labels = {"LFIN", "LFIN", ""};
  rec.points.rename_marker(1, "LFIN_2");
  rec.points.rename_marker(2, "POINT3");
  const auto dup = c3d::read(c3d::write(rec), "duplicates");
  CHECK(dup.labels == std::vector<std::string>{"LFIN", "LFIN", ""});
  CHECK(dup.points.marker_names() == std::vector<std::string>{"LFIN", "LFIN_2", "POINT3"});
  CHECK(dup.warnings.size() == 2);

  rec = synthetic_recording(12, 1, gapless::length_unit::millimetre);
  const std::vector<std::string> keep{"CLAV", "LFIN"};
  rec.points = rec.points.select_markers(keep);
  CHECK_THROWS_WITH_AS(c3d::write(rec), doctest::Contains("residuals are 12 x 3"), gapless::invalid_argument);
  rec.residuals.resize(0, 0);
  rec.camera_masks.resize(0, 0);
  const auto fewer = c3d::read(c3d::write(rec), "fewer");
  CHECK(fewer.labels == keep);
  CHECK(fewer.descriptions.size() == 2);
  CHECK(fewer.find_parameter("POINT", "USED")->as_unsigned() == std::vector<std::uint32_t>{2});
}

TEST_CASE("c3d: more than 255 points use LABELS2") {
  std::vector<std::string> names;
  for (int i = 0; i < 300; ++i) names.push_back(std::string(1, 'M').append(std::to_string(i)));
  gapless::clip<double> points(names, Index(3), {100.0, 1});
  points.data().setConstant(1.5);
  c3d::recording rec;
  rec.points = points;
  const auto back = c3d::read(c3d::write(rec), "many");
  CHECK(back.points.marker_names() == names);
  CHECK(back.find_parameter("POINT", "LABELS")->as_strings().size() == 255);
  CHECK(back.find_parameter("POINT", "LABELS2")->as_strings().size() == 45);
}

TEST_CASE("c3d: analog_in_units applies OFFSET, SCALE and GEN_SCALE") {
  auto rec = synthetic_recording(4, 1, gapless::length_unit::millimetre);
  rec.groups.push_back({1, "ANALOG", "", false});
  auto add = [&](c3d::parameter p) {
    p.group_id = 1;
    rec.parameters.push_back(std::move(p));
  };
  add(c3d::parameter::from_integers("ANALOG", "OFFSET", {100, -4}, {2}));
  add(c3d::parameter::from_floats("ANALOG", "SCALE", {0.5f, 2.0f}, {2}));
  add(c3d::parameter::from_floats("ANALOG", "GEN_SCALE", {3.0f}, {}));
  const auto units = c3d::analog_in_units(rec);
  REQUIRE(units.rows() == rec.analog.rows());
  for (Index i = 0; i < units.rows(); ++i) {
    CHECK(units(i, 0) == doctest::Approx((double(rec.analog(i, 0)) - 100.0) * 1.5));
    CHECK(units(i, 1) == doctest::Approx((double(rec.analog(i, 1)) + 4.0) * 6.0));
  }
}

TEST_CASE("c3d: errors name the input and the byte offset") {
  std::vector<std::byte> tiny(100);
  try {
    (void)c3d::read(tiny, "tiny.c3d");
    FAIL("a 100-byte input was accepted");
  } catch (const c3d::format_error& e) {
    CHECK(std::string(e.what()).find("tiny.c3d") != std::string::npos);
    CHECK(std::string(e.what()).find("byte 0") != std::string::npos);
    CHECK(e.file() == "tiny.c3d");
    CHECK(e.offset() == 0);
  }
  auto bytes = c3d::write(synthetic_recording(30, 1, gapless::length_unit::millimetre));
  bytes[512 + 3] = std::byte{99}; // processor type
  CHECK_THROWS_WITH_AS(c3d::read(bytes, "proc.c3d"), doctest::Contains("proc.c3d: byte 515: processor type"),
                       c3d::format_error);
  bytes[512 + 3] = std::byte{84};
  bytes.resize(bytes.size() - 1024); // cut into the data
  CHECK_THROWS_WITH_AS(c3d::read(bytes, "cut.c3d"), doctest::Contains("past the end of the file"), c3d::format_error);
  CHECK_THROWS_AS(c3d::read(std::filesystem::path("no such dir") / "none.c3d"), std::filesystem::filesystem_error);
}

namespace {
/// A minimal Intel integer-storage file written byte by byte: one point "A", two frames, one
/// analog channel; POINT:SCALE 0.5. Frame 1: words (2, -4, 6), residual word 0x030A, analog
/// word 40000; frame 2: zero coordinates with a non-negative residual word (a gap), analog 1.
std::vector<std::byte> integer_file(const char* analog_format) {
  std::vector<std::uint8_t> b(3 * 512, 0);
  auto u16 = [&](std::size_t at, unsigned v) {
    b[at] = std::uint8_t(v & 0xffu);
    b[at + 1] = std::uint8_t(v >> 8);
  };
  auto f32 = [&](std::size_t at, float f) {
    const auto v = std::bit_cast<std::uint32_t>(f);
    for (std::size_t k = 0; k < 4; ++k) b[at + k] = std::uint8_t((v >> (8 * k)) & 0xffu);
  };
  b[0] = 2;
  b[1] = 0x50;
  u16(2, 1);  // points
  u16(4, 1);  // analog words per frame
  u16(6, 1);  // first frame
  u16(8, 2);  // last frame
  f32(12, 0.5f);
  u16(16, 3); // data block
  u16(18, 1); // analog samples per frame
  f32(20, 10.0f);
  b[512] = 1;
  b[513] = 0x50;
  b[514] = 1;
  b[515] = 84;
  std::size_t p = 516;
  auto entry = [&](const std::string& name, int id, const std::vector<std::uint8_t>& body) {
    b[p] = std::uint8_t(name.size());
    b[p + 1] = static_cast<std::uint8_t>(static_cast<std::int8_t>(id));
    for (std::size_t k = 0; k < name.size(); ++k) b[p + 2 + k] = std::uint8_t(name[k]);
    const std::size_t q = p + 2 + name.size();
    u16(q, unsigned(2 + body.size()));
    for (std::size_t k = 0; k < body.size(); ++k) b[q + 2 + k] = body[k];
    p = q + 2 + body.size();
  };
  auto word = [](unsigned v) { return std::vector<std::uint8_t>{2, 0, std::uint8_t(v & 0xffu), std::uint8_t(v >> 8), 0}; };
  auto real = [](float f) {
    const auto v = std::bit_cast<std::uint32_t>(f);
    return std::vector<std::uint8_t>{4, 0, std::uint8_t(v & 0xffu), std::uint8_t((v >> 8) & 0xffu),
                                     std::uint8_t((v >> 16) & 0xffu), std::uint8_t(v >> 24), 0};
  };
  auto text = [](const std::string& s) {
    std::vector<std::uint8_t> v{0xff, 1, std::uint8_t(s.size())};
    v.insert(v.end(), s.begin(), s.end());
    v.push_back(0);
    return v;
  };
  entry("POINT", -1, {0});
  entry("USED", 1, word(1));
  entry("SCALE", 1, real(0.5f));
  entry("RATE", 1, real(10.0f));
  entry("DATA_START", 1, word(3));
  entry("FRAMES", 1, word(2));
  entry("LABELS", 1, {0xff, 2, 4, 1, 'A', ' ', ' ', ' ', 0});
  entry("ANALOG", -2, {0});
  entry("USED", 2, word(1));
  entry("RATE", 2, real(10.0f));
  entry("FORMAT", 2, text(analog_format));
  const std::size_t d = 1024;
  u16(d, 2);
  u16(d + 2, unsigned(std::uint16_t(-4)));
  u16(d + 4, 6);
  u16(d + 6, 0x030a);
  u16(d + 8, 40000);
  u16(d + 18, 1);
  std::vector<std::byte> out(b.size());
  std::memcpy(out.data(), b.data(), b.size());
  return out;
}
} // namespace

TEST_CASE("c3d: integer storage: scaled words, residual byte and camera mask, zero gaps, unsigned analog") {
  for (const char* format : {"SIGNED", "UNSIGNED"}) {
    CAPTURE(std::string(format));
    const auto rec = c3d::read(integer_file(format), "integer.c3d");
    CHECK_FALSE(rec.float_storage());
    REQUIRE(rec.points.frames() == 2);
    REQUIRE(rec.points.markers() == 1);
    CHECK(rec.points.marker_name(0) == "A");
    CHECK(rec.points.rate() == 10.0);
    CHECK(rec.points.position(0, 0) == Eigen::Vector3d(1.0, -2.0, 3.0));
    CHECK(rec.residuals(0, 0) == 5.0f); // residual byte 10 x POINT:SCALE 0.5
    CHECK(rec.camera_masks(0, 0) == 3);
    CHECK(rec.points.is_gap(1, 0)); // zeros with a non-negative residual word
    CHECK(rec.residuals(1, 0) == -1.0f);
    REQUIRE(rec.analog.rows() == 2);
    CHECK(rec.analog(0, 0) == (std::string(format) == "UNSIGNED" ? 40000.0f : -25536.0f));
    CHECK(rec.analog(1, 0) == 1.0f);
    // Written as floats, read back the same; the scale keeps its magnitude, the sign says float.
    const auto back = c3d::read(c3d::write(rec), "integer-as-float.c3d");
    check_same_recording(rec, back);
    CHECK(back.point_scale == -0.5f);
  }
}

// --- the real recordings ---------------------------------------------------------------------

TEST_CASE("c3d: every recording reads with the README's points, frames, rate, analog, unit and gaps") {
  GAPLESS_NEED_C3D_DATA();
  for (const auto& e : expected_files) {
    const std::string file = e.name;
    CAPTURE(file);
    const auto rec = c3d::read(data_dir / e.name);
    CHECK(rec.processor == e.processor);
    CHECK(rec.float_storage() == e.float_storage);
    CHECK(rec.points.markers() == e.points);
    CHECK(rec.points.frames() == e.frames);
    CHECK(rec.points.rate() == doctest::Approx(e.rate).epsilon(1e-5));
    CHECK(rec.analog.cols() == e.analog_channels);
    if (e.analog_channels > 0) {
      CHECK(rec.analog_rate() == doctest::Approx(e.analog_rate).epsilon(1e-5));
      CHECK(rec.analog.rows() == e.frames * rec.analog_per_frame);
    }
    CHECK(rec.units == e.unit);
    CHECK(rec.labels.size() == std::size_t(e.points));
    CHECK(rec.residuals.rows() == e.frames);
    CHECK(rec.residuals.cols() == e.points);
    const double missing = double(count_gaps(rec.points)) / double(e.points * e.frames);
    CHECK(std::fabs(missing - e.missing) <= 0.00005 + 1e-12);
    // Residuals are negative exactly at the gaps.
    bool consistent = true;
    for (Index m = 0; m < rec.points.markers(); ++m)
      for (Index r = 0; r < rec.points.frames(); ++r) consistent &= rec.points.is_gap(r, m) == (rec.residuals(r, m) < 0);
    CHECK(consistent);
  }
}

TEST_CASE("c3d: the six Eb015 encodings decode to the same trial") {
  GAPLESS_NEED_C3D_DATA();
  const auto pr = c3d::read(data_dir / "Eb015pr.c3d");
  for (const std::string name : {"Eb015sr.c3d", "Eb015vr.c3d"}) {
    CAPTURE(name);
    const auto other = c3d::read(data_dir / name);
    CHECK(bitwise_equal(other.points.data(), pr.points.data())); // float variants: exactly
    CHECK(bitwise_equal(other.residuals, pr.residuals));
    CHECK(other.camera_masks == pr.camera_masks);
    CHECK(bitwise_equal(other.analog, pr.analog));
    CHECK(other.labels == pr.labels);
    CHECK(other.events == pr.events);
  }
  const auto pi = c3d::read(data_dir / "Eb015pi.c3d");
  for (const std::string name : {"Eb015pi.c3d", "Eb015si.c3d", "Eb015vi.c3d", "TESTBPI.c3d", "TESTCPI.c3d", "TESTDPI.c3d"}) {
    CAPTURE(name);
    const auto other = c3d::read(data_dir / name);
    CHECK(bitwise_equal(other.points.data(), pi.points.data())); // integer variants: the same int16 words
    CHECK(bitwise_equal(other.residuals, pr.residuals));
    CHECK(other.camera_masks == pr.camera_masks);
    CHECK(other.labels == pr.labels);
    // Integer vs float storage: same gaps, coordinates within 1e-4 mm.
    double worst = 0;
    bool same_gaps = true;
    for (Index m = 0; m < pr.points.markers(); ++m)
      for (Index r = 0; r < pr.points.frames(); ++r) {
        same_gaps &= other.points.is_gap(r, m) == pr.points.is_gap(r, m);
        if (!pr.points.is_gap(r, m)) worst = std::max(worst, (other.points.position(r, m) - pr.points.position(r, m)).cwiseAbs().maxCoeff());
      }
    CHECK(same_gaps);
    CHECK(worst <= 1e-4);
    // The analog words are the same integers in both storages.
    CHECK(bitwise_equal(other.analog, pr.analog));
  }
  CHECK(pi.events.size() == 3);
}

TEST_CASE("c3d: quirks of particular recordings") {
  GAPLESS_NEED_C3D_DATA();
  SUBCASE("golfswing: POINT:DATA_START and POINT:FRAMES are wrong, the header is right") {
    const auto rec = c3d::read(data_dir / "golfswing.c3d");
    CHECK(rec.find_parameter("POINT", "DATA_START")->as_unsigned().front() == 0);
    CHECK(rec.points.frames() == 514);
    CHECK(rec.descriptions == std::vector<std::string>(29, ""));
    CHECK(rec.points.marker_name(0).rfind("Channel", 0) == 0);
    bool warned = false;
    for (const auto& w : rec.warnings) warned |= w.find("POINT:DATA_START") != std::string::npos;
    CHECK(warned);
    const auto one = c3d::read(data_dir / "golfswing1.c3d");
    CHECK(one.find_parameter("POINT", "DATA_START")->as_unsigned().front() == 1);
    CHECK(one.points.first_frame() == 2);
  }
  SUBCASE("bigparlove: DATA_START 188 and a duplicate PROCESSING group") {
    const auto rec = c3d::read(data_dir / "bigparlove.c3d");
    CHECK(rec.find_parameter("POINT", "DATA_START")->as_unsigned().front() == 188);
    int processing = 0;
    for (const auto& g : rec.groups) processing += g.name == "PROCESSING" ? 1 : 0;
    CHECK(processing == 2);
    CHECK(rec.parameters.size() > 1000); // every parameter kept, repeats included
  }
  SUBCASE("mocap36: LABELS lacks its description-length byte; DESCRIPTIONS still follows") {
    const auto rec = c3d::read(data_dir / "mocap36.c3d");
    CHECK(rec.find_parameter("POINT", "LABELS")->description.empty());
    CHECK(rec.find_parameter("POINT", "DESCRIPTIONS") != nullptr);
    for (const auto& l : rec.labels) CHECK_FALSE(l.empty());
    CHECK(rec.warnings.size() == 1);
    CHECK(rec.find_parameter("ANALOG", "USED") == nullptr);
  }
  SUBCASE("Walking_Hybrid_2: a repeated label set, gaps as zeros with residual 65535") {
    const auto rec = c3d::read(data_dir / "Walking_Hybrid_2.c3d");
    CHECK(rec.labels[24] == "R_ASIS");
    CHECK(rec.labels[48] == "R_ASIS");
    CHECK(rec.points.marker_name(24) == "R_ASIS_2");
    CHECK(rec.points.marker_name(48) == "R_ASIS_3");
    CHECK(rec.warnings.size() >= 40);
    // The stored word of the zero samples is 65535.0, which is not negative: they are gaps by their zeros.
    CHECK(count_gaps(rec.points) > 0);
  }
  SUBCASE("Sample_Jump2 and sub_labels: names made unique") {
    const auto jump = c3d::read(data_dir / "Sample_Jump2.c3d");
    CHECK(jump.points.find_marker("VMID_3").has_value());
    const auto sub = c3d::read(data_dir / "sub_labels.c3d");
    CHECK(sub.points.markers() == 114);
  }
  SUBCASE("Facial-Sing: no ANALOG group") {
    const auto rec = c3d::read(data_dir / "Facial-Sing.c3d");
    CHECK(rec.analog.cols() == 0);
    for (const auto& g : rec.groups) CHECK(g.name != "ANALOG");
  }
  SUBCASE("test1: metres in the file, millimetres in the clip") {
    const auto bytes = load_bytes(data_dir / "test1.c3d");
    const auto rec = c3d::read(bytes, "test1.c3d");
    CHECK(rec.units == gapless::length_unit::metre);
    const unsigned block = std::to_integer<unsigned>(bytes[16]) | (std::to_integer<unsigned>(bytes[17]) << 8);
    float x;
    std::memcpy(&x, bytes.data() + (block - 1) * 512, 4); // the file is Intel: read the raw float
    REQUIRE_FALSE(rec.points.is_gap(0, 0));
    CHECK(rec.points.data()(0, 0) == double(x) * 1000.0);
    CHECK(std::fabs(rec.points.data()(0, 0)) > 10.0); // millimetres, not metres
  }
  SUBCASE("kinematics_tennis_serve_nan: NaN gaps on RSHO, all else equal to the complete trial") {
    const auto full = c3d::read(data_dir / "kinematics_tennis_serve.c3d");
    const auto nan = c3d::read(data_dir / "kinematics_tennis_serve_nan.c3d");
    Index rsho = -1;
    for (Index m = 0; m < nan.points.markers(); ++m)
      if (nan.points.marker_name(m).ends_with(":RSHO") || nan.points.marker_name(m) == "RSHO") rsho = m;
    REQUIRE(rsho >= 0);
    Index gaps = 0;
    bool others_equal = true;
    for (Index m = 0; m < nan.points.markers(); ++m)
      for (Index r = 0; r < nan.points.frames(); ++r) {
        if (nan.points.is_gap(r, m)) {
          gaps += m == rsho ? 1 : 1000000;
          continue;
        }
        others_equal &= nan.points.position(r, m) == full.points.position(r, m);
      }
    CHECK(gaps == 145);
    CHECK(others_equal);
  }
}

TEST_CASE("c3d: every recording survives read -> write -> read without loss") {
  GAPLESS_NEED_C3D_DATA();
  for (const auto& e : expected_files) {
    const std::string file = e.name;
    CAPTURE(file);
    const auto original = c3d::read(data_dir / e.name);
    const auto bytes = c3d::write(original);
    const auto back = c3d::read(bytes, "round trip");
    check_same_recording(original, back);
    CHECK(back.groups == original.groups);
    // The writer updates exactly these parameters; every other one comes back unchanged.
    REQUIRE(back.parameters.size() == original.parameters.size());
    for (std::size_t i = 0; i < original.parameters.size(); ++i) {
      const auto& a = original.parameters[i];
      const auto& b = back.parameters[i];
      CAPTURE(a.group + ":" + a.name);
      CHECK(a.name == b.name);
      if (a.group == "POINT" && (a.name == "SCALE" || a.name == "DATA_START" || a.name == "FRAMES")) continue;
      CHECK(a == b);
    }
    CHECK(back.find_parameter("POINT", "SCALE")->as_floats().front() == -std::fabs(original.point_scale));
    CHECK(back.find_parameter("POINT", "FRAMES")->as_unsigned().front() == std::uint32_t(e.frames));
    // Writing what was read from our own output gives the same bytes.
    CHECK(c3d::write(back) == bytes);
  }
}

TEST_CASE("c3d: truncated and corrupted recordings give format_error or a recording, never a crash") {
  GAPLESS_NEED_C3D_DATA();
  const auto started = std::chrono::steady_clock::now();
  std::mt19937 rng(20240611);
  int errors = 0, reads = 0;
  auto attempt = [&](std::span<const std::byte> bytes, const std::string& what) {
    try {
      const auto rec = c3d::read(bytes, what);
      ++reads;
      try {
        (void)c3d::write(rec);
      } catch (const gapless::invalid_argument&) {
        // a corrupt parameter may not fit the format's limits; the writer says so
      }
    } catch (const c3d::format_error& e) {
      ++errors;
      CHECK(std::string(e.what()).find(what) == 0);
    }
  };
  for (const std::string name : {"Eb015si.c3d", "Eb015vr.c3d", "Sample_Jump2.c3d", "mocap36.c3d"}) {
    CAPTURE(name);
    const auto bytes = load_bytes(data_dir / name);
    const std::size_t size = bytes.size();
    const auto clean = c3d::read(bytes, name);
    const std::size_t data_start = std::size_t(clean.find_parameter("POINT", "DATA_START")->as_unsigned().front() - 1) * 512;
    const std::size_t data_end =
        data_start + std::size_t(clean.points.frames()) *
                         (4 * std::size_t(clean.points.markers()) + std::size_t(clean.analog.size() / std::max<Index>(1, clean.points.frames()))) *
                         (clean.float_storage() ? 4 : 2);
    // Truncations: inside the header, the parameters, at the data start and across the data.
    std::vector<std::size_t> cuts{0, 1, 2, 100, 511, 512, 513, 515, 516, 520, 600};
    for (int i = 1; i <= 12; ++i) cuts.push_back(512 + (data_start - 512) * std::size_t(i) / 13);
    for (int i = 0; i <= 25; ++i) cuts.push_back(data_start + (size - data_start) * std::size_t(i) / 26);
    cuts.push_back(size - 1);
    for (std::size_t cut : cuts) {
      CAPTURE(cut);
      const std::span<const std::byte> part(bytes.data(), std::min(cut, size));
      attempt(part, name + " cut at " + std::to_string(cut));
      if (cut < data_end) CHECK_THROWS_AS(c3d::read(part, "cut"), c3d::format_error);
    }
    // Single-byte changes: half in the header and parameters, half anywhere.
    for (int i = 0; i < 50; ++i) {
      auto copy = bytes;
      const std::size_t at = i % 2 == 0 ? rng() % data_start : rng() % size;
      copy[at] = std::byte(static_cast<unsigned char>(rng() % 256));
      attempt(copy, name + " byte " + std::to_string(at) + " changed");
    }
  }
  MESSAGE("corrupt inputs: " << errors << " format errors, " << reads << " read");
  CHECK(errors > 150);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  CHECK(seconds < 60.0);
}

TEST_CASE("c3d: the example of docs/reference/c3d.md") {
  const std::string tag = std::to_string(std::random_device{}()); // parallel test runs must not share files
  const auto in = std::filesystem::temp_directory_path() / ("gapless_c3d_example_in_" + tag + ".c3d");
  const auto out = std::filesystem::temp_directory_path() / ("gapless_c3d_example_out_" + tag + ".c3d");
  c3d::write(synthetic_recording(30, 1, gapless::length_unit::metre), in);

  // --- the example ---
  gapless::c3d::recording rec = gapless::c3d::read(in); // Intel, DEC or MIPS; integer or float
  const gapless::clip<double>& points = rec.points;     // millimetres, gaps are NaN
  const gapless::gap_report before = gapless::report_gaps(points);
  for (gapless::index_type r = 0; r < rec.points.frames(); ++r) // a stand-in for a real gap filler
    if (rec.points.is_gap(r, 1)) rec.points.set_position(r, 1, rec.points.position(r, 0));
  gapless::c3d::write(rec, out); // Intel float, in the file's unit; all else kept
  // --- end of the example ---

  CHECK(before.total_missing() == 4);
  const auto back = gapless::c3d::read(out);
  CHECK(gapless::report_gaps(back.points).total_missing() == 0);
  CHECK(back.units == gapless::length_unit::metre);
  CHECK(back.residuals(5, 1) == 0.0f); // filled samples are marked as processed
  std::filesystem::remove(in);
  std::filesystem::remove(out);
}

// --- hostile input: bounded work (docs/reference/c3d.md, "Hardening") ----------------------

namespace {

using c3d::testing::file_builder;

/// The renaming of the reader before it was made O(n log n), kept as the reference.
std::vector<std::string> reference_unique_names(const std::vector<std::string>& labels) {
  std::set<std::string> taken(labels.begin(), labels.end()), used;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    std::string name = labels[i];
    if (name.empty()) {
      name = "POINT" + std::to_string(i + 1);
      for (int k = 2; taken.count(name) || used.count(name); ++k) name = "POINT" + std::to_string(i + 1) + "_" + std::to_string(k);
    } else if (used.count(name)) {
      std::string candidate;
      for (int k = 2;; ++k) {
        candidate = name + "_" + std::to_string(k);
        if (!taken.count(candidate) && !used.count(candidate)) break;
      }
      name = candidate;
    }
    used.insert(name);
    names.push_back(name);
  }
  return names;
}

/// A float file of `points` points and no frames whose labels are in LABELS, LABELS2, ... of
/// `per_part` labels each.
std::vector<std::byte> labels_file(const std::vector<std::string>& labels, std::size_t per_part) {
  file_builder b(c3d::processor_type::intel, true);
  b.points = static_cast<std::uint16_t>(labels.size());
  b.group("POINT", 1);
  b.integers(1, "FRAMES", {0}, {});
  for (std::size_t at = 0, part = 1; at < labels.size(); at += per_part, ++part)
    b.strings(1, part == 1 ? "LABELS" : "LABELS" + std::to_string(part),
              std::vector<std::string>(labels.begin() + static_cast<std::ptrdiff_t>(at),
                                       labels.begin() + static_cast<std::ptrdiff_t>(std::min(labels.size(), at + per_part))));
  return b.bytes();
}

/// A float file announcing frames first..last through TRIAL, with the given points and no data.
std::vector<std::byte> forged_frames_file(std::uint16_t points, std::uint32_t last) {
  file_builder b(c3d::processor_type::intel, true);
  b.points = points;
  b.group("POINT", 1);
  b.group("TRIAL", 2);
  b.integers(2, "ACTUAL_START_FIELD", {1, 0}, {2});
  b.integers(2, "ACTUAL_END_FIELD", {static_cast<std::int16_t>(last & 0xffffu), static_cast<std::int16_t>(last >> 16)}, {2});
  return b.bytes();
}

} // namespace

TEST_CASE("c3d: repeated and empty labels are renamed as before (R_ASIS_2, POINTn), in O(n log n)") {
  // Small label lists drawn from names that collide with each other's renamings.
  const std::vector<std::string> alphabet{"", "A", "A_2", "A_3", "A_2_2", "B", "POINT1", "POINT2", "POINT2_2", "POINT3_2"};
  std::mt19937 rng(13);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::string> labels(1 + rng() % 9);
    for (auto& l : labels) l = alphabet[rng() % alphabet.size()];
    CAPTURE(trial);
    const auto rec = c3d::read(labels_file(labels, 1 + rng() % 4), "labels.c3d");
    CHECK(rec.labels == labels);
    CHECK(rec.points.marker_names() == reference_unique_names(labels));
  }
  // 65 535 identical labels (a 400 KB file; the old renaming took minutes): R_ASIS, R_ASIS_2, ...
  const std::vector<std::string> same(65535, "R_ASIS");
  const auto rec = c3d::read(labels_file(same, 255), "same.c3d");
  REQUIRE(rec.points.markers() == 65535);
  CHECK(rec.points.marker_name(0) == "R_ASIS");
  CHECK(rec.points.marker_name(1) == "R_ASIS_2");
  CHECK(rec.points.marker_name(65534) == "R_ASIS_65535");
  CHECK(rec.warnings.size() == 65534);
  CHECK(rec.warnings.back() == "point 65535 repeats the label \"R_ASIS\"; renamed R_ASIS_65535");
}

TEST_CASE("c3d: 65 535 LABELSn parts of one label each are joined in order, in O(n)") {
  std::vector<std::string> labels;
  for (int i = 0; i < 65535; ++i) labels.push_back(std::string(1, 'M').append(std::to_string(i))); // not "M" + ...: GCC 12 -Wrestrict false positive
  const auto rec = c3d::read(labels_file(labels, 1), "parts.c3d");
  CHECK(rec.labels == labels);
  CHECK(rec.points.marker_names() == labels);
  CHECK(rec.find_parameter("POINT", "LABELS65535") != nullptr);
}

TEST_CASE("c3d: frame counts are checked against the file size before anything is allocated") {
  // 2^31 frames x 65535 points announced by a 1.5 KB file.
  const auto forged = forged_frames_file(65535, 2147483648u);
  REQUIRE(forged.size() < 2048);
  CHECK_THROWS_WITH_AS(c3d::read(forged, "forged.c3d"),
                       doctest::Contains("forged.c3d: byte 1024: the data section (2147483648 frames x 65535 points and 0 analog words"),
                       c3d::format_error);
  // No points and no analog: a frame counts as one byte, so 2^31 frames need 2 GiB.
  const auto empty = forged_frames_file(0, 2147483648u);
  CHECK_THROWS_WITH_AS(c3d::read(empty, "empty.c3d"),
                       doctest::Contains("empty.c3d: byte 1024: the data section (2147483648 frames from "
                                         "TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD, with 0 points and 0 analog words"),
                       c3d::format_error);
  CHECK_THROWS_AS(c3d::read(forged_frames_file(0, 1), "one.c3d"), c3d::format_error); // not one byte after the data start

  // The writer gives such frames their byte, so a recording without points reads back whole.
  c3d::recording rec;
  rec.points = gapless::clip<double>({}, Index(5000), {100.0, 1});
  const auto bytes = c3d::write(rec);
  CHECK(bytes.size() == 6144); // header, parameters, 5000 bytes rounded up to blocks
  const auto back = c3d::read(bytes, "no points.c3d");
  CHECK(back.points.frames() == 5000);
  CHECK(back.points.markers() == 0);
}

TEST_CASE("c3d: a character parameter of string length 0 gives at most 65535 empty strings") {
  c3d::parameter p;
  p.type = c3d::parameter_type::character;
  p.dimensions = {0, 255, 255, 255, 255}; // 4e9 columns, no characters
  CHECK(p.as_strings().size() == 65535);
  p.dimensions = {0, 3};
  CHECK(p.as_strings() == std::vector<std::string>{"", "", ""});

  file_builder b(c3d::processor_type::intel, true);
  b.points = 1;
  b.last_frame = 1;
  b.group("POINT", 1);
  b.entry("LABELS", 1, {0xff, 5, 0, 255, 255, 255, 255, 0});
  b.data = {1, 2, 3, 0};
  const auto rec = c3d::read(b.bytes(), "zero-length labels.c3d");
  CHECK(rec.points.marker_names() == std::vector<std::string>{"POINT1"});
}

TEST_CASE("c3d: read(path) decodes the data in chunks and gives what read(span) gives") {
  const std::string tag = std::to_string(std::random_device{}());
  const auto path = std::filesystem::temp_directory_path() / ("gapless_c3d_chunks_" + tag + ".c3d");
  // 3 markers and 2 analog channels x 4: 80 bytes a frame, so 120 000 frames span three 4 MiB chunks.
  const auto bytes = c3d::write(synthetic_recording(120000, 1, gapless::length_unit::millimetre));
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  const auto from_file = c3d::read(path), from_memory = c3d::read(bytes, path.string());
  check_same_recording(from_file, from_memory);
  CHECK(from_file.warnings == from_memory.warnings);
  // Integer storage and an error: the same from a file as from memory.
  for (const char* format : {"SIGNED", "UNSIGNED"}) {
    const auto file = integer_file(format);
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
    }
    check_same_recording(c3d::read(path), c3d::read(file, "integer.c3d"));
  }
  std::filesystem::resize_file(path, 1030); // 6 of the 20 data bytes
  CHECK_THROWS_WITH_AS(c3d::read(path), doctest::Contains("runs past the end of the file"), c3d::format_error);
  std::filesystem::remove(path);
}

TEST_CASE("c3d: write(path) encodes the data in chunks and writes the bytes write(rec) gives") {
  const std::string tag = std::to_string(std::random_device{}());
  const auto path = std::filesystem::temp_directory_path() / ("gapless_c3d_write_chunks_" + tag + ".c3d");
  const auto file_bytes = [&] {
    std::ifstream in(path, std::ios::binary);
    std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> out(chars.size());
    std::memcpy(out.data(), chars.data(), chars.size());
    return out;
  };
  // 120 000 frames of 80 bytes: three 4 MiB chunks and a partial one; then one frame, and none.
  for (const Eigen::Index frames : {Eigen::Index{120000}, Eigen::Index{1}, Eigen::Index{0}}) {
    CAPTURE(frames);
    const auto rec = synthetic_recording(frames, 1, gapless::length_unit::metre);
    c3d::write(rec, path);
    const auto written = file_bytes();
    CHECK(written.size() % 512 == 0);
    CHECK(written == c3d::write(rec));
  }
  // A frame without points or analog is one zero byte, in a file as in memory.
  c3d::recording empty;
  empty.points = gapless::clip<double>(std::vector<std::string>{}, gapless::index_type{1000});
  c3d::write(empty, path);
  CHECK(file_bytes() == c3d::write(empty));
  CHECK(c3d::read(path).points.frames() == 1000);
  // A recording the format cannot hold leaves the file as it was.
  auto bad = synthetic_recording(10, 1, gapless::length_unit::millimetre);
  bad.residuals.resize(3, 3);
  const auto before = file_bytes();
  CHECK_THROWS_AS(c3d::write(bad, path), gapless::invalid_argument);
  CHECK(file_bytes() == before);
  std::filesystem::remove(path);
}

TEST_CASE("c3d: every kept fuzz input and seed reads, fails cleanly, writes and reads back (tests/fuzz)") {
  const std::filesystem::path fuzz_dir{GAPLESS_FUZZ_DIR};
  const std::string tag = std::to_string(std::random_device{}());
  const auto scratch = std::filesystem::temp_directory_path() / ("gapless_c3d_replay_" + tag + ".c3d");
  int inputs = 0, recordings = 0;
  for (const char* folder : {"corpus", "seeds"})
    for (const auto& entry : std::filesystem::directory_iterator(fuzz_dir / folder)) {
      if (!entry.is_regular_file()) continue;
      CAPTURE(entry.path().string());
      const auto bytes = load_bytes(entry.path());
      bool read_one = false;
      CHECK_NOTHROW(read_one = c3d::testing::check_input(bytes, scratch));
      ++inputs;
      recordings += read_one ? 1 : 0;
    }
  std::filesystem::remove(scratch);
  MESSAGE(inputs << " kept fuzz inputs and seeds, " << recordings << " of them read as recordings");
  CHECK(inputs >= 15);
  CHECK(recordings >= 10);
}
