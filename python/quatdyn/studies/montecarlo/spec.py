"""The Monte Carlo spec: ``[montecarlo]`` and ``[dispersion.NAME]`` tables of a scenario, validated in full before
anything runs, and the map from run ids to dispersed inputs.

Run i's inputs are a function of (seed, i, spec) only. Each dispersion consumes a fixed number of unit uniforms;
the uniforms of run i come from ``SeedSequence(seed, spawn_key=(0, i))`` ("random"), from one scrambled Sobol'
sequence fast-forwarded to i ("sobol"), or from one random permutation per dimension over the whole study plus
run i's own jitter ("lhs", McKay, Beckman & Conover 1979). Uniforms become values by each distribution's inverse
CDF; correlated scalars go through a Gaussian copula (z = Φ⁻¹(u), z' = L z with L Lᵀ = R, u' = Φ(z')).
Everything here is SI (angles in rad); the TOML gives units as the scenario does.
"""

from __future__ import annotations

import difflib
import functools
import hashlib
import json
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from quatdyn import _quatdyn as _k
from quatdyn._core.extras import needs
from quatdyn.errors import ScenarioError
from quatdyn.studies import framework
from quatdyn.studies.montecarlo.distributions import (SCALAR, BinghamError, Cone, Distribution, Table, VectorNormal,
                                                      correlation)

if TYPE_CHECKING:
    from quatdyn.studies.framework import StudyType

F64 = NDArray[np.float64]

DISTRIBUTIONS = ("normal", "uniform", "triangular", "lognormal", "choice")
SAMPLING = ("random", "lhs", "sobol")
DEFAULT_CHUNK = 32


@functools.lru_cache(maxsize=64)
def _lhs_permutation(seed: int, col: int, runs: int) -> NDArray[np.int64]:
    """The Latin hypercube's strata order of one sampled column, the same for every chunk: made once per worker
    process (a chunk used to redraw it, O(runs) for each of its few runs)."""
    perm = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(1, col))).permutation(runs)
    perm.setflags(write=False)  # shared by every chunk through the cache
    return perm


def balanced_chunk(runs: int, workers: int, per_task: float = 0.2) -> int:
    """The chunk a new study takes when none is given, once the cluster's ``workers`` (threads) are known: the
    size up to :data:`DEFAULT_CHUNK` that finishes soonest — the last round of tasks full, and ``per_task`` runs'
    worth of overhead per task (about 10 ms against a 45 ms warhead run) — among those leaving every worker at
    least 8 tasks to balance uneven runs over. 200 runs on 2 workers: 20 tasks of 10 (25 of 8 left one worker the
    last task alone).

    >>> balanced_chunk(200, 2), balanced_chunk(600, 2), balanced_chunk(10_000, 2), balanced_chunk(5, 4)
    (10, 30, 25, 1)
    """
    workers = max(1, workers)
    top = max(1, min(DEFAULT_CHUNK, runs // (8 * workers) or 1))

    def finish(c: int) -> tuple[float, int]:
        tasks = -(-runs // c)
        return -(-tasks // workers) * c + per_task * tasks / workers, -c

    return min(range(1, top + 1), key=finish)


def default_chunk(runs: int) -> int:
    """32 runs per task (≈ 2 s of warhead runs: Dask's per-task cost of a few ms is then < 0.5 %), fewer for small
    studies so that there are about 64 tasks to balance over the workers, but never below 8 runs."""
    return min(DEFAULT_CHUNK, max(8, -(-runs // 64)))
#: the limits of a study's size: run ids exact in float64 (2^53), scipy's 30-bit Sobol' sequence, the LHS
#: permutations held per dispersed value (80 MB each at the limit), kept histories (a file each)
MAX_RUNS = 2**53
MAX_SOBOL_RUNS = 2**30
MAX_LHS_RUNS = 10**7
MAX_KEPT = 100_000
_MC_KEYS = {"runs", "seed", "sampling", "chunk", "keep_histories", "history_interval",
            "correlation", "confidence"}


class SpecError(ScenarioError):
    """An invalid Monte Carlo spec (raised before any run); a :class:`quatdyn.ScenarioError`.

    Examples
    --------
    >>> import quatdyn.montecarlo as mc
    >>> bad = '[montecarlo]\\nruns = 10\\n[dispersion.speed]\\nkey = "entry.speed"\\ndistribution = "normal"\\n'
    >>> try:
    ...     mc.load(bad)
    ... except mc.SpecError as e:
    ...     print(e.key)
    dispersion.speed
    """


@dataclass(frozen=True)
class Dispersion:
    """One dispersed input: its scenario keys (one, or the components of a vector), its distribution (``law``, a
    :mod:`quatdyn.studies.montecarlo.distributions` class with typed SI parameters) and the setters of its keys. ``columns`` names its
    columns in the runs table.

    Examples
    --------
    >>> import quatdyn.montecarlo as mc
    >>> study = mc.load(open("examples/montecarlo_warhead.toml").read(), runs=100)
    >>> d = study.dispersions[0]
    >>> d.name, d.key, d.distribution, d.columns, type(d.law).__name__
    ('flight_path_angle', 'entry.flight_path_angle', 'normal', ('flight_path_angle',), 'Normal')
    """

    name: str
    key: str
    unit: str
    law: Distribution
    nominal: tuple[float, ...]
    keys: tuple[str, ...]
    columns: tuple[str, ...]

    @property
    def distribution(self) -> str:
        """The distribution's name as the file gives it."""
        return self.law.name

    @property
    def params(self) -> dict[str, Any]:
        """The distribution's parameters in SI, as the manifest records them."""
        return self.law.params()

    @property
    def n_uniforms(self) -> int:
        """How many unit uniforms one run of this dispersion consumes (2 for a cone, 1 per key otherwise)."""
        return self.law.n_uniforms(len(self.keys))

    def values(self, u: F64) -> F64:
        """(n, n_uniforms) uniforms in (0, 1) → (n, len(keys)) SI values.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.montecarlo as mc
        >>> study = mc.load(open("examples/montecarlo_warhead.toml").read(), runs=100)
        >>> speed = next(d for d in study.dispersions if d.name == "speed")            # normal, σ = 10 m/s
        >>> np.round(speed.values(np.array([[0.5], [0.8413447460685429]])) - speed.nominal, 6)   # the median and +1σ
        array([[ 0.],
               [10.]])
        """
        return self.law.values(u)

    def describe(self) -> dict[str, Any]:
        """JSON-ready description (written into the runs table's metadata).

        Examples
        --------
        >>> import quatdyn.montecarlo as mc
        >>> study = mc.load(open("examples/montecarlo_warhead.toml").read(), runs=100)
        >>> sorted(study.dispersions[0].describe())
        ['columns', 'distribution', 'key', 'nominal', 'params', 'unit']
        """
        return {"key": self.key, "unit": self.unit, "distribution": self.distribution,
                "nominal": list(self.nominal), "params": jsonable(self.params), "columns": list(self.columns)}


def jsonable(v: Any) -> Any:
    """``v`` with numpy scalars and arrays as Python numbers and lists, NaN and infinities as None (JSON null)."""
    if isinstance(v, dict):
        return {str(k): jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [jsonable(x) for x in v]
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    return v


@dataclass(frozen=True)
class Study:
    """A validated Monte Carlo study: the scenario (TOML text), its dispersions and the run settings.

    Examples
    --------
    >>> import quatdyn.montecarlo as mc
    >>> study = mc.load(open("examples/montecarlo_warhead.toml").read(), runs=100, seed=7, chunk=10)
    >>> study.runs, study.seed, study.n_chunks, study.sampling
    (100, 7, 10, 'random')
    """

    scenario: str
    resolved: str
    runs: int
    seed: int
    sampling: str
    chunk: int
    dispersions: tuple[Dispersion, ...]
    correlation_names: tuple[str, ...] = ()
    correlation: tuple[tuple[float, ...], ...] = ()
    keep_ids: tuple[int, ...] = ()
    history_interval: float = 0.05
    confidence: float = 0.95
    #: whether ``chunk`` was asked for (file or argument) rather than defaulted; a resume keeps the study's own
    chunk_given: bool = False
    #: each key's setter in the resolved scenario (:attr:`keys` order), resolved once at load
    setters: tuple[int, ...] = ()
    #: the study type the runs are of (:mod:`quatdyn.studies.framework`), by its registry name or import spec
    study: str = "flight"
    #: the study type's own ``[montecarlo]`` settings (the flight study's ``alpha_altitudes``), JSON-ready
    settings: dict[str, Any] = field(default_factory=dict)
    _chol: Any = field(default=None, compare=False, repr=False)
    _core: Any = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self._core is None:
            object.__setattr__(self, "_core", self.study_type.load(self.scenario))

    @property
    def study_type(self) -> "StudyType":
        """The :class:`~quatdyn.studies.framework.StudyType` whose runs these are."""
        return framework.load_study(self.study)

    @property
    def core(self) -> Any:
        """The scenario as its study type parsed it, once (the flight study's: in Rust, resolved there once); it
        pickles as its text."""
        return self._core

    @property
    def alpha_altitudes(self) -> tuple[float, ...]:
        """The flight study's α_t-envelope altitudes (m); () for other studies."""
        return tuple(self.settings.get("alpha_altitudes", ()))

    @property
    def keys(self) -> list[str]:
        """The scenario keys the dispersions set, in order (a vector dispersion contributes one per component)."""
        return [k for d in self.dispersions for k in d.keys]

    @property
    def columns(self) -> list[str]:
        """The names of the dispersed inputs' columns in the runs table, in order."""
        return [c for d in self.dispersions for c in d.columns]

    @property
    def n_chunks(self) -> int:
        """The number of Dask tasks (chunks of ``chunk`` runs) the study is split into."""
        return -(-self.runs // self.chunk)

    def chunk_range(self, c: int) -> tuple[int, int]:
        """The run ids ``[start, stop)`` of chunk ``c``.

        Examples
        --------
        >>> import quatdyn.montecarlo as mc
        >>> study = mc.load(open("examples/montecarlo_warhead.toml").read(), runs=25, chunk=10)
        >>> [study.chunk_range(c) for c in range(study.n_chunks)]
        [(0, 10), (10, 20), (20, 25)]
        """
        return c * self.chunk, min(self.runs, (c + 1) * self.chunk)

    def describe(self) -> dict[str, Any]:
        """Everything that decides the results, JSON-ready (its hash identifies the study). Not the chunking:
        results do not depend on it.

        Examples
        --------
        >>> import quatdyn.montecarlo as mc
        >>> text = open("examples/montecarlo_warhead.toml").read()
        >>> a, b = mc.load(text, runs=50, chunk=5), mc.load(text, runs=50, chunk=25)
        >>> a.describe() == b.describe(), a.spec_hash == b.spec_hash        # chunking does not change the results
        (True, True)
        """
        return {"runs": self.runs, "seed": self.seed, "sampling": self.sampling,
                "dispersions": {d.name: d.describe() for d in self.dispersions},
                "correlation": {"names": list(self.correlation_names), "matrix": [list(r) for r in self.correlation]},
                "keep_ids": list(self.keep_ids), "history_interval": self.history_interval,
                **jsonable(self.settings), "scenario": self.resolved,
                **({} if self.study == "flight" else {"study": self.study})}

    @property
    def spec_hash(self) -> str:
        """SHA-256 of :meth:`describe`: the same hash, the same results."""
        text = json.dumps(self.describe(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    # ---- sampling ----
    def uniforms(self, start: int, stop: int) -> F64:
        """(stop − start, D) unit uniforms of runs start … stop − 1; D = Σ n_uniforms.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.montecarlo as mc
        >>> study = mc.load(open("examples/montecarlo_warhead.toml").read(), runs=100)
        >>> u = study.uniforms(10, 20)
        >>> u.shape[0], bool(((u > 0) & (u < 1)).all()), bool(np.array_equal(u[:5], study.uniforms(10, 15)))
        (10, True, True)
        """
        dim = sum(d.n_uniforms for d in self.dispersions)
        n = stop - start
        if self.sampling == "sobol":
            import warnings

            with needs("montecarlo", "Monte Carlo sampling"):
                from scipy.stats import qmc  # type: ignore[import-untyped]

            sob = qmc.Sobol(d=max(dim, 1), scramble=True, rng=np.random.default_rng(
                np.random.SeedSequence(self.seed, spawn_key=(2,))))
            if start:
                sob.fast_forward(start)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)  # the balance warning for n not a power of two
                u = sob.random(n)[:, :dim]
        else:
            if self.seed < 2**64:
                # numpy's SeedSequence and PCG64, natively (quatdyn_sim::sampling): no generator object per run
                u = _k.montecarlo_uniforms(self.seed, start, stop, dim)
            else:
                u = np.empty((n, dim))
                for j, i in enumerate(range(start, stop)):
                    u[j] = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(0, i))).random(dim)
            if self.sampling == "lhs":
                for col in range(dim):
                    u[:, col] = (_lhs_permutation(self.seed, col, self.runs)[start:stop] + u[:, col]) / self.runs
        # keep strictly inside (0, 1): the inverse CDFs are infinite at the ends
        return np.clip(u, 1e-300, 1.0 - 2.0 ** -53)

    def inputs(self, start: int, stop: int) -> F64:
        """(n, len(columns)) SI inputs of runs start … stop − 1.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.montecarlo as mc
        >>> study = mc.load(open("examples/montecarlo_warhead.toml").read(), runs=4000, seed=1)
        >>> x = study.inputs(0, 4000)
        >>> j = study.columns.index("speed")
        >>> x.shape[1] == len(study.columns), bool(abs(x[:, j].std() - 10.0) < 0.5)       # σ = 10 m/s
        (True, True)
        """
        with needs("montecarlo", "Monte Carlo sampling"):
            from scipy import stats  # type: ignore[import-untyped]

        u = self.uniforms(start, stop)
        if self.correlation_names:
            first = {}
            j = 0
            for d in self.dispersions:
                first[d.name] = j
                j += d.n_uniforms
            cols = [first[n] for n in self.correlation_names]
            z = stats.norm.ppf(u[:, cols]) @ np.asarray(self._chol).T
            u[:, cols] = np.clip(stats.norm.cdf(z), 1e-300, 1.0 - 2.0 ** -53)
        out, j = [], 0
        for d in self.dispersions:
            out.append(d.values(u[:, j:j + d.n_uniforms]).reshape(stop - start, len(d.keys)))
            j += d.n_uniforms
        return np.hstack(out) if out else np.empty((stop - start, 0))


def _suggest(key: str, known: list[str]) -> str:
    near = difflib.get_close_matches(key, known, n=1, cutoff=0.5)
    return f"; did you mean `{near[0]}`?" if near else ""


class _Refuser:
    """Builds the :class:`SpecError` of a key of the study file: "key: reason", with the key's line and column."""

    def __init__(self, kind: "StudyType", scenario: Any) -> None:
        self.kind, self.scenario = kind, scenario

    def __call__(self, key: str, reason: str) -> "SpecError":
        at = self.kind.locate(self.scenario, key) if key else None
        line, column, end_line, end_column = at if at else (None, None, None, None)
        return SpecError(f"{key}: {reason}" if key else reason, key=key or None, line=line, column=column,
                         end_line=end_line, end_column=end_column, reason=reason)


def _scalar_dispersion(name: str, t: dict[str, Any], key: str, unit: str, nominal: float,
                       refuse: _Refuser) -> Dispersion:
    where = f"dispersion.{name}"
    dist = t.get("distribution")
    if dist is None:
        raise refuse(where, f"missing `distribution`; expected one of {', '.join(DISTRIBUTIONS)}")
    if dist not in SCALAR:
        raise refuse(f"{where}.distribution", f"{dist!r}: expected one of {', '.join(DISTRIBUTIONS)}")
    law = SCALAR[dist]
    extra = set(t) - law.entries - {"key", "distribution"}
    if extra:
        raise refuse(where, f"{', '.join(sorted(extra))} not used by a {dist} distribution "
                            f"(it takes {', '.join(sorted(law.entries))})")
    d = law.read(Table(where, t, unit, nominal, refuse))
    return Dispersion(name, key, unit, d, (nominal,), (key,), (name,))


def _vector_dispersion(name: str, t: dict[str, Any], key: str, params: dict[str, tuple[str, float]],
                       refuse: _Refuser) -> Dispersion:
    where = f"dispersion.{name}"
    kind = refuse.kind
    comps = kind.vectors[key]
    setting = kind.vector_setting(key, params)
    keys = tuple(f"{setting}.{c}" for c in comps)
    unit = params[keys[0]][0]
    nominal = tuple(params[k][1] for k in keys)
    dist = t.get("distribution")
    cols = tuple(f"{name}_{c}" for c in comps)
    laws: dict[str, Any] = {"normal": VectorNormal, "cone": Cone, "bingham": BinghamError}
    allowed = tuple(laws) if key == "attitude.rotation_error" else ("normal",)
    if dist not in allowed:
        raise refuse(f"{where}.distribution", f"{dist!r}: `{key}` takes {' or '.join(allowed)}")
    law = laws[str(dist)]
    extra = set(t) - {"key", "distribution"} - law.entries
    if extra:
        raise refuse(where, f"{', '.join(sorted(extra))} not used by a {dist} {key} dispersion")
    tab = Table(where, t, unit, 0.0, refuse)
    if dist == "cone":
        if any(nominal):
            raise refuse(where, f"a cone dispersion needs a zero nominal {key}")
        th = tab.quantity("half_angle", t["half_angle"]) if "half_angle" in t else None
        if th is None or not 0 < th <= math.pi:
            raise refuse(where, "a cone needs `half_angle` in (0, 180] deg")
        return Dispersion(name, key, unit, Cone(th), nominal, keys, cols)
    if dist == "bingham" and any(nominal):
        raise refuse(where, f"a bingham dispersion needs a zero nominal {key}")
    if "sigma" not in t:
        raise refuse(where, f"a normal {key} dispersion needs `sigma` (one value or one per axis)")
    raw = t["sigma"] if isinstance(t["sigma"], list) else [t["sigma"]] * len(comps)
    if len(raw) != len(comps):
        raise refuse(f"{where}.sigma", f"one value or {len(comps)} ({', '.join(comps)})")
    sig = tuple(tab.quantity("sigma", x) for x in raw)
    if any(not x > 0 for x in sig):
        raise refuse(f"{where}.sigma", "must be > 0")
    mean = nominal
    if "mean" in t:
        if not isinstance(t["mean"], list) or len(t["mean"]) != len(comps):
            raise refuse(f"{where}.mean", f"{len(comps)} values ({', '.join(comps)})")
        mean = tuple(tab.quantity("mean", x) for x in t["mean"])
    if dist == "bingham":
        return Dispersion(name, key, unit, BinghamError(sig), nominal, keys, cols)
    corr = None
    if "correlation" in t:
        corr = correlation(t["correlation"], len(comps), lambda r: refuse(f"{where}.correlation", r))
    return Dispersion(name, key, unit, VectorNormal(mean, sig, corr), nominal, keys, cols)


def _int(v: Any, where: str, low: int, refuse: _Refuser) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise refuse(where, f"{v!r}: expected an integer")
    if v < low:
        raise refuse(where, f"must be >= {low}, got {v}")
    return v


def load(scenario_text: str, runs: int | None = None, seed: int | None = None, chunk: int | None = None,
         sampling: str | None = None, study: str = "flight") -> Study:
    """Parses and validates a study of study type ``study`` (a registered name or import spec, default the flight
    study); every error is a :class:`SpecError` naming the key (and its line).

    The file is read once, by the study type (the flight study's in Rust) with the scenario; its ``[montecarlo]``
    and ``[dispersion.NAME]`` tables come from that reading, and each dispersed key resolves here to its setter.

    Examples
    --------
    >>> import quatdyn.montecarlo as mc
    >>> study = mc.load(open("examples/montecarlo_warhead.toml").read(), runs=100, seed=1)
    >>> study.runs, len(study.dispersions)
    (100, 12)
    """
    kind = framework.load_study(study)
    core = kind.load(scenario_text)  # the scenario itself first, errors naming key and line
    refuse = _Refuser(kind, core)
    resolved = kind.resolved(core)
    mc, disp = kind.tables(core)
    mc_keys = _MC_KEYS | kind.setting_keys()
    unknown = set(mc) - mc_keys
    if unknown:
        u = sorted(unknown)[0]
        raise refuse(f"montecarlo.{u}", f"is not a Monte Carlo setting{_suggest(u, sorted(mc_keys))}")
    runs = _int(runs if runs is not None else mc.get("runs", 100), "montecarlo.runs", 1, refuse)
    seed = _int(seed if seed is not None else mc.get("seed", 0), "montecarlo.seed", 0, refuse)
    sampling = sampling or mc.get("sampling", "random")
    if sampling not in SAMPLING:
        raise refuse("montecarlo.sampling", f"{sampling!r}: expected one of {', '.join(SAMPLING)}")
    if runs > MAX_RUNS:
        raise refuse("montecarlo.runs", f"{runs} is more than any run id can hold: at most {MAX_RUNS} (2^53, the "
                                        "run ids exact in the float64 and int64 columns of the runs table)")
    if sampling == "sobol" and runs > MAX_SOBOL_RUNS:
        raise refuse("montecarlo.runs", f"{runs}: Sobol' sampling gives at most {MAX_SOBOL_RUNS} points (2^30, "
                                        "scipy's 30-bit sequence); use random sampling for more")
    if sampling == "lhs" and runs > MAX_LHS_RUNS:
        raise refuse("montecarlo.runs", f"{runs}: Latin hypercube sampling holds a permutation of every run per "
                                        f"dispersed value, so at most {MAX_LHS_RUNS} runs; use random or sobol "
                                        "for more")
    chunk_given = chunk is not None or "chunk" in mc
    chunk = _int(chunk if chunk is not None else mc.get("chunk", default_chunk(runs)), "montecarlo.chunk", 1,
                 refuse)
    conf = mc.get("confidence", 0.95)
    if isinstance(conf, bool) or not isinstance(conf, (int, float)) or not 0 < conf < 1:
        raise refuse("montecarlo.confidence", f"{conf!r}: expected a number in (0, 1)")
    settings = kind.settings(mc, refuse)
    interval = Table("montecarlo", mc, "s", 0.0, refuse).quantity("history_interval",
                                                                 mc.get("history_interval", "0.05 s"))
    if not interval > 0:
        raise refuse("montecarlo.history_interval", "must be > 0")
    keep = mc.get("keep_histories", 0)
    bad_keep = "a count of runs (the first N), a list of run ids, or { count = N, runs = [ids] }"
    if isinstance(keep, dict):
        if set(keep) - {"count", "runs"}:
            raise refuse("montecarlo.keep_histories", bad_keep)
        count, listed = keep.get("count", 0), keep.get("runs", [])
    elif isinstance(keep, list):
        count, listed = 0, keep
    else:
        count, listed = keep, []
    if not isinstance(listed, list):
        raise refuse("montecarlo.keep_histories", bad_keep)
    count = _int(count, "montecarlo.keep_histories", 0, refuse)
    if min(count, runs) + len(listed) > MAX_KEPT:
        raise refuse("montecarlo.keep_histories", f"at most {MAX_KEPT} kept histories (each is a file of its own)")
    ids = set(range(min(count, runs)))
    for i in listed:
        if isinstance(i, bool) or not isinstance(i, int) or not 0 <= i < runs:
            raise refuse("montecarlo.keep_histories", f"run id {i!r} is not an integer in 0 … {runs - 1}")
        ids.add(i)

    params = {k: (u, v) for k, u, v in kind.parameters(core)}
    known = sorted(set(params) | set(kind.vectors))
    ds: list[Dispersion] = []
    used: dict[str, str] = {}
    reserved = {"run_id", "status", "stopped_by", "message"} | {f.name for f in kind.figures(settings)}
    for name, t in disp.items():
        where = f"dispersion.{name}"
        if not isinstance(t, dict):
            raise refuse(where, "must be a table with `key` and `distribution`")
        if not name.isidentifier():
            raise refuse(where, "the name must be a plain identifier (letters, digits, _)")
        key = t.get("key")
        if not isinstance(key, str):
            raise refuse(where, "needs `key` = a scenario key such as \"entry.flight_path_angle\"")
        if key not in known:
            raise refuse(f"{where}.key", f"\"{key}\" is not a numeric scenario key{_suggest(key, known)}")
        if key in kind.vectors:
            d = _vector_dispersion(name, t, key, params, refuse)
        else:
            unit, nominal = params[key]
            d = _scalar_dispersion(name, t, key, unit, nominal, refuse)
        for col in d.columns:
            if col in reserved:
                raise refuse(where, f"the name gives a column `{col}` that the runs table already has (a figure "
                                    "of merit or run_id/status/stopped_by/message); rename the dispersion")
        for k in d.keys:
            if k in used:
                raise refuse(where, f"`{k}` is already dispersed by dispersion.{used[k]}")
            used[k] = name
        ds.append(d)

    corr_names: tuple[str, ...] = ()
    corr: tuple[tuple[float, ...], ...] = ()
    chol = None
    if "correlation" in mc:
        where = "montecarlo.correlation"
        c = mc["correlation"]
        if not isinstance(c, dict) or set(c) != {"names", "matrix"}:
            raise refuse(where, "needs exactly `names` (dispersions) and `matrix` (rows)")
        names, mat = c["names"], c["matrix"]
        by = {d.name: d for d in ds}
        if not isinstance(names, list) or len(set(names)) != len(names) or len(names) < 2:
            raise refuse(f"{where}.names", "two or more distinct dispersion names")
        for n in names:
            if n not in by:
                raise refuse(f"{where}.names", f"no dispersion named {n!r}{_suggest(str(n), list(by))}")
            if len(by[n].keys) != 1:
                raise refuse(f"{where}.names", f"{n!r} is a vector dispersion; correlate scalars")
        try:
            r = np.array(mat, dtype=np.float64)
        except (TypeError, ValueError):
            raise refuse(f"{where}.matrix", "must be a square table of numbers") from None
        size = len(names)
        if r.shape != (size, size):
            raise refuse(f"{where}.matrix", f"must be {size}×{size} (one row per name), got shape {r.shape}")
        if not np.all(np.isfinite(r)) or not np.allclose(r, r.T, atol=1e-12, rtol=0):
            raise refuse(f"{where}.matrix", "must be finite and symmetric")
        if not np.allclose(np.diag(r), 1.0, atol=1e-12, rtol=0) or np.any(np.abs(r) > 1):
            raise refuse(f"{where}.matrix", "needs ones on the diagonal and |ρ| <= 1")
        try:
            chol = np.linalg.cholesky(r)
        except np.linalg.LinAlgError:
            w = np.linalg.eigvalsh(r).min()
            raise refuse(f"{where}.matrix", f"is not positive definite (smallest eigenvalue {w:.3g}): not a valid "
                                            "correlation matrix") from None
        order = {d.name: i for i, d in enumerate(ds)}
        perm = sorted(range(size), key=lambda i: order[names[i]])  # canonical order: that of the dispersions
        corr_names = tuple(names[i] for i in perm)
        corr = tuple(tuple(float(r[i, j]) for j in perm) for i in perm)
        chol = np.linalg.cholesky(np.array(corr))
    keys = [k for d in ds for k in d.keys]
    setters = tuple(kind.setters(core, keys))
    return Study(scenario=scenario_text, resolved=resolved, runs=runs, seed=seed, sampling=sampling, chunk=chunk,
                 chunk_given=chunk_given, dispersions=tuple(ds), correlation_names=corr_names, correlation=corr,
                 keep_ids=tuple(sorted(ids)), history_interval=interval, study=study, settings=settings,
                 confidence=float(conf), setters=setters, _chol=chol, _core=core)
