"""A Monte Carlo study's directory: where its part files and kept histories live, which chunks are complete, how a
run's record and its part file are written and read back."""

from __future__ import annotations

import json
import os
import pathlib
from typing import Any

import numpy as np

from quatdyn.studies.montecarlo.spec import SpecError, Study, load
from quatdyn.errors import QuatdynError
from quatdyn._core.extras import needs


__all__ = ["FORMAT", "MAIN_FIGURES", "StudyError", "scenario_of"]

#: the study directory's format, written into its manifest.json
FORMAT = "quatdyn-montecarlo/1"
#: the flight study's figures of merit given a summary row (and a footprint) by default
MAIN_FIGURES = ("downrange", "crossrange", "impact_speed", "impact_time", "peak_axial_load",
                "peak_axial_load_altitude", "peak_dynamic_pressure", "spin_at_impact", "roll_resonance_altitude",
                "flight_time")


class StudyError(QuatdynError):
    """A study that cannot start or continue: an output directory holding another study, a damaged manifest,
    a task that failed on a worker.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import quatdyn.montecarlo as mc
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = (pathlib.Path(d) / "manifest.json").write_text("{ not json")
    ...     try:
    ...         mc.read(d)
    ...     except mc.StudyError as e:
    ...         print(type(e).__name__)
    StudyError
    """


def figure_columns(study: Study) -> list[tuple[str, str, str]]:
    return [(f.name, f.unit, f.description) for f in study.study_type.figures(study.settings)]


def part_path(out: pathlib.Path, c: int) -> pathlib.Path:
    return out / "runs" / f"part-{c:06d}.parquet"


def listed_parts(runs_dir: pathlib.Path) -> dict[int, str]:
    """The part files in ``runs_dir`` by chunk number, from one listing of the directory (hidden temporaries and
    anything else skipped)."""
    found: dict[int, str] = {}
    try:
        with os.scandir(runs_dir) as it:
            for e in it:
                n = e.name
                if n.startswith("part-") and n.endswith(".parquet") and n[5:-8].isdigit():
                    found[int(n[5:-8])] = n
    except FileNotFoundError:
        pass
    return found


def history_path(out: pathlib.Path, run_id: int) -> pathlib.Path:
    return out / "histories" / f"run-{run_id:06d}.parquet"


def complete_chunks(out: pathlib.Path, study: Study) -> tuple[set[int], int, int]:
    """(the complete chunks, their runs, their failed runs) of a study being resumed: one listing of runs/, then
    each part found checked (spec hash, run ids) and, since a part is its chunk's "done" mark, the chunk's kept
    histories looked for; a chunk missing any is run again."""
    import bisect

    keep = sorted(study.keep_ids)
    complete, runs, failed = set(), 0, 0
    for c, name in sorted(listed_parts(out / "runs").items()):
        if c >= study.n_chunks:
            continue
        bad = part_failures(out / "runs" / name, study, c)
        if bad is None:
            continue
        start, stop = study.chunk_range(c)
        kept = keep[bisect.bisect_left(keep, start):bisect.bisect_left(keep, stop)]
        if not all(history_path(out, rid).is_file() for rid in kept):
            continue
        complete.add(c)
        runs, failed = runs + stop - start, failed + bad
    return complete, runs, failed


def schema_metadata(study: Study, figures: list[tuple[str, str, str]]) -> dict[str, str]:
    from quatdyn import __version__

    return {"quatdyn.kind": "montecarlo-runs", "quatdyn.spec_hash": study.spec_hash, "quatdyn.version": __version__,
            "quatdyn.seed": str(study.seed),
            "quatdyn.dispersions": json.dumps({d.name: d.describe() for d in study.dispersions}),
            "quatdyn.figures": json.dumps({n: {"unit": u, "description": d} for n, u, d in figures})}


def write_part(out: pathlib.Path, study: Study, figures: list[tuple[str, str, str]], res: dict[str, Any]) -> None:
    with needs("study", "Monte Carlo studies"):
        import pyarrow as pa  # type: ignore[import-untyped]
        import pyarrow.parquet as pq  # type: ignore[import-untyped]

    from quatdyn._core.files import atomic_path

    start, n = res["start"], len(res["status"])
    ok = [s[0] for s in res["status"]]
    fields = [pa.field("run_id", pa.int64(), metadata={"description": "run index (inputs depend on seed and it)"})]
    arrays = [pa.array(np.arange(start, start + n, dtype=np.int64))]
    col = 0
    for d in study.dispersions:
        for j, name in enumerate(d.columns):
            meta = {"unit": d.unit, "key": d.keys[j], "distribution": d.distribution,
                    "nominal": repr(d.nominal[j])}
            fields.append(pa.field(name, pa.float64(), metadata=meta))
            arrays.append(pa.array(res["inputs"][:, col]))
            col += 1
    fields += [pa.field("status", pa.string()), pa.field("stopped_by", pa.string()), pa.field("message", pa.string())]
    arrays += [pa.array(["ok" if o else "failed" for o in ok]),
               pa.array([s[1] if s[0] else "" for s in res["status"]]),
               pa.array(["" if s[0] else s[1] for s in res["status"]])]
    for j, (name, unit, desc) in enumerate(figures):
        fields.append(pa.field(name, pa.float64(), metadata={"unit": unit, "description": desc}))
        arrays.append(pa.array(res["figures"][:, j]))
    table = pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata=schema_metadata(study, figures)))
    with atomic_path(part_path(out, res["chunk"])) as tmp:
        pq.write_table(table, tmp, write_page_checksum=True)


def part_failures(path: pathlib.Path, study: Study, c: int) -> int | None:
    """The failed runs of a complete part file; None when it is not one (unreadable, another study's, or not
    exactly chunk c's run ids), so that it is recomputed. Reads run_id and status only."""
    with needs("study", "Monte Carlo studies"):
        import pyarrow.parquet as pq

    try:
        f = pq.ParquetFile(path, page_checksum_verification=True)
        meta = {k.decode(): v.decode() for k, v in (f.schema_arrow.metadata or {}).items()}
        if meta.get("quatdyn.spec_hash") != study.spec_hash:
            return None
        t = f.read(columns=["run_id", "status"])
    except Exception:  # any unreadable file is recomputed
        return None
    start, stop = study.chunk_range(c)
    if not np.array_equal(t.column("run_id").to_numpy(), np.arange(start, stop)):
        return None
    return sum(1 for x in t.column("status").to_pylist() if x != "ok")


def run_entry(history: Any, run_id: int, study: Study, stopped_by: str, figures: dict[str, float],
               units: dict[str, str]) -> Any:
    """Run ``run_id``'s kept time history as a result of its study type (`quatdyn view` reads it), its summary
    the run's figures of merit."""
    res = study.study_type.history_result(history, run_id, scenario_of(study, run_id), stopped_by, figures, units)
    res.metadata = {**res.metadata, "quatdyn.spec_hash": study.spec_hash}
    return res


def scenario_of(study: Study, run_id: int) -> str:
    """The resolved scenario of run ``run_id`` (its dispersed values written in).

    Examples
    --------
    >>> import quatdyn.montecarlo as mc
    >>> study = mc.load(open("examples/montecarlo_warhead.toml").read(), runs=10)
    >>> text = mc.scenario_of(study, 3)                       # run 3 alone, as an ordinary scenario
    >>> "[entry]" in text, text == mc.scenario_of(study, 3)
    (True, True)
    """
    if not 0 <= run_id < study.runs:
        raise SpecError(f"run id {run_id} is outside 0 … {study.runs - 1}")
    x = study.inputs(run_id, run_id + 1)[0]
    return study.study_type.scenario_with(study.core, study.setters, x.tolist())


def context_of(manifest: dict[str, Any]) -> Any:
    """The nominal's context every run is measured against (the flight study's impact frame), from a manifest."""
    return manifest.get("context", manifest.get("impact_frame"))


def read_part(f: pathlib.Path) -> Any:
    """One part file as a pyarrow Table, its page checksums verified; a damaged one is a StudyError."""
    with needs("study", "Monte Carlo studies"):
        import pyarrow.parquet as pq

    try:
        return pq.read_table(f, page_checksum_verification=True)
    except FileNotFoundError:
        raise StudyError(f"{f} no longer exists: the study directory changed after it was read") from None
    except Exception as e:  # a damaged part: resume recomputes it
        raise StudyError(f"{f} is damaged ({e}); run the study again with --resume to recompute it") from None


def part_schema(f: pathlib.Path) -> Any:
    with needs("study", "Monte Carlo studies"):
        import pyarrow.parquet as pq

    try:
        return pq.ParquetFile(f).schema_arrow
    except Exception as e:
        raise StudyError(f"{f} is damaged ({e}); run the study again with --resume to recompute it") from None


def guarded(batches: Any) -> Any:
    """The batches of a scan; a damaged part file among them is a StudyError naming the study."""
    try:
        yield from batches
    except StudyError:
        raise
    except Exception as e:
        raise StudyError(f"a part file is damaged ({e}); run the study again with --resume to recompute it") from None


def study_from(path: pathlib.Path) -> Study:
    """The study of a directory, rebuilt from study.toml and the manifest's overrides, its hash checked."""
    try:
        manifest = json.loads((path / "manifest.json").read_text(encoding="utf-8"))
        text = (path / "study.toml").read_text(encoding="utf-8")
    except (OSError, ValueError) as e:
        raise StudyError(f"{path} is not a quatdyn Monte Carlo study: {e}") from None
    study = load(text, runs=manifest["runs"], seed=manifest["seed"], chunk=manifest["chunk"],
                 sampling=manifest["sampling"], study=manifest.get("study", "flight"))
    if study.spec_hash != manifest["spec_hash"]:
        raise StudyError(f"{path}: study.toml no longer matches the manifest's spec hash")
    return study
