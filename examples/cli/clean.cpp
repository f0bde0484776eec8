// SPDX-License-Identifier: MIT
// gapless clean IN.c3d OUT.c3d [--config FILE.json] [--print-config]
// relabel → (with a skeleton template: calibrate, relabel by the body) → fill → despike →
// low-pass → virtual markers → floor and heading, one report per stage. The JSON config names
// every option; `--print-config` prints the defaults. With a folder IN, every *.c3d in it:
// gapless clean [--config FILE.json] DIR -o OUTDIR [--jobs N] [--report FILE.json] [--overwrite] (batch.hpp).
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <gapless/fill.hpp>
#include <gapless/filter.hpp>
#include <gapless/geometry.hpp>
#include <gapless/markers/relabel.hpp>
#include <gapless/skeleton/labels.hpp>

#include "batch.hpp"
#include "checks.hpp"
#include "clean.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "filters.hpp"
#include "json_text.hpp"
#include "methods.hpp"
#include "skeleton_solve.hpp"
#include "take_report.hpp"

namespace gapless::cli {

using json = nlohmann::json;

/// Every option of `gapless clean`, with its default.
json default_clean_config() {
  return json::parse(R"({
  "relabel": {"enabled": true, "max_pair_distance_mm": 600, "swap_ratio": 0.2, "min_jump_mm": 8,
              "noise_factor": 5, "duplicate_mm": 4, "duplicate_fraction": 0.15},
  "skeleton": {"template": "", "relabel": true, "fill": true},
  "fill": {"enabled": true, "method": "auto", "donors": [], "max_gap_frames": 200, "edges": "leave",
           "min_valid_samples": 2},
  "despike": {"enabled": true, "method": "local-cubic", "half_window": 5, "sigmas": 3},
  "lowpass": {"enabled": true, "cutoff_hz": 6, "order": 4, "padding": "matlab"},
  "virtual_markers": [],
  "floor": {"enabled": false, "height_mm": null, "markers": [], "percentile": 1, "clearance_mm": 0},
  "heading": {"enabled": false, "angle_deg": null, "left": "LSHO", "right": "RSHO"}
})");
}

namespace {

/// `user` laid over `defaults`, refusing keys the defaults do not have (a typo is an error,
/// not a silently ignored option). Arrays and nulls are replaced whole.
json merged(const json& defaults, const json& user, const std::string& where) {
  if (!user.is_object() || !defaults.is_object()) return user;
  json out = defaults;
  for (const auto& [key, value] : user.items()) {
    if (!defaults.contains(key))
      throw usage_error("config: unknown option \"" + where + key + "\" (gapless clean --print-config lists them)");
    out[key] = defaults[key].is_object() ? merged(defaults[key], value, where + key + ".") : value;
  }
  return out;
}

template <class T>
T get(const json& j, const char* key, const std::string& where) {
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw usage_error("config: \"" + where + "." + key + "\" is missing or of the wrong type (gapless clean --print-config shows it)");
  }
}

Eigen::Vector3d vector3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw usage_error("config: \"" + where + "\" must be an array of 3 numbers (mm)");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

} // namespace

json clean_config(const json& user) {
  if (!user.is_object()) check_clean_config(user); // refuses it in words: the config is an object
  return merged(default_clean_config(), user, "");
}

c3d::recording clean_recording(c3d::recording rec, const json& config, std::ostream& log, take_report* details) {
  clip<double>& c = rec.points;
  check_clean_config(config, c.rate());
  changed_samples changed(c); // for the residual words
  const auto before = report_gaps(c);
  log << "input: " << c.markers() << " markers, " << c.frames() << " frames at " << c.rate() << " Hz; "
       << before.total_gaps() << " gaps, " << before.total_missing() << " missing marker-frames\n";

  // A relabelling stage's changes, one line each, and its clip taken over.
  const auto relabelled = [&](const std::string& stage, markers::relabel_result<double> result) {
    log << '[' << stage << "] " << result.report.changes.size() << " changes\n";
    if (details) details->add(stage, result.report, c);
    for (const auto& ch : result.report.changes)
      log << "  " << (ch.what == markers::label_change::kind::swap ? "swapped " : "removed ") << ch.marker
          << (ch.what == markers::label_change::kind::swap ? " <-> " : " (sat on ") << ch.other
          << (ch.what == markers::label_change::kind::swap ? "" : ")") << " frames " << c.frame_number(ch.begin) << "-"
          << c.frame_number(ch.end - 1) << '\n';
    changed.note(c, result.clip);
    c = std::move(result.clip);
  };
  if (const auto& r = config["relabel"]; get<bool>(r, "enabled", "relabel")) {
    const markers::relabel_options o{.max_pair_distance_mm = get<double>(r, "max_pair_distance_mm", "relabel"),
                                     .swap_ratio = get<double>(r, "swap_ratio", "relabel"),
                                     .min_jump_mm = get<double>(r, "min_jump_mm", "relabel"),
                                     .noise_factor = get<double>(r, "noise_factor", "relabel"),
                                     .duplicate_fraction = get<double>(r, "duplicate_fraction", "relabel"),
                                     .duplicate_mm = get<double>(r, "duplicate_mm", "relabel")};
    relabelled("relabel", markers::repair_labels(c, o));
  }
  // The skeleton: calibrated to the take as relabelled so far; it decides the swaps hidden in
  // gaps (skeleton::repair_labels) and knows the bones every fill must keep.
  std::optional<skeleton::body<double>> body;
  const auto& sk = config["skeleton"];
  if (const auto name = get<std::string>(sk, "template", "skeleton"); !name.empty()) {
    const auto t = [&] {
      try {
        return choose_template(name, &c, "the take");
      } catch (const usage_error& e) {
        throw usage_error(std::string("config: \"skeleton.template\": ") + e.what());
      }
    }();
    auto calibration = calibrate_take(t, c, -1);
    log << "[skeleton] " << t.name << " calibrated: " << calibration.skeleton.joints.size() << " joints, marker RMS "
        << std::fixed << std::setprecision(2) << calibration.rms_mm << " mm" << std::defaultfloat << std::setprecision(6) << '\n';
    if (details)
      details->add("skeleton", t.name + " calibrated to the take",
                   {{"joints", double(calibration.skeleton.joints.size())}, {"marker_rms_mm", calibration.rms_mm}});
    body = std::move(calibration.skeleton);
    if (get<bool>(sk, "relabel", "skeleton")) relabelled("relabel by skeleton", skeleton::repair_labels(*body, c));
  }
  if (const auto& f = config["fill"]; get<bool>(f, "enabled", "fill")) {
    const auto edges = get<std::string>(f, "edges", "fill");
    if (!edge_names.contains(edges)) throw usage_error("config: \"fill.edges\" must be leave, hold or extrapolate");
    const fill::fill_options o{.max_gap_frames = get<index_type>(f, "max_gap_frames", "fill"),
                               .edges = edge_names.at(edges),
                               .min_valid_samples = get<index_type>(f, "min_valid_samples", "fill")};
    const auto method = get<std::string>(f, "method", "fill");
    const auto donors = get<std::vector<std::string>>(f, "donors", "fill");
    auto result = body && get<bool>(sk, "fill", "skeleton") ? fill_with_skeleton(method, donors, *body, c, o)
                                                            : fill_named(method, donors, c, o);
    log << "[fill] ";
    print_fill_report(log, c, result.report, false);
    if (details) details->add("fill", result.report, c);
    changed.note(c, result.clip);
    c = std::move(result.clip);
  }
  if (const auto& d = config["despike"]; get<bool>(d, "enabled", "despike")) {
    const auto method = get<std::string>(d, "method", "despike");
    filter::filter_result<double> result;
    if (method == "hampel")
      result = hampel(c, {.half_window = get<index_type>(d, "half_window", "despike"), .sigmas = get<double>(d, "sigmas", "despike")});
    else if (method == "local-cubic")
      result = remove_spikes(c);
    else
      throw usage_error("config: \"despike.method\" must be hampel or local-cubic, got \"" + method + "\"");
    log << "[despike] " << result.report.filter << ": replaced " << result.report.replaced.size() << " samples"
        << left_alone_text(result.report.left_alone) << '\n';
    if (details) details->add("despike", result.report, c);
    changed.note(c, result.clip);
    c = std::move(result.clip);
  }
  if (const auto& l = config["lowpass"]; get<bool>(l, "enabled", "lowpass")) {
    const auto cutoff = get<double>(l, "cutoff_hz", "lowpass");
    const auto lowpass = filter::butterworth_lowpass<double>(get<int>(l, "order", "lowpass"), cutoff, c.rate());
    auto result = filtfilt(c, lowpass, padding_of(get<std::string>(l, "padding", "lowpass")));
    log << "[lowpass] " << cutoff << " Hz Butterworth, zero phase: " << result.report.filtered_runs << " runs filtered, "
         << result.report.skipped.size() << " too short, left as they were" << left_alone_text(result.report.left_alone)
         << '\n';
    if (details) details->add("lowpass", result.report, c);
    changed.note(c, result.clip);
    c = std::move(result.clip);
  }
  const auto& virtuals = config["virtual_markers"];
  if (!virtuals.is_array()) throw usage_error("config: \"virtual_markers\" must be an array");
  for (std::size_t i = 0; i < virtuals.size(); ++i) {
    const auto& v = virtuals[i];
    const std::string where = "virtual_markers[" + std::to_string(i) + "]";
    for (const auto& [key, value] : v.items())
      if (key != "name" && key != "donors" && key != "offset" && key != "reference_frame" && key != "position")
        throw usage_error("config: unknown option \"" + where + "." + key + "\"");
    fill::virtual_marker vm{.name = get<std::string>(v, "name", where), .donors = get<std::vector<std::string>>(v, "donors", where)};
    if (v.contains("offset")) vm.offset = vector3(v["offset"], where + ".offset");
    if (v.contains("reference_frame")) vm.reference_row = get<long>(v, "reference_frame", where) - c.frame_number(0);
    if (v.contains("position")) vm.reference_position = vector3(v["position"], where + ".position");
    auto result = fill::add_virtual_marker(c, vm);
    log << "[virtual] " << vm.name << " from " << vm.donors.size() << " donors: " << result.report.missing_rows
         << " frames without donors\n";
    if (details)
      details->add("virtual", vm.name + " from " + std::to_string(vm.donors.size()) + " donors",
                   {{"frames_without_donors", double(result.report.missing_rows)}});
    changed.note(c, result.clip);
    c = std::move(result.clip);
  }
  const auto& fl = config["floor"];
  const auto& hd = config["heading"];
  const bool floor_on = get<bool>(fl, "enabled", "floor"), heading_on = get<bool>(hd, "enabled", "heading");
  if (floor_on || heading_on) {
    geometry::floor_options floor{.height_mm = std::nullopt, .markers = get<std::vector<std::string>>(fl, "markers", "floor"),
                                  .percentile = get<double>(fl, "percentile", "floor"),
                                  .clearance_mm = get<double>(fl, "clearance_mm", "floor")};
    if (!fl["height_mm"].is_null()) floor.height_mm = get<double>(fl, "height_mm", "floor");
    if (!floor_on) floor.height_mm = 0.0; // no vertical shift
    std::optional<geometry::heading_options> heading;
    if (heading_on) {
      heading = geometry::heading_options{.left = get<std::string>(hd, "left", "heading"), .right = get<std::string>(hd, "right", "heading")};
      if (!hd["angle_deg"].is_null()) heading->angle_rad = get<double>(hd, "angle_deg", "heading") * std::numbers::pi / 180;
    }
    const double z0 = geometry::floor_height(c, floor);
    const double angle = heading ? geometry::heading_angle(c, *heading) : 0.0;
    const auto t = geometry::floor_and_heading(c, floor, heading);
    clip<double> moved = geometry::transformed(c, t);
    changed.note(c, moved);
    c = std::move(moved);
    move_force_plates(rec, t.rotation, t.translation);
    log << "[floor/heading] floor was at z = " << std::fixed << std::setprecision(1) << z0 << " mm, heading "
         << angle * 180 / std::numbers::pi << " deg; now floor 0, facing +y"
         << (rec.find_parameter("FORCE_PLATFORM", "CORNERS") ? "; force-plate corners moved with the markers" : "")
         << std::defaultfloat << std::setprecision(6) << left_alone_text(model_outputs(c)) << '\n';
    if (details)
      details->add("floor/heading", "moved to floor 0, facing +y",
                   {{"floor_was_mm", z0}, {"heading_was_deg", angle * 180 / std::numbers::pi}});
  }
  // The virtual markers get labels, descriptions, residuals (0: processed) and empty masks.
  const auto added = c.markers() - static_cast<index_type>(rec.labels.size());
  if (added > 0) {
    const index_type old_markers = c.markers() - added;
    rec.descriptions.resize(static_cast<std::size_t>(c.markers()), "virtual marker (gapless clean)");
    if (rec.residuals.size() > 0) rec.residuals.conservativeResize(Eigen::NoChange, c.markers());
    if (rec.camera_masks.size() > 0) rec.camera_masks.conservativeResize(Eigen::NoChange, c.markers());
    for (index_type m = old_markers; m < c.markers(); ++m)
      for (index_type r = 0; r < c.frames(); ++r) {
        if (rec.residuals.size() > 0) rec.residuals(r, m) = c.is_gap(r, m) ? -1.0f : 0.0f;
        if (rec.camera_masks.size() > 0) rec.camera_masks(r, m) = 0;
      }
  }
  rec.labels = c.marker_names();
  changed.mark(rec);
  const auto after = report_gaps(c);
  log << "output: " << c.markers() << " markers; " << after.total_gaps() << " gaps, " << after.total_missing()
       << " missing marker-frames\n";
  return rec;
}

namespace {

/// The configuration of --config FILE ("" for the defaults), checked whole.
json read_clean_config(const std::string& path) {
  json user = json::object();
  if (!path.empty()) {
    std::ifstream file(path);
    if (!file) throw usage_error("cannot read the config file " + path);
    try {
      user = json::parse(file);
    } catch (const json::parse_error& e) {
      throw usage_error("config " + path + " is not valid JSON (the error is at byte " + std::to_string(e.byte) + ")");
    }
  }
  auto config = clean_config(user);
  check_clean_config(config);
  return config;
}

/// `gapless clean IN OUT` on one take with a checked configuration, its report to `log`; in
/// a batch the reader's notes go to `log` too.
take_numbers clean_take(const json& config, const std::string& in, const std::string& out, std::ostream& log, bool batch,
                        take_report* details = nullptr) {
  auto rec = batch ? load_into_log(in, log) : load(in);
  const auto before = report_gaps(rec.points);
  const auto cleaned = clean_recording(std::move(rec), config, log, details);
  save(cleaned, in, out);
  log << "wrote " << out << '\n';
  const auto after = report_gaps(cleaned.points);
  return {.gaps_before = before.total_gaps(), .gaps_after = after.total_gaps(), .missing_before = before.total_missing(),
          .missing_after = after.total_missing(), .spikes = std::nullopt};
}

} // namespace

void run_clean(const clean_args& o) {
  if (o.print_config) {
    std::cout << json_text(default_clean_config(), 2) << '\n';
    return;
  }
  if (const batch_request batch{"clean", o.in, o.out, o.batch.output_dir, o.batch.report, o.batch.jobs, o.batch.overwrite, o.batch.json}; is_batch(batch)) {
    check_files({o.config}, {});
    const auto config = read_clean_config(o.config);
    run_batch(batch, [&config](const std::string& in, const std::string& out, std::ostream& log) {
      check_files({in}, {out});
      return clean_take(config, in, out, log, true);
    });
    return;
  }
  if (o.in.empty() || o.out.empty()) throw usage_error("clean needs IN.c3d and OUT.c3d");
  check_files({o.in, o.config}, {o.out, o.batch.report});
  const auto config = read_clean_config(o.config);
  run_reported("clean", o.in, o.out, o.batch.json, o.batch.report, [&](std::ostream& log, take_report* details) {
    return clean_take(config, o.in, o.out, log, false, details);
  });
}

} // namespace gapless::cli
