#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Writes tests/golden/metrics_golden.hpp: speed profiles, SPARC, LDLJ and dynamic time warping
computed independently with NumPy / SciPy (tests/metrics_test.cpp checks gapless::metrics
against them).

References:
  speed   numpy.gradient per axis (central differences inside, first-order one-sided at the
          ends), then the Euclidean norm; a gap row makes itself and its two neighbours NaN.
  SPARC   Balasubramanian, Melendez-Calderon, Roby-Brami, Burdet (2015), J NeuroEng Rehabil
          12:112, as the authors' code siva82kb/SPARC `sparc(movement, fs, padlevel, fc,
          amp_th)` defines it: numpy.fft.fft zero-padded to 2^(ceil(log2 N) + padlevel),
          magnitude normalised by its maximum, bins f <= fc, then the bins from the first to the
          last one >= amp_th, arc length with the frequency axis normalised to that band.
  LDLJ    the same code's `log_dimensionless_jerk(movement, fs)` on a speed profile:
          -ln(N dt)^3 / max|v|^2 * sum((diff(v, 2) / dt^2)^2) * dt).
  DTW     Sakoe & Chiba (1978): D(i, j) = c(i, j) + min(D(i-1, j-1), D(i-1, j), D(i, j-1)),
          c = Euclidean distance (scipy.spatial.distance.cdist), cells outside the band
          |j (n-1) - i (m-1)| <= band * (max(n, m) - 1) excluded (band 0: none); the path
          traced back from (n-1, m-1) preferring the diagonal, then (i-1, j), then (i, j-1).

Every input sample is rounded to a float32-representable number first, so the float and the
double tests build from identical inputs; references are computed in double and printed with
17 significant digits.

Run from the repository root:  /usr/bin/python3 tests/golden/generate_metrics.py
"""
import numpy as np
import scipy
from scipy.spatial.distance import cdist


def f32(x):
    return np.asarray(x, dtype=np.float32).astype(np.float64)


def minimum_jerk(s):
    s = np.clip(s, 0.0, 1.0)
    return 10 * s**3 - 15 * s**4 + 6 * s**5


# --- the signals ------------------------------------------------------------------------------

def reach_two_peaks():
    """Two overlapping submovements along a curved path, 2 s at 120 Hz."""
    rate = 120.0
    t = np.arange(240) / rate
    s1, s2 = minimum_jerk((t - 0.1) / 0.9), minimum_jerk((t - 0.8) / 1.0)
    xyz = np.column_stack([300 * s1 + 200 * s2 + 100, 80 * np.sin(np.pi * s1) - 40 * s2 + 250,
                           50 * s2 + 900])
    return "reach_two_peaks", rate, f32(xyz)


def tremor_reach():
    """A 400 mm minimum-jerk reach in 1.5 s with a 2 mm, 7 Hz tremor, 100 Hz."""
    rate = 100.0
    t = np.arange(151) / rate
    s = minimum_jerk(t / 1.5)
    tremor = 2 * np.sin(2 * np.pi * 7 * t)
    xyz = np.column_stack([400 * s - 200, 120 + tremor, 1000 + 0.5 * tremor])
    return "tremor_reach", rate, f32(xyz)


def sign_like():
    """A Lissajous hand path, 2.7 s at 200 Hz (a length that is not a power of two)."""
    rate = 200.0
    t = np.arange(540) / rate
    xyz = np.column_stack([150 * np.sin(2 * np.pi * 0.8 * t) + 800,
                           100 * np.sin(2 * np.pi * 1.3 * t + 0.4) - 300,
                           60 * np.cos(2 * np.pi * 0.5 * t) + 1200])
    return "sign_like", rate, f32(xyz)


def gappy_path():
    """A short helix with a gap at row 12 (speed only)."""
    rate = 50.0
    t = np.arange(30) / rate
    xyz = f32(np.column_stack([100 * np.cos(3 * t), 100 * np.sin(3 * t), 40 * t + 0.3 * t**2]))
    xyz[12, :] = np.nan
    return "gappy_path", rate, xyz


# --- the reference algorithms -----------------------------------------------------------------

def speed_profile(xyz, rate):
    v = np.gradient(xyz, 1.0 / rate, axis=0)
    speed = np.linalg.norm(v, axis=1)
    for r in np.nonzero(np.isnan(xyz).any(axis=1))[0]:
        speed[max(r - 1, 0):r + 2] = np.nan
    return speed


def sparc(movement, fs, padlevel=4, fc=10.0, amp_th=0.05):
    nfft = int(pow(2, np.ceil(np.log2(len(movement))) + padlevel))
    f = np.arange(0, fs, fs / nfft)
    mf = np.abs(np.fft.fft(movement, nfft))
    mf = mf / mf.max()
    band = f <= fc
    f_sel, mf_sel = f[band], mf[band]
    above = np.nonzero(mf_sel >= amp_th)[0]
    f_sel, mf_sel = f_sel[above[0]:above[-1] + 1], mf_sel[above[0]:above[-1] + 1]
    return -np.sum(np.sqrt((np.diff(f_sel) / (f_sel[-1] - f_sel[0]))**2 + np.diff(mf_sel)**2))


def ldlj(movement, fs):
    dt = 1.0 / fs
    jerk = np.diff(movement, 2) / dt**2
    dimensionless = (len(movement) * dt)**3 / np.max(np.abs(movement))**2 * np.sum(jerk**2) * dt
    return -np.log(dimensionless)


def dtw(a, b, band=0):
    n, m = len(a), len(b)
    cost = cdist(a, b)
    ii, jj = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    if band > 0:
        outside = np.abs(jj * (n - 1) - ii * (m - 1)) > band * (max(n, m) - 1)
        cost[outside] = np.inf
    acc = np.full((n + 1, m + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(n):
        for j in range(m):
            prev = acc[i, j] if (i, j) == (0, 0) else min(acc[i, j], acc[i, j + 1], acc[i + 1, j])
            acc[i + 1, j + 1] = cost[i, j] + prev
    i, j, path = n - 1, m - 1, [(n - 1, m - 1)]
    while (i, j) != (0, 0):
        steps = [(i - 1, j - 1), (i - 1, j), (i, j - 1)]
        steps = [(p, q) for p, q in steps if p >= 0 and q >= 0]
        i, j = min(steps, key=lambda pq: acc[pq[0] + 1, pq[1] + 1])  # min keeps the first of ties
        path.append((i, j))
    path.reverse()
    total = acc[n, m]
    return path, total, total / len(path)


def dtw_sequences():
    i, j = np.arange(40), np.arange(55)
    a = np.column_stack([np.sin(0.2 * i), np.cos(0.13 * i), 0.05 * i])
    b = np.column_stack([np.sin(0.15 * j + 0.3), np.cos(0.1 * j), 0.04 * j + 0.1])
    return f32(a), f32(b)


# --- output -----------------------------------------------------------------------------------

def number(v):
    return "nan" if np.isnan(v) else repr(float(v))


def array(name, values, per_line=6):
    values = list(values)
    lines = [f"inline constexpr double {name}[] = {{"]
    for k in range(0, len(values), per_line):
        lines.append("    " + ", ".join(number(v) for v in values[k:k + per_line]) + ",")
    lines.append("};")
    return lines


def main():
    out = [
        "// SPDX-License-Identifier: MIT",
        f"// Generated by tests/golden/generate_metrics.py (NumPy {np.__version__}, SciPy {scipy.__version__}). Do not edit.",
        "// Speed profiles (numpy.gradient), SPARC and LDLJ as siva82kb/SPARC defines them, DTW (see",
        "// the script). Inputs are float32-representable; \"nan\" marks a gap.",
        "#pragma once",
        "",
        "#include <cstddef>",
        "#include <limits>",
        "",
        "namespace gapless::golden::metrics {",
        "",
        "inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();",
        "",
        "struct trajectory_case {",
        "  const char* name;",
        "  double rate_hz;",
        "  std::size_t frames;",
        "  const double* xyz;   // frames × 3, row by row",
        "  const double* speed; // frames",
        "  double sparc;        // default options",
        "  double sparc_custom; // pad_level 5, cutoff 6 Hz, amplitude threshold 0.1",
        "  double ldlj;",
        "};",
        "",
    ]
    cases = []
    for make in (reach_two_peaks, tremor_reach, sign_like, gappy_path):
        name, rate, xyz = make()
        speed = speed_profile(xyz, rate)
        smooth = not np.isnan(speed).any()
        out += array(f"{name}_xyz", xyz.ravel(), 3)
        out += array(f"{name}_speed", speed)
        out.append("")
        cases.append((name, rate, len(xyz),
                      sparc(speed, rate) if smooth else np.nan,
                      sparc(speed, rate, padlevel=5, fc=6.0, amp_th=0.1) if smooth else np.nan,
                      ldlj(speed, rate) if smooth else np.nan))
    out.append("inline constexpr trajectory_case trajectories[] = {")
    for name, rate, frames, s, sc, l in cases:
        out.append(f"    {{\"{name}\", {rate!r}, {frames}, {name}_xyz, {name}_speed, {number(s)}, {number(sc)}, "
                   f"{number(l)}}},")
    out += ["};", ""]

    a, b = dtw_sequences()
    out += ["// DTW: a is 40 × 3, b is 55 × 3, row by row."]
    out += array("dtw_a", a.ravel(), 3)
    out += array("dtw_b", b.ravel(), 3)
    out += ["", "struct dtw_case {", "  long band;", "  double total_cost, mean_cost;", "  std::size_t path_size;",
            "  const long* path; // pairs (i, j)", "};", ""]
    rows = []
    for band in (0, 2):
        path, total, mean = dtw(a, b, band)
        out.append(f"inline constexpr long dtw_path_band{band}[] = {{")
        flat = [v for pair in path for v in pair]
        for k in range(0, len(flat), 16):
            out.append("    " + ", ".join(str(v) for v in flat[k:k + 16]) + ",")
        out.append("};")
        rows.append(f"    {{{band}, {total!r}, {mean!r}, {len(path)}, dtw_path_band{band}}},")
    out += ["inline constexpr dtw_case dtw_cases[] = {"] + rows + ["};", "", "} // namespace gapless::golden::metrics", ""]
    with open("tests/golden/metrics_golden.hpp", "w") as header:
        header.write("\n".join(out))

    # The authors' docstring values, as a check of this script.
    t = np.arange(-1, 1, 0.01)
    move = np.exp(-5 * t**2)
    assert f"{sparc(move, 100.0):.5f}" == "-1.41403" and f"{ldlj(move, 100.0):.5f}" == "-5.81636"


if __name__ == "__main__":
    main()
