#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The fill_channel job of bench/interp_bench.cpp done with SciPy and NumPy, for the
comparison table in docs/benchmarks.md: one channel of 100 000 frames, 10 % missing in gaps
of 5-60 frames; build over the valid frames, evaluate at the missing ones.

Run with Debian's python3-scipy:  /usr/bin/python3 bench/scipy_fill_channel.py
(its RNG differs from the C++ one; the gap statistics, not the positions, are the same)."""
import timeit

import numpy as np
from scipy.interpolate import Akima1DInterpolator, CubicSpline, PchipInterpolator, make_interp_spline

N = 100_000
rng = np.random.default_rng(20261212)
s = np.arange(N) / 100.0
x = 300 * np.sin(0.7 * s) + 80 * np.sin(3.1 * s + 1.0) + rng.normal(0, 0.3, N)
missing = np.zeros(N, bool)
while missing.sum() < N // 10:
    b, n = int(rng.integers(100, N - 200)), int(rng.integers(5, 61))
    if missing[b - 2:b + n + 2].any():
        continue
    missing[b:b + n] = True
x[missing] = np.nan
t_all = np.arange(N, dtype=float)


def job(method):
    work = x.copy()
    bad = np.isnan(work)
    t, v = t_all[~bad], work[~bad]
    if method == "numpy.interp":
        work[bad] = np.interp(t_all[bad], t, v)
    else:
        work[bad] = method(t, v)(t_all[bad])
    return work


def interpolant_only(method):
    """Only the build and the evaluation, with the masks and the copy done beforehand."""
    bad = np.isnan(x)
    t, v, q = t_all[~bad], x[~bad], t_all[bad]
    if method == "numpy.interp":
        return lambda: np.interp(q, t, v)
    return lambda: method(t, v)(q)


print(f"{'':22s} {'whole job':>14s} {'interpolant only':>18s}")
for name, method in [("numpy.interp", "numpy.interp"), ("CubicSpline", CubicSpline),
                     ("PchipInterpolator", PchipInterpolator), ("Akima1DInterpolator", Akima1DInterpolator),
                     ("make_interp_spline k=5", lambda t, v: make_interp_spline(t, v, k=5))]:
    runs = timeit.repeat(lambda: job(method), number=5, repeat=5)
    only = timeit.repeat(interpolant_only(method), number=5, repeat=5)
    print(f"{name:22s} {min(runs) / 5 / N * 1e9:8.2f} ns/frame {min(only) / 5 / N * 1e9:12.2f} ns/frame")
