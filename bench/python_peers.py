#!/usr/bin/env python3
"""quatdyn vs scipy (and numpy-quaternion where it has the operation), measured in the same run.

Prints ns per item (N = 1e6) and ns per call (N = 1), and the speed-up over scipy, then the hot kernels over
N = 1e3 … 1e7 (1e7 with --large). Not a test: nothing here asserts a time.
Run: make bench-python  (or .venv/bin/python bench/python_peers.py [--quick] [--large]).
Goals (issues 3 and 18): ≥ 10x scipy for apply, compose, from_quat, as_matrix, from_euler at every N, ≤ 2 ns/item
for apply and compose at N = 1e4, as_euler ≥ 8x at 1e6; ≥ 15x scipy per single call.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
import quaternion as npq
from scipy.spatial.transform import Rotation as SR
from scipy.spatial.transform import Slerp as SS

import quatdyn
from quatdyn import Rotation as QR
from quatdyn import Slerp as QS


def best_ns(fn, items: int, min_time: float) -> float:
    """Best-of-repeats time per item in ns; each repeat runs `fn` enough times to last ≥ min_time/5."""
    fn()
    n = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        dt = time.perf_counter() - t0
        if dt > min_time / 5 or n > 1_000_000:
            break
        n *= 4
    best = dt / n
    for _ in range(4):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, (time.perf_counter() - t0) / n)
    return best * 1e9 / items


def cases(n: int):
    rng = np.random.default_rng(0)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q1 = q[0] if n == 1 else q
    v = rng.normal(size=(n, 3))
    v1 = v[0] if n == 1 else v
    e = rng.uniform(-1, 1, size=(n, 3))
    e1 = e[0] if n == 1 else e
    rq, rs = QR.from_quat(q1), SR.from_quat(q1)
    r2q, r2s = QR.from_quat(q1[::-1].copy() if n > 1 else q[0][::-1].copy()), SR.from_quat(q1[::-1].copy() if n > 1 else q[0][::-1].copy())
    m = rs.as_matrix()
    nq = npq.as_quat_array(q[:, [3, 0, 1, 2]])
    nq1 = nq[0] if n == 1 else nq
    keys = rng.normal(size=(n + 1, 4))
    kq, ks = QR.from_quat(keys), SR.from_quat(keys)
    tk = np.arange(n + 1.0)
    ts = np.arange(n) + 0.3
    tq, tss = QS(tk, kq), SS(tk, ks)
    t_eval = ts[0] if n == 1 else ts
    b = rng.normal(size=(max(n, 2), 3))
    a = SR.random(rng=rng).apply(b) + 0.01 * rng.normal(size=b.shape)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        out = {
            "from_quat": (lambda: QR.from_quat(q1), lambda: SR.from_quat(q1), lambda: npq.as_quat_array(q1)),
            "as_quat": (lambda: rq.as_quat(), lambda: rs.as_quat(), None),
            "from_matrix": (lambda: QR.from_matrix(m), lambda: SR.from_matrix(m), lambda: npq.from_rotation_matrix(m)),
            "as_matrix": (lambda: rq.as_matrix(), lambda: rs.as_matrix(), lambda: npq.as_rotation_matrix(nq1)),
            "from_euler": (lambda: QR.from_euler("ZYX", e1), lambda: SR.from_euler("ZYX", e1), None),
            "as_euler": (lambda: rq.as_euler("ZYX"), lambda: rs.as_euler("ZYX"), None),
            "apply": (lambda: rq.apply(v1), lambda: rs.apply(v1), lambda: npq.rotate_vectors(nq1, v1) if n == 1 else None),
            "compose": (lambda: rq * r2q, lambda: rs * r2s, lambda: nq1 * nq1),
            "inv": (lambda: rq.inv(), lambda: rs.inv(), lambda: np.conjugate(nq1)),
            "slerp": (lambda: tq(t_eval), lambda: tss(t_eval), None),
            "mean": (lambda: rq.mean(), lambda: rs.mean(), None),
            "align_vectors": (lambda: QR.align_vectors(a, b), lambda: SR.align_vectors(a, b), None),
        }
    if n > 1:
        # numpy-quaternion's rotate_vectors forms every (q, v) pair; give it the element-wise equivalent
        out["apply"] = (out["apply"][0], out["apply"][1], lambda: npq.as_vector_part(nq * npq.from_vector_part(v) * np.conjugate(nq)))
    return out, n


SWEEP = ("apply", "compose", "from_quat", "as_matrix", "from_euler", "as_euler")
OUT_SHAPE = {"apply": (3,), "compose": (4,), "from_quat": (4,), "as_matrix": (3, 3), "from_euler": (4,), "as_euler": (3,)}


def sweep(sizes: list[int], min_time: float) -> None:
    """ns/item and the ratio to scipy for the vectorized kernels at each N (one table: rows N, columns op), then
    the floor: numpy filling a fresh array of the result's shape, which any implementation returning a new array
    pays (reads not counted, so a lower bound), and the ratio to scipy it would give."""
    print("\nover N: quatdyn ns/item (ratio to scipy, same run)")
    print(f"{'N':>8} " + " ".join(f"{name:>17}" for name in SWEEP))
    floors = []
    for n in sizes:
        ops, items = cases(n)
        cells, fcells = [], []
        for name in SWEEP:
            fq, fs, _ = ops[name]
            tq, ts = best_ns(fq, items, min_time), best_ns(fs, items, min_time)
            tf = best_ns(lambda: np.empty((n,) + OUT_SHAPE[name]).fill(0.0), items, min_time)
            cells.append(f"{tq:7.2f} ({ts / tq:5.1f}x)")
            fcells.append(f"{tf:7.2f} ({ts / tf:5.1f}x)")
        floors.append((n, fcells))
        print(f"{n:>8.0e} " + " ".join(f"{c:>17}" for c in cells), flush=True)
    print("\nfloor: numpy filling a fresh result array, ns/item (the ratio to scipy it would reach)")
    for n, fcells in floors:
        print(f"{n:>8.0e} " + " ".join(f"{c:>17}" for c in fcells), flush=True)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="shorter timing windows")
    ap.add_argument("--large", action="store_true", help="also N = 1e7 in the sweep (about 2 GB of memory)")
    ap.add_argument("--sweep", action="store_true", help="only the table over N")
    args = ap.parse_args()
    min_time = 0.2 if args.quick else 1.0
    print(f"quatdyn {quatdyn.__version__}, numpy {np.__version__}, threads {quatdyn._quatdyn.num_threads()}")
    for n, unit in [] if args.sweep else [(1_000_000, "ns/item"), (1, "ns/call")]:
        ops, items = cases(n)
        print(f"\nN = {n:g} ({unit})")
        print(f"{'operation':<14} {'quatdyn':>10} {'scipy':>10} {'npquat':>10} {'vs scipy':>9}")
        for name, (fq, fs, fn) in ops.items():
            tq = best_ns(fq, items, min_time)
            ts = best_ns(fs, items, min_time)
            tn = best_ns(fn, items, min_time) if fn is not None else float("nan")
            tn_s = f"{tn:10.1f}" if tn == tn else f"{'-':>10}"
            print(f"{name:<14} {tq:10.1f} {ts:10.1f} {tn_s} {ts / tq:8.1f}x")
    sweep([1000, 10_000, 100_000, 1_000_000] + ([10_000_000] if args.large else []), min_time)


if __name__ == "__main__":
    main()
