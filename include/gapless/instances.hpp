// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The heavy entry points of gapless compiled once, for `float` and `double`, instead of in
/// every file that calls them.
///
/// gapless is header-only: a file that calls `fill::fill_gaps(c, fill::automatic{})` compiles
/// the automatic fill and its eight candidates, and a program of many such files compiles
/// them many times. Including this header in those files declares the instances below
/// `extern template`: the files then call them without compiling them. Exactly one file of
/// the program defines them:
///
///     #define GAPLESS_INSTANTIATE
///     #include <gapless/instances.hpp>
///
/// or, to compile the two scalar types in parallel, one file with GAPLESS_INSTANTIATE_FLOAT and
/// one with GAPLESS_INSTANTIATE_DOUBLE (the tests do so: tests/instances_float.cpp,
/// tests/instances_double.cpp). Nothing changes in what the functions compute; other template arguments (a
/// user's own interpolant, a lambda filter) are compiled where they are used, as without this
/// header. docs/design/build_time.md has the measurements.

#include "gapless/gapless.hpp"

#if defined(GAPLESS_INSTANTIATE) || defined(GAPLESS_INSTANTIATE_FLOAT)
#define GAPLESS_INSTANCE_FLOAT template
#else
#define GAPLESS_INSTANCE_FLOAT extern template
#endif
#if defined(GAPLESS_INSTANTIATE) || defined(GAPLESS_INSTANTIATE_DOUBLE)
#define GAPLESS_INSTANCE_DOUBLE template
#else
#define GAPLESS_INSTANCE_DOUBLE extern template
#endif

// One list, expanded for each scalar type R; GAPLESS_INSTANCE says `template` (define) or
// `extern template` (declare).
#define GAPLESS_CHANNELWISE_INSTANCE(R, F)                                                                             \
  GAPLESS_INSTANCE fill::fill_result<R> fill::fill_gaps<R, interp::F<R>>(                                              \
      const clip<R>&, const fill::channelwise<interp::F<R>>&, const fill::fill_options&);
#define GAPLESS_FILL_INSTANCE(R, Method)                                                                               \
  GAPLESS_INSTANCE fill::fill_result<R> fill::fill_gaps<R>(const clip<R>&, const fill::Method&,                       \
                                                           const fill::fill_options&);
#define GAPLESS_INSTANCES_FOR(R)                                                                                       \
  GAPLESS_CHANNELWISE_INSTANCE(R, linear)                                                                              \
  GAPLESS_CHANNELWISE_INSTANCE(R, pchip)                                                                               \
  GAPLESS_CHANNELWISE_INSTANCE(R, cubic_spline)                                                                        \
  GAPLESS_CHANNELWISE_INSTANCE(R, akima)                                                                               \
  GAPLESS_CHANNELWISE_INSTANCE(R, makima)                                                                              \
  GAPLESS_CHANNELWISE_INSTANCE(R, catmull_rom)                                                                         \
  GAPLESS_CHANNELWISE_INSTANCE(R, quintic_spline)                                                                      \
  GAPLESS_FILL_INSTANCE(R, pattern)                                                                                    \
  GAPLESS_FILL_INSTANCE(R, rigid_body)                                                                                 \
  GAPLESS_FILL_INSTANCE(R, pca)                                                                                        \
  GAPLESS_FILL_INSTANCE(R, affine)                                                                                     \
  GAPLESS_FILL_INSTANCE(R, automatic)                                                                                  \
  GAPLESS_INSTANCE markers::relabel_result<R> markers::repair_labels<R>(const clip<R>&,                                \
                                                                        const markers::relabel_options&);              \
  GAPLESS_INSTANCE fill::virtual_marker_result<R> fill::add_virtual_marker<R>(const clip<R>&,                         \
                                                                             const fill::virtual_marker&);            \
  GAPLESS_INSTANCE filter::filter_result<R> filter::filtfilt<R>(const clip<R>&, const filter::sos<R>&,                \
                                                               const filter::padding_policy&,                         \
                                                               const filter::clip_filter_options&);                   \
  GAPLESS_INSTANCE filter::filter_result<R> filter::hampel<R>(const clip<R>&, const filter::hampel_options&,          \
                                                             const filter::clip_filter_options&);                     \
  GAPLESS_INSTANCE filter::filter_result<R> filter::remove_spikes<R>(const clip<R>&, const filter::spike_options&,    \
                                                                    const filter::clip_filter_options&);              \
  GAPLESS_INSTANCE filter::filter_result<R> filter::smooth<filter::spline_order::cubic, R>(                           \
      const clip<R>&, const filter::smoothing_options<R>&, const filter::clip_filter_options&);                       \
  GAPLESS_INSTANCE filter::filter_result<R> filter::smooth<filter::spline_order::quintic, R>(                         \
      const clip<R>&, const filter::smoothing_options<R>&, const filter::clip_filter_options&);                       \
  GAPLESS_INSTANCE splice::sign_boundaries splice::find_sign_boundaries<R, splice::speed_minima>(                      \
      const clip<R>&, const splice::speed_minima&, const splice::boundary_options&);                                  \
  GAPLESS_INSTANCE splice::sign_boundaries splice::find_sign_boundaries<R, splice::signing_space>(                     \
      const clip<R>&, const splice::signing_space&, const splice::boundary_options&);                                 \
  GAPLESS_INSTANCE splice::sentence<R> splice::concatenate<R, splice::any_transition<R>, splice::any_duration>(       \
      std::span<const splice::sign<R>>, const splice::any_transition<R>&, const splice::any_duration&,                \
      const splice::concatenate_options&);                                                                            \
  GAPLESS_INSTANCE metrics::compare_report metrics::compare<R>(const clip<R>&, const clip<R>&,                        \
                                                               const metrics::compare_options&);

namespace gapless {
#define GAPLESS_INSTANCE GAPLESS_INSTANCE_FLOAT
GAPLESS_INSTANCES_FOR(float)
#undef GAPLESS_INSTANCE
#define GAPLESS_INSTANCE GAPLESS_INSTANCE_DOUBLE
GAPLESS_INSTANCES_FOR(double)
#undef GAPLESS_INSTANCE
} // namespace gapless

#undef GAPLESS_INSTANCES_FOR
#undef GAPLESS_FILL_INSTANCE
#undef GAPLESS_CHANNELWISE_INSTANCE
#undef GAPLESS_INSTANCE_FLOAT
#undef GAPLESS_INSTANCE_DOUBLE
