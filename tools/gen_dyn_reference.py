#!/usr/bin/env python3
"""Generate the dynamics crate's reference data from independent sources.

Oracles:
  * scipy.special.ellipj / ellipk / ellipkinc (Cephes) for the Jacobi elliptic functions and integrals;
  * scipy.integrate.solve_ivp (DOP853 at rtol 1e-13) on Euler's equations written here in numpy, for the
    torque-free asymmetric body: an independent integrator and an independent transcription of the equations,
    against which the Jacobi closed form and our integrators are both checked;
  * the same solve_ivp on Euler's equations plus quaternion kinematics q' = q*(0, w)/2 (Hamilton product written
    out here) for a spinning axisymmetric body, checked against the closed-form space/body cones.

Run:  make reference
Output: crates/quatdyn-dyn/tests/data/scipy_dynamics.json
"""

from __future__ import annotations

import pathlib

import numpy as np
import scipy
from scipy.integrate import solve_ivp
from scipy.special import ellipj, ellipk, ellipkinc

from _provenance import provenance, write

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/quatdyn-dyn/tests/data/scipy_dynamics.json"


def elliptic(rng):
    rows = []
    ms = [0.0, 1e-12, 0.1, 0.5, 0.9, 0.999, 0.999999, 1.0]
    for m in ms:
        for u in [-7.3, -1.0, 0.0, 0.3, 1.2, 2.5, 10.0, 40.0]:
            sn, cn, dn, _ = ellipj(u, m)
            rows.append({"u": u, "m": m, "sn": sn, "cn": cn, "dn": dn})
    for _ in range(40):
        m, u = rng.uniform(0, 1), rng.uniform(-20, 20)
        sn, cn, dn, _ = ellipj(u, m)
        rows.append({"u": u, "m": m, "sn": sn, "cn": cn, "dn": dn})
    ks = [{"m": m, "k": ellipk(m)} for m in [0.0, 0.2, 0.5, 0.8, 0.99, 0.999999]]
    fs = []
    for m in [0.0, 0.3, 0.7, 0.95, 1.0]:
        for phi in [-2.9, -1.2, 0.0, 0.4, 1.5, 2.0, 3.1, 7.0]:
            if m == 1.0 and abs(phi) > 1.45:  # F(φ|1) = atanh(sin φ) diverges at ±π/2
                continue
            fs.append({"phi": phi, "m": m, "f": ellipkinc(phi, m)})
    return {"ellipj": rows, "ellipk": ks, "ellipkinc": fs}


def euler_rhs(t, w, inertia):
    i1, i2, i3 = inertia
    return [(i2 - i3) / i1 * w[1] * w[2], (i3 - i1) / i2 * w[2] * w[0], (i1 - i2) / i3 * w[0] * w[1]]


def hamilton(p, q):
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return [pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw]


def attitude_rhs(t, y, inertia):
    q, w = y[:4], y[4:]
    qd = 0.5 * np.array(hamilton(q, [0.0, *w]))
    return [*qd, *euler_rhs(t, w, inertia)]


def axisymmetric():
    inertia = [3.0, 3.0, 1.2]  # prolate, like a re-entry cone: I_t = 3, I_a = 1.2 kg m^2
    q0 = np.array([0.9, 0.1, -0.3, 0.2])
    q0 = q0 / np.linalg.norm(q0)
    w0 = [0.4, -0.1, 12.566370614359172]  # 2 rev/s spin
    t = np.linspace(0.0, 20.0, 101)
    sol = solve_ivp(attitude_rhs, (0, 20), [*q0, *w0], method="DOP853", rtol=1e-13, atol=1e-15, t_eval=t,
                    args=(inertia,))
    assert sol.success
    return {"moments": inertia, "q0": q0.tolist(), "omega0": w0, "t": t.tolist(), "q": sol.y[:4].T.tolist(),
            "omega": sol.y[4:].T.tolist()}


def torque_free():
    cases = [
        # (moments along body x, y, z), omega0: near the major axis, near the minor axis, intermediate-axis flip
        ([2.0, 3.0, 4.0], [0.3, 0.2, 1.5]),
        ([4.0, 3.0, 2.0], [-0.2, 0.4, 1.1]),
        ([1.0, 2.0, 3.0], [0.01, 2.0, 0.02]),
        ([5.0, 2.5, 3.2], [0.7, -0.3, -0.9]),
    ]
    t = np.linspace(0.0, 100.0, 201)
    out = []
    for inertia, w0 in cases:
        q0 = np.array([0.3, -0.5, 0.7, 0.1])
        q0 = q0 / np.linalg.norm(q0)
        sol = solve_ivp(attitude_rhs, (0, 100), [*q0, *w0], method="DOP853", rtol=1e-13, atol=1e-15, t_eval=t,
                        args=(inertia,))
        assert sol.success
        out.append({"moments": inertia, "omega0": w0, "q0": q0.tolist(), "t": t.tolist(),
                    "omega": sol.y[4:].T.tolist(), "q": sol.y[:4].T.tolist()})
    return out


def main():
    rng = np.random.default_rng(20261212)
    data = {
        "provenance": provenance(__file__, {"scipy": scipy.__version__, "numpy": np.__version__},
                                 "scipy.special.ellipj/ellipk, solve_ivp(DOP853, rtol 1e-13) of Euler's equations "
                                 "and the quaternion kinematics, the axisymmetric closed form"),
        "elliptic": elliptic(rng),
        "torque_free": torque_free(),
        "axisymmetric": axisymmetric(),
    }
    write(OUT, data)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
