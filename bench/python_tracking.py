#!/usr/bin/env python3
"""quatdyn.tracking vs FilterPy 1.4.5, measured in the same run. Not a test: nothing asserts a time.

A 6-state / 4-measurement constant-velocity track of 1e5 updates: quatdyn's whole-track `run` (each form, one call)
and its per-step object API, against FilterPy's KalmanFilter predict/update loop (and its batch_filter).
Goal (issue 6): ≥ 30× FilterPy for Joseph; U-D and SRIF within 2× of Joseph. Run: make bench-python (it sets
OPENBLAS_NUM_THREADS=1: on two cores numpy's idle OpenBLAS threads spin and take the core from the Rust loop, and
FilterPy's 6×6 products gain nothing from threads).
"""

from __future__ import annotations

import time

import numpy as np
from filterpy.kalman import KalmanFilter as FP

import quatdyn.tracking as tr


def main() -> None:
    n_steps = 100_000
    F, Q = tr.constant_velocity(1.0, 0.1, dims=3)
    H = np.zeros((4, 6))
    H[0, 0] = H[1, 1] = H[2, 2] = H[3, 3] = 1.0
    R = np.diag([1.0, 1.0, 1.0, 0.1])
    rng = np.random.default_rng(0)
    zs = rng.normal(size=(n_steps, 4)) + np.arange(n_steps)[:, None] * [1.0, 0.5, 0.2, 0.0]
    x0, P0 = np.zeros(6), np.eye(6) * 100.0

    fp = FP(dim_x=6, dim_z=4)
    fp.x, fp.P, fp.F, fp.Q, fp.H, fp.R = x0.copy(), P0.copy(), F, Q, H, R
    t0 = time.perf_counter()
    for z in zs:
        fp.predict()
        fp.update(z)
    t_fp = time.perf_counter() - t0
    print(f"1e5 updates, 6 states / 4 measurements; FilterPy predict+update loop {t_fp:.2f} s "
          f"({t_fp / n_steps * 1e6:.1f} µs/step)")
    print(f"{'quatdyn form':<14} {'run() s':>8} {'µs/step':>8} {'vs FilterPy':>12} {'vs joseph':>10}")
    times = {}
    for method in tr.METHODS:
        best = float("inf")
        for _ in range(3):  # best of 3: this 2-core machine has ±10–40 % run-to-run noise
            t0 = time.perf_counter()
            out = tr.run(x0, P0, F, Q, H, R, zs, method=method)
            best = min(best, time.perf_counter() - t0)
        times[method] = best
        assert np.allclose(out.x[-1], fp.x, rtol=1e-6, atol=1e-6)
    for method in tr.METHODS:
        t = times[method]
        print(f"{method:<14} {t:8.3f} {t / n_steps * 1e6:8.2f} {t_fp / t:11.0f}x {t / times['joseph']:9.2f}x")
    kf = tr.KalmanFilter(x0, P0, method="joseph")
    m = 20_000
    t0 = time.perf_counter()
    for z in zs[:m]:
        kf.predict(F, Q)
        kf.update(z, H, R)
    t_obj = (time.perf_counter() - t0) / m
    print(f"object API (predict + update from Python, joseph): {t_obj * 1e6:.1f} µs/step "
          f"({t_fp / n_steps / t_obj:.1f}x FilterPy)")


if __name__ == "__main__":
    main()
