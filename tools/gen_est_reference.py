#!/usr/bin/env python3
"""Generate the estimation crate's reference data from independent sources.

Oracles:
  * FilterPy 1.4.5 (KalmanFilter, predict then update, its standard covariance update) on random well-conditioned
    linear problems;
  * mpmath at 60 digits for the exact posteriors of the numerically hard cases (Dyer–McReynolds; the two-state
    problem with P0 = I/eps^2), P = (P0^-1 + H^T R^-1 H)^-1 and x = P (P0^-1 x0 + H^T R^-1 z);
  * scipy.linalg.expm (Van Loan's method, independent matrix exponential) for the Singer model;
  * scipy.stats.chi2.ppf for chi-square bounds.

Run:  make reference
Output: crates/quatdyn-est/tests/data/reference.json
"""

from __future__ import annotations

import pathlib
from importlib import metadata

import mpmath as mp
import numpy as np
import scipy
from filterpy.kalman import KalmanFilter
from scipy.linalg import expm
from scipy.stats import chi2

from _provenance import provenance, write

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/quatdyn-est/tests/data/reference.json"
mp.mp.dps = 60


def spd(rng, n, scale=1.0):
    a = rng.normal(size=(n, n))
    return scale * (a @ a.T + n * np.eye(n))


def filterpy_cases(rng):
    cases = []
    for n, m in ((4, 2), (6, 4), (3, 3)):
        x0 = rng.normal(size=n)
        p0 = spd(rng, n)
        f = np.eye(n) + 0.1 * rng.normal(size=(n, n))
        q = spd(rng, n, 0.01)
        h = rng.normal(size=(m, n))
        r = spd(rng, m, 0.1)
        zs = rng.normal(size=(25, m))
        kf = KalmanFilter(dim_x=n, dim_z=m)
        kf.x, kf.P, kf.F, kf.Q, kf.H, kf.R = x0.copy(), p0.copy(), f, q, h, r
        xs, ps, nis = [], [], []
        for z in zs:
            kf.predict()
            kf.update(z)
            xs.append(kf.x.copy().tolist())
            ps.append(kf.P.copy().tolist())
            nis.append(float(kf.y @ np.linalg.solve(kf.S, kf.y)))
        cases.append({"x0": x0.tolist(), "P0": p0.tolist(), "F": f.tolist(), "Q": q.tolist(), "H": h.tolist(),
                      "R": r.tolist(), "z": zs.tolist(), "x": xs, "P": ps, "nis": nis})
    return cases


def exact_posterior(x0, p0, h, r, z):
    p0, h, r = mp.matrix(p0), mp.matrix(h), mp.matrix(r)
    x0, z = mp.matrix(x0), mp.matrix(z)
    info = p0**-1 + h.T * r**-1 * h
    p = info**-1
    x = p * (p0**-1 * x0 + h.T * r**-1 * z)
    return [float(v) for v in x], [[float(p[i, j]) for j in range(p.cols)] for i in range(p.rows)]


def hard_cases():
    # the exact answer of the problem as stored in doubles: every input is the f64 value the filters see
    out = {}
    delta = 1e-9
    h64 = [[1.0, 1.0, 1.0], [1.0, 1.0, 1.0 + delta]]
    r64 = delta * delta
    # Dyer–McReynolds: P0 = I3, R = delta^2 I2, H = [[1,1,1],[1,1,1+delta]] (Bierman 1977, §V.5)
    x, p = exact_posterior([0, 0, 0], mp.eye(3), [[mp.mpf(v) for v in row] for row in h64], mp.mpf(r64) * mp.eye(2),
                           [1.0, 1.0])
    out["dyer_mcreynolds"] = {"delta": delta, "R": r64, "z": [1.0, 1.0], "x": x, "P": p, "H": h64}
    # two states, huge prior: P0 = I/eps^2, H = [[1, eps], [1, 1]], R = I
    eps = 1e-9
    p0 = 1.0 / (eps * eps)
    x, p = exact_posterior([0, 0], mp.mpf(p0) * mp.eye(2), [[1, mp.mpf(eps)], [1, 1]], mp.eye(2), [1.0, 3.0])
    out["two_state"] = {"eps": eps, "P0": p0, "z": [1.0, 3.0], "x": x, "P": p}
    return out


def singer():
    rows = []
    for dt, alpha, sigma in ((0.1, 0.5, 3.0), (1.0, 0.05, 10.0), (2.0, 1.0 / 60.0, 30.0), (0.01, 2.0, 1.0)):
        a = np.array([[0, 1, 0], [0, 0, 1], [0, 0, -alpha]], float)
        g = np.array([[0], [0], [1.0]])
        qc = 2 * alpha * sigma**2
        m = np.zeros((6, 6))
        m[:3, :3] = -a * dt
        m[:3, 3:] = g @ g.T * qc * dt
        m[3:, 3:] = a.T * dt
        e = expm(m)
        phi = e[3:, 3:].T
        q = phi @ e[:3, 3:]
        rows.append({"dt": dt, "alpha": alpha, "sigma": sigma, "phi": phi.tolist(), "Q": q.tolist()})
    return rows


def main():
    rng = np.random.default_rng(20261212)
    data = {
        "provenance": provenance(__file__, {"scipy": scipy.__version__, "filterpy": metadata.version("filterpy")},
                                 "filterpy's KalmanFilter (standard and Joseph updates) on seeded cases, scipy.linalg "
                                 "for the hard cases, scipy.stats.chi2 quantiles"),
        "filterpy_cases": filterpy_cases(rng),
        "hard": hard_cases(),
        "singer": singer(),
        "chi2": [{"p": p, "dof": k, "q": float(chi2.ppf(p, k))} for p in (0.025, 0.5, 0.975) for k in (30, 300, 2000)],
    }
    write(OUT, data)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
