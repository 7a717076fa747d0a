"""The flight and re-entry studies on the framework (docs/architecture.md): the 6-DOF engine's scenario, run,
columns, summary table and views as a :class:`~quatdyn.studies.framework.StudyType`, and its Monte Carlo in
native chunks — a chunk of runs is one call into Rust (quatdyn-sim) without the GIL, the nominal's impact point
the origin of every run's downrange and crossrange. The re-entry study is the flight study with the preset
vehicles as its cases and the standard entry as its default scenario.

Examples
--------
>>> from quatdyn.studies.flight_study import FLIGHT, REENTRY
>>> REENTRY.cases(REENTRY.default_scenario(), "all", has_file=False)
['empty', 'window', 'warhead']
>>> [c.name for c in FLIGHT.figures({"alpha_altitudes": [30e3]})][-1]
'alpha_envelope_30km'
"""

from __future__ import annotations

import math
import pathlib
from typing import Any, Callable, Sequence, cast

import numpy as np
from numpy.typing import NDArray

from quatdyn import _quatdyn as _k
from quatdyn.errors import InputError, ScenarioError
from quatdyn.studies.flight import (COLUMNS, CONVENTIONS, FlightResult, Scenario, _PRESETS, _result, _run,
                                    read_result, summary_rows, vehicle)
from quatdyn.studies.framework import Column, Nominal, StudyResult, StudyType, ViewOptions

__all__ = ["FLIGHT", "REENTRY", "FlightStudy", "ReentryStudy"]

F64 = NDArray[np.float64]
#: the α_t-envelope altitudes of a study that gives none
DEFAULT_ALPHA_ALTITUDES = ("60 km", "30 km", "10 km")


class FlightStudy(StudyType):
    """Any vehicle's 6-DOF flight through the atmosphere (``quatdyn fly SCENARIO``): rigid or sphere-cone.

    >>> FLIGHT.verb, FLIGHT.load("").text
    ('fly', '')
    """

    name = "flight"
    verb = "fly"
    title = "flight"
    help = "any vehicle's 6-DOF flight from a scenario (rigid or sphere-cone; NESC check cases in examples/nesc)"
    columns = tuple(Column(*c) for c in COLUMNS)
    conventions = dict(CONVENTIONS)
    # a body y–z CG shift; a body-axis rotation vector after the nominal angles
    vectors = {"vehicle.cg_offset": ("y", "z"), "attitude.rotation_error": ("x", "y", "z")}
    main_figures = ("downrange", "crossrange", "impact_speed", "impact_time", "peak_axial_load",
                    "peak_axial_load_altitude", "peak_dynamic_pressure", "spin_at_impact", "roll_resonance_altitude",
                    "flight_time")

    # the scenario
    def load(self, text: str) -> Scenario:
        return Scenario(text)

    def resolved(self, scenario: Any, case: str | None = None) -> str:
        return scenario.resolved(case) if isinstance(scenario, Scenario) else str(scenario)

    def case_name(self, scenario: Any, case: str | None) -> str:
        return case or str(scenario.info(case)["name"])

    def heading(self, scenario: Any) -> str:
        return str(scenario.info().get("title") or "flight")

    def formats(self, scenario: Any) -> tuple[str, ...]:
        return tuple(scenario.info()["formats"])

    def progress_total(self, scenario: Any, case: str | None) -> tuple[float, str]:
        return float(scenario.info(case)["stop_time"]), "s"

    # the run
    def run(self, scenario: Any, case: str | None = None,
            progress: Callable[[float, str], Any] | None = None) -> FlightResult:
        report = None if progress is None else (lambda t, h: progress(t, f"t = {t:6.1f} s"))
        return _run(scenario, case, report)

    def read_result(self, path: str | pathlib.Path) -> FlightResult:
        return read_result(path)

    def summary_rows(self, results: Sequence[StudyResult]) -> list[tuple[str, str, list[str]]]:
        return summary_rows(cast(Sequence[FlightResult], results))

    def views(self, results: Sequence[StudyResult], out: pathlib.Path, options: ViewOptions) -> list[pathlib.Path]:
        from quatdyn.studies.flight_views import write_reentry_views

        return write_reentry_views(cast(Sequence[FlightResult], results), out, video=options.video,
                                   n_frames=options.frames, exaggerate=options.exaggerate, log=options.log)

    # Monte Carlo, in native chunks
    def tables(self, scenario: Any) -> tuple[dict[str, Any], dict[str, Any]]:
        mc, disp = scenario._core.study_tables()
        return dict(mc), dict(disp)

    def locate(self, scenario: Any, key: str) -> tuple[int, int, int, int] | None:
        return scenario._core.locate(key)  # type: ignore[no-any-return]

    def parameters(self, scenario: Any) -> list[tuple[str, str, float]]:
        return list(_k.montecarlo_parameters(scenario._core))

    def setters(self, scenario: Any, keys: Sequence[str]) -> list[int]:
        return list(_k.montecarlo_setters(scenario._core, list(keys)))

    def vector_setting(self, key: str, params: dict[str, tuple[str, float]]) -> str:
        """Where the scenario holds vector ``key``: a start from ``[initial]`` (a rigid vehicle's) holds its
        attitude error there, not under ``[attitude]``."""
        first = self.vectors[key][0]
        if f"{key}.{first}" in params:
            return key
        return {"attitude.rotation_error": "initial.rotation_error"}.get(key, key)

    def scenario_with(self, scenario: Any, setters: Sequence[int], values: Sequence[float]) -> str:
        return str(_k.montecarlo_scenario(scenario._core, list(setters), [float(v) for v in values]))

    def setting_keys(self) -> frozenset[str]:
        return frozenset({"alpha_altitudes"})

    def settings(self, table: dict[str, Any], refuse: Callable[[str, str], ScenarioError]) -> dict[str, Any]:
        alts = table.get("alpha_altitudes", list(DEFAULT_ALPHA_ALTITUDES))
        if not isinstance(alts, list):
            raise refuse("montecarlo.alpha_altitudes", "expected a list of altitudes such as [\"30 km\"]")
        out = []
        for a in alts:
            if not isinstance(a, str):
                raise refuse("montecarlo.alpha_altitudes", f"{a!r}: expected a quantity with a unit in m, e.g. "
                                                           "\"1 m\"")
            try:
                v = float(_k.parse_quantity_si(a, "m"))
            except ValueError as e:
                raise refuse("montecarlo.alpha_altitudes", str(e)) from None
            if not math.isfinite(v):
                raise refuse("montecarlo.alpha_altitudes", f"{a!r} is not finite")
            out.append(v)
        return {"alpha_altitudes": out}

    def figures(self, settings: dict[str, Any]) -> list[Column]:
        return [Column(*f) for f in _k.montecarlo_figures(list(settings.get("alpha_altitudes", [])))]

    def nominal(self, scenario: Any, settings: dict[str, Any]) -> Nominal:
        fig, frame, stopped, table, summary, resolved = _k.montecarlo_nominal(
            scenario._core, list(settings["alpha_altitudes"]))
        # without a nominal impact (a time or Mach stop) there is no footprint origin: offsets stay NaN
        return Nominal(list(fig), list(frame) if stopped == "altitude" else None, stopped,
                       _result("nominal", table, summary, resolved, stopped))

    def run_chunk(self, scenario: Any, setters: Sequence[int], values: F64, context: Any, settings: dict[str, Any],
                  keep: Sequence[float | None]) -> tuple[F64, list[tuple[bool, str]], list[Any]]:
        frame = None if context is None else [float(x) for x in context]
        fig, status, hist = _k.montecarlo_chunk(scenario._core, list(setters), np.asarray(values).ravel().tolist(),
                                                frame, list(settings["alpha_altitudes"]), list(keep))
        return np.asarray(fig), list(status), list(hist)

    def history_result(self, history: Any, run_id: int, scenario_text: str, stopped_by: str,
                       figures: dict[str, float], units: dict[str, str]) -> FlightResult:
        """Run ``run_id``'s time history (rows × COLUMNS) as a flight result: `quatdyn view` reads it, its
        summary is the run's figures of merit and its own (dispersed) vehicle's mass properties."""
        v = vehicle(None, Scenario(scenario_text))
        own = {"mass": (v.mass, "kg"), "length": (v.length, "m"), "cg_station": (v.cg_station, "m"),
               "cg_offset": (v.cg_offset, "m"), "principal_axis_tilt": (v.principal_axis_tilt_deg, "deg"),
               **{f"principal_moment_{i + 1}": (float(m), "kg*m^2") for i, m in enumerate(v.principal_moments)}}
        return FlightResult(study=self.name, case=f"run {run_id}",
                            columns={c[0]: np.ascontiguousarray(history[:, i]) for i, c in enumerate(COLUMNS)},
                            units={c[0]: c[1] for c in COLUMNS}, descriptions={c[0]: c[2] for c in COLUMNS},
                            summary={**{k: x for k, (x, _) in own.items()}, **figures},
                            summary_units={**{k: u for k, (_, u) in own.items()}, **units}, scenario=scenario_text,
                            stopped_by=stopped_by, conventions=dict(CONVENTIONS))


class ReentryStudy(FlightStudy):
    """Seed 001's re-entry cone study (``quatdyn reentry``): the flight study with the preset vehicles (empty,
    window, warhead) as its cases and the standard entry as its default scenario.

    >>> REENTRY.cases(REENTRY.default_scenario(), None, has_file=True)
    [None]
    """

    name = "reentry"
    verb = "reentry"
    title = "seed 001's re-entry cone study"
    help = "seed 001's re-entry cone study: 6-DOF entries, summary, Parquet/CSV outputs"

    def default_scenario(self) -> Scenario:
        return Scenario()

    def heading(self, scenario: Any) -> str:
        return "re-entry cone study (seed 001)"

    def cases(self, scenario: Any, requested: str | None = None, has_file: bool = True) -> list[str | None]:
        if requested == "all" or (requested is None and not has_file):
            return list(_PRESETS)
        if requested is not None and requested not in _PRESETS:
            raise InputError(f"unknown case {requested!r}: expected one of {', '.join(_PRESETS)} or all",
                             argument="case")
        return [requested]

    def progress_total(self, scenario: Any, case: str | None) -> tuple[float, str]:
        info = scenario.info(case)
        return float(info["entry_altitude"]) - float(info["stop_altitude"]), "km"

    def run(self, scenario: Any, case: str | None = None,
            progress: Callable[[float, str], Any] | None = None) -> FlightResult:
        h0 = float(scenario.info(case)["entry_altitude"])
        report = None if progress is None else (lambda t, h: progress(max(0.0, h0 - h), f"{h / 1e3:6.1f} km"))
        return _run(scenario, case, report)


#: the flight study
FLIGHT = FlightStudy()
#: the re-entry study
REENTRY = ReentryStudy()
