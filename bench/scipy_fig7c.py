#!/usr/bin/python3
"""The baseline of the whole-process benchmark: the paper's Fig. 7c run (2 N steps on the
cables (1,1) and (2,1) of the DCM-CDCR from the upright rest) integrated by SciPy's
solve_ivp on the closed forms of the two-module model, written out as `cdcr simulate`
writes its time series (t, theta1, theta2, dtheta1, dtheta2 on the output grid).

    /usr/bin/python3 bench/scipy_fig7c.py --duration 0.3 --dt-out 0.001 --out out/bench/scipy

The closed forms follow the paper's Eqs. (1)-(13) for its crossed planes (module 1 bends in
x-z, module 2 in the y-z plane of module 1's tip; docs/model.md), with the conventions and
corrections of docs/model.md: gravity +m g z for the upright robot, the rotational kinetic
energy at each module's mid point with I_z = I_x + I_y, and no friction. Writing
    f0 = sin x / x,  f1 = (1 - cos x) / x,  g1 = (x - sin x) / x^2,  g2 = (1 - cos x) / x^2
(the tip and centre-of-mass coordinates of an arc of unit length), the centres of mass are
    r_1G = l (g1(t1), 0, g2(t1)),   r_2G = l (f1(t1) + sin t1 g2(t2), g1(t2), f0(t1) + cos t1 g2(t2)),
the mid-point angular velocities give the rotational terms, and
    M11 = m l^2 (g1'(t1)^2 + g2'(t1)^2 + f1'(t1)^2 + f0'(t1)^2 + g2(t2)^2 + 2 g2(t1) g2(t2))
          + I_y / 4 + I_y cos^2(t2/2) + I_z sin^2(t2/2)
    M12 = m l^2 g1(t1) g2'(t2),        M22 = m l^2 (g1'(t2)^2 + g2'(t2)^2) + I_x / 4
    K1  = (E I / l) t1 + m g l (g2'(t1) + f0'(t1) - sin t1 g2(t2)),   K2 = (E I / l) t2 + m g l cos t1 g2'(t2)
(the paper's Appendix B M12, M22 translational part and K1; K2 with its gravity sign and M22
with I_x / 4 as docs/model.md corrects them). The Coriolis vector comes from the Christoffel
symbols of M (c = C(q, dq) dq with the paper's three products dq1^2, dq1 dq2, dq2^2). The
quotients cancel near zero bending (and divide by zero at the upright start), so below
|x| = 0.5 each function is its Maclaurin series, as in the library.

Integrator: solve_ivp's RK45 (Dormand-Prince 5(4), the library's default dopri5) with the
scenario's tolerances rtol = 1e-10, atol = 1e-12 and the output grid as t_eval.
"""
import argparse
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

# The paper's robot (Table 1 in SI, as the dcm-cdcr preset).
L = 0.090            # module length [m]
MASS = 0.02621       # movable mass of a module [kg]
IX, IY = 1.7570e-7, 1.7313e-7  # local inertia [kg m^2]
IZ = IX + IY         # thin-plate rule [kg m^2]
EI = 2.0e11 * 8.1797e-13  # bending stiffness [N m^2]
G = 9.81             # [m/s^2]
D = 0.046            # distance between the cables of a pair [m]

SERIES_BELOW = 0.5   # [rad]
TERMS = 9            # x^18 / 19! < 1e-22 at |x| = 0.5


def _series(power, offset):
    """Coefficients (a_n, k) of sum_n a_n x^k, k = 2n + power, a_n = (-1)^n / (k + offset)!."""
    return [((-1) ** n / math.factorial(2 * n + power + offset), 2 * n + power) for n in range(TERMS)]


_F0, _F1, _G1, _G2 = _series(0, 1), _series(1, 1), _series(1, 2), _series(0, 2)


def _jet(coefficients, x):
    v = d1 = d2 = 0.0
    for a, k in coefficients:
        v += a * x ** k
        if k >= 1:
            d1 += a * k * x ** (k - 1)
        if k >= 2:
            d2 += a * k * (k - 1) * x ** (k - 2)
    return v, d1, d2


def arc_functions(x):
    """(f0, f0', f0''), (f1, ...), (g1, ...), (g2, ...) at x."""
    if abs(x) < SERIES_BELOW:
        return _jet(_F0, x), _jet(_F1, x), _jet(_G1, x), _jet(_G2, x)
    s, c = math.sin(x), math.cos(x)
    x2, x3, x4 = x * x, x * x * x, x * x * x * x
    f0 = (s / x, c / x - s / x2, -s / x - 2 * c / x2 + 2 * s / x3)
    f1 = ((1 - c) / x, s / x - (1 - c) / x2, c / x - 2 * s / x2 + 2 * (1 - c) / x3)
    g1 = ((x - s) / x2, (1 - c) / x2 - 2 * (x - s) / x3, s / x2 - 4 * (1 - c) / x3 + 6 * (x - s) / x4)
    g2 = ((1 - c) / x2, s / x2 - 2 * (1 - c) / x3, c / x2 - 4 * s / x3 + 6 * (1 - c) / x4)
    return f0, f1, g1, g2


def rhs_factory(Q1, Q2):
    ml2, mgl, k = MASS * L * L, MASS * G * L, EI / L

    def rhs(t, S):
        t1, t2, w1, w2 = S
        (_, f0d, f0dd), (_, f1d, f1dd), (g1a, g1d, g1dd), (g2a, g2d, g2dd) = arc_functions(t1)
        _, _, (_, h1d, h1dd), (h2a, h2d, h2dd) = arc_functions(t2)
        s1, c1 = math.sin(t1), math.cos(t1)
        s2 = math.sin(t2)
        M11 = ml2 * (g1d * g1d + g2d * g2d + f1d * f1d + f0d * f0d + h2a * h2a + 2 * g2a * h2a) \
            + IY / 4 + IY * math.cos(0.5 * t2) ** 2 + IZ * math.sin(0.5 * t2) ** 2
        M12 = ml2 * g1a * h2d
        M22 = ml2 * (h1d * h1d + h2d * h2d) + IX / 4
        # dM_ij / dt_k
        M11_1 = 2 * ml2 * (g1d * g1dd + g2d * g2dd + f1d * f1dd + f0d * f0dd + g2d * h2a)
        M11_2 = 2 * ml2 * (h2a * h2d + g2a * h2d) + 0.5 * (IZ - IY) * s2
        M12_1 = ml2 * g1d * h2d
        M12_2 = ml2 * g1a * h2dd
        M22_2 = 2 * ml2 * (h1d * h1dd + h2d * h2dd)
        # c = C(q, dq) dq from the Christoffel symbols (dM22/dt1 = 0)
        C1 = 0.5 * M11_1 * w1 * w1 + M11_2 * w1 * w2 + M12_2 * w2 * w2
        C2 = (M12_1 - 0.5 * M11_2) * w1 * w1 + 0.5 * M22_2 * w2 * w2
        K1 = k * t1 + mgl * (g2d + f0d - s1 * h2a)
        K2 = k * t2 + mgl * c1 * h2d
        r1, r2 = Q1 - C1 - K1, Q2 - C2 - K2
        det = M11 * M22 - M12 * M12
        return [w1, w2, (M22 * r1 - M12 * r2) / det, (M11 * r2 - M12 * r1) / det]

    return rhs


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--duration", type=float, default=0.3, help="[s]")
    p.add_argument("--dt-out", type=float, default=1e-4, help="output grid spacing [s]")
    p.add_argument("--tension", type=float, default=2.0, help="step on cables (1,1) and (2,1) [N]")
    p.add_argument("--rtol", type=float, default=1e-10)
    p.add_argument("--atol", type=float, default=1e-12)
    p.add_argument("--out", default="out/bench/scipy_fig7c", help="folder for timeseries.csv")
    a = p.parse_args()
    n = int(math.floor(a.duration / a.dt_out * (1 + 1e-12)))
    t_eval = np.arange(n + 1) * a.dt_out
    if a.duration - t_eval[-1] > 1e-9 * a.dt_out:
        t_eval = np.append(t_eval, a.duration)
    else:
        t_eval[-1] = a.duration
    Q = 0.5 * D * a.tension  # Q_k = (d/2)(F_k,1 - F_k,2), Eq. (13)
    start = time.perf_counter()
    sol = solve_ivp(rhs_factory(Q, Q), (0.0, a.duration), [0.0, 0.0, 0.0, 0.0], method="RK45", t_eval=t_eval,
                    rtol=a.rtol, atol=a.atol)
    wall = time.perf_counter() - start
    if not sol.success:
        print(f"scipy_fig7c: {sol.message}", file=sys.stderr)
        return 1
    os.makedirs(a.out, exist_ok=True)
    data = np.column_stack([sol.t, sol.y[0], sol.y[1], sol.y[2], sol.y[3]])
    np.savetxt(os.path.join(a.out, "timeseries.csv"), data, delimiter=",", fmt="%.17g",
               header="t,theta1,theta2,dtheta1,dtheta2", comments="")
    print(f"scipy_fig7c: {len(sol.t)} samples over {a.duration} s, {sol.nfev} evaluations, {wall:.3f} s -> {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
