"""The ``quatdyn`` command line: ``quatdyn accuracy`` (seed 001's kinematics comparison), ``quatdyn track`` (the
radar tracker), ``quatdyn reentry`` (the re-entry cone study, ``--report`` for plots, animations and HTML),
``quatdyn montecarlo`` (dispersion studies on Dask) and ``quatdyn view`` (the same views of saved results).

Examples
--------
>>> import subprocess, sys
>>> done = subprocess.run([sys.executable, "-m", "quatdyn", "view", "no-such.parquet"], capture_output=True, text=True)
>>> done.returncode, done.stderr.strip()                    # bad input: exit status 2 and one line
(2, 'quatdyn: error: no such result file: no-such.parquet')
"""

from __future__ import annotations

__all__ = ["main"]

import argparse
import math
import pathlib
import sys
from typing import Any, Sequence

import numpy as np

from quatdyn.errors import InputError, ResultFileError
from quatdyn._core.extras import needs


def _accuracy(args: argparse.Namespace) -> int:
    from quatdyn.dynamics import kinematics_accuracy
    from quatdyn.views.plotting import plot_kinematics_accuracy

    from quatdyn._core.files import refuse_existing

    refuse_existing([pathlib.Path(args.out) / "kinematics_accuracy.png"], args.force)
    res = kinematics_accuracy(t_end=args.t_end, dt=args.dt, stabilization=args.gain)
    print(f"torque-free tumbling body, RK4 at dt = {args.dt} s for {args.t_end} s "
          f"(pitch reaches {np.degrees(np.max(np.abs(res['pitch']))):.2f} deg)")
    print(f"{'kinematics':<26} {'max attitude error (rad)':>25} {'final constraint error':>24}")
    for key, label in (("quaternion", "quaternion, k = 0"), ("quaternion_stabilized", f"quaternion, k = {args.gain}"),
                       ("dcm", "direction cosines"), ("euler", "yaw-pitch-roll")):
        r = res[key]
        c = "-" if r["constraint_error"] is None else f"{abs(r['constraint_error'][-1]):.3e}"
        print(f"{label:<26} {np.nanmax(r['attitude_error']):>25.3e} {c:>24}")
    out = plot_kinematics_accuracy(res, pathlib.Path(args.out) / "kinematics_accuracy.png")
    print(f"wrote {out}")
    return 0


def _track(args: argparse.Namespace) -> int:
    from quatdyn.studies import track_demo as demo

    from quatdyn._core.files import refuse_existing

    refuse_existing([pathlib.Path(args.out) / n for n in ("tracking_errors.png", "tracking_consistency.png")],
                    args.force)
    res = demo.simulate_tracks(runs=args.runs)
    for line in demo.summary(res):
        print(line)
    for p in demo.plot(res, args.out):
        print(f"wrote {p}")
    return 0


def _attitude(args: argparse.Namespace) -> int:
    from quatdyn.studies import attitude_demo as demo

    from quatdyn._core.files import refuse_existing

    refuse_existing([pathlib.Path(args.out) / n for n in ("attitude_estimate.png", "attitude_consistency.png")],
                    args.force)
    res = demo.simulate(runs=args.runs, duration=args.duration)
    for line in demo.summary(res):
        print(line)
    for p in demo.plot(res, args.out):
        print(f"wrote {p}")
    return 0


def _study(args: argparse.Namespace) -> Any:
    """The study type a command runs: its own (``quatdyn reentry``, ``quatdyn fly``) or ``--study``."""
    from quatdyn.studies import framework

    return framework.load_study(getattr(args, "study", None) or args.study_name)


def _run_study(args: argparse.Namespace) -> int:
    """``quatdyn <verb>`` and ``quatdyn run --study``: a study's scenario run (each of its cases), the summary
    table, the result files and, with --report, its views — the same for every study."""
    import time

    with needs("study", "the quatdyn command line"):
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TaskID, TextColumn, TimeElapsedColumn

    from quatdyn._core.files import refuse_existing, writable_dir
    from quatdyn.studies.framework import file_stem

    kind = _study(args)
    if args.report:  # refuse before anything runs or is written
        from quatdyn.views.report import check_view_options

        check_view_options(args.video, args.frames, args.exaggerate)
    scenario = kind.load_file(args.scenario) if args.scenario else kind.default_scenario()
    if scenario is None:
        raise InputError(f"the {kind.name} study needs a scenario file")
    requested = getattr(args, "case", None)
    if args.show_scenario:
        print(kind.resolved(scenario, None if requested in (None, "all") else requested), end="")
        return 0
    cases = kind.cases(scenario, requested, has_file=bool(args.scenario))
    names = [kind.case_name(scenario, c) for c in cases]
    stems = [file_stem(n) for n in names]
    out = writable_dir(args.out or pathlib.Path("out") / kind.name / stems[0])  # before the runs, not after them
    if args.format is None:
        formats = kind.formats(scenario)
    else:
        formats = ("parquet", "csv") if args.format == "all" else (args.format,)
    refuse_existing([out / f"{s}{ext}" for s in stems
                     for ext in [f".{f}" for f in formats] + [".scenario.toml", ".summary.json"]]
                    + ([out / "report.html"] if args.report else []), args.force)
    console = Console()
    results = []
    with Progress(TextColumn("[bold]{task.description:<8}"), BarColumn(), TextColumn("{task.fields[now]:>10}"),
                  TimeElapsedColumn(), console=console, transient=False) as bar:
        for case, name in zip(cases, names):
            total, _ = kind.progress_total(scenario, case)
            task = bar.add_task(name, total=total, now="")

            def progress(done: float, shown: str, task: TaskID = task) -> None:
                bar.update(task, completed=done, now=shown)

            t0 = time.perf_counter()
            res = kind.run(scenario, case, progress)
            bar.update(task, completed=total, now=f"{(time.perf_counter() - t0) * 1e3:6.1f} ms")
            results.append(res)
    _finish(kind, results, out, formats, args, console, kind.heading(scenario))
    return 0


def _finish(kind: Any, results: list[Any], out: pathlib.Path, formats: tuple[str, ...], args: argparse.Namespace,
            console: Any, title: str) -> None:
    """The summary table, the result files and (with --report) the views of finished runs."""
    from rich.table import Table

    table = Table(title=title, show_lines=False)
    table.add_column("quantity")
    table.add_column("unit")
    for r in results:
        table.add_column(r.case, justify="right")
    for label, unit, cells in kind.summary_rows(results):
        table.add_row(label, unit, *cells)
    console.print(table)
    for r in results:
        console.print(f"{r.case}: stopped by {r.stop_description}")
        for p in r.write(out, formats):
            console.print(f"  wrote {p}")
    if args.report:
        _views(kind, results, out, args, console)


def _views(kind: Any, results: list[Any], out: pathlib.Path, args: argparse.Namespace, console: Any) -> pathlib.Path:
    """The study's plots, animations and report.html of ``results`` into ``out``."""
    from quatdyn.studies.framework import ViewOptions

    options = ViewOptions(video=args.video, frames=args.frames, exaggerate=args.exaggerate, log=_dim(console))
    return _listed(console, kind.views(results, out, options))


def _dim(console: Any) -> Any:
    """A progress logger printing through a rich Console, its text taken literally."""
    with needs("study", "the quatdyn command line"):
        from rich.markup import escape

    return lambda m: console.print(f"[dim]{escape(m)}[/dim]")


def _listed(console: Any, written: list[pathlib.Path]) -> pathlib.Path:
    """Prints the files written and the report's address (the last of them); returns the report."""
    for p in written:
        console.print(f"  wrote {p}")
    report = written[-1]
    console.print(f"report: {report.resolve().as_uri()}")
    return report


def _montecarlo(args: argparse.Namespace) -> int:
    import time

    with needs("study", "the quatdyn command line"):
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from quatdyn.studies import montecarlo as mc

    console = Console()
    if args.rerun is not None:
        out = pathlib.Path(args.out) if args.out else pathlib.Path("out/montecarlo") / pathlib.Path(args.scenario).stem
        entry, figures, same = mc.rerun(out, args.rerun)
        (out / "rerun").mkdir(exist_ok=True)
        path = entry.to_parquet(out / "rerun" / f"run-{args.rerun:06d}.parquet")
        shown = [n for n in ("downrange", "crossrange", "peak_axial_load") if n in figures] or list(figures)[:3]
        console.print(f"run {args.rerun}: {entry.stop_description}, {len(entry)} samples; "
                      + ", ".join(f"{n} {figures[n]:.6g} {entry.summary_units.get(n, '')}".rstrip() for n in shown))
        verdict = {True: "yes, bit for bit", False: "NO", None: "not compared (its chunk is not written yet)"}
        console.print(f"  identical to the study's row: {verdict[same]}")
        console.print(f"  wrote {path}  (view it with: quatdyn view {path})")
        return 0
    t0 = time.perf_counter()
    # the bar appears with the engine's first report, after the study is validated and set up: a bad spec is
    # one line on its own
    bar = Progress(TextColumn("[bold]runs"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[failed]}"),
                   TextColumn("{task.fields[rate]}"), TimeRemainingColumn(), console=console)
    task = bar.add_task("runs", total=None, failed="", rate="")
    first: list[float] = []  # runs already done (a resume) and when the engine reported first

    def progress(done: int, failed: int, total: int) -> None:
        if not first:
            first.extend((done, time.perf_counter()))
            bar.start()
        el = time.perf_counter() - first[1]
        rate = (done - first[0]) / el if el > 0 else 0.0
        bar.update(task, completed=done, total=total, failed=f"{failed} failed",
                   rate=f"{rate:6.1f} runs/s" if done > first[0] else "")

    try:
        res = mc.run(args.scenario, runs=args.runs, seed=args.seed, out=args.out, workers=args.workers,
                     scheduler=args.scheduler, scheduler_file=args.scheduler_file, chunk=args.chunk,
                     resume=args.resume, progress=progress, study_type=args.study)
    except mc.StudyInterrupted as e:
        bar.stop()
        print(f"quatdyn: {e}", file=sys.stderr)
        return 130
    finally:
        bar.stop()
    wall = time.perf_counter() - t0
    from quatdyn.studies.montecarlo.report import _main, summary_rows

    with needs("study", "the quatdyn command line"):
        from rich.table import Table

    s = res.summary()
    table = Table(title=f"Monte Carlo: {s['runs']} runs, {s['failed']} failed ({wall:.1f} s)")
    for h in ("figure", "unit", "mean", "σ", "p1", "p50", f"p99 [{res.confidence * 100:g} % interval]"):
        table.add_column(h, justify="left" if h in ("figure", "unit") else "right")
    for row in summary_rows(s, _main(res)):
        table.add_row(*row[:7])  # min and max are in summary.json and the report
    console.print(table)
    fp = s["footprint"]
    if "cep50" in fp:
        console.print(f"footprint: CEP50 {fp['cep50'][0]:.1f} m [{fp['cep50'][1]:.1f}, {fp['cep50'][2]:.1f}], "
                      f"CEP90 {fp['cep90'][0]:.1f} m; mean impact {fp['bias']:.1f} m from the nominal; "
                      f"99 % ellipse {fp['ellipses'][2]['semi_axes'][0]:.1f} × {fp['ellipses'][2]['semi_axes'][1]:.1f} m")
    se = res.session
    if se.get("chunks_run"):
        busy = se["worker_run_seconds"] + se["worker_sampling_seconds"] + se["worker_startup_seconds"]
        console.print(f"engine: {se['engine_wall_seconds']:.1f} s for {se['chunks_run']} chunks; workers spent "
                      f"{se['worker_run_seconds']:.2f} s running, {se['worker_sampling_seconds']:.2f} s sampling and "
                      f"{se['worker_startup_seconds']:.2f} s starting up (their one-time imports; "
                      f"{busy / max(se['engine_wall_seconds'], 1e-9):.2f} worker-seconds per second)")
    console.print(f"wrote {res.path}/ (runs/: {res.manifest['n_chunks']} Parquet parts; summary.json)")
    if args.report:
        from quatdyn.studies.montecarlo.report import write_report

        for p in write_report(res, res.path, log=_dim(console)):
            console.print(f"  wrote {p}")
    return 0


def _view(args: argparse.Namespace) -> int:
    with needs("study", "the quatdyn command line"):
        from rich.console import Console

    from quatdyn.studies import framework
    from quatdyn.views.report import check_view_options, result_kind, write_attitude_views

    check_view_options(args.video, args.frames, args.exaggerate)
    paths = [pathlib.Path(p) for p in args.results]
    for p in paths:
        if not p.is_file():
            raise ResultFileError(f"no such result file: {p}", path=str(p))
    kinds = [result_kind(p) for p in paths]
    out = pathlib.Path(args.out) if args.out else paths[0].parent / f"{paths[0].stem}_view"
    from quatdyn._core.files import refuse_existing

    refuse_existing([out / "report.html"], args.force)
    console = Console()
    if "attitude" in kinds:
        if len(paths) > 1:
            raise InputError("attitude results are viewed one at a time (re-entry results can be overlaid)")
        from quatdyn.dynamics import read_attitude_result

        res, inertia = read_attitude_result(paths[0])
        report = _listed(console, write_attitude_views(res, out, inertia, video=args.video, n_frames=args.frames,
                                                       title=paths[0].stem, log=_dim(console)))
    else:
        results = [framework.read_result(p, args.study) for p in paths]
        studies = {r.study for r in results}
        if len(studies) > 1:
            raise InputError(f"results of different studies ({', '.join(sorted(studies))}) are viewed apart")
        report = _views(framework.load_study(args.study or results[0].study), results, out, args, console)
    if args.open:
        import webbrowser

        if not webbrowser.open(report.resolve().as_uri()):
            print(f"quatdyn: no browser to open; the report is {report}", file=sys.stderr)
    return 0


def _add_view_options(p: argparse.ArgumentParser) -> None:
    from quatdyn.views.report import VIDEO_CHOICES

    p.add_argument("--video", choices=VIDEO_CHOICES, default="auto",
                   help="animations per case: GIF, and MP4 when an ffmpeg is found (auto); gif, mp4, all or none")
    p.add_argument("--frames", type=int, default=150,
                   help="animation frames over the whole flight (GIF/MP4 at 15 frames/s; default 150, 10 s)")
    p.add_argument("--exaggerate", type=float, default=1.0,
                   help="draw the cone's tilt from the velocity K times larger in the animations (1-100; default 1)")


def _add_run_outputs(p: argparse.ArgumentParser) -> None:
    """The options of a command that runs scenarios and writes their results (reentry, fly)."""
    p.add_argument("--format", choices=["all", "parquet", "csv"], default=None,
                   help="time-series file format (default: the scenario's output.formats, parquet and csv)")
    p.add_argument("--show-scenario", action="store_true",
                   help="print the scenario with every default filled in (a starting point for your own) and exit")
    p.add_argument("--report", action="store_true",
                   help="also write PNG plots, animations and one self-contained report.html into --out")
    _add_view_options(p)
    _add_force(p)


def _add_force(p: argparse.ArgumentParser) -> None:
    p.add_argument("--force", action="store_true",
                   help="replace result files that already exist in --out (without it the command refuses)")


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {v}")
    return v


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (v > 0 and math.isfinite(v)):
        raise argparse.ArgumentTypeError(f"must be positive and finite, got {text}")
    return v


def _attitude_duration(text: str) -> float:
    from quatdyn.studies.attitude_demo import MAX_DURATION, MIN_DURATION

    v = _positive_float(text)
    if v < MIN_DURATION:
        raise argparse.ArgumentTypeError(f"must be at least {MIN_DURATION:g} s (the filter starts from the first sun "
                                         "and field pair at 0.5 s and needs each sensor once after it), got {text}")
    if v > MAX_DURATION:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_DURATION:g} s (one day at 10 Hz; memory grows with "
                                         f"the duration), got {text}")
    return v


def main(argv: Sequence[str] | None = None) -> int:
    """The ``quatdyn`` command with ``argv`` (default: ``sys.argv[1:]``); returns the exit status: 0 on success, 2 with one line on standard error for bad input or a failed run (``--debug`` shows the traceback instead).

    Examples
    --------
    >>> from quatdyn.cli import main
    >>> main(["view", "no-such-result.parquet"])               # the one-line error goes to stderr
    2
    """
    p = argparse.ArgumentParser(prog="quatdyn", description="quaternion rigid-body toolkit")
    p.add_argument("--debug", action="store_true", help="show the traceback of an error instead of one line")
    sub = p.add_subparsers(dest="command", required=True)
    a = sub.add_parser("accuracy", help="quaternion vs DCM vs Euler-angle kinematics (seed 001), with a PNG plot")
    a.add_argument("--t-end", type=float, default=600.0, help="run length (s)")
    a.add_argument("--dt", type=float, default=0.02, help="RK4 step (s)")
    a.add_argument("--gain", type=float, default=1.0, help="stabilizing gain k (1/s)")
    a.add_argument("--out", default="out", help="output directory")
    _add_force(a)
    a.set_defaults(run=_accuracy)
    t = sub.add_parser("track", help="seed 001's radar tracker on a ballistic target, each filter form, PNG plots")
    t.add_argument("--runs", type=_positive_int, default=30, help="Monte Carlo runs per form")
    t.add_argument("--out", default="out", help="output directory")
    _add_force(t)
    t.set_defaults(run=_track)
    e = sub.add_parser("attitude", help="the MEKF on a tumbling spacecraft (gyro, star tracker, sun sensor, "
                       "magnetometer): estimate vs truth with ±3σ, NEES/NIS against χ² bands, PNG plots")
    e.add_argument("--runs", type=_positive_int, default=20, help="Monte Carlo runs")
    e.add_argument("--duration", type=_attitude_duration, default=1200.0,
                   help="simulated time per run (s), from 2 s to one day")
    e.add_argument("--out", default="out", help="output directory")
    _add_force(e)
    e.set_defaults(run=_attitude)
    r = sub.add_parser("reentry", help="seed 001's re-entry cone study: 6-DOF entries, summary, Parquet/CSV outputs")
    r.add_argument("--case", choices=["empty", "window", "warhead", "all"], default=None,
                   help="preset vehicle(s) to fly (default: all three, or the scenario's vehicle with --scenario)")
    r.add_argument("--scenario", default=None, help="TOML scenario file (units explicit; see docs/reentry.md)")
    r.add_argument("--out", default="out/reentry", help="output directory")
    _add_run_outputs(r)
    r.set_defaults(run=_run_study, study_name="reentry")
    f = sub.add_parser("fly", help="any vehicle's 6-DOF flight from a scenario (rigid or sphere-cone; "
                       "docs/flight.md): summary, Parquet/CSV outputs, report")
    f.add_argument("scenario", help="TOML scenario file (units explicit; see docs/flight.md)")
    f.add_argument("--out", default=None, help="output directory (default: out/flight/<vehicle name>)")
    _add_run_outputs(f)
    f.set_defaults(run=_run_study, study_name="flight")
    nv = sub.add_parser("navigate", help="strapdown INS and INS/GNSS on a trajectory against its exact truth "
                        "(docs/navigation.md): errors against 3σ, NIS, Parquet/CSV outputs, report")
    nv.add_argument("scenario", nargs="?", default=None, help="TOML scenario file (default: the study's own flight)")
    nv.add_argument("--out", default=None, help="output directory (default: out/navigation/<title>)")
    _add_run_outputs(nv)
    nv.set_defaults(run=_run_study, study_name="navigation")
    g = sub.add_parser("run", help="any study's scenario (--study: a registered study, MODULE:NAME or FILE.py:NAME; "
                       "docs/architecture.md): summary, Parquet/CSV outputs, report")
    g.add_argument("scenario", help="the study's TOML scenario file")
    g.add_argument("--study", required=True, help="the study: flight, reentry, MODULE:NAME or FILE.py:NAME")
    g.add_argument("--case", default=None, help="the study's case to run (the re-entry study's: a preset or all)")
    g.add_argument("--out", default=None, help="output directory (default: out/<study>/<case>)")
    _add_run_outputs(g)
    g.set_defaults(run=_run_study, study_name=None)
    m = sub.add_parser("montecarlo", help="dispersion study of a scenario on Dask: runs table, footprint, statistics")
    m.add_argument("scenario", help="study TOML: a scenario with [montecarlo] and [dispersion.NAME] tables")
    m.add_argument("--runs", type=int, default=None, help="number of runs (default: montecarlo.runs)")
    m.add_argument("--seed", type=int, default=None, help="seed (default: montecarlo.seed)")
    m.add_argument("--chunk", type=int, default=None, help="runs per Dask task (default: montecarlo.chunk, 32)")
    m.add_argument("--out", default=None, help="study directory (default: out/montecarlo/<scenario name>)")
    m.add_argument("--workers", type=int, default=None, help="local worker processes (default: one per core)")
    m.add_argument("--scheduler", default=None, help="address of a running Dask scheduler, e.g. tcp://host:8786")
    m.add_argument("--scheduler-file", default=None, help="a Dask scheduler file (dask scheduler --scheduler-file)")
    m.add_argument("--resume", action="store_true", help="continue the study in --out: keep complete parts")
    m.add_argument("--rerun", type=int, default=None, metavar="ID",
                   help="replay run ID of the study in --out alone, with its full time history")
    m.add_argument("--report", action="store_true", help="also write PNG plots and report.html into the study")
    m.add_argument("--study", default="flight",
                   help="the study the runs are of (default flight: any vehicle's scenario; MODULE:NAME or FILE.py:NAME)")
    m.set_defaults(run=_montecarlo)
    v = sub.add_parser("view", help="plots, animations and report.html for saved results (Parquet)")
    v.add_argument("results", nargs="+",
                   help="result files: written by `quatdyn reentry` (several are overlaid) or one "
                   "AttitudeResult.to_parquet file")
    v.add_argument("--out", default=None, help="output directory (default: <first result>_view beside it)")
    v.add_argument("--open", action="store_true", help="open report.html in the default web browser")
    v.add_argument("--study", default=None,
                   help="the study that wrote the results (default: the one their files name; MODULE:NAME or FILE.py:NAME)")
    _add_view_options(v)
    _add_force(v)
    v.set_defaults(run=_view)
    args = p.parse_args(argv)
    try:
        return int(args.run(args))
    except (ValueError, ImportError, OSError) as e:
        if args.debug:
            raise
        print(f"quatdyn: error: {_one_line(e)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        if args.debug:
            raise
        print("quatdyn: interrupted", file=sys.stderr)
        return 130


def _one_line(e: BaseException) -> str:
    """An error as one line: a scenario error as FILE:LINE:COLUMN: the parser's last line (its verdict); anything
    else with its line breaks folded."""
    from quatdyn.errors import ScenarioError

    if isinstance(e, OSError) and e.strerror:
        return f"{e.filename + ': ' if e.filename else ''}{e.strerror}"
    text = str(e)
    if isinstance(e, ScenarioError) and (e.line is not None or e.file is not None):
        # file, line and key each once: FILE:LINE:COLUMN: KEY: REASON (the key left out where the reason names it)
        where = ":".join(str(x) for x in (e.file, e.line, e.column) if x is not None)
        key = f"{e.key}: " if e.key and not e.reason.startswith(e.key) else ""
        return f"{where}: {key}{e.reason}"
    return " ".join(part.strip() for part in text.splitlines() if part.strip())


if __name__ == "__main__":
    sys.exit(main())
