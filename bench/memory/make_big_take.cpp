// SPDX-License-Identifier: MIT
// make_big_take OUT.c3d [MARKERS] [FRAMES] — writes a large synthetic take for the peak-memory
// measurement of bench/memory/peak_memory.sh: MARKERS markers (default 200) in rigid clusters of
// four that walk, turn and swing at 100 Hz for FRAMES frames (default 100 000), every marker
// with gaps of 5–150 frames (about 3 % of its samples). The first clusters carry the names the
// commands guess from (wrists, feet), so every command has its defaults.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "c3d/c3d.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: make_big_take OUT.c3d [MARKERS] [FRAMES]\n";
    return 2;
  }
  const long markers = argc > 2 ? std::atol(argv[2]) : 200;
  const long frames = argc > 3 ? std::atol(argv[3]) : 100000;
  if (markers < 8 || frames < 200) {
    std::cerr << "make_big_take: need at least 8 markers and 200 frames\n";
    return 2;
  }
  const std::vector<std::string> known = {"LWRA", "LWRB", "LFIN", "LELB", "RWRA", "RWRB", "RFIN", "RELB",
                                          "LTOE", "LHEE", "LANK", "LKNE", "RTOE", "RHEE", "RANK", "RKNE"};
  std::vector<std::string> names;
  for (long m = 0; m < markers; ++m)
    names.push_back(m < static_cast<long>(known.size()) ? known[static_cast<std::size_t>(m)]
                                                        : "C" + std::to_string(m / 4) + "_" + std::to_string(m % 4));
  gapless::clip<double> points(names, frames, gapless::time_base{100.0, 1});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double pi = 3.14159265358979323846;
  for (long c = 0; c < (markers + 3) / 4; ++c) {
    // A cluster: a centre swinging around the walking body, and four markers 40–80 mm from it.
    const double height = c == 2 || c == 3 ? 60.0 : 400.0 + 1200.0 * u(rng);
    const double amp = 50.0 + 300.0 * u(rng), f = 0.2 + 1.3 * u(rng), phase = 2 * pi * u(rng);
    double off[4][3];
    for (auto& o : off)
      for (double& a : o) a = 40.0 * (2.0 * u(rng) - 1.0);
    for (long r = 0; r < frames; ++r) {
      const double t = static_cast<double>(r) / 100.0;
      const double heading = 0.05 * t, swing = amp * std::sin(2 * pi * f * t + phase);
      const double cx = 2000.0 * std::cos(heading) + swing, cy = 2000.0 * std::sin(heading);
      const double cz = height + 0.3 * amp * std::cos(2 * pi * f * t + phase);
      const double turn = 0.5 * std::sin(2 * pi * 0.5 * f * t);
      for (long k = 0; k < 4 && 4 * c + k < markers; ++k) {
        const double* o = off[k];
        const double x = std::cos(turn) * o[0] - std::sin(turn) * o[1], y = std::sin(turn) * o[0] + std::cos(turn) * o[1];
        points.set_position(r, 4 * c + k, {cx + x, cy + y, std::max(cz + o[2], 5.0)});
      }
    }
  }
  for (long m = 0; m < markers; ++m) {
    long missing = 0;
    while (missing < frames * 3 / 100) {
      const long len = 5 + static_cast<long>(145 * u(rng));
      const long start = 1 + static_cast<long>(static_cast<double>(frames - len - 2) * u(rng));
      for (long r = start; r < start + len; ++r) points.set_gap(r, m);
      missing += len;
    }
  }
  auto rec = gapless::c3d::recording{};
  rec.points = std::move(points);
  rec.residuals = Eigen::MatrixXf::Constant(rec.points.frames(), rec.points.markers(), 1.0f);
  rec.camera_masks = gapless::c3d::camera_mask_matrix::Zero(rec.points.frames(), rec.points.markers());
  for (long m = 0; m < rec.points.markers(); ++m)
    for (long r = 0; r < rec.points.frames(); ++r)
      if (rec.points.is_gap(r, m)) rec.residuals(r, m) = -1.0f;
  rec.labels = rec.points.marker_names();
  rec.descriptions.assign(rec.labels.size(), "");
  gapless::c3d::write(rec, argv[1]);
  std::cout << "wrote " << argv[1] << ": " << markers << " markers x " << frames << " frames\n";
}
