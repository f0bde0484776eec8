// SPDX-License-Identifier: MIT
// Loading and saving C3D files for every subcommand.
#include <filesystem>
#include <system_error>

#include "cli.hpp"

namespace gapless::cli {

c3d::recording load(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw usage_error("cannot read \"" + path.string() + "\": no such file");
  return c3d::read(path);
}

void refuse_to_overwrite(const std::filesystem::path& in, const std::filesystem::path& out) {
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(in, out, ec))
    throw usage_error("refusing to overwrite the input file \"" + in.string() + "\"; give another output path");
}

void save(const c3d::recording& rec, const std::filesystem::path& in, const std::filesystem::path& out) {
  refuse_to_overwrite(in, out);
  c3d::write(rec, out);
}

} // namespace gapless::cli
