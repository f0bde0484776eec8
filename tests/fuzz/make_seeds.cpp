// SPDX-License-Identifier: MIT
// The fuzz seeds (docs/reference/c3d.md, "Hardening").
//   c3d_make_seeds OUTDIR                        the committed seeds (tests/fuzz/seeds/*.c3d): tiny
//                                                files of 0-3 points in every processor format and
//                                                storage, with and without analog, and the label /
//                                                frame-range quirks the reader handles
//   c3d_make_seeds --hostile OUTDIR              the hand-made hostile inputs kept in tests/fuzz/corpus
//                                                (forged counts, repeated labels, many LABELSn parts)
//   c3d_make_seeds --from-recordings DIR OUTDIR  each recording of DIR cut to its first 4 frames and
//                                                written again: real parameter sections, small data
//                                                (made at run time; the recordings are never copied
//                                                into the project)
#include "c3d_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace c3d = gapless::c3d;
using c3d::testing::file_builder;

namespace {

void save(const std::filesystem::path& dir, const std::string& name, const std::vector<std::byte>& bytes) {
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  std::printf("%s: %zu bytes\n", name.c_str(), bytes.size());
}

struct shape {
  c3d::processor_type processor = c3d::processor_type::intel;
  bool float_storage = true;
  int points = 1, frames = 3, channels = 0, per_frame = 0;
  std::vector<std::string> labels = {}; // default P1, P2, ...
  bool metres = false, trial = false, empty_descriptions = false, split_labels = false;
};

std::vector<std::byte> build(const shape& s) {
  file_builder b(s.processor, s.float_storage);
  const float scale = s.float_storage ? -0.1f : 0.5f;
  b.points = static_cast<std::uint16_t>(s.points);
  b.analog_words = static_cast<std::uint16_t>(s.channels * s.per_frame);
  b.analog_per_frame = static_cast<std::uint16_t>(s.per_frame);
  b.first_frame = 1;
  b.last_frame = static_cast<std::uint16_t>(s.frames);
  b.scale = scale;
  b.rate = 50.0f;
  b.group("POINT", 1);
  b.integers(1, "USED", {std::int16_t(s.points)}, {});
  b.floats(1, "SCALE", {scale}, {});
  b.floats(1, "RATE", {50.0f}, {});
  b.integers(1, "FRAMES", {std::int16_t(s.frames)}, {});
  std::vector<std::string> labels = s.labels;
  if (labels.empty())
    for (int p = 0; p < s.points; ++p) labels.push_back(std::string("P").append(std::to_string(p + 1)));
  if (s.split_labels && labels.size() > 1) {
    b.strings(1, "LABELS", {labels.front()});
    b.strings(1, "LABELS2", std::vector<std::string>(labels.begin() + 1, labels.end()));
  } else {
    b.strings(1, "LABELS", labels);
  }
  if (s.empty_descriptions)
    b.entry("DESCRIPTIONS", 1, {0xff, 2, 0, std::uint8_t(s.points), 0});
  else
    b.strings(1, "DESCRIPTIONS", std::vector<std::string>(std::size_t(s.points), "marker"));
  b.strings(1, "UNITS", {s.metres ? "m" : "mm"});
  if (s.channels > 0) {
    b.group("ANALOG", 2);
    b.integers(2, "USED", {std::int16_t(s.channels)}, {});
    b.floats(2, "RATE", {50.0f * float(s.per_frame)}, {});
    b.floats(2, "SCALE", std::vector<float>(std::size_t(s.channels), 0.01f), {s.channels});
    b.integers(2, "OFFSET", std::vector<std::int16_t>(std::size_t(s.channels), 2), {s.channels});
    b.floats(2, "GEN_SCALE", {1.0f}, {});
    b.strings(2, "FORMAT", {s.float_storage ? "SIGNED" : "UNSIGNED"});
  }
  if (s.trial) {
    b.group("TRIAL", 3);
    b.integers(3, "ACTUAL_START_FIELD", {1, 0}, {2});
    b.integers(3, "ACTUAL_END_FIELD", {std::int16_t(s.frames), 0}, {2});
  }
  const float unit = s.metres ? 0.001f : 1.0f;
  for (int f = 0; f < s.frames; ++f) {
    for (int p = 0; p < s.points; ++p) {
      const bool gap = (f + p) % 4 == 3;
      const float x = gap ? 0.0f : float(100 * (p + 1) + f) * unit, y = gap ? 0.0f : float(-20 * p - 2 * f) * unit,
                  z = gap ? 0.0f : float(900 + 3 * f) * unit;
      const float word = gap ? -1.0f : float(((f + p) % 128) * 256 + (f % 40));
      if (s.float_storage) {
        b.data.insert(b.data.end(), {x, y, z, word});
      } else {
        b.data.insert(b.data.end(), {std::round(x / scale), std::round(y / scale), std::round(z / scale), word});
      }
    }
    for (int k = 0; k < s.channels * s.per_frame; ++k) b.data.push_back(float((f * 7 + k * 13) % 200) - 50.0f);
  }
  return b.bytes();
}

/// A recording made by the codec's writer (Intel float, events, residuals, masks, analog).
std::vector<std::byte> written(int points, int frames, int channels) {
  std::vector<std::string> names;
  for (int p = 0; p < points; ++p) names.push_back(std::string("M").append(std::to_string(p + 1)));
  c3d::recording rec;
  rec.points = gapless::clip<double>(names, Eigen::Index(frames), {120.0, 1});
  rec.residuals = Eigen::MatrixXf::Constant(frames, points, -1.0f);
  rec.camera_masks = c3d::camera_mask_matrix::Zero(frames, points);
  for (Eigen::Index f = 0; f < frames; ++f)
    for (Eigen::Index p = 0; p < points; ++p) {
      if ((f + p) % 5 == 4) continue;
      rec.points.set_position(f, p, {double(f) + 0.5, double(p) * 10.0, 1000.0 - double(f)});
      rec.residuals(f, p) = 0.5f * float(f % 7);
      rec.camera_masks(f, p) = static_cast<std::uint8_t>((f * 3 + p) % 128);
    }
  rec.labels = names;
  rec.descriptions.assign(names.size(), "");
  rec.analog_per_frame = channels > 0 ? 2 : 1;
  rec.analog.resize(frames * rec.analog_per_frame, channels);
  for (Eigen::Index i = 0; i < rec.analog.rows(); ++i)
    for (Eigen::Index c = 0; c < channels; ++c) rec.analog(i, c) = float(i) * 0.25f - float(c);
  rec.events = {{"RHS", 0.02f, true}};
  return c3d::write(rec);
}

} // namespace

/// Inputs the reader once took too long or too much memory on (all refused or read quickly now).
void hostile(const std::filesystem::path& dir) {
  using enum c3d::processor_type;
  { // 2^31 frames (TRIAL) x 65535 points announced by a 1.5 KB file
    file_builder b(intel, true);
    b.points = 65535;
    b.group("POINT", 1);
    b.group("TRIAL", 2);
    b.integers(2, "ACTUAL_START_FIELD", {1, 0}, {2});
    b.integers(2, "ACTUAL_END_FIELD", {0, -32768}, {2});
    save(dir, "hostile_forged_frames_x_points.c3d", b.bytes());
  }
  { // no points, no analog, 2^31 frames
    file_builder b(intel, true);
    b.group("POINT", 1);
    b.group("TRIAL", 2);
    b.integers(2, "ACTUAL_START_FIELD", {1, 0}, {2});
    b.integers(2, "ACTUAL_END_FIELD", {0, -32768}, {2});
    save(dir, "hostile_no_points_huge_frame_count.c3d", b.bytes());
  }
  { // LABELS of string length 0 and 255^4 columns: four dimension bytes asking for 4e9 strings
    file_builder b(intel, true);
    b.points = 1;
    b.last_frame = 1;
    b.group("POINT", 1);
    b.entry("LABELS", 1, {0xff, 5, 0, 255, 255, 255, 255, 0});
    b.data = {1, 2, 3, 0};
    save(dir, "hostile_empty_labels_4e9_columns.c3d", b.bytes());
  }
  { // LABELS, LABELS2, LABELS3 of string length 0 with 21 dimension bytes each, every part
    // asking for 255^20 empty strings (a timeout while each part could add 65 535 more)
    file_builder b(intel, true);
    b.points = 2;
    b.last_frame = 1;
    b.group("POINT", 1);
    std::vector<std::uint8_t> entry = {0xff, 21, 0};
    entry.insert(entry.end(), 20, 255);
    entry.push_back(0);
    for (const char* name : {"LABELS", "LABELS2", "LABELS3"}) b.entry(name, 1, entry);
    b.data.assign(2 * 4, 1.0f);
    save(dir, "hostile_empty_labels_21_dimensions_in_parts.c3d", b.bytes());
  }
  { // 4000 identical labels (the renaming was quadratic), in 16 LABELSn parts of 250
    file_builder b(intel, true);
    b.points = 4000;
    b.last_frame = 1;
    b.group("POINT", 1);
    for (int part = 0; part < 16; ++part)
      b.strings(1, part == 0 ? "LABELS" : std::string("LABELS").append(std::to_string(part + 1)), std::vector<std::string>(250, "R_ASIS"));
    b.data.assign(4000 * 4, 0.0f);
    save(dir, "hostile_4000_identical_labels.c3d", b.bytes());
  }
  { // 65 535 points without labels and no frames: a 1 KB file the long fuzz run found slow
    // (15 s on a loaded machine, 1.3 s on an idle core under ASan: 65 535 names made, warned
    // about, written and read back; linear, but the most work a 1 KB file can ask for)
    file_builder b(intel, true);
    b.points = 65535;
    b.group("POINT", 1);
    b.integers(1, "FRAMES", {0}, {});
    save(dir, "hostile_65535_unlabelled_points_no_frames.c3d", b.bytes());
  }
  { // 3000 LABELSn parts of one label each (joining them was quadratic)
    file_builder b(intel, true);
    b.points = 3000;
    b.last_frame = 1;
    b.group("POINT", 1);
    for (int part = 0; part < 3000; ++part)
      b.strings(1, part == 0 ? "LABELS" : std::string("LABELS").append(std::to_string(part + 1)), {std::string("M").append(std::to_string(part))});
    b.data.assign(3000 * 4, 0.0f);
    save(dir, "hostile_3000_labels_parts.c3d", b.bytes());
  }
}

/// Each recording of `from` cut to its first 4 frames and written by the codec into `to`.
int from_recordings(const std::filesystem::path& from, const std::filesystem::path& to) {
  int made = 0;
  for (const auto& entry : std::filesystem::directory_iterator(from)) {
    if (entry.path().extension() != ".c3d") continue;
    try {
      c3d::recording rec = c3d::read(entry.path());
      const Eigen::Index frames = std::min<Eigen::Index>(rec.points.frames(), 4);
      rec.points = rec.points.sub_clip(0, frames);
      rec.residuals = Eigen::MatrixXf(rec.residuals.topRows(frames));
      rec.camera_masks = c3d::camera_mask_matrix(rec.camera_masks.topRows(frames));
      rec.analog = Eigen::MatrixXf(rec.analog.topRows(frames * rec.analog_per_frame));
      std::ofstream out(to / ("recording_" + entry.path().filename().string()), std::ios::binary | std::ios::trunc);
      const auto bytes = c3d::write(rec);
      out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
      ++made;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", entry.path().string().c_str(), e.what());
    }
  }
  std::printf("%d seeds from the recordings of %s\n", made, from.string().c_str());
  return 0;
}

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 3 && args[0] == "--from-recordings") {
    std::filesystem::create_directories(args[2]);
    return from_recordings(args[1], args[2]);
  }
  if (args.size() == 2 && args[0] == "--hostile") {
    std::filesystem::create_directories(args[1]);
    hostile(args[1]);
    return 0;
  }
  if (args.size() != 1) {
    std::fprintf(stderr, "usage: %s OUTDIR | --hostile OUTDIR | --from-recordings DIR OUTDIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = args[0];
  std::filesystem::create_directories(dir);
  using enum c3d::processor_type;
  save(dir, "written_intel_float_1pt.c3d", written(1, 4, 0));
  save(dir, "written_intel_float_3pt_analog.c3d", written(3, 3, 2));
  save(dir, "intel_int_2pt_analog.c3d", build({.processor = intel, .float_storage = false, .points = 2, .frames = 3, .channels = 1, .per_frame = 2}));
  save(dir, "intel_float_1pt_metres_trial.c3d", build({.points = 1, .frames = 4, .metres = true, .trial = true}));
  save(dir, "dec_float_2pt.c3d", build({.processor = dec, .points = 2, .frames = 3}));
  save(dir, "dec_int_3pt_analog.c3d", build({.processor = dec, .float_storage = false, .points = 3, .frames = 2, .channels = 2, .per_frame = 1}));
  save(dir, "mips_float_3pt_analog.c3d", build({.processor = mips, .points = 3, .frames = 2, .channels = 1, .per_frame = 3}));
  save(dir, "mips_int_1pt.c3d", build({.processor = mips, .float_storage = false, .points = 1, .frames = 5}));
  save(dir, "intel_float_3pt_repeated_labels.c3d",
       build({.points = 3, .frames = 2, .labels = {"A", "", "A"}, .empty_descriptions = true, .split_labels = true}));
  save(dir, "intel_float_0pt_analog.c3d", build({.points = 0, .frames = 3, .channels = 2, .per_frame = 1}));
  return 0;
}
