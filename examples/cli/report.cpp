// SPDX-License-Identifier: MIT
// The gap table printed by `info` and `fill`.
#include <algorithm>
#include <iomanip>
#include <ostream>

#include "cli.hpp"

namespace gapless::cli {

void print_gap_table(std::ostream& os, const gap_report& report, bool only_markers_with_gaps) {
  std::size_t width = 6;
  for (const auto& m : report.markers) width = std::max(width, m.marker.size());
  os << std::left << std::setw(static_cast<int>(width)) << "marker" << std::right << std::setw(7) << "gaps"
     << std::setw(10) << "interior" << std::setw(9) << "missing" << std::setw(9) << "longest" << std::setw(9)
     << "valid %" << '\n';
  std::size_t shown = 0;
  for (const auto& m : report.markers) {
    if (only_markers_with_gaps && m.gaps == 0) continue;
    ++shown;
    const double valid = report.frames > 0 ? 100.0 * double(m.valid_frames) / double(report.frames) : 0.0;
    os << std::left << std::setw(static_cast<int>(width)) << m.marker << std::right << std::setw(7) << m.gaps
       << std::setw(10) << m.interior_gaps << std::setw(9) << m.missing_frames << std::setw(9) << m.longest_gap
       << std::setw(9) << std::fixed << std::setprecision(1) << valid << '\n';
  }
  if (shown == 0) os << "(no marker has a gap)\n";
  os << "total: " << report.total_gaps() << " gaps, " << report.total_missing() << " missing marker-frames ("
     << std::fixed << std::setprecision(2) << 100.0 * report.missing_fraction() << " %)\n";
}

} // namespace gapless::cli
