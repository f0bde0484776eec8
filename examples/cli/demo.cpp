// SPDX-License-Identifier: MIT
// gapless demo OUTDIR [--seed N] [--methods A,B,...] — the whole mission on the synthetic
// signer: synth → clean → segment → splice every noun + adjective pair with several
// transition policies → compare each with the natural take; C3D files, a JSON report,
// SVG figures and HTML players in OUTDIR, and the comparison table on the terminal. A skeleton
// calibrated to the first take makes the rotation-space transitions ("rotation-c2", ...) and
// carries every spliced sentence as BVH.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <gapless/metrics.hpp>
#include <gapless/splice.hpp>

#include "checks.hpp"
#include "clean.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "json_text.hpp"
#include "methods.hpp"
#include "plot.hpp"
#include "rotation_transitions.hpp"
#include "segment.hpp"
#include "skeleton_bvh.hpp"
#include "skeleton_solve.hpp"
#include "synth_files.hpp"
#include "transitions.hpp"
#include "view.hpp"

namespace gapless::cli {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

/// JSON number, or null for NaN (a metric that had nothing to measure).
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// Mean and max distance (mm) between two clips of the same markers and frames, over the
/// samples valid in both.
std::pair<double, double> distance_to(const clip<double>& a, const clip<double>& b) {
  double sum = 0, max = 0;
  index_type n = 0;
  for (index_type m = 0; m < a.markers(); ++m) {
    const auto mb = b.find_marker(a.marker_name(m));
    if (!mb) continue;
    for (index_type r = 0; r < std::min(a.frames(), b.frames()); ++r) {
      if (a.is_gap(r, m) || b.is_gap(r, *mb)) continue;
      const double d = (a.position(r, m) - b.position(r, *mb)).norm();
      sum += d;
      max = std::max(max, d);
      ++n;
    }
  }
  return {n ? sum / double(n) : std::nan(""), max};
}

/// The demo's repair: the library's defaults, the floor where the thesis found it (700 mm
/// below zero, a known offset, as there are no foot markers to find it from), the heading
/// from the shoulders.
json demo_clean_config() {
  return clean_config(json::parse(R"({"floor": {"enabled": true, "height_mm": -700},
                                       "heading": {"enabled": true, "left": "LSHO", "right": "RSHO"}})"));
}

struct result_row {
  std::string pair, method;
  metrics::compare_report report;
  index_type transition_frames = 0;
};

void print_table(std::ostream& os, const std::vector<std::string>& methods, const std::vector<result_row>& rows,
                 std::size_t pairs) {
  os << "\nSpliced vs natural, mean over " << pairs << " noun + adjective pairs (lower is better; SPARC and LDLJ: "
        "closer to the natural take's is better)\n\n";
  os << std::left << std::setw(22) << "method" << std::right << std::setw(10) << "mean mm" << std::setw(10) << "DTW mm"
     << std::setw(10) << "max mm" << std::setw(11) << "|dT| s" << std::setw(11) << "peak v" << std::setw(11)
     << "dSPARC" << std::setw(10) << "dLDLJ" << std::setw(11) << "rigid mm" << '\n';
  os << std::string(106, '-') << '\n';
  for (const auto& method : methods) {
    double mean = 0, dtw = 0, max = 0, dt = 0, peak = 0, sparc = 0, ldlj = 0, rigid = 0;
    std::size_t n = 0;
    for (const auto& r : rows) {
      if (r.method != method) continue;
      const auto& c = r.report;
      mean += c.mean_mm;
      dtw += c.dtw_mean_mm;
      max += c.max_mm;
      dt += std::abs(c.duration_error_s);
      peak += c.peak_speed_ratio;
      sparc += c.sparc_spliced - c.sparc_natural;
      ldlj += c.ldlj_spliced - c.ldlj_natural;
      rigid += c.rigidity_drift_mm;
      ++n;
    }
    if (n == 0) continue;
    const double k = 1.0 / double(n);
    os << std::left << std::setw(22) << method << std::right << std::fixed << std::setprecision(1) << std::setw(10)
       << mean * k << std::setw(10) << dtw * k << std::setw(10) << max * k << std::setprecision(3) << std::setw(11)
       << dt * k << std::setprecision(2) << std::setw(11) << peak * k << std::setprecision(3) << std::setw(11)
       << sparc * k << std::setw(10) << ldlj * k << std::setprecision(2) << std::setw(11) << rigid * k << '\n';
  }
  os << std::defaultfloat << std::setprecision(6)
     << "\n|dT|: duration error; peak v: peak hand speed, spliced / natural; dSPARC, dLDLJ: spliced − natural;\n"
        "rigid: drift of marker pairs that are rigid in the natural take.\n";
}

/// The prefix of a rotation-space method in --methods.
constexpr std::string_view rotation_prefix = "rotation-";

/// The rotation-space method `method` names ("rotation-c2": "c2"), or empty for a marker-space one.
std::string rotation_method(const std::string& method) {
  return method.starts_with(rotation_prefix) ? method.substr(rotation_prefix.size()) : std::string();
}

/// Every method --methods may name, for its errors.
std::vector<std::string> demo_method_names() {
  auto out = transition_names;
  for (const auto& m : rotation_transition_names()) out.push_back(std::string(rotation_prefix) + m);
  return out;
}

/// `take` moved by `body` as a BVH file at `out` (millimetres).
void write_bvh(const skeleton::body<double>& body, const clip<double>& take, const fs::path& out) {
  const auto exported = to_bvh(body, solve_take(body, take), 1.0 / take.rate(), 1.0);
  std::ofstream file(out, std::ios::binary);
  file << bvh::write(exported.document, 6);
  if (!file.flush()) throw usage_error("cannot write \"" + out.string() + "\"");
}

} // namespace

void run_demo(const demo_args& o) {
  const auto started = std::chrono::steady_clock::now();
  const fs::path dir = o.dir, takes_dir = dir / "takes", clean_dir = dir / "clean", spliced_dir = dir / "spliced";
  const auto methods = split_names(o.methods);
  const auto known = demo_method_names();
  if (methods.empty())
    throw usage_error("--methods names no method; give one or more of " + joined(known) + ", comma-separated");
  for (std::size_t i = 0; i < methods.size(); ++i) {
    if (std::find(known.begin(), known.end(), methods[i]) == known.end())
      throw usage_error("--methods: unknown method \"" + methods[i] + "\"; the methods are " + joined(known));
    if (std::find(methods.begin(), methods.begin() + static_cast<std::ptrdiff_t>(i), methods[i]) != methods.begin() + static_cast<std::ptrdiff_t>(i))
      throw usage_error("--methods names " + methods[i] + " twice; name each method once");
  }
  check_output_folder(o.dir);
  for (const auto& d : {clean_dir, spliced_dir}) fs::create_directories(d);

  // 1. The session.
  const auto session = synth::session(o.seed);
  std::ostringstream synth_log;
  write_session(session, o.seed, takes_dir, synth_log);
  std::cout << "[synth] " << session.size() << " takes of the synthetic signer (seed " << o.seed << ") in "
            << takes_dir.string() << '\n';

  // 2. Repair every take; measure the repair against the ground truth.
  const json config = demo_clean_config();
  std::ofstream(clean_dir / "config.json") << json_text(config, 2) << '\n';
  std::map<std::string, clip<double>> clean;
  json repair = json::array();
  std::ofstream clean_log(clean_dir / "clean.log");
  for (const auto& t : session) {
    clean_log << "== " << t.name << '\n';
    auto cleaned = clean_recording(load(takes_dir / (t.name + ".c3d")), config, clean_log);
    save(cleaned, takes_dir / (t.name + ".c3d"), clean_dir / (t.name + ".c3d"));
    const auto [mean, max] = distance_to(cleaned.points, t.truth);
    index_type missing = 0;
    for (const auto& g : t.gaps) missing += g.last - g.first + 1;
    repair.push_back({{"take", t.name}, {"gaps", t.gaps.size()}, {"missing_samples", missing},
                      {"left_gaps", report_gaps(cleaned.points).total_gaps()}, {"error_mean_mm", number(mean)},
                      {"error_max_mm", number(max)}});
    clean[t.name] = std::move(cleaned.points);
  }
  double repair_mean = 0;
  std::size_t measured = 0;
  for (const auto& r : repair)
    if (r["error_mean_mm"].is_number()) repair_mean += r["error_mean_mm"].get<double>(), ++measured;
  std::cout << "[clean] " << session.size() << " takes repaired (relabel, fill, despike, 6 Hz low-pass, floor, heading): "
            << "mean distance to the ground truth " << std::fixed << std::setprecision(2)
            << repair_mean / double(std::max<std::size_t>(measured, 1)) << " mm; log in " << (clean_dir / "clean.log").string() << '\n'
            << std::defaultfloat << std::setprecision(6);

  // 3. Where each sign is: in the isolated takes, and the sentence in the natural ones.
  std::map<std::string, splice::sign<double>> signs;
  std::map<std::string, clip<double>> natural;
  json segmentation = json::array();
  index_type worst = 0;
  for (const auto& t : session) {
    const auto& c = clean.at(t.name);
    const auto b = find_sign_boundaries(c);
    const index_type truth_begin = t.parts.front().begin, truth_end = t.parts.back().end;
    worst = std::max({worst, std::abs(b.begin - truth_begin), std::abs(b.end - truth_end)});
    segmentation.push_back({{"take", t.name}, {"found", boundaries_json(c, b)},
                            {"truth_first_frame", c.frame_number(truth_begin)},
                            {"truth_last_frame", c.frame_number(truth_end - 1)}});
    if (t.signs.size() == 1) signs.emplace(t.signs[0], splice::trim(c, b, c.frames()));
    else natural.emplace(t.name, c.sub_clip(b.begin, b.end));
  }
  std::cout << "[segment] signs found in every take; at most " << worst << (worst == 1 ? " frame" : " frames")
            << " from where the signer signed them\n";

  // 4. The signer's skeleton: the built-in template that fits, calibrated to the first
  // isolated sign's take; it makes the rotation-space transitions and the BVH files.
  const auto first_sign = std::find_if(session.begin(), session.end(), [](const auto& t) { return t.signs.size() == 1; });
  const auto& calibration_take = clean.at(first_sign->name);
  const auto body = calibrate_take(choose_template("", &calibration_take, first_sign->name), calibration_take, -1);
  std::cout << "[skeleton] " << body.skeleton.name << " calibrated on " << first_sign->name << ": " << body.skeleton.joint_count()
            << " joints, " << body.skeleton.marker_count() << " markers, marker RMS " << std::fixed << std::setprecision(2)
            << body.rms_mm << " mm\n" << std::defaultfloat << std::setprecision(6);
  splice::concatenate_options splice_options;
  splice_options.resting_hands_own_timing = o.own_timing;
  const fs::path bvh_dir = dir / "bvh";
  fs::create_directories(bvh_dir);

  // 5. Splice every pair with every method; compare with the natural take.
  std::vector<result_row> rows;
  json results = json::array();
  for (const auto& [noun, adjective] : synth::natural_pairs()) {
    const std::string pair = synth::take_name({noun, adjective});
    const std::vector<splice::sign<double>> two{signs.at(noun), signs.at(adjective)};
    const std::vector<std::string> takes{(clean_dir / (synth::take_name({noun}) + ".c3d")).string(),
                                         (clean_dir / (synth::take_name({adjective}) + ".c3d")).string()};
    const auto& nat = natural.at(pair);
    metrics::compare_options co;
    co.speed_markers = {"RHAND", "LHAND"};
    for (const auto& method : methods) {
      const auto in_rotation = rotation_method(method);
      const auto s = concatenate_signs(two,
                                       in_rotation.empty() ? transition_named(method, transition_settings{})
                                                           : rotation_transition_named(in_rotation, body.skeleton, transition_settings{}),
                                       splice::duration::distance_rate{}, splice_options);
      const fs::path out = spliced_dir / (pair + "." + method + ".c3d");
      c3d::write(recording_of(s.clip), out);
      write_bvh(body.skeleton, s.clip, bvh_dir / (pair + "." + method + ".bvh"));
      auto annotations = sentence_json(s, takes, two);
      annotations["method"] = method;
      annotations["output"] = out.string();
      std::ofstream(spliced_dir / (pair + "." + method + ".json")) << json_text(annotations, 2) << '\n';
      result_row row{pair, method, metrics::compare(s.clip, nat, co), 0};
      for (const auto& p : s.parts)
        if (p.kind == splice::part_kind::transition) row.transition_frames += p.end - p.begin;
      results.push_back({{"pair", pair}, {"method", method}, {"spliced", out.string()},
                         {"transition_frames", row.transition_frames}, {"mean_mm", number(row.report.mean_mm)},
                         {"max_mm", number(row.report.max_mm)}, {"dtw_mean_mm", number(row.report.dtw_mean_mm)},
                         {"duration_error_s", row.report.duration_error_s},
                         {"peak_speed_ratio", number(row.report.peak_speed_ratio)},
                         {"sparc_spliced", number(row.report.sparc_spliced)},
                         {"sparc_natural", number(row.report.sparc_natural)},
                         {"ldlj_spliced", number(row.report.ldlj_spliced)},
                         {"ldlj_natural", number(row.report.ldlj_natural)},
                         {"rigidity_drift_mm", number(row.report.rigidity_drift_mm)}});
      rows.push_back(std::move(row));
    }
  }
  std::cout << "[splice] " << synth::natural_pairs().size() << " pairs × " << methods.size() << " methods into "
            << spliced_dir.string() << ", as BVH in " << bvh_dir.string() << '\n';

  // 6. Figures: every pair spliced (by `auto` when it ran) against the natural take, and
  // the repair of the marker that lost most samples.
  const fs::path figures = dir / "figures", natural_dir = dir / "natural";
  fs::create_directories(figures);
  fs::create_directories(natural_dir);
  const std::string shown = std::find(methods.begin(), methods.end(), "auto") != methods.end() ? "auto" : methods.front();
  std::size_t drawn = 0;
  for (const auto& [noun, adjective] : synth::natural_pairs()) {
    const std::string pair = synth::take_name({noun, adjective});
    const fs::path nat = natural_dir / (pair + ".c3d"), spliced = spliced_dir / (pair + "." + shown + ".c3d");
    c3d::write(recording_of(natural.at(pair)), nat);
    for (const char* kind : {"trajectories", "paths"}) {
      plot_request r;
      r.in = {spliced.string(), nat.string()};
      r.out = (figures / (pair + "." + kind + ".svg")).string();
      r.kind = kind;
      r.markers = "RHAND,LHAND";
      r.annotations = (spliced_dir / (pair + "." + shown + ".json")).string();
      r.labels = "spliced (" + shown + "),natural";
      r.title = pair + ": spliced (" + shown + ") vs natural";
      write_plot(r);
      ++drawn;
    }
  }
  {
    const auto& t = session.back();
    std::map<std::string, index_type> lost;
    for (const auto& g : t.gaps) lost[g.marker] += g.last - g.first + 1;
    const auto worst_marker = std::max_element(lost.begin(), lost.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    if (worst_marker != lost.end()) {
      plot_request r;
      r.in = {(clean_dir / (t.name + ".c3d")).string()};
      r.out = (figures / ("repair." + t.name + ".svg")).string();
      r.markers = worst_marker->first;
      r.raw = (takes_dir / (t.name + ".c3d")).string();
      r.labels = "repaired";
      r.title = t.name + ": " + worst_marker->first + " repaired (filled samples marked)";
      write_plot(r);
      ++drawn;
    }
  }
  std::cout << "[plot] " << drawn << " figures in " << figures.string() << '\n';

  // 7. Players: every pair spliced beside natural, in step, to watch at 100 % and 25 %.
  const fs::path players = dir / "players";
  fs::create_directories(players);
  std::ostringstream view_log;
  for (const auto& [noun, adjective] : synth::natural_pairs()) {
    const std::string pair = synth::take_name({noun, adjective});
    view_request r;
    r.in = (spliced_dir / (pair + "." + shown + ".c3d")).string();
    r.in2 = (natural_dir / (pair + ".c3d")).string();
    r.out = (players / (pair + ".html")).string();
    r.labels = "spliced (" + shown + "),natural";
    r.annotations = (spliced_dir / (pair + "." + shown + ".json")).string();
    r.title = pair + ": spliced (" + shown + ") vs natural";
    write_view(r, view_log);
  }
  std::cout << "[view] " << synth::natural_pairs().size() << " players (spliced beside natural) in " << players.string()
            << '\n';
  print_table(std::cout, methods, rows, synth::natural_pairs().size());

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::ofstream report(dir / "report.json");
  report << json_text(json{{"seed", o.seed}, {"methods", methods}, {"repair", repair}, {"segmentation", segmentation},
                           {"results", results}, {"seconds", seconds}},
                      2)
         << '\n';
  if (!report) throw usage_error("cannot write \"" + (dir / "report.json").string() + "\"");
  std::cout << "\nwrote " << (dir / "report.json").string() << " (" << std::fixed << std::setprecision(1) << seconds
            << " s)\n" << std::defaultfloat << std::setprecision(6);
}

} // namespace gapless::cli
