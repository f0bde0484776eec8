// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// `any_transition` and `any_duration`: a transition policy and a duration model chosen at
/// run time (by name in a GUI or a command line), behind one type, so that `concatenate` is
/// compiled once for all of them instead of once per policy × duration pair.

#include <concepts>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>

#include "gapless/core/clip.hpp"
#include "gapless/splice/duration.hpp"
#include "gapless/splice/sign.hpp"
#include "gapless/splice/transition.hpp"

namespace gapless::splice {

/// Any transition policy for clips of scalar `Real`, its type erased: holds a copy of the
/// policy and calls its `transition`; `name` is the policy's. The result is the policy's own,
/// bit for bit; the cost is one indirect call per junction.
template <std::floating_point Real>
class any_transition {
public:
  using matrix = typename clip<Real>::matrix;

  /// Wraps a copy of `policy`.
  template <class P>
    requires(!std::same_as<std::remove_cvref_t<P>, any_transition> && transition_policy<std::remove_cvref_t<P>, Real>)
  any_transition(P&& policy) // NOLINT(google-explicit-constructor): a policy is an any_transition
      : name(policy_name(policy)),
        make_([p = std::forward<P>(policy)](const sign<Real>& a, const sign<Real>& b, index_type frames) {
          return p.transition(a, b, frames);
        }) {}

  matrix transition(const sign<Real>& a, const sign<Real>& b, index_type frames) const { return make_(a, b, frames); }

  std::string name; ///< the wrapped policy's name

private:
  std::function<matrix(const sign<Real>&, const sign<Real>&, index_type)> make_;
};

/// Any duration model, its type erased (see `any_transition`).
class any_duration {
public:
  template <class D>
    requires(!std::same_as<std::remove_cvref_t<D>, any_duration> && duration_model<std::remove_cvref_t<D>>)
  any_duration(D&& model) // NOLINT(google-explicit-constructor): a model is an any_duration
      : frames_([d = std::forward<D>(model)](const junction& j) { return static_cast<index_type>(d.frames(j)); }) {}

  index_type frames(const junction& j) const { return frames_(j); }

private:
  std::function<index_type(const junction&)> frames_;
};

} // namespace gapless::splice
