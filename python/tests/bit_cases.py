"""The shipped scenarios and studies whose results tools/record_bit_reference.py records and
test_bit_identity.py compares bit for bit."""

from __future__ import annotations

import pathlib
from typing import Callable, Iterator

ROOT = pathlib.Path(__file__).resolve().parent.parent.parent
WARHEAD_STUDY = (ROOT / "examples" / "montecarlo_warhead.toml").read_text(encoding="utf-8")
# case 2's brick, its multi-line inline table (TOML 1.1) on one line for the Python side's TOML 1.0 reader
RIGID_STUDY = (ROOT / "examples" / "nesc" / "case02.toml").read_text(encoding="utf-8").replace(
    'time = "30 s"', 'time = "5 s"').replace(',\n            xy', ', xy') + """
[montecarlo]
seed = 7
keep_histories = [2]
history_interval = "0.5 s"

[dispersion.m]
key = "vehicle.mass"
distribution = "normal"
sigma = "0.01 slug"

[dispersion.att]
key = "attitude.rotation_error"
distribution = "normal"
sigma = ["2 deg", "2 deg", "2 deg"]

[dispersion.cg]
key = "vehicle.cg_offset"
distribution = "normal"
sigma = "1 mm"

[dispersion.ixx]
key = "vehicle.inertia.xx"
distribution = "uniform"
low = "0.0018 slug*ft^2"
high = "0.0020 slug*ft^2"
"""
#: name → (study text, runs, chunk)
STUDIES = {
    "warhead": (WARHEAD_STUDY, 40, 8),
    "warhead-lhs": (WARHEAD_STUDY.replace('sampling = "random"', 'sampling = "lhs"'), 24, 6),
    "rigid-brick": (RIGID_STUDY, 24, 6),
}


def flights() -> Iterator[tuple[str, Callable[[], object]]]:
    from quatdyn import flight
    from quatdyn import reentry as rt

    for case in ("empty", "window", "warhead"):
        yield f"reentry {case}", lambda case=case: rt.run(case=case)
    for k in range(1, 11):
        path = ROOT / "examples" / "nesc" / f"case{k:02d}.toml"
        yield f"nesc case {k:02d}", lambda path=path: flight.run(path)
