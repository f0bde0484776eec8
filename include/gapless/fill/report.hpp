// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What a gap filler did: one record per gap, filled or not and why. Shared by every filling
/// method.

#include <concepts>
#include <optional>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/gaps.hpp"
#include "gapless/core/result.hpp"

namespace gapless::fill {

/// The fate of one gap.
enum class gap_outcome {
  filled,                ///< every sample of the gap now has a value
  too_long,              ///< longer than `max_gap_frames`: left NaN
  edge_left,             ///< a leading or trailing gap, and the edge policy is `leave`
  edge_too_long,         ///< a leading or trailing gap longer than `max_extrapolation_frames` (policy `extrapolate`)
  no_valid_samples,      ///< the marker has no valid frame at all
  too_few_valid_samples, ///< fewer valid frames than `min_valid_samples` or the method needs
  method_declined,       ///< the method could not fill it (`gap_record::note` says why)
  implausible            ///< filled, but the fill failed the plausibility check: left NaN
};

constexpr const char* to_string(gap_outcome o) noexcept {
  switch (o) {
  case gap_outcome::filled: return "filled";
  case gap_outcome::too_long: return "longer than the maximum gap";
  case gap_outcome::edge_left: return "at the edge (edge policy: leave)";
  case gap_outcome::edge_too_long: return "at the edge, longer than the extrapolation limit";
  case gap_outcome::no_valid_samples: return "marker has no valid sample";
  case gap_outcome::too_few_valid_samples: return "too few valid samples for the method";
  case gap_outcome::method_declined: return "the method could not fill it";
  case gap_outcome::implausible: return "implausible fill, left as a gap";
  }
  return "filled";
}

/// One gap of one marker and what happened to it.
struct gap_record {
  std::string marker;
  index_type marker_index = 0;
  gapless::gap gap;
  gap_outcome outcome = gap_outcome::filled;
  /// What the method used, when it chose something (e.g. "donor RFIN"), or why it declined;
  /// may be empty.
  std::string note{};
  /// Why the fill is implausible, with the numbers ("would move at 19.4 m/s; the marker never
  /// exceeds 5.7 m/s"); empty when the fill passed the check (or was not checked). Set on
  /// `implausible` gaps, and on filled ones kept by `plausibility_options::keep_implausible`.
  std::string implausibility{};
  /// The error the method expects for this fill, in mm, when it measured one (`automatic`:
  /// its validation error on trial gaps cut from the recording); empty when it has no evidence.
  std::optional<double> expected_error_mm{};
};

/// Every gap the filler met, in marker order then frame order.
struct fill_report {
  std::string method;
  std::vector<gap_record> gaps;
  /// Points the filler left alone because they are not positions (model outputs such as
  /// angles, forces, moments and powers; see `point_role`) and had gaps; name them in
  /// `fill_options::markers` to fill them.
  std::vector<std::string> left_alone{};

  /// Filled gaps whose fill failed the plausibility check and was kept on request.
  index_type flagged_gaps() const noexcept {
    index_type n = 0;
    for (const auto& g : gaps) n += g.outcome == gap_outcome::filled && !g.implausibility.empty();
    return n;
  }
  index_type filled_gaps() const noexcept { return count(true, false); }
  index_type left_gaps() const noexcept { return count(false, false); }
  index_type filled_frames() const noexcept { return count(true, true); }
  index_type left_frames() const noexcept { return count(false, true); }

private:
  index_type count(bool filled, bool frames) const noexcept {
    index_type n = 0;
    for (const auto& g : gaps)
      if ((g.outcome == gap_outcome::filled) == filled) n += frames ? g.gap.size() : 1;
    return n;
  }
};

/// A filled clip (`.clip`) and the report of how it was filled (`.report`): the shape every
/// clip stage returns (core/result.hpp).
template <std::floating_point Real>
using fill_result = gapless::result<Real, fill_report>;

} // namespace gapless::fill
