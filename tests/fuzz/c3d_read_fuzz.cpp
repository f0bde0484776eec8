// SPDX-License-Identifier: MIT
// libFuzzer target for the C3D reader: every input goes through tests/fuzz/c3d_fuzz_check.hpp
// (read from memory, write, read back); one input in 32, chosen by a hash of its bytes (so a
// crash reproduces), is also written to a file and read from there (opening a file costs 20
// times a small input's check). Built and run by `make fuzz` and, for a
// minute, by the ctest `c3d_fuzz_short` (tests/fuzz/run_fuzz.sh); docs/reference/c3d.md,
// "Hardening", says how.
#include "c3d_fuzz_check.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <unistd.h>

namespace {

const std::filesystem::path& scratch_file() {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("gapless_c3d_fuzz_" + std::to_string(::getpid()) + ".c3d");
  return path;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const bool through_file = std::hash<std::string_view>{}(text) % 32 == 0;
  try {
    (void)gapless::c3d::testing::check_input(bytes, through_file ? scratch_file() : std::filesystem::path());
  } catch (const std::logic_error& e) {
    std::fprintf(stderr, "c3d fuzz: %s\n", e.what());
    std::abort();
  }
  return 0; // any other exception escapes: libFuzzer reports it as a crash
}
