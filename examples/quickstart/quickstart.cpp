// SPDX-License-Identifier: MIT
// The library example of README.md, compiled and run by the tests (tests/docs_test.sh keeps them equal).
#include <gapless/gapless.hpp>
#include <cmath>
#include <iostream>

int main() {
  using namespace gapless;
  clip<double> raw({"LFIN", "RFIN"}, 500, {.rate_hz = 100.0, .first_frame = 1});
  for (index_type r = 0; r < raw.frames(); ++r) // two markers on a circle, both lost for 30 frames
    for (index_type m = 0; m < raw.markers(); ++m)
      if (r < 200 || r >= 230) raw.set_position(r, m, {100 * std::cos(double(r) / 50), 100 * std::sin(double(r) / 50), 900});

  auto [filled, report] = fill::fill_gaps(raw, fill::channelwise<interp::makima<double>>{}, {.max_gap_frames = 60});
  std::cout << report.filled_gaps() << " gaps filled, " << report.left_gaps() << " left; missing before "
            << report_gaps(raw).total_missing() << ", after " << report_gaps(filled).total_missing() << '\n';
}
