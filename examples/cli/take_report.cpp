// SPDX-License-Identifier: MIT
// The JSON of take_report.hpp: the library's report types, field by field.
#include "take_report.hpp"

#include <iostream>

#include <nlohmann/json.hpp>

#include <gapless/fill/report.hpp>
#include <gapless/filter/clip_filter.hpp>
#include <gapless/markers/relabel.hpp>

#include "batch.hpp"
#include "json_text.hpp"

namespace gapless::cli {

namespace {

const char* outcome_name(fill::gap_outcome o) {
  switch (o) {
  case fill::gap_outcome::filled: return "filled";
  case fill::gap_outcome::too_long: return "too_long";
  case fill::gap_outcome::edge_left: return "edge_left";
  case fill::gap_outcome::edge_too_long: return "edge_too_long";
  case fill::gap_outcome::no_valid_samples: return "no_valid_samples";
  case fill::gap_outcome::too_few_valid_samples: return "too_few_valid_samples";
  case fill::gap_outcome::method_declined: return "method_declined";
  case fill::gap_outcome::implausible: return "implausible";
  }
  return "filled";
}

/// Rows [begin, end) of `c` as the file's frames.
nlohmann::json frames_json(const clip<double>& c, index_type begin, index_type end) {
  return {{"first_frame", c.frame_number(begin)}, {"last_frame", c.frame_number(end - 1)}, {"frames", end - begin}};
}

} // namespace

struct take_report::body {
  nlohmann::json stages = nlohmann::json::array();
  nlohmann::json markers = nlohmann::json::array();
};

take_report::take_report() : body_(std::make_unique<body>()) {}
take_report::~take_report() = default;

void take_report::add(const std::string& stage, const fill::fill_report& r, const clip<double>& c) {
  nlohmann::json gaps = nlohmann::json::array();
  for (const auto& g : r.gaps) {
    nlohmann::json blend = nlohmann::json::array();
    for (const auto& b : g.blend) blend.push_back({{"method", b.method}, {"weight", b.weight}});
    nlohmann::json j = frames_json(c, g.gap.begin, g.gap.end);
    j.update({{"marker", g.marker},
              {"kind", to_string(g.gap.kind)},
              {"outcome", outcome_name(g.outcome)},
              {"outcome_text", to_string(g.outcome)},
              {"donors", g.donors},
              {"blend", blend},
              {"expected_error_mm", g.expected_error_mm ? nlohmann::json(*g.expected_error_mm) : nlohmann::json(nullptr)},
              {"trial_gaps", g.trial_gaps},
              {"implausibility", g.implausibility},
              {"note", g.note},
              {"description", fill::describe(g, c.first_frame())}});
    gaps.push_back(std::move(j));
  }
  body_->stages.push_back({{"stage", stage},
                           {"method", r.method},
                           {"summary", fill::summary(r)},
                           {"filled_gaps", r.filled_gaps()},
                           {"filled_frames", r.filled_frames()},
                           {"left_gaps", r.left_gaps()},
                           {"left_frames", r.left_frames()},
                           {"flagged_gaps", r.flagged_gaps()},
                           {"left_alone", r.left_alone},
                           {"gaps", gaps}});
}

void take_report::add(const std::string& stage, const filter::filter_report& r, const clip<double>& c) {
  nlohmann::json skipped = nlohmann::json::array(), replaced = nlohmann::json::array();
  for (const auto& s : r.skipped) {
    nlohmann::json j = frames_json(c, s.begin, s.end);
    j.update({{"marker", s.marker}, {"reason", s.reason}});
    skipped.push_back(std::move(j));
  }
  for (const auto& s : r.replaced)
    replaced.push_back({{"marker", s.marker}, {"frame", c.frame_number(s.row)}, {"axis", std::string(1, "xyz"[int(s.axis)])}});
  body_->stages.push_back({{"stage", stage},
                           {"filter", r.filter},
                           {"filtered_runs", r.filtered_runs},
                           {"bridged_gaps", r.bridged_gaps},
                           {"skipped", skipped},
                           {"replaced", replaced},
                           {"left_alone", r.left_alone}});
}

void take_report::add(const std::string& stage, const markers::relabel_report& r, const clip<double>& c) {
  nlohmann::json changes = nlohmann::json::array();
  for (const auto& ch : r.changes) {
    nlohmann::json j = frames_json(c, ch.begin, ch.end);
    j.update({{"kind", ch.what == markers::label_change::kind::swap ? "swap" : "jump"}, {"marker", ch.marker}, {"other", ch.other}});
    changes.push_back(std::move(j));
  }
  body_->stages.push_back({{"stage", stage}, {"changes", changes}});
}

void take_report::add(const std::string& stage, const std::string& text, const std::vector<std::pair<std::string, double>>& numbers) {
  nlohmann::json j = {{"stage", stage}, {"text", text}};
  for (const auto& [name, value] : numbers) j[name] = value;
  body_->stages.push_back(std::move(j));
}

void take_report::add_marker(const std::string& marker, index_type spikes, const std::string& lowpass, index_type runs_skipped) {
  body_->markers.push_back({{"marker", marker}, {"spikes", spikes}, {"lowpass", lowpass}, {"runs_skipped", runs_skipped}});
}

void take_report::emit(const std::string& command, const std::string& in, const std::string& out, const take_numbers& numbers,
                       bool to_stdout, const std::string& file) const {
  nlohmann::json j = {{"file", in},
                      {"output", out.empty() ? nlohmann::json(nullptr) : nlohmann::json(out)},
                      {"gaps_before", numbers.gaps_before},
                      {"gaps_after", numbers.gaps_after},
                      {"missing_before", numbers.missing_before},
                      {"missing_after", numbers.missing_after},
                      {"stages", body_->stages}};
  if (numbers.spikes) j["spikes"] = *numbers.spikes;
  if (!body_->markers.empty()) j["markers"] = body_->markers;
  emit_report(std::move(j), command, to_stdout, file);
}

void run_reported(const std::string& command, const std::string& in, const std::string& out, bool json,
                  const std::string& report_file, const reported_work& work) {
  if (!json && report_file.empty()) {
    work(std::cout, nullptr);
    return;
  }
  take_report details;
  const take_numbers numbers = work(json ? std::cerr : std::cout, &details);
  details.emit(command, in, out, numbers, json, report_file);
}

} // namespace gapless::cli
