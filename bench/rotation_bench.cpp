// SPDX-License-Identifier: MIT
// The rotation room and the rotation-space splice.
//
// rotation/eval/<interpolant>/<knots>/<order>: one evaluation q(t) of each rotation interpolant
// built over 8 or 64 random-but-smooth knots (uneven spacing, fixed seed), at 4096 times
// pre-generated over the knot span, visited in sorted or random order; one evaluation per
// iteration, so the time is ns per evaluation. Beside them, the same job done with Eigen's
// `Quaterniond::slerp` (rotation/eval/eigen_slerp: the bracketing piece found by the same
// binary search, std::upper_bound over the knot times, then Eigen's slerp of its two knots)
// and with our free function `rotation::slerp` on the same bracket (rotation/eval/free_slerp).
// rotation/velocity/<interpolant>/64/random: the world angular velocity at the same times.
// rotation/pair/<function>: one slerp (or nlerp) between two neighbouring knots at a random
// fraction, without any lookup: the kernels alone.
// rotation/build/<interpolant>/<knots>: building the interpolant from the knots (the copy of
// the two knot vectors the constructor takes by value included, as a caller that keeps its
// knots pays it); per_knot is the (CPU) time over the knot count.
//
// splice/rotation/<interpolant>/<start>/30: `in_rotation_space<R>` making the 30-frame
// transition between the two signs of the synthetic signer's natural "mother pretty" take
// (seed 11) for the 41-marker thesis body calibrated on another take (seed 3), as
// tests/splice_rotation_test.cpp does; context_rows with 2 context rows per side, take_ends
// with the policy's default context. splice/rotation/ik_only/<start>: the inverse kinematics
// the policy runs for that junction (`skeleton::solve_motion` on the same rows, one thread),
// alone (ik_rows: rows solved; lm_iterations: Levenberg–Marquardt iterations, per junction);
// ik_only/context_rows_first_row: the cold start of context_rows alone (its first row).
// knots: the knots per joint the policy interpolates through.
// items_per_second counts transition frames made; per_frame is the (CPU) time over 30.
#include <benchmark/benchmark.h>

#include <gapless/rotation/bspline_interpolant.hpp>
#include <gapless/rotation/c2_spline_interpolant.hpp>
#include <gapless/rotation/euler_lerp_interpolant.hpp>
#include <gapless/rotation/quaternion.hpp>
#include <gapless/rotation/slerp_interpolant.hpp>
#include <gapless/rotation/squad_interpolant.hpp>
#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/ik.hpp>
#include <gapless/skeleton/template.hpp>
#include <gapless/splice/rotation_space.hpp>

#include "synth/takes.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

namespace rot = gapless::rotation;
namespace sk = gapless::skeleton;
namespace splice = gapless::splice;
using gapless::index_type;

// --- The rotation room ----------------------------------------------------------------------

struct knot_set {
  std::vector<double> t;
  std::vector<Eigen::Quaterniond> q;
  std::vector<double> sorted_times, random_times; ///< evaluation times over [t₀, tₙ₋₁]
};

/// `n` knots: times with steps uniform in [0.5, 1.5]; rotations integrating an angular velocity
/// that random-walks (up to 0.4 rad per unit of t), from a random start. Normalised and
/// sign-continuous, so Eigen's slerp and ours see the same quaternions.
knot_set make_knots(std::size_t n) {
  knot_set k;
  std::mt19937 rng(static_cast<std::mt19937::result_type>(20270101 + n));
  std::uniform_real_distribution<double> step(0.5, 1.5), unit(-1.0, 1.0);
  std::normal_distribution<double> kick(0.0, 0.08);
  Eigen::Vector3d omega(0.2 * unit(rng), 0.2 * unit(rng), 0.2 * unit(rng));
  Eigen::Quaterniond q = Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng)).normalized();
  double t = 0;
  for (std::size_t i = 0; i < n; ++i) {
    k.t.push_back(t);
    k.q.push_back(q);
    const double dt = step(rng);
    omega += Eigen::Vector3d(kick(rng), kick(rng), kick(rng));
    if (omega.norm() > 0.4) omega *= 0.4 / omega.norm();
    q = (q * rot::exp(Eigen::Vector3d(dt * omega))).normalized();
    if (q.dot(k.q.back()) < 0) q.coeffs() = -q.coeffs();
    t += dt;
  }
  std::uniform_real_distribution<double> where(k.t.front(), k.t.back());
  for (int i = 0; i < 4096; ++i) k.random_times.push_back(where(rng));
  k.sorted_times = k.random_times;
  std::sort(k.sorted_times.begin(), k.sorted_times.end());
  return k;
}

const knot_set& knots(std::size_t n) {
  static std::map<std::size_t, knot_set> sets;
  auto it = sets.find(n);
  if (it == sets.end()) it = sets.emplace(n, make_knots(n)).first;
  return it->second;
}

const std::vector<double>& times_of(const knot_set& k, bool sorted) { return sorted ? k.sorted_times : k.random_times; }

template <class R>
typename R::options options_of() {
  return {};
}
template <>
rot::euler_lerp_interpolant<double>::options options_of<rot::euler_lerp_interpolant<double>>() {
  return {.order = rot::euler_order::zxy};
}

/// The piece [t_i, t_{i+1}] holding v, as the interpolants find it (SciPy's searchsorted).
std::size_t bracket(const std::vector<double>& t, double v) {
  const auto right = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), v) - t.begin());
  return std::clamp<std::size_t>(right == 0 ? 0 : right - 1, 0, t.size() - 2);
}

template <class R>
void evaluate(benchmark::State& state, std::size_t n, bool sorted) {
  const auto& k = knots(n);
  const R f(k.t, k.q, options_of<R>());
  const auto& times = times_of(k, sorted);
  std::size_t i = 0;
  for (auto _ : state) {
    auto q = f(times[i]);
    benchmark::DoNotOptimize(q);
    if (++i == times.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

template <class R>
void angular_velocity(benchmark::State& state, std::size_t n, bool sorted) {
  const auto& k = knots(n);
  const R f(k.t, k.q, options_of<R>());
  const auto& times = times_of(k, sorted);
  std::size_t i = 0;
  for (auto _ : state) {
    auto w = f.angular_velocity(times[i]);
    benchmark::DoNotOptimize(w);
    if (++i == times.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

/// A slerp of two quaternions on the bracketing pair (the same lookup and fraction as
/// slerp_interpolant): Eigen's, or our free rotation::slerp.
template <class Slerp>
void evaluate_bracket(benchmark::State& state, std::size_t n, bool sorted, Slerp slerp) {
  const auto& k = knots(n);
  const auto& times = times_of(k, sorted);
  std::size_t i = 0;
  for (auto _ : state) {
    const double v = times[i];
    const std::size_t p = bracket(k.t, v);
    auto q = slerp(k.q[p], k.q[p + 1], (v - k.t[p]) / (k.t[p + 1] - k.t[p]));
    benchmark::DoNotOptimize(q);
    if (++i == times.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
const auto eigen_slerp = [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double h) { return a.slerp(h, b); };
const auto free_slerp = [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double h) { return rot::slerp(a, b, h); };

/// The kernels alone: 4096 (neighbouring pair, fraction) cases of the 64-knot set.
struct pair_case {
  Eigen::Quaterniond q0, q1;
  double h;
};
const std::vector<pair_case>& pair_cases() {
  static const std::vector<pair_case> cases = [] {
    const auto& k = knots(64);
    std::vector<pair_case> out;
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::size_t> which(0, k.q.size() - 2);
    std::uniform_real_distribution<double> h(0.0, 1.0);
    for (int i = 0; i < 4096; ++i) {
      const std::size_t p = which(rng);
      out.push_back({k.q[p], k.q[p + 1], h(rng)});
    }
    return out;
  }();
  return cases;
}

template <class Kernel>
void pair_kernel(benchmark::State& state, Kernel kernel) {
  const auto& cases = pair_cases();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& c = cases[i];
    auto q = kernel(c.q0, c.q1, c.h);
    benchmark::DoNotOptimize(q);
    if (++i == cases.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

template <class R>
void build(benchmark::State& state, std::size_t n) {
  const auto& k = knots(n);
  const auto opts = options_of<R>();
  for (auto _ : state) {
    R f(k.t, k.q, opts);
    benchmark::DoNotOptimize(f);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["per_knot"] =
      benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

using slerp_r = rot::slerp_interpolant<double>;
using squad_r = rot::squad_interpolant<double>;
using euler_r = rot::euler_lerp_interpolant<double>;
using bspline_r = rot::bspline_interpolant<double>;
using c2_r = rot::c2_spline_interpolant<double>;

template <class R>
void register_interpolant(const std::string& label) {
  for (const std::size_t n : {std::size_t(8), std::size_t(64)})
    for (const bool sorted : {true, false})
      benchmark::RegisterBenchmark(
          ("rotation/eval/" + label + "/" + std::to_string(n) + (sorted ? "/sorted" : "/random")).c_str(),
          [n, sorted](benchmark::State& s) { evaluate<R>(s, n, sorted); });
  benchmark::RegisterBenchmark(("rotation/velocity/" + label + "/64/random").c_str(),
                               [](benchmark::State& s) { angular_velocity<R>(s, 64, false); });
  for (const std::size_t n : {std::size_t(8), std::size_t(64), std::size_t(1024)})
    benchmark::RegisterBenchmark(("rotation/build/" + label + "/" + std::to_string(n)).c_str(),
                                 [n](benchmark::State& s) { build<R>(s, n); });
}

const bool rotation_registered = [] {
  for (const std::size_t n : {std::size_t(8), std::size_t(64)})
    for (const bool sorted : {true, false}) {
      // Appended, not `"…" + tail`: GCC 12 at -O3 warns of an overlapping memcpy there
      // (-Werror=restrict, a false positive of its string inlining).
      const auto named = [&](const char* head) {
        std::string name(head);
        name.append("/").append(std::to_string(n)).append(sorted ? "/sorted" : "/random");
        return name;
      };
      benchmark::RegisterBenchmark(named("rotation/eval/eigen_slerp").c_str(),
                                   [n, sorted](benchmark::State& s) { evaluate_bracket(s, n, sorted, eigen_slerp); });
      benchmark::RegisterBenchmark(named("rotation/eval/free_slerp").c_str(),
                                   [n, sorted](benchmark::State& s) { evaluate_bracket(s, n, sorted, free_slerp); });
    }
  register_interpolant<slerp_r>("slerp");
  register_interpolant<squad_r>("squad");
  register_interpolant<euler_r>("euler_lerp_zxy");
  register_interpolant<bspline_r>("bspline");
  register_interpolant<c2_r>("c2_spline");
  benchmark::RegisterBenchmark("rotation/pair/eigen_slerp", [](benchmark::State& s) {
    pair_kernel(s, [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double h) { return a.slerp(h, b); });
  });
  benchmark::RegisterBenchmark("rotation/pair/slerp", [](benchmark::State& s) {
    pair_kernel(s, [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double h) { return rot::slerp(a, b, h); });
  });
  benchmark::RegisterBenchmark("rotation/pair/nlerp", [](benchmark::State& s) {
    pair_kernel(s, [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double h) { return rot::nlerp(a, b, h); });
  });
  return true;
}();

// --- The rotation-space splice ----------------------------------------------------------------

constexpr index_type transition_frames = 30;

struct junction {
  sk::body<double> body;
  splice::sign<double> a, b;
};

/// The synthetic signer's "mother pretty" (seed 11), cut at its natural transition, and the
/// thesis-41 body calibrated on another take of the same pair (seed 3).
const junction& signer_junction() {
  static const junction j = [] {
    const auto take = gapless::synth::perform({"mother", "pretty"}, 11);
    junction out{sk::calibrate(sk::templates::thesis_upper_body(), gapless::synth::perform({"mother", "pretty"}, 3).truth).skeleton,
                 {take.truth, take.parts[0].begin, take.parts[0].end},
                 {take.truth, take.parts[2].begin, take.parts[2].end}};
    return out;
  }();
  return j;
}

void per_frame_counters(benchmark::State& state) {
  state.SetItemsProcessed(state.iterations() * transition_frames);
  state.counters["per_frame"] = benchmark::Counter(double(transition_frames),
                                                  benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

template <class R>
void rotation_transition(benchmark::State& state, splice::ik_start start) {
  const auto& j = signer_junction();
  splice::in_rotation_space<R> policy{.body = j.body};
  policy.start = start;
  if (start == splice::ik_start::context_rows) policy.context_frames = 2;
  for (auto _ : state) {
    auto out = policy.transition(j.a, j.b, transition_frames);
    benchmark::DoNotOptimize(out.data());
  }
  per_frame_counters(state);
  const auto side = [&](index_type rows) { return policy.context_frames > 0 ? std::min(policy.context_frames, rows) : rows; };
  state.counters["knots"] = double(side(j.a.frames()) + side(j.b.frames()));
}

/// The rows `in_rotation_space` hands to inverse kinematics for `start` (2 context rows per
/// side for context_rows), as it builds them; `first_row_only`: only the first context row
/// (the cold start of context_rows).
std::vector<gapless::clip<double>> ik_rows(const junction& j, splice::ik_start start, bool first_row_only = false) {
  const auto& a = j.a;
  const auto& b = j.b;
  std::vector<gapless::clip<double>> out;
  if (start == splice::ik_start::context_rows) {
    const index_type k = 2;
    if (first_row_only) {
      gapless::clip<double> first(a.take.marker_names(), 1, a.take.time());
      first.set_roles(a.take.roles());
      first.data() = a.take.data().middleRows(a.end - k, 1);
      out.push_back(std::move(first));
      return out;
    }
    gapless::clip<double> context(a.take.marker_names(), 2 * k, a.take.time());
    context.set_roles(a.take.roles());
    context.data().topRows(k) = a.take.data().middleRows(a.end - k, k);
    context.data().bottomRows(k) = b.take.data().middleRows(b.begin, k);
    out.push_back(std::move(context));
  } else {
    gapless::clip<double> before(a.take.marker_names(), a.end, a.take.time());
    before.set_roles(a.take.roles());
    before.data() = a.take.data().topRows(a.end);
    const index_type nb = b.take.frames() - b.begin;
    gapless::clip<double> after(b.take.marker_names(), nb, b.take.time());
    after.set_roles(b.take.roles());
    after.data() = b.take.data().bottomRows(nb).colwise().reverse();
    out.push_back(std::move(before));
    out.push_back(std::move(after));
  }
  return out;
}

void ik_only(benchmark::State& state, splice::ik_start start, bool first_row_only = false) {
  const auto& j = signer_junction();
  const auto rows = ik_rows(j, start, first_row_only);
  sk::ik_options options;
  options.threads = 1;
  double solved = 0, iterations = 0;
  for (auto _ : state) {
    for (const auto& c : rows) {
      auto m = sk::solve_motion(j.body, c, options);
      benchmark::DoNotOptimize(m.rms_mm.data());
      solved += double(c.frames());
      iterations += double(m.iterations);
    }
  }
  per_frame_counters(state);
  const double n = double(state.iterations());
  state.counters["ik_rows"] = solved / n;
  state.counters["lm_iterations"] = iterations / n;
}

const bool splice_registered = [] {
  const auto add = [](const std::string& name, auto fn) {
    benchmark::RegisterBenchmark(name.c_str(), fn)->Unit(benchmark::kMillisecond);
  };
  for (const auto start : {splice::ik_start::context_rows, splice::ik_start::take_ends}) {
    const std::string tail = start == splice::ik_start::context_rows ? "/context_rows/30" : "/take_ends/30";
    add("splice/rotation/slerp" + tail, [start](benchmark::State& s) { rotation_transition<slerp_r>(s, start); });
    add("splice/rotation/squad" + tail, [start](benchmark::State& s) { rotation_transition<squad_r>(s, start); });
    add("splice/rotation/c2_spline" + tail, [start](benchmark::State& s) { rotation_transition<c2_r>(s, start); });
    add("splice/rotation/bspline" + tail, [start](benchmark::State& s) { rotation_transition<bspline_r>(s, start); });
    add(std::string("splice/rotation/ik_only") + (start == splice::ik_start::context_rows ? "/context_rows" : "/take_ends"),
        [start](benchmark::State& s) { ik_only(s, start); });
  }
  add("splice/rotation/ik_only/context_rows_first_row",
      [](benchmark::State& s) { ik_only(s, splice::ik_start::context_rows, true); });
  return true;
}();

} // namespace
