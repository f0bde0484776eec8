// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What the C3D reader must do with any input, checked by the libFuzzer target
/// (tests/fuzz/c3d_read_fuzz.cpp) and by the replay of the kept inputs in tests/c3d_test.cpp.
///
/// - `read(span)` gives a recording or throws `format_error` whose message starts with the
///   input's name; nothing else (no other exception, no crash, no read outside the input).
/// - `read(path)` of the same bytes, when a file is given, gives the same: the same error
///   message, or a recording equal to the span's (it reads the data in chunks from the file).
/// - A recording read is written again (`write` may refuse with `gapless::invalid_argument`
///   what does not fit the format's limits), and that file reads back with the same frames,
///   markers, names, rate, first frame, point and analog samples (bit for bit, NaN = NaN).

#include "c3d/c3d.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace gapless::c3d::testing {

namespace detail {

template <class A, class B>
bool same_samples(const A& a, const B& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const auto x = a(i, j), y = b(i, j);
      if (x != x && y != y) continue;
      if (std::memcmp(&x, &y, sizeof x) != 0) return false;
    }
  return true;
}

inline void expect(bool ok, const std::string& what) {
  if (!ok) throw std::logic_error(what);
}

/// The recording's points as the next reading must give them back.
inline void expect_same_points(const recording& a, const recording& b, const std::string& what) {
  expect(a.points.marker_names() == b.points.marker_names(), what + ": marker names differ");
  expect(a.points.frames() == b.points.frames(), what + ": frame counts differ");
  expect(a.points.rate() == b.points.rate(), what + ": rates differ");
  expect(a.points.first_frame() == b.points.first_frame(), what + ": first frames differ");
  expect(same_samples(a.points.data(), b.points.data()), what + ": point samples differ");
  expect(same_samples(a.analog, b.analog), what + ": analog samples differ");
  expect(a.analog_per_frame == b.analog_per_frame || a.analog.cols() == 0, what + ": analog samples per frame differ");
}

} // namespace detail

/// Checks the contract above for one input; throws `std::logic_error` naming what broke.
/// `scratch`, when not empty, is a file path the bytes are written to for `read(path)`.
/// Returns true when the input was read as a recording.
inline bool check_input(std::span<const std::byte> bytes, const std::filesystem::path& scratch = {}) {
  const std::string name = "input";
  std::string error;
  recording rec;
  bool parsed = false;
  try {
    rec = read(bytes, name);
    parsed = true;
  } catch (const format_error& e) {
    error = e.what();
    detail::expect(error.rfind(name + ": byte ", 0) == 0, "a format_error that does not start with the input's name: " + error);
  }

  if (!scratch.empty()) {
    {
      std::ofstream out(scratch, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
      detail::expect(bool(out), "cannot write the scratch file " + scratch.string());
    }
    const std::string file = scratch.string();
    try {
      const recording from_file = read(scratch);
      detail::expect(parsed, "read(path) gave a recording, read(span) the error: " + error);
      detail::expect_same_points(rec, from_file, "read(path) against read(span)");
      detail::expect(detail::same_samples(rec.residuals, from_file.residuals) && rec.camera_masks == from_file.camera_masks &&
                         rec.labels == from_file.labels && rec.warnings.size() == from_file.warnings.size(),
                     "read(path) against read(span): residuals, masks, labels or warnings differ");
    } catch (const format_error& e) {
      detail::expect(!parsed, std::string("read(span) gave a recording, read(path) the error: ") + e.what());
      const std::string message = e.what();
      detail::expect(message.rfind(file, 0) == 0 && message.substr(file.size()) == error.substr(name.size()),
                     "read(path) and read(span) fail differently: \"" + message + "\" and \"" + error + "\"");
    }
  }
  if (!parsed) return false;

  std::vector<std::byte> written;
  try {
    written = write(rec);
  } catch (const gapless::invalid_argument&) {
    return true; // beyond the format's limits (over 255 parameter blocks, a group id of 128, ...): the writer says so
  }
  recording back;
  try {
    back = read(written, "written");
  } catch (const format_error& e) {
    throw std::logic_error(std::string("what write made of a recording does not read back: ") + e.what());
  }
  detail::expect_same_points(rec, back, "read -> write -> read");
  return true;
}

} // namespace gapless::c3d::testing
