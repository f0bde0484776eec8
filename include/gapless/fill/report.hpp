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
#include "gapless/core/detail/numbers.hpp"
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

/// One member of a blend: a method's name and its weight (the weights of a blend sum to 1).
struct blend_share {
  std::string method;
  double weight = 0;
  friend bool operator==(const blend_share&, const blend_share&) = default;
};

/// One gap of one marker and what happened to it, as data; `describe` turns it into the
/// words the tool prints.
struct gap_record {
  std::string marker;
  index_type marker_index = 0;
  gapless::gap gap;
  gap_outcome outcome = gap_outcome::filled;
  /// The method's own words, for what the fields below do not hold (why PCA declined a gap,
  /// what a user's method did); usually empty.
  std::string note{};
  /// Why the fill is implausible, with the numbers ("would move at 19.4 m/s; the marker never
  /// exceeds 5.7 m/s"); empty when the fill passed the check (or was not checked). Set on
  /// `implausible` gaps, and on filled ones kept by `plausibility_options::keep_implausible`.
  std::string implausibility{};
  /// The error the method expects for this fill, in mm, when it measured one (`automatic`:
  /// its validation error on trial gaps cut from the recording); empty when it has no evidence.
  std::optional<double> expected_error_mm{};
  /// The markers the fill followed (pattern's donor, rigid body's and affine's donors).
  std::vector<std::string> donors{};
  /// `automatic`: the candidates the fill is the weighted mean of, the best first.
  std::vector<blend_share> blend{};
  /// `automatic`: how many trial gaps `expected_error_mm` was measured on (0: none fitted).
  index_type trial_gaps = 0;
};

/// What the method used for a filled gap, in words, from the record's fields: "donor RFIN",
/// "donors LASI RASI SACR", "rigid body 0.70 + pca 0.30; expected error 1.20 mm (on 6 trial
/// gaps)", the method's note; empty when there is nothing to say.
inline std::string used_text(const gap_record& g) {
  std::string s;
  const auto add = [&s](const std::string& part) {
    if (!part.empty()) s += (s.empty() ? "" : "; ") + part;
  };
  if (!g.donors.empty()) {
    std::string d = g.donors.size() == 1 ? "donor" : "donors";
    for (const auto& name : g.donors) d += " " + name;
    add(d);
  }
  std::string blend;
  for (const auto& b : g.blend) blend += (blend.empty() ? "" : " + ") + b.method + " " + gapless::detail::fixed(b.weight, 2);
  add(blend);
  if (g.expected_error_mm)
    add("expected error " + gapless::detail::fixed(*g.expected_error_mm, 2) + " mm" +
        (g.trial_gaps > 0 ? " (on " + std::to_string(g.trial_gaps) + " trial gaps)" : std::string()));
  else if (!g.blend.empty())
    add("no evidence of its error (no room for a trial gap)");
  add(g.note);
  return s;
}

/// One gap as the tool lists it: "filled RWRB frames 120-141 (22 frames, interior): donors
/// RWRA RFIN RELB" or "left   LTOE frames 1-40 (40 frames, leading): at the edge (edge
/// policy: leave)", with the implausibility when there is one. `first_frame` is the number of
/// the clip's row 0 (`clip::first_frame()`).
inline std::string describe(const gap_record& g, long first_frame = 1) {
  const bool filled = g.outcome == gap_outcome::filled;
  const std::string used = used_text(g);
  std::string what = filled ? (used.empty() ? std::string("filled") : used) : std::string(to_string(g.outcome));
  if (!filled && !used.empty()) what += " (" + used + ")";
  if (!g.implausibility.empty()) what += filled ? "; IMPLAUSIBLE, kept: " + g.implausibility : ": " + g.implausibility;
  return std::string(filled ? "filled " : "left   ") + g.marker + " frames " + std::to_string(first_frame + g.gap.begin) +
         "-" + std::to_string(first_frame + g.gap.end - 1) + " (" + std::to_string(g.gap.size()) + (g.gap.size() == 1 ? " frame, " : " frames, ") +
         to_string(g.gap.kind) + "): " + what;
}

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

/// The report in one line: "method rigid body (automatic donors): filled 12 gaps (340
/// marker-frames); left 2 gaps (61 marker-frames)", then the flagged fills and the model
/// outputs left alone.
inline std::string summary(const fill_report& r) {
  std::string s = "method " + r.method + ": filled " + std::to_string(r.filled_gaps()) + " gaps (" +
                  std::to_string(r.filled_frames()) + " marker-frames); left " + std::to_string(r.left_gaps()) + " gaps (" +
                  std::to_string(r.left_frames()) + " marker-frames)";
  if (r.flagged_gaps() > 0) s += "; " + std::to_string(r.flagged_gaps()) + " implausible fills kept on request (flagged)";
  return s + left_alone_text(r.left_alone);
}

/// A filled clip (`.clip`) and the report of how it was filled (`.report`): the shape every
/// clip stage returns (core/result.hpp).
template <std::floating_point Real>
using fill_result = gapless::result<Real, fill_report>;

} // namespace gapless::fill
