// SPDX-License-Identifier: MIT
#pragma once
// What `gapless fill`, `filter` and `clean` did to one take, gathered stage by stage from the
// library's report types for `--json` and `--report FILE.json` (docs/reference/reports.md).
// The JSON lives in take_report.cpp, so the commands need not compile nlohmann/json.

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gapless/core.hpp>

namespace gapless::fill {
struct fill_report;
} // namespace gapless::fill
namespace gapless::filter {
struct filter_report;
} // namespace gapless::filter
namespace gapless::markers {
struct relabel_report;
} // namespace gapless::markers

namespace gapless::cli {

struct take_numbers;

class take_report {
public:
  take_report();
  ~take_report();
  take_report(const take_report&) = delete;
  take_report& operator=(const take_report&) = delete;

  /// A stage that filled gaps: the method's `fill_report`, gap by gap (`c` gives the frame
  /// numbers).
  void add(const std::string& stage, const fill::fill_report& r, const clip<double>& c);
  /// A stage that filtered: the `filter_report` (runs skipped, samples replaced).
  void add(const std::string& stage, const filter::filter_report& r, const clip<double>& c);
  /// A stage that repaired labels: every swap and jump.
  void add(const std::string& stage, const markers::relabel_report& r, const clip<double>& c);
  /// Any other stage: its line of the log and its numbers by name (units in the names).
  void add(const std::string& stage, const std::string& text, const std::vector<std::pair<std::string, double>>& numbers = {});
  /// A row of `gapless filter`'s per-marker table: samples despiked, the low-pass (in words:
  /// "6 Hz", "spline (gcv)", "(model output)"), valid runs too short to filter.
  void add_marker(const std::string& marker, index_type spikes, const std::string& lowpass, index_type runs_skipped);

  /// The report of `command` on `in` (`out`: the file written, "" when none), printed on
  /// stdout when `to_stdout` and written to `file` unless it is empty.
  void emit(const std::string& command, const std::string& in, const std::string& out, const take_numbers& numbers,
            bool to_stdout, const std::string& file) const;

private:
  struct body;
  std::unique_ptr<body> body_;
};

/// The work of a single-file fill, filter or clean: its log to `log`, its stages to
/// `details` unless that is null.
using reported_work = std::function<take_numbers(std::ostream& log, take_report* details)>;

/// Runs `work` on one take: its log on stdout, or with `json` on stderr and the report of
/// `command` on stdout; the report is written to `report_file` too unless it is empty.
void run_reported(const std::string& command, const std::string& in, const std::string& out, bool json,
                  const std::string& report_file, const reported_work& work);

} // namespace gapless::cli
