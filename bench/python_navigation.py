#!/usr/bin/env python3
"""quatdyn.navigation vs inu 2.5 (Inertial Navigation Utilities, pure numpy), same data, same run: an hour at
100 Hz of a manoeuvring flight from the trajectory-to-IMU generator. Free-inertial strapdown in both (inu's
`mech` on the mean rates of each sample; quatdyn's `strapdown` on the increments, 1- and 2-sample), and
quatdyn's INS/GNSS with 1 Hz fixes.

Goals (issue 33): strapdown ≥ 100× inu's; INS/GNSS over the hour with 1 Hz GNSS in < 0.5 s.
Run: make bench-python (or .venv/bin/python bench/python_navigation.py [--quick]). Not a test: nothing asserts a
time; the errors of both against the truth are printed beside the times.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import quatdyn.navigation as nav

A, E2 = 6378137.0, 6.69437999014e-3


def best(fn, repeats: int) -> tuple[float, object]:
    out, t = None, []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        t.append(time.perf_counter() - t0)
    return min(t), out


def horizontal(lat, lon, lat_t, lon_t) -> float:
    la = math.radians(float(np.mean(lat_t)))
    rn = A * (1 - E2) / (1 - E2 * math.sin(la) ** 2) ** 1.5
    re = A / math.sqrt(1 - E2 * math.sin(la) ** 2)
    return float(np.max(np.hypot(np.radians(lat - lat_t) * rn, np.radians(lon - lon_t) * re * math.cos(la))))


def main() -> None:
    import inu

    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="ten minutes instead of an hour")
    args = ap.parse_args()
    minutes = 10 if args.quick else 60
    start = nav.NavState(45.0, 7.0, 300.0, [50.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    loop = [nav.Segment.straight(120.0), nav.Segment.turn(30.0, 180.0), nav.Segment.straight(120.0),
            nav.Segment.turn(30.0, 180.0)]
    segs = loop * (minutes * 60 // 300)
    t0 = time.perf_counter()
    imu, truth = nav.imu_from_trajectory(start, segs, rate_hz=100.0)
    print(f"generator: {len(imu)} samples ({minutes} min at 100 Hz) in {time.perf_counter() - t0:.2f} s")

    t1, sol1 = best(lambda: nav.strapdown(start, imu, coning=1), 3)
    t2, sol2 = best(lambda: nav.strapdown(start, imu, coning=2), 3)
    dt = 0.01
    f = imu.delta_v_b / dt
    w = imu.delta_theta_b / dt
    llh0 = np.array([math.radians(start.lat), math.radians(start.lon), start.alt])
    t_inu, res = best(lambda: inu.mech(f, w, llh0, start.v_ned.copy(), np.zeros(3), dt, show_progress=False), 1)
    llh = np.asarray(res[0])
    llh = llh if llh.shape[0] != 3 else llh.T
    e_inu = horizontal(np.degrees(llh[:, 0]), np.degrees(llh[:, 1]), truth.lat[: len(llh)], truth.lon[: len(llh)])
    e1 = horizontal(sol1.lat, sol1.lon, truth.lat, truth.lon)
    e2 = horizontal(sol2.lat, sol2.lon, truth.lat[::2], truth.lon[::2])
    print(f"{'strapdown':<34}{'s':>9}{'× inu':>9}{'max horizontal error':>24}")
    print(f"{'inu.mech (1 sample)':<34}{t_inu:9.3f}{1.0:9.1f}{e_inu:21.3e} m")
    print(f"{'quatdyn strapdown, coning=1':<34}{t1:9.4f}{t_inu / t1:9.1f}{e1:21.3e} m")
    print(f"{'quatdyn strapdown, coning=2':<34}{t2:9.4f}{t_inu / t2:9.1f}{e2:21.3e} m")

    err = nav.IMU_GRADES["tactical"]
    from dataclasses import replace

    err = replace(err, gyro_scale=0.0, accel_scale=0.0)
    meas, _ = err.corrupt(imu, seed=1)
    k = np.arange(100, len(truth.t), 100)
    g = nav.GnssData(truth.t[k], truth.lat[k], truth.lon[k], truth.alt[k], 2.0, truth.v_ned[k], 0.1)
    ti, sol = best(lambda: nav.ins_gnss(start, meas, g, err), 3)
    t_1s, sol_1s = best(lambda: nav.ins_gnss(start, meas, g, err, interval=1.0), 3)
    ts, _ = best(lambda: nav.ins_gnss(start, meas, g, err, smooth=True), 1)
    e_ig = horizontal(sol.lat, sol.lon, truth.lat[np.rint(sol.t * 100).astype(int)],
                      truth.lon[np.rint(sol.t * 100).astype(int)])
    print(f"INS/GNSS, tactical IMU, 1 Hz fixes: {ti:.3f} s ({len(g)} fixes, {len(sol.t)} epochs; goal < 0.5 s), "
          f"max horizontal error {e_ig:.2f} m; with the RTS smoother {ts:.3f} s")
    e_1s = horizontal(sol_1s.lat, sol_1s.lon, truth.lat[np.rint(sol_1s.t * 100).astype(int)],
                      truth.lon[np.rint(sol_1s.t * 100).astype(int)])
    print(f"  covariance propagated every 1 s (interval=1.0): {t_1s:.3f} s, max horizontal error {e_1s:.2f} m")


if __name__ == "__main__":
    main()
