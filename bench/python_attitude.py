#!/usr/bin/env python3
"""quatdyn.attitude vs ahrs 0.4 (same data, same run): the MEKF over a batch of cycles (gyro propagation + one
gravity-direction update each; ahrs's EKF on the same gyro and accelerometer samples, which has no gyro-bias
states) and QUEST per call (ahrs.filters.QUEST from an accelerometer and a magnetometer sample).

Goals (issue 19): the batch ≥ 30× ahrs's EKF per cycle; QUEST per call against ahrs.QUEST.
Run: make bench-python (or .venv/bin/python bench/python_attitude.py [--quick]). Not a test: nothing asserts a time.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from ahrs.filters import EKF, QUEST

import quatdyn.attitude as att


def best(fn, repeats: int) -> float:
    t = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return min(t)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer cycles")
    args = ap.parse_args()
    n_ours, n_ahrs = (20_000, 2_000) if args.quick else (100_000, 20_000)
    rng = np.random.default_rng(0)
    dt = 0.01
    gyr = rng.normal(size=(n_ours, 3)) * 0.01
    acc = np.tile([0.0, 0.0, 9.81], (n_ours, 1)) + rng.normal(size=(n_ours, 3)) * 0.05
    down = acc / np.linalg.norm(acc, axis=1, keepdims=True)
    up = np.array([[0.0, 0.0, 1.0]])

    def ours() -> None:
        f = att.MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-3, sigma_u=1e-5, sigma_attitude0=0.1, sigma_bias0=1e-2)
        f.run(gyr, dt, vectors=(down[:, None, :], up, [5e-3]))

    def theirs() -> None:
        EKF(gyr=gyr[:n_ahrs], acc=acc[:n_ahrs], frequency=1 / dt)

    tq = best(ours, 5) / n_ours
    ta = best(theirs, 1 if not args.quick else 2) / n_ahrs
    print(f"MEKF batch, µs per cycle (gyro step + one vector update): quatdyn {tq * 1e6:.3f} ({n_ours} cycles), "
          f"ahrs EKF {ta * 1e6:.1f} ({n_ahrs} cycles): {ta / tq:.0f}x")

    mag = np.array([20.0, 0.0, -40.0])
    body = np.vstack([down[0], mag / np.linalg.norm(mag)])
    reference = np.array([[0.0, 0.0, 1.0], [0.6, 0.0, -0.8]])
    q = QUEST()
    calls = 2000 if args.quick else 10_000
    tq = best(lambda: [att.quest(body, reference, sigma=[1e-3, 1e-2]) for _ in range(calls)], 3) / calls
    ta = best(lambda: [q.estimate(acc[0], mag) for _ in range(calls // 10)], 3) / (calls // 10)
    print(f"QUEST per call, µs: quatdyn {tq * 1e6:.2f} (with covariance and loss), ahrs {ta * 1e6:.1f}: {ta / tq:.0f}x")


if __name__ == "__main__":
    main()
