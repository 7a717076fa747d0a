"""A toy study on quatdyn's study framework (docs/architecture.md): the tennis-racket (Dzhanibekov) flip of a
rigid body spun about its intermediate principal axis, with a small perturbation about the others.

It is a :class:`quatdyn.studies.framework.TableStudy`: the scenario is a TOML table (``tumbling.toml``), the
configuration is read from it here, a run is one call of :func:`quatdyn.dynamics.simulate_attitude`, and the
framework does the rest — ``quatdyn run``, ``--show-scenario``, ``--report``, ``quatdyn montecarlo`` (sampling,
Dask, parts, statistics, report) and ``quatdyn view`` — with no change to it::

    quatdyn run examples/toy_study/tumbling.toml --study examples/toy_study/tumbling.py:STUDY --report
    quatdyn montecarlo examples/toy_study/tumbling.toml --study examples/toy_study/tumbling.py:STUDY --report

Physics: torque-free Euler equations, I ω̇ + ω × I ω = 0 (Euler 1765; Landau & Lifshitz, Mechanics §37). About
the intermediate axis a perturbation ε about x grows as ω₁ = ε cosh λt, λ² = ω₂² (I₂ − I₁)(I₃ − I₂)/(I₁ I₃),
until the motion follows the separatrix (the tanh/sech limit of the elliptic solution), so the first flip comes
at about t₀ = ln(4c₁ω₂/ε)/λ, c₁² = I₂(I₃ − I₂)/(I₁(I₃ − I₁)); kinetic energy and angular momentum are conserved.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from quatdyn import ScenarioError
from quatdyn.dynamics import simulate_attitude
from quatdyn.studies.framework import Column, StudyResult, TableStudy


@dataclass(frozen=True)
class Tumble:
    """A run's configuration: principal moments (kg·m²), initial body rates (rad/s), duration and sample step (s)."""

    inertia: tuple[float, float, float]
    omega0_b: tuple[float, float, float]
    duration: float
    step: float


def _number(table: dict[str, Any], key: str, unit: str, default: str) -> float:
    from quatdyn import _quatdyn as _k

    section, name = key.split(".")
    text = table.get(section, {}).get(name, default)
    if not isinstance(text, str):
        raise ScenarioError(f"{key}: {text!r} needs a unit, e.g. \"1 {unit}\"", key=key, reason="needs a unit")
    try:
        return float(_k.parse_quantity_si(text, unit))
    except ValueError as e:
        raise ScenarioError(f"{key}: {e}", key=key, reason=str(e)) from None


class TumblingStudy(TableStudy):
    """The tennis-racket flip: one run, its time series and the time of the first flip."""

    name = "tumbling"
    title = "the tennis-racket flip"
    help = "a body spun about its intermediate axis flips (examples/toy_study)"
    units = {"body.ixx": "kg*m^2", "body.iyy": "kg*m^2", "body.izz": "kg*m^2", "spin.x": "rad/s", "spin.y": "rad/s",
             "spin.z": "rad/s", "run.duration": "s", "run.step": "s"}
    columns = (Column("t", "s", "time"), Column("omega_x", "rad/s", "body rate about x_b, relative to inertial"),
               Column("omega_y", "rad/s", "body rate about the intermediate axis y_b"),
               Column("omega_z", "rad/s", "body rate about z_b"),
               Column("y_axis_n_y", "1", "the body y axis' component along its initial direction"),
               Column("energy_error", "1", "relative kinetic-energy error (E − E₀)/E₀"))
    conventions = {"quaternion": "q_nb scalar first, body → inertial", "units": "SI",
                   "body_axes": "principal axes, I_xx < I_yy < I_zz"}
    main_figures = ("flip_time", "peak_omega_x", "energy_drift")
    defaults = {"body": {"ixx": "1 kg*m^2", "iyy": "2 kg*m^2", "izz": "2.5 kg*m^2"},
                "spin": {"x": "0.01 rad/s", "y": "2 rad/s", "z": "0 rad/s"}, "run": {"duration": "15 s", "step": "0.01 s"}}

    def configure(self, table: dict[str, Any]) -> Tumble:
        known = {"body": {"ixx", "iyy", "izz"}, "spin": {"x", "y", "z"}, "run": {"duration", "step"}, "title": None}
        for k, v in table.items():
            if k not in known:
                raise ScenarioError(f"{k}: unknown table (expected body, spin, run)", key=k, reason="unknown table")
            sub = known[k]
            if isinstance(v, dict) and sub is not None:
                for name in v:
                    if name not in sub:
                        raise ScenarioError(f"{k}.{name}: unknown key", key=f"{k}.{name}", reason="unknown key")
        ixx, iyy, izz = (_number(table, f"body.{a}", "kg*m^2", d)
                         for a, d in (("ixx", "1 kg*m^2"), ("iyy", "2 kg*m^2"), ("izz", "2.5 kg*m^2")))
        if not 0 < ixx < iyy < izz:
            raise ScenarioError("body: the moments must be positive and I_xx < I_yy < I_zz (y the intermediate axis)",
                                key="body", reason="I_xx < I_yy < I_zz")
        if izz > ixx + iyy:
            raise ScenarioError("body.izz: a rigid body has I_zz <= I_xx + I_yy (the triangle inequality)",
                                key="body.izz", reason="the triangle inequality")
        w = tuple(_number(table, f"spin.{a}", "rad/s", d) for a, d in (("x", "0.01 rad/s"), ("y", "2 rad/s"),
                                                                        ("z", "0 rad/s")))
        if not all(math.isfinite(x) for x in w):
            raise ScenarioError("spin: the rates must be finite", key="spin", reason="not finite")
        duration, step = _number(table, "run.duration", "s", "20 s"), _number(table, "run.step", "s", "0.01 s")
        if not (duration > 0 and 0 < step <= duration and duration / step <= 1e6):
            raise ScenarioError("run: 0 < step <= duration, at most 10^6 samples", key="run.step", reason="step")
        return Tumble((ixx, iyy, izz), (w[0], w[1], w[2]), duration, step)

    def progress_total(self, scenario: Any, case: str | None) -> tuple[float, str]:
        return scenario.config.duration, "s"

    def execute(self, config: Tumble, case: str | None, progress: Callable[[float, str], Any] | None) -> StudyResult:
        t = np.arange(0.0, config.duration + 0.5 * config.step, config.step)
        res = simulate_attitude(config.inertia, [1.0, 0.0, 0.0, 0.0], config.omega0_b, (0.0, float(t[-1])),
                                t_eval=t, rtol=1e-10, atol=1e-12)
        if progress:
            progress(config.duration, f"{len(t)} samples")
        q = np.asarray(res.q_nb)
        # the body y axis in the inertial frame, its component along its initial direction (n_y)
        w_, x_, y_, z_ = q.T
        y_n_y = 1.0 - 2.0 * (x_**2 + z_**2)
        w = np.asarray(res.omega_b)
        e = np.asarray(res.energy)
        flipped = np.flatnonzero(y_n_y < 0.0)
        flip = float(res.t[flipped[0]]) if flipped.size else math.nan
        summary = {"flip_time": (flip, "s"), "peak_omega_x": (float(np.max(np.abs(w[:, 0]))), "rad/s"),
                   "energy_drift": (float(np.max(np.abs(e - e[0])) / e[0]), "1")}
        return self.result({"t": res.t, "omega_x": w[:, 0], "omega_y": w[:, 1], "omega_z": w[:, 2],
                            "y_axis_n_y": y_n_y, "energy_error": (e - e[0]) / e[0]}, summary,
                           "flipped" if flipped.size else "time", case)

    def figures(self, settings: dict[str, Any]) -> list[Column]:
        return [Column("flip_time", "s", "time of the first flip (the body y axis past 90° from its start)"),
                Column("peak_omega_x", "rad/s", "largest |ω_x| of the run"),
                Column("energy_drift", "1", "largest relative kinetic-energy error")]


#: the study, as ``--study examples/toy_study/tumbling.py:STUDY`` names it
STUDY = TumblingStudy()
