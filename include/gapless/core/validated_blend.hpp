// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Validate and blend: the engine of `fill::automatic` and `splice::automatic`. Each of a list
/// of candidate methods rebuilds stretches of the recording that are known (trial gaps, trial
/// windows), is scored by its mean squared error there, and the best few are averaged with
/// weights 1 / (error + floor) — the model averaging of M. Tits's MocapRecovery (2018), with
/// the recording's own trials as the evidence. The rooms differ in what a trial is; what they
/// share, the ranking, the choice and the weighted mean, is here, once.
///
/// Candidates are the elements of a `std::tuple` of method values, so a user adds a method of
/// their own by adding its type to the list; nothing is looked up by name.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

namespace gapless {

/// One candidate in a blend: its place in the candidate list, the mean squared error it was
/// scored with (NaN without evidence) and its weight (the weights of a blend sum to 1).
struct blend_member {
  std::size_t candidate = 0;
  double mean_squared_error = std::numeric_limits<double>::quiet_NaN();
  double weight = 1;
};

/// Calls `fn(k, candidate)` for every element of the tuple `candidates`, k = 0, 1, … in order.
template <class Tuple, class Fn>
void for_each_candidate(Tuple&& candidates, Fn&& fn) {
  std::apply([&](auto&&... c) {
    std::size_t k = 0;
    (fn(k++, c), ...);
  }, std::forward<Tuple>(candidates));
}

/// Chooses the candidates of a blend.
///
/// With evidence (`mse` holds one score per candidate): the candidates with a finite score,
/// best first (ties in list order), are offered to `make(k)` in turn until `combine` of them
/// have made their result (`make` returns true) or none is left; each gets the weight
/// 1 / (mse + `floor`), normalised. Without evidence (`mse` empty): the first candidate in
/// list order that makes its result, with weight 1. `count` is the number of candidates.
/// Returns the members in the order chosen (best first); empty when no candidate made a result.
template <class Make>
std::vector<blend_member> choose_blend(std::size_t count, std::span<const double> mse, std::size_t combine, double floor,
                                       Make&& make) {
  std::vector<blend_member> chosen;
  if (mse.empty()) {
    for (std::size_t k = 0; k < count && chosen.empty(); ++k)
      if (make(k)) chosen.push_back({k});
    return chosen;
  }
  std::vector<std::size_t> ranked;
  for (std::size_t k = 0; k < count && k < mse.size(); ++k)
    if (std::isfinite(mse[k])) ranked.push_back(k);
  std::stable_sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) { return mse[a] < mse[b]; });
  double total = 0;
  for (const std::size_t k : ranked) {
    if (chosen.size() >= combine) break;
    if (!make(k)) continue;
    chosen.push_back({k, mse[k], 1.0 / (mse[k] + floor)});
    total += chosen.back().weight;
  }
  for (auto& member : chosen) member.weight /= total;
  return chosen;
}

/// The blend of one value: Σ wᵢ vᵢ / Σ wᵢ over the members whose value `value_of(i)` (of
/// member i) is finite; NaN when none is. So a candidate that leaves a sample undefined hands
/// it to the others.
template <class ValueOf>
double blended_value(std::span<const blend_member> members, ValueOf&& value_of) {
  double sum = 0, weight = 0;
  for (std::size_t i = 0; i < members.size(); ++i) {
    const double v = double(value_of(i));
    if (std::isfinite(v)) sum += members[i].weight * v, weight += members[i].weight;
  }
  return weight > 0 ? sum / weight : std::numeric_limits<double>::quiet_NaN();
}

} // namespace gapless
