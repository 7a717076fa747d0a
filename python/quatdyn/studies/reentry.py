"""quatdyn.reentry: seed 001's re-entry cone study — vehicles from geometry, 6-DOF entries, written results.

A scenario is TOML with explicit units (``altitude = "120 km"``); see docs/reentry.md for every key and its
default. The three built-in cases are ``empty``, ``window`` (radar-fuze window) and ``warhead`` (warhead and
window). Each run is one call into Rust (quatdyn-sim) that releases the GIL.

Conventions (CONVENTIONS.md): body axes x_b forward along the symmetry axis, origin at the nose tip; the
inertial frame i is ECEF frozen at entry (flat Earth: east-north-up at the entry point); attitude ``q_ib``
scalar-first Hamilton, body → i; Euler angles are yaw-pitch-roll (intrinsic z-y'-x'') of body relative to the
local NED frame; SI units except columns suffixed or labelled in degrees.

Examples
--------
>>> import quatdyn.reentry as reentry
>>> reentry.PRESETS
('empty', 'window', 'warhead')
>>> round(reentry.run(case="warhead").summary["peak_axial_load"], 1)   # g
52.6
"""

from __future__ import annotations

import math
import pathlib
from typing import Any, Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from quatdyn import _quatdyn as _k
from quatdyn.errors import InputError
from quatdyn.studies.flight import (COLUMNS, CONVENTIONS, SUMMARY_ROWS, FlightResult, Scenario, VehicleProperties,
                                    _PRESETS, _run, _scenario, read_result, summary_rows, vehicle)
from quatdyn.studies.framework import file_stem

__all__ = ["COLUMNS", "CONVENTIONS", "PRESETS", "SUMMARY_ROWS", "EntryResult", "Scenario", "VehicleProperties",
           "atmosphere", "file_stem", "newtonian_coefficients", "read_result", "run", "summary_rows", "vehicle"]

F64 = NDArray[np.float64]
#: the built-in cases: the names :func:`run` takes as ``case`` and ``[vehicle] preset`` takes
PRESETS: tuple[str, ...] = _PRESETS
#: A re-entry's result is a flight's (:class:`quatdyn.flight.FlightResult`).
EntryResult = FlightResult


def run(scenario: Scenario | str | pathlib.Path | None = None, case: str | None = None,
        progress: Callable[[float, float], Any] | None = None) -> FlightResult:
    """Runs one entry of ``scenario`` (default: the study's standard entry) with preset ``case`` as the vehicle
    (default: the scenario's vehicle). ``progress(t, altitude)`` is called about every 0.5 % of the descent;
    returning False cancels the run (ValueError), an exception it raises propagates.

    Examples
    --------
    >>> import quatdyn.reentry as reentry
    >>> res = reentry.run(case="warhead")
    >>> res.stopped_by, round(res.summary["flight_time"], 1), round(res.summary["peak_axial_load"], 1)
    ('altitude', 41.9, 52.6)
    """
    return _run(_scenario(scenario), case, progress)


def atmosphere(altitude: ArrayLike, density_scale: float = 1.0) -> dict[str, F64]:
    """U.S. Standard Atmosphere 1976 at geometric altitudes (m): density, pressure, temperature, speed_of_sound.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.reentry as reentry
    >>> air = reentry.atmosphere([0.0, 11000.0])
    >>> np.round(air["density"], 5), np.round(air["temperature"], 2)        # USSA76 Table I
    (array([1.225 , 0.3648]), array([288.15, 216.77]))
    """
    s = _k.ussa76_state(altitude, float(density_scale))
    return {"density": s[..., 0], "pressure": s[..., 1], "temperature": s[..., 2], "speed_of_sound": s[..., 3]}


def newtonian_coefficients(alpha: ArrayLike, case: str | None = None, scenario: Scenario | str | None = None,
                           mach: float = 20.0, cp_max: float | None = None, deg: bool = True) -> dict[str, F64]:
    """Modified-Newtonian C_A, C_N and C_m (about the CG, per base diameter) of a vehicle at total angles of
    attack ``alpha`` (degrees unless ``deg=False``); ``cp_max`` None uses the stagnation value at ``mach``.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.reentry as reentry
    >>> c = reentry.newtonian_coefficients([0.0, 5.0], case="empty")
    >>> sorted(c), bool(c["c_n"][0] == 0.0), bool(c["c_n"][1] > 0.0)
    (['c_a', 'c_m', 'c_n'], True, True)
    """
    v = vehicle(case, scenario)
    if not math.isfinite(v.length):
        raise InputError(f"vehicle {v.name!r} is a rigid body without geometry: Newtonian coefficients need a "
                         "sphere-cone", argument="scenario")
    a = np.asarray(alpha, dtype=np.float64)
    if deg:
        a = np.radians(a)
    c = _k.newtonian_static(math.radians(v.half_angle_deg), v.base_radius, v.nose_radius, a,
                            [float(x) for x in v.cg_b], float(mach), cp_max)
    return {"c_a": c[..., 0], "c_n": c[..., 1], "c_m": c[..., 2]}
