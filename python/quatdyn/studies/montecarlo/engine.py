"""quatdyn.montecarlo: dispersion studies of any study's scenario on Dask (dask.distributed) — the flight study's
by default (a re-entry or any vehicle's flight), or any :class:`~quatdyn.studies.framework.StudyType`.

A study is a scenario TOML with a ``[montecarlo]`` table and one ``[dispersion.NAME]`` table per dispersed input
(docs/montecarlo.md). ``run`` validates it all, runs the nominal, then sends chunks of runs to a Dask cluster —
a LocalCluster of single-threaded worker processes by default, or the one a ``distributed.Client`` or a scheduler
address points at. A flight chunk is one call into Rust without the GIL; each finished chunk becomes one Parquet
part file, written atomically, so an interrupted study resumes from what is on disk.

Run i's inputs depend only on (seed, i, spec): results are bit-identical whatever the number of workers, the
completion order, a retry after a lost worker or a resume.

Output directory::

    manifest.json        spec hash, package version, study type, seed, runs, chunking, the nominal's context
                         (the flight study's impact frame)
    study.toml           the study as given;  scenario.toml  the resolved scenario (SI, every default)
    spec.json            the resolved dispersions (SI) — what the hash covers
    nominal.parquet      the nominal run's time history
    runs/part-NNNNNN.parquet   one row per run: run_id, inputs (SI), status, message, figures of merit
    histories/run-NNNNNN.parquet   kept time histories (decimated)
    summary.json         statistics;  with report: report.html and PNGs

Examples
--------
>>> import quatdyn.montecarlo as mc
>>> study = mc.load(open("examples/montecarlo_warhead.toml").read(), runs=200)
>>> study.runs, study.n_chunks, [d.name for d in study.dispersions][:3]
(200, 25, ['flight_path_angle', 'speed', 'heading'])
"""

from __future__ import annotations

import dataclasses
import datetime
import functools
import json
import logging
import os
import pathlib
import time
import uuid
from typing import Any, Callable, Iterator

import numpy as np

from quatdyn.studies.montecarlo.spec import SpecError, Study, balanced_chunk, jsonable, load
from quatdyn.errors import QuatdynError
from quatdyn._core.extras import needs
from quatdyn.studies.montecarlo.store import (FORMAT, StudyError, complete_chunks, context_of, figure_columns,
                                              history_path, run_entry, write_part)
from quatdyn.studies.montecarlo.results import MonteCarloResult, read

__all__ = ["StudyInterrupted", "run"]



class StudyInterrupted(Exception):
    """Ctrl-C (or a progress callback's KeyboardInterrupt) stopped the study; complete part files are kept.

    Examples
    --------
    >>> import tempfile
    >>> import quatdyn.montecarlo as mc
    >>> def stop_after_first_chunk(done, failed, total):
    ...     if done > 0:
    ...         raise KeyboardInterrupt                        # as Ctrl-C would
    >>> with tempfile.TemporaryDirectory() as d:
    ...     try:
    ...         mc.run("examples/montecarlo_warhead.toml", runs=8, chunk=4, out=d, workers=1,
    ...                progress=stop_after_first_chunk)
    ...     except mc.StudyInterrupted as e:
    ...         print(e.done_chunks, "of", e.total_chunks, "chunks kept; run again with resume=True")
    1 of 2 chunks kept; run again with resume=True
    """

    def __init__(self, done_chunks: int, total_chunks: int, out: pathlib.Path) -> None:
        super().__init__(f"interrupted with {done_chunks} of {total_chunks} chunks written to {out}; "
                         "run again with --resume (resume=True) to finish")
        self.done_chunks, self.total_chunks, self.out = done_chunks, total_chunks, out


def _run_chunk(study: Study, c: int, frame: Any, version: str | None = None) -> dict[str, Any]:
    """One Dask task: chunk ``c`` of ``study`` (inputs sampled here, from run ids only), run by the study type
    (the flight study's in one native call); ``frame`` is the nominal's context.
    ``version``: the client's quatdyn version, which the worker's must equal (same code, same numbers)."""
    from quatdyn import __version__

    _keep_freed_memory()
    if version is not None and version != __version__:
        raise QuatdynError(f"this worker runs quatdyn {__version__}, the client {version}: install the same "
                           "version on every worker")
    t_start = time.perf_counter()
    _sampling_modules()
    t0 = time.perf_counter()
    start, stop = study.chunk_range(c)
    x = study.inputs(start, stop)
    kept = set(study.keep_ids)
    keep = [study.history_interval if i in kept else None for i in range(start, stop)]
    t1 = time.perf_counter()
    fig, status, hist = study.study_type.run_chunk(study.core, study.setters, x, frame, study.settings, keep)
    return {"chunk": c, "start": start, "inputs": x, "figures": np.asarray(fig), "status": status,
            "histories": {start + j: h for j, h in enumerate(hist) if h is not None},
            "seconds": {"startup": t0 - t_start, "sampling": t1 - t0, "runs": time.perf_counter() - t1}}


def _sampling_modules() -> None:
    """The modules sampling needs, imported once per worker process: timed as start-up, not as the sampling of
    its first chunk (about a second of scipy.stats imports, which would dwarf a small study's sampling)."""
    with needs("montecarlo", "Monte Carlo sampling"):
        import scipy.stats  # type: ignore[import-untyped]  # noqa: F401
        import scipy.stats.qmc  # type: ignore[import-untyped]  # noqa: F401


_MALLOC_TUNED = False


def _keep_freed_memory() -> None:
    """Dask's nanny starts workers with MALLOC_TRIM_THRESHOLD_=65536, which also fixes glibc's mmap threshold at
    128 KiB: every run's multi-megabyte tables are then mapped, faulted in and unmapped again (measured 10–25 %
    slower runs). Raise both thresholds once per worker process (glibc only; elsewhere nothing happens)."""
    global _MALLOC_TUNED
    if _MALLOC_TUNED or "MALLOC_TRIM_THRESHOLD_" not in os.environ:
        return
    _MALLOC_TUNED = True
    try:
        import ctypes

        libc = ctypes.CDLL(None)
        libc.mallopt(-1, 128 << 20)  # M_TRIM_THRESHOLD
        libc.mallopt(-3, 32 << 20)  # M_MMAP_THRESHOLD
    except (OSError, AttributeError):
        pass


def _client(client: Any, workers: int | None, scheduler: str | None, scheduler_file: str | None) -> tuple[Any, list[Any]]:
    """(client, what to close afterwards: nothing for a client given, else the client and any cluster made)."""
    with needs("montecarlo", "Monte Carlo studies"):
        import distributed
    if client is not None:
        return client, []
    if scheduler_file and not os.path.isfile(scheduler_file):
        # Dask's client would wait for the file to appear, without limit
        raise StudyError(f"{scheduler_file}: no such scheduler file (dask scheduler --scheduler-file writes it)")
    if scheduler or scheduler_file:
        try:
            c = distributed.Client(scheduler, scheduler_file=scheduler_file, timeout="20s")
        except (OSError, TimeoutError) as e:
            raise StudyError(f"cannot reach the Dask scheduler {scheduler or scheduler_file}: {e}") from None
        return c, [c]
    # any free port for the HTTP endpoint, so several studies (or a user's own cluster) can run side by side
    cluster = distributed.LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                       processes=True, dashboard_address=":0", silence_logs=logging.ERROR)
    c = distributed.Client(cluster)
    return c, [c, cluster]


def _check_out(out: pathlib.Path, study: Study, resume: bool) -> dict[str, Any] | None:
    """The existing manifest when resuming; refuses a directory holding another (or any, without resume) study."""
    mf = out / "manifest.json"
    if not mf.exists():
        if resume:
            raise StudyError(f"--resume: {out} holds no study (no manifest.json)")
        # the manifest is written last when a study is set up: part files without one are not ours to replace
        if any((out / "runs").glob("part-*.parquet")):
            raise StudyError(f"{out} holds part files but no manifest.json; choose another directory")
        return None
    try:
        manifest = json.loads(mf.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise StudyError(f"{mf} is damaged ({e}); move it away to start a new study there") from None
    if not resume:
        raise StudyError(f"{out} already holds a study; continue it with --resume (resume=True) or choose "
                         "another --out")
    if manifest.get("spec_hash") != study.spec_hash:
        raise StudyError(f"--resume: {out} holds a different study (spec hash {str(manifest.get('spec_hash'))[:12]}…, "
                         f"this one {study.spec_hash[:12]}…): same scenario, dispersions, runs, seed, sampling and "
                         "kept histories are needed")
    return dict(manifest)


def run(scenario: Any, runs: int | None = None, seed: int | None = None, out: str | pathlib.Path | None = None,
        client: Any = None, workers: int | None = None, scheduler: str | None = None,
        scheduler_file: str | None = None, chunk: int | None = None, sampling: str | None = None,
        resume: bool = False, progress: Callable[[int, int, int], Any] | None = None,
        max_in_flight: int | None = None, study_type: str = "flight") -> "MonteCarloResult":
    """Runs (or with ``resume`` continues) a Monte Carlo study and returns its result; ``study_type`` names the
    study type the runs are of (:func:`quatdyn.studies.framework.load_study`: a name or an import spec).

    ``scenario``: a study TOML file, its text, or a :class:`quatdyn.reentry.Scenario`. ``runs``, ``seed``,
    ``chunk``, ``sampling`` override the file's ``[montecarlo]`` values. ``client``: a ``distributed.Client`` to
    use (not closed); else ``scheduler``/``scheduler_file`` attach to a running cluster; else a LocalCluster of
    ``workers`` single-threaded processes (default: one per core) is started and closed. ``progress(done_runs,
    failed_runs, total_runs)`` is called as chunks complete. Everything is validated before anything runs or is
    written (:class:`SpecError`); an interrupted study raises :class:`StudyInterrupted` and keeps its
    complete part files.

    Examples
    --------
    >>> import tempfile
    >>> import quatdyn.montecarlo as mc
    >>> with tempfile.TemporaryDirectory() as d:
    ...     res = mc.run("examples/montecarlo_warhead.toml", runs=16, chunk=8, out=d, workers=2)
    ...     fp = res.summary()["footprint"]
    ...     n = len(res.runs)                             # the table is read from the study directory
    >>> n, sorted(fp)[:3]
    (16, ['bias', 'cep50', 'cep90'])
    """
    from quatdyn._core.files import write_text_atomic

    text, default_out = _study_text(scenario)
    study = load(text, runs=runs, seed=seed, chunk=chunk, sampling=sampling, study=study_type)
    if max_in_flight is not None and max_in_flight < 1:
        raise SpecError("max_in_flight must be >= 1")
    if workers is not None and workers < 1:
        raise SpecError(f"workers must be >= 1, got {workers}")
    outp = pathlib.Path(out) if out is not None else pathlib.Path("out/montecarlo") / default_out
    manifest = _check_out(outp, study, resume)
    if manifest is not None and manifest["chunk"] != study.chunk:
        if study.chunk_given:
            raise StudyError(f"--resume: the study in {outp} is chunked by {manifest['chunk']} runs, not "
                             f"{study.chunk}; resume it without --chunk")
        study = dataclasses.replace(study, chunk=int(manifest["chunk"]))
    figures = figure_columns(study)
    complete, done_runs, failed = complete_chunks(outp, study) if manifest is not None else (set(), 0, 0)
    n_todo = study.n_chunks - len(complete)
    spent = {"startup": 0.0, "sampling": 0.0, "runs": 0.0}
    # the cluster is reached before anything is written: a scheduler that cannot be reached leaves no study
    cl, owned = _client(client, workers, scheduler, scheduler_file) if n_todo else (None, [])
    try:
        set_up: Callable[[], None] | None = None
        if manifest is None:
            assert cl is not None  # a new study has every chunk to run
            if not study.chunk_given:  # the results do not depend on it: sized to the cluster reached
                study = dataclasses.replace(study, chunk=balanced_chunk(study.runs, sum(cl.nthreads().values())))
                n_todo = study.n_chunks
            manifest, nominal = _nominal_manifest(study, figures)
            set_up = functools.partial(_write_set_up, outp, study, text, manifest, nominal)
        frame = context_of(manifest)

        def started() -> None:
            """Once the first chunks are out: the new study's files (the nominal's time history among them,
            written while the workers run), then the first progress report."""
            if set_up is not None:
                set_up()
            if progress:
                progress(done_runs, failed, study.runs)

        t0 = time.perf_counter()  # the engine's own time, after any cluster start
        if n_todo:
            todo = (c for c in range(study.n_chunks) if c not in complete)
            spent = _execute(cl, study, outp, figures, frame, todo, len(complete), done_runs, failed, started,
                             progress, max_in_flight)
        else:
            try:
                started()
            except KeyboardInterrupt:
                raise StudyInterrupted(len(complete), study.n_chunks, outp) from None
    finally:
        for o in owned:
            o.close()
    result = read(outp)
    result.session = {"chunks_run": n_todo, "engine_wall_seconds": time.perf_counter() - t0,
                      "worker_sampling_seconds": spent["sampling"], "worker_run_seconds": spent["runs"],
                      "worker_startup_seconds": spent["startup"]}
    write_text_atomic(outp / "summary.json", json.dumps(jsonable({**result.summary(), "session": result.session}),
                                                        indent=1))
    return result


def _nominal_manifest(study: Study, figures: list[tuple[str, str, str]]) -> tuple[dict[str, Any], Any]:
    """A new study's manifest (the nominal's context — the flight study's impact frame, the footprint's origin —
    and its figures) and the nominal's result, from one run."""
    from quatdyn import __version__

    kind = study.study_type
    nom = kind.nominal(study.core, study.settings)
    # the flight study's context keeps its name of the format's first version
    context = {"impact_frame": nom.context} if study.study == "flight" else {"context": nom.context}
    return {"format": FORMAT, "version": __version__, "study": study.study, "spec_hash": study.spec_hash,
            "seed": study.seed, "runs": study.runs, "chunk": study.chunk, "n_chunks": study.n_chunks,
            "sampling": study.sampling,
            "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            **context, "nominal_stopped_by": nom.stopped_by,
            "nominal": jsonable({n: v for (n, _, _), v in zip(figures, nom.figures)}),
            "figures": [list(f) for f in figures], "main_figures": [f for f in kind.main_figures
                                                                    if f in {g[0] for g in figures}],
            "inputs": study.columns, "confidence": study.confidence}, nom.result


def _write_set_up(outp: pathlib.Path, study: Study, text: str, manifest: dict[str, Any], nominal: Any) -> None:
    """A new study's directory: the nominal's time history, the study, resolved scenario and spec, then the
    manifest last (a directory with part files but no manifest is not taken for a study)."""
    from quatdyn._core.files import write_text_atomic

    for sub in ("runs", "histories"):
        (outp / sub).mkdir(parents=True, exist_ok=True)
    nominal.to_parquet(outp / "nominal.parquet")
    write_text_atomic(outp / "study.toml", text)
    write_text_atomic(outp / "scenario.toml", study.resolved)
    write_text_atomic(outp / "spec.json", json.dumps(study.describe(), indent=1))
    write_text_atomic(outp / "manifest.json", json.dumps(manifest, indent=1))


class _CtrlC:
    """While the engine runs, SIGINT only sets a flag that the loop checks between results: a KeyboardInterrupt
    raised at an arbitrary point can land in a garbage-collector callback (Dask installs one), where Python
    prints and drops it. A second Ctrl-C interrupts at once. Only in the main thread (signals go there)."""

    def __init__(self) -> None:
        import signal
        import threading

        self.hit = False
        self.old: Any = None
        # a process started with SIGINT ignored (a script's background job) keeps it ignored
        if threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGINT) is not \
                signal.SIG_IGN:
            try:
                self.old = signal.signal(signal.SIGINT, self._on_sigint)
            except ValueError:  # not the main interpreter
                self.old = None

    def _on_sigint(self, signum: int, frame: Any) -> None:
        if self.hit:
            raise KeyboardInterrupt
        self.hit = True

    def check(self) -> None:
        if self.hit:
            raise KeyboardInterrupt

    def restore(self) -> None:
        import signal

        if self.old is not None:
            signal.signal(signal.SIGINT, self.old)
            self.old = None


def _execute(cl: Any, study: Study, out: pathlib.Path, figures: list[tuple[str, str, str]], frame: list[float] | None,
             todo: Iterator[int], written: int, done_runs: int, failed: int, started: Callable[[], None],
             progress: Callable[[int, int, int], Any] | None, max_in_flight: int | None) -> dict[str, float]:
    """Submits the chunks ``todo`` yields (lazily: a study of 10⁸ runs starts at once, in flat memory) with at
    most ``max_in_flight`` outstanding, writing each finished chunk's kept histories and then its part file (the
    chunk's "done" mark); ``started`` runs once the first chunks are out. Returns the seconds the workers spent
    starting up, sampling and running."""
    with needs("montecarlo", "Monte Carlo studies"):
        from distributed import as_completed

    from quatdyn import __version__

    threads = sum(cl.nthreads().values()) or 1
    limit = max_in_flight or max(4, 2 * threads + 2)
    tag = f"quatdyn-mc-{study.spec_hash[:12]}-{uuid.uuid4().hex[:8]}"
    pending = iter(todo)
    ac = as_completed()
    in_flight: dict[Any, int] = {}

    # the study (its parsed scenario, its dispersions) sent to every worker once, not pickled into each task
    shared = cl.scatter(study, broadcast=True, hash=False)

    def submit() -> None:
        c = next(pending, None)
        if c is not None:
            # unique keys: chunks are distinct calls Dask must not deduplicate; retried as is if a worker dies
            f = cl.submit(_run_chunk, shared, c, frame, __version__, key=f"{tag}-{c:06d}", pure=False)
            in_flight[f] = c
            ac.add(f)

    spent = {"startup": 0.0, "sampling": 0.0, "runs": 0.0}
    stop = _CtrlC()
    try:
        for _ in range(limit):
            submit()
        started()
        while in_flight:
            stop.check()
            ready = ac.next_batch(block=False)
            if not ready:
                time.sleep(0.01)  # workers hold queued tasks, so this wait never idles them
                continue
            for fut in ready:
                c = in_flight.pop(fut)
                try:
                    res = fut.result()
                except Exception as e:
                    raise StudyError(f"chunk {c} failed on a worker: {type(e).__name__}: {e}") from e
                fut.release()
                for k in spent:
                    spent[k] += res["seconds"][k]
                for rid, h in res["histories"].items():
                    j = rid - res["start"]
                    ok, why = res["status"][j]
                    row = {n: float(v) for (n, _, _), v in zip(figures, res["figures"][j])}
                    run_entry(h, rid, study, why if ok else "failed", row, {n: u for n, u, _ in figures}).to_parquet(
                        history_path(out, rid))
                write_part(out, study, figures, res)  # last: a part on disk means the whole chunk is
                written += 1
                done_runs += len(res["status"])
                failed += sum(1 for s in res["status"] if not s[0])
                if progress:
                    progress(done_runs, failed, study.runs)
                submit()
    except KeyboardInterrupt:
        raise StudyInterrupted(written, study.n_chunks, out) from None
    finally:
        stop.restore()
        for f in list(in_flight):
            f.cancel()
    return spent


def _study_text(scenario: Any) -> tuple[str, str]:
    """(study TOML text, default output directory name)."""
    from quatdyn.studies.flight import Scenario

    if isinstance(scenario, Scenario):
        return scenario.text, "study"
    if isinstance(scenario, pathlib.Path) or (isinstance(scenario, str) and "\n" not in scenario
                                              and scenario.endswith(".toml")):
        p = pathlib.Path(scenario)
        try:
            return p.read_text(encoding="utf-8"), p.stem
        except OSError as e:
            raise SpecError(f"cannot read study {p}: {e.strerror}") from None
    if isinstance(scenario, str):
        return scenario, "study"
    raise TypeError("scenario: a path, TOML text or a quatdyn.reentry.Scenario")


