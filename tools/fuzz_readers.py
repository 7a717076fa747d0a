"""Mutation fuzzing of the result readers (`make fuzz`; a short run in `make test`): small valid re-entry and
attitude Parquet files with bytes flipped, cut, inserted and overwritten, read back with the public readers.
Every outcome must be the result or a `quatdyn.ResultFileError`; any other exception (a JSONDecodeError from
damaged metadata, a TypeError from a column of the wrong type, …) is a bug and is saved under
fuzz/regressions/readers/ before the run fails.

    python tools/fuzz_readers.py --runs 1000000 [--seed 1]
"""

from __future__ import annotations

import argparse
import hashlib
import pathlib
import random
import sys
import tempfile
import time

import numpy as np

import quatdyn
from quatdyn import dynamics as dyn
from quatdyn import reentry as rt

ROOT = pathlib.Path(__file__).resolve().parents[1]
REGRESSIONS = ROOT / "fuzz" / "regressions" / "readers"


def originals(tmp: pathlib.Path) -> dict[str, bytes]:
    res = rt.run('[output]\ninterval = "20 s"\n[integrator]\nrtol = 1e-5\natol = 1e-5\n', case="empty")
    res.to_parquet(tmp / "entry.parquet")
    att = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.2, 0.3], (0.0, 1.0), t_eval=np.linspace(0, 1, 5))
    att.to_parquet(tmp / "attitude.parquet", inertia=[1.0, 2.0, 3.0])
    return {"entry": (tmp / "entry.parquet").read_bytes(), "attitude": (tmp / "attitude.parquet").read_bytes()}


def mutate(data: bytes, rng: random.Random) -> bytes:
    b = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        if not b:
            break
        i = rng.randrange(len(b))
        op = rng.randrange(5)
        if op == 0:
            b[i] ^= 1 << rng.randrange(8)
        elif op == 1:
            b[i] = rng.randrange(256)
        elif op == 2:
            del b[i:i + rng.randint(1, 16)]
        elif op == 3:
            b[i:i] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
        else:  # the footer (metadata, schema) is where most structure is
            j = max(0, len(b) - rng.randint(1, 600))
            b[j] ^= 1 << rng.randrange(8)
    return bytes(b)


READERS = {"entry": rt.read_result, "attitude": dyn.read_attitude_result}


def run(runs: int, seed: int, quiet: bool = False) -> int:
    rng = random.Random(seed)
    t0 = time.perf_counter()
    outcomes = {"read": 0, "refused": 0}
    with tempfile.TemporaryDirectory(dir="/dev/shm" if pathlib.Path("/dev/shm").is_dir() else None) as d:
        tmp = pathlib.Path(d)
        base = originals(tmp)
        target = tmp / "fuzzed.parquet"
        kinds = list(base)
        for k in range(runs):
            kind = kinds[k % len(kinds)]
            data = mutate(base[kind], rng)
            target.write_bytes(data)
            try:
                READERS[kind](target)
                outcomes["read"] += 1
            except quatdyn.ResultFileError:
                outcomes["refused"] += 1
            except Exception as e:  # noqa: BLE001 - anything else is the finding
                REGRESSIONS.mkdir(parents=True, exist_ok=True)
                name = f"{kind}-{hashlib.sha1(data).hexdigest()[:12]}.parquet"
                (REGRESSIONS / name).write_bytes(data)
                print(f"fuzz_readers: {type(e).__name__}: {e} (input saved as {REGRESSIONS / name})", file=sys.stderr)
                return 1
    if not quiet:
        el = time.perf_counter() - t0
        print(f"fuzz_readers: {runs} runs in {el:.1f} s ({runs / el:.0f}/s): {outcomes['read']} read, "
              f"{outcomes['refused']} refused as ResultFileError, no other outcome")
    return 0


def replay() -> None:
    """Every saved regression input: read or refused as ResultFileError."""
    for p in sorted(REGRESSIONS.glob("*.parquet")) if REGRESSIONS.is_dir() else []:
        reader = READERS[p.name.split("-")[0]]
        try:
            reader(p)
        except quatdyn.ResultFileError:
            pass


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    replay()
    sys.exit(run(a.runs, a.seed))
