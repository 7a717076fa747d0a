#!/usr/bin/env python3
"""Monte Carlo engine on this machine (issue 15's goals), quoted in docs/montecarlo.md. Not a test: nothing asserts.

1. Machinery overhead: a study of N warhead runs (examples/montecarlo_warhead.toml, 12 dispersions) on one worker:
   the engine's wall time against the seconds the worker spent inside the native chunk calls, both from the same
   run (so the shared machine's speed drifts cancel). Goal: < 5 % (cluster start-up reported apart: it does
   not grow with N). The same chunk calls made in this process, without Dask, are printed for comparison.
2. Scaling: the same study on 2 workers; goal ≥ 1.8× one worker.
3. Throughput: runs per second for 10⁴ warhead runs on 2 workers (``--large``; ≈ 5 min here).
4. Client memory: peak RSS of the client process over the whole call (the engine and the statistics streamed
   from the parts after it), for 10³, 10⁴, 10⁵ runs of a short flight (entry at 3 km, so the engine, not the
   physics, dominates); with ``--large`` also 10³ and 10⁶ runs of a 0.1 ms pebble drop (issue 31's goal: the
   peak at 10⁶ within 1.2× of that at 10³).
5. Per-task overhead: trivial tasks through the same bounded submit/as_completed loop; from it the number of
   workers one scheduler can keep busy at the default chunk.

Run: make bench-montecarlo (or python bench/python_montecarlo.py [--large] [--runs N]).
"""

from __future__ import annotations

import argparse
import logging
import pathlib
import shutil
import tempfile
import time


from quatdyn import _quatdyn as _k
from quatdyn import montecarlo as mc

ROOT = pathlib.Path(__file__).resolve().parent.parent
WARHEAD = (ROOT / "examples" / "montecarlo_warhead.toml").read_text(encoding="utf-8")
SHORT = """
[vehicle]
preset = "warhead"
[entry]
altitude = "3 km"
[output]
interval = "0.05 s"
[montecarlo]
seed = 1
chunk = 250
[dispersion.gamma]
key = "entry.flight_path_angle"
distribution = "normal"
sigma = "0.1 deg"
[dispersion.warhead_mass]
key = "vehicle.component.warhead.mass"
distribution = "normal"
sigma = "0.5 kg"
"""


#: a 20 m drop of a 1 kg pebble through an exponential atmosphere over a flat Earth: about 0.1 ms a run, so that
#: 10⁶ runs take a couple of minutes on two workers and the engine and the statistics, not the physics, dominate
PEBBLE = """
[vehicle]
model = "rigid"
name = "pebble"
mass = "1 kg"
inertia = { xx = "0.01 kg*m^2", yy = "0.01 kg*m^2", zz = "0.01 kg*m^2" }
reference_area = "0.01 m^2"
[aerodynamics]
model = "coefficients"
C_D = 0.5
[initial]
altitude = "20 m"
velocity_ned = ["5 m/s", "0 m/s", "0 m/s"]
[earth]
model = "flat"
rotating = false
[atmosphere]
model = "exponential"
[integrator]
rtol = 1e-6
atol = 1e-6
[output]
interval = "1 s"
[montecarlo]
seed = 1
chunk = 1000
[dispersion.cd]
key = "aerodynamics.C_D"
distribution = "normal"
sigma = 0.05
[dispersion.m]
key = "vehicle.mass"
distribution = "uniform"
low = "0.9 kg"
high = "1.1 kg"
"""


class PeakRss:
    """The client's peak RSS over a block, sampled every 20 ms by a thread (the statistics after the engine
    included, which no progress callback sees)."""

    def __enter__(self) -> "PeakRss":
        import threading

        self.peak = rss_mib()
        self.start = self.peak
        self._stop = threading.Event()

        def sample() -> None:
            while not self._stop.wait(0.02):
                self.peak = max(self.peak, rss_mib())

        self._thread = threading.Thread(target=sample, daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()
        self.peak = max(self.peak, rss_mib())


def rss_mib() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def cluster(n: int):  # type: ignore[no-untyped-def]
    import distributed

    c = distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                                 silence_logs=logging.ERROR)
    return c, distributed.Client(c)


def native_time(text: str, runs: int) -> float:
    """The runs' native time alone: the chunk calls of the study in this process."""
    s = mc.load(text, runs=runs)
    frame = list(_k.montecarlo_nominal(s.core._core, list(s.alpha_altitudes))[1])
    x = s.inputs(0, s.runs)
    t0 = time.perf_counter()
    for c in range(s.n_chunks):
        a, b = s.chunk_range(c)
        _k.montecarlo_chunk(s.core._core, list(s.setters), x[a:b].ravel().tolist(), frame, list(s.alpha_altitudes),
                            [None] * (b - a))
    return time.perf_counter() - t0


def timed_study(text: str, runs: int, client, tmp: pathlib.Path) -> tuple[float, dict]:  # type: ignore[no-untyped-def]
    """(wall time of the whole call, the engine's session timing)."""
    out = tmp / f"s{time.monotonic_ns()}"
    t0 = time.perf_counter()
    res = mc.run(text, runs=runs, out=out, client=client)
    wall = time.perf_counter() - t0
    shutil.rmtree(out)
    return wall, res.session


def per_task_overhead(client, n: int = 2000) -> float:  # type: ignore[no-untyped-def]
    from distributed import as_completed

    t0 = time.perf_counter()
    pending = iter(range(n))
    ac = as_completed()
    for _ in range(6):
        ac.add(client.submit(abs, next(pending), pure=False))
    for f in ac:
        f.result()
        i = next(pending, None)
        if i is not None:
            ac.add(client.submit(abs, i, pure=False))
    return (time.perf_counter() - t0) / n


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=600, help="runs for the overhead and scaling studies")
    ap.add_argument("--large", action="store_true",
                    help="also 10⁴ warhead runs on 2 workers, and client memory at 10⁶ pebble drops")
    ap.add_argument("--memory-max", type=int, default=100_000, help="largest N of the memory study")
    args = ap.parse_args()
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="quatdyn-mc-bench-"))
    try:
        n = args.runs
        native = native_time(WARHEAD, n)
        print(f"warhead study, {n} runs, 12 dispersions: the chunk calls in this process {native:.2f} s "
              f"({native / n * 1e3:.1f} ms per run, one core)")
        t0 = time.perf_counter()
        cl1, c1 = cluster(1)
        start1 = time.perf_counter() - t0
        timed_study(WARHEAD, 32, c1, tmp)  # the worker's imports happen once per process, not per study
        w1, s1 = timed_study(WARHEAD, n, c1, tmp)
        c1.close()
        cl1.close()
        busy = s1["worker_run_seconds"]
        eng = s1["engine_wall_seconds"]
        print(f"1 worker : {w1:.2f} s for the call, engine {eng:.2f} s, worker inside the runs {busy:.2f} s "
              f"(sampling {s1['worker_sampling_seconds']:.3f} s): machinery overhead {100 * (eng - busy) / busy:.2f} % "
              f"(goal < 5 %); nominal, files and statistics {w1 - eng:.2f} s; cluster start {start1:.2f} s")
        cl2, c2 = cluster(2)
        timed_study(WARHEAD, 32, c2, tmp)
        w2, s2 = timed_study(WARHEAD, n, c2, tmp)
        print(f"2 workers: {w2:.2f} s for the call, engine {s2['engine_wall_seconds']:.2f} s: speed-up "
              f"{s1['engine_wall_seconds'] / s2['engine_wall_seconds']:.2f}× one worker (goal ≥ 1.8×; whole call "
              f"{w1 / w2:.2f}×)")
        if args.large:
            w, s10 = timed_study(WARHEAD, 10_000, c2, tmp)
            print(f"10⁴ warhead runs on 2 workers: {w:.1f} s, {10_000 / w:.1f} runs/s "
                  f"(workers inside the runs {s10['worker_run_seconds'] / 10_000 * 1e3:.1f} ms per run)")
        ov = per_task_overhead(c2)
        chunk_s = 32 * native / n
        print(f"per-task overhead (trivial tasks, client + scheduler + worker, 2 workers): {ov * 1e3:.2f} ms; "
              f"a default chunk (32 runs) lasts {chunk_s:.2f} s, so one scheduler at this rate keeps about "
              f"{chunk_s / ov:.0f} single-threaded workers busy")
        for runs in (1_000, 10_000, 100_000):
            if runs > args.memory_max:
                break
            out = tmp / f"mem{runs}"
            t0 = time.perf_counter()
            with PeakRss() as m:
                mc.run(SHORT, runs=runs, out=out, client=c2)
            print(f"client peak RSS over a study of {runs:>7} short runs: {m.peak:7.1f} MiB "
                  f"(start {m.start:.1f} MiB; {time.perf_counter() - t0:.1f} s, "
                  f"{len(list((out / 'runs').glob('part-*')))} parts)")
            shutil.rmtree(out)
        if args.large:
            peaks = {}
            mc.run(PEBBLE, runs=1_000, out=tmp / "warm", client=c2)
            shutil.rmtree(tmp / "warm")
            for runs in (1_000, 1_000_000):
                out = tmp / f"pebble{runs}"
                t0 = time.perf_counter()
                with PeakRss() as m:
                    res = mc.run(PEBBLE, runs=runs, out=out, client=c2)
                peaks[runs] = m.peak
                print(f"client peak RSS over a study of {runs:>9} pebble drops: {m.peak:7.1f} MiB (start "
                      f"{m.start:.1f} MiB; {time.perf_counter() - t0:.1f} s, {res.manifest['n_chunks']} parts; "
                      f"statistics streamed from them)", flush=True)
                shutil.rmtree(out)
            print(f"  10⁶ / 10³: {peaks[1_000_000] / peaks[1_000]:.3f}× (goal ≤ 1.2×)")
        c2.close()
        cl2.close()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
