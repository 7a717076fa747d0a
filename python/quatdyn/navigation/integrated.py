"""Loosely coupled INS/GNSS: the 15-state error-state Kalman filter with feedback over a whole run, in one
GIL-free call into Rust (``quatdyn_nav::ins_gnss``), and its Rauch–Tung–Striebel smoother.

The error state, NED and true minus estimate: δr (m), δv (m/s), ψ (rad; C_nb,true = (I + [ψ×]) C_nb,est),
δb_g (rad/s), δb_a (m/s²). Φ and Q by Van Loan over each filter interval, the update in Joseph's or the U-D
form, the lever arm of the antenna in position and velocity (docs/navigation.md).

Examples
--------
>>> import numpy as np, quatdyn.navigation as nav
>>> s = nav.NavState(45.0, 7.0, 300.0, [20.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
>>> imu, truth = nav.imu_from_trajectory(s, [nav.Segment.straight(20.0)], rate_hz=100.0)
>>> gnss = nav.GnssData(truth.t[100::100], truth.lat[100::100], truth.lon[100::100], truth.alt[100::100], 1.0)
>>> sol = nav.ins_gnss(s, imu, gnss, nav.IMU_GRADES["tactical"])
>>> sol.sigma.shape[1], len(sol.nis)
(15, 20)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import floats
from quatdyn._core.tables import frame
from quatdyn.errors import InputError
from quatdyn.navigation.imu import ImuErrors
from quatdyn.navigation.strapdown import ImuData, NavSolution, NavState, _coning, _first_bad

__all__ = ["ERROR_STATES", "GnssData", "InsGnssSolution", "align_fine", "ins_gnss"]

F64 = NDArray[np.float64]

#: the error state's components, in order, with their units
ERROR_STATES = (("dr_n", "m"), ("dr_e", "m"), ("dr_d", "m"), ("dv_n", "m/s"), ("dv_e", "m/s"), ("dv_d", "m/s"),
                ("psi_n", "rad"), ("psi_e", "rad"), ("psi_d", "rad"), ("bg_x", "rad/s"), ("bg_y", "rad/s"),
                ("bg_z", "rad/s"), ("ba_x", "m/s2"), ("ba_y", "m/s2"), ("ba_z", "m/s2"))


def _per_axis(v: Any, k: int, name: str) -> F64:
    a = floats(v, name)
    a = np.broadcast_to(a.reshape(-1, 3) if a.size % 3 == 0 and a.ndim else a, (k, 3)) if a.ndim < 2 else a
    if a.shape != (k, 3):
        raise InputError(f"`{name}` must be one σ, 3 (per NED axis) or ({k}, 3), got shape {np.shape(v)}",
                         argument=name)
    return np.ascontiguousarray(a, dtype=np.float64)


@dataclass(frozen=True)
class GnssData:
    """GNSS fixes: times ``t`` (K,) s, ``lat``, ``lon`` (degrees), ``alt`` (m), and their 1σ per NED axis
    ``sigma_pos`` (m: one number, 3, or (K, 3)); optionally the velocity ``v_ned`` (K, 3) m/s with
    ``sigma_vel``. Refused, naming the fix: NaN, times not increasing, a latitude beyond ±90°, σ ≤ 0.

    >>> g = GnssData([1.0, 2.0], [45.0, 45.0], [7.0, 7.0], [300.0, 300.0], [2.0, 2.0, 4.0])
    >>> len(g), g.sigma_pos[1].tolist()
    (2, [2.0, 2.0, 4.0])
    """

    t: F64
    lat: F64
    lon: F64
    alt: F64
    sigma_pos: Any
    v_ned: Any = None
    sigma_vel: Any = None
    table: F64 = field(init=False, repr=False)

    def __post_init__(self) -> None:
        t = floats(self.t, "t").ravel()
        k = len(t)
        cols = [floats(getattr(self, n), n).ravel() for n in ("lat", "lon", "alt")]
        if any(len(c) != k for c in cols):
            raise InputError("`t`, `lat`, `lon` and `alt` must have one entry per fix")
        sp = _per_axis(self.sigma_pos, k, "sigma_pos")
        if self.v_ned is None:
            v, sv = np.full((k, 3), np.nan), np.ones((k, 3))
        else:
            v = floats(self.v_ned, "v_ned").reshape(-1, 3)
            if v.shape != (k, 3) or self.sigma_vel is None:
                raise InputError("`v_ned` must be (K, 3) and comes with `sigma_vel`", argument="v_ned")
            sv = _per_axis(self.sigma_vel, k, "sigma_vel")
        for name, a in (("t", t), ("lat", cols[0]), ("lon", cols[1]), ("alt", cols[2]), ("sigma_pos", sp),
                        ("v_ned", v if self.v_ned is not None else np.zeros((k, 3))), ("sigma_vel", sv)):
            bad = _first_bad(~np.isfinite(a).reshape(k, -1).all(axis=1)) if k else None
            if bad is not None:
                raise InputError(f"`{name}` of fix {bad} is NaN or infinite", argument=name, index=bad)
        for name, a in (("sigma_pos", sp), ("sigma_vel", sv)):
            bad = _first_bad(~(a > 0).all(axis=1))
            if bad is not None:
                raise InputError(f"`{name}` of fix {bad} is not positive", argument=name, index=bad)
        bad = _first_bad(np.abs(cols[0]) > 90.0)
        if bad is not None:
            raise InputError(f"`lat` of fix {bad} is {cols[0][bad]:g}°, beyond ±90°", argument="lat", index=bad)
        bad = _first_bad(np.diff(t) <= 0.0)
        if bad is not None:
            raise InputError(f"`t` does not increase at fix {bad}", argument="t", index=bad)
        table = np.column_stack([t, np.radians(cols[0]), np.radians(cols[1]), cols[2], sp, v, sv]) if k else \
            np.zeros((0, 13))
        for name, a in (("t", t), ("lat", cols[0]), ("lon", cols[1]), ("alt", cols[2])):
            object.__setattr__(self, name, a)
        object.__setattr__(self, "sigma_pos", sp)
        object.__setattr__(self, "table", np.ascontiguousarray(table))

    def __len__(self) -> int:
        return len(self.t)

    def without(self, start: float, stop: float) -> "GnssData":
        """These fixes with those in [start, stop] s left out (an outage).

        >>> g = GnssData([1.0, 2.0, 3.0], [45.0] * 3, [7.0] * 3, [300.0] * 3, 2.0)
        >>> g.without(1.5, 2.5).t.tolist()
        [1.0, 3.0]
        """
        keep = (self.t < start) | (self.t > stop)
        v = None if self.v_ned is None else np.asarray(self.v_ned).reshape(-1, 3)[keep]
        sv = None if self.sigma_vel is None else _per_axis(self.sigma_vel, len(self.t), "sigma_vel")[keep]
        return GnssData(self.t[keep], self.lat[keep], self.lon[keep], self.alt[keep], self.sigma_pos[keep], v, sv)


@dataclass(frozen=True)
class InsGnssSolution(NavSolution):
    """A :class:`NavSolution` at the filter's epochs, with the IMU bias estimates ``gyro_bias`` (rad/s) and
    ``accel_bias`` (m/s²), (M, 3) each, the error state's 1σ ``sigma`` (M, 15; :data:`ERROR_STATES`), and per
    GNSS update its time ``nis_t``, normalized innovation squared ``nis`` and its degrees of freedom ``nis_dof``.

    >>> import quatdyn.navigation as nav
    >>> s = nav.NavState(45.0, 7.0, 300.0, [10.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    >>> imu, truth = nav.imu_from_trajectory(s, [nav.Segment.straight(5.0)], rate_hz=50.0)
    >>> g = nav.GnssData(truth.t[50::50], truth.lat[50::50], truth.lon[50::50], truth.alt[50::50], 1.0)
    >>> sol = nav.ins_gnss(s, imu, g, nav.IMU_GRADES["navigation"])
    >>> sol.nis_dof.tolist()
    [3.0, 3.0, 3.0, 3.0, 3.0]
    """

    gyro_bias: F64 = field(default_factory=lambda: np.zeros((0, 3)))
    accel_bias: F64 = field(default_factory=lambda: np.zeros((0, 3)))
    sigma: F64 = field(default_factory=lambda: np.zeros((0, 15)))
    nis: F64 = field(default_factory=lambda: np.zeros(0))
    nis_t: F64 = field(default_factory=lambda: np.zeros(0))
    nis_dof: F64 = field(default_factory=lambda: np.zeros(0))

    def to_pandas(self) -> Any:
        """A DataFrame of the epochs (the NIS is per fix, not in it), units in ``.attrs['units']``.

        >>> import quatdyn.navigation as nav
        >>> s = nav.NavState(45.0, 7.0, 300.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
        >>> imu, truth = nav.imu_from_trajectory(s, [nav.Segment.straight(2.0)], rate_hz=50.0)
        >>> g = nav.GnssData([1.0, 2.0], truth.lat[[50, 100]], truth.lon[[50, 100]], truth.alt[[50, 100]], 1.0)
        >>> df = nav.ins_gnss(s, imu, g, nav.IMU_GRADES["tactical"]).to_pandas()
        >>> df.attrs["units"]["sigma_psi_d"], "accel_bias_z" in df
        ('rad', True)
        """
        base = super().to_pandas()
        more = frame([("gyro_bias", self.gyro_bias, "rad/s", ("x", "y", "z")),
                      ("accel_bias", self.accel_bias, "m/s2", ("x", "y", "z")),
                      ("sigma", self.sigma, [u for _, u in ERROR_STATES], [n for n, _ in ERROR_STATES])],
                     "InsGnssSolution.to_pandas")
        out = base.join(more)
        out.attrs["units"] = {**base.attrs["units"], **more.attrs["units"]}
        return out


def ins_gnss(initial: NavState, imu: ImuData, gnss: GnssData, errors: ImuErrors, *, sigma0: Any = None,
             smooth: bool = False, coning: int | str = 2, method: str = "joseph", lever_arm_b: Any = (0.0, 0.0, 0.0),
             interval: float = 0.1, zupt: Any = None) -> InsGnssSolution:
    """INS/GNSS from ``initial`` through ``imu`` with the fixes ``gnss``; the filter models the IMU by
    ``errors`` (its white noise and bias figures). ``sigma0`` is the error state's initial 1σ (15 numbers,
    :data:`ERROR_STATES`; default: the first fix's σ, 0.5 m/s, 1°, 1°, 5° and the IMU's bias σ). ``smooth`` runs
    the RTS smoother over the whole run. ``method`` is ``"joseph"`` or ``"ud"``; ``lever_arm_b`` the antenna in
    body axes (m); ``interval`` the covariance propagation step (s). ``zupt = (times, sigma)`` adds
    zero-velocity updates (1σ m/s per axis) at those times, for a body known to be at rest then; a ZUPT at a fix's
    time is left to the fix. One row per filter epoch, the start first.

    >>> import quatdyn.navigation as nav
    >>> s = nav.NavState(45.0, 7.0, 300.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    >>> imu, truth = nav.imu_from_trajectory(s, [nav.Segment.straight(3.0)], rate_hz=50.0)
    >>> g = nav.GnssData([1.0, 2.0, 3.0], truth.lat[::50][1:], truth.lon[::50][1:], truth.alt[::50][1:], 1.0)
    >>> sol = nav.ins_gnss(s, imu, g, nav.IMU_GRADES["tactical"], smooth=True)
    >>> len(sol.t), bool(sol.sigma[-1, 0] < 1.0)
    (35, True)
    """
    if not isinstance(initial, NavState) or not isinstance(imu, ImuData) or not isinstance(gnss, GnssData):
        raise TypeError("ins_gnss(initial: NavState, imu: ImuData, gnss: GnssData, errors: ImuErrors)")
    if not isinstance(errors, ImuErrors):
        raise TypeError("`errors` must be an ImuErrors")
    if len(gnss) and (gnss.t[0] < imu.t[0] or gnss.t[-1] > imu.t[-1]):
        i = 0 if gnss.t[0] < imu.t[0] else len(gnss) - 1
        raise InputError(f"GNSS fix {i} at {gnss.t[i]:g} s is outside the IMU's span [{imu.t[0]:g}, {imu.t[-1]:g}] s",
                         argument="gnss", index=i)
    if sigma0 is None:
        sp = gnss.sigma_pos[0] if len(gnss) else np.full(3, 10.0)
        sigma0 = [*sp, 0.5, 0.5, 0.5, math.radians(1.0), math.radians(1.0), math.radians(5.0),
                  *([errors.gyro_bias] * 3), *([errors.accel_bias] * 3)]
    s0 = floats(sigma0, "sigma0").ravel()
    if s0.shape != (15,) or not (np.isfinite(s0).all() and (s0 >= 0).all()):
        raise InputError("`sigma0` needs 15 finite numbers ≥ 0", argument="sigma0")
    if method not in ("joseph", "ud"):
        raise InputError(f"`method` must be 'joseph' or 'ud', got {method!r}", argument="method")
    arm = floats(lever_arm_b, "lever_arm_b").ravel()
    if arm.shape != (3,) or not np.isfinite(arm).all():
        raise InputError("`lever_arm_b` needs 3 finite numbers", argument="lever_arm_b")
    table = gnss.table
    if zupt is not None:
        times, sigma = zupt
        zt = floats(times, "zupt").ravel()
        sz = float(sigma)
        if not (np.isfinite(zt).all() and math.isfinite(sz) and sz > 0.0):
            raise InputError("`zupt` needs finite times and a σ > 0", argument="zupt")
        zt = np.setdiff1d(np.unique(zt), gnss.t)
        if len(zt) and (zt[0] < imu.t[0] or zt[-1] > imu.t[-1]):
            raise InputError("a ZUPT lies outside the IMU's span", argument="zupt")
        rows = np.column_stack([zt, np.full((len(zt), 3), np.nan), np.ones((len(zt), 3)), np.zeros((len(zt), 3)),
                                np.full((len(zt), 3), sz)])
        table = np.vstack([table.reshape(-1, 13), rows])
        table = np.ascontiguousarray(table[np.argsort(table[:, 0], kind="stable")])
    e = errors
    noise = [e.arw, e.vrw, max(e.gyro_bias, 0.0), e.gyro_bias_tau, max(e.accel_bias, 0.0), e.accel_bias_tau]
    t, rows, bias, sigma, nis = (np.asarray(a) for a in _k.nav_ins_gnss(
        imu.t, imu.delta_theta_b, imu.delta_v_b, initial._native(), list(map(float, s0)), table, noise,
        _coning(coning), method, list(map(float, arm)), float(interval), bool(smooth)))
    base = NavSolution._from_rows(initial.t + (t - imu.t[0]), rows)
    return InsGnssSolution(base.t, base.lat, base.lon, base.alt, base.v_ned, base.q_nb, base.wander,
                           bias[:, :3].copy(), bias[:, 3:].copy(), sigma, nis[:, 1].copy(),
                           initial.t + (nis[:, 0] - imu.t[0]), nis[:, 2].copy())


def align_fine(imu: ImuData, lat: float, lon: float, alt: float, errors: ImuErrors, *, coarse_seconds: float = 10.0,
               zupt_rate: float = 10.0, sigma_zupt: float = 0.01, sigma0: Any = None) -> InsGnssSolution:
    """Fine alignment of a body at rest at ``lat``, ``lon`` (degrees), ``alt`` (m): coarse alignment over the
    first ``coarse_seconds`` (:func:`~quatdyn.navigation.align_coarse`), then the INS/GNSS filter over the whole
    record with zero-velocity updates at ``zupt_rate`` Hz (1σ ``sigma_zupt`` m/s). The tilt converges to the
    accelerometer bias's −b_a/g and the heading to the gyrocompass bound atan(ε_E/(Ω cos φ)); the solution's last
    row is the aligned state, its ``sigma`` how well.

    >>> import numpy as np, quatdyn.navigation as nav
    >>> s = nav.NavState(45.0, 7.0, 100.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    >>> imu, _ = nav.imu_from_trajectory(s, [nav.Segment.straight(30.0)], rate_hz=100.0)
    >>> sol = nav.align_fine(imu, 45.0, 7.0, 100.0, nav.IMU_GRADES["navigation"])
    >>> bool(np.abs(sol.v_ned[-1]).max() < 1e-3)
    True
    """
    from quatdyn.navigation.strapdown import align_coarse

    start = align_coarse(imu, lat, lon, alt, seconds=coarse_seconds)
    rate = float(zupt_rate)
    if not (math.isfinite(rate) and rate > 0.0):
        raise InputError(f"`zupt_rate` is {zupt_rate!r}, not a positive rate", argument="zupt_rate")
    times = imu.t[0] + np.arange(1, int((imu.t[-1] - imu.t[0]) * rate) + 1) / rate
    empty = GnssData(np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0), 1.0)
    if sigma0 is None:
        sigma0 = [0.01] * 3 + [0.01] * 3 + [math.radians(0.5), math.radians(0.5), math.radians(5.0)] + \
            [errors.gyro_bias] * 3 + [errors.accel_bias] * 3
    return ins_gnss(start, imu, empty, errors, sigma0=sigma0, zupt=(times, sigma_zupt))
