// SPDX-License-Identifier: MIT
// Transition quality on real continuous recordings: a window of 0.1 … 0.8 s is cut out of a
// take for every marker at once, at random positions; the take before the window is sign a,
// the take after it sign b, and every transition policy rebuilds the window from them alone
// (it never sees the cut frames). The mean 3-D error against what the person did, over the
// markers that move at least 20 mm of path inside the window, is printed per policy and
// window length (docs/howto/splice.md and docs/design/transitions.md carry the table).
//
// Rotation space (splice::in_rotation_space, the rot-* policies) runs only on the recordings
// a built-in skeleton template fits (the first whose markers the take has and sees, as
// `gapless skeleton` chooses without --template), calibrated once per recording on the whole
// take; with --proposed also on the others, with a template proposed from the take's rigid
// clusters, reported apart. On those recordings a second table puts every policy chosen,
// marker space and rotation space, on the same windows and the same markers (the moving
// markers the body carries), with the drift of the distances between markers on one segment,
// the log dimensionless jerk of the fastest marker and the cost per transition.
// --rotation-trials N measures that table on the first N windows per file and length only.
//
// Usage: gapless-transition-accuracy DATA_DIR [--trials N] [--seed S] [--files A.c3d,...]
//        [--policies spline,min-jerk,rot-c2,...] [--proposed] [--rotation-trials N] [--csv]
#include <gapless/interp.hpp>
#include <gapless/markers/names.hpp>
#include <gapless/metrics.hpp>
#include <gapless/rotation.hpp>
#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/propose.hpp>
#include <gapless/skeleton/template.hpp>
#include <gapless/splice.hpp>
#include <gapless/splice/rotation_space.hpp>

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
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using gapless::clip;
using gapless::index_type;
namespace splice = gapless::splice;
namespace interp = gapless::interp;
namespace sk = gapless::skeleton;
namespace rot = gapless::rotation;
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

/// A rotation-space policy, made per recording from its calibrated body.
struct rotation_policy {
  std::string name;
  std::function<policy(const sk::body<double>&)> make_for;
};

template <class R>
rotation_policy in_rotation_space(std::string name) {
  return {name, [name](const sk::body<double>& b) {
            splice::in_rotation_space<R> p;
            p.body = b; // defaults otherwise: IK from the take's ends, the library's context per interpolant
            return make(name, std::move(p));
          }};
}

std::vector<rotation_policy> rotation_policies() {
  return {
      in_rotation_space<rot::euler_lerp_interpolant<double>>("rot-euler"), // intrinsic XYZ, the interpolant's default
      in_rotation_space<rot::slerp_interpolant<double>>("rot-slerp"),
      in_rotation_space<rot::squad_interpolant<double>>("rot-squad"),
      in_rotation_space<rot::bspline_interpolant<double>>("rot-bspline"),
      in_rotation_space<rot::c2_spline_interpolant<double>>("rot-c2"),
  };
}

/// The first built-in template whose every marker `take` has and sees at least once: the
/// choice `gapless skeleton` makes without --template. None when no built-in template fits.
std::optional<sk::skeleton_template> builtin_template(const clip<double>& take) {
  std::set<std::string> seen;
  for (index_type m = 0; m < take.markers(); ++m) {
    if (!take.is_position(m)) continue;
    for (index_type r = 0; r < take.frames(); ++r)
      if (!take.is_gap(r, m)) {
        seen.insert(gapless::markers::marker_label(take.marker_name(m)));
        break;
      }
  }
  for (const auto& name : sk::templates::names()) {
    auto t = sk::templates::by_name(name);
    bool fits = true;
    for (const auto& s : t.segments)
      for (const auto& m : s.markers) fits = fits && seen.contains(gapless::markers::marker_label(m));
    if (fits) return t;
  }
  return std::nullopt;
}

struct mean_of {
  double sum = 0;
  int count = 0;
  void add(double v) { sum += v, ++count; }
  double mean() const { return count > 0 ? sum / count : std::numeric_limits<double>::quiet_NaN(); }
};

/// The windows of the recordings with a body: every policy on the same windows and markers.
struct subset {
  std::string title;
  std::vector<std::string> files;                          ///< one line per recording
  std::map<double, std::map<std::string, mean_of>> error;  ///< [length][policy], mm per window
  std::map<double, std::map<std::string, mean_of>> drift;  ///< max |d − d at a's last row| over segment pairs
  std::map<double, std::map<std::string, mean_of>> spread; ///< max (max d − min d) inside the window
  std::map<double, std::map<std::string, mean_of>> ldlj;   ///< of the fastest marker; "truth" for the recording
  std::map<std::string, mean_of> ms;                       ///< per transition
  std::map<std::string, int> unmade;                       ///< windows where a policy made none of the markers
  std::map<double, int> windows;
  std::map<std::string, std::map<double, std::map<std::string, mean_of>>> per_file; ///< [file][length][policy]
  long moving = 0, excluded = 0;                           ///< moving marker-windows (markers in mm), those not on the body
};

std::string cell(double v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(std::isfinite(v) && std::abs(v) < 10 ? 2 : 1) << v;
  return out.str();
}

std::string length_label(double l) { return std::to_string(l).substr(0, 3) + " s"; }

void print_subset(const subset& s, const std::vector<std::string>& names, const std::vector<double>& lengths) {
  if (s.files.empty()) return;
  std::cout << '\n' << s.title << '\n';
  for (const auto& f : s.files) std::cout << "  " << f << '\n';
  std::cout << "mean 3-D error (mm) over the moving markers the body carries (" << s.excluded << " of " << s.moving
            << " moving marker-windows excluded: not on the body)\n";
  std::cout << std::left << std::setw(14) << "policy";
  for (const double l : lengths) std::cout << std::right << std::setw(9) << length_label(l);
  std::cout << '\n';
  for (const auto& n : names) {
    std::cout << std::left << std::setw(14) << n;
    for (const double l : lengths) {
      const auto row = s.error.find(l);
      const auto e = row == s.error.end() || !row->second.contains(n) ? mean_of{} : row->second.at(n);
      std::cout << std::right << std::setw(9) << cell(e.mean());
    }
    std::cout << '\n';
  }
  std::cout << std::left << std::setw(14) << "windows";
  for (const double l : lengths) std::cout << std::right << std::setw(9) << (s.windows.contains(l) ? s.windows.at(l) : 0);
  std::cout << '\n';
  for (const auto& [n, k] : s.unmade) std::cout << n << " made none of the markers in " << k << " windows (left out of its means)\n";
  std::cout << "segment drift (mm): the largest change, over segment pairs, of a distance against a's last row (drift)\n"
               "and within the window (in-win); LDLJ of the fastest marker's speed, window and 2 rows each side; ms per transition\n";
  std::cout << std::left << std::setw(14) << "policy";
  for (const char* h : {"drift 0.5", "drift 0.8", "in-win 0.8", "LDLJ 0.5", "LDLJ 0.8", "ms"}) std::cout << std::right << std::setw(11) << h;
  std::cout << '\n';
  const auto get = [](const std::map<double, std::map<std::string, mean_of>>& m, double l, const std::string& n) {
    const auto row = m.find(l);
    return row == m.end() || !row->second.contains(n) ? std::numeric_limits<double>::quiet_NaN() : row->second.at(n).mean();
  };
  std::vector<std::string> rows = names;
  rows.emplace_back("truth");
  for (const auto& n : rows) {
    std::cout << std::left << std::setw(14) << (n == "truth" ? "recording" : n);
    for (const double v : {get(s.drift, 0.5, n), get(s.drift, 0.8, n), get(s.spread, 0.8, n), get(s.ldlj, 0.5, n), get(s.ldlj, 0.8, n)})
      std::cout << std::right << std::setw(11) << cell(v);
    std::cout << std::right << std::setw(11) << (s.ms.contains(n) ? cell(s.ms.at(n).mean()) : std::string("-")) << '\n';
  }
}

constexpr const char* usage = "usage: gapless-transition-accuracy DATA_DIR [--trials N] [--seed S] [--files A.c3d,...] "
                              "[--policies spline,min-jerk,rot-c2,...] [--proposed] [--rotation-trials N] [--csv]\n";

int run(int argc, char** argv) {
  // The options of this program alone; the rest is the accuracy programs' common command line.
  bool with_proposed = false;
  int rotation_trials = -1;
  std::vector<char*> common;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (i > 0 && a == "--proposed") with_proposed = true;
    else if (i > 0 && a == "--rotation-trials" && i + 1 < argc) rotation_trials = std::atoi(argv[++i]);
    else common.push_back(argv[i]);
  }
  gapless::examples::accuracy_args args;
  args.files = {"M1_02_v2_gest1_sample0.c3d", "ART-Human_hands_real_no6dof.c3d", "test1.c3d",
                                 "Vicon.c3d", "golfswing1.c3d", "Sample_Jump2.c3d", "kinematics_tennis_serve.c3d",
                                 "shd01.c3d"};
  if (const auto status = gapless::examples::parse_accuracy_args(static_cast<int>(common.size()), common.data(), usage, "--policies", args))
    return *status;
  if (rotation_trials < 0) rotation_trials = args.trials;
  const auto wanted = [&](const std::string& name) {
    return args.chosen.empty() || std::find(args.chosen.begin(), args.chosen.end(), name) != args.chosen.end();
  };
  std::vector<policy> all;
  for (auto& p : policies())
    if (wanted(p.name)) all.push_back(std::move(p));
  std::vector<rotation_policy> rotation;
  for (auto& p : rotation_policies())
    if (wanted(p.name)) rotation.push_back(std::move(p));
  if (all.empty() && rotation.empty()) {
    std::cerr << "--policies names none of the policies\n";
    return 2;
  }
  std::vector<std::string> subset_names;
  for (const auto& p : all) subset_names.push_back(p.name);
  for (const auto& p : rotation) subset_names.push_back(p.name);

  const std::vector<double> lengths{0.1, 0.2, 0.3, 0.5, 0.8};
  std::map<double, std::map<std::string, std::pair<double, int>>> error; // [length][policy] = (sum, count)
  std::map<std::string, std::map<std::string, double>> per_file;         // [file][policy] at 0.5 s
  std::map<std::string, double> seconds;
  subset builtin, proposed;
  builtin.title = "rotation space against marker space: the recordings a built-in template fits, calibrated once on the whole take";
  proposed.title = "rotation space against marker space: the other recordings, with a template proposed from the take (--proposed)";
  for (const auto& file : args.files) {
    const auto rec = gapless::c3d::read(args.dir / file);
    const clip<double>& c = rec.points;

    // The body, when rotation space is asked for and a template fits (or one is proposed).
    std::optional<sk::body<double>> body;
    subset* into = nullptr;
    if (!rotation.empty()) {
      auto t = builtin_template(c);
      into = &builtin;
      if (!t && with_proposed) try {
          t = sk::propose_template(c).proposed;
          into = &proposed;
        } catch (const std::exception& e) {
          std::cerr << file << ": no template proposed (" << e.what() << ")\n";
        }
      if (t) try {
          const auto start = std::chrono::steady_clock::now();
          const auto calibrated = sk::calibrate(*t, c);
          body = calibrated.skeleton;
          const auto columns = sk::marker_columns(*body, c);
          const auto on = std::count_if(columns.begin(), columns.end(), [](index_type k) { return k >= 0; });
          std::ostringstream line;
          line << file << ": " << t->name << ", " << on << " of " << c.markers() << " points on the body, calibration RMS "
               << cell(calibrated.rms_mm) << " mm, "
               << cell(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()) << " s";
          into->files.push_back(line.str());
          std::cerr << line.str() << '\n';
        } catch (const std::exception& e) {
          std::cerr << file << ": " << t->name << " does not calibrate (" << e.what() << "), no rotation-space policies\n";
        }
    }
    std::vector<policy> turned;
    std::vector<bool> on_body(static_cast<std::size_t>(c.markers()), false);
    std::vector<std::pair<index_type, index_type>> segment_pairs;
    if (body) {
      for (const auto& p : rotation) turned.push_back(p.make_for(*body));
      const auto columns = sk::marker_columns(*body, c);
      for (const index_type k : columns)
        if (k >= 0) on_body[static_cast<std::size_t>(k)] = true;
      for (std::size_t i = 0; i < columns.size(); ++i)
        for (std::size_t j = i + 1; j < columns.size(); ++j)
          if (body->markers[i].segment == body->markers[j].segment && columns[i] >= 0 && columns[j] >= 0)
            segment_pairs.emplace_back(columns[i], columns[j]);
    }

    std::mt19937 rng(args.seed);
    for (const double window_s : lengths) {
      const auto len = std::max<index_type>(1, static_cast<index_type>(std::lround(window_s * c.rate())));
      const index_type margin = std::max<index_type>(10, len / 2);
      if (len + 2 * margin >= c.frames()) continue;
      for (int t = 0; t < args.trials; ++t) {
        const index_type begin = std::uniform_int_distribution<index_type>(margin, c.frames() - len - margin)(rng);
        const index_type end = begin + len;
        std::vector<index_type> moving;
        std::vector<bool> complete(static_cast<std::size_t>(c.markers()), true);
        for (index_type m = 0; m < c.markers(); ++m) {
          for (index_type r = begin - 1; r <= end && complete[static_cast<std::size_t>(m)]; ++r)
            complete[static_cast<std::size_t>(m)] = !c.is_gap(r, m);
          if (complete[static_cast<std::size_t>(m)] && gapless::metrics::path_length(c.marker(m).middleRows(begin - 1, len + 2)) >= 20.0)
            moving.push_back(m);
        }
        if (moving.empty()) continue;
        const sign a = splice::whole_take(c.sub_clip(0, begin));
        const sign b = splice::whole_take(c.sub_clip(end, c.frames()));
        error[window_s]["trials"].second += 1;

        // The same windows for marker and rotation space: the moving markers on the body, the
        // segment pairs seen throughout, the fastest of those markers.
        const bool compared = body && t < rotation_trials;
        std::vector<index_type> shared;
        std::vector<std::pair<index_type, index_type>> pairs;
        index_type fastest = -1;
        if (compared) {
          double longest = 0;
          for (const index_type m : moving)
            if (on_body[static_cast<std::size_t>(m)]) {
              shared.push_back(m);
              const double path = gapless::metrics::path_length(c.marker(m).middleRows(begin - 1, len + 2));
              if (path > longest) longest = path, fastest = m;
            }
          for (const auto& [p, q] : segment_pairs)
            if (complete[static_cast<std::size_t>(p)] && complete[static_cast<std::size_t>(q)]) pairs.emplace_back(p, q);
        }
        const bool scored = compared && !shared.empty();
        if (scored) {
          into->windows[window_s] += 1;
          for (const index_type m : moving)
            if (c.is_position(m)) into->moving += 1, into->excluded += on_body[static_cast<std::size_t>(m)] ? 0 : 1;
        }
        const auto score = [&](const std::string& name, const matrix& made, double ms) {
          double sum = 0;
          index_type n = 0;
          for (const index_type m : shared)
            for (index_type r = 0; r < len; ++r) {
              const double e = (made.block(r, 3 * m, 1, 3).transpose() - c.position(begin + r, m)).norm();
              if (std::isfinite(e)) sum += e, ++n;
            }
          if (n == 0) {
            into->unmade[name] += 1;
            return;
          }
          if (name != "truth") {
            into->error[window_s][name].add(sum / double(n));
            into->per_file[file][window_s][name].add(sum / double(n));
            into->ms[name].add(ms);
          }
          double drift = 0, spread = 0;
          for (const auto& [p, q] : pairs) {
            const double at_a = (c.position(begin - 1, p) - c.position(begin - 1, q)).norm();
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            for (index_type r = 0; r < len; ++r) {
              const double d = (made.block(r, 3 * p, 1, 3) - made.block(r, 3 * q, 1, 3)).norm();
              if (!std::isfinite(d)) continue;
              drift = std::max(drift, std::abs(d - at_a));
              lo = std::min(lo, d), hi = std::max(hi, d);
            }
            if (hi >= lo) spread = std::max(spread, hi - lo);
          }
          if (!pairs.empty()) {
            into->drift[window_s][name].add(drift);
            into->spread[window_s][name].add(spread);
          }
          // The fastest marker's path: 2 recorded rows of a, the window, 2 recorded rows of b.
          Eigen::MatrixXd path(len + 4, 3);
          path.topRows(2) = c.marker(fastest).middleRows(begin - 2, 2);
          path.middleRows(2, len) = made.middleCols(3 * fastest, 3);
          path.bottomRows(2) = c.marker(fastest).middleRows(end, 2);
          if (path.allFinite()) {
            const auto speed = gapless::metrics::speed_profile(path, c.rate());
            if (std::any_of(speed.begin(), speed.end(), [](double v) { return v > 0; }))
              into->ldlj[window_s][name].add(gapless::metrics::ldlj(speed, c.rate()));
          }
        };
        if (scored) score("truth", c.data().middleRows(begin, len), 0);

        for (const auto& p : all) {
          const auto start = std::chrono::steady_clock::now();
          const matrix made = p.run(a, b, len);
          const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          seconds[p.name] += took;
          if (scored) score(p.name, made, 1e3 * took);
          double sum = 0;
          index_type n = 0;
          for (index_type m : moving)
            for (index_type r = 0; r < len; ++r) {
              const double e = (made.block(r, 3 * m, 1, 3).transpose() - c.position(begin + r, m)).norm();
              if (std::isfinite(e)) sum += e, ++n;
            }
          if (n == 0) continue;
          auto& e = error[window_s][p.name];
          e.first += sum / double(n);
          e.second += 1;
          if (window_s == 0.5) per_file[file][p.name] += sum / double(n) / args.trials;
        }
        if (!scored) continue;
        for (const auto& p : turned) {
          const auto start = std::chrono::steady_clock::now();
          const matrix made = p.run(a, b, len);
          const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          seconds[p.name] += took;
          score(p.name, made, 1e3 * took);
        }
      }
    }
  }
  if (!all.empty()) {
    std::cout << "mean 3-D error over the window (mm), markers moving >= 20 mm in it; " << args.trials
              << " windows per file and length\n";
    std::cout << std::left << std::setw(14) << "policy";
    for (const double l : lengths) std::cout << std::right << std::setw(9) << length_label(l);
    std::cout << '\n';
    for (const auto& p : all) {
      std::cout << std::left << std::setw(14) << p.name;
      for (const double l : lengths) {
        const auto& e = error[l][p.name];
        std::cout << std::right << std::setw(9) << cell(e.second ? e.first / e.second : NAN);
      }
      std::cout << '\n';
    }
    std::cout << std::left << std::setw(14) << "windows";
    for (const double l : lengths) std::cout << std::right << std::setw(9) << error[l]["trials"].second;
    std::cout << '\n';
  }
  if (!rotation.empty()) {
    if (builtin.files.empty()) std::cout << "\nno recording here fits a built-in skeleton template: no rotation-space policies\n";
    if (rotation_trials < args.trials)
      std::cout << "\n(rotation space against marker space on the first " << rotation_trials << " windows per file and length)";
    print_subset(builtin, subset_names, lengths);
    print_subset(proposed, subset_names, lengths);
  }
  if (args.csv) {
    for (const auto& [file, row] : per_file)
      for (const auto& [name, e] : row) std::cout << "file0.5," << file << ',' << name << ',' << e << '\n';
    for (const auto& [name, s] : seconds) std::cout << "time," << name << ',' << s << '\n';
    for (const subset* s : {&builtin, &proposed})
      for (const auto& [file, by_length] : s->per_file)
        for (const auto& [l, row] : by_length)
          for (const auto& [name, e] : row)
            std::cout << (s == &builtin ? "body," : "proposed,") << file << ',' << length_label(l) << ',' << name << ','
                      << e.mean() << ',' << e.count << '\n';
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
