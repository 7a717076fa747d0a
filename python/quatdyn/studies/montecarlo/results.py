"""A finished Monte Carlo study read back: its run table, statistics and the rerun of one run."""

from __future__ import annotations

import json
import pathlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from quatdyn.studies.montecarlo.spec import SpecError
from quatdyn._core.extras import needs
from quatdyn.studies.montecarlo.store import (FORMAT, MAIN_FIGURES, StudyError, context_of, figure_columns, guarded,
                                              listed_parts, part_schema, read_part, run_entry, study_from)

__all__ = ["MonteCarloResult", "read", "rerun"]


@dataclass
class MonteCarloResult:
    """A study on disk: its manifest, its part files, the runs table (``table``, pyarrow; ``runs``, pandas: both
    read on first use), the nominal figures, and statistics (``summary``, streamed from the parts: the client's
    memory does not grow with the number of runs).

    Examples
    --------
    >>> import tempfile
    >>> import quatdyn.montecarlo as mc
    >>> with tempfile.TemporaryDirectory() as d:
    ...     res = mc.run("examples/montecarlo_warhead.toml", runs=8, chunk=4, out=d, workers=1)
    ...     n = len(res.runs)
    >>> n, res.n_failed, res.units["downrange"], res.inputs[:2]
    (8, 0, 'm', ['flight_path_angle', 'speed'])
    """

    path: pathlib.Path
    manifest: dict[str, Any]
    #: the part files, in run-id order
    parts: list[pathlib.Path]
    confidence: float = 0.95
    _table: Any = field(default=None, repr=False)
    _runs: Any = field(default=None, repr=False)
    _summary: Any = field(default=None, repr=False)
    #: this session's timing (``run`` only): chunks run, engine wall time, worker seconds sampling and running
    session: dict[str, Any] = field(default_factory=dict)

    @property
    def table(self) -> Any:
        """The whole runs table as one pyarrow Table, sorted by run id (read from the parts on first use)."""
        if self._table is None:
            with needs("study", "Monte Carlo studies"):
                import pyarrow as pa  # type: ignore[import-untyped]

            self._table = pa.concat_tables(read_part(f) for f in self.parts).sort_by("run_id")
        return self._table

    @property
    def runs(self) -> Any:
        """One row per run as a pandas DataFrame (units in ``.attrs['units']``)."""
        if self._runs is None:
            df = self.table.to_pandas()
            df.attrs["units"] = self.units
            self._runs = df
        return self._runs

    @property
    def units(self) -> dict[str, str]:
        """The unit of each column of the runs table (SI; "1" for a ratio, "" for text)."""
        schema = self._table.schema if self._table is not None else part_schema(self.parts[0])
        return {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in schema}

    def to_pandas(self) -> Any:
        """The runs table as a pandas DataFrame (:attr:`runs`, units in ``.attrs['units']``).

        Examples
        --------
        >>> import tempfile
        >>> import quatdyn.montecarlo as mc
        >>> with tempfile.TemporaryDirectory() as d:
        ...     df = mc.run("examples/montecarlo_warhead.toml", runs=8, chunk=4, out=d, workers=1).to_pandas()
        >>> df.shape[0], df.attrs["units"]["impact_speed"]
        (8, 'm/s')
        """
        return self.runs

    def _repr_html_(self) -> str:
        """Jupyter's view: runs and failures, then mean and σ of each figure of merit."""
        import html

        from quatdyn._core.tables import html_num

        s = self.summary()
        rows = "".join(f"<tr><th style='text-align:left'>{html.escape(n)}</th><td>{html_num(d['mean'])}</td>"
                       f"<td>{html_num(d['std'])}</td><td>{html.escape(s['units'].get(n, ''))}</td></tr>"
                       for n, d in s["figures"].items())
        return (f"<div><b>MonteCarloResult</b> {html.escape(str(self.path))}: {s['runs']} runs, {s['failed']} failed"
                f"<table><tr><th>figure</th><th>mean</th><th>σ</th><th>unit</th></tr>{rows}</table></div>")

    @property
    def figures(self) -> list[str]:
        """The figures of merit the study records (its ``[montecarlo] figures``, or :data:`MAIN_FIGURES`)."""
        return [f[0] for f in self.manifest["figures"]]

    @property
    def inputs(self) -> list[str]:
        """The names of the dispersed inputs, in the runs table's order."""
        return list(self.manifest["inputs"])

    def column(self, name: str) -> Any:
        """One column of the runs table as float64 in run-id order (NaN where a run failed), read from the parts
        alone when the whole table is not in memory.

        Examples
        --------
        >>> import tempfile
        >>> import quatdyn.montecarlo as mc
        >>> with tempfile.TemporaryDirectory() as d:
        ...     res = mc.run("examples/montecarlo_warhead.toml", runs=8, chunk=4, out=d, workers=1)
        ...     shape = res.column("impact_speed").shape
        >>> shape
        (8,)
        """
        from quatdyn.studies.montecarlo.stream import part_batches

        if self._table is not None:
            return self._table.column(name).to_numpy(zero_copy_only=False).astype(np.float64)
        return np.concatenate([t.column(name).to_numpy(zero_copy_only=False).astype(np.float64)
                               for t in guarded(part_batches(self.parts, [name]))])

    @property
    def n_failed(self) -> int:
        """The number of runs whose status is not "ok"."""
        return int(self.summary()["failed"])

    def summary(self) -> dict[str, Any]:
        """Per figure of merit: mean, σ, percentiles with intervals, min/max, NaNs; the footprint; the
        sensitivity (Spearman ρ of each main figure on each input, and the runs it was computed over); the
        failures. Streamed from the part files (the runs table is not read).

        Examples
        --------
        >>> import tempfile
        >>> import quatdyn.montecarlo as mc
        >>> with tempfile.TemporaryDirectory() as d:
        ...     s = mc.run("examples/montecarlo_warhead.toml", runs=16, chunk=8, out=d, workers=1).summary()
        >>> sorted(s), s["runs"]
        (['confidence', 'failed', 'failures', 'figures', 'footprint', 'runs', 'sensitivity', 'sensitivity_runs', 'units'], 16)
        """
        if self._summary is None:
            self._summary = self._compute_summary()
        return dict(self._summary)

    def _compute_summary(self) -> dict[str, Any]:
        from quatdyn.studies.montecarlo import stats as st
        from quatdyn.studies.montecarlo.stream import scan

        outs = [n for n in self.manifest.get("main_figures", MAIN_FIGURES) if n in self.figures]
        s = scan(self.parts, self.figures, self.inputs, outs, self.confidence, st.PERCENTILES, st.interval_ranks,
                 st.ellipse_of, st.ELLIPSE_PROBABILITIES, st.sensitivity, wrap=guarded)
        return {**s, "confidence": self.confidence, "units": self.units}


def read(path: str | pathlib.Path) -> MonteCarloResult:
    """Reads a study directory written by :func:`run` (complete or not: the parts present).

    Examples
    --------
    >>> import tempfile
    >>> import quatdyn.montecarlo as mc
    >>> with tempfile.TemporaryDirectory() as d:
    ...     first = mc.run("examples/montecarlo_warhead.toml", runs=8, chunk=4, out=d, workers=1)
    ...     again = mc.read(d)
    ...     same = bool((again.column("downrange") == first.column("downrange")).all())
    >>> same
    True
    """
    p = pathlib.Path(path)
    mf = p / "manifest.json"
    try:
        manifest = json.loads(mf.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise StudyError(f"{p} is not a quatdyn Monte Carlo study ({mf}: {e})") from None
    if manifest.get("format") != FORMAT:
        raise StudyError(f"{mf}: unknown format {manifest.get('format')!r}")
    parts = [p / "runs" / n for _, n in sorted(listed_parts(p / "runs").items())]
    if not parts:
        raise StudyError(f"{p} holds no complete chunk yet")
    for f in parts:  # each footer (the pages' checksums are checked where the statistics read them)
        part_schema(f)
    return MonteCarloResult(p, manifest, parts, float(manifest.get("confidence", 0.95)))


def rerun(path: str | pathlib.Path, run_id: int) -> tuple[Any, dict[str, float], bool | None]:
    """Replays run ``run_id`` of the study in ``path`` alone, with its full time history: (an
    :class:`quatdyn.reentry.EntryResult`, its figures, whether inputs and figures equal the study's row bit for
    bit — None when that row is not written yet).

    Examples
    --------
    >>> import tempfile
    >>> import quatdyn.montecarlo as mc
    >>> with tempfile.TemporaryDirectory() as d:
    ...     study = mc.run("examples/montecarlo_warhead.toml", runs=8, chunk=4, out=d, workers=1)
    ...     result, figures, identical = mc.rerun(d, 5)               # run 5 again, with its time history
    >>> identical, result["t"].size > 1000
    (True, True)
    """
    study = study_from(pathlib.Path(path))
    try:
        res: MonteCarloResult | None = read(path)
    except StudyError:
        res = None
    if not 0 <= run_id < study.runs:
        raise SpecError(f"run id {run_id} is outside 0 … {study.runs - 1}")
    x = study.inputs(run_id, run_id + 1)
    frame = context_of(json.loads((pathlib.Path(path) / "manifest.json").read_text(encoding="utf-8")))
    fig, status, hist = study.study_type.run_chunk(study.core, study.setters, x, frame, study.settings, [0.0])
    names = [f[0] for f in figure_columns(study)]
    figures = {n: float(v) for n, v in zip(names, np.asarray(fig)[0])}
    ok, why = status[0]
    if not ok:
        raise StudyError(f"run {run_id} fails: {why}")
    table = hist[0]
    if table is None:
        raise StudyError(f"run {run_id}: no time history came back (internal error, please report)")
    entry = run_entry(table, run_id, study, why, figures, {f[0]: f[1] for f in figure_columns(study)})
    same: bool | None = None
    if res is not None:
        ids = res.table.column("run_id").to_numpy()
        k = np.flatnonzero(ids == run_id)
        if k.size:
            same = all(np.array_equal(np.float64(figures[n]), res.column(n)[k[0]], equal_nan=True) for n in names)
            same = same and all(np.array_equal(x[0, j], res.column(cn)[k[0]]) for j, cn in enumerate(study.columns))
    return entry, figures, same
