"""quatdyn.flight: any rigid vehicle in 6-DOF through the atmosphere — the re-entry study's engine, scenarios,
results and views, for a vehicle given by its mass properties and aerodynamic coefficients.

A scenario (TOML with explicit units, docs/flight.md) has ``[vehicle] model = "rigid"`` (mass, CG, inertia,
reference area, span and chord), ``[aerodynamics] model = "coefficients"`` (constants or tables in Mach and α),
``[initial]`` (position, NED velocity relative to the Earth, 3-2-1 attitude relative to local NED, body rates),
``[earth]`` (WGS-84, sphere or flat, rotating or not, gravity J2/J4/point/none) and ``[atmosphere]`` (USSA76 with
a steady or altitude-varying wind). The re-entry study's sphere-cone scenarios run here too.

Checked against NASA's NESC 6-DOF check cases (NASA/TM-2015-218675; ``examples/nesc``, ``make nesc``).

>>> from quatdyn import flight
>>> r = flight.run('''
... [vehicle]
... model = "rigid"
... mass = "1 kg"
... inertia = { xx = "0.1 kg*m^2", yy = "0.1 kg*m^2", zz = "0.1 kg*m^2" }
... [aerodynamics]
... model = "none"
... [initial]
... altitude = "1000 m"
... [stop]
... time = "1 s"
... ''')
>>> round(float(r["v_down"][-1]), 2)  # one second of free fall over the rotating WGS-84 Earth
9.78
"""

from __future__ import annotations

import pathlib
from typing import Any, Callable

from .reentry import EntryResult, Scenario, _scenario
from .reentry import run as _run

__all__ = ["FlightResult", "Scenario", "run"]

#: A flight's result is the re-entry study's result type: columns with units, summary, ``write``, Parquet/CSV
#: metadata, plots, report and ``quatdyn view``.
FlightResult = EntryResult


def run(scenario: Scenario | str | pathlib.Path, progress: Callable[[float, float], Any] | None = None
        ) -> EntryResult:
    """Runs ``scenario`` (TOML text, a path, or a :class:`Scenario`) of any vehicle, rigid or sphere-cone.

    ``progress(t, altitude)`` is called as the run goes; returning False cancels it, an exception it raises
    propagates. Raises ``ScenarioError`` (naming the key and line) for a bad scenario.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.flight as flight
    >>> res = flight.run("examples/nesc/case02.toml")             # NASA's tumbling brick (NESC check case 2)
    >>> res["t"][-1], np.round(np.degrees(res["p"][0]), 6)        # 30 s; the initial roll rate, deg/s
    (np.float64(30.0), np.float64(10.0))
    """
    if isinstance(scenario, str) and "\n" not in scenario and scenario.endswith(".toml"):
        scenario = pathlib.Path(scenario)
    return _run(_scenario(scenario), None, progress=progress)
