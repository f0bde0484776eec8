#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Writes tests/golden/filter_golden.hpp: reference values for gapless::filter
(tests/filter_design_test.cpp, tests/filtfilt_test.cpp).

Sources:
  SciPy 1.10  butter / cheby2 (output='sos', fs=rate), sosfilt, sosfilt_zi, sosfiltfilt
              (default, padlen = 3*order, padtype even / constant / None), filtfilt(b, a)
              (default padlen 3*max(len(a), len(b)) and padlen 3*(max(len(a), len(b)) - 1)),
  Octave      butter + filtfilt (signal package) via tests/golden/generate_filter_octave.m
              (optional; without --octave those arrays are left out and the tests say so).

Run by hand from the repository root:

  /usr/bin/python3 tests/golden/generate_filter.py [--octave octave] > tests/golden/filter_golden.hpp

The signal is a sine mix plus Gaussian noise from a fixed seed, rounded to float32 so that the
float and the double tests filter the same samples; references are computed in double and
printed with 17 significant digits.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np
import scipy
from scipy import signal

SEED = 20240612
N_SAMPLES = 300
RATE = 100.0

# (rate, cutoff) for low/high-pass and (rate, low, high) for band designs, cycled over orders.
SINGLE = [(100.0, 6.0), (60.0, 10.0), (120.0, 25.0), (250.0, 40.0), (100.0, 45.0), (250.0, 2.0), (100.0, 0.5)]
BANDS = [(100.0, 3.0, 12.0), (60.0, 5.0, 20.0), (120.0, 8.0, 30.0), (250.0, 20.0, 60.0), (100.0, 30.0, 45.0),
         (250.0, 1.0, 10.0)]
ATTENUATIONS = [20.0, 40.0, 60.0, 30.0]

# Filters whose outputs on the signal are stored: (name, family, band, order, rs, f1, f2, rate, with_ba).
FILTERS = [
    ("butter4_low_6", "butterworth", "lowpass", 4, 0.0, 6.0, 0.0, RATE, True),
    ("butter3_low_10", "butterworth", "lowpass", 3, 0.0, 10.0, 0.0, RATE, True),
    ("butter2_high_2", "butterworth", "highpass", 2, 0.0, 2.0, 0.0, RATE, True),
    ("butter6_low_8", "butterworth", "lowpass", 6, 0.0, 8.0, 0.0, RATE, False),
    ("cheby2_5_band_4_15", "chebyshev2", "bandpass", 5, 40.0, 4.0, 15.0, RATE, False),
    ("cheby2_4_stop_8_20", "chebyshev2", "bandstop", 4, 30.0, 8.0, 20.0, RATE, False),
]
OCTAVE_FILTERS = ["butter4_low_6", "butter3_low_10", "butter2_high_2"]  # order of generate_filter_octave.m


def design(family, band, order, rs, f1, f2, rate, output="sos"):
    wn = f1 if band in ("lowpass", "highpass") else [f1, f2]
    if family == "butterworth":
        return signal.butter(order, wn, band, fs=rate, output=output)
    return signal.cheby2(order, rs, wn, band, fs=rate, output=output)


def pole_tie(sos):
    """True when two distinct poles are (nearly) equally far from the unit circle: zpk2sos's
    order then hinges on the last bit, and the case is not a fair golden value."""
    poles = np.concatenate([np.roots(row[3:]) for row in sos])
    d = np.sort(np.unique(np.round(np.abs(1 - np.abs(poles)), 13)))
    return len(d) > 1 and np.min(np.diff(d)) < 1e-9


def design_grid():
    cases = []
    for family in ("butterworth", "chebyshev2"):
        for band in ("lowpass", "highpass", "bandpass", "bandstop"):
            for order in range(1, 11):
                for variant in range(2):
                    rs = ATTENUATIONS[(order + variant) % len(ATTENUATIONS)] if family == "chebyshev2" else 0.0
                    if band in ("lowpass", "highpass"):
                        rate, f1 = SINGLE[(order + 3 * variant) % len(SINGLE)]
                        f2 = 0.0
                    else:
                        rate, f1, f2 = BANDS[(order + 3 * variant) % len(BANDS)]
                    sos = design(family, band, order, rs, f1, f2, rate)
                    if pole_tie(sos):
                        print(f"skipped {family} {band} {order} {f1} {f2} {rate}: pole tie", file=sys.stderr)
                        continue
                    cases.append((family, band, order, rs, f1, f2, rate, sos))
    return cases


def make_signal():
    rng = np.random.default_rng(SEED)
    t = np.arange(N_SAMPLES) / RATE
    x = (100.0 + 20.0 * np.sin(2 * np.pi * 1.3 * t) + 5.0 * np.sin(2 * np.pi * 7.0 * t + 0.4)
         + 2.0 * np.sin(2 * np.pi * 17.0 * t + 1.1) + rng.normal(0.0, 1.0, N_SAMPLES))
    return x.astype(np.float32).astype(np.float64)


def run_octave(octave, x):
    with tempfile.TemporaryDirectory() as d:
        src, dst = os.path.join(d, "x.txt"), os.path.join(d, "y.txt")
        np.savetxt(src, x, fmt="%.17g")
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "generate_filter_octave.m")
        subprocess.run([octave, "--no-gui", "--quiet", script, src, dst], check=True, stdout=subprocess.DEVNULL)
        with open(dst) as f:
            rows = [np.array([float(v) for v in line.split()]) for line in f if line.strip()]
        version = subprocess.run([octave, "--version"], check=True, capture_output=True, text=True).stdout.split("\n")[0]
    return dict(zip(OCTAVE_FILTERS, rows)), version


def array(name, values):
    values = np.asarray(values, dtype=np.float64).ravel()
    body = ", ".join(repr(float(v)) if np.isfinite(v) else "0" for v in values)
    lines = []
    line = "    "
    for item in body.split(", "):
        if len(line) + len(item) + 2 > 110:
            lines.append(line.rstrip())
            line = "    "
        line += item + ", "
    lines.append(line.rstrip().rstrip(","))
    return f"inline constexpr double {name}[] = {{\n" + "\n".join(lines) + "};\n"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--octave", help="the octave executable (optional)")
    args = parser.parse_args()

    x = make_signal()
    octave, octave_version = ({}, None)
    if args.octave:
        octave, octave_version = run_octave(args.octave, x)

    out = []
    w = out.append
    w("// SPDX-License-Identifier: MIT\n")
    w(f"// Generated by tests/golden/generate_filter.py (SciPy {scipy.__version__}, NumPy {np.__version__}")
    w(f"; {octave_version} via tests/golden/generate_filter_octave.m" if octave_version else "; no Octave")
    w("). Do not edit.\n#pragma once\n\n#include <cstddef>\n\nnamespace gapless_golden::filter {\n\n")
    w("struct design_case {\n  const char* family; // butterworth, chebyshev2\n  const char* band;   "
      "// lowpass, highpass, bandpass, bandstop\n  int order;\n  double rs_db; // Chebyshev II stop-band "
      "attenuation\n  double f1_hz, f2_hz, rate_hz;\n  std::size_t sections;\n  const double* sos; // rows b0 b1 b2 a0 "
      "a1 a2\n};\n\n")
    cases = design_grid()
    for i, c in enumerate(cases):
        w(array(f"design_{i}", c[7]))
    w("\ninline constexpr design_case designs[] = {\n")
    for i, (family, band, order, rs, f1, f2, rate, sos) in enumerate(cases):
        w(f'    {{"{family}", "{band}", {order}, {rs!r}, {f1!r}, {f2!r}, {rate!r}, {len(sos)}, design_{i}}},\n')
    w("};\n\n")

    w(f"// Signal: 100 + 20 sin(2π·1.3 t) + 5 sin(2π·7 t + 0.4) + 2 sin(2π·17 t + 1.1) + N(0, 1),\n"
      f"// t = i / {RATE!r} s, numpy default_rng({SEED}), rounded to float32.\n")
    w(f"inline constexpr std::size_t signal_length = {N_SAMPLES};\ninline constexpr double signal_rate_hz = {RATE!r};\n")
    w(array("signal", x))
    w("\nstruct filter_case {\n  const char* name;\n  const char* family;\n  const char* band;\n  int order;\n"
      "  double rs_db, f1_hz, f2_hz, rate_hz;\n  std::size_t sections;\n  const double* zi;          // sosfilt_zi\n"
      "  const double* sosfilt;     // sosfilt(sos, x)\n  const double* sosfilt_x0;  // sosfilt(sos, x, zi=zi*x[0])\n"
      "  const double* zf;          // its final state\n  const double* scipy;       // sosfiltfilt(sos, x)\n"
      "  const double* padlen_3n;   // sosfiltfilt(sos, x, padlen=3*order)\n"
      "  const double* even_20;     // sosfiltfilt(sos, x, padtype='even', padlen=20)\n"
      "  const double* constant_7;  // sosfiltfilt(sos, x, padtype='constant', padlen=7)\n"
      "  const double* no_pad;      // sosfiltfilt(sos, x, padtype=None)\n"
      "  const double* ba_default;  // filtfilt(b, a, x) or nullptr\n"
      "  const double* ba_matlab;   // filtfilt(b, a, x, padlen=3*(max(len(a), len(b)) - 1)) or nullptr\n"
      "  const double* octave;      // Octave filtfilt(b, a, x) or nullptr\n};\n\n")
    rows = []
    for name, family, band, order, rs, f1, f2, rate, with_ba in FILTERS:
        sos = design(family, band, order, rs, f1, f2, rate)
        zi = signal.sosfilt_zi(sos)
        w(array(f"{name}_zi", zi))
        w(array(f"{name}_sosfilt", signal.sosfilt(sos, x)))
        y, zf = signal.sosfilt(sos, x, zi=zi * x[0])
        w(array(f"{name}_sosfilt_x0", y))
        w(array(f"{name}_zf", zf))
        w(array(f"{name}_scipy", signal.sosfiltfilt(sos, x)))
        eff_order = 2 * len(sos) - min((sos[:, 2] == 0).sum(), (sos[:, 5] == 0).sum())
        assert eff_order == (order if band in ("lowpass", "highpass") else 2 * order)
        w(array(f"{name}_padlen_3n", signal.sosfiltfilt(sos, x, padlen=3 * eff_order)))
        w(array(f"{name}_even_20", signal.sosfiltfilt(sos, x, padtype="even", padlen=20)))
        w(array(f"{name}_constant_7", signal.sosfiltfilt(sos, x, padtype="constant", padlen=7)))
        w(array(f"{name}_no_pad", signal.sosfiltfilt(sos, x, padtype=None)))
        ba_default = ba_matlab = oct_name = "nullptr"
        if with_ba:
            b, a = design(family, band, order, rs, f1, f2, rate, output="ba")
            w(array(f"{name}_ba_default", signal.filtfilt(b, a, x)))
            w(array(f"{name}_ba_matlab", signal.filtfilt(b, a, x, padlen=3 * (max(len(a), len(b)) - 1))))
            ba_default, ba_matlab = f"{name}_ba_default", f"{name}_ba_matlab"
        if name in octave:
            w(array(f"{name}_octave", octave[name]))
            oct_name = f"{name}_octave"
        rows.append(f'    {{"{name}", "{family}", "{band}", {order}, {rs!r}, {f1!r}, {f2!r}, {rate!r}, {len(sos)}, '
                    f"{name}_zi, {name}_sosfilt, {name}_sosfilt_x0, {name}_zf, {name}_scipy, {name}_padlen_3n, "
                    f"{name}_even_20, {name}_constant_7, {name}_no_pad, {ba_default}, {ba_matlab}, {oct_name}}},\n")
    w("\ninline constexpr filter_case filters[] = {\n" + "".join(rows) + "};\n\n")
    w("} // namespace gapless_golden::filter\n")
    sys.stdout.write("".join(out))


if __name__ == "__main__":
    main()
