"""Statistics of a Monte Carlo study: percentiles with distribution-free intervals, footprint ellipses and CEP,
rank-correlation sensitivity and convergence. Formulas in docs/montecarlo.md.

- Percentile p of n values: the sample quantile (numpy's default, linear between order statistics); its
  confidence interval [x_(l), x_(u)] from the binomial law of the number of values below the true quantile,
  l = B⁻¹((1 − c)/2; n, p), u = B⁻¹((1 + c)/2; n, p) + 1 (1-based order statistics; Conover, *Practical
  Nonparametric Statistics*, 3rd ed., §3.2). Coverage ≥ c; a bound beyond x_(1) or x_(n) is open (NaN).
- Footprint ellipse holding probability P of a bivariate normal: (x − m)ᵀ S⁻¹ (x − m) = χ²₂(P) = −2 ln(1 − P),
  semi-axes √(λᵢ χ²₂(P)) along S's eigenvectors (m, S the sample mean and covariance). Not the 1-D 1σ/2σ/3σ,
  which hold 39 %, 86 %, 99 % in two dimensions.
- CEP_P: the empirical P-quantile of the miss distance from the mean point of impact, interval as above.
- Sensitivity: Spearman's rank correlation of each output with each input over the successful runs.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from quatdyn._core.extras import needs

F64 = NDArray[np.float64]
PERCENTILES = (1.0, 5.0, 50.0, 95.0, 99.0)
ELLIPSE_PROBABILITIES = (0.5, 0.9, 0.99)


def quantile_interval(x: ArrayLike, p: float, confidence: float = 0.95) -> tuple[float, float, float]:
    """(estimate, lower, upper) of the p-quantile (0 < p < 1) of the finite values of ``x``."""
    v = np.sort(np.asarray(x, dtype=np.float64))
    v = v[np.isfinite(v)]
    n = v.size
    if n == 0:
        return math.nan, math.nan, math.nan
    est = float(np.quantile(v, p))
    lo, hi = interval_ranks(n, p, confidence)
    lower = float(v[lo - 1]) if lo >= 1 else math.nan
    upper = float(v[hi - 1]) if hi <= n else math.nan
    return est, lower, upper


@functools.lru_cache(maxsize=1024)
def interval_ranks(n: int, p: float, confidence: float = 0.95) -> tuple[int, int]:
    """The 1-based order statistics (l, u) bounding the p-quantile of n values with coverage ≥ ``confidence``:
    l = B⁻¹((1 − c)/2; n, p), u = B⁻¹((1 + c)/2; n, p) + 1 (Conover §3.2); l < 1 or u > n is an open bound."""
    with needs("montecarlo", "Monte Carlo statistics"):
        from scipy import stats  # type: ignore[import-untyped]

    a = (1.0 - confidence) / 2.0
    return int(stats.binom.ppf(a, n, p)), int(stats.binom.ppf(1.0 - a, n, p)) + 1


def describe(x: ArrayLike, confidence: float = 0.95) -> dict[str, Any]:
    """n, mean, σ, min, max and the :data:`PERCENTILES` with intervals of the finite values of ``x``."""
    v = np.asarray(x, dtype=np.float64)
    f = v[np.isfinite(v)]
    out: dict[str, Any] = {"n": int(f.size), "n_nan": int(v.size - f.size)}
    out["mean"] = float(f.mean()) if f.size else math.nan
    out["std"] = float(f.std(ddof=1)) if f.size > 1 else math.nan
    out["min"] = float(f.min()) if f.size else math.nan
    out["max"] = float(f.max()) if f.size else math.nan
    out["percentiles"] = {f"p{p:g}": quantile_interval(f, p / 100.0, confidence) for p in PERCENTILES}
    return out


def ellipse(points: ArrayLike, probability: float) -> dict[str, Any]:
    """The ``probability`` ellipse of 2-D points from their sample mean and covariance (χ²₂ scale)."""
    xy = np.asarray(points, dtype=np.float64)
    return ellipse_of(xy.mean(axis=0), np.cov(xy, rowvar=False), probability)


def ellipse_of(m: ArrayLike, s: ArrayLike, probability: float) -> dict[str, Any]:
    """The ``probability`` ellipse of a bivariate normal with mean ``m`` and covariance ``s`` (χ²₂ scale)."""
    m, s = np.asarray(m, dtype=np.float64), np.asarray(s, dtype=np.float64)
    w, v = np.linalg.eigh(s)
    k2 = -2.0 * math.log1p(-probability)  # χ²₂ quantile in closed form
    semi = np.sqrt(np.maximum(w, 0.0) * k2)
    return {"probability": probability, "center": m.tolist(), "semi_axes": semi[::-1].tolist(),
            "angle_deg": math.degrees(math.atan2(v[1, 1], v[0, 1])), "chi2": k2, "covariance": s.tolist()}


def inside_ellipse(points: ArrayLike, e: dict[str, Any]) -> NDArray[np.bool_]:
    """Which ``points`` lie inside ellipse ``e`` (Mahalanobis distance² ≤ χ²)."""
    d = np.asarray(points, dtype=np.float64) - np.asarray(e["center"])
    si = np.linalg.inv(np.asarray(e["covariance"]))
    return np.einsum("ni,ij,nj->n", d, si, d) <= e["chi2"]


def footprint(downrange: ArrayLike, crossrange: ArrayLike, confidence: float = 0.95) -> dict[str, Any]:
    """Ellipses at :data:`ELLIPSE_PROBABILITIES`, CEP50/CEP90 about the mean point of impact with intervals, and
    the mean point's distance from the nominal impact (the origin)."""
    xy = np.column_stack([np.asarray(downrange, dtype=np.float64), np.asarray(crossrange, dtype=np.float64)])
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    if len(xy) < 3:
        return {"n": len(xy)}
    mpi = xy.mean(axis=0)
    r = np.hypot(*(xy - mpi).T)
    return {"n": len(xy), "mean_point": mpi.tolist(), "bias": float(np.hypot(*mpi)),
            "ellipses": [ellipse(xy, p) for p in ELLIPSE_PROBABILITIES],
            "cep50": quantile_interval(r, 0.5, confidence), "cep90": quantile_interval(r, 0.9, confidence)}


def sensitivity(inputs: dict[str, F64], outputs: dict[str, F64]) -> dict[str, dict[str, float]]:
    """Spearman rank correlation ρ[output][input] over rows where both are finite (NaN if constant or fewer
    than 3 rows): Pearson's correlation of the average ranks, each column ranked once per output's rows."""
    with needs("montecarlo", "Monte Carlo statistics"):
        from scipy import stats  # type: ignore[import-untyped]

    def rho(rx: F64, ry: F64) -> float:
        dx, dy = rx - rx.mean(), ry - ry.mean()
        return float(np.dot(dx, dy) / math.sqrt(np.dot(dx, dx) * np.dot(dy, dy)))

    names = list(inputs)
    res: dict[str, dict[str, float]] = {}
    for on, y in outputs.items():
        res[on] = {}
        rows = np.isfinite(y)
        ry = stats.rankdata(y[rows]) if rows.sum() >= 3 and np.ptp(y[rows]) > 0 else None
        for name in names:
            x = inputs[name]
            ok = rows & np.isfinite(x)
            if ok.sum() < 3 or np.ptp(x[ok]) == 0 or np.ptp(y[ok]) == 0:
                res[on][name] = math.nan
            elif ry is not None and ok.sum() == rows.sum():  # the output's rows: its ranks serve every input
                res[on][name] = rho(stats.rankdata(x[rows]), ry)
            else:
                res[on][name] = rho(stats.rankdata(x[ok]), stats.rankdata(y[ok]))
    return res


def convergence(x: ArrayLike, p: float, confidence: float = 0.95, points: int = 30) -> dict[str, list[float]]:
    """The p-quantile and its interval over the first n values (run-id order) for n on a geometric grid."""
    v = np.asarray(x, dtype=np.float64)
    ns = np.unique(np.geomspace(min(10, v.size), v.size, num=points).astype(int)) if v.size else np.array([], int)
    est, lo, hi = zip(*(quantile_interval(v[:n], p, confidence) for n in ns)) if ns.size else ((), (), ())
    return {"n": [int(n) for n in ns], "estimate": list(est), "lower": list(lo), "upper": list(hi)}
