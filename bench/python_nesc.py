#!/usr/bin/env python3
"""NESC check case 6 (a sphere with drag dropped from 30 000 ft over the rotating WGS-84 Earth, 30 s) through
``quatdyn.flight.run`` against JSBSim's Python package flying its ``ball`` model over the same 30 s at its default
rate (120 Hz), in the same run: wall time per run (best of 7), the ratio, and our agreement with the NESC band
at the settings timed. Goal (issue 17): at least 10× faster per run. Not a test: nothing asserts a time.
Run: make bench-python (installs jsbsim into the venv).
"""

from __future__ import annotations

import os
import tempfile
import time

from quatdyn import flight
from quatdyn.studies import nesc as _nesc
from quatdyn import reentry as rt

REPEATS = 7


def best(f: object, repeats: int = REPEATS) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()  # type: ignore[operator]
        times.append(time.perf_counter() - t0)
    return min(times)


def jsbsim_ball() -> tuple[float, int, float] | None:
    try:
        import jsbsim
    except ImportError:
        print("jsbsim is not installed (pip install jsbsim): no peer to compare with")
        return None
    with tempfile.TemporaryDirectory() as d:
        cwd = os.getcwd()
        os.chdir(d)  # the ball model asks for an output file; keep it out of the repository
        try:
            fdm = jsbsim.FGFDMExec(None)
            fdm.set_debug_level(0)
            fdm.load_model("ball")
            if hasattr(fdm, "disable_output"):
                fdm.disable_output()
            fdm["ic/h-sl-ft"] = 30000.0
            fdm["ic/lat-geod-deg"] = 0.0
            fdm["ic/long-gc-deg"] = 0.0
            for k in ("u", "v", "w"):
                fdm[f"ic/{k}-fps"] = 0.0
            fdm.run_ic()
            steps = 0

            def fly() -> None:
                nonlocal steps
                fdm.reset_to_initial_conditions(0)
                steps = 0
                while fdm.get_sim_time() < 30.0 - 1e-9:
                    fdm.run()
                    steps += 1

            t = best(fly)
            return t, steps, float(fdm["position/h-sl-ft"])
        finally:
            os.chdir(cwd)


def main() -> None:
    scenario = rt.Scenario(_nesc.scenario_path(6).read_text())
    t_ours = best(lambda: flight.run(scenario))
    r = flight.run(scenario)
    worst = max(_nesc.compare(6, r), key=lambda e: e.worst / e.tolerance)
    inside = all(e.passed for e in _nesc.compare(6, r))
    print("NESC case 6, 30 s (best of 7)")
    print(f"  quatdyn.flight.run   {t_ours * 1e3:8.3f} ms  {int(r.summary['n_steps']):5d} DOP853 steps, "
          f"{len(r)} samples at 0.1 s; inside the NESC band: {inside} "
          f"(closest to its edge: {worst.variable}, {worst.worst / worst.tolerance:.2g} of the allowed)")
    peer = jsbsim_ball()
    if peer is not None:
        t_jsb, steps, h = peer
        print(f"  JSBSim ball (Python) {t_jsb * 1e3:8.3f} ms  {steps:5d} steps at 120 Hz "
              f"({t_jsb / steps * 1e6:.2f} µs a step), h(30 s) = {h:.1f} ft")
        print(f"  ratio JSBSim / quatdyn: {t_jsb / t_ours:.1f}x (goal >= 10x)")


if __name__ == "__main__":
    main()
