#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Golden values for gapless::rotation::minimum_jerk_interpolant, from SciPy and NumPy.

Run by hand from the repository root with a Python that has SciPy (checked with 1.10.1):

    /usr/bin/python3 tests/golden/generate_rotation_minimum_jerk.py > tests/golden/rotation_minimum_jerk_golden.hpp

The construction, written again from its definition (docs/reference/rotation.md) with
scipy.spatial.transform.Rotation and NumPy rather than ported from the C++:
  chart      x_k = (R_i^-1 * R_k).as_rotvec(), the rotation vectors of the knots in the chart
             of the piece's first knot i
  rates      per end of the piece, the knots from that end outward (i, i-1, ... and i+1, i+2, ...,
             at most derivative_knots): numpy.linalg.lstsq of [1, tau, tau^2] (m >= 3 knots),
             the difference quotient (m = 2), the chord rate x_{i+1}/h (m = 1); a = 0 for m < 3
  quintic    numpy.polynomial.Polynomial in u = s/h, its six coefficients from numpy.linalg.solve
             of the six end conditions (u-derivatives scaled by h and h^2)
  value      R_i * Rotation.from_rotvec(r(s))
  rates      body frame: SciPy's own _rotvec_dot_to_angular_rate_matrix and
             _angular_acceleration_nonlinear_term (scipy/spatial/transform/_rotation_spline.py),
             turned to the world frame with Rotation.apply; checked here against central
             differences of the value before anything is written.

Every input is rounded to a float32-representable number first, so the float and the double
tests build from identical inputs; the references are computed in double. Quaternions are
printed as (w, x, y, z), Eigen's constructor order (SciPy's as_quat is (x, y, z, w)).
"""

import os
import sys

import numpy as np
import scipy
from numpy.polynomial import Polynomial
from scipy.spatial.transform import Rotation
from scipy.spatial.transform._rotation_spline import (_angular_acceleration_nonlinear_term,
                                                      _rotvec_dot_to_angular_rate_matrix)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from generate_rotation import f32, f32_unit_quats, fmt, wxyz  # the shared conversions and printing


class MinimumJerk:
    def __init__(self, t, rotations, derivative_knots):
        self.t = np.asarray(t, dtype=np.float64)
        self.r = rotations
        n = len(self.t)
        self.pieces = []
        for i in range(n - 1):
            inverse = self.r[i].inv()
            x = np.array([(inverse * self.r[k]).as_rotvec() for k in range(n)])
            x[i] = 0.0
            h = self.t[i + 1] - self.t[i]
            p1 = x[i + 1]
            start = list(range(i, max(-1, i - derivative_knots), -1))
            end = list(range(i + 1, min(n, i + 1 + derivative_knots)))
            v0, a0 = self.rates(x, start, p1 / h)
            v1, a1 = self.rates(x, end, p1 / h)
            # Conditions on P(u) = r(h u): P(0), P'(0), P''(0), P(1), P'(1), P''(1).
            m = np.array([[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 2, 0, 0, 0],
                          [1, 1, 1, 1, 1, 1], [0, 1, 2, 3, 4, 5], [0, 0, 2, 6, 12, 20]], dtype=np.float64)
            rhs = np.vstack([np.zeros(3), h * v0, h * h * a0, p1, h * v1, h * h * a1])
            coefficients = np.linalg.solve(m, rhs)
            self.pieces.append((h, [Polynomial(coefficients[:, c]) for c in range(3)]))

    def rates(self, x, side, chord):
        if len(side) == 1:
            return chord, np.zeros(3)
        tau = self.t[side] - self.t[side[0]]
        if len(side) == 2:
            return (x[side[1]] - x[side[0]]) / tau[1], np.zeros(3)
        design = np.column_stack([np.ones_like(tau), tau, tau * tau])
        c, *_ = np.linalg.lstsq(design, x[side], rcond=None)
        return c[1], 2 * c[2]

    def evaluate(self, v):
        i = int(np.clip(np.searchsorted(self.t, v, side="right") - 1, 0, len(self.t) - 2))
        h, poly = self.pieces[i]
        u = (v - self.t[i]) / h
        r = np.array([p(u) for p in poly])
        rd = np.array([p.deriv(1)(u) for p in poly]) / h
        rdd = np.array([p.deriv(2)(u) for p in poly]) / (h * h)
        value = self.r[i] * Rotation.from_rotvec(r)
        a_inv = _rotvec_dot_to_angular_rate_matrix(r[None, :])[0]
        body_rate = a_inv @ rd
        body_acc = a_inv @ rdd + _angular_acceleration_nonlinear_term(r[None, :], rd[None, :])[0]
        return value, value.apply(body_rate), value.apply(body_acc)


def check_against_differences(f, points, scale):
    """The world rates against central differences of the value (a self-check of the script)."""
    d = 1e-5 * scale
    for v in points:
        _, w, a = f.evaluate(v)
        plus, w_plus, _ = f.evaluate(v + d)
        minus, w_minus, _ = f.evaluate(v - d)
        w_fd = (plus * minus.inv()).as_rotvec() / (2 * d)
        a_fd = (w_plus - w_minus) / (2 * d)
        assert np.linalg.norm(w - w_fd) < 1e-6 * max(1, np.linalg.norm(w)) / min(1, scale), (v, w, w_fd)
        assert np.linalg.norm(a - a_fd) < 1e-5 * max(1, np.linalg.norm(a)) / min(1, scale) ** 2, (v, a, a_fd)


def main():
    rng = np.random.default_rng(20250113)
    out = []
    w = out.append
    w("// SPDX-License-Identifier: MIT")
    w(f"// Generated by tests/golden/generate_rotation_minimum_jerk.py with SciPy {scipy.__version__} and "
      f"NumPy {np.__version__}; do not edit by hand.")
    w("// Quaternions are (w, x, y, z). Rates are in the world frame, rad per unit of t.")
    w("#pragma once")
    w("")
    w("#include <cstddef>")
    w("")
    w("namespace gapless_golden::rotation_minimum_jerk {")
    w("")
    w("struct jerk_case {")
    w("  const char* name;")
    w("  const double* t;")
    w("  const double* q;            // knots, 4 per knot")
    w("  std::size_t knots;")
    w("  int derivative_knots;")
    w("  const double* points;")
    w("  const double* value;        // 4 per point")
    w("  const double* velocity;     // world angular velocity, 3 per point")
    w("  const double* acceleration; // world angular acceleration, 3 per point")
    w("  std::size_t count;")
    w("};")

    sets = []
    # A wrist wandering over uneven knots: a random walk of turns of about 0.4 rad per knot.
    widths = rng.uniform(0.3, 1.2, size=11)
    t12 = f32(np.concatenate([[0.2], 0.2 + np.cumsum(widths)]))
    walk = [Rotation.from_rotvec(rng.normal(0, 0.6, 3))]
    for _ in range(11):
        walk.append(walk[-1] * Rotation.from_rotvec(rng.normal(0, 0.25, 3)))
    walk = Rotation.concatenate(walk)
    for k in (9, 4, 3, 2):
        sets.append((f"walk, derivative_knots {k}", t12, walk, k))
    sets.append(("two", f32([0.0, 1.5]), Rotation.from_euler("XYZ", [[10, 20, 30], [60, -40, 100]], degrees=True), 9))
    sets.append(("three", f32([0.0, 0.4, 1.3]),
                 Rotation.from_euler("ZYX", [[0, 0, 0], [30, 10, -20], [80, 50, 10]], degrees=True), 9))
    # A joint across a splice junction: frames -9 ... -1 and 25 ... 33 of a smooth turn (a
    # minimum-jerk-like profile in time) with a little noise; time in frames.
    frames = np.concatenate([np.arange(-9, 0), np.arange(25, 34)]).astype(np.float64)
    s = (frames + 20) / 60
    profile = s ** 3 * (10 - 15 * s + 6 * s * s)
    rv = np.column_stack([1.2 * profile, -0.4 * profile + 0.2 * np.sin(frames / 15), 0.3 + 0.5 * profile ** 2])
    rv = rv + rng.normal(0, 0.003, rv.shape)
    sets.append(("junction", f32(frames), Rotation.from_rotvec(rv), 9))

    names = []
    for idx, (name, t, rotations, k) in enumerate(sets):
        q = f32_unit_quats(wxyz(rotations))
        rot = Rotation.from_quat(q[:, [1, 2, 3, 0]])
        f = MinimumJerk(t, rot, k)
        span = t[-1] - t[0]
        inside = rng.uniform(t[0], t[-1], size=30)
        points = np.sort(f32(np.concatenate([t, inside, [t[0] - 0.05 * span, t[-1] + 0.05 * span]])))
        check_against_differences(f, inside, float(np.min(np.diff(t))))
        values, velocities, accelerations = [], [], []
        for v in points:
            value, omega, alpha = f.evaluate(v)
            values.append(wxyz(value)[0])
            velocities.append(omega)
            accelerations.append(alpha)
        w(f"// {name}")
        w(f"inline constexpr double case{idx}_t[] = {{{fmt(t)}}};")
        w(f"inline constexpr double case{idx}_q[] = {{{fmt(q)}}};")
        w(f"inline constexpr double case{idx}_points[] = {{{fmt(points)}}};")
        w(f"inline constexpr double case{idx}_value[] = {{{fmt(values)}}};")
        w(f"inline constexpr double case{idx}_velocity[] = {{{fmt(velocities)}}};")
        w(f"inline constexpr double case{idx}_acceleration[] = {{{fmt(accelerations)}}};")
        names.append((name, idx, len(t), k, len(points)))
    w("inline constexpr jerk_case jerk_cases[] = {")
    for name, idx, n, k, m in names:
        w(f'    {{"{name}", case{idx}_t, case{idx}_q, {n}, {k}, case{idx}_points, case{idx}_value, '
          f"case{idx}_velocity, case{idx}_acceleration, {m}}},")
    w("};")
    w("")
    w("} // namespace gapless_golden::rotation_minimum_jerk")
    print("\n".join(out))


if __name__ == "__main__":
    main()
