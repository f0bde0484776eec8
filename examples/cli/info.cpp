// SPDX-License-Identifier: MIT
// gapless info FILE.c3d [--json] — markers, frames, rate, units and the gap report.
#include <iomanip>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli.hpp"

namespace gapless::cli {

namespace {

nlohmann::json to_json(const std::string& file, const c3d::recording& rec, const gap_report& report) {
  const auto& c = rec.points;
  nlohmann::json markers = nlohmann::json::array();
  for (const auto& m : report.markers)
    markers.push_back({{"name", m.marker},
                       {"gaps", m.gaps},
                       {"interior_gaps", m.interior_gaps},
                       {"missing_frames", m.missing_frames},
                       {"longest_gap", m.longest_gap},
                       {"valid_frames", m.valid_frames}});
  return {{"file", file},
          {"markers", c.markers()},
          {"frames", c.frames()},
          {"first_frame", c.first_frame()},
          {"rate_hz", c.rate()},
          {"duration_s", double(c.frames()) / c.rate()},
          {"units", "mm"},
          {"file_units", std::string(to_string(rec.units))},
          {"analog_channels", rec.analog.cols()},
          {"analog_rate_hz", rec.analog_rate()},
          {"missing_fraction", report.missing_fraction()},
          {"total_gaps", report.total_gaps()},
          {"total_missing_frames", report.total_missing()},
          {"gap_report", markers}};
}

} // namespace

void add_info(CLI::App& app) {
  struct options {
    std::string file;
    bool json = false;
  };
  auto o = std::make_shared<options>();
  auto* sub = app.add_subcommand("info", "Markers, frames, rate, units and the gap report of a C3D file");
  sub->add_option("FILE", o->file, "C3D file to describe")->required();
  sub->add_flag("--json", o->json, "Print JSON instead of a table");
  sub->callback([o] {
    const auto rec = load(o->file);
    const auto& c = rec.points;
    const auto report = report_gaps(c);
    if (o->json) {
      std::cout << to_json(o->file, rec, report).dump(2) << '\n';
      return;
    }
    std::cout << "file:     " << o->file << '\n'
              << "markers:  " << c.markers() << '\n'
              << "frames:   " << c.frames() << " (first frame " << c.first_frame() << ")\n"
              << "rate:     " << c.rate() << " Hz (" << std::fixed << std::setprecision(2)
              << double(c.frames()) / c.rate() << " s)\n"
              << "units:    mm (file: " << to_string(rec.units) << ")\n"
              << "analog:   " << rec.analog.cols() << " channels";
    if (rec.analog.cols() > 0) std::cout << " at " << rec.analog_rate() << " Hz";
    std::cout << "\n\n";
    print_gap_table(std::cout, report);
  });
}

} // namespace gapless::cli
