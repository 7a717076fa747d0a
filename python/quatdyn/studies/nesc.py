"""quatdyn against NASA's NESC 6-DOF check cases (NASA/TM-2015-218675): the reference tools' band per variable,
our worst excursion from it, and a picture per case (``make nesc``).

The reference data (``examples/nesc/reference``, copied by ``tools/import_nesc.py`` with its provenance) are the
report's: feet, slugs, pounds, degrees. A variable passes at a sample when our value lies inside
[min, max] of the tools that wrote it, widened by the stated tolerance ``TOLERANCE`` (in the report's units),
plus ``REL_TOLERANCE`` (10⁻⁶) of the value: the tools agree to more digits than their own unit conversions
carry (1 slug is 14.5939029 kg in the report and 14.593902937 kg exactly; constants such as the sea-level
density are printed in either system), so a band of zero width is still uncertain by that much. Angles are
compared modulo 360°.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import math
import pathlib
from typing import Any, Callable

import numpy as np
from numpy.typing import NDArray

F64 = NDArray[np.float64]
ROOT = pathlib.Path(__file__).resolve().parents[3] / "examples" / "nesc"
FT = 0.3048
SLUG = 14.593902937206364
LBF = 4.4482216152605

#: cases with reference data in the repository
CASES_WITH_DATA = (1, 2, 6, 9)

# (our column, NESC column, factor from SI to the report's units, is an angle, tolerance in the report's units)
_Var = tuple[str, str, float, bool, float]
VARIABLES: tuple[_Var, ...] = (
    ("altitude", "altitudeMsl_ft", 1 / FT, False, 0.01),
    ("latitude", "latitude_deg", 1.0, False, 1e-8),
    ("longitude", "longitude_deg", 1.0, False, 1e-8),
    ("v_north", "feVelocity_ft_s_X", 1 / FT, False, 1e-4),
    ("v_east", "feVelocity_ft_s_Y", 1 / FT, False, 1e-4),
    ("v_down", "feVelocity_ft_s_Z", 1 / FT, False, 1e-4),
    ("yaw", "eulerAngle_deg_Yaw", 1.0, True, 1e-3),
    ("pitch", "eulerAngle_deg_Pitch", 1.0, True, 1e-3),
    ("roll", "eulerAngle_deg_Roll", 1.0, True, 1e-3),
    ("p", "bodyAngularRateWrtEi_deg_s_Roll", 180 / math.pi, False, 1e-4),
    ("q", "bodyAngularRateWrtEi_deg_s_Pitch", 180 / math.pi, False, 1e-4),
    ("r", "bodyAngularRateWrtEi_deg_s_Yaw", 180 / math.pi, False, 1e-4),
    ("density", "airDensity_slug_ft3", FT**3 / SLUG, False, 1e-9),
    ("mach", "mach", 1.0, False, 1e-5),
    ("dynamic_pressure", "dynamicPressure_lbf_ft2", FT**2 / LBF, False, 1e-3),
)
#: the atmosphere's variables, compared only where the vehicle has aerodynamics
AIR = ("density", "mach", "dynamic_pressure")
TOLERANCE = {v[0]: v[4] for v in VARIABLES}
REL_TOLERANCE = 1e-6


def scenario_path(case: int) -> pathlib.Path:
    return ROOT / f"case{case:02d}.toml"


def reference(case: int) -> dict[str, dict[str, F64]]:
    """The tools' time histories of ``case``: {tool: {column: values}} in the report's units."""
    out: dict[str, dict[str, F64]] = {}
    for f in sorted((ROOT / "reference" / f"atmos_{case:02d}").glob("sim_*.csv")):
        with f.open() as fh:
            rows = list(csv.reader(fh))
        data = np.array(rows[1:], dtype=np.float64)
        out[f.stem] = {name: data[:, i] for i, name in enumerate(rows[0])}
    return out


@dataclasses.dataclass
class Excursion:
    """Our worst distance outside the tools' band for one variable (report's units), where, and how it compares
    with the band's width there."""

    variable: str
    unit: str
    worst: float
    time: float
    band_width: float
    tolerance: float
    n_tools: int

    @property
    def passed(self) -> bool:
        return self.worst <= self.tolerance

    @property
    def relative(self) -> float:
        """Worst excursion over the band's width at that sample (0 inside the band)."""
        return 0.0 if self.worst == 0 else self.worst / self.band_width if self.band_width > 0 else math.inf


def has_aerodynamics(result: Any) -> bool:
    """Whether the run's vehicle has aerodynamics (its resolved scenario's ``aerodynamics.model``)."""
    import tomllib

    return bool(tomllib.loads(result.scenario).get("aerodynamics", {}).get("model") != "none")


def _wrap(x: F64) -> F64:
    return (x + 180.0) % 360.0 - 180.0


def compare(case: int, result: Any) -> list[Excursion]:
    """Our run ``result`` (a ``quatdyn.flight.run`` result) against the band of ``case``'s tools."""
    tools = reference(case)
    t_ref = next(iter(tools.values()))["time"]
    aero = has_aerodynamics(result)
    out = []
    for ours, theirs, factor, angle, tol in VARIABLES:
        if ours in AIR and not aero:
            continue
        have = [d for d in tools.values() if theirs in d]
        if not have:
            continue
        mine = np.interp(t_ref, result["t"], result[ours] * factor)
        stack = np.vstack([np.interp(t_ref, d["time"], d[theirs]) for d in have])
        if angle:
            stack = mine + _wrap(stack - mine)
        lo, hi = stack.min(axis=0), stack.max(axis=0)
        exc = np.maximum(0.0, np.maximum(mine - hi, lo - mine))
        allowed = tol + REL_TOLERANCE * np.abs(mine)
        k = int(np.argmax(exc / allowed))
        out.append(Excursion(ours, _unit(theirs), float(exc[k]), float(t_ref[k]), float(hi[k] - lo[k]),
                             float(allowed[k]), len(have)))
    return out


def _unit(column: str) -> str:
    for token, unit in (("_ft_s2", "ft/s^2"), ("_ft_s", "ft/s"), ("_deg_s", "deg/s"), ("_deg", "deg"),
                        ("_slug_ft3", "slug/ft^3"), ("_lbf_ft2", "lbf/ft^2"), ("_ft", "ft")):
        if token in column:
            return unit
    return "1"


def table(case: int, excursions: list[Excursion]) -> str:
    lines = [f"NESC case {case}: worst excursion outside the band of the reference tools",
             f"  {'variable':<17}{'unit':<11}{'worst':>12}{'at t':>7}{'band width':>13}{'/width':>9}"
             f"{'allowed':>11}  tools"]
    for e in excursions:
        rel = "inside" if e.worst == 0 else f"{e.relative:.3g}"
        lines.append(f"  {e.variable:<17}{e.unit:<11}{e.worst:>12.3g}{e.time:>7.1f}{e.band_width:>13.3g}"
                     f"{rel:>9}{e.tolerance:>11.1e}  {e.n_tools}{'' if e.passed else '  FAIL'}")
    return "\n".join(lines)


def plot(case: int, result: Any, path: pathlib.Path) -> pathlib.Path:
    """Our run over the reference tools' curves, one panel per compared variable."""
    from quatdyn.views.plotting import _pyplot, _save

    plt = _pyplot()
    tools = reference(case)
    aero = has_aerodynamics(result)
    vars_ = [v for v in VARIABLES if (v[0] not in AIR or aero) and any(v[1] in d for d in tools.values())]
    ncol = 3
    nrow = math.ceil(len(vars_) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 2.6 * nrow), squeeze=False, sharex=True)
    for ax, (ours, theirs, factor, angle, _) in zip(axes.flat, vars_):
        mine = result[ours] * factor
        for name, d in tools.items():
            if theirs in d:
                y = d[theirs]
                if angle:
                    y = np.interp(d["time"], result["t"], mine) + _wrap(y - np.interp(d["time"], result["t"], mine))
                ax.plot(d["time"], y, lw=2.5, alpha=0.45, label=name.replace("sim_", "tool "))
        ax.plot(result["t"], mine, "k--", lw=1.0, label="quatdyn")
        ax.set_title(f"{ours} [{_unit(theirs)}]", fontsize=9)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(vars_):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]", fontsize=8)
    axes.flat[0].legend(fontsize=6, loc="best")
    fig.suptitle(f"NESC check case {case}: quatdyn (dashed) over the reference tools (NASA/TM-2015-218675)",
                 fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def main(argv: list[str] | None = None) -> int:
    from quatdyn.studies import flight

    p = argparse.ArgumentParser(description="quatdyn against the NESC 6-DOF check cases: tables and PNGs")
    p.add_argument("--out", default="out/nesc", help="directory for the PNGs (default out/nesc)")
    args = p.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    failed = 0
    for case in CASES_WITH_DATA:
        r = flight.run(scenario_path(case))
        ex = compare(case, r)
        failed += sum(not e.passed for e in ex)
        print(table(case, ex))
        print(f"  wrote {plot(case, r, out / f'nesc_case{case:02d}.png')}")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
