#!/usr/bin/env python3
"""Whole-run attitude propagation from Python: quatdyn.dynamics.simulate_attitude vs scipy's solve_ivp(DOP853)
with a numpy right-hand side, torque-free asymmetric body for 100 s, measured in the same run.

Both runs use the same method (DOP853) and tolerances, so they reach the same final error; the error of each
against the Jacobi closed form is printed beside its time. Not a test: nothing asserts a time.
Goal (issue 4): quatdyn ≥ 100x faster at the same final error. Run: make bench-python.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

import quatdyn.dynamics as dyn

J = np.diag([2.0, 3.0, 4.0])
J_INV = np.linalg.inv(J)
W0 = np.array([0.3, 0.2, 1.5])
Y0 = np.concatenate([[1.0, 0.0, 0.0, 0.0], W0])
T_END = 100.0


def rhs(t, y):
    qw, qx, qy, qz, p, q, r = y
    w = y[4:]
    qd = 0.5 * np.array([-qx * p - qy * q - qz * r, qw * p + qy * r - qz * q, qw * q - qx * r + qz * p,
                         qw * r + qx * q - qy * p])
    wd = J_INV @ (-np.cross(w, J @ w))
    return np.concatenate([qd, wd])


def best(fn, repeats):
    out, tbest = None, float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        tbest = min(tbest, time.perf_counter() - t0)
    return out, tbest


def main() -> None:
    exact = dyn.torque_free_jacobi(np.diag(J), W0, [T_END])["omega_b"][0]
    print(f"torque-free body, {T_END:g} s, error = |omega(T) - Jacobi| (rad/s)")
    print(f"{'rtol':>7} {'scipy s':>9} {'error':>9} {'nfev':>7} {'quatdyn ms':>11} {'error':>9} {'nfev':>7} {'speed-up':>9}")
    for rtol in (1e-8, 1e-10, 1e-12):
        atol = rtol * 1e-2
        sp, ts = best(lambda: solve_ivp(rhs, (0, T_END), Y0, method="DOP853", rtol=rtol, atol=atol), 2)
        qd, tq = best(lambda: dyn.simulate_attitude(J, Y0[:4], W0, (0, T_END), rtol=rtol, atol=atol,
                                                    stabilization=0.0), 20)
        es = np.linalg.norm(sp.y[4:, -1] - exact)
        eq = np.linalg.norm(qd.omega_b[-1] - exact)
        print(f"{rtol:7.0e} {ts:9.3f} {es:9.1e} {sp.nfev:7d} {tq * 1e3:11.3f} {eq:9.1e} {qd.nfev:7d} {ts / tq:8.0f}x")


if __name__ == "__main__":
    main()
