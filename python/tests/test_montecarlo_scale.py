"""The study statistics streamed from the part files (quatdyn.studies.montecarlo.stream) against the in-memory ones of
quatdyn.studies.montecarlo.stats on the same numbers: order statistics and percentiles bit for bit (numpy's np.quantile is the
oracle), moments and the footprint to rounding. The data are built to reach every branch of the narrowing:
heavy ties, values packed in one 16-bit key bucket, negative and zero values, NaNs, a constant column."""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from hypothesis import given
from hypothesis import strategies as hs

from quatdyn.studies.montecarlo import stats as st
from quatdyn.studies.montecarlo import stream as ms


def columns(n: int, seed: int) -> dict[str, np.ndarray]:
    g = np.random.default_rng(seed)
    packed = 300.0 + g.normal(0.0, 1e-6, n)  # all in one 16-bit bucket: narrowing needs several passes
    ties = g.integers(0, 4, n).astype(np.float64) * 0.25 - 0.5  # four values, signed, zero among them
    wide = g.standard_cauchy(n)
    with_nan = g.normal(5.0, 2.0, n)
    with_nan[g.random(n) < 0.1] = np.nan
    return {"packed": packed, "ties": ties, "wide": wide, "with_nan": with_nan, "constant": np.full(n, 7.5),
            "downrange": g.normal(100.0, 30.0, n), "crossrange": g.normal(-20.0, 10.0, n),
            "input_a": g.random(n), "input_b": g.normal(size=n)}


def write_parts(d: pathlib.Path, cols: dict[str, np.ndarray], chunk: int) -> list[pathlib.Path]:
    n = len(next(iter(cols.values())))
    status = np.where(np.isnan(cols["with_nan"]) & (np.arange(n) % 3 == 0), "failed", "ok")
    paths = []
    for k, start in enumerate(range(0, n, chunk)):
        sl = slice(start, start + chunk)
        t = pa.table({"run_id": np.arange(n)[sl], "status": status[sl],
                      "message": np.where(status[sl] == "ok", "", "boom"), **{c: v[sl] for c, v in cols.items()}})
        p = d / f"part-{k:06d}.parquet"
        pq.write_table(t, p, write_page_checksum=True)
        paths.append(p)
    return paths


def test_streamed_statistics_equal_the_in_memory_ones(tmp_path, monkeypatch) -> None:
    # small gather and batch sizes, so that 20 000 values exercise the refinement passes and many batches
    monkeypatch.setattr(ms, "GATHER", 64)
    monkeypatch.setattr(ms, "BATCH_ROWS", 2000)
    cols = columns(20_000, 4)
    paths = write_parts(tmp_path, cols, 333)
    figures = ["packed", "ties", "wide", "with_nan", "constant", "downrange", "crossrange"]
    s = ms.scan(paths, figures, ["input_a", "input_b"], ["downrange", "packed"], 0.95, st.PERCENTILES,
                st.interval_ranks, st.ellipse_of, st.ELLIPSE_PROBABILITIES, st.sensitivity)
    for f in figures:
        want, got = st.describe(cols[f], 0.95), s["figures"][f]
        assert got["n"] == want["n"] and got["n_nan"] == want["n_nan"]
        assert got["min"] == want["min"] and got["max"] == want["max"]
        for k in ("mean", "std"):
            assert got[k] == pytest.approx(want[k], rel=1e-12, abs=1e-12), (f, k)
        for p, (est, lo, hi) in want["percentiles"].items():
            g = got["percentiles"][p]
            assert g[0] == est and (g[1] == lo or (math.isnan(g[1]) and math.isnan(lo))) and (
                g[2] == hi or (math.isnan(g[2]) and math.isnan(hi))), (f, p, g, (est, lo, hi))
    fp, want = s["footprint"], st.footprint(cols["downrange"], cols["crossrange"], 0.95)
    np.testing.assert_allclose(fp["mean_point"], want["mean_point"], rtol=1e-13)
    for a, b in zip(fp["ellipses"], want["ellipses"]):
        np.testing.assert_allclose(a["semi_axes"], b["semi_axes"], rtol=1e-12)
        np.testing.assert_allclose(a["covariance"], b["covariance"], rtol=1e-12)
    for k in ("cep50", "cep90"):
        np.testing.assert_allclose(fp[k], want[k], rtol=1e-12)
    sens = st.sensitivity({"input_a": cols["input_a"], "input_b": cols["input_b"]},
                          {"downrange": cols["downrange"], "packed": cols["packed"]})
    assert s["sensitivity"] == sens and s["sensitivity_runs"] == 20_000  # all rows: below SPEARMAN_ROWS
    failed = (np.isnan(cols["with_nan"]) & (np.arange(20_000) % 3 == 0))
    assert s["runs"] == 20_000 and s["failed"] == int(failed.sum())
    assert [i for i, _ in s["failures"]] == list(np.flatnonzero(failed)[:20])


@given(hs.integers(1, 5000), hs.sampled_from([0.01, 0.05, 0.5, 0.95, 0.99, 0.0, 1.0, 1 / 3]))
def test_quantile_ranks_and_lerp_are_numpys(n: int, q: float) -> None:
    v = np.sort(np.random.default_rng(n).normal(size=n))
    lo, hi, g = ms.quantile_ranks(n, q)
    assert ms.lerp(v[lo], v[hi], g) == np.quantile(v, q)


def test_order_keys_sort_as_the_floats() -> None:
    x = np.array([-np.inf, -1e308, -2.5, -5e-324, -0.0, 0.0, 5e-324, 1e-300, 1.0, 3.0, 1e308, np.inf])
    k = ms.order_keys(x)
    assert np.all(np.diff(k.astype(object)) > 0)
    np.testing.assert_array_equal(ms.key_values(k), x)
