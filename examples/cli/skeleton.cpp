// SPDX-License-Identifier: MIT
// gapless skeleton IN.c3d -o SKELETON.json [--template NAME|FILE.json] [--write-template FILE.json]
//                  [--reference-frame N]
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "skeleton_json.hpp"
#include "skeleton_solve.hpp"

namespace gapless::cli {

namespace {

std::string mm(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << v << " mm";
  return s.str();
}

/// Writes `text` to `path`, refusing to overwrite an input (checked again here, after the work).
void write_text(const std::string& text, const std::vector<std::string>& inputs, const std::string& path) {
  for (const auto& in : inputs)
    if (!in.empty()) refuse_to_overwrite(in, path);
  std::ofstream file(path, std::ios::binary);
  file << text;
  if (!file.flush()) throw usage_error("cannot write \"" + path + "\"");
}

bool is_builtin(const std::string& name) {
  const auto names = skeleton::templates::names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

} // namespace

void run_skeleton(const skeleton_args& o) {
  if (o.out.empty() && o.write_template.empty())
    throw usage_error("give -o SKELETON.json to calibrate, or --write-template FILE.json to write the template");
  if (!o.out.empty() && o.in.empty()) throw usage_error("skeleton -o needs IN.c3d, the take to calibrate to");
  std::error_code ec;
  const std::string template_file =
      !o.template_name.empty() && !is_builtin(o.template_name) && std::filesystem::exists(o.template_name, ec) ? o.template_name : "";
  check_files({o.in, template_file}, {o.out, o.write_template});
  std::optional<c3d::recording> rec;
  if (!o.in.empty()) rec = load(o.in);
  const auto t = choose_template(o.template_name, rec ? &rec->points : nullptr, o.in);
  std::size_t marker_count = 0;
  for (const auto& s : t.segments) marker_count += s.markers.size();
  if (o.template_name.empty()) std::cout << "template: " << t.name << " (its " << marker_count << " markers are all in the take)\n";
  if (!o.write_template.empty()) {
    write_text(template_file_text(t), {o.in, template_file}, o.write_template);
    std::cout << "wrote template " << t.name << " (" << t.segments.size() << " segments, " << marker_count << " markers) to "
              << o.write_template << '\n';
  }
  if (o.out.empty()) return;

  const auto& take = rec->points;
  index_type row = -1;
  if (o.reference_frame) {
    const index_type first = take.first_frame(), last = take.first_frame() + take.frames() - 1;
    if (*o.reference_frame < first || *o.reference_frame > last)
      throw usage_error("--reference-frame " + std::to_string(*o.reference_frame) + " is not a frame of \"" + o.in + "\" (frames " +
                        std::to_string(first) + " to " + std::to_string(last) + ")");
    row = *o.reference_frame - first;
  }
  const auto cal = calibrate_take(t, take, row);
  write_text(calibration_file_text(cal, t, std::filesystem::path(o.in).filename().string(), take.first_frame()),
             {o.in, template_file}, o.out);

  // The summary: what decided the joints, the residual, the worst markers.
  std::vector<std::string> functional, rules, declined;
  for (const auto& j : cal.joints) {
    const auto by = decided_by(j);
    if (by == "functional") functional.push_back(j.joint + " (" + j.method + ")");
    else if (by == "rule") rules.push_back(j.joint);
    if (!j.declined.empty()) declined.push_back(j.joint + ": " + j.declined);
  }
  std::cout << "calibrated " << t.name << " to " << o.in << ": " << cal.skeleton.joint_count() << " joints, "
            << cal.skeleton.marker_count() << " markers, reference frame " << take.frame_number(cal.reference_row) << " (row "
            << cal.reference_row << "), " << cal.frames_used << " frames sampled\n";
  std::cout << "marker RMS " << mm(cal.first_rms_mm) << " with the first estimate, " << mm(cal.rms_mm) << " after " << cal.rounds
            << " refinement round" << (cal.rounds == 1 ? "" : "s") << '\n';
  std::cout << "functional fits: " << functional.size() << (functional.empty() ? "" : " — " + joined(functional)) << '\n';
  std::cout << "template rules:  " << rules.size() << (rules.empty() ? "" : " — " + joined(rules)) << '\n';
  if (!declined.empty()) {
    std::cout << "fits declined:   " << declined.size() << '\n';
    for (const auto& d : declined) std::cout << "  " << d << '\n';
  }
  auto markers = cal.markers;
  std::stable_sort(markers.begin(), markers.end(), [](const auto& a, const auto& b) {
    return (std::isfinite(a.rms_mm) ? a.rms_mm : -1.0) > (std::isfinite(b.rms_mm) ? b.rms_mm : -1.0);
  });
  std::vector<std::string> worst;
  for (std::size_t i = 0; i < std::min<std::size_t>(3, markers.size()); ++i)
    if (std::isfinite(markers[i].rms_mm)) worst.push_back(markers[i].marker + " " + mm(markers[i].rms_mm));
  if (!worst.empty()) std::cout << "largest marker RMS: " << joined(worst) << '\n';
  for (const auto& n : cal.notes) std::cout << "note: " << n << '\n';
  std::cout << "wrote " << o.out << '\n';
}

} // namespace gapless::cli
