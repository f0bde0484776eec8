// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// C3D files built byte by byte, in any processor format (Intel, DEC, MIPS) and storage
/// (integer or float), for the fuzz seeds and for tests of hostile input. The codec's writer
/// only writes Intel float, and it refuses what a hostile file holds (parameter sections over
/// 255 blocks, forged counts); this builder writes whatever it is told.

#include "c3d/c3d.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gapless::c3d::testing {

class file_builder {
public:
  file_builder(processor_type processor, bool float_storage) : processor_(processor), float_storage_(float_storage) {}

  // --- parameter section ---
  void group(const std::string& name, int id) { entry(name, -id, {0}); }
  void integers(int group_id, const std::string& name, const std::vector<std::int16_t>& values, const std::vector<int>& dims) {
    std::vector<std::uint8_t> body = type_and_dims(2, dims);
    for (std::int16_t v : values) put16(body, static_cast<std::uint16_t>(v));
    body.push_back(0);
    entry(name, group_id, body);
  }
  void floats(int group_id, const std::string& name, const std::vector<float>& values, const std::vector<int>& dims) {
    std::vector<std::uint8_t> body = type_and_dims(4, dims);
    for (float v : values) put32(body, v);
    body.push_back(0);
    entry(name, group_id, body);
  }
  /// Strings padded with blanks to the longest (dimensions {length, count}).
  void strings(int group_id, const std::string& name, const std::vector<std::string>& values) {
    std::size_t length = 0;
    for (const auto& v : values) length = std::max(length, v.size());
    std::vector<std::uint8_t> body = type_and_dims(-1, {int(length), int(values.size())});
    for (const auto& v : values) {
      body.insert(body.end(), v.begin(), v.end());
      body.insert(body.end(), length - v.size(), std::uint8_t(' '));
    }
    body.push_back(0);
    entry(name, group_id, body);
  }
  /// Any entry: name, signed group id (negative for a group), the bytes after the offset word.
  void entry(const std::string& name, int id, const std::vector<std::uint8_t>& body) {
    parameters_.push_back(std::uint8_t(name.size()));
    parameters_.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(id)));
    parameters_.insert(parameters_.end(), name.begin(), name.end());
    put16(parameters_, static_cast<std::uint16_t>(2 + body.size()));
    parameters_.insert(parameters_.end(), body.begin(), body.end());
  }

  // --- header and data ---
  std::uint16_t points = 0, analog_words = 0, first_frame = 1, last_frame = 0, analog_per_frame = 0;
  float scale = -1.0f; ///< written with the sign the storage needs
  float rate = 100.0f;
  /// One coordinate or residual word per entry, frame by frame (x, y, z, word per point, then
  /// the analog words): converted to int16 words for integer storage, floats otherwise.
  std::vector<float> data;

  /// The file: header block, parameters from block 2 (the section's block count as needed),
  /// data right after, the last block padded.
  std::vector<std::byte> bytes() const {
    std::vector<std::uint8_t> section{1, 0x50, 0, static_cast<std::uint8_t>(processor_)};
    section.insert(section.end(), parameters_.begin(), parameters_.end());
    section.push_back(0);
    section.push_back(0);
    const std::size_t blocks = (section.size() + 511) / 512;
    section[2] = static_cast<std::uint8_t>(std::min<std::size_t>(blocks, 255));
    section.resize(blocks * 512, 0);
    const std::size_t data_start = 2 + blocks;

    std::vector<std::uint8_t> header;
    header.push_back(2);
    header.push_back(0x50);
    put16(header, points);
    put16(header, analog_words);
    put16(header, first_frame);
    put16(header, last_frame);
    put16(header, 0);
    put32(header, float_storage_ ? -std::abs(scale) : std::abs(scale));
    put16(header, static_cast<std::uint16_t>(data_start));
    put16(header, analog_per_frame);
    put32(header, rate);
    header.resize(512, 0);

    std::vector<std::uint8_t> out = header;
    out.insert(out.end(), section.begin(), section.end());
    for (float v : data) {
      if (float_storage_)
        put32(out, v);
      else
        put16(out, static_cast<std::uint16_t>(static_cast<std::int16_t>(v)));
    }
    out.resize((out.size() + 511) / 512 * 512, 0);
    std::vector<std::byte> result(out.size());
    for (std::size_t i = 0; i < out.size(); ++i) result[i] = std::byte{out[i]};
    return result;
  }

private:
  processor_type processor_;
  bool float_storage_;
  std::vector<std::uint8_t> parameters_;

  std::vector<std::uint8_t> type_and_dims(int type, const std::vector<int>& dims) const {
    std::vector<std::uint8_t> body{static_cast<std::uint8_t>(static_cast<std::int8_t>(type)), std::uint8_t(dims.size())};
    for (int d : dims) body.push_back(std::uint8_t(d));
    return body;
  }
  void put16(std::vector<std::uint8_t>& out, std::uint16_t v) const {
    if (processor_ == processor_type::mips) {
      out.push_back(std::uint8_t(v >> 8));
      out.push_back(std::uint8_t(v & 0xffu));
    } else {
      out.push_back(std::uint8_t(v & 0xffu));
      out.push_back(std::uint8_t(v >> 8));
    }
  }
  void put32(std::vector<std::uint8_t>& out, float f) const {
    std::uint32_t u = std::bit_cast<std::uint32_t>(f);
    if (processor_ == processor_type::dec) {
      // VAX F-float: the exponent biased by 2 more than IEEE's, the high 16-bit word first.
      if ((u & 0x7fffffffu) != 0) u += 2u << 23;
      put16(out, std::uint16_t(u >> 16));
      put16(out, std::uint16_t(u & 0xffffu));
      return;
    }
    if (processor_ == processor_type::mips) {
      for (int b = 3; b >= 0; --b) out.push_back(std::uint8_t((u >> (8 * b)) & 0xffu));
      return;
    }
    for (int b = 0; b < 4; ++b) out.push_back(std::uint8_t((u >> (8 * b)) & 0xffu));
  }
};

} // namespace gapless::c3d::testing
