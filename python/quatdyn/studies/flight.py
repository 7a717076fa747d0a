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

import datetime
import html
import math
import pathlib
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Sequence

import numpy as np
from numpy.typing import NDArray

from quatdyn import _quatdyn as _k
from quatdyn.errors import InputError, ResultFileError
from quatdyn.studies.framework import StudyResult, read_columns, read_scenario

__all__ = ["COLUMNS", "CONVENTIONS", "SUMMARY_ROWS", "FlightResult", "Scenario", "VehicleProperties", "read_result",
           "run", "summary_rows", "vehicle"]

F64 = NDArray[np.float64]
#: the preset vehicles (quatdyn-sim's): the names a scenario's ``[vehicle] preset`` and the ``case`` arguments take
_PRESETS: tuple[str, ...] = tuple(_k.reentry_presets())

#: (name, unit, description) of every column of a run's time series.
COLUMNS: tuple[tuple[str, str, str], ...] = tuple(_k.reentry_columns())

#: Written into every result file: seed 001's "interface control document" point.
CONVENTIONS: dict[str, str] = {
    "quaternion": "Hamilton product, scalar-first (w, x, y, z); q_ib rotates body vectors into the inertial frame i: "
    "v_i = q_ib * v_b * conj(q_ib)",
    "euler_sequence": "aerospace yaw-pitch-roll, intrinsic z-y'-x'' (3-2-1), body relative to local NED",
    "body_frame": "x_b forward along the symmetry axis (out of the nose), origin at the nose tip; stations are "
    "distances aft of the nose",
    "inertial_frame": "round Earth: ECEF (WGS-84) frozen at t = 0 (launch-epoch frame); flat Earth: east-north-up "
    "at the entry point",
    "earth_fixed_frame": "ECEF (WGS-84) = R_z(-omega_E t) applied to i",
    "local_frame": "NED at the sub-vehicle point (geodetic)",
    "angle_of_attack": "alpha_total between x_b and the air-relative velocity; alpha_plane about x_b from +z_b "
    "toward +y_b",
    "units": "SI; angles in deg where the column unit says deg",
}


class Scenario:
    """A validated TOML scenario, parsed once and held in Rust. ``Scenario()`` is the study's default entry;
    ``Scenario.from_file(path)``. It pickles (as its text), so it can be sent to Dask workers.

    Examples
    --------
    >>> from quatdyn.flight import Scenario
    >>> s = Scenario('[entry]\\naltitude = "100 km"\\nspeed = "6.5 km/s"')
    >>> s.info()["entry_altitude"], s.info()["name"]
    (100000.0, 'warhead')
    """

    def __init__(self, text: str = "") -> None:
        if not isinstance(text, str):
            raise TypeError("scenario text must be a str")
        self._core = _k.ScenarioCore(text)

    @property
    def text(self) -> str:
        """The TOML text it was parsed from."""
        return self._core.text

    def __reduce__(self) -> tuple[Any, tuple[str]]:
        return (Scenario, (self.text,))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and other.text == self.text

    def __hash__(self) -> int:
        return hash(self.text)

    @classmethod
    def from_file(cls, path: str | pathlib.Path) -> "Scenario":
        """A scenario read from a TOML file; a :class:`quatdyn.ScenarioError` names the file, the key and the line.

        Examples
        --------
        >>> import quatdyn
        >>> from quatdyn.flight import Scenario
        >>> s = Scenario.from_file("examples/nesc/case02.toml")
        >>> s.info()["rigid"]
        True
        """
        return read_scenario(path, cls)

    def info(self, case: str | None = None) -> dict[str, Any]:
        """Vehicle name, entry and stop altitudes (m) and output formats of this scenario (or of preset ``case``).

        Examples
        --------
        >>> from quatdyn.flight import Scenario
        >>> Scenario().info("empty")["name"], Scenario().info()["stop_altitude"]
        ('empty', 0.0)
        """
        return dict(self._core.info(_case(case)))

    def resolved(self, case: str | None = None) -> str:
        """The scenario with every default filled in and the vehicle (or preset ``case``) expanded, in SI.

        Examples
        --------
        >>> from quatdyn.flight import Scenario
        >>> text = Scenario().resolved("window")
        >>> "[vehicle]" in text and "window" in text
        True
        """
        return str(self._core.resolved(_case(case)))

    def __repr__(self) -> str:
        return f"Scenario({len(self.text)} characters)"

    def _repr_html_(self) -> str:
        """Jupyter's view: the resolved scenario (every default filled in, in SI) as TOML."""
        return f"<div><b>Scenario</b> (resolved)<pre>{html.escape(self.resolved())}</pre></div>"


def _case(case: str | None) -> str | None:
    if case is not None and case not in _PRESETS:
        raise InputError(f"unknown case {case!r}: expected one of {', '.join(_PRESETS)}")
    return case


def _scenario(s: Scenario | str | pathlib.Path | None) -> Scenario:
    if s is None:
        return Scenario()
    if isinstance(s, Scenario):
        return s
    if isinstance(s, pathlib.Path):
        return Scenario.from_file(s)
    return Scenario(s)


@dataclass(frozen=True)
class VehicleProperties:
    """Mass properties (body axes, about the CG) and geometry of a vehicle, with hypersonic derivatives. A rigid
    vehicle (``model = "rigid"``, docs/flight.md) has no geometry: its half angle, radii and length are NaN and
    its reference area and length are those of its coefficients.

    Examples
    --------
    >>> import quatdyn.reentry as reentry
    >>> v = reentry.vehicle("warhead")
    >>> round(v.mass, 2), round(v.length, 3), round(v.half_angle_deg, 1)
    (152.96, 1.624, 8.0)
    """

    name: str
    mass: float
    cg_b: F64
    inertia_cg_b: F64
    principal_moments: F64
    q_bp: F64
    principal_axis_tilt_deg: float
    half_angle_deg: float
    base_radius: float
    nose_radius: float
    length: float
    reference_area: float
    reference_length: float
    parts: list[tuple[str, float, F64]]
    derivatives: dict[str, float] = field(default_factory=dict)

    @property
    def cg_station(self) -> float:
        """CG distance aft of the nose tip (m)."""
        return float(-self.cg_b[0])

    @property
    def cg_offset(self) -> float:
        """CG distance from the symmetry axis (m)."""
        return float(math.hypot(self.cg_b[1], self.cg_b[2]))


def vehicle(case: str | None = None, scenario: Scenario | str | None = None, mach: float = 20.0) -> VehicleProperties:
    """Mass properties of preset ``case`` (or of the scenario's vehicle), derivatives at ``mach``.

    Examples
    --------
    >>> import quatdyn.reentry as reentry
    >>> v = reentry.vehicle("window")
    >>> v.name, bool(v.cg_offset > 0)                     # the window moves the CG off the axis
    ('window', True)
    """
    d = _scenario(scenario)._core.vehicle(_case(case), float(mach))
    return VehicleProperties(
        name=d["name"],
        mass=d["mass"],
        cg_b=np.array(d["cg_b"]),
        inertia_cg_b=np.array(d["inertia_cg_b"]),
        principal_moments=np.array(d["principal_moments"]),
        q_bp=np.array(d["q_bp"]),
        principal_axis_tilt_deg=math.degrees(d["principal_axis_tilt"]),
        half_angle_deg=math.degrees(d["half_angle"]),
        base_radius=d["base_radius"],
        nose_radius=d["nose_radius"],
        length=d["length"],
        reference_area=d["reference_area"],
        reference_length=d["reference_length"],
        parts=[(n, m, np.array(c)) for n, m, c in d["parts"]],
        derivatives=dict(d.get("derivatives", {})),
    )


@dataclass
class FlightResult(StudyResult):
    """One flight: the time series (``columns[name]`` arrays, ``units[name]``), the summary (SI values and units),
    the resolved scenario and why the run stopped (a :class:`~quatdyn.studies.framework.StudyResult` of the
    flight study; ``quatdyn.reentry.EntryResult`` is this class).

    Examples
    --------
    >>> import quatdyn.reentry as reentry
    >>> res = reentry.run(case="empty")
    >>> res.case, res.stopped_by, res.units["altitude"], round(float(res["altitude"][0]), 6)
    ('empty', 'altitude', 'm', 120000.0)
    >>> round(res.summary["flight_time"], 3), res.summary_units["flight_time"]
    (58.231, 's')
    """

    @property
    def stop_description(self) -> str:
        """Why the run ended, in words: impact, stop altitude, Mach floor or time limit."""
        if self.stopped_by == "altitude":
            return "impact" if self.summary.get("final_altitude", 1.0) == 0.0 else "stop altitude"
        return {"mach": "Mach floor", "time": "time limit"}.get(self.stopped_by, self.stopped_by)


def run(scenario: Scenario | str | pathlib.Path, progress: Callable[[float, float], Any] | None = None
        ) -> FlightResult:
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
    return _run(_scenario(scenario), None, progress)


def _run(sc: Scenario, case: str | None, progress: Callable[[float, float], Any] | None) -> FlightResult:
    """One flight of ``sc`` (with preset ``case`` as its vehicle when given)."""
    table, summary, resolved, stopped = sc._core.run(_case(case), progress)
    return _result(case or str(sc._core.info(None)["name"]), table, summary, resolved, stopped)


def _result(name: str, table: F64, summary: Sequence[tuple[str, float, str]], resolved: str,
            stopped: str) -> FlightResult:
    """A FlightResult from a native run's table (rows × COLUMNS), summary items, resolved scenario and stop."""
    names = [c[0] for c in COLUMNS]
    cols = {n: np.ascontiguousarray(table[:, i]) for i, n in enumerate(names)}
    return FlightResult(
        study="flight",
        case=name,
        columns=cols,
        units={c[0]: c[1] for c in COLUMNS},
        descriptions={c[0]: c[2] for c in COLUMNS},
        summary={k: v for k, v, _ in summary},
        summary_units={k: u for k, _, u in summary},
        scenario=resolved,
        stopped_by=stopped,
        metadata={"quatdyn.created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")},
        conventions=dict(CONVENTIONS),
    )


def read_result(path: str | pathlib.Path) -> FlightResult:
    """Reads a result written by :meth:`FlightResult.to_parquet` back (columns, units, summary, scenario).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import quatdyn.reentry as reentry
    >>> with tempfile.TemporaryDirectory() as d:
    ...     back = reentry.read_result(reentry.run(case="window").to_parquet(pathlib.Path(d) / "w.parquet"))
    >>> back.case, len(back) > 1000
    ('window', True)
    """
    from quatdyn._core.files import parquet_metadata

    p = pathlib.Path(path)
    kind = parquet_metadata(p).get("quatdyn.kind", "reentry")
    if kind != "reentry":
        raise ResultFileError(f"{p} is a quatdyn {kind} result, not a re-entry result (a flight's)", path=str(p))
    info, cols = read_columns(p, [c[0] for c in COLUMNS])
    meta = info["raw"]
    if info["study"] not in (None, "flight", "reentry"):
        raise ResultFileError(f"{p} is a result of the {info['study']} study, not a flight", path=str(p))
    for name in ("t", "altitude", "x_i", "y_i", "z_i", "qw_ib"):
        if not np.isfinite(cols[name]).any():
            raise ResultFileError(f"{p}: column {name!r} holds no finite value", path=str(p))
    return FlightResult(study="flight", case=info["case"], columns=cols, units=info["units"],
                        descriptions=info["descriptions"], summary=info["summary"],
                        summary_units=info["summary_units"], scenario=info["scenario"], stopped_by=info["stopped_by"],
                        metadata={k: v for k, v in meta.items() if k == "quatdyn.created"},
                        conventions=info["conventions"] or dict(CONVENTIONS))


#: The study's summary table: (label, summary key, unit shown, scale from SI); key None is the principal moments.
SUMMARY_ROWS: tuple[tuple[str, str | None, str, float], ...] = (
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
    ("end altitude", "final_altitude", "m", 1.0),
    ("integrator steps", "n_steps", "", 1.0),
)
#: rows that describe a sphere-cone's geometry or its entry, left out when every result is a rigid vehicle
_CONE_ROWS = frozenset({"cg_station", "cg_offset", "static_margin", "ballistic_coefficient", "trim_angle",
                        "peak_axial_load", "peak_axial_load_altitude", "roll_resonance_altitude",
                        "alpha_envelope_60km", "alpha_envelope_30km", "alpha_envelope_10km",
                        "pitch_frequency_at_peak_q", "spin_at_peak_q"})


#: rows that count things, shown as integers
_COUNT_ROWS = frozenset({"n_steps"})


def _format_count(v: float) -> str:
    return "-" if v != v else f"{int(v)}"


def _format_value(v: float) -> str:
    """A summary number with 4–5 significant digits ('-' for NaN)."""
    if v != v:
        return "-"
    a = abs(v)
    if a >= 1e4 or (0 < a < 1e-3):
        return f"{v:.4g}"
    return f"{v:.4f}" if a < 10 else f"{v:.1f}" if a < 1000 else f"{v:.0f}"


def summary_rows(results: "Iterable[FlightResult]") -> list[tuple[str, str, list[str]]]:
    """(label, unit, one formatted cell per result) for each row of :data:`SUMMARY_ROWS`.

    Examples
    --------
    >>> import quatdyn.reentry as reentry
    >>> rows = reentry.summary_rows([reentry.run(case="empty"), reentry.run(case="warhead")])
    >>> label, unit, cells = rows[0]
    >>> label, unit, len(cells)
    ('mass', 'kg', 2)
    """
    rs = list(results)
    rigid = bool(rs) and all(not math.isfinite(r.summary.get("length", math.nan)) for r in rs)
    rows = []
    for label, key, unit, scale in SUMMARY_ROWS:
        if rigid and key in _CONE_ROWS:
            continue
        if key is None:
            # a per-run file of a study (rerun, kept history) carries no mass properties: "-" as for NaN
            moments = [[r.summary.get(f"principal_moment_{i}", math.nan) for i in (1, 2, 3)] for r in rs]
            cells = ["-" if any(m != m for m in ms) else "/".join(f"{m:.3g}" for m in ms) for ms in moments]
        elif key in _COUNT_ROWS:
            cells = [_format_count(r.summary.get(key, math.nan)) for r in rs]
        else:
            cells = [_format_value(r.summary.get(key, float("nan")) * scale) for r in rs]
        rows.append((label, unit, cells))
    return rows
