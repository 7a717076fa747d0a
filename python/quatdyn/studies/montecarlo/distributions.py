"""The Monte Carlo distributions: one small class each, its parameters typed (SI) and checked when it is read from
its ``[dispersion.NAME]`` table, and its inverse CDF turning unit uniforms into values.

A scalar distribution gives one value per run from one uniform; a vector one gives a value per component (a
correlated normal one uniform per component, the cone two, the Bingham one, its rejection sampler seeded by it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, ClassVar

import numpy as np
from numpy.typing import NDArray

from quatdyn import _quatdyn as _k
from quatdyn._core.extras import needs
from quatdyn.transform.rotation import Rotation
from quatdyn.errors import ScenarioError

F64 = NDArray[np.float64]
#: (key, reason) → the error to raise, located in the study file
Refuse = Callable[[str, str], ScenarioError]


def _stats() -> Any:
    with needs("montecarlo", "Monte Carlo sampling"):
        from scipy import stats  # type: ignore[import-untyped]
    return stats


def shown(value: float, unit: str) -> str:
    """An SI value for a message, in %g with its unit ("2 kg", or "0.3" for a plain number)."""
    return f"{value:g} {unit}" if unit else f"{value:g}"


class Table:
    """A ``[dispersion.NAME]`` table being read: its entries, the dispersed key's SI unit and nominal value, and
    how to refuse an entry (by its key, located in the file)."""

    def __init__(self, where: str, t: dict[str, Any], unit: str, nominal: float, refuse: Refuse) -> None:
        self.where, self.t, self.unit, self.nominal, self.refuse = where, t, unit, nominal, refuse

    def __contains__(self, k: str) -> bool:
        return k in self.t

    def bad(self, k: str | None, reason: str) -> ScenarioError:
        return self.refuse(f"{self.where}.{k}" if k else self.where, reason)

    def quantity(self, k: str, text: Any) -> float:
        """``text`` (an entry or an item of one) in SI for this key's unit ("" = a plain number)."""
        if self.unit == "":
            if isinstance(text, bool) or not isinstance(text, (int, float)):
                raise self.bad(k, f"{text!r}: expected a number")
            v = float(text)
        else:
            if not isinstance(text, str):
                raise self.bad(k, f"{text!r}: expected a quantity with a unit in {self.unit}, e.g. "
                                  f"\"1 {self.unit}\"")
            try:
                v = float(_k.parse_quantity_si(text, self.unit))
            except ValueError as e:
                raise self.bad(k, str(e)) from None
        if not math.isfinite(v):
            raise self.bad(k, f"{text!r} is not finite")
        return v

    def get(self, k: str, default: float | None = None, *, law: str) -> float:
        """Entry ``k`` in SI, ``default`` when absent (None: required by ``law``)."""
        if k not in self.t:
            if default is None:
                raise self.bad(None, f"a {law} distribution needs `{k}`")
            return default
        return self.quantity(k, self.t[k])


@dataclass(frozen=True)
class Distribution:
    """A distribution of one dispersion: ``name`` as the file writes it, ``params`` as the study's manifest
    records them (SI)."""

    name: ClassVar[str]
    #: the entries its table may hold besides `key` and `distribution`
    entries: ClassVar[frozenset[str]]

    def n_uniforms(self, k: int) -> int:
        """Unit uniforms one run consumes for ``k`` components."""
        return k

    def values(self, u: F64) -> F64:
        """(n, n_uniforms) uniforms in (0, 1) → (n, components) SI values."""
        raise NotImplementedError

    def params(self) -> dict[str, Any]:
        raise NotImplementedError


@dataclass(frozen=True)
class Normal(Distribution):
    """N(mean, σ²); the mean defaults to the nominal."""

    mean: float
    sigma: float
    name: ClassVar[str] = "normal"
    entries: ClassVar[frozenset[str]] = frozenset({"mean", "sigma", "low", "high"})

    @staticmethod
    def read(t: Table) -> "Normal | TruncatedNormal":
        mean, sigma = t.get("mean", t.nominal, law="normal"), t.get("sigma", law="normal")
        if not sigma > 0:
            raise t.bad("sigma", f"must be > 0, got {t.t['sigma']!r}")
        if "low" not in t and "high" not in t:
            return Normal(mean, sigma)
        lo, hi = t.get("low", -math.inf, law="normal"), t.get("high", math.inf, law="normal")
        if "low" in t and "high" in t and not lo < hi:
            raise t.bad(None, f"low ({t.t['low']}) must be below high ({t.t['high']})")
        stats = _stats()
        mass = stats.norm.cdf((hi - mean) / sigma) - stats.norm.cdf((lo - mean) / sigma)
        if not mass > 1e-12:
            raise t.bad(None, f"the truncation [{t.t.get('low', '-inf')}, {t.t.get('high', 'inf')}] holds no "
                              f"probability of N({mean:g}, {sigma:g}) (mass {mass:.3g})")
        return TruncatedNormal(mean, sigma, lo, hi)

    def values(self, u: F64) -> F64:
        return np.asarray(np.asarray(self.mean) + np.asarray(self.sigma) * _stats().norm.ppf(u), dtype=np.float64)

    def params(self) -> dict[str, Any]:
        return {"mean": self.mean, "sigma": self.sigma}


@dataclass(frozen=True)
class TruncatedNormal(Distribution):
    """N(mean, σ²) restricted to [low, high] (either may be infinite), by its inverse CDF (scipy's truncnorm)."""

    mean: float
    sigma: float
    low: float
    high: float
    name: ClassVar[str] = "normal"
    entries: ClassVar[frozenset[str]] = Normal.entries

    def values(self, u: F64) -> F64:
        mean, sigma = np.asarray(self.mean), np.asarray(self.sigma)
        lo, hi = (np.asarray(self.low) - mean) / sigma, (np.asarray(self.high) - mean) / sigma
        return np.asarray(_stats().truncnorm.ppf(u, lo, hi, loc=mean, scale=sigma), dtype=np.float64)

    def params(self) -> dict[str, Any]:
        return {"mean": self.mean, "sigma": self.sigma, "low": self.low, "high": self.high}


@dataclass(frozen=True)
class Uniform(Distribution):
    """U[low, high), from `low`/`high` or `half_width` about `mean` (the nominal by default)."""

    low: float
    high: float
    name: ClassVar[str] = "uniform"
    entries: ClassVar[frozenset[str]] = frozenset({"low", "high", "half_width", "mean"})

    @staticmethod
    def read(t: Table) -> "Uniform":
        if "half_width" in t:
            if "low" in t or "high" in t:
                raise t.bad(None, "give `low`/`high` or `half_width`, not both")
            hw, c = t.get("half_width", law="uniform"), t.get("mean", t.nominal, law="uniform")
            if not hw > 0:
                raise t.bad("half_width", "must be > 0")
            lo, hi = c - hw, c + hw
        else:
            lo, hi = t.get("low", law="uniform"), t.get("high", law="uniform")
        if not lo < hi:
            raise t.bad(None, f"low ({t.t.get('low', lo)}) must be below high ({t.t.get('high', hi)})")
        return Uniform(lo, hi)

    def values(self, u: F64) -> F64:
        return np.asarray(self.low + u * (self.high - self.low), dtype=np.float64)

    def params(self) -> dict[str, Any]:
        return {"low": self.low, "high": self.high}


@dataclass(frozen=True)
class Triangular(Distribution):
    """The triangular distribution on [low, high] with its peak at `mode` (the nominal by default)."""

    low: float
    high: float
    mode: float
    name: ClassVar[str] = "triangular"
    entries: ClassVar[frozenset[str]] = frozenset({"low", "high", "mode"})

    @staticmethod
    def read(t: Table) -> "Triangular":
        lo, hi = t.get("low", law="triangular"), t.get("high", law="triangular")
        mode = t.get("mode", t.nominal, law="triangular")
        if not lo < hi:
            raise t.bad(None, f"low ({t.t['low']}) must be below high ({t.t['high']})")
        if not lo <= mode <= hi:
            raise t.bad(None, f"the mode ({shown(mode, t.unit)}) must lie within [low, high] = "
                              f"[{shown(lo, t.unit)}, {shown(hi, t.unit)}]")
        return Triangular(lo, hi, mode)

    def values(self, u: F64) -> F64:
        lo, hi, mode = self.low, self.high, self.mode
        return np.asarray(_stats().triang.ppf(u, (mode - lo) / (hi - lo), loc=lo, scale=hi - lo), dtype=np.float64)

    def params(self) -> dict[str, Any]:
        return {"low": self.low, "high": self.high, "mode": self.mode}


@dataclass(frozen=True)
class LogNormal(Distribution):
    """ln X ~ N(μ, s²): from (`median`, `sigma_log`) or from the mean and σ of X (s² = ln(1 + σ²/m²))."""

    mu_log: float
    sigma_log: float
    name: ClassVar[str] = "lognormal"
    entries: ClassVar[frozenset[str]] = frozenset({"median", "sigma_log", "mean", "sigma"})

    @staticmethod
    def read(t: Table) -> "LogNormal":
        if "sigma_log" in t:
            med = t.get("median", t.nominal, law="lognormal")
            s = t.t["sigma_log"]
            if isinstance(s, bool) or not isinstance(s, (int, float)) or not s > 0:
                raise t.bad("sigma_log", "must be a number > 0 (the σ of ln X)")
            if not med > 0:
                raise t.bad(None, f"a lognormal needs a positive median, got {shown(med, t.unit)}")
            return LogNormal(math.log(med), float(s))
        m, sd = t.get("mean", t.nominal, law="lognormal"), t.get("sigma", law="lognormal")
        if not (m > 0 and sd > 0):
            raise t.bad(None, "a lognormal needs mean > 0 and sigma > 0")
        s2 = math.log1p((sd / m) ** 2)
        return LogNormal(math.log(m) - s2 / 2, math.sqrt(s2))

    def values(self, u: F64) -> F64:
        return np.asarray(np.exp(self.mu_log + self.sigma_log * _stats().norm.ppf(u)), dtype=np.float64)

    def params(self) -> dict[str, Any]:
        return {"mu_log": self.mu_log, "sigma_log": self.sigma_log}


@dataclass(frozen=True)
class Choice(Distribution):
    """One of `values`, with `probabilities` (equal by default)."""

    choices: tuple[float, ...]
    probabilities: tuple[float, ...]
    name: ClassVar[str] = "choice"
    entries: ClassVar[frozenset[str]] = frozenset({"values", "probabilities"})

    @staticmethod
    def read(t: Table) -> "Choice":
        vals, probs = t.t.get("values"), t.t.get("probabilities")
        if not isinstance(vals, list) or not vals:
            raise t.bad("values", "a choice needs a non-empty list of values")
        v = [t.quantity(f"values[{i}]", x) for i, x in enumerate(vals)]
        if probs is None:
            pr = [1.0 / len(v)] * len(v)
        else:
            if not isinstance(probs, list) or len(probs) != len(v):
                raise t.bad("probabilities", f"needs one number per value ({len(v)})")
            pr = [float(x) for x in probs]
            if any(not (x >= 0) for x in pr) or abs(sum(pr) - 1.0) > 1e-9:
                raise t.bad("probabilities", f"must be >= 0 and sum to 1 (sum {sum(pr):.12g})")
        return Choice(tuple(v), tuple(pr))

    def values(self, u: F64) -> F64:
        idx = np.searchsorted(np.cumsum(self.probabilities)[:-1], u, side="right")
        return np.asarray(np.asarray(self.choices)[idx], dtype=np.float64)

    def params(self) -> dict[str, Any]:
        return {"values": list(self.choices), "probabilities": list(self.probabilities)}


#: the scalar distributions by the name a table gives
SCALAR: dict[str, Any] = {"normal": Normal, "uniform": Uniform, "triangular": Triangular,
                          "lognormal": LogNormal, "choice": Choice}


@dataclass(frozen=True)
class VectorNormal(Distribution):
    """A vector's components normal about `mean`, σ per component, correlated by a unit-diagonal `correlation`
    (δ = mean + σ ⊙ (L z), L Lᵀ = R)."""

    mean: tuple[float, ...]
    sigma: tuple[float, ...]
    correlation: tuple[tuple[float, ...], ...] | None = None
    name: ClassVar[str] = "normal"
    entries: ClassVar[frozenset[str]] = frozenset({"sigma", "mean", "correlation"})

    def values(self, u: F64) -> F64:
        stats = _stats()
        if self.correlation is not None:
            z = stats.norm.ppf(u) @ np.linalg.cholesky(np.asarray(self.correlation)).T
            return np.asarray(np.asarray(self.mean) + np.asarray(self.sigma) * z, dtype=np.float64)
        return np.asarray(np.asarray(self.mean) + np.asarray(self.sigma) * stats.norm.ppf(u), dtype=np.float64)

    def params(self) -> dict[str, Any]:
        p: dict[str, Any] = {"mean": list(self.mean), "sigma": list(self.sigma)}
        if self.correlation is not None:
            p["correlation"] = [list(r) for r in self.correlation]
        return p


@dataclass(frozen=True)
class Cone(Distribution):
    """The nose direction uniform on the spherical cap of `half_angle`: cos θ' ~ U[cos θ, 1], azimuth φ ~ U[0, 2π),
    a turn by θ' about the body axis (0, −sin φ, cos φ) ⊥ x_b."""

    half_angle: float
    name: ClassVar[str] = "cone"
    entries: ClassVar[frozenset[str]] = frozenset({"half_angle"})

    def n_uniforms(self, k: int) -> int:
        return 2

    def values(self, u: F64) -> F64:
        c = 1.0 - u[:, 0] * (1.0 - math.cos(self.half_angle))
        th, ph = np.arccos(np.clip(c, -1.0, 1.0)), 2.0 * math.pi * u[:, 1]
        return np.column_stack([np.zeros_like(th), -th * np.sin(ph), th * np.cos(ph)])

    def params(self) -> dict[str, Any]:
        return {"half_angle": self.half_angle}


@dataclass(frozen=True)
class BinghamError(Distribution):
    """The Bingham distribution of the error quaternion about the identity (quatdyn.attitude.Bingham, its
    concentrations zᵢ = −2/σᵢ² from the tangent-normal match). A rejection sampler needs a variable number of
    draws, so each run's one uniform seeds its own generator (reproducible per run id, not stratified by LHS or
    Sobol')."""

    sigma: tuple[float, ...]
    name: ClassVar[str] = "bingham"
    entries: ClassVar[frozenset[str]] = frozenset({"sigma"})

    def n_uniforms(self, k: int) -> int:
        return 1

    def values(self, u: F64) -> F64:
        from quatdyn.estimation.attitude import Bingham

        b = Bingham(np.eye(4)[:, [1, 2, 3, 0]], [-2.0 / s**2 for s in self.sigma] + [0.0])
        out = np.empty((u.shape[0], 3))
        for i, ui in enumerate(u[:, 0]):
            q = b.sample(1, seed=int(ui * 2.0**53))[0]
            out[i] = Rotation.from_quat(q, scalar_first=True).as_rotvec()
        return out

    def params(self) -> dict[str, Any]:
        return {"sigma": list(self.sigma)}


def correlation(v: Any, k: int, bad: Callable[[str], ScenarioError]) -> tuple[tuple[float, ...], ...]:
    """A k×k correlation matrix: symmetric, unit diagonal, positive definite."""
    try:
        r = np.array(v, dtype=np.float64)
    except (TypeError, ValueError):
        raise bad(f"expected a {k}×{k} matrix of numbers") from None
    if r.shape != (k, k) or not np.all(np.isfinite(r)):
        raise bad(f"expected a {k}×{k} matrix of numbers")
    if not np.allclose(r, r.T, atol=0, rtol=0) or not np.all(np.diag(r) == 1.0):
        raise bad("must be symmetric with a unit diagonal")
    try:
        np.linalg.cholesky(r)
    except np.linalg.LinAlgError:
        raise bad("must be positive definite") from None
    return tuple(tuple(float(x) for x in row) for row in r)
