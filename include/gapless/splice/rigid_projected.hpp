// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// `rigid_projected`: any transition policy, then the lengths of rigid marker pairs restored.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <tuple>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/splice/sign.hpp"

namespace gapless::splice {

/// Any policy `P`, then each transition frame projected so that marker pairs that are rigid
/// in the signs keep their length (position-based projection: Müller et al. 2007, the
/// distance constraint, solved by `iterations` Gauss–Seidel sweeps). A pair is rigid when
/// its distance over every valid sign row of both signs varies by less than `max_variation`
/// (standard deviation / mean); each marker keeps its `partners` nearest rigid partners.
/// Interpolants cut chords through arcs and so shorten segments; the projection pushes the
/// markers back out. Each correction moves both markers of a pair symmetrically, so the
/// pair's midpoint stays, and frames that already keep the lengths (the signs') are left.
template <class P>
struct rigid_projected {
  static constexpr const char* name = "rigid projected";
  P inner{};
  double max_variation = 0.03;
  index_type partners = 6;
  int iterations = 10;

  template <std::floating_point Real>
  typename clip<Real>::matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const {
    auto out = inner.transition(a, b, frames);
    const index_type markers = a.take.markers();
    struct pair_length {
      index_type i, j;
      double length;
    };
    std::vector<pair_length> pairs;
    for (index_type i = 0; i < markers; ++i) {
      std::vector<std::pair<double, pair_length>> rigid;
      for (index_type j = 0; j < markers; ++j) {
        if (j == i) continue;
        double sum = 0, sum2 = 0;
        index_type n = 0;
        for (const sign<Real>* s : {&a, &b})
          for (index_type r = s->begin; r < s->end; ++r) {
            const double d = double((s->take.position(r, i) - s->take.position(r, j)).norm());
            if (std::isfinite(d)) sum += d, sum2 += d * d, ++n;
          }
        if (n < 3) continue;
        const double mean = sum / double(n), sd = std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean));
        if (mean > 0 && sd / mean < max_variation) rigid.push_back({mean, {std::min(i, j), std::max(i, j), mean}});
      }
      std::sort(rigid.begin(), rigid.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (index_type k = 0; k < std::min<index_type>(partners, index_type(rigid.size())); ++k)
        pairs.push_back(rigid[std::size_t(k)].second);
    }
    std::sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) { return std::tie(x.i, x.j) < std::tie(y.i, y.j); });
    pairs.erase(std::unique(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) { return x.i == y.i && x.j == y.j; }),
                pairs.end());
    // Each pair's length runs from its length at a's last sign row to that at b's first; a
    // pair with a marker missing at either end is left alone (its transition is a guess).
    std::vector<pair_length> kept;
    std::vector<std::pair<double, double>> ends;
    for (const auto& p : pairs) {
      const double la = double((a.take.position(a.end - 1, p.i) - a.take.position(a.end - 1, p.j)).norm());
      const double lb = double((b.take.position(b.begin, p.i) - b.take.position(b.begin, p.j)).norm());
      if (std::isfinite(la) && std::isfinite(lb)) kept.push_back(p), ends.emplace_back(la, lb);
    }
    pairs = std::move(kept);
    for (index_type r = 0; r < frames; ++r) {
      const double s = double(r + 1) / double(frames + 1);
      for (int it = 0; it < iterations; ++it)
        for (std::size_t k = 0; k < pairs.size(); ++k) {
          const auto& p = pairs[k];
          const double target = (1 - s) * ends[k].first + s * ends[k].second;
          Eigen::Vector3d pi = out.block(r, 3 * p.i, 1, 3).transpose().template cast<double>();
          Eigen::Vector3d pj = out.block(r, 3 * p.j, 1, 3).transpose().template cast<double>();
          const Eigen::Vector3d d = pj - pi;
          const double length = d.norm();
          if (!std::isfinite(length) || length == 0) continue;
          const Eigen::Vector3d correction = 0.5 * (length - target) / length * d;
          out.block(r, 3 * p.i, 1, 3) = (pi + correction).transpose().template cast<Real>();
          out.block(r, 3 * p.j, 1, 3) = (pj - correction).transpose().template cast<Real>();
        }
    }
    return out;
  }
};

} // namespace gapless::splice
