#!/usr/bin/env python3
"""quatdyn vs scipy (and numpy-quaternion where it has the operation), measured in the same run.

Prints ns per item (N = 1e6) and ns per call (N = 1), and the speed-up over scipy, then the hot kernels over
N = 1e3 … 1e7 (1e7 with --large). Not a test: nothing here asserts a time.
Run: make bench-python  (or .venv/bin/python bench/python_peers.py [--quick] [--large]).
Goals (issues 3, 18 and 31): ≥ 10x scipy for apply, compose, from_quat, as_matrix, from_euler at every N, ≤ 2 ns/item
for apply and compose at N = 1e4, as_euler ≥ 8x at 1e6; the single calls as_quat, as_matrix, as_euler and inv
within 1.5× of a native call that only returns a fresh array (the floor), RigidTransform.apply at 10⁶ at ≥ 80 % of
numpy's copy bandwidth for the same bytes, from_matrix at 10⁶ ≥ 15× scipy — each printed against its floor.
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


#: the single calls held to the native floor (issue 31): the result's shape for bench_floor(k, j)
SINGLE_FLOOR = {"as_quat": (4, 0), "as_matrix": (3, 3), "as_euler": (3, 0), "inv": (4, 0)}


def interleaved(fns: dict[str, object], rounds: int = 15, calls: int = 2000) -> dict[str, float]:
    """Best ns per call of each function, the functions timed in turn round after round: the machine's drifts
    (large on a shared 2-core VM) then hit every one alike, so their ratios hold."""
    best = {n: float("inf") for n in fns}
    for _ in range(rounds):
        for n, f in fns.items():
            t0 = time.perf_counter()
            for _ in range(calls):
                f()  # type: ignore[operator]
            best[n] = min(best[n], (time.perf_counter() - t0) / calls * 1e9)
    return best


def floors() -> None:
    """Each goal against its floor, measured in the same run: a single call against one call into the extension
    that returns a fresh array of the result's shape and does nothing else (≤ 1.5×); a memory-bound batch of 10⁶
    against numpy copying the same bytes (≥ 80 % of its bandwidth); from_matrix at 10⁶ against scipy (≥ 15×)."""
    k = quatdyn._quatdyn
    ops, _ = cases(1)
    fns: dict[str, object] = {f"floor {shape}": (lambda s=shape: k.bench_floor(*s)) for shape in set(SINGLE_FLOOR.values())}
    fns.update({name: ops[name][0] for name in SINGLE_FLOOR})
    fns.update({f"scipy {name}": ops[name][1] for name in SINGLE_FLOOR})
    t = interleaved(fns)
    print("\nsingle calls against the native floor (goal ≤ 1.5×)")
    print(f"{'operation':<10} {'ns/call':>9} {'floor':>8} {'ratio':>7} {'vs scipy':>9}")
    for name, shape in SINGLE_FLOOR.items():
        f = t[f"floor {shape}"]
        print(f"{name:<10} {t[name]:9.1f} {f:8.1f} {t[name] / f:6.2f}× {t[f'scipy {name}'] / t[name]:8.1f}×")

    from scipy.spatial.transform import RigidTransform as ST

    n = 1_000_000
    rng = np.random.default_rng(3)
    m = SR.random(n, rng=rng).as_matrix()
    tr, v = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    qt = quatdyn.RigidTransform.from_components(tr, QR.from_matrix(m))
    st = ST.from_components(tr, SR.from_matrix(m))
    moved = qt.as_matrix().nbytes + v.nbytes + v.nbytes  # read the transforms and the points, write the points
    src = np.zeros(moved // 16)  # a copy of half the bytes reads and writes them all
    dst = np.empty_like(src)
    t_apply = best_ns(lambda: qt.apply(v), n, 1.0)
    t_copy = best_ns(lambda: np.copyto(dst, src), n, 1.0)
    t_scipy = best_ns(lambda: st.apply(v), n, 1.0)
    print(f"\nRigidTransform.apply, 10⁶: {t_apply:.2f} ns/item, {moved / n / t_apply:.1f} GB/s; numpy copying the "
          f"same {moved / n:.0f} B/item {moved / n / t_copy:.1f} GB/s: {t_copy / t_apply * 100:.0f} % of it (goal ≥ 80 %); "
          f"{t_scipy / t_apply:.1f}× scipy")
    ops, _ = cases(n)
    fq, fs, _ = ops["from_matrix"]
    tq, ts = best_ns(fq, n, 1.0), best_ns(fs, n, 1.0)
    print(f"Rotation.from_matrix, 10⁶: {tq:.2f} ns/item, {ts / tq:.1f}× scipy (goal ≥ 15×)")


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
    if not args.sweep:
        floors()
    sweep([1000, 10_000, 100_000, 1_000_000] + ([10_000_000] if args.large else []), min_time)


if __name__ == "__main__":
    main()
