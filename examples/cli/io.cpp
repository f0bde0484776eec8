// SPDX-License-Identifier: MIT
// Loading and saving C3D files for every subcommand.
#include <filesystem>
#include <iostream>
#include <system_error>
#include <utility>

#include "checks.hpp"
#include "cli.hpp"

namespace gapless::cli {

c3d::recording load(const std::filesystem::path& path) {
  check_files({path.string()}, {});
  auto rec = c3d::read(path);
  note_renamed_labels(rec, path.string(), std::cerr);
  return rec;
}

void refuse_to_overwrite(const std::filesystem::path& in, const std::filesystem::path& out) {
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(in, out, ec))
    throw usage_error("refusing to overwrite the input file \"" + in.string() + "\"; give another output path");
}

c3d::recording recording_of(clip<double> points) {
  c3d::recording rec;
  rec.points = std::move(points);
  rec.residuals = Eigen::MatrixXf::Zero(rec.points.frames(), rec.points.markers());
  rec.camera_masks = c3d::camera_mask_matrix::Zero(rec.points.frames(), rec.points.markers());
  for (index_type m = 0; m < rec.points.markers(); ++m)
    for (index_type r = 0; r < rec.points.frames(); ++r)
      if (rec.points.is_gap(r, m)) rec.residuals(r, m) = -1.0f;
  rec.labels = rec.points.marker_names();
  rec.descriptions.assign(rec.labels.size(), "");
  return rec;
}

void save(const c3d::recording& rec, const std::filesystem::path& in, const std::filesystem::path& out) {
  refuse_to_overwrite(in, out);
  c3d::write(rec, out);
}

} // namespace gapless::cli
