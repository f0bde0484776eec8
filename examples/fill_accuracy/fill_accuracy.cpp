// SPDX-License-Identifier: MIT
// Gap-filling accuracy on real recordings: artificial gaps of 0.05 … 1.6 s cut at random
// positions into complete markers that move (≥ 20 mm of path over the gap), one marker at a
// time, and again with its nearest neighbour missing over the same frames; every method
// fills the cut marker(s), and the mean 3-D error over the cut frames is printed per method
// and gap length (docs/howto/fill.md carries the table).
// A method's mean leaves out the trials it declined; their count follows a slash.
//
// Usage: gapless-fill-accuracy DATA_DIR [--trials N] [--seed S] [--files A.c3d,B.c3d,...]
//        [--methods auto,pca,...] [--csv]
#include <gapless/fill.hpp>
#include <gapless/fill/affine.hpp>
#include <gapless/fill/auto.hpp>
#include <gapless/fill/pattern.hpp>
#include <gapless/fill/pca.hpp>
#include <gapless/fill/rigid.hpp>
#include <gapless/interp.hpp>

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
namespace fill = gapless::fill;
namespace interp = gapless::interp;

using method_fn = std::function<fill::fill_result<double>(const clip<double>&, const fill::fill_options&)>;

struct method {
  std::string name;
  method_fn run;
};

template <class M>
method make(std::string name, M m) {
  return {std::move(name), [m](const clip<double>& c, const fill::fill_options& o) { return fill::fill_gaps(c, m, o); }};
}

std::vector<method> methods() {
  return {make("linear", fill::channelwise<interp::linear<double>>{}),
          make("pchip", fill::channelwise<interp::pchip<double>>{}),
          make("spline", fill::channelwise<interp::cubic_spline<double>>{}),
          make("akima", fill::channelwise<interp::akima<double>>{}),
          make("makima", fill::channelwise<interp::makima<double>>{}),
          make("quintic", fill::channelwise<interp::quintic_spline<double>>{}),
          make("pattern", fill::pattern{}),
          make("rigid", fill::rigid_body{}),
          make("pca", fill::pca{}),
          make("affine", fill::affine{}),
          make("auto", fill::automatic{})};
}

struct trial {
  index_type marker = 0, neighbour = -1, begin = 0, end = 0;
};

double path_length(const clip<double>& c, index_type m, index_type b, index_type e) {
  double s = 0;
  for (index_type r = b + 1; r < e; ++r) s += (c.position(r, m) - c.position(r - 1, m)).norm();
  return s;
}

index_type nearest_neighbour(const clip<double>& c, index_type m, index_type b, index_type e) {
  index_type best = -1;
  double best_d = 1e300;
  for (index_type j = 0; j < c.markers(); ++j) {
    if (j == m) continue;
    double sum = 0;
    index_type n = 0;
    for (index_type r = b; r < e; ++r)
      if (!c.is_gap(r, j)) sum += (c.position(r, j) - c.position(r, m)).norm(), ++n;
    if (n == e - b && sum / double(n) < best_d) best_d = sum / double(n), best = j;
  }
  return best;
}


} // namespace

constexpr const char* usage =
    "usage: gapless-fill-accuracy DATA_DIR [--trials N] [--seed S] [--files A.c3d,...] [--methods auto,pca,...] [--csv]\n";

int run(int argc, char** argv) {
  gapless::examples::accuracy_args args;
  args.files = {"M1_02_v2_gest1_sample0.c3d", "ART-Human_hands_real_no6dof.c3d", "test1.c3d",
                                 "Vicon.c3d", "golfswing1.c3d", "Sample_Jump2.c3d", "Qualisys.c3d",
                                 "kinematics_tennis_serve.c3d"};
  if (const auto status = gapless::examples::parse_accuracy_args(argc, argv, usage, "--methods", args)) return *status;
  const std::vector<double> lengths{0.05, 0.1, 0.2, 0.4, 0.8, 1.6};
  std::vector<method> all;
  for (auto& m : methods())
    if (args.chosen.empty() || std::find(args.chosen.begin(), args.chosen.end(), m.name) != args.chosen.end()) all.push_back(std::move(m));
  if (all.empty()) {
    std::cerr << "--methods names none of linear, pchip, spline, akima, makima, quintic, pattern, rigid, pca, affine, auto\n";
    return 2;
  }
  // error[setting][length][method] summed over trials, and the count
  std::map<int, std::map<double, std::map<std::string, std::pair<double, int>>>> error;
  std::map<std::string, double> seconds;
  for (const auto& file : args.files) {
    const auto rec = gapless::c3d::read(args.dir / file);
    const clip<double>& c = rec.points;
    std::vector<index_type> complete;
    for (index_type m = 0; m < c.markers(); ++m) {
      bool ok = true;
      for (index_type r = 0; r < c.frames() && ok; ++r) ok = !c.is_gap(r, m);
      if (ok) complete.push_back(m);
    }
    if (complete.empty()) {
      std::cerr << file << ": no complete marker, skipped\n";
      continue;
    }
    std::mt19937 rng(args.seed);
    for (const double seconds_long : lengths) {
      const auto len = std::max<index_type>(1, static_cast<index_type>(std::lround(seconds_long * c.rate())));
      if (len + 10 >= c.frames()) continue;
      for (int t = 0; t < args.trials; ++t) {
        trial tr;
        bool found = false;
        for (int attempt = 0; attempt < 200 && !found; ++attempt) {
          tr.marker = complete[std::uniform_int_distribution<std::size_t>(0, complete.size() - 1)(rng)];
          tr.begin = std::uniform_int_distribution<index_type>(5, c.frames() - len - 5)(rng);
          tr.end = tr.begin + len;
          found = path_length(c, tr.marker, tr.begin - 1, tr.end + 1) >= 20.0;
        }
        if (!found) continue;
        tr.neighbour = nearest_neighbour(c, tr.marker, tr.begin, tr.end);
        for (int setting = 0; setting < 2; ++setting) {
          if (setting == 1 && tr.neighbour < 0) continue;
          clip<double> cut = c;
          for (index_type r = tr.begin; r < tr.end; ++r) {
            cut.set_gap(r, tr.marker);
            if (setting == 1) cut.set_gap(r, tr.neighbour);
          }
          error[setting][seconds_long]["trials"].second += 1;
          fill::fill_options o;
          o.markers = {c.marker_name(tr.marker)};
          if (setting == 1) o.markers.push_back(c.marker_name(tr.neighbour));
          for (const auto& m : all) {
            const auto start = std::chrono::steady_clock::now();
            const auto result = m.run(cut, o);
            seconds[m.name] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            double sum = 0;
            index_type n = 0;
            bool complete_fill = true;
            for (index_type r = tr.begin; r < tr.end; ++r) {
              if (result.clip.is_gap(r, tr.marker)) {
                complete_fill = false;
                break;
              }
              sum += (result.clip.position(r, tr.marker) - c.position(r, tr.marker)).norm();
              ++n;
            }
            // A trial the method declines (leaves NaN) is not in its mean; the table shows
            // how many there were after a slash.
            auto& e = error[setting][seconds_long][m.name];
            if (complete_fill) {
              e.first += sum / double(n);
              e.second += 1;
            } else {
              error[setting][seconds_long][m.name + " declined"].second += 1;
            }
          }
        }
      }
    }
  }
  for (int setting = 0; setting < 2; ++setting) {
    std::cout << (setting == 0 ? "\none marker missing" : "\nwith its nearest neighbour missing too")
              << ": mean 3-D error over the gap (mm), trials per length in ()\n";
    std::cout << std::left << std::setw(10) << "method";
    for (const double l : lengths) std::cout << std::right << std::setw(11) << (std::to_string(l).substr(0, 4) + " s");
    std::cout << '\n';
    for (const auto& m : all) {
      std::cout << std::left << std::setw(10) << m.name;
      for (const double l : lengths) {
        const auto& e = error[setting][l][m.name];
        const int declined = error[setting][l][m.name + " declined"].second;
        std::ostringstream cell;
        cell << std::fixed << std::setprecision(2) << (e.second ? e.first / e.second : NAN);
        if (declined) cell << '/' << declined; // up to "123.45/160": 10 characters, and a space between cells
        std::cout << std::right << std::setw(11) << cell.str();
      }
      std::cout << '\n';
    }
    std::cout << "trials   ";
    for (const double l : lengths) std::cout << std::right << std::setw(11) << error[setting][l]["trials"].second;
    std::cout << '\n';
  }
  if (args.csv)
    for (const auto& [name, s] : seconds) std::cout << "time," << name << ',' << s << '\n';
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "gapless-fill-accuracy: " << e.what() << '\n';
    return 1;
  }
}
