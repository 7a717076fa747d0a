"""The study framework: what a study is, and the machinery every study runs on (docs/architecture.md).

A study is a :class:`StudyType`: a scenario schema (:meth:`~StudyType.load`, errors as
:class:`quatdyn.ScenarioError` naming key and line), a run (:meth:`~StudyType.run`), the columns of its result
with units and descriptions (its interface control document, :data:`~StudyType.columns`), a summary, the figures
of merit of one run for Monte Carlo, and its views (plots and a report section). Given one, the framework gives it
the command line (``quatdyn run --study NAME SCENARIO``, its own verb, ``--show-scenario``, ``--report``), Monte
Carlo on Dask (``quatdyn montecarlo``: sampling, chunks, resume, streamed statistics, report), result files that
carry their ICD (:class:`StudyResult`: Parquet and CSV with units, descriptions, conventions and the resolved
scenario) and ``quatdyn view``.

A study in Python whose scenario is a TOML table of numbers subclasses :class:`TableStudy`: it names its
columns and figures, reads its configuration from the table, and runs it; listing, setting and dispersing its
numbers come with the base. ``examples/toy_study`` is one, run by ``quatdyn`` with no change here.

Examples
--------
>>> from quatdyn.studies import framework
>>> {"flight", "reentry"} <= set(framework.names())      # the built-in studies
True
>>> framework.get("reentry").verb, framework.get("flight").verb
('reentry', 'fly')
"""

from __future__ import annotations

import datetime
import html
import importlib
import importlib.util
import json
import math
import pathlib
import re
import sys
import tomllib
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, Callable, ClassVar, Iterable, Sequence

import numpy as np
from numpy.typing import NDArray

from quatdyn._core.extras import needs
from quatdyn._core.tables import frame, html_num, html_table
from quatdyn.errors import InputError, QuatdynError, ResultFileError, ScenarioError

__all__ = ["Column", "Nominal", "StudyResult", "StudyType", "TableStudy", "ViewOptions", "get", "load_study",
           "names", "read_result", "register"]

F64 = NDArray[np.float64]


@dataclass(frozen=True)
class Column:
    """One column of a study's results, or one figure of merit: name, SI unit ("" when dimensionless) and what it
    is, as result files and reports give it.

    >>> Column("t", "s", "time since the start").unit
    's'
    """

    name: str
    unit: str
    description: str


def _json_num(v: float) -> float | None:
    return None if not math.isfinite(v) else float(v)


def file_stem(name: str) -> str:
    """A case name as a file-name stem: each run of characters other than letters, digits, underscores, dots and
    hyphens replaced by one underscore, dots and underscores stripped from the ends ("result" if nothing is left).

    >>> file_stem("warhead, 2° hotter")
    'warhead_2_hotter'
    """
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "vehicle"


@dataclass
class StudyResult:
    """One run of a study: the time series (``columns[name]``, ``units[name]``, ``descriptions[name]``), the
    summary (SI values and units), the resolved scenario and why the run stopped; ``study`` names its
    :class:`StudyType`, which reads the files back.

    Examples
    --------
    >>> import numpy as np
    >>> r = StudyResult("toy", "a", {"t": np.array([0.0, 1.0])}, {"t": "s"}, {"t": "time"}, {"peak": 2.0},
    ...                 {"peak": "m"}, "", "time")
    >>> len(r), r["t"][-1], r.stop_description
    (2, np.float64(1.0), 'time')
    """

    study: str
    case: str
    columns: dict[str, F64]
    units: dict[str, str]
    descriptions: dict[str, str]
    summary: dict[str, float]
    summary_units: dict[str, str]
    scenario: str
    stopped_by: str
    metadata: dict[str, str] = field(default_factory=dict)
    conventions: dict[str, str] = field(default_factory=dict)

    def __getitem__(self, name: str) -> F64:
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns are {', '.join(self.columns)}") from None

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def to_pandas(self) -> Any:
        """The time series as a pandas DataFrame, units in ``.attrs['units']``, descriptions in
        ``.attrs['descriptions']``. Needs pandas (``pip install 'quatdyn[pandas]'``).

        >>> from quatdyn import reentry as rt
        >>> df = rt.run(case="empty").to_pandas()
        >>> df.attrs["units"]["altitude"], round(df["altitude"].iloc[0])
        ('m', 120000)
        """
        return frame([(n, v, self.units[n], None) for n, v in self.columns.items()],
                     f"{type(self).__name__}.to_pandas", descriptions=dict(self.descriptions), case=self.case)

    def summary_frame(self) -> Any:
        """The summary as a one-row pandas DataFrame indexed by the case, SI values, units in ``.attrs['units']``.

        >>> from quatdyn import reentry as rt
        >>> s = rt.run(case="empty").summary_frame()
        >>> s.index[0], s.attrs["units"]["peak_axial_load"]
        ('empty', 'g')
        """
        with needs("pandas", f"{type(self).__name__}.summary_frame"):
            import pandas as pd  # type: ignore[import-untyped]
        df = pd.DataFrame([dict(self.summary)], index=pd.Index([self.case], name="case"))
        df.attrs["units"] = dict(self.summary_units)
        return df

    def _repr_html_(self) -> str:
        """Jupyter's view: the case, how it ended, and the summary table (value and unit per row)."""
        t = self.columns.get("t")
        span = f" over {html_num(float(t[-1]))} s" if t is not None and len(t) else ""
        head = (f"<b>{type(self).__name__}</b> {html.escape(self.case)}: {len(self)} samples{span}, ended by "
                f"{html.escape(self.stop_description)}")
        rows = [(k, v, self.summary_units.get(k, "")) for k, v in self.summary.items()]
        return html_table(head, rows, ("summary", "value", "unit"))

    @property
    def stop_description(self) -> str:
        """Why the run ended, in words."""
        return self.stopped_by

    def file_metadata(self) -> dict[str, str]:
        """Metadata written into Parquet and CSV files: the study, units and descriptions per column, the
        conventions, the summary and the resolved scenario.

        >>> from quatdyn import reentry as rt
        >>> sorted(rt.run(case="empty").file_metadata())[:3]
        ['quatdyn.case', 'quatdyn.conventions', 'quatdyn.created']
        """
        meta = {
            "quatdyn.study": self.study,
            "quatdyn.case": self.case,
            "quatdyn.stopped_by": self.stopped_by,
            "quatdyn.conventions": json.dumps(self.conventions),
            "quatdyn.units": json.dumps(self.units),
            "quatdyn.descriptions": json.dumps(self.descriptions),
            "quatdyn.summary": json.dumps({k: [_json_num(v), self.summary_units[k]] for k, v in self.summary.items()}),
            "quatdyn.scenario": self.scenario,
        }
        meta.update(self.metadata)
        return meta

    def to_parquet(self, path: str | pathlib.Path) -> pathlib.Path:
        """Writes the time series as Parquet; units and descriptions are also on each field's metadata.

        >>> import pathlib, tempfile
        >>> import quatdyn.reentry as reentry
        >>> res = reentry.run(case="empty")
        >>> with tempfile.TemporaryDirectory() as d:
        ...     back = reentry.read_result(res.to_parquet(pathlib.Path(d) / "empty.parquet"))
        >>> bool((back["altitude"] == res["altitude"]).all()), back.units["altitude"]
        (True, 'm')
        """
        from quatdyn._core.files import write_parquet

        return write_parquet(path, ((n, self.units[n], self.descriptions[n], v) for n, v in self.columns.items()),
                             self.file_metadata())

    def to_csv(self, path: str | pathlib.Path) -> pathlib.Path:
        """Writes the time series as CSV: '#'-comment header lines with the metadata, then a header row of
        ``name [unit]`` and one row per sample (``numpy.loadtxt(path, delimiter=',', skiprows=...)``, or pandas
        with ``comment='#'``).

        >>> import pathlib, tempfile
        >>> import quatdyn.reentry as reentry
        >>> res = reentry.run(case="empty")
        >>> with tempfile.TemporaryDirectory() as d:
        ...     path = res.to_csv(pathlib.Path(d) / "empty.csv")
        ...     header = [line for line in path.read_text().splitlines() if not line.startswith("#")][0]
        >>> header.split(",")[:3]
        ['t [s]', 'altitude [m]', 'latitude [deg]']
        """
        from quatdyn._core.files import atomic_path

        p = pathlib.Path(path)
        names = list(self.columns)
        data = np.column_stack([self.columns[n] for n in names])
        with atomic_path(p) as tmp, tmp.open("w", encoding="utf-8", newline="\n") as f:
            for k, v in self.file_metadata().items():
                if k == "quatdyn.scenario":
                    f.write("# quatdyn.scenario:\n")
                    for line in v.splitlines():
                        f.write(f"#   {line}\n")
                else:
                    f.write(f"# {k}: {v}\n")
            f.write(",".join(f"{n} [{self.units[n]}]" for n in names) + "\n")
            np.savetxt(f, data, delimiter=",", fmt="%.17g")
        return p

    @property
    def file_stem(self) -> str:
        """The case name as a file-name stem."""
        return file_stem(self.case)

    def write(self, out_dir: str | pathlib.Path, formats: Iterable[str] = ("parquet", "csv")) -> list[pathlib.Path]:
        """Writes ``<case>.parquet``, ``<case>.csv``, ``<case>.scenario.toml`` and ``<case>.summary.json`` as one
        set: all replaced together or none (an interrupt leaves the old set), and a data file of a format not
        asked for now is removed so the set describes one run.

        >>> import tempfile
        >>> import quatdyn.reentry as reentry
        >>> with tempfile.TemporaryDirectory() as d:
        ...     names = sorted(p.name for p in reentry.run(case="empty").write(d, ("parquet",)))
        >>> names
        ['empty.parquet', 'empty.scenario.toml', 'empty.summary.json']
        """
        from quatdyn._core.files import atomic_set

        # a single format given as a str is that format, not its letters; refuse before creating anything
        formats = [formats] if isinstance(formats, str) else list(formats)
        for fmt in formats:
            if fmt not in ("parquet", "csv"):
                raise InputError(f"unknown output format {fmt!r}: expected parquet or csv", argument="formats")
        d = pathlib.Path(out_dir)
        if d.exists() and not d.is_dir():
            raise InputError(f"output directory {d} is a file", argument="out_dir")
        d.mkdir(parents=True, exist_ok=True)
        stem = self.file_stem
        data = [d / f"{stem}.{fmt}" for fmt in ("parquet", "csv") if fmt in formats]
        paths = data + [d / f"{stem}.scenario.toml", d / f"{stem}.summary.json"]
        stale = [d / f"{stem}.{fmt}" for fmt in ("parquet", "csv") if fmt not in formats]
        with atomic_set(paths, stale) as temps:
            for path, tmp in zip(paths, temps):
                if path.suffix == ".parquet":
                    self.to_parquet(tmp)
                elif path.suffix == ".csv":
                    self.to_csv(tmp)
            temps[-2].write_text(self.scenario, encoding="utf-8")
            temps[-1].write_text(json.dumps({k: {"value": _json_num(v), "unit": self.summary_units[k]}
                                             for k, v in self.summary.items()}, indent=1), encoding="utf-8")
        return paths


def read_columns(path: str | pathlib.Path, required: Sequence[str] = ()) -> tuple[dict[str, Any], dict[str, F64]]:
    """(metadata, columns) of a study's Parquet result, checked: quatdyn metadata, ``required`` columns, at least
    two samples, readable units/summary/descriptions (a :class:`quatdyn.ResultFileError` otherwise).

    >>> import pathlib, tempfile
    >>> import quatdyn.reentry as reentry
    >>> with tempfile.TemporaryDirectory() as d:
    ...     meta, cols = read_columns(reentry.run(case="empty").to_parquet(pathlib.Path(d) / "e.parquet"), ["t"])
    >>> meta["units"]["t"], len(cols["t"]) > 100
    ('s', True)
    """
    from quatdyn._core.files import meta_json, read_parquet

    p = pathlib.Path(path)
    table, meta = read_parquet(p)
    if "quatdyn.units" not in meta:
        raise ResultFileError(f"{p} is not a quatdyn result (no quatdyn metadata)", path=str(p))
    missing = [c for c in required if c not in table.column_names]
    if missing:
        raise ResultFileError(f"{p} lacks the columns {', '.join(missing)}", path=str(p))
    if table.num_rows < 2:
        raise ResultFileError(f"{p} holds {table.num_rows} samples: a result needs at least two", path=str(p))
    units = meta_json(meta, "quatdyn.units", p, {})
    summ = meta_json(meta, "quatdyn.summary", p, {})
    descriptions = meta_json(meta, "quatdyn.descriptions", p, {})
    conventions = meta_json(meta, "quatdyn.conventions", p, {})
    if not (isinstance(units, dict) and isinstance(summ, dict) and isinstance(descriptions, dict)
            and all(isinstance(v, list) and len(v) == 2 and (v[0] is None or isinstance(v[0], (int, float)))
                    for v in summ.values())):
        raise ResultFileError(f"{p}: the units, summary or descriptions metadata is damaged", path=str(p))
    cols = {n: table.column(n).to_numpy() for n in table.column_names}
    info = {"raw": meta, "units": units, "descriptions": descriptions,
            "conventions": conventions if isinstance(conventions, dict) else {},
            "summary": {k: (math.nan if v[0] is None else v[0]) for k, v in summ.items()},
            "summary_units": {k: v[1] for k, v in summ.items()},
            "case": meta.get("quatdyn.case", p.stem), "scenario": meta.get("quatdyn.scenario", ""),
            "stopped_by": meta.get("quatdyn.stopped_by", ""), "study": meta.get("quatdyn.study")}
    return info, cols


def read_scenario(path: str | pathlib.Path, load: Callable[[str], Any]) -> Any:
    """``load`` of the text in file ``path``: an unreadable file, text that is not UTF-8 and ``load``'s own
    :class:`quatdyn.ScenarioError` all name the file.

    >>> read_scenario("examples/nesc/case02.toml", len) > 100
    True
    """
    p = pathlib.Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise ScenarioError(f"cannot read scenario: {e.strerror}", file=str(p)) from None
    except UnicodeDecodeError as e:
        raise ScenarioError(f"not UTF-8 text (byte {e.start})", file=str(p)) from None
    try:
        return load(text)
    except ScenarioError as e:
        raise e.in_file(str(p)) from None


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
        return [(k, results[0].summary_units.get(k, ""), [_fmt(r.summary.get(k, math.nan)) for r in results])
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
                hist.append(_decimated(res, kp) if kp is not None else None)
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


def _fmt(v: float) -> str:
    if v != v:
        return "-"
    a = abs(v)
    if a >= 1e4 or (0 < a < 1e-3):
        return f"{v:.4g}"
    return f"{v:.4f}" if a < 10 else f"{v:.1f}" if a < 1000 else f"{v:.0f}"


def _decimated(res: StudyResult, interval: float) -> StudyResult:
    """``res`` with samples at least ``interval`` apart in time (the first and last kept)."""
    t = res.columns.get("t")
    if t is None:
        return res
    keep, nxt = [], -math.inf
    for i, ti in enumerate(t):
        if ti >= nxt - 1e-9 * max(interval, 1.0) or i + 1 == len(t):
            keep.append(i)
            nxt = ti + interval
    idx = np.array(keep)
    return StudyResult(res.study, res.case, {n: v[idx] for n, v in res.columns.items()}, res.units,
                       res.descriptions, res.summary, res.summary_units, res.scenario, res.stopped_by,
                       dict(res.metadata), dict(res.conventions))


class TableStudy(StudyType):
    """A study whose scenario is a TOML table: every float, and every quantity string ("3 kg") of a key whose
    unit the study declares (:attr:`units`), is a number a dispersion may set, keyed by its dotted path. A
    subclass implements :meth:`configure` (the validated configuration of a table) and :meth:`execute` (a run
    of it); loading, resolving, listing and setting numbers come with it.

    >>> class Drop(TableStudy):
    ...     name = "drop"
    ...     columns = (Column("t", "s", "time"),)
    ...     def configure(self, table):
    ...         return float(table.get("height", 1.0))
    ...     def execute(self, config, case, progress):
    ...         return self.result({"t": np.array([0.0, (2 * config / 9.80665) ** 0.5])}, {}, "ground")
    >>> s = Drop().load("height = 4.9")
    >>> Drop().parameters(s)
    [('height', '', 4.9)]
    >>> round(float(Drop().run(s)["t"][-1]), 4)
    0.9997
    """

    #: the SI unit of each dotted key holding a quantity ("mass": "kg"); other strings are not numbers
    units: ClassVar[dict[str, str]] = {}
    #: the table a scenario's own entries are laid over: every default, so that the resolved scenario and the
    #: numbers a dispersion may set include them
    defaults: ClassVar[dict[str, Any]] = {}

    @abstractmethod
    def configure(self, table: dict[str, Any]) -> Any:
        """The study's configuration of a table (a :class:`quatdyn.ScenarioError` naming what is wrong).

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.configure({"body": {"ixx": "1 kg*m^2", "iyy": "2 kg*m^2", "izz": "2.5 kg*m^2"}}).inertia
        (1.0, 2.0, 2.5)
        """

    @abstractmethod
    def execute(self, config: Any, case: str | None, progress: Callable[[float, str], Any] | None) -> StudyResult:
        """One run of a configuration.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.execute(st.load("").config, None, None).stopped_by
        'flipped'
        """

    def load(self, text: str) -> "TableScenario":
        """The scenario of ``text``: the study's :attr:`defaults` with the file's table laid over them (the Monte Carlo tables apart), and its configuration.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.load('[spin]\\nx = "0.02 rad/s"').table["spin"]
        {'x': '0.02 rad/s', 'y': '2 rad/s', 'z': '0 rad/s'}
        """
        try:
            table = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ScenarioError(str(e), reason=str(e)) from None
        body = _merged(self.defaults, {k: v for k, v in table.items() if k not in ("montecarlo", "dispersion")})
        return TableScenario(text, body, self.configure(body), self.spec)

    def resolved(self, scenario: Any, case: str | None = None) -> str:
        """The table with every default, as TOML.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.resolved(st.load("")).splitlines()[:2]
        ['[body]', 'ixx = "1 kg*m^2"']
        """
        return _toml(scenario.table)

    def run(self, scenario: Any, case: str | None = None,
            progress: Callable[[float, str], Any] | None = None) -> StudyResult:
        """One run of the scenario's configuration (:meth:`execute`), its result carrying the resolved scenario.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> "[body]" in st.run(st.load("")).scenario
        True
        """
        res = self.execute(scenario.config, case, progress)
        if not res.scenario:
            res.scenario = self.resolved(scenario)
        return res

    def result(self, columns: dict[str, F64], summary: dict[str, tuple[float, str]], stopped_by: str,
               case: str | None = None, scenario: str = "") -> StudyResult:
        """A :class:`StudyResult` of this study from its columns (in :attr:`columns`' units) and summary
        (name: (value, unit)).

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> r = st.result({"t": [0.0, 1.0]}, {"flip_time": (0.5, "s")}, "time")
        >>> r.units["t"], r.summary_units["flip_time"], r.case
        ('s', 's', 'tumbling')
        """
        meta = {c.name: c for c in self.columns}
        return StudyResult(self.name, case or self.name, {n: np.ascontiguousarray(v, dtype=np.float64)
                                                           for n, v in columns.items()},
                           {n: meta[n].unit for n in columns}, {n: meta[n].description for n in columns},
                           {k: float(v) for k, (v, _) in summary.items()}, {k: u for k, (_, u) in summary.items()},
                           scenario, stopped_by,
                           {"quatdyn.created": datetime.datetime.now(datetime.timezone.utc).isoformat(
                               timespec="seconds")}, dict(self.conventions))

    def tables(self, scenario: Any) -> tuple[dict[str, Any], dict[str, Any]]:
        """The file's ``[montecarlo]`` and ``[dispersion]`` tables.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> sorted(st.tables(st.load(open("examples/toy_study/tumbling.toml").read()))[1])
        ['iyy', 'wobble']
        """
        doc = tomllib.loads(scenario.text)
        return dict(doc.get("montecarlo", {})), dict(doc.get("dispersion", {}))

    def _numbers(self, table: dict[str, Any], prefix: str = "") -> list[tuple[str, str, float]]:
        from quatdyn import _quatdyn as _k

        out = []
        for k, v in table.items():
            key = f"{prefix}{k}"
            if isinstance(v, dict):
                out += self._numbers(v, key + ".")
            elif isinstance(v, float):
                out.append((key, "", v))
            elif isinstance(v, str) and key in self.units:
                out.append((key, self.units[key], float(_k.parse_quantity_si(v, self.units[key]))))
        return out

    def parameters(self, scenario: Any) -> list[tuple[str, str, float]]:
        """Every float of the table, and every quantity of a key in :attr:`units` in SI, sorted by key.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.parameters(st.load(""))[0]
        ('body.ixx', 'kg*m^2', 1.0)
        """
        return sorted(self._numbers(scenario.table))

    def apply(self, scenario: Any, setters: Sequence[int], values: Sequence[float]) -> "TableScenario":
        """A copy with ``values`` at ``setters`` (a quantity written in SI with its SI unit), configured again.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> s = st.load("")
        >>> st.apply(s, st.setters(s, ["body.ixx"]), [1.5]).table["body"]["ixx"]
        '1.5 kg*m^2'
        """
        params = self.parameters(scenario)
        table = json.loads(json.dumps(scenario.table))
        for s, v in zip(setters, values):
            key, unit, _ = params[s]
            *head, last = key.split(".")
            t = table
            for h in head:
                t = t[h]
            # a quantity is set in SI, written with its SI unit
            t[last] = f"{float(v)!r} {unit}" if unit else float(v)
        return TableScenario(_toml(table), table, self.configure(table), self.spec)


def _merged(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """``over`` laid over ``base``, table by table."""
    out = json.loads(json.dumps(base))
    for k, v in over.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


@dataclass(frozen=True)
class TableScenario:
    """A :class:`TableStudy`'s scenario: its text, the table (without the Monte Carlo tables), the configuration
    the study made of it, and the study's import spec. It pickles as (spec, text), read again where it lands (a
    Dask worker imports the study first)."""

    text: str
    table: dict[str, Any]
    config: Any
    study: str = ""

    def __reduce__(self) -> tuple[Any, tuple[str, str]]:
        return (_table_scenario, (self.study, self.text))


def _table_scenario(study: str, text: str) -> Any:
    return load_study(study).load(text)


def _toml(table: dict[str, Any], prefix: str = "") -> str:
    """A table of numbers, strings, booleans, lists and sub-tables as TOML text."""
    def value(v: Any) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, float)):
            return repr(v)
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        raise InputError(f"cannot write {v!r} as TOML")

    lines = [f"{k} = {value(v)}" for k, v in table.items() if not isinstance(v, dict)]
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v in table.items():
        if isinstance(v, dict):
            out += ("\n" if out else "") + f"[{prefix}{k}]\n" + _toml(v, f"{prefix}{k}.")
    return out


_REGISTRY: dict[str, StudyType] = {}
_BY_SPEC: dict[str, StudyType] = {}
_BUILTIN = {"flight": "quatdyn.studies.flight_study:FLIGHT", "reentry": "quatdyn.studies.flight_study:REENTRY"}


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
