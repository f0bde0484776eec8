// SPDX-License-Identifier: MIT
// gapless bvh IN.c3d -o OUT.bvh [--template NAME|FILE.json] [--skeleton SKELETON.json]
//             [--units mm|cm|m] [--print-joints F1,F2,...]
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "common/split.hpp"
#include "skeleton_bvh.hpp"
#include "skeleton_json.hpp"
#include "skeleton_solve.hpp"

namespace gapless::cli {

namespace {

std::string fixed(double v, int decimals = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

/// The frame numbers of --print-joints, each a frame of `take`.
std::vector<index_type> frames_to_print(const std::string& list, const clip<double>& take, const std::string& file) {
  std::vector<index_type> out;
  const index_type first = take.first_frame(), last = take.first_frame() + take.frames() - 1;
  for (const auto& item : gapless::examples::split_list(list)) {
    long long f = 0;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), f);
    if (error != std::errc() || end != item.data() + item.size())
      throw usage_error("--print-joints must be frame numbers separated by commas, got \"" + item + "\"");
    if (f < first || f > last)
      throw usage_error("--print-joints: frame " + item + " is not a frame of \"" + file + "\" (frames " + std::to_string(first) +
                        " to " + std::to_string(last) + ")");
    out.push_back(static_cast<index_type>(f));
  }
  if (out.empty()) throw usage_error("--print-joints names no frame");
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

} // namespace

void run_bvh(const bvh_args& o) {
  std::error_code ec;
  const auto builtins = skeleton::templates::names();
  const bool builtin = std::find(builtins.begin(), builtins.end(), o.template_name) != builtins.end();
  const std::string template_file =
      !o.template_name.empty() && !builtin && std::filesystem::exists(o.template_name, ec) ? o.template_name : "";
  check_files({o.in, o.skeleton, template_file}, {o.out});
  const auto rec = load(o.in);
  const auto& take = rec.points;
  const std::vector<index_type> print = o.print_joints.empty() ? std::vector<index_type>{} : frames_to_print(o.print_joints, take, o.in);
  const double units_per_mm = o.units == "m" ? 0.001 : o.units == "cm" ? 0.1 : 1.0;

  skeleton::body<double> body;
  if (!o.skeleton.empty()) {
    body = read_skeleton_file(o.skeleton);
    std::vector<std::string> absent;
    const auto columns = skeleton::marker_columns(body, take);
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] < 0) absent.push_back(body.markers[i].name);
    std::cout << "skeleton: " << body.name << " from " << o.skeleton << " (" << body.joint_count() << " joints, "
              << body.marker_count() << " markers)\n";
    if (absent.size() == columns.size())
      throw usage_error("\"" + o.in + "\" has none of the " + std::to_string(columns.size()) + " markers of the skeleton in \"" +
                        o.skeleton + "\"; calibrate one for this take with gapless skeleton");
    if (!absent.empty())
      std::cout << "note: the take lacks " << absent.size() << " of the skeleton's markers (" << joined(absent)
                << "); inverse kinematics goes without them\n";
  } else {
    const auto t = choose_template(o.template_name, &take, o.in);
    const auto cal = calibrate_take(t, take, -1);
    std::cout << "calibrated " << t.name << ": " << cal.skeleton.joint_count() << " joints, " << cal.skeleton.marker_count()
              << " markers, marker RMS " << fixed(cal.rms_mm) << " mm over " << cal.frames_used << " sampled frames\n";
    body = cal.skeleton;
  }

  const auto motion = solve_take(body, take);
  const auto exported = to_bvh(body, motion, 1.0 / take.rate(), units_per_mm);
  std::string text;
  try {
    text = bvh::write(exported.document, 6);
  } catch (const std::invalid_argument& e) {
    throw usage_error(std::string("cannot write the motion as BVH: ") + e.what());
  }
  refuse_to_overwrite(o.in, o.out);
  {
    std::ofstream file(o.out, std::ios::binary);
    file << text;
    if (!file.flush()) throw usage_error("cannot write \"" + o.out + "\"");
  }

  // The residual: per frame (median, largest) and per segment.
  std::vector<double> per_frame;
  index_type worst_row = -1;
  for (std::size_t r = 0; r < motion.rms_mm.size(); ++r)
    if (std::isfinite(motion.rms_mm[r])) {
      per_frame.push_back(motion.rms_mm[r]);
      if (worst_row < 0 || motion.rms_mm[r] > motion.rms_mm[static_cast<std::size_t>(worst_row)]) worst_row = static_cast<index_type>(r);
    }
  struct segment_residual {
    double sum = 0, max = 0;
    long count = 0;
  };
  std::map<index_type, segment_residual> segments;
  for (Eigen::Index i = 0; i < motion.residual_mm.cols(); ++i) {
    auto& s = segments[body.markers[static_cast<std::size_t>(i)].segment];
    for (Eigen::Index r = 0; r < motion.residual_mm.rows(); ++r)
      if (const double e = motion.residual_mm(r, i); std::isfinite(e)) {
        s.sum += e * e;
        s.max = std::max(s.max, e);
        ++s.count;
      }
  }
  const auto channels = bvh::channel_count(exported.document);
  std::cout << "wrote " << o.out << ": " << exported.document.joints.size() << " joints (end sites included), " << channels
            << " channels, " << take.frames() << " frames at " << take.rate() << " Hz, " << o.units << ", Y up (lab "
            << exported.vertical << " up)\n";
  if (exported.held_frames > 0)
    std::cout << "note: " << exported.held_frames << " frames see no marker of the skeleton; they hold the nearest solved pose\n";
  if (!per_frame.empty())
    std::cout << "marker residual RMS per frame: median " << fixed(median(per_frame)) << " mm, largest "
              << fixed(motion.rms_mm[static_cast<std::size_t>(worst_row)]) << " mm (frame " << take.frame_number(worst_row) << ")\n";
  std::cout << "per segment (RMS, largest):\n";
  for (const auto& entry : segments) {
    const auto& s = entry.second;
    if (s.count == 0) continue;
    std::cout << "  " << std::left << std::setw(16) << body.joints[static_cast<std::size_t>(entry.first)].name << std::right
              << std::setw(8) << fixed(std::sqrt(s.sum / double(s.count))) << " mm " << std::setw(8) << fixed(s.max) << " mm\n";
  }
  for (const auto f : print) {
    const index_type row = f - take.first_frame();
    const auto positions = body_positions_in_bvh(exported, body, motion.poses[static_cast<std::size_t>(exported.pose_row[static_cast<std::size_t>(row)])]);
    std::cout << "joint positions at frame " << f << " (BVH row " << row << ", Blender frame " << row + 1 << "), " << o.units
              << ", BVH axes (Y up):\n";
    for (std::size_t k = 0; k < positions.size(); ++k)
      std::cout << "  " << std::left << std::setw(18) << exported.document.joints[k].name << std::right << ' '
                << fixed(positions[k].x(), 4) << ' ' << fixed(positions[k].y(), 4) << ' ' << fixed(positions[k].z(), 4) << '\n';
  }
}

} // namespace gapless::cli
