#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Golden values for gapless::filter::smoothing_spline, from SciPy.

Run by hand from the repository root with a Python that has SciPy (checked with 1.10.1):

    /usr/bin/python3 tests/golden/generate_smoothing_spline.py > tests/golden/smoothing_spline_golden.hpp

References:
  cubic   scipy.interpolate.make_smoothing_spline(t, x, w, lam): the minimiser of
          sum w_i (x_i - s(t_i))^2 + lam * int (s'')^2 (SciPy's docstring; GCVSPL's p for m = 2).
          With lam=None SciPy picks lam by GCV: its private _compute_optimal_gcv_parameter
          minimises its criterion GCV(lam) = (|x - s(t)|^2 / n) / (1 - tr A / n)^2 with
          minimize_scalar(bounds=(0, n), method='Bounded') (absolute xatol 1e-5). We record that
          lambda ("scipy_default_lambda") and also minimise SciPy's own criterion function
          (captured by wrapping minimize_scalar) to full precision in log(lam) ("lambda").
  quintic no SciPy routine exists. The reference is a dense, independent formulation: the
          smoothing spline is the natural quintic spline through its own fitted values g, so
          g = (W + lam K)^-1 W x with K[a][b] = int s_a''' s_b''' over [t_0, t_n-1], s_a being
          SciPy's natural quintic interpolant make_interp_spline(t, e_a, k=5,
          bc_type=([(3, 0), (4, 0)], [(3, 0), (4, 0)])) of the a-th unit vector (Gauss-Legendre,
          exact). The cubic cases are cross-checked with the same construction (k=3, natural).
          tr A = tr((W + lam K)^-1 W); GCV = n * sum w (x - g)^2 / (n - tr A)^2 (Craven & Wahba
          1979; GCVSPL WK(1)); the quintic GCV lambda minimises that in log(lam).

Every knot, value and weight is rounded to a float32-representable number first, so the
float and the double tests build from identical inputs; references are computed in double and
printed with 17 significant digits.
"""

import math
import sys

import numpy as np
import scipy
import scipy.interpolate._bsplines as scipy_bsplines
from numpy.polynomial.legendre import leggauss
from scipy.interpolate import make_interp_spline, make_smoothing_spline
from scipy.optimize import minimize_scalar

captured = {}
_original_minimize_scalar = scipy_bsplines.minimize_scalar


def _spy(fun, **kwargs):
    captured["criterion"] = fun
    result = _original_minimize_scalar(fun, **kwargs)
    captured["lambda"] = result.x
    return result


scipy_bsplines.minimize_scalar = _spy


def f32(a):
    return np.asarray(np.asarray(a, dtype=np.float64).astype(np.float32), dtype=np.float64)


def natural_bc(m):
    if m == 2:
        return "natural"
    return ([(3, 0.0), (4, 0.0)], [(3, 0.0), (4, 0.0)])


def penalty_matrix(t, m):
    n = len(t)
    nodes, weights = leggauss(2 * m)
    derivs = [make_interp_spline(t, np.eye(n)[a], k=2 * m - 1, bc_type=natural_bc(m)).derivative(m) for a in range(n)]
    K = np.zeros((n, n))
    for i in range(n - 1):
        a, b = t[i], t[i + 1]
        u = 0.5 * (a + b) + 0.5 * (b - a) * nodes
        ww = 0.5 * (b - a) * weights
        V = np.array([d(u) for d in derivs])
        K += (V * ww) @ V.T
    return K


def dense_fit(t, x, w, lam, K):
    W = np.diag(w)
    A = np.linalg.solve(W + lam * K, W)
    g = A @ x
    tr = np.trace(A)
    n = len(t)
    rss = float(np.sum(w * (x - g) ** 2))
    gcv = n * rss / (n - tr) ** 2
    return g, tr, gcv


def refine_log_minimum(fun, guess):
    zs = np.linspace(math.log(guess) - 20.0, math.log(guess) + 20.0, 201)
    vals = [fun(math.exp(z)) for z in zs]
    k = int(np.argmin(vals))
    assert 0 < k < len(zs) - 1, "GCV minimum at the edge of the search grid"
    r = minimize_scalar(lambda z: fun(math.exp(z)), bracket=(zs[k - 1], zs[k], zs[k + 1]), tol=1e-13)
    return math.exp(r.x)


def spaced(rng, start, stop, count):
    # Non-uniform knots with spacings between 0.4 and 1.6 times the mean, like a channel with
    # jittered or dropped frames (no near-coincident knots, which would make the dense
    # reference ill-conditioned).
    steps = np.cumsum(rng.uniform(0.4, 1.6, size=count - 1))
    return f32(start + (stop - start) * np.concatenate([[0.0], steps / steps[-1]]))


def fmt(values):
    return ", ".join(f"{v:.17g}" for v in values)


def points_for(t, rng, count):
    span = t[-1] - t[0]
    inside = rng.uniform(t[0], t[-1], size=count)
    outside = [t[0] - 0.05 * span, t[-1] + 0.05 * span]
    return np.sort(f32(np.concatenate([inside, outside])))


def main():
    rng = np.random.default_rng(20240612)
    cases = []

    def add(name, m, t, x, w, mode, lam=None):
        n = len(t)
        unit = w is None
        wv = np.ones(n) if unit else w
        K = penalty_matrix(t, m)
        scipy_default = 0.0
        if mode == "gcv":
            if m == 2:
                assert unit
                make_smoothing_spline(t, x)
                scipy_default = captured["lambda"]
                lam = refine_log_minimum(captured["criterion"], scipy_default)
            else:
                lam = refine_log_minimum(lambda l: dense_fit(t, x, wv, l, K)[2], ((t[-1] - t[0]) / (n - 1)) ** (2 * m - 1))
        g, tr, gcv = dense_fit(t, x, wv, lam, K)
        p = points_for(t, rng, 40)
        if m == 2:
            spl = make_smoothing_spline(t, x, w=None if unit else w, lam=lam)
            gap = np.max(np.abs(spl(t) - g)) / np.max(np.abs(g))
            assert gap < 1e-9, (name, gap)
            sys.stderr.write(f"{name}: SciPy vs dense fitted values {gap:.2e}\n")
        else:
            spl = make_interp_spline(t, g, k=5, bc_type=natural_bc(3))
        default_values = make_smoothing_spline(t, x, lam=scipy_default)(p) if scipy_default > 0 else None
        cases.append(dict(name=name, m=m, t=t, x=x, w=None if unit else w, mode=mode, lam=lam,
                          scipy_default=scipy_default, trace=tr, gcv=gcv, fitted=spl(t), points=p,
                          value=spl(p), first=spl.derivative(1)(p), second=spl.derivative(2)(p),
                          default_values=default_values))

    # Cubic, given lambda, non-uniform knots, n = 10.
    t10 = f32(np.cumsum(rng.uniform(0.2, 1.4, size=10)))
    x10 = f32(np.sin(t10) + 0.1 * rng.normal(size=10))
    for lam in (1e-3, 0.1, 2.5):
        add(f"cubic n=10 lam={lam}", 2, t10, x10, None, "given", lam)
    # Cubic, given lambda with weights, n = 40.
    t40 = spaced(rng, -2.0, 3.0, 40)
    x40 = f32(t40 ** 3 / 10 + np.cos(3 * t40) + 0.2 * rng.normal(size=40))
    w40 = f32(rng.uniform(0.3, 2.0, size=40))
    add("cubic n=40 weighted lam=0.05", 2, t40, x40, w40, "given", 0.05)
    # Cubic GCV: n = 10, 25, 120 non-uniform; n = 500 frame-like (100 Hz) on a time base in s.
    add("cubic n=10 gcv", 2, t10, x10, None, "gcv")
    t25 = spaced(rng, 0.0, 4.0, 25)
    add("cubic n=25 gcv", 2, t25, f32(np.exp(-t25) * 3 + 0.05 * rng.normal(size=25)), None, "gcv")
    t120 = spaced(rng, 0.0, 6.0, 120)
    add("cubic n=120 gcv", 2, t120, f32(np.sin(1.7 * t120) + 0.3 * rng.normal(size=120)), None, "gcv")
    frames = np.arange(500)
    keep = rng.uniform(size=500) > 0.1  # a few dropped frames: non-uniform spacing
    t500 = f32(frames[keep] / 100.0)
    x500 = f32(800.0 + 120.0 * np.sin(2 * np.pi * 0.9 * t500) + 40.0 * np.cos(2 * np.pi * 2.1 * t500)
               + rng.normal(0.0, 1.5, size=t500.size))
    add(f"cubic n={t500.size} frames gcv", 2, t500, x500, None, "gcv")
    # Quintic, given lambda and GCV.
    t12 = f32(np.cumsum(rng.uniform(0.3, 1.1, size=12)))
    x12 = f32(np.cos(t12) + 0.05 * rng.normal(size=12))
    for lam in (1e-4, 0.05):
        add(f"quintic n=12 lam={lam}", 3, t12, x12, None, "given", lam)
    add("quintic n=40 weighted lam=0.002", 3, t40, x40, w40, "given", 0.002)
    t60 = spaced(rng, 0.0, 5.0, 60)
    add("quintic n=60 gcv", 3, t60, f32(np.sin(2.0 * t60) + 0.15 * rng.normal(size=60)), None, "gcv")
    t200 = f32(np.arange(200) / 100.0)
    add("quintic n=200 frames gcv", 3, t200, f32(300.0 + 50.0 * np.sin(2 * np.pi * 1.3 * t200) + rng.normal(0.0, 0.8, size=200)),
        None, "gcv")

    out = sys.stdout
    out.write("// SPDX-License-Identifier: MIT\n")
    out.write(f"// Generated by tests/golden/generate_smoothing_spline.py with SciPy {scipy.__version__} and NumPy "
              f"{np.__version__}; do not edit by hand.\n")
    out.write("// Cubic: make_smoothing_spline(t, x, w, lam) and its GCV lambda; quintic: dense natural-spline\n"
              "// formulation (see the script).\n#pragma once\n\n#include <cstddef>\n\n"
              "namespace gapless_golden::smoothing_spline {\n\n"
              "struct spline_case {\n  const char* name;\n  int half_order;   // m: 2 cubic, 3 quintic\n"
              "  bool gcv;         // lambda chosen by GCV (else given)\n"
              "  double lambda;    // the given lambda, or the GCV minimiser to full precision\n"
              "  double scipy_default_lambda; // cubic GCV only: make_smoothing_spline(t, x)'s own lambda\n"
              "  double trace;     // tr A(lambda)\n  double gcv_score; // n RSS / (n - tr A)^2\n"
              "  const double* t;\n  const double* x;\n  const double* w; // nullptr: unit weights\n"
              "  const double* fitted;\n  std::size_t knots;\n"
              "  const double* points;\n  const double* value;\n  const double* first;\n  const double* second;\n"
              "  const double* scipy_default_value; // SciPy's curve at its own GCV lambda (cubic GCV), else nullptr\n"
              "  std::size_t count;\n};\n\n")
    for i, c in enumerate(cases):
        out.write(f"// {c['name']}\n")
        for key in ("t", "x", "fitted", "points", "value", "first", "second"):
            out.write(f"inline constexpr double case{i}_{key}[] = {{{fmt(c[key])}}};\n")
        if c["w"] is not None:
            out.write(f"inline constexpr double case{i}_w[] = {{{fmt(c['w'])}}};\n")
        if c["default_values"] is not None:
            out.write(f"inline constexpr double case{i}_default[] = {{{fmt(c['default_values'])}}};\n")
        out.write("\n")
    out.write("inline constexpr spline_case cases[] = {\n")
    for i, c in enumerate(cases):
        w = f"case{i}_w" if c["w"] is not None else "nullptr"
        d = f"case{i}_default" if c["default_values"] is not None else "nullptr"
        out.write(f"    {{\"{c['name']}\", {c['m']}, {'true' if c['mode'] == 'gcv' else 'false'}, {c['lam']:.17g}, "
                  f"{c['scipy_default']:.17g}, {c['trace']:.17g}, {c['gcv']:.17g}, case{i}_t, case{i}_x, {w}, "
                  f"case{i}_fitted, {len(c['t'])}, case{i}_points, case{i}_value, case{i}_first, case{i}_second, {d}, "
                  f"{len(c['points'])}}},\n")
    out.write("};\n\n} // namespace gapless_golden::smoothing_spline\n")
    for c in cases:
        extra = ""
        if c["scipy_default"] > 0:
            extra = f" scipy default {c['scipy_default']:.10g} ({(c['scipy_default'] / c['lam'] - 1) * 100:+.4f} %)"
        sys.stderr.write(f"{c['name']}: lambda {c['lam']:.10g} tr {c['trace']:.6f} gcv {c['gcv']:.6g}{extra}\n")


if __name__ == "__main__":
    main()
