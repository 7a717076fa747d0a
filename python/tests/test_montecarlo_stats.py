"""Monte Carlo statistics against exact values: χ²₂ ellipse coverage and CEP of bivariate normals (the CEP by
numerical integration of the density, scipy quad), order-statistic percentile intervals against their published
ranks and their coverage, and the report's pictures on a real study."""

from __future__ import annotations

import math

import numpy as np
from scipy import stats
import pytest
from scipy import integrate, optimize, stats

from quatdyn.studies.montecarlo import stats as st

RNG_SEED = 20261215
COV = np.array([[400.0**2, 0.6 * 400 * 120], [0.6 * 400 * 120, 120.0**2]])


def bivariate(n: int, seed: int = RNG_SEED) -> np.ndarray:
    return np.random.default_rng(seed).multivariate_normal([250.0, -40.0], COV, size=n)


def exact_cep(cov: np.ndarray, p: float) -> float:
    """Radius about the mean holding probability p of N(0, cov): in the principal axes (σ₁, σ₂) and polar
    coordinates, P(R ≤ r) = 1/(2π σ₁σ₂) ∫₀^{2π} (1 − exp(−r² a(θ)/2)) / a(θ) dθ, a = cos²θ/σ₁² + sin²θ/σ₂²."""
    s1, s2 = np.sqrt(np.linalg.eigvalsh(cov))

    def prob(r: float) -> float:
        def f(t: float) -> float:
            a = math.cos(t) ** 2 / s1**2 + math.sin(t) ** 2 / s2**2
            return -math.expm1(-r * r * a / 2) / a

        return integrate.quad(f, 0, 2 * math.pi, epsabs=1e-13)[0] / (2 * math.pi * s1 * s2)

    return float(optimize.brentq(lambda r: prob(r) - p, 1e-9, 10 * max(s1, s2), xtol=1e-10))


def test_exact_cep_reduces_to_the_rayleigh_law_for_a_circular_normal() -> None:
    # circular σ: R is Rayleigh, CEP_p = σ √(−2 ln(1 − p)); CEP50 = 1.1774 σ
    for p in (0.5, 0.9):
        assert exact_cep(np.eye(2) * 9.0, p) == pytest.approx(3.0 * math.sqrt(-2 * math.log1p(-p)), rel=1e-9)


@pytest.mark.parametrize("p", st.ELLIPSE_PROBABILITIES)
def test_ellipses_hold_their_probability(p: float) -> None:
    # fresh points (not those the ellipse was fitted to) fall inside with probability ≈ P; tolerance 4σ of the
    # binomial count plus the fit's own error (n = 20000 fitting points)
    fit, fresh = bivariate(20000), bivariate(20000, seed=RNG_SEED + 1)
    e = st.ellipse(fit, p)
    frac = st.inside_ellipse(fresh, e).mean()
    assert abs(frac - p) < 4 * math.sqrt(p * (1 - p) / 20000) + 0.004
    # with the exact mean and covariance the χ²₂ scale is exact: P(d² ≤ −2 ln(1 − P)) = P
    exact = dict(e, center=[250.0, -40.0], covariance=COV.tolist())
    assert abs(st.inside_ellipse(fresh, exact).mean() - p) < 4 * math.sqrt(p * (1 - p) / 20000)
    assert e["chi2"] == pytest.approx(stats.chi2.ppf(p, 2), rel=1e-12)


def test_one_dimensional_sigma_levels_would_undercover() -> None:
    # the 2-D fact the footprint relies on: the "3σ" ellipse holds 98.9 %, "1σ" only 39.3 %
    assert stats.chi2.cdf(1.0, 2) == pytest.approx(1 - math.exp(-0.5), rel=1e-12)
    assert stats.chi2.cdf(9.0, 2) == pytest.approx(0.98889, abs=1e-5)


def test_empirical_cep_matches_the_exact_value_within_its_interval() -> None:
    xy = bivariate(20000)
    fp = st.footprint(xy[:, 0], xy[:, 1])
    for key, p in (("cep50", 0.5), ("cep90", 0.9)):
        est, lo, hi = fp[key]
        exact = exact_cep(COV, p)
        assert lo <= exact <= hi, (key, lo, exact, hi)
        assert abs(est / exact - 1) < 0.02
    assert fp["bias"] == pytest.approx(math.hypot(250, -40), abs=15)


def test_median_interval_ranks_are_the_published_ones() -> None:
    # distribution-free 95 % interval for the median of n = 100: order statistics 40 and 61 (Campbell & Gardner,
    # BMJ 296, 1988, Table 1: r = 40, s = 61); of n = 20: 6 and 15
    for n, (r, s) in ((100, (40, 61)), (20, (6, 15))):
        x = np.arange(1.0, n + 1)
        est, lo, hi = st.quantile_interval(x, 0.5, 0.95)
        assert (lo, hi) == (r, s)
        assert est == pytest.approx(np.median(x))


def test_percentile_intervals_cover_at_least_their_level() -> None:
    rng = np.random.default_rng(RNG_SEED)
    true_q = stats.norm.ppf(0.9)
    hits, trials = 0, 2000
    for _ in range(trials):
        _, lo, hi = st.quantile_interval(rng.standard_normal(200), 0.9, 0.95)
        hits += lo <= true_q <= hi
    cover = hits / trials
    assert 0.95 - 3 * math.sqrt(0.05 * 0.95 / trials) <= cover <= 0.985, cover


def test_open_interval_when_the_sample_is_too_small_for_the_tail() -> None:
    # the 99th percentile of 100 values has no order statistic above it at 95 %: upper bound open
    est, lo, hi = st.quantile_interval(np.arange(100.0), 0.99, 0.95)
    assert math.isnan(hi) and lo <= est


def test_rank_sensitivity_of_a_known_monotone_model() -> None:
    rng = np.random.default_rng(RNG_SEED)
    a, b = rng.standard_normal(5000), rng.standard_normal(5000)
    # ranks ignore monotone transforms: ρ = ±1 for a monotone function of one input, ≈ 0 (±4/√n) for an
    # independent one, NaN for a constant input
    s = st.sensitivity({"a": a, "b": b, "c": np.ones(5000)}, {"y": np.exp(3 * a), "z": -(b**3)})
    assert s["y"]["a"] == pytest.approx(1.0, abs=1e-12) and s["z"]["b"] == pytest.approx(-1.0, abs=1e-12)
    assert abs(s["y"]["b"]) < 4 / math.sqrt(5000) and math.isnan(s["y"]["c"])
    # and scipy's spearmanr as the oracle on a mixed case with ties and missing outputs
    y = np.round(np.exp(a) + b, 1)
    y[::7] = np.nan
    ok = np.isfinite(y)
    s = st.sensitivity({"a": a, "b": np.round(b, 1)}, {"y": y})
    for name, x in (("a", a), ("b", np.round(b, 1))):
        assert s["y"][name] == pytest.approx(stats.spearmanr(x[ok], y[ok]).statistic, rel=1e-13, abs=1e-15)


def test_convergence_curve_tightens() -> None:
    x = np.random.default_rng(RNG_SEED).standard_normal(5000)
    c = st.convergence(x, 0.95)
    w = np.array(c["upper"]) - np.array(c["lower"])
    assert c["n"][-1] == 5000 and w[-1] < w[len(w) // 2] < np.nanmax(w)
    assert abs(c["estimate"][-1] - stats.norm.ppf(0.95)) < 0.05
