// SPDX-License-Identifier: MIT
// Builds against an installed (or build-tree) gapless through find_package, and uses it.
#include <gapless/gapless.hpp>

#include <cmath>
#include <cstdio>

int main() {
  gapless::clip<double> c({"A"}, 10, {100.0, 1});
  for (gapless::index_type r = 0; r < c.frames(); ++r)
    if (r < 3 || r > 6) c.set_position(r, 0, {double(r), 2.0 * double(r), 1.0});
  const auto report = gapless::report_gaps(c);
  if (report.total_missing() != 4) return 1;
  std::puts("package consumer: ok");
  return 0;
}
