"""The ``quatdyn`` command line: ``quatdyn accuracy`` (seed 001's kinematics comparison), ``quatdyn track`` (the
radar tracker) and ``quatdyn reentry`` (the re-entry cone study)."""

from __future__ import annotations

import argparse
import pathlib
import sys
from typing import Sequence

import numpy as np


def _accuracy(args: argparse.Namespace) -> int:
    from .dynamics import kinematics_accuracy
    from .plotting import plot_kinematics_accuracy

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
    from . import _track_demo as demo

    res = demo.simulate_tracks(runs=args.runs)
    for line in demo.summary(res):
        print(line)
    for p in demo.plot(res, args.out):
        print(f"wrote {p}")
    return 0


_SUMMARY_ROWS = [
    # (label, summary key, unit shown, scale)
    ("mass", "mass", "kg", 1.0),
    ("CG aft of nose", "cg_station", "m", 1.0),
    ("CG off axis", "cg_offset", "mm", 1e3),
    ("I1/I2/I3 (principal)", None, "kg m^2", 1.0),
    ("principal-axis tilt", "principal_axis_tilt", "deg", 1.0),
    ("static margin", "static_margin", "cal", 1.0),
    ("m/(C_A S)", "ballistic_coefficient", "kg/m^2", 1.0),
    ("trim angle", "trim_angle", "deg", 1.0),
    ("peak deceleration", "peak_axial_load", "g", 1.0),
    ("  at altitude", "peak_axial_load_altitude", "km", 1e-3),
    ("peak q", "peak_dynamic_pressure", "kPa", 1e-3),
    ("  at altitude", "peak_dynamic_pressure_altitude", "km", 1e-3),
    ("  spin rate", "spin_at_peak_q", "Hz", 1.0),
    ("  pitch frequency", "pitch_frequency_at_peak_q", "Hz", 1.0),
    ("roll resonance", "roll_resonance_altitude", "km", 1e-3),
    ("α envelope 60 km", "alpha_envelope_60km", "deg", 1.0),
    ("α envelope 30 km", "alpha_envelope_30km", "deg", 1.0),
    ("α envelope 10 km", "alpha_envelope_10km", "deg", 1.0),
    ("speed at end", "final_speed", "m/s", 1.0),
    ("flight time", "flight_time", "s", 1.0),
    ("end latitude", "final_latitude", "deg", 1.0),
    ("end longitude", "final_longitude", "deg", 1.0),
    ("integrator steps", "n_steps", "", 1.0),
]


def _fmt(v: float) -> str:
    if v != v:
        return "-"
    a = abs(v)
    if a >= 1e4 or (0 < a < 1e-3):
        return f"{v:.4g}"
    return f"{v:.4f}" if a < 10 else f"{v:.1f}" if a < 1000 else f"{v:.0f}"


def _reentry(args: argparse.Namespace) -> int:
    import time

    from rich.console import Console
    from rich.progress import BarColumn, Progress, TaskID, TextColumn, TimeElapsedColumn
    from rich.table import Table

    from . import reentry as rt

    scenario = rt.Scenario.from_file(args.scenario) if args.scenario else rt.Scenario()
    if args.show_scenario:
        case = None if args.case in (None, "all") else args.case
        print(scenario.resolved(case), end="")
        return 0
    if args.case == "all" or (args.case is None and not args.scenario):
        cases: list[str | None] = list(rt.PRESETS)
    elif args.case is None:
        cases = [None]
    else:
        cases = [args.case]
    out = pathlib.Path(args.out)
    console = Console()
    results = []
    with Progress(TextColumn("[bold]{task.description:<8}"), BarColumn(), TextColumn("{task.fields[alt]:>9}"),
                  TimeElapsedColumn(), console=console, transient=False) as bar:
        for case in cases:
            info = scenario.info(case)
            h0, h1 = float(info["entry_altitude"]), float(info["stop_altitude"])
            label = case or str(info["name"])
            task = bar.add_task(label, total=h0 - h1, alt="")

            def progress(t: float, h: float, task: TaskID = task) -> None:
                bar.update(task, completed=max(0.0, h0 - h), alt=f"{h / 1e3:6.1f} km")

            t0 = time.perf_counter()
            res = rt.run(scenario, case, progress=progress)
            wall = time.perf_counter() - t0
            bar.update(task, completed=h0 - h1, alt=f"{wall * 1e3:5.0f} ms")
            results.append(res)
    table = Table(title="re-entry cone study (seed 001)", show_lines=False)
    table.add_column("quantity")
    table.add_column("unit")
    for r in results:
        table.add_column(r.case, justify="right")
    for label, key, unit, scale in _SUMMARY_ROWS:
        if key is None:
            cells = ["/".join(f"{r.summary[f'principal_moment_{i}']:.3g}" for i in (1, 2, 3)) for r in results]
        else:
            cells = [_fmt(r.summary.get(key, float("nan")) * scale) for r in results]
        table.add_row(label, unit, *cells)
    console.print(table)
    for r in results:
        stop = {"altitude": "impact" if r.summary.get("final_altitude", 1.0) == 0.0 else "stop altitude",
                "mach": "Mach floor", "time": "time limit"}[r.stopped_by]
        console.print(f"{r.case}: stopped by {stop}")
        if args.format is None:
            formats = tuple(scenario.info()["formats"])
        else:
            formats = ("parquet", "csv") if args.format == "all" else (args.format,)
        for p in r.write(out, formats):
            console.print(f"  wrote {p}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="quatdyn", description="quaternion rigid-body toolkit")
    sub = p.add_subparsers(dest="command", required=True)
    a = sub.add_parser("accuracy", help="quaternion vs DCM vs Euler-angle kinematics (seed 001), with a PNG plot")
    a.add_argument("--t-end", type=float, default=600.0, help="run length (s)")
    a.add_argument("--dt", type=float, default=0.02, help="RK4 step (s)")
    a.add_argument("--gain", type=float, default=1.0, help="stabilizing gain k (1/s)")
    a.add_argument("--out", default="out", help="output directory")
    a.set_defaults(run=_accuracy)
    t = sub.add_parser("track", help="seed 001's radar tracker on a ballistic target, each filter form, PNG plots")
    t.add_argument("--runs", type=int, default=30, help="Monte Carlo runs per form")
    t.add_argument("--out", default="out", help="output directory")
    t.set_defaults(run=_track)
    r = sub.add_parser("reentry", help="seed 001's re-entry cone study: 6-DOF entries, summary, Parquet/CSV outputs")
    r.add_argument("--case", choices=["empty", "window", "warhead", "all"], default=None,
                   help="preset vehicle(s) to fly (default: all three, or the scenario's vehicle with --scenario)")
    r.add_argument("--scenario", default=None, help="TOML scenario file (units explicit; see docs/reentry.md)")
    r.add_argument("--out", default="out/reentry", help="output directory")
    r.add_argument("--format", choices=["all", "parquet", "csv"], default=None,
                   help="time-series file format (default: the scenario's output.formats, parquet and csv)")
    r.add_argument("--show-scenario", action="store_true",
                   help="print the scenario with every default filled in (a starting point for your own) and exit")
    r.set_defaults(run=_reentry)
    args = p.parse_args(argv)
    try:
        return int(args.run(args))
    except (ValueError, ImportError) as e:
        print(f"quatdyn: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
