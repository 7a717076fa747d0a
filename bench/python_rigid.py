#!/usr/bin/env python3
"""quatdyn.RigidTransform vs scipy's, measured in the same run: ns per item at N = 10³ … 10⁶ (10⁷ with --large)
and µs per single call, with the speed-up over scipy. Not a test: nothing asserts a time.
Run: make bench-python (or .venv/bin/python bench/python_rigid.py [--large] [--quick]).
Goals (issue 18): apply and compose ≥ 10× scipy at 10⁶ items and ≥ 15× per single call.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.spatial.transform import RigidTransform as SR
from scipy.spatial.transform import Rotation as SRot

from python_peers import best_ns
from quatdyn import RigidTransform as QR
from quatdyn import Rotation as QRot


def best(fn, min_time: float) -> float:
    """Best-of-5 seconds per call (python_peers.best_ns, the one timing loop of the Python benchmarks)."""
    return best_ns(fn, 1, min_time) * 1e-9


def cases(n: int) -> dict[str, tuple]:
    rng = np.random.default_rng(0)
    shape = () if n == 1 else (n,)
    q = rng.normal(size=shape + (4,))
    t = rng.normal(size=shape + (3,))
    v = rng.normal(size=shape + (3,))
    qs, ss = QR.from_components(t, QRot.from_quat(q)), SR.from_components(t, SRot.from_quat(q))
    q2, s2 = qs.inv(), ss.inv()
    m = ss.as_matrix()
    rq, rs = QRot.from_quat(q), SRot.from_quat(q)
    return {
        "apply": (lambda: qs.apply(v), lambda: ss.apply(v)),
        "compose": (lambda: qs * q2, lambda: ss * s2),
        "inv": (lambda: qs.inv(), lambda: ss.inv()),
        "from_matrix": (lambda: QR.from_matrix(m), lambda: SR.from_matrix(m)),
        "as_matrix": (lambda: qs.as_matrix(), lambda: ss.as_matrix()),
        "from_components": (lambda: QR.from_components(t, rq), lambda: SR.from_components(t, rs)),
        "as_exp_coords": (lambda: qs.as_exp_coords(), lambda: ss.as_exp_coords()),
        "as_dual_quat": (lambda: qs.as_dual_quat(), lambda: ss.as_dual_quat()),
    }


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--large", action="store_true", help="also N = 10^7 (about 5 GB of memory)")
    p.add_argument("--quick", action="store_true")
    args = p.parse_args()
    min_time = 0.05 if args.quick else 0.3
    sizes = [1000, 10_000, 100_000, 1_000_000] + ([10_000_000] if args.large else [])
    names = list(cases(1))
    print("RigidTransform, quatdyn vs scipy (same run, best of 5)")
    print(f"{'N = 1, per call':<18}{'quatdyn (µs)':>14}{'scipy (µs)':>12}{'ratio':>8}")
    c1 = cases(1)
    for name in names:
        ours, theirs = c1[name]
        a, b = best(ours, min_time), best(theirs, min_time)
        print(f"{name:<18}{a * 1e6:>14.3f}{b * 1e6:>12.3f}{b / a:>7.1f}x")
    for n in sizes:
        c = cases(n)
        print(f"\nN = {n:.0e}, ns/item  {'quatdyn':>10}{'scipy':>10}{'ratio':>8}")
        for name in names:
            ours, theirs = c[name]
            a, b = best(ours, min_time) * 1e9 / n, best(theirs, min_time) * 1e9 / n
            print(f"{name:<18}{a:>12.2f}{b:>10.2f}{b / a:>7.1f}x")


if __name__ == "__main__":
    main()
