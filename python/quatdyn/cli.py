"""The ``quatdyn`` command line. ``quatdyn accuracy`` runs seed 001's kinematics comparison."""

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
    args = p.parse_args(argv)
    try:
        return int(args.run(args))
    except (ValueError, ImportError) as e:
        print(f"quatdyn: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
