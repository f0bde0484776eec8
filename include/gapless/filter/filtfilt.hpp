// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Zero-phase forward–backward filtering of one channel (`filtfilt`) or of many channels of
/// equal length at once (`filtfilt_many`), with the padding conventions of MATLAB / Octave and
/// of SciPy named as policies.

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstring>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "gapless/core/error.hpp"
#include "gapless/filter/sos.hpp"

namespace gapless::filter {

/// How `filtfilt` extends the signal at both ends before filtering. Every policy starts both
/// passes from the steady state (`sosfilt_zi`) scaled by the first sample the pass sees
/// (Gustafsson 1996), so only the extension differs.
namespace padding {

/// MATLAB / Octave `filtfilt(b, a, x)`: odd reflection of 3·(nfilt − 1) samples, nfilt =
/// max(length(b), length(a)) of the equivalent transfer function, i.e. 3 × the filter order
/// (12 for a 4th-order Butterworth). Octave signal 1.4 `filtfilt.m`.
struct matlab {};

/// SciPy `sosfiltfilt(sos, x)` and `filtfilt(b, a, x)` defaults: odd reflection of
/// 3·(2·sections + 1 − min(#{b2 = 0}, #{a2 = 0})) samples, i.e. 3 × (order + 1)
/// (15 for a 4th-order Butterworth).
struct scipy {};

/// Odd (point) reflection about the end sample: x[-i] = 2·x[0] − x[i]. SciPy `padtype='odd'`.
struct odd {
  std::size_t length = 0;
};

/// Even (mirror) reflection without repeating the end sample: x[-i] = x[i]. SciPy `padtype='even'`.
struct even {
  std::size_t length = 0;
};

/// The end sample repeated. SciPy `padtype='constant'`.
struct constant {
  std::size_t length = 0;
};

/// No extension (SciPy `padtype=None`); the passes still start from the scaled steady state.
struct none {};

} // namespace padding

/// One of the padding policies: `padding::matlab{}`, `padding::scipy{}`,
/// `padding::odd{.length = 20}`, `padding::even{...}`, `padding::constant{...}`, `padding::none{}`.
using padding_policy =
    std::variant<padding::matlab, padding::scipy, padding::odd, padding::even, padding::constant, padding::none>;

namespace detail {

enum class extension { odd, even, constant, none };

struct resolved_padding {
  extension kind = extension::odd;
  std::size_t length = 0;
  const char* name = "";
};

template <class Real>
resolved_padding resolve(const sos<Real>& filter, const padding_policy& policy) {
  struct visitor {
    std::size_t order;
    resolved_padding operator()(padding::matlab) const { return {extension::odd, 3 * order, "padding::matlab"}; }
    resolved_padding operator()(padding::scipy) const { return {extension::odd, 3 * (order + 1), "padding::scipy"}; }
    resolved_padding operator()(padding::odd p) const { return {extension::odd, p.length, "padding::odd"}; }
    resolved_padding operator()(padding::even p) const { return {extension::even, p.length, "padding::even"}; }
    resolved_padding operator()(padding::constant p) const {
      return {extension::constant, p.length, "padding::constant"};
    }
    resolved_padding operator()(padding::none) const { return {extension::none, 0, "padding::none"}; }
  };
  return std::visit(visitor{filter.order()}, policy);
}

inline void expects_length(std::size_t n, const resolved_padding& pad) {
  gapless::detail::expects(n > pad.length, [&] {
    return "filtfilt: a signal of " + std::to_string(n) + " samples is too short for " + pad.name + " with " +
           std::to_string(pad.length) + " padded samples per end; it needs at least " +
           std::to_string(pad.length + 1) + " samples";
  });
}

/// Writes the two padded ends of x (length n ≥ pad + 1) into out[0 .. pad) and
/// out[pad + n .. n + 2·pad), element i at out[i · out_stride].
template <class Real>
void extend_ends(const Real* x, std::size_t n, const resolved_padding& pad, Real* out, std::size_t out_stride) {
  const std::size_t p = pad.kind == extension::none ? 0 : pad.length;
  const Real first = x[0], last = x[n - 1];
  for (std::size_t i = 0; i < p; ++i) {
    const Real left = x[p - i], right = x[n - 2 - i];
    Real l = first, r = last;
    if (pad.kind == extension::odd) {
      l = Real(2) * first - left;
      r = Real(2) * last - right;
    } else if (pad.kind == extension::even) {
      l = left;
      r = right;
    }
    out[i * out_stride] = l;
    out[(p + n + i) * out_stride] = r;
  }
}

/// The whole extension of x into out[0 .. n + 2·pad), contiguous.
template <class Real>
void extend(const Real* x, std::size_t n, const resolved_padding& pad, Real* out) {
  const std::size_t p = pad.kind == extension::none ? 0 : pad.length;
  extend_ends(x, n, pad, out, 1);
  std::copy_n(x, n, out + p);
}

/// Forward then backward pass over `buffer` (the extended signal), in place; SciPy
/// `sosfiltfilt` steps: zi·ext[0] forward, zi·y[last] backward.
/// The backward pass stops at `keep_from`: outputs before it (the left pad) are never used.
template <class Real>
void forward_backward(const sos<Real>& filter, const sos_state<Real>& zi, Real* buffer, std::size_t m,
                      std::size_t keep_from) {
  auto state = zi.scaled(buffer[0]);
  cascade<false>(filter, state, buffer, buffer, m);
  state = zi.scaled(buffer[m - 1]);
  cascade<true>(filter, state, buffer + keep_from, buffer + keep_from, m - keep_from);
}

/// State of L interleaved cascades: z0[s·L + l], z1[s·L + l].
template <class Real, std::size_t MaxLanes>
struct lane_state {
  alignas(64) std::array<Real, sos<Real>::max_sections * MaxLanes> z0{}, z1{};
};

/// Runs the cascade over `count` rows of L interleaved channels (sample i of lane l at
/// rows[i·L + l]), in place, forwards or (when `Backward`) from the last row to the first,
/// carrying the lanes' state in `z0` / `z1` ([s·L + l]). The arithmetic per lane is exactly
/// `cascade_fixed`'s, so each lane equals the one-channel result bit for bit.
template <std::size_t L, bool Backward, class Real>
void lanes_block_portable(const sos<Real>& filter, Real* z0, Real* z1, Real* rows, std::size_t count) {
  const std::size_t S = filter.size();
  const auto* c = filter.sections().data();
  for (std::size_t k = 0; k < count; ++k) {
    Real* row = rows + (Backward ? count - 1 - k : k) * L;
    for (std::size_t s = 0; s < S; ++s) {
      const Real b0 = c[s].b0, b1 = c[s].b1, b2 = c[s].b2, a1 = c[s].a1, a2 = c[s].a2;
      Real* w0 = z0 + s * L;
      Real* w1 = z1 + s * L;
      // A loop of uniform vector loads and stores; fully unrolled and SLP-packed it would
      // mix widths and stall on store forwarding.
#if defined(__clang__)
#pragma clang loop unroll(disable)
#elif defined(__GNUC__)
#pragma GCC unroll 1
#pragma GCC ivdep
#endif
      for (std::size_t l = 0; l < L; ++l) {
        const Real v = row[l];
        const Real y = b0 * v + w0[l];
        w0[l] = b1 * v - a1 * y + w1[l];
        w1[l] = b2 * v - a2 * y;
        row[l] = y;
      }
    }
  }
}

#if defined(__GNUC__)
/// The same with a compile-time section count S and V native vectors of 64 bytes per row, so
/// that state and coefficients stay in registers (GCC / Clang vector extensions).
template <std::size_t S, std::size_t V, bool Backward, class Real>
void lanes_block_vector(const sos<Real>& filter, Real* z0_out, Real* z1_out, Real* rows, std::size_t count) {
  using vec [[gnu::vector_size(64)]] = Real;
  constexpr std::size_t W = 64 / sizeof(Real), L = V * W;
  vec b0[S], b1[S], b2[S], a1[S], a2[S], z0[S][V], z1[S][V];
  for (std::size_t s = 0; s < S; ++s) {
    const auto& c = filter[s];
    b0[s] = vec{} + c.b0, b1[s] = vec{} + c.b1, b2[s] = vec{} + c.b2, a1[s] = vec{} + c.a1, a2[s] = vec{} + c.a2;
    for (std::size_t j = 0; j < V; ++j) {
      std::memcpy(&z0[s][j], z0_out + s * L + j * W, sizeof(vec));
      std::memcpy(&z1[s][j], z1_out + s * L + j * W, sizeof(vec));
    }
  }
  for (std::size_t k = 0; k < count; ++k) {
    Real* row = rows + (Backward ? count - 1 - k : k) * L;
    vec v[V];
    for (std::size_t j = 0; j < V; ++j) std::memcpy(&v[j], row + j * W, sizeof(vec));
#pragma GCC unroll 10
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t j = 0; j < V; ++j) {
        const vec y = b0[s] * v[j] + z0[s][j];
        z0[s][j] = b1[s] * v[j] - a1[s] * y + z1[s][j];
        z1[s][j] = b2[s] * v[j] - a2[s] * y;
        v[j] = y;
      }
    for (std::size_t j = 0; j < V; ++j) std::memcpy(row + j * W, &v[j], sizeof(vec));
  }
  for (std::size_t s = 0; s < S; ++s)
    for (std::size_t j = 0; j < V; ++j) {
      std::memcpy(z0_out + s * L + j * W, &z0[s][j], sizeof(vec));
      std::memcpy(z1_out + s * L + j * W, &z1[s][j], sizeof(vec));
    }
}
#endif

/// Moves samples [i0, i0 + count) of `lanes` channels into interleaved rows
/// (rows[t·lanes + l] = src[l][i0 + t]) — `gather` — or back out of them into the first
/// `used` channels — `scatter`. Blocks of W × W samples (W = one 64-byte vector) are
/// transposed in registers; the rest goes sample by sample.
template <class Real>
void gather_rows(const Real* const* src, std::size_t lanes, std::size_t i0, std::size_t count, Real* rows);
template <class Real>
void scatter_rows(const Real* rows, std::size_t lanes, std::size_t used, std::size_t i0, std::size_t count,
                  Real* const* dst);

template <class Real>
void gather_rows_scalar(const Real* const* src, std::size_t lanes, std::size_t l0, std::size_t l1, std::size_t i0,
                        std::size_t t0, std::size_t t1, Real* rows) {
  for (std::size_t l = l0; l < l1; ++l)
    for (std::size_t t = t0; t < t1; ++t) rows[t * lanes + l] = src[l][i0 + t];
}

template <class Real>
void scatter_rows_scalar(const Real* rows, std::size_t lanes, std::size_t l0, std::size_t l1, std::size_t i0,
                         std::size_t t0, std::size_t t1, Real* const* dst) {
  for (std::size_t l = l0; l < l1; ++l)
    for (std::size_t t = t0; t < t1; ++t) dst[l][i0 + t] = rows[t * lanes + l];
}

#if defined(__GNUC__)
/// In-register transpose of W vectors of W elements: log2(W) rounds of block swaps, each a
/// two-input shuffle with constant indices.
template <class Real>
struct transpose {
  using Vec [[gnu::vector_size(64)]] = Real;
  static constexpr std::size_t W = 64 / sizeof(Real);
  // Vectors by reference: by value a 64-byte vector would change the ABI without AVX-512.
  template <std::size_t H, std::size_t... K>
  static void swap_blocks(Vec& a, Vec& b, std::index_sequence<K...>) { // the off-diagonal H-blocks
    const Vec low = __builtin_shufflevector(a, b, ((K & H) ? W + K - H : K)...);
    b = __builtin_shufflevector(a, b, ((K & H) ? W + K : K + H)...);
    a = low;
  }
  template <std::size_t H>
  static void round(Vec* r) {
    for (std::size_t i = 0; i < W; ++i)
      if ((i & H) == 0) swap_blocks<H>(r[i], r[i + H], std::make_index_sequence<W>{});
    if constexpr (H > 1) round<H / 2>(r);
  }
  static void apply(Vec* r) { round<W / 2>(r); }
};
#endif

template <class Real>
void gather_rows(const Real* const* src, std::size_t lanes, std::size_t i0, std::size_t count, Real* rows) {
  std::size_t blocked = 0;
#if defined(__GNUC__)
  using vec = typename transpose<Real>::Vec;
  constexpr std::size_t W = transpose<Real>::W;
  blocked = count / W * W;
  for (std::size_t l0 = 0; l0 + W <= lanes; l0 += W)
    for (std::size_t t0 = 0; t0 < blocked; t0 += W) {
      vec r[W];
      for (std::size_t q = 0; q < W; ++q) std::memcpy(&r[q], src[l0 + q] + i0 + t0, sizeof(vec));
      transpose<Real>::apply(r);
      for (std::size_t q = 0; q < W; ++q) std::memcpy(rows + (t0 + q) * lanes + l0, &r[q], sizeof(vec));
    }
  gather_rows_scalar(src, lanes, lanes / W * W, lanes, i0, 0, blocked, rows);
#endif
  gather_rows_scalar(src, lanes, 0, lanes, i0, blocked, count, rows);
}

template <class Real>
void scatter_rows(const Real* rows, std::size_t lanes, std::size_t used, std::size_t i0, std::size_t count,
                  Real* const* dst) {
  std::size_t blocked = 0;
#if defined(__GNUC__)
  using vec = typename transpose<Real>::Vec;
  constexpr std::size_t W = transpose<Real>::W;
  blocked = count / W * W;
  for (std::size_t l0 = 0; l0 < used; l0 += W) {
    if (l0 + W > lanes) { // a partial vector of lanes
      scatter_rows_scalar(rows, lanes, l0, used, i0, 0, blocked, dst);
      break;
    }
    const std::size_t write = std::min(W, used - l0);
    for (std::size_t t0 = 0; t0 < blocked; t0 += W) {
      vec r[W];
      for (std::size_t q = 0; q < W; ++q) std::memcpy(&r[q], rows + (t0 + q) * lanes + l0, sizeof(vec));
      transpose<Real>::apply(r);
      for (std::size_t q = 0; q < write; ++q) std::memcpy(dst[l0 + q] + i0 + t0, &r[q], sizeof(vec));
    }
  }
#endif
  scatter_rows_scalar(rows, lanes, 0, used, i0, blocked, count, dst);
}

/// Channels per group for a cascade of `sections`: more vectors in flight hide the latency of
/// the recursion, fewer keep a long cascade's state in registers.
template <class Real>
constexpr std::size_t lanes_for(std::size_t sections) {
  constexpr std::size_t W = 64 / sizeof(Real);
  return sections <= 4 ? 2 * W : W;
}

template <bool Backward, class Real>
void lanes_block(const sos<Real>& filter, Real* z0, Real* z1, Real* rows, std::size_t count) {
#if defined(__GNUC__)
  switch (filter.size()) {
  case 1: return lanes_block_vector<1, 2, Backward>(filter, z0, z1, rows, count);
  case 2: return lanes_block_vector<2, 2, Backward>(filter, z0, z1, rows, count);
  case 3: return lanes_block_vector<3, 2, Backward>(filter, z0, z1, rows, count);
  case 4: return lanes_block_vector<4, 2, Backward>(filter, z0, z1, rows, count);
  case 5: return lanes_block_vector<5, 1, Backward>(filter, z0, z1, rows, count);
  case 6: return lanes_block_vector<6, 1, Backward>(filter, z0, z1, rows, count);
  case 7: return lanes_block_vector<7, 1, Backward>(filter, z0, z1, rows, count);
  case 8: return lanes_block_vector<8, 1, Backward>(filter, z0, z1, rows, count);
  case 9: return lanes_block_vector<9, 1, Backward>(filter, z0, z1, rows, count);
  default: return lanes_block_vector<10, 1, Backward>(filter, z0, z1, rows, count);
  }
#else
  constexpr std::size_t W = 64 / sizeof(Real);
  switch (lanes_for<Real>(filter.size()) / W) {
  case 4: return lanes_block_portable<4 * W, Backward>(filter, z0, z1, rows, count);
  case 2: return lanes_block_portable<2 * W, Backward>(filter, z0, z1, rows, count);
  default: return lanes_block_portable<W, Backward>(filter, z0, z1, rows, count);
  }
#endif
}

} // namespace detail

/// Padded samples per end that `policy` adds for `filter` (0 for `padding::none`).
template <std::floating_point Real>
[[nodiscard]] std::size_t pad_length(const sos<Real>& filter, const padding_policy& policy) {
  const auto p = detail::resolve(filter, policy);
  return p.kind == detail::extension::none ? 0 : p.length;
}

/// The shortest signal `filtfilt(x, filter, policy)` accepts: pad length + 1 samples, as in
/// SciPy (`len(x) > padlen`) and Octave (`rows(x) > 3·(nfilt − 1)`). Callers that filter runs
/// between data gaps skip the shorter runs.
template <std::floating_point Real>
[[nodiscard]] std::size_t minimum_length(const sos<Real>& filter, const padding_policy& policy) {
  return detail::resolve(filter, policy).length + 1;
}

/// Zero-phase filtering of `x` in place by `filter`: the cascade runs forward over the padded
/// signal, then backward over the result, and the padding is cut off. The magnitude response
/// is |H|², the phase 0; the output has the length of the input. Data first, then the filter,
/// then the padding (docs/design/decisions.md, "One order, one shape").
///
/// Each pass starts from `sosfilt_zi(filter)` scaled by the first sample it sees: SciPy
/// `sosfiltfilt`, Octave `filtfilt` (Likhterov & Kopeika 2003 steady state), in the spirit of
/// Gustafsson, "Determining the initial states in forward-backward filtering", IEEE Trans.
/// Signal Processing 44(4), 1996. With `padding::matlab{}` the result equals MATLAB / Octave
/// `filtfilt(b, a, x)`; with `padding::scipy{}` SciPy `sosfiltfilt(sos, x)` and
/// `filtfilt(b, a, x)`; they differ near the ends only.
///
/// Throws `gapless::invalid_argument` when x is shorter than `minimum_length(filter, policy)`,
/// naming the length and the pad, or when a section has a pole at z = 1. O(n · sections) time;
/// allocates one buffer of n + 2·pad samples.
template <std::floating_point Real>
void filtfilt_in_place(std::span<Real> x, const sos<Real>& filter, const padding_policy& policy = padding::matlab{}) {
  const auto pad = detail::resolve(filter, policy);
  detail::expects_length(x.size(), pad);
  const auto zi = sosfilt_zi(filter);
  const std::size_t p = pad.kind == detail::extension::none ? 0 : pad.length;
  std::vector<Real> buffer(x.size() + 2 * p);
  detail::extend(x.data(), x.size(), pad, buffer.data());
  detail::forward_backward(filter, zi, buffer.data(), buffer.size(), p);
  std::copy_n(buffer.begin() + std::ptrdiff_t(p), x.size(), x.begin());
}

/// Zero-phase filtering of `x` (see `filtfilt_in_place`); returns a new channel of x's length.
template <std::floating_point Real>
[[nodiscard]] std::vector<Real> filtfilt(std::span<const Real> x, const sos<Real>& filter,
                                         const padding_policy& policy = padding::matlab{}) {
  std::vector<Real> y(x.begin(), x.end());
  filtfilt_in_place(std::span<Real>(y), filter, policy);
  return y;
}

/// `std::vector` overload of `filtfilt` (template deduction does not convert a vector to a span).
template <std::floating_point Real>
[[nodiscard]] std::vector<Real> filtfilt(const std::vector<Real>& x, const sos<Real>& filter,
                                         const padding_policy& policy = padding::matlab{}) {
  return filtfilt(std::span<const Real>(x), filter, policy);
}

/// Zero-phase filtering of several channels of equal length: `outputs[c]` receives what
/// `filtfilt(inputs[c], filter, policy)` gives, bit for bit. Channels are processed in groups
/// of `lanes` interleaved in one buffer, so the per-sample loop runs across channels and
/// vectorises (the one-channel loop is bound by the latency of the recursion). Each input is
/// read once and each output written once; an output may be its own input (in place), but
/// must not overlap another channel.
///
/// Throws `gapless::invalid_argument` when the channels differ in length, when there are not
/// as many outputs as inputs, or when they are shorter than `minimum_length(filter, policy)`.
/// O(channels · n · sections) time; allocates one buffer of lanes · (n + 2·pad) samples.
template <std::floating_point Real>
void filtfilt_many(std::span<const std::span<const Real>> inputs, std::span<const std::span<Real>> outputs,
                   const sos<Real>& filter, const padding_policy& policy = padding::matlab{}) {
  gapless::detail::expects(inputs.size() == outputs.size(), [&] {
    return "filtfilt_many: " + std::to_string(inputs.size()) + " inputs but " + std::to_string(outputs.size()) +
           " outputs; there must be one output per input";
  });
  if (inputs.empty()) return;
  const std::size_t lanes = detail::lanes_for<Real>(filter.size());
  const std::size_t n = inputs[0].size();
  for (std::size_t c = 0; c < inputs.size(); ++c)
    gapless::detail::expects(inputs[c].size() == n && outputs[c].size() == n, [&] {
      return "filtfilt_many: channel " + std::to_string(c) + " has " + std::to_string(inputs[c].size()) +
             " input and " + std::to_string(outputs[c].size()) + " output samples but channel 0 has " +
             std::to_string(n) + "; all channels must have the same length";
    });
  const auto pad = detail::resolve(filter, policy);
  detail::expects_length(n, pad);
  const auto zi = sosfilt_zi(filter);
  const std::size_t p = pad.kind == detail::extension::none ? 0 : pad.length;
  const std::size_t m = n + 2 * p;
  std::vector<Real> buffer(m * lanes);
  constexpr std::size_t max_lanes = detail::lanes_for<Real>(1);
  detail::lane_state<Real, max_lanes> state;
  constexpr std::size_t tile = 64; // rows moved and filtered together, in L1
  const std::size_t S = filter.size();
  const auto init = [&](const Real* row) {
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t l = 0; l < lanes; ++l) {
        state.z0[s * lanes + l] = zi[s][0] * row[l];
        state.z1[s * lanes + l] = zi[s][1] * row[l];
      }
  };
  for (std::size_t first = 0; first < inputs.size(); first += lanes) {
    const std::size_t used = std::min(lanes, inputs.size() - first);
    // Unused lanes repeat the group's first channel, so they compute finite values and are dropped.
    std::array<const Real*, max_lanes> source{};
    for (std::size_t l = 0; l < lanes; ++l) source[l] = inputs[first + (l < used ? l : 0)].data();
    for (std::size_t l = 0; l < lanes; ++l) detail::extend_ends(source[l], n, pad, buffer.data() + l, lanes);
    std::array<Real*, max_lanes> target{};
    for (std::size_t l = 0; l < used; ++l) target[l] = outputs[first + l].data();
    const auto gather = [&](std::size_t i0, std::size_t count) { // signal samples [i0, i0 + count)
      detail::gather_rows(source.data(), lanes, i0, count, buffer.data() + (p + i0) * lanes);
    };
    // Forward: each tile is moved into the buffer and filtered while it is in L1.
    gather(0, std::min(tile, n));
    init(buffer.data());
    detail::lanes_block<false>(filter, state.z0.data(), state.z1.data(), buffer.data(), p);
    for (std::size_t i0 = 0; i0 < n; i0 += tile) {
      const std::size_t count = std::min(tile, n - i0);
      if (i0 > 0) gather(i0, count);
      detail::lanes_block<false>(filter, state.z0.data(), state.z1.data(), buffer.data() + (p + i0) * lanes, count);
    }
    detail::lanes_block<false>(filter, state.z0.data(), state.z1.data(), buffer.data() + (p + n) * lanes, p);
    // Backward from the last row; each tile is written out as soon as it is final. The left
    // pad's backward outputs are never used, so that stretch is not filtered.
    init(buffer.data() + (m - 1) * lanes);
    detail::lanes_block<true>(filter, state.z0.data(), state.z1.data(), buffer.data() + (p + n) * lanes, p);
    for (std::size_t end = n; end > 0;) {
      const std::size_t count = std::min(tile, end), i0 = end - count;
      Real* rows = buffer.data() + (p + i0) * lanes;
      detail::lanes_block<true>(filter, state.z0.data(), state.z1.data(), rows, count);
      detail::scatter_rows(static_cast<const Real*>(rows), lanes, used, i0, count, target.data());
      end = i0;
    }
  }
}

/// `filtfilt_many` in place: every channel replaced by its zero-phase filtered self.
template <std::floating_point Real>
void filtfilt_many(std::span<const std::span<Real>> channels, const sos<Real>& filter,
                   const padding_policy& policy = padding::matlab{}) {
  std::vector<std::span<const Real>> inputs(channels.begin(), channels.end());
  filtfilt_many(std::span<const std::span<const Real>>(inputs), channels, filter, policy);
}

} // namespace gapless::filter
