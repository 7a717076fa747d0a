"""A study's statistics without its runs table in memory: a few passes over the Parquet parts, each reading a
batch of parts at a time, so the client's memory is flat in the number of runs.

- Moments (count, mean, M2) merged batch by batch (Chan, Golub & LeVeque 1979, "Updating formulae and a pairwise
  algorithm for computing sample variances", eq. 2.1), and the bivariate co-moment of the footprint likewise.
- Order statistics exact, by narrowing: each finite float64 maps to a 64-bit key in the same order (the sign bit
  set for x ≥ 0, every bit flipped for x < 0); pass 1 counts the top 14 key bits, and each later pass either
  counts the next 12 bits inside the bucket that holds a wanted rank or, once that bucket holds at most
  ``GATHER`` values, gathers and sorts them. A bucket narrowed to all 64 bits is one value. Quantiles then
  interpolate between the two order statistics around numpy's virtual index, by numpy's own formula ("linear",
  Hyndman & Fan's method 7), so they equal ``np.quantile`` bit for bit.
- Spearman's ρ from the first ``SPEARMAN_ROWS`` runs by run id (exact below that; a random sample above it,
  runs being independent and identically drawn: its standard error is about (1 − ρ²)/√n ≤ 0.004).
"""

from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator

import numpy as np
from numpy.typing import NDArray

from quatdyn._core.extras import needs

F64 = NDArray[np.float64]
#: the most values gathered (and sorted) for one bucket of one column
GATHER = 1 << 12
#: runs (by run id) the rank correlations are computed over
SPEARMAN_ROWS = 1 << 16
#: rows read and processed together: enough for numpy to work on, few enough for flat memory (a few MB)
BATCH_ROWS = 8192
_FIRST_BITS, _NEXT_BITS = 14, 12


def order_keys(x: F64) -> NDArray[np.uint64]:
    """64-bit keys ordered as the finite floats ``x`` are: k(a) < k(b) exactly when a < b (−0 below +0)."""
    u = np.ascontiguousarray(x, dtype=np.float64).view(np.uint64)
    neg = (u >> np.uint64(63)).astype(bool)
    return np.where(neg, ~u, u | np.uint64(1 << 63))


def key_values(k: NDArray[np.uint64]) -> F64:
    """The inverse of :func:`order_keys`."""
    k = np.asarray(k, dtype=np.uint64)
    pos = (k >> np.uint64(63)).astype(bool)
    return np.where(pos, k & np.uint64((1 << 63) - 1), ~k).view(np.float64)


def quantile_ranks(n: int, q: float) -> tuple[int, int, float]:
    """(lower, upper, gamma): np.quantile's "linear" method on n sorted values takes the order statistics
    lower and upper (0-based) and interpolates by gamma, each computed as numpy 2.x computes it (its virtual
    index (n − 1)·q, clamped to the first and last value)."""
    virtual = (n - 1) * q
    if virtual >= n - 1:
        return n - 1, n - 1, 0.0
    if virtual < 0:
        return 0, 0, 0.0
    lower = int(math.floor(virtual))
    return lower, lower + 1, virtual - lower


def lerp(a: float, b: float, t: float) -> float:
    """numpy's quantile interpolation, its two branches (a + (b − a)·t below t = ½, b − (b − a)·(1 − t) from it)."""
    d = b - a
    return float(b - d * (1.0 - t)) if t >= 0.5 else float(a + d * t)


@dataclass
class Moments:
    """Count, mean, M2, min, max of the finite values seen, merged batch by batch (Chan et al. 1979)."""

    n: int = 0
    mean: float = 0.0
    m2: float = 0.0
    lo: float = math.inf
    hi: float = -math.inf
    nan: int = 0

    def add(self, v: F64) -> None:
        f = v[np.isfinite(v)]
        self.nan += int(v.size - f.size)
        if not f.size:
            return
        nb, mb = f.size, float(f.mean())
        m2b = float(((f - mb) ** 2).sum())
        n = self.n + nb
        d = mb - self.mean
        self.mean += d * nb / n
        self.m2 += m2b + d * d * self.n * nb / n
        self.n = n
        self.lo, self.hi = min(self.lo, float(f.min())), max(self.hi, float(f.max()))

    @property
    def std(self) -> float:
        return math.sqrt(self.m2 / (self.n - 1)) if self.n > 1 else math.nan


@dataclass
class CoMoments:
    """The bivariate mean and co-moment matrix of the rows where both are finite (Chan et al.'s pairwise update)."""

    n: int = 0
    mean: NDArray[np.float64] = field(default_factory=lambda: np.zeros(2))
    c: NDArray[np.float64] = field(default_factory=lambda: np.zeros((2, 2)))

    def add(self, x: F64, y: F64) -> None:
        ok = np.isfinite(x) & np.isfinite(y)
        xy = np.column_stack([x[ok], y[ok]])
        if not len(xy):
            return
        nb, mb = len(xy), xy.mean(axis=0)
        d = xy - mb
        cb = d.T @ d
        n = self.n + nb
        delta = mb - self.mean
        self.mean = self.mean + delta * nb / n
        self.c = self.c + cb + np.outer(delta, delta) * self.n * nb / n
        self.n = n

    @property
    def covariance(self) -> NDArray[np.float64]:
        return self.c / (self.n - 1)


@dataclass
class _Bucket:
    """Keys whose top ``bits`` bits equal ``prefix``; ``count`` of them; the wanted ranks inside, as offsets."""

    prefix: int
    bits: int
    count: int
    offsets: dict[int, int]  # wanted rank → its offset among this bucket's sorted keys
    hist: Any = None
    gathered: list[Any] = field(default_factory=list)


class OrderStatistics:
    """The exact order statistics ``ranks`` (0-based, of the finite values) of one column, narrowed pass by pass
    from the 14-bit histogram of pass 1 (:meth:`first`, then :meth:`feed` per batch and :meth:`settle` per pass)."""

    def __init__(self) -> None:
        self.first_hist = np.zeros(1 << _FIRST_BITS, dtype=np.int64)
        self.buckets: list[_Bucket] = []
        self.found: dict[int, float] = {}

    def count(self, v: F64) -> None:
        """Pass 1: the top 14 key bits of the finite values."""
        f = v[np.isfinite(v)]
        if f.size:
            top = (order_keys(f) >> np.uint64(64 - _FIRST_BITS)).astype(np.int64)
            self.first_hist += np.bincount(top, minlength=1 << _FIRST_BITS)

    def want(self, ranks: set[int]) -> None:
        """After pass 1: the ranks to find, each placed in its 14-bit bucket."""
        self._place(ranks, self.first_hist, prefix=0, bits=0, step=_FIRST_BITS, base={r: r for r in ranks})
        self.first_hist = np.zeros(0, dtype=np.int64)

    def _place(self, ranks: set[int], hist: NDArray[np.int64], prefix: int, bits: int, step: int,
               base: dict[int, int]) -> None:
        cum = np.cumsum(hist)
        by: dict[int, dict[int, int]] = {}
        for r in ranks:
            b = int(np.searchsorted(cum, base[r], side="right"))
            by.setdefault(b, {})[r] = base[r] - (int(cum[b - 1]) if b else 0)
        for b, offs in sorted(by.items()):
            nb = bits + step
            if nb == 64:  # every bit known: one value, however many times it occurs
                v = float(key_values(np.array([(prefix << step) | b], dtype=np.uint64))[0])
                self.found.update({r: v for r in offs})
            else:
                self.buckets.append(_Bucket((prefix << step) | b, nb, int(hist[b]), offs))

    @property
    def done(self) -> bool:
        return not self.buckets

    def feed(self, v: F64) -> None:
        """A later pass: for each open bucket, count its next 12 bits or gather its values."""
        if not self.buckets:
            return
        f = v[np.isfinite(v)]
        if not f.size:
            return
        k = order_keys(f)
        for b in self.buckets:
            inside = k[(k >> np.uint64(64 - b.bits)) == np.uint64(b.prefix)]
            if b.count <= GATHER:
                b.gathered.append(inside)
            else:
                step = min(_NEXT_BITS, 64 - b.bits)
                sub = ((inside >> np.uint64(64 - b.bits - step)) & np.uint64((1 << step) - 1)).astype(np.int64)
                h = np.bincount(sub, minlength=1 << step)
                b.hist = h if b.hist is None else b.hist + h

    def settle(self) -> None:
        """The end of a later pass: gathered buckets give their values; counted ones split into narrower ones."""
        open_ = self.buckets
        self.buckets = []
        for b in open_:
            if b.count <= GATHER:
                keys = np.sort(np.concatenate(b.gathered)) if b.gathered else np.zeros(0, np.uint64)
                vals = key_values(keys)
                self.found.update({r: float(vals[o]) for r, o in b.offsets.items()})
            else:
                step = min(_NEXT_BITS, 64 - b.bits)
                hist = b.hist if b.hist is not None else np.zeros(1 << step, dtype=np.int64)
                self._place(set(b.offsets), hist, b.prefix, b.bits, step, b.offsets)


def part_batches(paths: list[pathlib.Path], columns: list[str], rows: int | None = None) -> Iterator[Any]:
    """The parts, in run-id order, as pyarrow tables of ``columns`` of about ``rows`` rows each (whole parts;
    default :data:`BATCH_ROWS`), page checksums verified, read on this thread (no pool of readers' buffers)."""
    with needs("study", "Monte Carlo studies"):
        import pyarrow as pa  # type: ignore[import-untyped]
        import pyarrow.parquet as pq  # type: ignore[import-untyped]

    limit = BATCH_ROWS if rows is None else rows
    tables: list[Any] = []
    held = 0
    for p in paths:
        t = pq.ParquetFile(p, page_checksum_verification=True).read(columns=columns, use_threads=False)
        tables.append(t)
        held += t.num_rows
        if held >= limit:
            yield pa.concat_tables(tables).combine_chunks()
            tables, held = [], 0
    if tables:
        yield pa.concat_tables(tables).combine_chunks()


def scan(paths: list[pathlib.Path], figures: list[str], inputs: list[str], outputs: list[str],
         confidence: float, percentiles: tuple[float, ...], interval: Callable[[int, float, float], tuple[int, int]],
         ellipse: Callable[[NDArray[np.float64], NDArray[np.float64], float], dict[str, Any]],
         probabilities: tuple[float, ...], spearman: Callable[[dict[str, F64], dict[str, F64]], Any],
         wrap: Callable[[Iterator[Any]], Iterator[Any]] = lambda b: b) -> dict[str, Any]:
    """The study's summary from its part files (the same fields as the in-memory statistics): per figure n,
    NaNs, mean, σ, min, max and percentiles with their order-statistic intervals; the footprint (ellipses from
    the streamed mean and covariance, CEP50/90 of the miss distances, exact); the failures; the rank
    correlations of ``outputs`` on ``inputs``. ``wrap`` wraps each pass's batches (to turn a damaged file's
    error into the caller's)."""
    import pyarrow.compute as pc  # type: ignore[import-untyped]

    moments = {f: Moments() for f in figures}
    orders = {f: OrderStatistics() for f in figures}
    foot = CoMoments()
    rows, failed = 0, 0
    failures: list[tuple[int, str]] = []
    sample_in: dict[str, list[F64]] = {n: [] for n in inputs}
    sample_out: dict[str, list[F64]] = {n: [] for n in outputs}
    taken = 0
    numeric = sorted(set(figures) | set(inputs) | set(outputs))
    for t in wrap(part_batches(paths, ["run_id", "status", "message"] + numeric)):
        rows += t.num_rows
        bad = pc.not_equal(t.column("status"), "ok")
        nbad = int(pc.sum(bad).as_py() or 0)
        if nbad:
            failed += nbad
            if len(failures) < 20:
                idx = pc.indices_nonzero(bad).to_numpy()[:20 - len(failures)]
                ids = t.column("run_id").take(idx).to_pylist()
                failures += list(zip((int(i) for i in ids), t.column("message").take(idx).to_pylist()))
        cols = {c: t.column(c).to_numpy(zero_copy_only=False).astype(np.float64, copy=False) for c in numeric}
        for f in figures:
            moments[f].add(cols[f])
            orders[f].count(cols[f])
        if "downrange" in cols and "crossrange" in cols:
            foot.add(cols["downrange"], cols["crossrange"])
        if taken < SPEARMAN_ROWS:
            k = min(t.num_rows, SPEARMAN_ROWS - taken)
            # copies: a view would keep the whole batch's buffer alive
            for name in inputs:
                sample_in[name].append(np.array(cols[name][:k]))
            for name in outputs:
                sample_out[name].append(np.array(cols[name][:k]))
            taken += k
        del cols, t

    wanted: dict[str, dict[str, tuple[int, int, float]]] = {}
    for f in figures:
        n = moments[f].n
        ranks: set[int] = set()
        wanted[f] = {}
        if n:
            for p in percentiles:
                lo, hi, g = quantile_ranks(n, p / 100.0)
                a, b = interval(n, p / 100.0, confidence)
                wanted[f][f"p{p:g}"] = (lo, hi, g)
                ranks |= {lo, hi} | {r for r in (a - 1, b - 1) if 0 <= r < n}
            orders[f].want(ranks)

    have_foot = "downrange" in figures and "crossrange" in figures and foot.n >= 3
    miss = OrderStatistics() if have_foot else None
    miss_n = 0
    mpi = foot.mean if have_foot else None
    first_miss_pass = True
    while any(not o.done for o in orders.values()) or (miss is not None and (first_miss_pass or not miss.done)):
        need = [f for f in figures if not orders[f].done]
        if miss is not None:
            need += ["downrange", "crossrange"]
        for t in wrap(part_batches(paths, sorted(set(need)))):
            for f in figures:
                if not orders[f].done:
                    orders[f].feed(t.column(f).to_numpy(zero_copy_only=False).astype(np.float64, copy=False))
            if miss is not None and mpi is not None:
                x = t.column("downrange").to_numpy(zero_copy_only=False).astype(np.float64, copy=False)
                y = t.column("crossrange").to_numpy(zero_copy_only=False).astype(np.float64, copy=False)
                ok = np.isfinite(x) & np.isfinite(y)
                r = np.hypot(x[ok] - mpi[0], y[ok] - mpi[1])
                if first_miss_pass:
                    miss.count(r)
                    miss_n += r.size
                else:
                    miss.feed(r)
        for f in figures:
            orders[f].settle()
        if miss is not None:
            if first_miss_pass:
                first_miss_pass = False
                miss_ranks = set()
                for p in (0.5, 0.9):
                    lo, hi, _ = quantile_ranks(miss_n, p)
                    a, b = interval(miss_n, p, confidence)
                    miss_ranks |= {lo, hi} | {r for r in (a - 1, b - 1) if 0 <= r < miss_n}
                miss.want(miss_ranks)
            else:
                miss.settle()

    def stat(o: OrderStatistics, n: int, p: float) -> tuple[float, float, float]:
        if not n:
            return math.nan, math.nan, math.nan
        lo, hi, g = quantile_ranks(n, p)
        a, b = interval(n, p, confidence)
        est = lerp(o.found[lo], o.found[hi], g)
        return est, o.found[a - 1] if a >= 1 else math.nan, o.found[b - 1] if b <= n else math.nan

    figs: dict[str, Any] = {}
    for f in figures:
        m = moments[f]
        figs[f] = {"n": m.n, "n_nan": m.nan, "mean": m.mean if m.n else math.nan, "std": m.std,
                   "min": m.lo if m.n else math.nan, "max": m.hi if m.n else math.nan,
                   "percentiles": {f"p{p:g}": stat(orders[f], m.n, p / 100.0) for p in percentiles}}
    footprint: dict[str, Any] = {"n": foot.n}
    if have_foot and miss is not None and mpi is not None:
        cov = foot.covariance
        footprint.update(mean_point=mpi.tolist(), bias=float(np.hypot(*mpi)),
                         ellipses=[ellipse(mpi, cov, p) for p in probabilities],
                         cep50=stat(miss, miss_n, 0.5), cep90=stat(miss, miss_n, 0.9))
    ins = {c: np.concatenate(v) if v else np.zeros(0) for c, v in sample_in.items()}
    outs = {c: np.concatenate(v) if v else np.zeros(0) for c, v in sample_out.items()}
    return {"runs": rows, "failed": failed, "failures": failures, "figures": figs, "footprint": footprint,
            "sensitivity": spearman(ins, outs) if ins else {}, "sensitivity_runs": taken}
