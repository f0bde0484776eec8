// SPDX-License-Identifier: MIT
// Gap-filling accuracy on real recordings: artificial gaps of 0.05 … 1.6 s cut at random
// positions into complete markers that move (≥ 20 mm of path over the gap), one marker at a
// time, and again with its nearest neighbour missing over the same frames; every method
// fills the cut marker(s), and the mean 3-D error over the cut frames is printed per method
// and gap length (docs/howto/fill.md carries the table). On the recordings a skeleton
// template fits (M1_02_v2_gest1_sample0: full-body-fingers-83; the Plug-in-Gait ones when the
// library has a "plug-in-gait" template), the template is calibrated to the complete take and
// a third setting cuts every marker of the cut marker's segment over the same frames; there
// `auto` is run with and without the kinematic candidate (fill/kinematic.hpp) on the same
// trials, and the kinematic fill alone.
// A method's mean leaves out the trials it declined; their count follows a slash.
//
// Usage: gapless-fill-accuracy DATA_DIR [--trials N] [--seed S] [--files A.c3d,B.c3d,...]
//        [--methods auto,pca,...] [--csv]
#include <gapless/fill.hpp>
#include <gapless/fill/affine.hpp>
#include <gapless/fill/auto.hpp>
#include <gapless/fill/kinematic.hpp>
#include <gapless/fill/pattern.hpp>
#include <gapless/fill/pca.hpp>
#include <gapless/fill/rigid.hpp>
#include <gapless/interp.hpp>
#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/template.hpp>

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
#include <optional>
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


/// The built-in skeleton template that fits `file`, or "" (Plug-in-Gait only when the library
/// has that template).
std::string template_for(const std::string& file) {
  if (file == "M1_02_v2_gest1_sample0.c3d") return "full-body-fingers-83";
  const auto known = gapless::skeleton::templates::names();
  const bool pig = std::find(known.begin(), known.end(), "plug-in-gait") != known.end();
  if (pig && (file == "Vicon.c3d" || file == "Sample_Jump2.c3d" || file == "PiG_Motion-FlatFoot-Full.c3d")) return "plug-in-gait";
  return "";
}

/// The methods run only where a template fits: `auto` on those recordings alone (the
/// baseline of the same trials), `auto` with the kinematic candidate, the kinematic fill alone.
const std::vector<std::string> skeleton_method_names{"auto-t", "auto+kin", "kinematic"};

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
  const auto wanted = [&](const std::string& name) {
    return args.chosen.empty() || std::find(args.chosen.begin(), args.chosen.end(), name) != args.chosen.end();
  };
  for (auto& m : methods())
    if (wanted(m.name)) all.push_back(std::move(m));
  std::vector<std::string> skeleton_names;
  for (const auto& n : skeleton_method_names)
    if (wanted(n)) skeleton_names.push_back(n);
  if (all.empty() && skeleton_names.empty()) {
    std::cerr << "--methods names none of linear, pchip, spline, akima, makima, quintic, pattern, rigid, pca, affine, auto, "
                 "auto-t, auto+kin, kinematic\n";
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
    // The skeleton, calibrated to the complete take, and each marker's segment-mates.
    std::vector<method> skeletal;
    std::vector<std::vector<index_type>> segment_of(static_cast<std::size_t>(c.markers()));
    std::optional<gapless::skeleton::calibration<double>> calibrated;
    const auto calibration_start = std::chrono::steady_clock::now();
    if (const auto name = template_for(file); !name.empty() && !skeleton_names.empty()) try {
      calibrated = gapless::skeleton::calibrate(gapless::skeleton::templates::by_name(name), c);
    } catch (const std::exception& e) { // a template that does not fit this take: no third setting here
      std::cerr << file << ": " << name << " does not calibrate (" << e.what() << "), no skeleton methods\n";
    }
    if (calibrated) {
      const auto& calibration = *calibrated;
      const std::string name = calibration.skeleton.name;
      std::cerr << file << ": " << name << " calibrated, marker RMS " << calibration.rms_mm << " mm, "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - calibration_start).count() << " s\n";
      const fill::kinematic<double> kin{calibration.skeleton};
      for (const auto& n : skeleton_names) {
        if (n == "auto-t") skeletal.push_back(make(n, fill::automatic{}));
        if (n == "auto+kin") skeletal.push_back(make(n, fill::automatic{}.with(kin)));
        if (n == "kinematic") skeletal.push_back(make(n, kin));
      }
      const auto& b = calibration.skeleton;
      const auto columns = gapless::skeleton::marker_columns(b, c);
      for (std::size_t i = 0; i < columns.size(); ++i)
        if (columns[i] >= 0)
          for (std::size_t j = 0; j < columns.size(); ++j)
            if (columns[j] >= 0 && b.markers[j].segment == b.markers[i].segment)
              segment_of[static_cast<std::size_t>(columns[i])].push_back(columns[j]);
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
        const auto& segment = segment_of[static_cast<std::size_t>(tr.marker)];
        for (int setting = 0; setting < 3; ++setting) {
          if (setting == 1 && tr.neighbour < 0) continue;
          if (setting == 2 && segment.size() < 2) continue; // no template, or a segment of one marker (setting 0)
          clip<double> cut = c;
          std::vector<index_type> cut_markers{tr.marker};
          if (setting == 1) cut_markers.push_back(tr.neighbour);
          if (setting == 2) cut_markers = segment;
          for (index_type r = tr.begin; r < tr.end; ++r)
            for (const index_type j : cut_markers) cut.set_gap(r, j);
          error[setting][seconds_long]["trials"].second += 1;
          if (!skeletal.empty()) error[setting][seconds_long]["trials-t"].second += 1;
          fill::fill_options o;
          for (const index_type j : cut_markers) o.markers.push_back(c.marker_name(j));
          std::vector<const method*> run_here;
          for (const auto& m : all) run_here.push_back(&m);
          for (const auto& m : skeletal) run_here.push_back(&m);
          for (const method* mp : run_here) {
            const method& m = *mp;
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
  std::vector<std::string> rows;
  for (const auto& m : all) rows.push_back(m.name);
  rows.insert(rows.end(), skeleton_names.begin(), skeleton_names.end());
  for (int setting = 0; setting < 3; ++setting) {
    if (setting == 2 && error[2].empty()) continue;
    std::cout << (setting == 0   ? "\none marker missing"
                  : setting == 1 ? "\nwith its nearest neighbour missing too"
                                 : "\nwith every marker of its segment missing (recordings with a template)")
              << ": mean 3-D error over the gap (mm), trials per length in ()\n";
    std::cout << std::left << std::setw(10) << "method";
    for (const double l : lengths) std::cout << std::right << std::setw(11) << (std::to_string(l).substr(0, 4) + " s");
    std::cout << '\n';
    for (const auto& name : rows) {
      const method m{name, {}};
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
    if (!skeleton_names.empty()) {
      std::cout << "trials-t ";
      for (const double l : lengths) std::cout << std::right << std::setw(11) << error[setting][l]["trials-t"].second;
      std::cout << '\n';
      std::cout << "kin/auto ";
      for (const double l : lengths) {
        const auto& a = error[setting][l]["auto-t"];
        const auto& k = error[setting][l]["auto+kin"];
        std::ostringstream cell;
        cell << std::fixed << std::setprecision(2) << ((a.second && k.second) ? (k.first / k.second) / (a.first / a.second) : NAN);
        std::cout << std::right << std::setw(11) << cell.str();
      }
      std::cout << '\n';
    }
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
