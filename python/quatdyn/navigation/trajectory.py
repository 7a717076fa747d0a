"""The trajectory-to-IMU generator: exact increments, by quadrature, of a trajectory made of segments as in
gnss-ins-sim's motion files — the navigator's oracle (gnss-ins-sim's own generator leaves 0.314 m/s and 4.7 m of
error from perfect sensors, its issue 43).

Each segment holds the rates of speed, yaw and pitch constant; the body flies along its x axis (yaw = heading,
pitch = flight-path angle, roll 0). Headings are in the wander-azimuth frame, which is NED at the start and
stays so wherever the track does not cross meridians (crossing the pole, it keeps its azimuth: a great circle).

Examples
--------
>>> import quatdyn.navigation as nav
>>> start = nav.NavState(32.0, 120.0, 0.0, [100.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
>>> imu, truth = nav.imu_from_trajectory(start, [nav.Segment.straight(20.0), nav.Segment.turn(10.0, 180.0)])
>>> len(imu), round(float(truth.v_ned[-1, 0]), 3)
(3000, -100.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from quatdyn import _quatdyn as _k
from quatdyn.errors import InputError
from quatdyn.navigation.strapdown import ImuData, NavSolution, NavState

__all__ = ["Segment", "imu_from_trajectory"]


@dataclass(frozen=True)
class Segment:
    """``duration`` s at constant rates: ``accel`` (m/s² along the track), ``yaw_rate`` and ``pitch_rate``
    (rad/s).

    >>> Segment.turn(10.0, 180.0).yaw_rate == math.pi / 10
    True
    """

    duration: float
    accel: float = 0.0
    yaw_rate: float = 0.0
    pitch_rate: float = 0.0

    def __post_init__(self) -> None:
        for name in ("duration", "accel", "yaw_rate", "pitch_rate"):
            v = float(getattr(self, name))
            if not math.isfinite(v):
                raise InputError(f"segment `{name}` is {v}", argument=name)
            object.__setattr__(self, name, v)
        if self.duration < 0.0:
            raise InputError(f"segment `duration` is {self.duration:g} s, negative", argument="duration")

    @classmethod
    def straight(cls, duration: float) -> "Segment":
        """Nothing changes (at rest, or cruising).

        >>> Segment.straight(5.0).yaw_rate
        0.0
        """
        return cls(duration)

    @classmethod
    def turn(cls, duration: float, degrees: float) -> "Segment":
        """A level turn through ``degrees`` (positive to the right).

        >>> round(Segment.turn(10.0, 90.0).yaw_rate, 6)
        0.15708
        """
        return cls(duration, yaw_rate=math.radians(degrees) / duration)

    @classmethod
    def climb(cls, duration: float, degrees: float) -> "Segment":
        """The flight-path angle changed by ``degrees`` (positive up).

        >>> round(Segment.climb(10.0, 5.0).pitch_rate, 6)
        0.008727
        """
        return cls(duration, pitch_rate=math.radians(degrees) / duration)

    @classmethod
    def accelerate(cls, duration: float, delta_speed: float) -> "Segment":
        """The speed changed by ``delta_speed`` m/s.

        >>> Segment.accelerate(10.0, 20.0).accel
        2.0
        """
        return cls(duration, accel=delta_speed / duration)


def imu_from_trajectory(start: NavState, segments: Sequence[Segment], rate_hz: float = 100.0
                        ) -> tuple[ImuData, NavSolution]:
    """The exact increments at ``rate_hz`` of the trajectory from ``start`` through ``segments``, and the true
    state at each sample time (a :class:`NavSolution`, the start first). The start's speed, heading and
    flight-path angle come from its ``v_ned``; at rest, heading and pitch come from its ``q_nb`` (its roll must
    be 0: the body flies along x).

    >>> s = NavState(0.0, 0.0, 0.0, [50.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    >>> imu, truth = imu_from_trajectory(s, [Segment.turn(4.0, 90.0)], rate_hz=50.0)
    >>> len(imu), round(float(truth.v_ned[-1, 1]), 6)
    (200, 50.0)
    """
    if not isinstance(start, NavState):
        raise TypeError("imu_from_trajectory(start: NavState, segments, rate_hz)")
    segs = [s if isinstance(s, Segment) else Segment(*s) for s in segments]
    if not segs:
        raise InputError("no segments", argument="segments")
    rate = float(rate_hz)
    if not (math.isfinite(rate) and rate > 0.0):
        raise InputError(f"`rate_hz` is {rate_hz!r}, not a positive rate", argument="rate_hz")
    v = start.v_ned
    speed = float(np.linalg.norm(v))
    w, x, y, z = start.q_nb
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    if speed > 0.0:
        heading, path = math.atan2(v[1], v[0]), math.atan2(-v[2], math.hypot(v[0], v[1]))
        if abs(math.remainder(heading - yaw, math.tau)) > 1e-6 or abs(path - pitch) > 1e-6 or abs(roll) > 1e-6:
            raise InputError("the start's q_nb must point the body's x axis along v_ned with roll 0 (yaw "
                             f"{math.degrees(heading):.6g}°, pitch {math.degrees(path):.6g}°)", argument="q_nb")
    else:
        if abs(roll) > 1e-6:
            raise InputError("the start's roll must be 0: the body flies along its x axis", argument="q_nb")
        heading, path = yaw, pitch
    table = np.array([[s.duration, s.accel, s.yaw_rate, s.pitch_rate] for s in segs], dtype=np.float64)
    th, dv, rows = _k.nav_imu_from_trajectory(
        [math.radians(start.lat), math.radians(start.lon), start.alt, speed, heading, path], table, rate)
    n = len(th)
    t = start.t + np.arange(n + 1) / rate
    return ImuData(t, np.asarray(th), np.asarray(dv)), NavSolution._from_rows(t, np.asarray(rows))
