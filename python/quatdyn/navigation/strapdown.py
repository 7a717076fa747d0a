"""Strapdown inertial navigation: IMU increments in, latitude, longitude, altitude, velocity and attitude out
(seed 001: "the autopilot and INU keep track of latitude, longitude, altitude").

A whole run is one call into Rust (``quatdyn-nav``) without the GIL. Conventions (CONVENTIONS.md): NED;
``q_nb`` scalar first with v_n = q_nb ⊗ v_b ⊗ q_nb*; increments in body axes, Δθ = ∫ω_ib_b dt (rad) and
Δv = ∫f_b dt (m/s) over [t[k], t[k+1]]; latitude and longitude in degrees, heights above the WGS-84 ellipsoid.

Examples
--------
>>> import numpy as np
>>> from quatdyn import navigation as nav
>>> start = nav.NavState(55.0, 37.6, 150.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
>>> imu, truth = nav.imu_from_trajectory(start, [nav.Segment.straight(60.0)], rate_hz=10.0)
>>> sol = nav.strapdown(start, imu, coning=2)
>>> len(sol.t), bool(abs(sol.lat[-1] - 55.0) < 1e-9)
(301, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import floats
from quatdyn._core.tables import WXYZ, frame
from quatdyn.errors import InputError

__all__ = ["ImuData", "NavSolution", "NavState", "align_coarse", "rotation_increments", "strapdown"]

F64 = NDArray[np.float64]


def _first_bad(mask: Any) -> int | None:
    idx = np.flatnonzero(mask)
    return int(idx[0]) if idx.size else None


@dataclass(frozen=True)
class ImuData:
    """An IMU record: sample times ``t`` (N+1,) s, and the increments over [t[k], t[k+1]] in body axes,
    ``delta_theta_b`` (N, 3) rad and ``delta_v_b`` (N, 3) m/s. Refused (an :class:`~quatdyn.InputError`
    naming the sample): times that do not increase, NaN or infinity, shapes that do not match.

    >>> ImuData([0.0, 0.1], [[0.0, 0.0, 1e-5]], [[0.0, 0.0, -0.98]]).rate_hz
    10.0
    """

    t: F64
    delta_theta_b: F64
    delta_v_b: F64

    def __post_init__(self) -> None:
        t = floats(self.t, "t").ravel()
        th = floats(self.delta_theta_b, "delta_theta_b").reshape(-1, 3) if np.size(self.delta_theta_b) else np.zeros((0, 3))
        dv = floats(self.delta_v_b, "delta_v_b").reshape(-1, 3) if np.size(self.delta_v_b) else np.zeros((0, 3))
        if np.shape(self.delta_theta_b)[-1:] != (3,) or np.shape(self.delta_v_b)[-1:] != (3,):
            raise InputError("`delta_theta_b` and `delta_v_b` must have shape (N, 3)")
        if len(th) != len(dv) or len(t) != len(th) + 1:
            raise InputError(f"`t` has {len(t)} times for {len(th)} and {len(dv)} samples: it needs one more time "
                             "than samples", argument="t")
        for name, a in (("t", t), ("delta_theta_b", th), ("delta_v_b", dv)):
            bad = _first_bad(~np.isfinite(a).reshape(len(a), -1).all(axis=1))
            if bad is not None:
                raise InputError(f"`{name}` sample {bad} is NaN or infinite", argument=name, index=bad)
        bad = _first_bad(np.diff(t) <= 0.0)
        if bad is not None:
            raise InputError(f"`t` does not increase at sample {bad}: t[{bad}] = {t[bad]:g} s, t[{bad + 1}] = "
                             f"{t[bad + 1]:g} s", argument="t", index=bad)
        object.__setattr__(self, "t", np.ascontiguousarray(t))
        object.__setattr__(self, "delta_theta_b", np.ascontiguousarray(th))
        object.__setattr__(self, "delta_v_b", np.ascontiguousarray(dv))

    def __len__(self) -> int:
        return len(self.delta_theta_b)

    @property
    def rate_hz(self) -> float:
        """The mean sample rate, Hz."""
        return float(len(self) / (self.t[-1] - self.t[0])) if len(self) else math.nan


@dataclass(frozen=True)
class NavState:
    """A navigation state: latitude and longitude (degrees), altitude above the ellipsoid (m), velocity in NED
    (m/s), attitude ``q_nb`` (scalar first; normalized here) at time ``t`` (s).

    >>> NavState(91.0, 0.0, 0.0, [0, 0, 0], [1, 0, 0, 0])
    Traceback (most recent call last):
    ...
    quatdyn.errors.InputError: `lat` is 91°, beyond ±90°
    """

    lat: float
    lon: float
    alt: float
    v_ned: F64
    q_nb: F64
    t: float = 0.0

    def __post_init__(self) -> None:
        for name in ("lat", "lon", "alt", "t"):
            v = float(getattr(self, name))
            if not math.isfinite(v):
                raise InputError(f"`{name}` is {v}", argument=name)
            object.__setattr__(self, name, v)
        if abs(self.lat) > 90.0:
            raise InputError(f"`lat` is {self.lat:g}°, beyond ±90°", argument="lat")
        vel = floats(self.v_ned, "v_ned").reshape(-1)
        q = floats(self.q_nb, "q_nb").reshape(-1)
        if vel.shape != (3,) or q.shape != (4,):
            raise InputError("`v_ned` needs 3 numbers and `q_nb` 4 (w, x, y, z)")
        if not (np.isfinite(vel).all() and np.isfinite(q).all()):
            raise InputError("`v_ned` or `q_nb` holds NaN or infinity")
        n = float(np.linalg.norm(q))
        if n == 0.0:
            raise InputError("`q_nb` has zero norm", argument="q_nb")
        object.__setattr__(self, "v_ned", vel)
        object.__setattr__(self, "q_nb", q / n)

    def _native(self) -> list[float]:
        return [math.radians(self.lat), math.radians(self.lon), self.alt, *map(float, self.v_ned),
                *map(float, self.q_nb)]


@dataclass(frozen=True)
class NavSolution:
    """A navigation solution, one row per attitude update (the initial state first): ``t`` (s), ``lat``,
    ``lon`` (degrees), ``alt`` (m), ``v_ned`` (M, 3) m/s, ``q_nb`` (M, 4) scalar first, and the wander angle
    ``wander`` (degrees; 0 in NED mode).

    >>> s = NavState(0.0, 0.0, 0.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    >>> sol = strapdown(s, ImuData([0.0, 0.1], [[0.0, 0.0, 0.0]], [[0.0, 0.0, -0.978]]), coning=1)
    >>> len(sol), sol.v_ned.shape
    (2, (2, 3))
    """

    t: F64
    lat: F64
    lon: F64
    alt: F64
    v_ned: F64
    q_nb: F64
    wander: F64 = field(default_factory=lambda: np.zeros(0))

    def __len__(self) -> int:
        return len(self.t)

    def state(self, i: int) -> NavState:
        """Row ``i`` as a :class:`NavState`.

        >>> s = NavState(10.0, 20.0, 5.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
        >>> round(strapdown(s, ImuData([0.0, 0.1], [[0.0, 0.0, 0.0]], [[0.0, 0.0, -0.978]]), coning=1).state(0).lat, 9)
        10.0
        """
        return NavState(float(self.lat[i]), float(self.lon[i]), float(self.alt[i]), self.v_ned[i], self.q_nb[i],
                        float(self.t[i]))

    def to_pandas(self) -> Any:
        """A DataFrame, one column per component, units in ``.attrs['units']``.

        >>> s = NavState(10.0, 20.0, 5.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
        >>> df = strapdown(s, ImuData([0.0, 0.1], [[0.0, 0.0, 0.0]], [[0.0, 0.0, -0.978]]), coning=1).to_pandas()
        >>> df.attrs["units"]["v_ned_n"], list(df.columns[:3])
        ('m/s', ['t', 'lat', 'lon'])
        """
        return frame([("t", self.t, "s", None), ("lat", self.lat, "deg", None), ("lon", self.lon, "deg", None),
                      ("alt", self.alt, "m", None), ("v_ned", self.v_ned, "m/s", ("n", "e", "d")),
                      ("q_nb", self.q_nb, "1", WXYZ), ("wander", self.wander, "deg", None)], "NavSolution.to_pandas")

    @classmethod
    def _from_rows(cls, t: F64, rows: F64) -> "NavSolution":
        return cls(t, np.degrees(rows[:, 0]), (np.degrees(rows[:, 1]) + 180.0) % 360.0 - 180.0, rows[:, 2].copy(),
                   rows[:, 3:6].copy(), rows[:, 6:10].copy(), np.degrees(rows[:, 10]))


def _coning(coning: int | str) -> int:
    if coning == "previous":
        return 0
    if isinstance(coning, bool) or not isinstance(coning, (int, np.integer)) or not 1 <= int(coning) <= 4:
        raise InputError(f"`coning` must be 1–4 samples per update or 'previous', got {coning!r}", argument="coning")
    return int(coning)


def strapdown(initial: NavState, imu: ImuData, *, coning: int | str = 2, sculling: bool = True,
              exact_rotation: bool = True, wander_azimuth: bool = False, vertical: str = "free",
              baro: Any = None, baro_tau: float = 100.0) -> NavSolution:
    """Free-inertial navigation from ``initial`` through ``imu``: ``coning`` IMU samples per attitude update
    (1–4, Ignagni's N-sample algorithms, or ``"previous"`` for the one-sample form with the previous sample),
    with the matching sculling, the exact rotation compensation of Δv (``exact_rotation``; else second order),
    NED or wander-azimuth (regular at the poles), and the vertical channel ``"free"``, ``"held"`` or ``"baro"``:
    damped by barometric heights ``baro`` (m, one per sample time, as ``t``) through a third-order loop with its
    poles at −1/``baro_tau`` (Widnall & Sinha 1980). Samples that do not fill a last update are left out. One row
    per update, the initial state first.

    >>> import quatdyn.navigation as nav
    >>> s = nav.NavState(0.0, 0.0, 0.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    >>> imu, _ = nav.imu_from_trajectory(s, [nav.Segment.straight(1.0)], rate_hz=100.0)
    >>> len(nav.strapdown(s, imu, coning=4).t)
    26
    """
    if not isinstance(initial, NavState) or not isinstance(imu, ImuData):
        raise TypeError("strapdown(initial: NavState, imu: ImuData)")
    if vertical not in ("free", "held", "baro"):
        raise InputError(f"`vertical` must be 'free', 'held' or 'baro', got {vertical!r}", argument="vertical")
    baro_h = None
    if vertical == "baro":
        if baro is None:
            raise InputError("`vertical='baro'` needs `baro`, one height per sample time", argument="baro")
        baro_h = np.ascontiguousarray(floats(baro, "baro").ravel())
        if baro_h.shape != imu.t.shape:
            raise InputError(f"`baro` has {baro_h.size} heights for {imu.t.size} sample times", argument="baro")
        bad = _first_bad(~np.isfinite(baro_h))
        if bad is not None:
            raise InputError(f"`baro` sample {bad} is NaN or infinite", argument="baro", index=bad)
        if not (math.isfinite(baro_tau) and baro_tau > 0.0):
            raise InputError(f"`baro_tau` is {baro_tau!r}, not a positive time", argument="baro_tau")
    n = _coning(coning)
    rows = np.asarray(_k.nav_strapdown(imu.t, imu.delta_theta_b, imu.delta_v_b, initial._native(), n,
                                       bool(sculling), bool(exact_rotation), bool(wander_azimuth), vertical == "held",
                                       baro_h, float(baro_tau)))
    per = max(n, 1)
    t = initial.t + (imu.t[::per][: len(rows)] - imu.t[0])
    return NavSolution._from_rows(t, rows)


def rotation_increments(delta_theta_b: Any, samples: int = 2) -> F64:
    """The rotation vectors of the N-sample algorithm over consecutive groups of ``samples`` increments,
    (len // N, 3) rad: ΣΔθ plus the coning term (``samples="previous"``: each sample with the previous one's).

    >>> import numpy as np
    >>> rotation_increments(np.full((4, 3), 1e-3), samples=2)   # a constant rate has no coning term
    array([[0.002, 0.002, 0.002],
           [0.002, 0.002, 0.002]])
    """
    th = floats(delta_theta_b, "delta_theta_b")
    if th.ndim != 2 or th.shape[1] != 3:
        raise InputError(f"`delta_theta_b` must have shape (N, 3), got {th.shape}", argument="delta_theta_b")
    if not np.isfinite(th).all():
        bad = _first_bad(~np.isfinite(th).all(axis=1))
        raise InputError(f"`delta_theta_b` sample {bad} is NaN or infinite", argument="delta_theta_b", index=bad)
    return np.asarray(_k.nav_rotation_increments(np.ascontiguousarray(th), _coning(samples)))



def align_coarse(imu: ImuData, lat: float, lon: float, alt: float, *, seconds: float | None = None) -> NavState:
    """The state of a body at rest at ``lat``, ``lon`` (degrees) and ``alt`` (m) from the first ``seconds`` of
    ``imu`` (all of it by default): levelling from the mean specific force and gyrocompassing from the mean rate
    (Groves 2013, §5.6.2). An east gyro bias ε_E turns the heading by atan(ε_E/(Ω cos φ)); the method fails at
    the poles (an :class:`~quatdyn.InputError`).

    >>> import numpy as np
    >>> w = 7.292115e-5 * np.array([np.cos(0.8), 0.0, -np.sin(0.8)])      # body axes = NED, at rest
    >>> imu = ImuData(np.arange(11) * 0.1, np.tile(w * 0.1, (10, 1)), np.tile([0.0, 0.0, -0.9806], (10, 1)))
    >>> s = align_coarse(imu, np.degrees(0.8), 0.0, 0.0)
    >>> bool(np.allclose(s.q_nb, [1, 0, 0, 0], atol=1e-9))
    True
    """
    if not isinstance(imu, ImuData):
        raise TypeError("align_coarse(imu: ImuData, lat, lon, alt)")
    n = len(imu) if seconds is None else int(np.searchsorted(imu.t, imu.t[0] + float(seconds), side="right")) - 1
    if n < 1:
        raise InputError(f"`seconds` = {seconds!r} holds no IMU sample", argument="seconds")
    span = imu.t[n] - imu.t[0]
    f = imu.delta_v_b[:n].sum(axis=0) / span
    w = imu.delta_theta_b[:n].sum(axis=0) / span
    q = _k.nav_coarse_align([float(x) for x in f], [float(x) for x in w])
    return NavState(lat, lon, alt, np.zeros(3), np.asarray(q), float(imu.t[0]))
