"""What a study is (:class:`StudyType`, the hooks the framework calls) and how one is found by name or import spec
(the registry)."""

from __future__ import annotations

import importlib
import importlib.util
import math
import pathlib
import re
import sys
import tomllib
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, Callable, ClassVar, Sequence

import numpy as np

from quatdyn.errors import InputError, QuatdynError, ResultFileError, ScenarioError
from quatdyn.studies.framework.results import (F64, Column, StudyResult, decimated, format_number, read_columns,
                                               read_scenario)


@dataclass(frozen=True)
class ViewOptions:
    """How views are drawn: animations (``video``: auto, gif, mp4, all or none), ``frames`` over a run, the
    attitude swing drawn ``exaggerate`` times larger, and ``log(message)`` for progress.

    >>> ViewOptions().video
    'auto'
    """

    video: str = "auto"
    frames: int = 150
    exaggerate: float = 1.0
    log: Callable[[str], Any] | None = None


@dataclass(frozen=True)
class Nominal:
    """A Monte Carlo study's nominal run: its figures of merit, what every run's figures are measured against
    (``context``: JSON-ready, kept in the study's manifest), how it stopped, and its result (nominal.parquet).

    >>> Nominal([1.0], None, "time", None).stopped_by
    'time'
    """

    figures: list[float]
    context: Any
    stopped_by: str
    result: Any


class StudyType(ABC):
    """The contract of a study (docs/architecture.md). A subclass names itself (``name``, ``verb``, ``title``),
    lists its result columns, and implements :meth:`load`, :meth:`resolved` and :meth:`run`; for Monte Carlo
    it lists and sets its numbers (:meth:`parameters`, :meth:`setters`, :meth:`apply`) and gives the figures of
    merit of a run (:meth:`figures`, :meth:`figures_of`). Everything else has a default it may override.

    >>> from quatdyn.studies import framework
    >>> st = framework.get("flight")
    >>> st.name, st.columns[0].name
    ('flight', 't')
    """

    #: the registry's key and what result files record as their study
    name: ClassVar[str]
    #: the command: ``quatdyn VERB SCENARIO`` (the name unless said)
    verb: ClassVar[str] = ""
    title: ClassVar[str] = ""
    #: one line for the command's help
    help: ClassVar[str] = ""
    columns: ClassVar[tuple[Column, ...]] = ()
    #: frames, sequences and units the results use, written into every result file
    conventions: ClassVar[dict[str, str]] = {}
    #: vector dispersion keys: key → its component keys' last segments (``attitude.rotation_error``: x, y, z)
    vectors: ClassVar[dict[str, tuple[str, ...]]] = {}
    #: the figures a Monte Carlo report shows first
    main_figures: ClassVar[tuple[str, ...]] = ()
    #: how :func:`load_study` found it (its name, MODULE:NAME or FILE.py:NAME): what a worker loads it by
    spec: str = ""

    # the scenario
    @abstractmethod
    def load(self, text: str) -> Any:
        """The scenario of ``text``, parsed and validated: a :class:`quatdyn.ScenarioError` names the key.

        >>> get("flight").load('[entry]\\naltitude = "100 km"').info()["entry_altitude"]
        100000.0
        """

    def load_file(self, path: str | pathlib.Path) -> Any:
        """The scenario in file ``path`` (errors name the file as well).

        >>> get("flight").load_file("examples/nesc/case02.toml").info()["rigid"]
        True
        """
        return read_scenario(path, self.load)

    def default_scenario(self) -> Any:
        """The scenario of the command without a scenario file (None: the command needs one).

        >>> get("flight").default_scenario() is None, get("reentry").default_scenario().text
        (True, '')
        """
        return None

    @abstractmethod
    def resolved(self, scenario: Any, case: str | None = None) -> str:
        """The scenario with every default written in, as the study's files record it.

        >>> "[entry]" in get("reentry").resolved(get("reentry").default_scenario())
        True
        """

    def text(self, scenario: Any) -> str:
        """The text the scenario was read from.

        >>> get("flight").text(get("flight").load("title = 'a'"))
        "title = 'a'"
        """
        return str(scenario.text)

    def cases(self, scenario: Any, requested: str | None = None, has_file: bool = True) -> list[str | None]:
        """The runs the command makes of a scenario (None: the scenario as it is).

        >>> get("flight").cases(get("flight").load("")), get("reentry").cases(get("reentry").load(""), "empty")
        ([None], ['empty'])
        """
        if requested is not None:
            raise InputError(f"the {self.name} study has no cases; leave out --case")
        return [None]

    def formats(self, scenario: Any) -> tuple[str, ...]:
        """The file formats of a run's time series when the command is not told.

        >>> get("flight").formats(get("flight").load(""))
        ('parquet', 'csv')
        """
        return ("parquet", "csv")

    def heading(self, scenario: Any) -> str:
        """The title of the command's summary table.

        >>> get("reentry").heading(get("reentry").default_scenario())
        're-entry cone study (seed 001)'
        """
        return self.title or self.name

    def case_name(self, scenario: Any, case: str | None) -> str:
        """A run's name: its case, or the scenario's own.

        >>> get("flight").case_name(get("flight").load(""), None)
        'warhead'
        """
        return case or self.name

    def progress_total(self, scenario: Any, case: str | None) -> tuple[float, str]:
        """(total, unit) of the progress a run reports through :meth:`run`'s callback.

        >>> get("flight").progress_total(get("flight").load('[stop]\\ntime = "100 s"'), None)
        (100.0, 's')
        """
        return 1.0, ""

    # the run
    @abstractmethod
    def run(self, scenario: Any, case: str | None = None,
            progress: Callable[[float, str], Any] | None = None) -> StudyResult:
        """One run; ``progress(done, shown)`` reports it (``done`` toward :meth:`progress_total`).

        >>> round(get("reentry").run(get("reentry").default_scenario(), "empty").summary["flight_time"], 3)
        58.231
        """

    def read_result(self, path: str | pathlib.Path) -> StudyResult:
        """A result file of this study read back.

        >>> import pathlib, tempfile
        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> res = st.run(st.load(open("examples/toy_study/tumbling.toml").read()))
        >>> with tempfile.TemporaryDirectory() as d:
        ...     back = st.read_result(res.to_parquet(pathlib.Path(d) / "t.parquet"))
        >>> back.study, bool((back["omega_y"] == res["omega_y"]).all())
        ('tumbling', True)
        """
        info, cols = read_columns(path, [c.name for c in self.columns])
        return StudyResult(self.name, info["case"], cols, info["units"], info["descriptions"], info["summary"],
                           info["summary_units"], info["scenario"], info["stopped_by"],
                           conventions=info["conventions"])

    def summary_rows(self, results: Sequence[StudyResult]) -> list[tuple[str, str, list[str]]]:
        """(label, unit, one cell per result) of the command's summary table: every summary value.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> res = st.run(st.load(open("examples/toy_study/tumbling.toml").read()))
        >>> st.summary_rows([res])[0]
        ('flip_time', 's', ['7.2500'])
        """
        keys = list(dict.fromkeys(k for r in results for k in r.summary))
        return [(k, results[0].summary_units.get(k, ""), [format_number(r.summary.get(k, math.nan)) for r in results])
                for k in keys]

    def views(self, results: Sequence[StudyResult], out: pathlib.Path, options: ViewOptions) -> list[pathlib.Path]:
        """Plots and report.html of ``results`` in ``out`` (the report last): each column against time, and the
        summary table.

        >>> import pathlib, tempfile
        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> res = st.run(st.load(open("examples/toy_study/tumbling.toml").read()))
        >>> with tempfile.TemporaryDirectory() as d:
        ...     names = [p.name for p in st.views([res], pathlib.Path(d), ViewOptions())]
        >>> names[0], names[-1]
        ('omega_x.png', 'report.html')
        """
        from quatdyn.views.page import time_series_report

        return time_series_report(results, out, self.title or self.name, options.log)

    # Monte Carlo
    def tables(self, scenario: Any) -> tuple[dict[str, Any], dict[str, Any]]:
        """The scenario file's ``[montecarlo]`` and ``[dispersion]`` tables.

        >>> sorted(get("flight").tables(get("flight").load(open("examples/montecarlo_warhead.toml").read()))[0])[:3]
        ['alpha_altitudes', 'correlation', 'history_interval']
        """
        doc = tomllib.loads(self.text(scenario))
        return dict(doc.get("montecarlo", {})), dict(doc.get("dispersion", {}))

    def locate(self, scenario: Any, key: str) -> tuple[int, int, int, int] | None:
        """(line, column, end line, end column) of ``key`` in the scenario's text, or None.

        >>> get("flight").locate(get("flight").load('[entry]\\nspeed = "7 km/s"'), "entry.speed")
        (2, 9, 2, 17)
        """
        return None

    def parameters(self, scenario: Any) -> list[tuple[str, str, float]]:
        """(key, SI unit or "", nominal SI value) of every number a dispersion may set.

        >>> [p for p in get("flight").parameters(get("flight").load("")) if p[0] == "entry.speed"]
        [('entry.speed', 'm/s', 7000.0)]
        """
        raise InputError(f"the {self.name} study has no Monte Carlo parameters")

    def setters(self, scenario: Any, keys: Sequence[str]) -> list[int]:
        """Each key resolved once to its setter.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.setters(st.load(""), ["body.ixx", "spin.x"])
        [0, 5]
        """
        known = {p[0]: i for i, p in enumerate(self.parameters(scenario))}
        for k in keys:
            if k not in known:
                raise ScenarioError(f"{k}: is not a number of the scenario", key=k,
                                    reason="is not a number of the scenario")
        return [known[k] for k in keys]

    def apply(self, scenario: Any, setters: Sequence[int], values: Sequence[float]) -> Any:
        """A copy of the scenario with ``values`` at ``setters`` (validated as a file is).

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> s = st.load(open("examples/toy_study/tumbling.toml").read())
        >>> st.apply(s, st.setters(s, ["spin.x"]), [0.02]).config.omega0_b
        (0.02, 2.0, 0.0)
        """
        raise InputError(f"the {self.name} study cannot set its numbers")

    def vector_setting(self, key: str, params: dict[str, tuple[str, float]]) -> str:
        """The key under which the scenario holds vector dispersion ``key``'s components (``key`` itself unless
        the study keeps it elsewhere for some scenarios).

        >>> get("flight").vector_setting("attitude.rotation_error", {}), get("flight").vector_setting("vehicle.cg_offset", {})
        ('initial.rotation_error', 'vehicle.cg_offset')
        """
        return key

    def scenario_with(self, scenario: Any, setters: Sequence[int], values: Sequence[float]) -> str:
        """The resolved scenario of one run, as text.

        >>> st = get("flight")
        >>> s = st.load("")
        >>> 'speed = "6500 m/s"' in st.scenario_with(s, st.setters(s, ["entry.speed"]), [6500.0])
        True
        """
        return self.resolved(self.apply(scenario, setters, values))

    def settings(self, table: dict[str, Any], refuse: Callable[[str, str], ScenarioError]) -> dict[str, Any]:
        """The study's own ``[montecarlo]`` settings (JSON-ready), read from ``table``.

        >>> get("flight").settings({"alpha_altitudes": ["30 km"]}, lambda key, reason: ScenarioError(reason))
        {'alpha_altitudes': [30000.0]}
        """
        return {}

    def setting_keys(self) -> frozenset[str]:
        """The ``[montecarlo]`` keys :meth:`settings` reads.

        >>> sorted(get("flight").setting_keys()), sorted(load_study("examples/toy_study/tumbling.py:STUDY").setting_keys())
        (['alpha_altitudes'], [])
        """
        return frozenset()

    def figures(self, settings: dict[str, Any]) -> list[Column]:
        """The figures of merit of one run, in order.

        >>> [c.name for c in get("flight").figures({"alpha_altitudes": []})][:3]
        ['impact_latitude', 'impact_longitude', 'impact_time']
        """
        return []

    def figures_of(self, result: StudyResult, context: Any, settings: dict[str, Any]) -> list[float]:
        """One run's figures of merit (:meth:`figures`' order), measured against the nominal's ``context``.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> res = st.run(st.load(open("examples/toy_study/tumbling.toml").read()))
        >>> st.figures_of(res, None, {})[0]
        7.25
        """
        return [float(result.summary.get(c.name, math.nan)) for c in self.figures(settings)]

    def nominal(self, scenario: Any, settings: dict[str, Any]) -> Nominal:
        """The nominal run of a Monte Carlo study.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.nominal(st.load(open("examples/toy_study/tumbling.toml").read()), {}).stopped_by
        'flipped'
        """
        res = self.run(scenario)
        return Nominal(self.figures_of(res, None, settings), None, res.stopped_by, res)

    def run_chunk(self, scenario: Any, setters: Sequence[int], values: F64, context: Any, settings: dict[str, Any],
                  keep: Sequence[float | None]) -> tuple[F64, list[tuple[bool, str]], list[Any]]:
        """Runs ``len(keep)`` runs, run i with ``values[i]``: (figures (n, m), per run (ok, how it stopped or
        why it failed), per run its time history to keep or None). A failed run is recorded, never raised.

        >>> import numpy as np
        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> s = st.load(open("examples/toy_study/tumbling.toml").read())
        >>> fig, status, hist = st.run_chunk(s, st.setters(s, ["spin.x"]), np.array([[0.02], [0.0]]), None, {}, [None, None])
        >>> status
        [(True, 'flipped'), (True, 'time')]
        """
        m = len(self.figures(settings))
        fig = np.full((len(keep), m), math.nan)
        status: list[tuple[bool, str]] = []
        hist: list[Any] = []
        for i, kp in enumerate(keep):
            try:
                res = self.run(self.apply(scenario, setters, values[i]))
                fig[i] = self.figures_of(res, context, settings)
                status.append((True, res.stopped_by))
                hist.append(decimated(res, kp) if kp is not None else None)
            except QuatdynError as e:
                status.append((False, str(e)))
                hist.append(None)
        return fig, status, hist

    def history_result(self, history: Any, run_id: int, scenario_text: str, stopped_by: str,
                       figures: dict[str, float], units: dict[str, str]) -> StudyResult:
        """A kept time history as a result file of this study (`quatdyn view` reads it).

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> res = st.run(st.load(""))
        >>> st.history_result(res, 3, "", "flipped", {"x": 1.0}, {"x": "m"}).case
        'run 3'
        """
        res: StudyResult = history
        res.case = f"run {run_id}"
        res.summary = {**res.summary, **figures}
        res.summary_units = {**res.summary_units, **units}
        return res



_REGISTRY: dict[str, StudyType] = {}
_BY_SPEC: dict[str, StudyType] = {}
_BUILTIN = {"flight": "quatdyn.studies.flight_study:FLIGHT", "reentry": "quatdyn.studies.flight_study:REENTRY",
            "navigation": "quatdyn.studies.navigation:NAVIGATION"}


def register(study: StudyType) -> StudyType:
    """Adds ``study`` to the registry (by its name), so the command line and ``view`` find it; returns it. A
    study registered by hand is loaded on a Dask worker by its name, so the worker must register it too (a
    plugin's entry point, or give the study as MODULE:NAME or FILE.py:NAME).

    >>> from quatdyn.studies import framework
    >>> framework.register(framework.get("flight")).name
    'flight'
    """
    _REGISTRY[study.name] = study
    if not study.spec:
        study.spec = study.name
    return study


def names() -> list[str]:
    """The registered studies: the built-in ones and those registered since (and installed plugins, entry point
    group ``quatdyn.studies``).

    >>> "reentry" in names()
    True
    """
    _plugins()
    return sorted(set(_BUILTIN) | set(_REGISTRY))


def _plugins() -> None:
    from importlib.metadata import entry_points

    for ep in entry_points(group="quatdyn.studies"):
        if ep.name not in _REGISTRY:
            try:
                register(ep.load())
            except Exception:  # a broken plugin does not break the command for the others
                continue


def get(name: str) -> StudyType:
    """The registered study ``name``.

    >>> get("reentry").title
    "seed 001's re-entry cone study"
    """
    if name not in _REGISTRY and name in _BUILTIN:
        load_study(_BUILTIN[name])
    if name not in _REGISTRY:
        _plugins()
    if name not in _REGISTRY:
        raise InputError(f"no study named {name!r}: the studies are {', '.join(names())} (or give "
                         "--study MODULE:NAME or FILE.py:NAME)", argument="study")
    return _REGISTRY[name]


def load_study(spec: str) -> StudyType:
    """The study a spec names: a registered name, ``package.module:NAME`` or ``path/to/file.py:NAME`` (the
    module is imported, NAME is a :class:`StudyType` instance or subclass); it is registered.

    >>> load_study("quatdyn.studies.flight_study:REENTRY").name
    'reentry'
    """
    if ":" not in spec:
        return get(spec)
    if spec in _BY_SPEC:
        return _BY_SPEC[spec]
    where, attr = spec.rsplit(":", 1)
    if where.endswith(".py"):
        path = pathlib.Path(where)
        if not path.is_file():
            raise InputError(f"no such study file: {where}", argument="study")
        mod_name = f"quatdyn_study_{re.sub(r'[^A-Za-z0-9_]', '_', path.stem)}"
        spec_ = importlib.util.spec_from_file_location(mod_name, path)
        if spec_ is None or spec_.loader is None:
            raise InputError(f"cannot import {where}", argument="study")
        module = importlib.util.module_from_spec(spec_)
        sys.modules[mod_name] = module
        spec_.loader.exec_module(module)
    else:
        try:
            module = importlib.import_module(where)
        except ImportError as e:
            raise InputError(f"cannot import study module {where!r}: {e}", argument="study") from None
    obj = getattr(module, attr, None)
    if isinstance(obj, type) and issubclass(obj, StudyType):
        obj = obj()
    if not isinstance(obj, StudyType):
        raise InputError(f"{spec} is not a study (a StudyType instance or subclass)", argument="study")
    if not obj.spec:
        obj.spec = spec
    register(obj)
    _BY_SPEC[spec] = obj
    return obj


def read_result(path: str | pathlib.Path, study: str | None = None) -> StudyResult:
    """A result file read back by the study that wrote it (its ``quatdyn.study`` metadata; files written before
    the framework are re-entry results), or by ``study`` when given.

    >>> import pathlib, tempfile
    >>> import quatdyn.reentry as reentry
    >>> with tempfile.TemporaryDirectory() as d:
    ...     back = read_result(reentry.run(case="window").to_parquet(pathlib.Path(d) / "w.parquet"))
    >>> type(back).__name__, back.case
    ('FlightResult', 'window')
    """
    from quatdyn._core.files import parquet_metadata

    if study is None:
        meta = parquet_metadata(path)
        study = meta.get("quatdyn.study") or ("flight" if meta.get("quatdyn.kind", "reentry") == "reentry"
                                              else None)
        if study is None:
            raise ResultFileError(f"{path} is a quatdyn {meta.get('quatdyn.kind')} result, not a study's",
                                  path=str(path))
    return load_study(study).read_result(path)
