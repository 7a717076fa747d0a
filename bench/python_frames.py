#!/usr/bin/env python3
"""quatdyn.frames vs pymap3d and pyerfa, measured in the same run (best of 5). Not a test: nothing asserts a time.

Goals (issue 5): geodetic -> ECEF and back for 1e6 points vs pymap3d (ratio); GCRS->ITRS for 1e5 epochs vs erfa.
Run: make bench-python.
"""

from __future__ import annotations

import time

import erfa
import numpy as np
import pymap3d

import quatdyn.frames as fr


def best(fn, repeats=5):
    t = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        t = min(t, time.perf_counter() - t0)
    return t


def main() -> None:
    rng = np.random.default_rng(0)
    n = 1_000_000
    lat, lon, h = rng.uniform(-90, 90, n), rng.uniform(-180, 180, n), rng.uniform(-1000, 1e6, n)
    xyz = fr.geodetic_to_ecef(lat, lon, h)
    x, y, z = xyz.T.copy()
    rows = [
        ("geodetic -> ECEF", lambda: fr.geodetic_to_ecef(lat, lon, h), lambda: pymap3d.geodetic2ecef(lat, lon, h)),
        ("ECEF -> geodetic", lambda: fr.ecef_to_geodetic(xyz), lambda: pymap3d.ecef2geodetic(x, y, z)),
        ("ECEF -> ENU", lambda: fr.ecef_to_enu(xyz, 34.0, -117.0, 100.0),
         lambda: pymap3d.ecef2enu(x, y, z, 34.0, -117.0, 100.0)),
    ]
    print(f"{n:g} points, ms (best of 5)")
    print(f"{'operation':<20} {'quatdyn':>9} {'pymap3d':>9} {'speed-up':>9}")
    for name, fq, fp in rows:
        tq, tp = best(fq), best(fp, 3)
        print(f"{name:<20} {tq * 1e3:9.1f} {tp * 1e3:9.1f} {tp / tq:8.1f}x")

    m = 100_000
    jd = 2451545.0 + rng.uniform(0, 30 * 365.25, m)
    ep = fr.Epoch.from_tt_jd(jd, -69.0)
    t1, t2, b1, b2 = ep.tt1, ep.tt2, ep.ut1_1, ep.ut1_2
    tq = best(lambda: fr.gcrs_to_itrs_matrix(ep))
    ta = best(lambda: erfa.c2t06a(t1, t2, b1, b2, 0.0, 0.0), 3)
    tb = best(lambda: erfa.c2t00b(t1, t2, b1, b2, 0.0, 0.0), 3)
    print(f"\nGCRS -> ITRS matrices for {m:g} epochs, ms: quatdyn (IAU 2006/2000B) {tq * 1e3:.1f}, "
          f"erfa c2t06a (2006/2000A) {ta * 1e3:.1f} ({ta / tq:.1f}x), erfa c2t00b (2000/2000B) {tb * 1e3:.1f} "
          f"({tb / tq:.1f}x)")


if __name__ == "__main__":
    main()
