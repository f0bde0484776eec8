// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// What a gap filler did: one record per gap, filled or not and why. Shared by every filling
/// method.

#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/gaps.hpp"

namespace gapless::fill {

/// The fate of one gap.
enum class gap_outcome {
  filled,                ///< every sample of the gap now has a value
  too_long,              ///< longer than `max_gap_frames`: left NaN
  edge_left,             ///< a leading or trailing gap, and the edge policy is `leave`
  no_valid_samples,      ///< the marker has no valid frame at all
  too_few_valid_samples, ///< fewer valid frames than `min_valid_samples` or the method needs
  method_declined        ///< the method could not fill it (e.g. a donor missing too)
};

constexpr const char* to_string(gap_outcome o) noexcept {
  switch (o) {
  case gap_outcome::filled: return "filled";
  case gap_outcome::too_long: return "longer than the maximum gap";
  case gap_outcome::edge_left: return "at the edge (edge policy: leave)";
  case gap_outcome::no_valid_samples: return "marker has no valid sample";
  case gap_outcome::too_few_valid_samples: return "too few valid samples for the method";
  case gap_outcome::method_declined: return "the method could not fill it";
  }
  return "filled";
}

/// One gap of one marker and what happened to it.
struct gap_record {
  std::string marker;
  index_type marker_index = 0;
  gapless::gap gap;
  gap_outcome outcome = gap_outcome::filled;
  /// What the method used, when it chose something (e.g. "donor RFIN"); may be empty.
  std::string note{};
};

/// Every gap the filler met, in marker order then frame order.
struct fill_report {
  std::string method;
  std::vector<gap_record> gaps;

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

/// A filled clip and the report of how it was filled.
template <class Real>
struct fill_result {
  clip<Real> filled;
  fill_report report;
};

} // namespace gapless::fill
