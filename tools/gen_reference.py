#!/usr/bin/env python3
"""Generate the rotation core's reference data from independent sources.

Oracles:
  * scipy.spatial.transform.Rotation (scipy 1.17) for conversions, Euler/Davenport angles, composition, slerp,
    mean and align_vectors;
  * numpy's symmetric eigendecomposition for the polar (nearest-rotation) factor M·(MᵀM)^(-1/2);
  * sympy.algebras.Quaternion for exact Hamilton products of integer quaternions.

Quaternions are written scalar-first (w, x, y, z) to match the Rust crate; scipy's scalar-last arrays are
reordered here. Run:  make reference   (creates a throwaway venv with numpy, scipy, sympy)
Output: crates/quatdyn-rot/tests/data/scipy_reference.json
"""

from __future__ import annotations

import pathlib
import warnings

import numpy as np
import scipy
import sympy
from scipy.spatial.transform import Rotation, Slerp
from sympy.algebras.quaternion import Quaternion as SQ

from _provenance import provenance, write

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/quatdyn-rot/tests/data/scipy_reference.json"
SEQS = [a + b + c for a in "xyz" for b in "xyz" for c in "xyz" if a != b and b != c]
SEQS = SEQS + [s.upper() for s in SEQS]
assert len(SEQS) == 24


def wxyz(q_xyzw: np.ndarray) -> list[float]:
    q = np.asarray(q_xyzw, dtype=float)
    return [q[3], q[0], q[1], q[2]]


def quats(rng: np.random.Generator) -> list[np.ndarray]:
    """Random and adversarial rotations (scalar-last for scipy)."""
    out = [q for q in Rotation.random(40, rng=rng).as_quat()]
    # tiny angles, 180°, near 180°, identity, w ≈ -1
    for ang in [0.0, 1e-12, 1e-8, 1e-4, np.pi - 1e-9, np.pi, np.pi - 1e-6]:
        ax = rng.normal(size=3)
        ax /= np.linalg.norm(ax)
        out.append(Rotation.from_rotvec(ang * ax).as_quat())
    out.append(np.array([1e-9, -2e-9, 1e-9, -1.0]) / np.linalg.norm([1e-9, -2e-9, 1e-9, -1.0]))
    out.append(np.array([0.0, 0.0, 1.0, 0.0]))
    # near and at gimbal lock for ZYX / xyz / zxz
    for seq, mid in [("ZYX", np.pi / 2), ("ZYX", -np.pi / 2), ("xyz", np.pi / 2), ("ZXZ", 0.0), ("ZXZ", np.pi),
                     ("zyz", 0.0)]:
        for d in [0.0, 1e-9, 1e-6]:
            ang = [rng.uniform(-3, 3), mid - d if mid > 0 else mid + d, rng.uniform(-3, 3)]
            out.append(Rotation.from_euler(seq, ang).as_quat())
    return out


def euler_with_flag(r: Rotation, seq: str) -> tuple[list[float], bool]:
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        ang = r.as_euler(seq)
    return list(ang), any("Gimbal" in str(x.message) for x in w)


def polar_factor(m: np.ndarray) -> np.ndarray:
    vals, vecs = np.linalg.eigh(m.T @ m)
    return m @ vecs @ np.diag(vals ** -0.5) @ vecs.T


def main() -> None:
    rng = np.random.default_rng(20261212)
    data: dict = {
        "provenance": provenance(__file__, {"scipy": scipy.__version__, "numpy": np.__version__,
                                            "sympy": sympy.__version__},
                                 "scipy.spatial.transform conversions, compositions, slerp, mean, align_vectors and "
                                 "the nearest rotation (numpy polar factor); exact quaternion products by sympy. "
                                 "Quaternions w, x, y, z (scalar first)"),
    }

    qs = quats(rng)
    dav_axes = [
        [[0, 0, 1], [1, 0, 0], [0, 0, 1]],
        [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
        [list(np.array([1, 1, 0]) / np.sqrt(2)), [0, 0, 1], list(np.array([1, 2, 0]) / np.sqrt(5))],
    ]
    conv = []
    for q in qs:
        r = Rotation.from_quat(q)
        e = {
            "q": wxyz(q),
            "matrix": r.as_matrix().tolist(),
            "rotvec": r.as_rotvec().tolist(),
            "mrp": r.as_mrp().tolist(),
            "magnitude": float(r.magnitude()),
            "euler": {},
            "davenport": [],
        }
        for s in SEQS:
            ang, flag = euler_with_flag(r, s)
            e["euler"][s] = {"angles": ang, "gimbal_lock": flag}
        for axes in dav_axes:
            for order in ["extrinsic", "intrinsic"]:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    ang = r.as_davenport(np.array(axes), order)
                e["davenport"].append({"axes": axes, "order": order, "angles": ang.tolist()})
        conv.append(e)
    data["conversions"] = conv

    fe = []
    for s in SEQS:
        for _ in range(4):
            ang = rng.uniform(-np.pi, np.pi, size=3)
            fe.append({"seq": s, "angles": ang.tolist(), "q": wxyz(Rotation.from_euler(s, ang).as_quat())})
    data["from_euler"] = fe

    comp = []
    for _ in range(20):
        p, q = Rotation.random(2, rng=rng)
        v = rng.normal(size=3)
        comp.append({
            "p": wxyz(p.as_quat()), "q": wxyz(q.as_quat()), "pq": wxyz((p * q).as_quat()),
            "v": v.tolist(), "p_apply_v": p.apply(v).tolist(), "p_inv_apply_v": p.apply(v, inverse=True).tolist(),
            "angle_between": float((p.inv() * q).magnitude()),
        })
    data["composition"] = comp

    sl = []
    for sep in [1e-10, 1e-3, 1.0, 3.0, np.pi - 1e-7]:
        r0 = Rotation.random(rng=rng)
        ax = rng.normal(size=3)
        ax /= np.linalg.norm(ax)
        r1 = r0 * Rotation.from_rotvec(sep * ax)
        times = [0.0, 0.1, 0.5, 0.77, 1.0]
        res = Slerp([0, 1], Rotation.concatenate([r0, r1]))(times)
        sl.append({"q0": wxyz(r0.as_quat()), "q1": wxyz(r1.as_quat()), "t": times,
                   "q": [wxyz(x) for x in res.as_quat()]})
    data["slerp"] = sl

    mean = []
    for n in [1, 2, 5, 30]:
        r = Rotation.random(n, rng=rng)
        w = rng.uniform(0.1, 2.0, size=n)
        mean.append({"q": [wxyz(x) for x in r.as_quat()], "weights": w.tolist(),
                     "mean_weighted": wxyz(r.mean(weights=w).as_quat()), "mean": wxyz(r.mean().as_quat())})
    # a cluster, so the mean is well defined and sensitive
    base = Rotation.random(rng=rng)
    r = base * Rotation.from_rotvec(0.2 * rng.normal(size=(10, 3)))
    w = rng.uniform(0.1, 2.0, size=10)
    mean.append({"q": [wxyz(x) for x in r.as_quat()], "weights": w.tolist(),
                 "mean_weighted": wxyz(r.mean(weights=w).as_quat()), "mean": wxyz(r.mean().as_quat())})
    data["mean"] = mean

    align = []
    for n, inf in [(3, False), (6, False), (2, False), (4, True), (2, True)]:
        c = Rotation.random(rng=rng)
        b = rng.normal(size=(n, 3))
        a = c.apply(b) + 0.05 * rng.normal(size=(n, 3))
        w = rng.uniform(0.5, 2.0, size=n)
        if inf:
            w[0] = np.inf
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            est, rssd = Rotation.align_vectors(a, b, weights=w)
        align.append({"a": a.tolist(), "b": b.tolist(), "weights": [("inf" if np.isinf(x) else x) for x in w],
                      "q": wxyz(est.as_quat()), "rssd": float(rssd)})
    data["align_vectors"] = align

    proj = []
    for _ in range(8):
        m = Rotation.random(rng=rng).as_matrix() + 1e-3 * rng.normal(size=(3, 3))
        proj.append({"m": m.tolist(), "nearest": polar_factor(m).tolist()})
    data["nearest_rotation"] = proj

    exact = []
    for _ in range(12):
        a = [int(x) for x in rng.integers(-9, 10, size=4)]
        b = [int(x) for x in rng.integers(-9, 10, size=4)]
        p = SQ(*a) * SQ(*b)
        exact.append({"a": a, "b": b, "ab": [int(p.a), int(p.b), int(p.c), int(p.d)]})
    data["sympy_products"] = exact

    OUT.parent.mkdir(parents=True, exist_ok=True)
    write(OUT, data)
    print(f"wrote {OUT} ({OUT.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
