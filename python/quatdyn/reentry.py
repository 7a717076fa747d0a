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

import datetime
import html
import json
import math
import pathlib
import re
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _quatdyn as _k
from ._extras import needs
from ._pandas import frame, html_num, html_table
from .errors import InputError, ResultFileError, ScenarioError

__all__ = ["COLUMNS", "CONVENTIONS", "PRESETS", "SUMMARY_ROWS", "EntryResult", "Scenario", "VehicleProperties",
           "atmosphere", "file_stem", "newtonian_coefficients", "read_result", "run", "summary_rows", "vehicle"]

F64 = NDArray[np.float64]
#: the built-in cases: the names :func:`run` takes as ``case`` and ``[vehicle] preset`` takes
PRESETS: tuple[str, ...] = tuple(_k.reentry_presets())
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
        p = pathlib.Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as e:
            raise ScenarioError(f"cannot read scenario: {e.strerror}", file=str(p)) from None
        except UnicodeDecodeError as e:
            raise ScenarioError(f"not UTF-8 text (byte {e.start})", file=str(p)) from None
        try:
            return cls(text)
        except ScenarioError as e:
            raise e.in_file(str(p)) from None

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
    if case is not None and case not in PRESETS:
        raise InputError(f"unknown case {case!r}: expected one of {', '.join(PRESETS)}")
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
class EntryResult:
    """One entry: the time series (``columns[name]`` arrays, ``units[name]``), the summary (SI values and units),
    the resolved scenario and why the run stopped.

    Examples
    --------
    >>> import quatdyn.reentry as reentry
    >>> res = reentry.run(case="empty")
    >>> res.case, res.stopped_by, res.units["altitude"], round(float(res["altitude"][0]), 6)
    ('empty', 'altitude', 'm', 120000.0)
    >>> round(res.summary["flight_time"], 3), res.summary_units["flight_time"]
    (58.231, 's')
    """

    case: str
    columns: dict[str, F64]
    units: dict[str, str]
    descriptions: dict[str, str]
    summary: dict[str, float]
    summary_units: dict[str, str]
    scenario: str
    stopped_by: str
    metadata: dict[str, str] = field(default_factory=dict)

    def __getitem__(self, name: str) -> F64:
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns are {', '.join(self.columns)}") from None

    def __len__(self) -> int:
        return len(self.columns["t"])

    def to_pandas(self) -> Any:
        """The time series as a pandas DataFrame: one column per series, a copy of ``columns`` in its order, with
        the units in ``.attrs['units']`` and the descriptions in ``.attrs['descriptions']`` (as
        ``MonteCarloResult.runs``). Needs pandas (``pip install 'quatdyn[pandas]'``).

        >>> from quatdyn import reentry as rt
        >>> df = rt.run(case="empty").to_pandas()
        >>> df.attrs["units"]["altitude"], round(df["altitude"].iloc[0])
        ('m', 120000)
        """
        return frame([(n, v, self.units[n], None) for n, v in self.columns.items()], "EntryResult.to_pandas",
                     descriptions=dict(self.descriptions), case=self.case)

    def summary_frame(self) -> Any:
        """The summary as a one-row pandas DataFrame indexed by the case, SI values, units in ``.attrs['units']``.

        >>> from quatdyn import reentry as rt
        >>> s = rt.run(case="empty").summary_frame()
        >>> s.index[0], s.attrs["units"]["peak_axial_load"]
        ('empty', 'g')
        """
        with needs("pandas", "EntryResult.summary_frame"):
            import pandas as pd  # type: ignore[import-untyped]
        df = pd.DataFrame([dict(self.summary)], index=pd.Index([self.case], name="case"))
        df.attrs["units"] = dict(self.summary_units)
        return df

    def _repr_html_(self) -> str:
        """Jupyter's view: the case, how it ended, and the summary table (value and unit per row)."""
        head = (f"<b>EntryResult</b> {html.escape(self.case)}: {len(self)} samples over "
                f"{html_num(float(self.columns['t'][-1]))} s, ended by {html.escape(self.stop_description)}")
        rows = [(k, v, self.summary_units.get(k, "")) for k, v in self.summary.items()]
        return html_table(head, rows, ("summary", "value", "unit"))

    @property
    def stop_description(self) -> str:
        """Why the run ended, in words: impact, stop altitude, Mach floor or time limit."""
        if self.stopped_by == "altitude":
            return "impact" if self.summary.get("final_altitude", 1.0) == 0.0 else "stop altitude"
        return {"mach": "Mach floor", "time": "time limit"}.get(self.stopped_by, self.stopped_by)

    def file_metadata(self) -> dict[str, str]:
        """Metadata written into Parquet and CSV files (units per column, frames, conventions, scenario).

        Examples
        --------
        >>> import quatdyn.reentry as reentry
        >>> meta = reentry.run(case="empty").file_metadata()
        >>> sorted(meta)[:3]
        ['quatdyn.case', 'quatdyn.conventions', 'quatdyn.created']
        """
        meta = {
            "quatdyn.case": self.case,
            "quatdyn.stopped_by": self.stopped_by,
            "quatdyn.conventions": json.dumps(CONVENTIONS),
            "quatdyn.units": json.dumps(self.units),
            "quatdyn.descriptions": json.dumps(self.descriptions),
            "quatdyn.summary": json.dumps({k: [_json_num(v), self.summary_units[k]] for k, v in self.summary.items()}),
            "quatdyn.scenario": self.scenario,
        }
        meta.update(self.metadata)
        return meta

    def to_parquet(self, path: str | pathlib.Path) -> pathlib.Path:
        """Writes the time series as Parquet; units and descriptions are also on each field's metadata.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> import quatdyn.reentry as reentry
        >>> res = reentry.run(case="empty")
        >>> with tempfile.TemporaryDirectory() as d:
        ...     back = reentry.read_result(res.to_parquet(pathlib.Path(d) / "empty.parquet"))
        >>> bool((back["altitude"] == res["altitude"]).all()), back.units["altitude"]
        (True, 'm')
        """
        from ._files import write_parquet

        return write_parquet(path, ((n, self.units[n], self.descriptions[n], v) for n, v in self.columns.items()),
                             self.file_metadata())

    def to_csv(self, path: str | pathlib.Path) -> pathlib.Path:
        """Writes the time series as CSV: '#'-comment header lines with the metadata, then a header row of
        ``name [unit]`` and one row per sample (``numpy.loadtxt(path, delimiter=',', skiprows=...)``, or pandas
        with ``comment='#'``).

        Examples
        --------
        >>> import pathlib, tempfile
        >>> import numpy as np
        >>> import quatdyn.reentry as reentry
        >>> res = reentry.run(case="empty")
        >>> with tempfile.TemporaryDirectory() as d:
        ...     path = res.to_csv(pathlib.Path(d) / "empty.csv")
        ...     header = [line for line in path.read_text().splitlines() if not line.startswith("#")][0]
        >>> header.split(",")[:3]
        ['t [s]', 'altitude [m]', 'latitude [deg]']
        """
        from ._files import atomic_path

        p = pathlib.Path(path)
        names = list(self.columns)
        data = np.column_stack([self.columns[n] for n in names])
        with atomic_path(p) as tmp, tmp.open("w", encoding="utf-8", newline="\n") as f:
            for k, v in self.file_metadata().items():
                if k == "quatdyn.scenario":
                    f.write("# quatdyn.scenario:\n")
                    for line in v.splitlines():
                        f.write(f"#   {line}\n")
                else:
                    f.write(f"# {k}: {v}\n")
            f.write(",".join(f"{n} [{self.units[n]}]" for n in names) + "\n")
            np.savetxt(f, data, delimiter=",", fmt="%.17g")
        return p

    @property
    def file_stem(self) -> str:
        """The case name as a file-name stem (:func:`file_stem`)."""
        return file_stem(self.case)

    def write(self, out_dir: str | pathlib.Path, formats: Iterable[str] = ("parquet", "csv")) -> list[pathlib.Path]:
        """Writes ``<case>.parquet``, ``<case>.csv``, ``<case>.scenario.toml`` and ``<case>.summary.json`` (the case
        name as :func:`file_stem` makes it) as one set: all replaced together or none (an interrupt leaves the old
        set), and a data file of a format not asked for now is removed so the set describes one flight.

        Examples
        --------
        >>> import tempfile
        >>> import quatdyn.reentry as reentry
        >>> with tempfile.TemporaryDirectory() as d:
        ...     names = sorted(p.name for p in reentry.run(case="empty").write(d, ("parquet",)))
        >>> names
        ['empty.parquet', 'empty.scenario.toml', 'empty.summary.json']
        """
        from ._files import atomic_set

        # a single format given as a str is that format, not its letters; refuse before creating anything
        formats = [formats] if isinstance(formats, str) else list(formats)
        for fmt in formats:
            if fmt not in ("parquet", "csv"):
                raise InputError(f"unknown output format {fmt!r}: expected parquet or csv", argument="formats")
        d = pathlib.Path(out_dir)
        if d.exists() and not d.is_dir():
            raise InputError(f"output directory {d} is a file", argument="out_dir")
        d.mkdir(parents=True, exist_ok=True)
        stem = self.file_stem
        data = [d / f"{stem}.{fmt}" for fmt in ("parquet", "csv") if fmt in formats]
        paths = data + [d / f"{stem}.scenario.toml", d / f"{stem}.summary.json"]
        # the four files describe one flight: replaced together, and a format not written now is not left behind
        # from an earlier run
        stale = [d / f"{stem}.{fmt}" for fmt in ("parquet", "csv") if fmt not in formats]
        with atomic_set(paths, stale) as temps:
            for path, tmp in zip(paths, temps):
                if path.suffix == ".parquet":
                    self.to_parquet(tmp)
                elif path.suffix == ".csv":
                    self.to_csv(tmp)
            temps[-2].write_text(self.scenario, encoding="utf-8")
            temps[-1].write_text(json.dumps({k: {"value": _json_num(v), "unit": self.summary_units[k]}
                                             for k, v in self.summary.items()}, indent=1), encoding="utf-8")
        return paths


def file_stem(name: str) -> str:
    """A case name as a file-name stem: each run of characters other than letters, digits, underscores, dots and
    hyphens replaced by one underscore, dots and underscores stripped from the ends ("vehicle" if nothing is
    left).

    Examples
    --------
    >>> import quatdyn.reentry as reentry
    >>> reentry.file_stem("warhead, 2° hotter")
    'warhead_2_hotter'
    """
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "vehicle"


def _json_num(v: float) -> float | None:
    return None if not math.isfinite(v) else float(v)


def run(scenario: Scenario | str | pathlib.Path | None = None, case: str | None = None,
        progress: Callable[[float, float], Any] | None = None) -> EntryResult:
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
    sc = _scenario(scenario)
    table, summary, resolved, stopped = sc._core.run(_case(case), progress)
    return _result(case or str(sc._core.info(None)["name"]), table, summary, resolved, stopped)


def _result(name: str, table: F64, summary: Sequence[tuple[str, float, str]], resolved: str,
            stopped: str) -> EntryResult:
    """An EntryResult from a native run's table (rows × COLUMNS), summary items, resolved scenario and stop."""
    names = [c[0] for c in COLUMNS]
    cols = {n: np.ascontiguousarray(table[:, i]) for i, n in enumerate(names)}
    return EntryResult(
        case=name,
        columns=cols,
        units={c[0]: c[1] for c in COLUMNS},
        descriptions={c[0]: c[2] for c in COLUMNS},
        summary={k: v for k, v, _ in summary},
        summary_units={k: u for k, _, u in summary},
        scenario=resolved,
        stopped_by=stopped,
        metadata={"quatdyn.created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")},
    )


def read_result(path: str | pathlib.Path) -> EntryResult:
    """Reads a result written by :meth:`EntryResult.to_parquet` back (columns, units, summary, scenario).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import quatdyn.reentry as reentry
    >>> with tempfile.TemporaryDirectory() as d:
    ...     back = reentry.read_result(reentry.run(case="window").to_parquet(pathlib.Path(d) / "w.parquet"))
    >>> back.case, len(back) > 1000
    ('window', True)
    """
    from ._files import meta_json, read_parquet

    p = pathlib.Path(path)
    table, meta = read_parquet(p)
    if "quatdyn.units" not in meta:
        raise ResultFileError(f"{p} is not a quatdyn result (no quatdyn metadata)", path=str(p))
    if meta.get("quatdyn.kind", "reentry") != "reentry":
        raise ResultFileError(f"{p} is a quatdyn {meta['quatdyn.kind']} result, not a re-entry result", path=str(p))
    missing = [c[0] for c in COLUMNS if c[0] not in table.column_names]
    if missing:
        raise ResultFileError(f"{p} lacks the columns {', '.join(missing)}", path=str(p))
    if table.num_rows < 2:
        raise ResultFileError(f"{p} holds {table.num_rows} samples: a result needs at least two", path=str(p))
    for name in ("t", "altitude", "x_i", "y_i", "z_i", "qw_ib"):
        if not np.isfinite(table.column(name).to_numpy()).any():
            raise ResultFileError(f"{p}: column {name!r} holds no finite value", path=str(p))
    units = meta_json(meta, "quatdyn.units", p, {})
    summ = meta_json(meta, "quatdyn.summary", p, {})
    descriptions = meta_json(meta, "quatdyn.descriptions", p, {})
    if not (isinstance(units, dict) and isinstance(summ, dict) and isinstance(descriptions, dict)
            and all(isinstance(v, list) and len(v) == 2 and (v[0] is None or isinstance(v[0], (int, float)))
                    for v in summ.values())):
        raise ResultFileError(f"{p}: the units, summary or descriptions metadata is damaged", path=str(p))
    return EntryResult(
        case=meta.get("quatdyn.case", p.stem),
        columns={n: table.column(n).to_numpy() for n in table.column_names},
        units=units,
        descriptions=descriptions,
        summary={k: (math.nan if v[0] is None else v[0]) for k, v in summ.items()},
        summary_units={k: v[1] for k, v in summ.items()},
        scenario=meta.get("quatdyn.scenario", ""),
        stopped_by=meta.get("quatdyn.stopped_by", ""),
        metadata={k: v for k, v in meta.items() if k == "quatdyn.created"},
    )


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


def summary_rows(results: "Iterable[EntryResult]") -> list[tuple[str, str, list[str]]]:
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
