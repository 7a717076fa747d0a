"""What a sensor sees: a sensor frame on the body, its field of view, the line of sight against the Earth (WGS-84
or a sphere), the ground point, slant range and incidence angle, and the visible limb.

Conventions: the sensor frame s is mounted by ``q_bs`` (sensor → body, scalar first, ``v_b = q_bs ⊗ v_s ⊗
q_bs*``), the boresight is +z_s; body attitudes are ``q_eb`` (body → ECEF). A cone field of view holds the
directions within ``half_angle`` of the boresight; a rectangle those with abs(atan2(x_s, z_s)) ≤ ``half_x`` and
abs(atan2(y_s, z_s)) ≤ ``half_y``. Angles in degrees unless ``deg=False``; lengths in m.

>>> import numpy as np
>>> from quatdyn import sensors
>>> s = sensors.Sensor(half_angle=10.0)                 # boresight along +z_b
>>> s.in_view([[0.0, 0.0, 1.0], [0.0, 0.2, 1.0], [1.0, 0.0, 0.0]]).tolist()
[True, False, False]
>>> hit = sensors.intersect([0.0, 0.0, 7.0e6], [0.0, 0.0, -1.0])   # straight down over the pole
>>> round(float(hit.range), 3), round(float(hit.incidence), 12)
(643247.686, 0.0)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import f64
from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError

__all__ = ["IGRF13_DIPOLE_2020", "IGRF_RADIUS", "WGS84", "Intercept", "Look", "Sensor", "dipole_field", "intersect",
           "limb"]

F64 = NDArray[np.float64]
#: the WGS-84 ellipsoid's equatorial and polar radii (m)
WGS84 = (6378137.0, 6378137.0 * (1 - 1 / 298.257223563))


#: IGRF-13's degree-1 Gauss coefficients at 2020.0: (g₁⁰, g₁¹, h₁¹) in nT (Alken et al. 2021, Earth Planets
#: Space 73:49)
IGRF13_DIPOLE_2020 = (-29404.8, -1450.9, 4652.5)
#: the IGRF reference radius (m) that :data:`IGRF13_DIPOLE_2020`'s coefficients refer to
IGRF_RADIUS = 6371.2e3


def dipole_field(r_ecef: Any, coefficients: tuple[float, float, float] = IGRF13_DIPOLE_2020) -> F64:
    """The tilted-dipole geomagnetic field (T, ECEF axes) at ECEF positions (…, 3): the degree-1 term of the
    IGRF expansion, V = a³ (g·r)/r³ with g = (g₁¹, h₁¹, g₁⁰), so B = −∇V = (a/r)³ [3(g·r̂)r̂ − g]. About 30 µT at
    the geomagnetic equator on the surface, twice that at the dipole poles; IGRF's higher degrees (up to ~20 %
    of the field at the surface) are not included.

    >>> import numpy as np
    >>> from quatdyn.sensors import dipole_field
    >>> b = dipole_field([0.0, 0.0, 6371.2e3])          # at the north geographic pole, surface radius
    >>> round(float(b[2] * 1e9), 1)                     # nT: pointing down into the Earth
    -58809.6
    """
    r = _rows3(r_ecef, "r_ecef")
    g10, g11, h11 = coefficients
    g = np.array([g11, h11, g10]) * 1e-9
    if not np.all(np.isfinite(r)):
        raise InputError("`r_ecef` contains NaN or infinity", argument="r_ecef")
    # |r| through r/max|rᵢ|: the squares of a far but finite position (1e300 m) would overflow
    big = np.max(np.abs(r), axis=-1, keepdims=True)
    if np.any(big == 0):
        raise InputError("`r_ecef` holds the geocentre, where the dipole field is undefined", argument="r_ecef")
    rn = big * np.linalg.norm(r / big, axis=-1, keepdims=True)
    u = r / rn
    return np.asarray((IGRF_RADIUS / rn) ** 3 * (3 * np.sum(u * g, axis=-1, keepdims=True) * u - g))


def _spheroid(earth: Any) -> tuple[float, float]:
    if isinstance(earth, str):
        if earth.lower() != "wgs84":
            raise InputError(f"unknown earth `{earth}`; use 'wgs84', a radius (m) or (a, b)", argument="earth")
        return WGS84
    e = np.atleast_1d(np.asarray(earth, dtype=np.float64))
    if e.shape == (1,):
        return float(e[0]), float(e[0])
    if e.shape == (2,):
        return float(e[0]), float(e[1])
    raise InputError("`earth` is 'wgs84', a sphere's radius (m) or the radii (a, b)", argument="earth")


def _rows3(v: Any, name: str) -> F64:
    a = f64(v, name)
    if a.shape[-1:] != (3,):
        raise InputError(f"Expected `{name}` of shape (..., 3), got {a.shape}.", argument=name)
    return a


@dataclass(frozen=True)
class Intercept:
    """Where lines of sight meet the surface (arrays over the rays; NaN where a ray misses): ``point_ecef``
    (…, 3), geodetic ``latitude``/``longitude`` on the body intersected (deg; on a sphere the geocentric
    latitude), ``range`` (m) and ``incidence`` — the angle between the reversed line of sight and the surface normal
    (rad; 0 = looking straight down the normal).

    Examples
    --------
    >>> import quatdyn.sensors as se
    >>> hit = se.intersect([7e6, 0.0, 0.0], [-1.0, 0.0, 0.0], earth=6378137.0)     # straight down onto a sphere
    >>> hit.point_ecef, round(float(hit.range), 3), float(hit.incidence)
    (array([6378137.,       0.,       0.]), 621863.0, 0.0)
    """

    point_ecef: F64
    latitude: F64
    longitude: F64
    range: F64
    incidence: F64

    def to_pandas(self) -> Any:
        """One row per ray (leading dimensions flattened in C order): ``point_ecef_x…z`` (m), ``latitude``,
        ``longitude`` (deg), ``range`` (m), ``incidence`` (rad); units in ``.attrs['units']``. Needs pandas.

        Examples
        --------
        >>> import quatdyn.sensors as se
        >>> hit = se.intersect([7e6, 0.0, 0.0], [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])   # the second ray misses
        >>> df = hit.to_pandas()
        >>> df["range"].round(3).tolist(), df.attrs["units"]["incidence"]
        ([621863.0, nan], 'rad')
        """
        from quatdyn._core.tables import XYZ, frame

        return frame([("point_ecef", self.point_ecef.reshape(-1, 3), "m", XYZ),
                      ("latitude", self.latitude.reshape(-1), "deg", None),
                      ("longitude", self.longitude.reshape(-1), "deg", None),
                      ("range", self.range.reshape(-1), "m", None),
                      ("incidence", self.incidence.reshape(-1), "rad", None)], "Intercept.to_pandas")


@dataclass(frozen=True)
class Look:
    """Directions in the sensor frame: ``off_boresight`` and ``clock`` (from +x_s toward +y_s), in the unit
    asked for, ``direction_s`` (…, 3) unit vectors, ``in_view``.

    Examples
    --------
    >>> import quatdyn.sensors as se
    >>> look = se.Sensor(half_angle=10.0).look([[0.0, 0.0, 1.0], [0.0, 1.0, 1.0]])   # boresight +z
    >>> look.off_boresight.round(6), look.in_view, look.angle_unit
    (array([ 0., 45.]), array([ True, False]), 'deg')
    """

    off_boresight: F64
    clock: F64
    direction_s: F64
    in_view: NDArray[np.bool_]
    #: the unit of ``off_boresight`` and ``clock``: "deg" or "rad", as asked for
    angle_unit: str = "deg"

    def to_pandas(self) -> Any:
        """One row per direction (leading dimensions flattened in C order): ``off_boresight``, ``clock`` (in
        :attr:`angle_unit`), ``direction_s_x…z`` and ``in_view`` (1.0 or 0.0); units in ``.attrs['units']``.
        Needs pandas.

        Examples
        --------
        >>> import quatdyn.sensors as se
        >>> df = se.Sensor(half_angle=10.0).look([[0.0, 0.0, 1.0], [0.0, 1.0, 1.0]], deg=False).to_pandas()
        >>> df["in_view"].tolist(), df.attrs["units"]["off_boresight"]
        ([1.0, 0.0], 'rad')
        """
        from quatdyn._core.tables import XYZ, frame

        return frame([("off_boresight", self.off_boresight.reshape(-1), self.angle_unit, None),
                      ("clock", self.clock.reshape(-1), self.angle_unit, None),
                      ("direction_s", self.direction_s.reshape(-1, 3), "1", XYZ),
                      ("in_view", self.in_view.reshape(-1).astype(np.float64), "1", None)], "Look.to_pandas")


def intersect(origin_ecef: Any, direction_ecef: Any, earth: Any = "wgs84") -> Intercept:
    """The first point where each ray origin + t·direction (t > 0) meets the surface: the quadratic in
    coordinates scaled to the unit sphere (`quatdyn_frames::sensor::Spheroid::intersect`). ``earth`` is
    'wgs84', a sphere's radius or (a, b); the latitude and longitude are geodetic on that body (on a sphere the
    geocentric latitude), the incidence atan2(‖n × d‖, n·d). A ray that starts on or inside the surface is an
    :class:`InputError`.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.sensors as se
    >>> hit = se.intersect([0.0, 0.0, 7e6], [0.0, 0.0, -1.0])              # over the pole, on WGS-84
    >>> round(float(hit.range), 3), round(float(hit.latitude), 9)         # 7000 km − the polar radius
    (643247.686, 90.0)
    """
    a, b = _spheroid(earth)
    o, d = np.broadcast_arrays(_rows3(origin_ecef, "origin_ecef"), _rows3(direction_ecef, "direction_ecef"))
    shape = o.shape[:-1]
    out = _k.spheroid_intersect(np.ascontiguousarray(np.concatenate([o, d], axis=-1).reshape(-1, 6)), a, b)
    # latitude and longitude on the body intersected (its normal's elevation), from the kernel, for any size
    lat, lon = np.degrees(out[:, 5]), np.degrees(out[:, 6])
    return Intercept(out[:, :3].reshape(shape + (3,)), lat.reshape(shape), lon.reshape(shape),
                     out[:, 3].reshape(shape), out[:, 4].reshape(shape))


def limb(origin_ecef: Any, n: int = 360, earth: Any = "wgs84") -> F64:
    """``n`` points (n, 3) of the visible horizon seen from ``origin_ecef`` (outside the surface): exact for the
    ellipsoid (the tangent circle of the unit sphere, scaled back).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.sensors as se
    >>> pts = se.limb([7e6, 0.0, 0.0], n=8, earth=6378137.0)
    >>> pts.shape, np.round(np.linalg.norm(pts, axis=1) / 6378137.0, 12)    # on the sphere
    ((8, 3), array([1., 1., 1., 1., 1., 1., 1., 1.]))
    >>> np.round(np.degrees(np.arccos(pts[:3, 0] / 6378137.0)), 6)        # each arccos(R/r) from the sub-point
    array([24.333512, 24.333512, 24.333512])
    """
    a, b = _spheroid(earth)
    o = _rows3(origin_ecef, "origin_ecef").reshape(3)
    if n < 1:
        raise InputError("`n` must be at least 1", argument="n")
    return _k.spheroid_limb([float(x) for x in o], int(n), a, b)


class Sensor:
    """A sensor on a body: mounting ``q_bs`` (sensor → body, (w, x, y, z); default: sensor axes = body axes)
    and a cone (``half_angle``) or rectangular (``half_x``, ``half_y``) field of view, in degrees unless
    ``deg=False``.

    Examples
    --------
    >>> import quatdyn.sensors as se
    >>> cam = se.Sensor.along([-1.0, 0.0, 0.0], half_x=5.0, half_y=3.0)   # looking along −x_b
    >>> cam.in_view([[-1.0, 0.05, 0.0], [-1.0, 0.0, 0.1]])               # 2.9° off in y_b: in; 5.7° in z_b: out
    array([ True, False])
    """

    def __init__(self, q_bs: Any = (1.0, 0.0, 0.0, 0.0), *, half_angle: float | None = None,
                 half_x: float | None = None, half_y: float | None = None, deg: bool = True) -> None:
        k = np.pi / 180 if deg else 1.0
        if half_angle is not None and half_x is None and half_y is None:
            self._fov = ("cone", float(half_angle) * k, 0.0)
        elif half_angle is None and half_x is not None and half_y is not None:
            self._fov = ("rectangle", float(half_x) * k, float(half_y) * k)
        else:
            raise InputError("give `half_angle` (a cone) or both `half_x` and `half_y` (a rectangle)",
                             argument="half_angle")
        q = np.asarray(q_bs, dtype=np.float64)
        if q.shape != (4,) or not np.all(np.isfinite(q)) or not np.linalg.norm(q) > 0:
            raise InputError("`q_bs` must be one finite non-zero quaternion (w, x, y, z)", argument="q_bs")
        self.q_bs = q / np.linalg.norm(q)
        self._k = k
        _k.sensor_look(self.q_bs.tolist(), self._fov, np.array([[0.0, 0.0, 1.0]]))  # validates the field of view

    @classmethod
    def along(cls, boresight_b: Any, **fov: Any) -> Sensor:
        """A sensor whose boresight is the body direction ``boresight_b`` (the shortest rotation from +z).

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.sensors as se
        >>> np.round(se.Sensor.along([1.0, 0.0, 0.0], half_angle=20.0).boresight_b, 12)
        array([1., 0., 0.])
        """
        b = _rows3(boresight_b, "boresight_b").reshape(3)
        if not np.all(np.isfinite(b)):
            raise InputError("`boresight_b` contains NaN or infinity", argument="boresight_b")
        big = np.max(np.abs(b))
        if big == 0:
            raise InputError("`boresight_b` has zero length: it gives no direction", argument="boresight_b")
        r = Rotation.align_vectors((b / big)[None], [[0.0, 0.0, 1.0]])[0]
        return cls(r.as_quat(scalar_first=True), **fov)

    @property
    def boresight_b(self) -> F64:
        """The boresight +z_s in body axes."""
        return Rotation.from_quat(self.q_bs, scalar_first=True).apply([0.0, 0.0, 1.0])

    def __repr__(self) -> str:
        kind, p1, p2 = self._fov
        d = 180 / np.pi
        fov = f"half_angle={p1 * d:g}°" if kind == "cone" else f"half_x={p1 * d:g}°, half_y={p2 * d:g}°"
        return f"Sensor(q_bs={np.round(self.q_bs, 6).tolist()}, {fov})"

    def look(self, dirs_b: Any, deg: bool = True) -> Look:
        """Angles of body-axes directions (…, 3) in the sensor frame and whether each is in view.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.sensors as se
        >>> look = se.Sensor(half_angle=30.0).look([1.0, 0.0, 1.0])
        >>> round(float(look.off_boresight), 9), round(float(look.clock), 9), bool(look.in_view)
        (45.0, 0.0, False)
        """
        d = _rows3(dirs_b, "dirs_b")
        out = _k.sensor_look(self.q_bs.tolist(), self._fov, np.ascontiguousarray(d.reshape(-1, 3)))
        s = d.shape[:-1]
        u = 180 / np.pi if deg else 1.0
        return Look((out[:, 0] * u).reshape(s), (out[:, 1] * u).reshape(s), out[:, 2:5].reshape(s + (3,)),
                    (out[:, 5] == 1.0).reshape(s), "deg" if deg else "rad")

    def in_view(self, dirs_b: Any) -> NDArray[np.bool_]:
        """Whether body-axes directions (…, 3) are inside the field of view.

        Examples
        --------
        >>> import quatdyn.sensors as se
        >>> se.Sensor(half_angle=30.0).in_view([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])
        array([ True, False])
        """
        return self.look(dirs_b).in_view

    def sees(self, target_ecef: Any, r_ecef: Any, q_eb: Any, earth: Any = "wgs84") -> NDArray[np.bool_]:
        """Whether ECEF points are in view from a body at ``r_ecef`` with attitude ``q_eb`` (…, 4): inside the
        field of view and not behind the Earth (the line of sight meets the surface no nearer than the point).

        Examples
        --------
        >>> import quatdyn.sensors as se
        >>> nadir = se.Sensor.along([-1.0, 0.0, 0.0], half_angle=60.0)     # body x_b up: looking down
        >>> sat, q_eb = [7e6, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]
        >>> nadir.sees([[6378137.0, 0.0, 0.0], [-6378137.0, 0.0, 0.0]], sat, q_eb)   # the sub-point; the far side
        array([ True, False])
        """
        t = _rows3(target_ecef, "target_ecef")
        r = _rows3(r_ecef, "r_ecef")
        los = t - r
        dist = np.linalg.norm(los, axis=-1)
        rot = Rotation.from_quat(np.asarray(q_eb, dtype=np.float64), scalar_first=True)
        in_fov = self.in_view(rot.apply(los.reshape(-1, 3) if los.ndim > 1 else los, inverse=True))
        hit = intersect(r, los, earth)
        clear = np.isnan(hit.range) | (hit.range >= dist * (1 - 1e-12))
        return np.asarray(in_fov.reshape(clear.shape) & clear)

    def boresight_intercept(self, r_ecef: Any, q_eb: Any, earth: Any = "wgs84") -> Intercept:
        """Where the boresight meets the surface from bodies at ``r_ecef`` (…, 3) with attitudes ``q_eb``
        (…, 4): ground point, slant range, incidence (NaN where it misses).

        Examples
        --------
        >>> import quatdyn.sensors as se
        >>> nadir = se.Sensor.along([-1.0, 0.0, 0.0], half_angle=10.0)
        >>> hit = nadir.boresight_intercept([7e6, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
        >>> round(float(hit.latitude), 9), round(float(hit.range), 3)
        (0.0, 621863.0)
        """
        rot = Rotation.from_quat(np.asarray(q_eb, dtype=np.float64), scalar_first=True)
        return intersect(r_ecef, rot.apply(self.boresight_b), earth)
