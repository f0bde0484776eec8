// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The one shape of what a clip stage returns: the clip it made and the report of what it did.

#include <concepts>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"

namespace gapless {

/// What every stage that transforms a clip returns: the new clip and the stage's report.
///
/// Filling (`fill::fill_result`, report `fill::fill_report`), clip filtering
/// (`filter::filter_result`, `filter::filter_report`) and adding a virtual marker
/// (`fill::virtual_marker_result`, `fill::virtual_marker_report`) all return this, so the next
/// stage reads `.clip` whatever the last one was, and `auto [out, report] = stage(in, ...)`
/// binds the same two things everywhere. The member is named for what it holds, not for what
/// the stage did to it (docs/design/decisions.md, "One order, one shape").
/// An aggregate; regular when `Report` is.
template <std::floating_point Real, class Report>
struct result {
  gapless::clip<Real> clip;
  Report report;
};

/// The words every report uses for the points a stage left alone because they are not
/// positions (model outputs: angles, forces, moments, powers): "; 2 model outputs (angles,
/// forces, moments, powers) left alone: LKneeAngles, LHipPower" (at most four names, then
/// "..."); empty for none.
inline std::string left_alone_text(const std::vector<std::string>& names) {
  if (names.empty()) return {};
  std::string s = "; " + std::to_string(names.size()) + " model output" + (names.size() == 1 ? "" : "s") +
                  " (angles, forces, moments, powers) left alone: ";
  for (std::size_t i = 0; i < names.size() && i < 4; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 4) s += ", ...";
  return s;
}

} // namespace gapless
