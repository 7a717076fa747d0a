"""The navigation study (``quatdyn navigate SCENARIO.toml``): a trajectory of segments, an IMU of a grade, GNSS
at a rate with noise and outages, and a filter — free-inertial or INS/GNSS — run against the truth the
trajectory-to-IMU generator gives (docs/navigation.md). It is a :class:`~quatdyn.studies.framework.TableStudy`:
the command line, ``--show-scenario``, the report, ``quatdyn montecarlo --study navigation`` and ``quatdyn view``
come from the framework.

The scenario (every key optional; units explicit)::

    title = "INS/GNSS over a manoeuvring flight"
    [start]      lat = "45 deg", lon = "7 deg", alt = "300 m", speed = "20 m/s", heading = "0 deg"
    [trajectory] segments = ["straight 20 s", "turn 10 s 90 deg", "climb 5 s 3 deg", "accelerate 10 s 10 m/s"]
    [imu]        grade = "tactical" (consumer, tactical, navigation), rate = "100 1/s", seed = 1.0
    [gnss]       rate = "1 1/s", sigma_pos = "2 m", sigma_vel = "0.1 m/s", velocity = true,
                 outages = ["100 s 160 s"], seed = 2.0
    [filter]     mode = "ins_gnss" (or "free"), coning = 2, method = "joseph", interval = "0.1 s", smooth = false

The seeds are floats so that a Monte Carlo dispersion (``distribution = "uniform"`` over them) draws a new
sensor record per run, from (seed, run) alone.

Examples
--------
>>> from quatdyn.studies.framework import get
>>> st = get("navigation")
>>> res = st.run(st.load('[trajectory]\\nsegments = ["straight 20 s"]'))
>>> res.summary["horizontal_error_max"] < 10.0, res.stopped_by
(True, 'end')
"""

from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass, replace
from typing import Any, Callable, Sequence

import numpy as np
from numpy.typing import NDArray

from quatdyn import _quatdyn as _k
from quatdyn.errors import ScenarioError
from quatdyn.navigation import IMU_GRADES, GnssData, NavState, Segment, imu_from_trajectory, ins_gnss, strapdown
from quatdyn.studies.framework import Column, StudyResult, TableStudy, ViewOptions

__all__ = ["NAVIGATION", "NavigationConfig", "NavigationStudy"]

F64 = NDArray[np.float64]
_A, _E2 = 6378137.0, 6.69437999014e-3  # WGS-84 (NIMA TR8350.2 Table 3.1), for metres of latitude and longitude


@dataclass(frozen=True)
class NavigationConfig:
    """A run's configuration, SI (angles in degrees where the navigation face takes them)."""

    start: NavState
    segments: tuple[Segment, ...]
    grade: str
    rate_hz: float
    imu_seed: int
    gnss_rate_hz: float
    sigma_pos: float
    sigma_vel: float
    velocity: bool
    outages: tuple[tuple[float, float], ...]
    gnss_seed: int
    mode: str
    coning: int
    method: str
    interval: float
    smooth: bool


def _err(key: str, why: str) -> ScenarioError:
    return ScenarioError(f"{key}: {why}", key=key, reason=why)


def _quantity(text: Any, unit: str, key: str) -> float:
    if isinstance(text, (int, float)) and not isinstance(text, bool) and unit in ("", "1"):
        return float(text)
    if not isinstance(text, str):
        raise _err(key, f"{text!r} needs a unit, e.g. \"1 {unit}\"")
    try:
        return float(_k.parse_quantity_si(text, unit))
    except ValueError as e:
        raise _err(key, str(e)) from None


def _segment(text: Any, i: int) -> Segment:
    key = f"trajectory.segments[{i}]"
    if not isinstance(text, str):
        raise _err(key, f"{text!r} is not a segment (e.g. \"turn 10 s 90 deg\")")
    parts = text.split()
    kinds = {"straight": 0, "turn": 1, "climb": 1, "accelerate": 1}
    if not parts or parts[0] not in kinds or len(parts) != 3 + 2 * kinds[parts[0]]:
        raise _err(key, f"{text!r}: expected \"straight T s\", \"turn T s A deg\", \"climb T s A deg\" or "
                        "\"accelerate T s V m/s\"")
    duration = _quantity(" ".join(parts[1:3]), "s", key)
    if not duration > 0.0:
        raise _err(key, f"the duration must be positive, got {duration:g} s")
    if parts[0] == "straight":
        return Segment.straight(duration)
    if parts[0] == "accelerate":
        return Segment.accelerate(duration, _quantity(" ".join(parts[3:5]), "m/s", key))
    angle = math.degrees(_quantity(" ".join(parts[3:5]), "rad", key))
    return Segment.turn(duration, angle) if parts[0] == "turn" else Segment.climb(duration, angle)


class NavigationStudy(TableStudy):
    """Strapdown navigation, free-inertial or INS/GNSS, against the generator's truth."""

    name = "navigation"
    verb = "navigate"
    title = "inertial navigation: strapdown and INS/GNSS"
    help = "strapdown INS and INS/GNSS on a trajectory of segments, against its exact truth (docs/navigation.md)"
    units = {"start.lat": "rad", "start.lon": "rad", "start.alt": "m", "start.speed": "m/s", "start.heading": "rad",
             "imu.rate": "1/s", "gnss.rate": "1/s", "gnss.sigma_pos": "m", "gnss.sigma_vel": "m/s",
             "filter.interval": "s"}
    defaults = {"start": {"lat": "45 deg", "lon": "7 deg", "alt": "300 m", "speed": "20 m/s", "heading": "0 deg"},
                "trajectory": {"segments": ["straight 20 s", "turn 10 s 90 deg", "accelerate 10 s 10 m/s",
                                            "turn 10 s -90 deg", "straight 30 s", "turn 20 s 180 deg",
                                            "straight 20 s"]},
                "imu": {"grade": "tactical", "rate": "100 1/s", "seed": 1.0},
                "gnss": {"rate": "1 1/s", "sigma_pos": "2 m", "sigma_vel": "0.1 m/s", "velocity": True,
                         "outages": [], "seed": 2.0},
                "filter": {"mode": "ins_gnss", "coning": 2, "method": "joseph", "interval": "0.1 s",
                           "smooth": False}}
    columns = (
        Column("t", "s", "time"),
        Column("lat", "deg", "latitude, estimated"), Column("lon", "deg", "longitude, estimated"),
        Column("alt", "m", "height above the WGS-84 ellipsoid, estimated"),
        Column("lat_true", "deg", "latitude, true"), Column("lon_true", "deg", "longitude, true"),
        *(Column(f"err_{a}", "m", f"position error, {n} (true minus estimate)")
          for a, n in (("n", "north"), ("e", "east"), ("d", "down"))),
        *(Column(f"err_v{a}", "m/s", f"velocity error, {n}") for a, n in (("n", "north"), ("e", "east"),
                                                                          ("d", "down"))),
        *(Column(f"err_att_{a}", "rad", f"attitude error ψ about {n} (C_true = (I + [ψ×]) C_est)")
          for a, n in (("n", "north"), ("e", "east"), ("d", "down"))),
        *(Column(f"sigma_{a}", "m", f"the filter's 1σ of the {n} position error") for a, n in
          (("n", "north"), ("e", "east"), ("d", "down"))),
        *(Column(f"sigma_v{a}", "m/s", f"the filter's 1σ of the {n} velocity error") for a, n in
          (("n", "north"), ("e", "east"), ("d", "down"))),
        *(Column(f"sigma_att_{a}", "rad", f"the filter's 1σ of ψ about {n}") for a, n in
          (("n", "north"), ("e", "east"), ("d", "down"))),
        *(Column(f"gyro_bias_{a}", "rad/s", f"gyro bias about x_b… ({a}), estimated") for a in "xyz"),
        *(Column(f"gyro_bias_true_{a}", "rad/s", f"gyro bias ({a}), as drawn") for a in "xyz"),
        *(Column(f"accel_bias_{a}", "m/s^2", f"accelerometer bias ({a}), estimated") for a in "xyz"),
        *(Column(f"accel_bias_true_{a}", "m/s^2", f"accelerometer bias ({a}), as drawn") for a in "xyz"),
        Column("nis", "1", "normalized innovation squared of the fix at this epoch (NaN: none)"),
        Column("nis_dof", "1", "its degrees of freedom"),
    )
    conventions = {"frame": "NED; errors true minus estimate", "quaternion": "q_nb scalar first, body → NED",
                   "attitude_error": "C_nb,true = (I + [ψ×]) C_nb,est", "imu": "increments in body axes",
                   "units": "SI; latitude and longitude in degrees"}
    main_figures = ("horizontal_error_final", "horizontal_error_max", "attitude_error_max", "nis_mean")

    def configure(self, table: dict[str, Any]) -> NavigationConfig:
        known = {"title": None, "start": {"lat", "lon", "alt", "speed", "heading"}, "trajectory": {"segments"},
                 "imu": {"grade", "rate", "seed"},
                 "gnss": {"rate", "sigma_pos", "sigma_vel", "velocity", "outages", "seed"},
                 "filter": {"mode", "coning", "method", "interval", "smooth"}}
        for k, v in table.items():
            if k not in known:
                raise _err(k, f"unknown table (expected {', '.join(x for x in known if x != 'title')})")
            if isinstance(v, dict):
                for name in v:
                    if name not in (known[k] or ()):
                        raise _err(f"{k}.{name}", "unknown key")
        s, tr, im, gn, fi = (table[k] for k in ("start", "trajectory", "imu", "gnss", "filter"))
        lat = math.degrees(_quantity(s["lat"], "rad", "start.lat"))
        if not -90.0 <= lat <= 90.0:
            raise _err("start.lat", f"{lat:g}° is beyond ±90°")
        lon = math.degrees(_quantity(s["lon"], "rad", "start.lon"))
        alt = _quantity(s["alt"], "m", "start.alt")
        speed = _quantity(s["speed"], "m/s", "start.speed")
        if speed < 0.0:
            raise _err("start.speed", f"{speed:g} m/s is negative")
        heading = _quantity(s["heading"], "rad", "start.heading")
        q = [math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2)]
        start = NavState(lat, lon, alt, np.array([speed * math.cos(heading), speed * math.sin(heading), 0.0]), np.array(q))
        segs = tr["segments"]
        if not isinstance(segs, list) or not segs:
            raise _err("trajectory.segments", "needs a list of segments, e.g. [\"straight 60 s\"]")
        segments = tuple(_segment(x, i) for i, x in enumerate(segs))
        grade = im["grade"]
        if grade not in IMU_GRADES:
            raise _err("imu.grade", f"{grade!r} is not one of {', '.join(IMU_GRADES)}")
        rate = _quantity(im["rate"], "1/s", "imu.rate")
        g_rate = _quantity(gn["rate"], "1/s", "gnss.rate")
        duration = sum(x.duration for x in segments)
        if not (0 < rate <= 2000 and rate * duration <= 2e7):
            raise _err("imu.rate", f"{rate:g}/s over {duration:g} s: the rate must be in (0, 2000]/s and the run at "
                                   "most 2e7 samples")
        if not 0 < g_rate <= rate:
            raise _err("gnss.rate", f"{g_rate:g}/s must be positive and at most the IMU's {rate:g}/s")
        outages = []
        for i, o in enumerate(gn["outages"]):
            parts = o.split() if isinstance(o, str) else []
            if len(parts) != 4:
                raise _err(f"gnss.outages[{i}]", f"{o!r}: expected \"START s STOP s\"")
            a = _quantity(" ".join(parts[:2]), "s", f"gnss.outages[{i}]")
            b = _quantity(" ".join(parts[2:]), "s", f"gnss.outages[{i}]")
            if not 0 <= a < b:
                raise _err(f"gnss.outages[{i}]", f"an outage runs from 0 ≤ start < stop, got {a:g} s to {b:g} s")
            outages.append((a, b))
        mode = fi["mode"]
        if mode not in ("ins_gnss", "free"):
            raise _err("filter.mode", f"{mode!r} is not 'ins_gnss' or 'free'")
        coning = fi["coning"]
        if coning not in (1, 2, 3, 4):
            raise _err("filter.coning", f"{coning!r}: 1–4 IMU samples per attitude update")
        if fi["method"] not in ("joseph", "ud"):
            raise _err("filter.method", f"{fi['method']!r} is not 'joseph' or 'ud'")
        interval = _quantity(fi["interval"], "s", "filter.interval")
        if not interval > 0:
            raise _err("filter.interval", f"{interval:g} s is not positive")
        for key, v in (("gnss.velocity", gn["velocity"]), ("filter.smooth", fi["smooth"])):
            if not isinstance(v, bool):
                raise _err(key, f"{v!r} is not true or false")
        sp, sv = _quantity(gn["sigma_pos"], "m", "gnss.sigma_pos"), _quantity(gn["sigma_vel"], "m/s", "gnss.sigma_vel")
        if not (sp > 0 and sv > 0):
            raise _err("gnss.sigma_pos", "the GNSS σ must be positive")
        seeds = []
        for key, v in (("imu.seed", im["seed"]), ("gnss.seed", gn["seed"])):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise _err(key, f"{v!r} is not a seed (a number ≥ 0)")
            seeds.append(int(v))
        return NavigationConfig(start, segments, grade, rate, seeds[0], g_rate, sp, sv, gn["velocity"],
                                tuple(outages), seeds[1], mode, coning, fi["method"], interval, fi["smooth"])

    def default_scenario(self) -> Any:
        """Without a file, the study's own manoeuvring flight (its :attr:`defaults`)."""
        return self.load("")

    def case_name(self, scenario: Any, case: str | None) -> str:
        return str(scenario.table.get("title") or f"{scenario.config.grade} {scenario.config.mode}")

    def progress_total(self, scenario: Any, case: str | None) -> tuple[float, str]:
        return float(sum(s.duration for s in scenario.config.segments)), "s"

    def execute(self, config: NavigationConfig, case: str | None,
                progress: Callable[[float, str], Any] | None) -> StudyResult:
        imu, truth = imu_from_trajectory(config.start, config.segments, config.rate_hz)
        errors = IMU_GRADES[config.grade]
        # the 15-state filter models no scale factor or misalignment: the drawn sensor has none either
        errors = replace(errors, gyro_scale=0.0, accel_scale=0.0, gyro_misalignment=0.0, accel_misalignment=0.0)
        measured, drawn = errors.corrupt(imu, seed=config.imu_seed)
        lat0 = math.radians(config.start.lat)
        rn = _A * (1 - _E2) / (1 - _E2 * math.sin(lat0) ** 2) ** 1.5
        re = _A / math.sqrt(1 - _E2 * math.sin(lat0) ** 2)
        if config.mode == "free":
            sol = strapdown(config.start, measured, coning=config.coning)
            sigma = np.full((len(sol.t), 15), np.nan)
            bg = ba = np.zeros((len(sol.t), 3))
            nis_at = np.full(len(sol.t), np.nan)
            dof_at = np.full(len(sol.t), np.nan)
        else:
            step = max(1, int(round(config.rate_hz / config.gnss_rate_hz)))
            k = np.arange(step, len(truth.t), step)
            keep = np.array([not any(a <= truth.t[i] <= b for a, b in config.outages) for i in k], dtype=bool)
            k = k[keep]
            rng = np.random.default_rng(np.random.SeedSequence(config.gnss_seed))
            noise = config.sigma_pos * rng.standard_normal((len(k), 3))
            vel = truth.v_ned[k] + config.sigma_vel * rng.standard_normal((len(k), 3)) if config.velocity else None
            gnss = GnssData(truth.t[k], truth.lat[k] + np.degrees(noise[:, 0] / rn),
                            truth.lon[k] + np.degrees(noise[:, 1] / (re * math.cos(lat0))),
                            truth.alt[k] - noise[:, 2], config.sigma_pos, vel,
                            config.sigma_vel if config.velocity else None)
            sigma0 = [config.sigma_pos] * 3 + [config.sigma_vel] * 3 + [1e-3, 1e-3, 5e-3] + \
                [errors.gyro_bias] * 3 + [errors.accel_bias] * 3
            sol = ins_gnss(config.start, measured, gnss, errors, sigma0=sigma0, smooth=config.smooth,
                           coning=config.coning, method=config.method, interval=config.interval)
            sigma, bg, ba = sol.sigma, sol.gyro_bias, sol.accel_bias
            nis_at = np.full(len(sol.t), np.nan)
            dof_at = np.full(len(sol.t), np.nan)
            at = np.searchsorted(sol.t, sol.nis_t - 1e-9)
            at = np.clip(at, 0, len(sol.t) - 1)
            nis_at[at], dof_at[at] = sol.nis, sol.nis_dof
        if progress:
            progress(float(sol.t[-1] - sol.t[0]), f"{len(sol.t)} epochs")
        i = np.clip(np.rint((sol.t - truth.t[0]) * config.rate_hz).astype(int), 0, len(truth.t) - 1)
        dlon = (truth.lon[i] - sol.lon + 180.0) % 360.0 - 180.0
        err_p = np.column_stack([np.radians(truth.lat[i] - sol.lat) * rn,
                                 np.radians(dlon) * re * np.cos(np.radians(truth.lat[i])), sol.alt - truth.alt[i]])
        err_v = truth.v_ned[i] - sol.v_ned
        err_a = _attitude_error(truth.q_nb[i], sol.q_nb)
        j = np.minimum(i, len(drawn["gyro_bias"]) - 1)
        cols: dict[str, F64] = {"t": sol.t, "lat": sol.lat, "lon": sol.lon, "alt": sol.alt,
                                "lat_true": truth.lat[i], "lon_true": truth.lon[i]}
        for n, a in enumerate("ned"):
            cols[f"err_{a}"], cols[f"err_v{a}"], cols[f"err_att_{a}"] = err_p[:, n], err_v[:, n], err_a[:, n]
            cols[f"sigma_{a}"], cols[f"sigma_v{a}"], cols[f"sigma_att_{a}"] = sigma[:, n], sigma[:, 3 + n], sigma[:, 6 + n]
        for n, a in enumerate("xyz"):
            cols[f"gyro_bias_{a}"], cols[f"accel_bias_{a}"] = bg[:, n], ba[:, n]
            cols[f"gyro_bias_true_{a}"] = drawn["gyro_bias"][j, n]
            cols[f"accel_bias_true_{a}"] = drawn["accel_bias"][j, n]
        cols["nis"], cols["nis_dof"] = nis_at, dof_at
        horiz = np.hypot(err_p[:, 0], err_p[:, 1])
        att = np.linalg.norm(err_a, axis=1)
        inside = np.abs(err_p) < 3.0 * sigma[:, :3]
        summary = {"horizontal_error_final": (float(horiz[-1]), "m"), "horizontal_error_max": (float(horiz.max()), "m"),
                   "horizontal_error_rms": (float(np.sqrt(np.mean(horiz**2))), "m"),
                   "vertical_error_max": (float(np.abs(err_p[:, 2]).max()), "m"),
                   "velocity_error_rms": (float(np.sqrt(np.mean(np.sum(err_v**2, axis=1)))), "m/s"),
                   "attitude_error_max": (float(att.max()), "rad"),
                   "nis_mean": (float(np.nanmean(nis_at)) if np.isfinite(nis_at).any() else math.nan, "1"),
                   "within_3_sigma": (float(inside.mean()) if config.mode != "free" else math.nan, "1")}
        return self.result(cols, summary, "end", case)

    def figures(self, settings: dict[str, Any]) -> list[Column]:
        return [Column("horizontal_error_final", "m", "horizontal position error at the end"),
                Column("horizontal_error_max", "m", "largest horizontal position error"),
                Column("horizontal_error_rms", "m", "RMS horizontal position error"),
                Column("vertical_error_max", "m", "largest vertical position error"),
                Column("velocity_error_rms", "m/s", "RMS velocity error"),
                Column("attitude_error_max", "rad", "largest attitude error"),
                Column("nis_mean", "1", "mean NIS of the fixes"),
                Column("within_3_sigma", "1", "share of position errors inside the filter's 3σ")]

    def views(self, results: Sequence[StudyResult], out: pathlib.Path, options: ViewOptions) -> list[pathlib.Path]:
        """The track over a latitude/longitude map, the errors against ±3σ, the biases against the truth, the NIS
        against its χ² band, and report.html with them and the summary."""
        from quatdyn.studies.navigation_views import navigation_report

        return navigation_report(results, pathlib.Path(out), self.title, options.log)


def _attitude_error(q_true: F64, q_est: F64) -> F64:
    """ψ with C_true = (I + [ψ×]) C_est: the rotation vector of q_true ⊗ q_est* (scalar first), in NED."""
    w1, x1, y1, z1 = q_true.T
    w2, x2, y2, z2 = q_est.T
    # q_true ⊗ conj(q_est), Hamilton
    w = w1 * w2 + x1 * x2 + y1 * y2 + z1 * z2
    x = -w1 * x2 + x1 * w2 - y1 * z2 + z1 * y2
    y = -w1 * y2 + x1 * z2 + y1 * w2 - z1 * x2
    z = -w1 * z2 - x1 * y2 + y1 * x2 + z1 * w2
    s = np.sign(w + (w == 0))
    v = np.column_stack([x, y, z]) * s[:, None]
    n = np.linalg.norm(v, axis=1)
    ang = 2.0 * np.arctan2(n, np.abs(w))
    scale = np.where(n > 1e-300, ang / np.where(n > 1e-300, n, 1.0), 2.0)
    return v * scale[:, None]


#: the navigation study, registered as ``navigation`` (``quatdyn navigate``)
NAVIGATION = NavigationStudy()
