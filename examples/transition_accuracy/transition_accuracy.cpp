// SPDX-License-Identifier: MIT
// Transition quality on real continuous recordings: a window of 0.1 … 0.8 s is cut out of a
// take for every marker at once, at random positions; the take before the window is sign a,
// the take after it sign b, and every transition policy rebuilds the window from them alone
// (it never sees the cut frames). The mean 3-D error against what the person did, over the
// markers that move at least 20 mm of path inside the window, is printed per policy and
// window length (docs/howto/splice.md and docs/design/transitions.md carry the table).
//
// Usage: gapless-transition-accuracy DATA_DIR [--trials N] [--seed S] [--files A.c3d,...]
//        [--policies spline,minimum-jerk,...] [--csv]
#include <gapless/interp.hpp>
#include <gapless/metrics.hpp>
#include <gapless/splice.hpp>

#include "c3d/c3d.hpp"
#include "common/accuracy_args.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using gapless::clip;
using gapless::index_type;
namespace splice = gapless::splice;
namespace interp = gapless::interp;
using matrix = clip<double>::matrix;
using sign = splice::sign<double>;

using policy_fn = std::function<matrix(const sign&, const sign&, index_type)>;

struct policy {
  std::string name;
  policy_fn run;
};

template <class P>
policy make(std::string name, P p) {
  return {std::move(name), [p](const sign& a, const sign& b, index_type n) { return p.transition(a, b, n); }};
}

std::vector<policy> policies() {
  using namespace interp;
  return {
      make("linear", splice::interpolated<linear<double>>{.context_frames = 1}),
      make("pchip", splice::interpolated<pchip<double>>{}),
      make("spline", splice::interpolated<cubic_spline<double>>{}),
      make("akima", splice::interpolated<akima<double>>{}),
      make("makima", splice::interpolated<makima<double>>{}),
      make("catmull-rom", splice::interpolated<catmull_rom<double>>{}),
      make("quintic", splice::interpolated<quintic_spline<double>>{.context_frames = 48}),
      make("arched", splice::arched<>{}),
      make("mj-raw", splice::minimum_jerk{.derivative_frames = 3}),
      make("min-jerk", splice::minimum_jerk{}),
      make("cross-fade", splice::cross_fade{}),
      make("motion-match", splice::motion_matched{}),
      make("auto", splice::automatic{}),
      make("rigid-spline", splice::rigid_projected<splice::interpolated<cubic_spline<double>>>{}),
      make("rigid-min-jerk", splice::rigid_projected<splice::minimum_jerk>{}),
      make("rigid-auto", splice::rigid_projected<splice::automatic>{}),
  };
}


constexpr const char* usage = "usage: gapless-transition-accuracy DATA_DIR [--trials N] [--seed S] [--files A.c3d,...] "
                              "[--policies spline,min-jerk,...] [--csv]\n";

int run(int argc, char** argv) {
  gapless::examples::accuracy_args args;
  args.files = {"M1_02_v2_gest1_sample0.c3d", "ART-Human_hands_real_no6dof.c3d", "test1.c3d",
                                 "Vicon.c3d", "golfswing1.c3d", "Sample_Jump2.c3d", "kinematics_tennis_serve.c3d",
                                 "shd01.c3d"};
  if (const auto status = gapless::examples::parse_accuracy_args(argc, argv, usage, "--policies", args)) return *status;
  std::vector<policy> all;
  for (auto& p : policies())
    if (args.chosen.empty() || std::find(args.chosen.begin(), args.chosen.end(), p.name) != args.chosen.end()) all.push_back(std::move(p));
  if (all.empty()) {
    std::cerr << "--policies names none of the policies\n";
    return 2;
  }
  const std::vector<double> lengths{0.1, 0.2, 0.3, 0.5, 0.8};
  std::map<double, std::map<std::string, std::pair<double, int>>> error; // [length][policy] = (sum, count)
  std::map<std::string, std::map<std::string, double>> per_file;         // [file][policy] at 0.5 s
  std::map<std::string, double> seconds;
  for (const auto& file : args.files) {
    const auto rec = gapless::c3d::read(args.dir / file);
    const clip<double>& c = rec.points;
    std::mt19937 rng(args.seed);
    for (const double window_s : lengths) {
      const auto len = std::max<index_type>(1, static_cast<index_type>(std::lround(window_s * c.rate())));
      const index_type margin = std::max<index_type>(10, len / 2);
      if (len + 2 * margin >= c.frames()) continue;
      for (int t = 0; t < args.trials; ++t) {
        const index_type begin = std::uniform_int_distribution<index_type>(margin, c.frames() - len - margin)(rng);
        const index_type end = begin + len;
        std::vector<index_type> moving;
        for (index_type m = 0; m < c.markers(); ++m) {
          bool complete = true;
          for (index_type r = begin - 1; r <= end && complete; ++r) complete = !c.is_gap(r, m);
          if (complete && gapless::metrics::path_length(c.marker(m).middleRows(begin - 1, len + 2)) >= 20.0) moving.push_back(m);
        }
        if (moving.empty()) continue;
        const sign a = splice::whole_take(c.sub_clip(0, begin));
        const sign b = splice::whole_take(c.sub_clip(end, c.frames()));
        error[window_s]["trials"].second += 1;
        for (const auto& p : all) {
          const auto start = std::chrono::steady_clock::now();
          const matrix made = p.run(a, b, len);
          seconds[p.name] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          double sum = 0;
          index_type n = 0;
          for (index_type m : moving)
            for (index_type r = 0; r < len; ++r) {
              const double e = (made.block(r, 3 * m, 1, 3).transpose() - c.position(begin + r, m)).norm();
              if (std::isfinite(e)) sum += e, ++n;
            }
          if (n == 0) continue;
          auto& cell = error[window_s][p.name];
          cell.first += sum / double(n);
          cell.second += 1;
          if (window_s == 0.5) per_file[file][p.name] += sum / double(n) / args.trials;
        }
      }
    }
  }
  std::cout << "mean 3-D error over the window (mm), markers moving >= 20 mm in it; " << args.trials
            << " windows per file and length\n";
  std::cout << std::left << std::setw(14) << "policy";
  for (const double l : lengths) std::cout << std::right << std::setw(9) << (std::to_string(l).substr(0, 3) + " s");
  std::cout << '\n';
  for (const auto& p : all) {
    std::cout << std::left << std::setw(14) << p.name;
    for (const double l : lengths) {
      const auto& e = error[l][p.name];
      std::ostringstream cell;
      cell << std::fixed << std::setprecision(e.second && e.first / e.second < 10 ? 2 : 1)
           << (e.second ? e.first / e.second : NAN);
      std::cout << std::right << std::setw(9) << cell.str();
    }
    std::cout << '\n';
  }
  std::cout << std::left << std::setw(14) << "windows";
  for (const double l : lengths) std::cout << std::right << std::setw(9) << error[l]["trials"].second;
  std::cout << '\n';
  if (args.csv) {
    for (const auto& [file, row] : per_file)
      for (const auto& [name, e] : row) std::cout << "file0.5," << file << ',' << name << ',' << e << '\n';
    for (const auto& [name, s] : seconds) std::cout << "time," << name << ',' << s << '\n';
  }
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "gapless-transition-accuracy: " << e.what() << '\n';
    return 1;
  }
}
