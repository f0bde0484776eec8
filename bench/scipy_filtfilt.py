#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""SciPy's side of bench/filter_bench.cpp: filtfilt and sosfiltfilt of a 4th-order
Butterworth (6 Hz at 100 Hz) on one channel of 100 000 samples, ns per sample.
Run with Debian's python3-scipy:  /usr/bin/python3 bench/scipy_filtfilt.py"""
import timeit

import numpy as np
from scipy.signal import butter, filtfilt, sosfiltfilt

N = 100_000
rng = np.random.default_rng(1)
x = 200 * np.sin(0.013 * np.arange(N) + 1) + rng.normal(0, 0.5, N)
b, a = butter(4, 6.0, fs=100.0)
sos = butter(4, 6.0, fs=100.0, output="sos")
for name, fn in [("filtfilt(b, a)", lambda: filtfilt(b, a, x)), ("sosfiltfilt", lambda: sosfiltfilt(sos, x))]:
    t = min(timeit.repeat(fn, number=20, repeat=5)) / 20
    print(f"{name:16s} {t / N * 1e9:6.2f} ns/sample")
