"""A study's result: its columns with units and descriptions (the ICD), summary, resolved scenario and why it
stopped, written to Parquet and CSV with that metadata and read back."""

from __future__ import annotations

import html
import json
import math
import pathlib
import re
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Sequence

import numpy as np
from numpy.typing import NDArray

from quatdyn._core.extras import needs
from quatdyn._core.tables import frame, html_num, html_table
from quatdyn.errors import InputError, ResultFileError, ScenarioError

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


def format_number(v: float) -> str:
    """A figure for a summary table: 4 significant digits, "-" for NaN."""
    if v != v:
        return "-"
    a = abs(v)
    if a >= 1e4 or (0 < a < 1e-3):
        return f"{v:.4g}"
    return f"{v:.4f}" if a < 10 else f"{v:.1f}" if a < 1000 else f"{v:.0f}"


def decimated(res: StudyResult, interval: float) -> StudyResult:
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
