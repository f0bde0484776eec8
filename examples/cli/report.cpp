// SPDX-License-Identifier: MIT
// The gap table printed by `info` and `fill`: markers first, model outputs apart.
#include <algorithm>
#include <iomanip>
#include <ostream>
#include <string>

#include "cli.hpp"

namespace gapless::cli {

void print_gap_table(std::ostream& os, const gap_report& report, bool only_markers_with_gaps) {
  std::size_t width = 6;
  for (const auto& m : report.markers) width = std::max(width, m.marker.size());
  const auto table = [&](bool positions) {
    gap_report part{report.frames, {}};
    for (const auto& m : report.markers)
      if (is_position(m.role) == positions) part.markers.push_back(m);
    if (!positions && part.markers.empty()) return;
    if (!positions) os << "\nmodel outputs (not markers: gapless leaves them alone unless named)\n";
    os << std::left << std::setw(static_cast<int>(width)) << (positions ? "marker" : "output") << std::right
       << std::setw(7) << "gaps" << std::setw(10) << "interior" << std::setw(9) << "missing" << std::setw(9)
       << "longest" << std::setw(9) << "valid %";
    if (!positions) os << "  kind";
    os << '\n';
    std::size_t shown = 0;
    for (const auto& m : part.markers) {
      if (only_markers_with_gaps && m.gaps == 0) continue;
      ++shown;
      const double valid = report.frames > 0 ? 100.0 * double(m.valid_frames) / double(report.frames) : 0.0;
      os << std::left << std::setw(static_cast<int>(width)) << m.marker << std::right << std::setw(7) << m.gaps
         << std::setw(10) << m.interior_gaps << std::setw(9) << m.missing_frames << std::setw(9) << m.longest_gap
         << std::setw(9) << std::fixed << std::setprecision(1) << valid;
      if (!positions) os << "  " << to_string(m.role);
      os << '\n';
    }
    if (shown == 0) os << (positions ? "(no marker has a gap)\n" : "(no model output has a gap)\n");
    os << (positions ? "total: " : "total (model outputs): ") << part.total_gaps() << " gaps, " << part.total_missing()
       << (positions ? " missing marker-frames (" : " missing frames (") << std::fixed << std::setprecision(2)
       << 100.0 * part.missing_fraction() << " %)\n";
  };
  table(true);
  table(false);
}

} // namespace gapless::cli
