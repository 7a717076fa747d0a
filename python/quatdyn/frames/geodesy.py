"""WGS-84 geodesy and the local frames: geodetic ↔ ECEF, ENU, NED and azimuth-elevation-range about a site, and a radar
face's frame."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from quatdyn import _quatdyn as _k
from quatdyn.transform.quaternion import Quaternion
from quatdyn.errors import InputError
from quatdyn.frames._common import F64, _scale, _stack, _vec3



# geodesy and local frames -----------------------------------------------------------------------------------------
def geodetic_to_ecef(lat: ArrayLike, lon: ArrayLike, h: ArrayLike, deg: bool = True) -> F64:
    """WGS-84 geodetic latitude, longitude and ellipsoidal height (m) → ECEF (..., 3) m.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> np.round(fr.geodetic_to_ecef(34.0, -117.5, 400.0), 1)
    array([-2444307.8, -4695471.6,  3546670.2])
    >>> fr.geodetic_to_ecef(0.0, 0.0, 0.0)                        # the equatorial radius on the x axis
    array([6378137.,       0.,       0.])
    """
    return _k.geodetic_to_ecef(_stack(lat, lon, h), _scale(deg))


def ecef_to_geodetic(xyz: ArrayLike, deg: bool = True) -> F64:
    """ECEF (..., 3) m → (..., 3) as (lat, lon, h), exact closed form (Vermeille 2004); points within ≈ 43 km of
    the geocentre raise ValueError.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> np.round(fr.ecef_to_geodetic([-2444307.8, -4695471.6, 3546670.2]), 6)
    array([  34.    , -117.5   ,  399.9464])
    """
    return _k.ecef_to_geodetic(_vec3(xyz, "xyz"), _scale(deg))


def _site(lat0: float, lon0: float, h0: float, deg: bool) -> list[float]:
    s = _scale(deg)
    return [float(lat0) * s, float(lon0) * s, float(h0)]


def ecef_to_enu(xyz: ArrayLike, lat0: float, lon0: float, h0: float, deg: bool = True) -> F64:
    """ECEF points → east, north, up (m) at the site (lat0, lon0, h0).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> site = (34.0, -117.5, 400.0)
    >>> above = fr.geodetic_to_ecef(34.0, -117.5, 1400.0)
    >>> np.round(fr.ecef_to_enu(above, *site), 6)                 # 1 km straight up
    array([  -0.,   -0., 1000.])
    """
    return _k.ecef_to_local(_vec3(xyz, "xyz"), _site(lat0, lon0, h0, deg), False)


def enu_to_ecef(enu: ArrayLike, lat0: float, lon0: float, h0: float, deg: bool = True) -> F64:
    """East, north, up (m) at the site (lat0, lon0, h0) → ECEF points (m): the inverse of :func:`ecef_to_enu`.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> np.round(fr.enu_to_ecef([0.0, 0.0, 1000.0], 0.0, 0.0, 0.0), 6)    # up is +x at (0°, 0°)
    array([6379137.,      -0.,       0.])
    """
    return _k.local_to_ecef(_vec3(enu, "enu"), _site(lat0, lon0, h0, deg), False)


def ecef_to_ned(xyz: ArrayLike, lat0: float, lon0: float, h0: float, deg: bool = True) -> F64:
    """ECEF points → north, east, down (m) at the site.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> np.round(fr.ecef_to_ned([6378137.0, 0.0, 1000.0], 0.0, 0.0, 0.0), 6)   # north of the site at (0°, 0°)
    array([1000.,    0.,   -0.])
    """
    return _k.ecef_to_local(_vec3(xyz, "xyz"), _site(lat0, lon0, h0, deg), True)


def ned_to_ecef(ned: ArrayLike, lat0: float, lon0: float, h0: float, deg: bool = True) -> F64:
    """North, east, down (m) at the site → ECEF points (m): the inverse of :func:`ecef_to_ned`.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> np.round(fr.ned_to_ecef([0.0, 1000.0, 0.0], 0.0, 0.0, 0.0), 6)          # east is +y at (0°, 0°)
    array([6.378137e+06, 1.000000e+03, 0.000000e+00])
    """
    return _k.local_to_ecef(_vec3(ned, "ned"), _site(lat0, lon0, h0, deg), True)


def enu_to_aer(enu: ArrayLike, deg: bool = True) -> F64:
    """ENU → (azimuth clockwise from north in [0, 360°), elevation, slant range m).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> np.round(fr.enu_to_aer([1000.0, 0.0, 1000.0]), 6)                        # due east, 45° up
    array([  90.      ,   45.      , 1414.213562])
    """
    return _k.enu_to_aer(_vec3(enu, "enu"), _scale(deg))


def aer_to_enu(aer: ArrayLike, deg: bool = True) -> F64:
    """(azimuth clockwise from north, elevation, slant range m) → east, north, up (m): the inverse of :func:`enu_to_aer`.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> np.round(fr.aer_to_enu([180.0, 0.0, 500.0]), 6)                          # due south on the horizon
    array([   0., -500.,    0.])
    """
    return _k.aer_to_enu(_vec3(aer, "aer"), _scale(deg))


def ecef_to_aer(xyz: ArrayLike, lat0: float, lon0: float, h0: float, deg: bool = True) -> F64:
    """ECEF points → (azimuth, elevation, slant range) seen from the site (lat0, lon0, h0).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> np.round(fr.ecef_to_aer([6378137.0, 1000.0, 0.0], 0.0, 0.0, 0.0), 6)       # 1 km east of (0°, 0°)
    array([  90.,   -0., 1000.])
    """
    return enu_to_aer(ecef_to_enu(xyz, lat0, lon0, h0, deg), deg)


def aer_to_ecef(aer: ArrayLike, lat0: float, lon0: float, h0: float, deg: bool = True) -> F64:
    """(azimuth, elevation, slant range) from the site (lat0, lon0, h0) → ECEF points: the inverse of :func:`ecef_to_aer`.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> np.round(fr.aer_to_ecef([0.0, 90.0, 1000.0], 0.0, 0.0, 0.0), 6)           # straight up from (0°, 0°)
    array([6379137.,      -0.,       0.])
    """
    return enu_to_ecef(aer_to_enu(aer, deg), lat0, lon0, h0, deg)


# radar ------------------------------------------------------------------------------------------------------------
class RadarFace:
    """Seed 001's radar frame at a site: origin at the antenna, X horizontal to the left looking out, Y up along
    the face, Z out of the face along the radar axis. The boresight points at ``azimuth`` (clockwise from north)
    and ``tilt`` (its elevation; the face leans back by it).

    ``measure`` gives (R, u_left, u_up, Ṙ, u̇_left, u̇_up) from ENU or ECEF states; ``unmeasure`` inverts it for
    targets in front of the face (u² + v² ≤ 1).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> face = fr.RadarFace(0.0, 0.0)                               # looking north at the horizon
    >>> np.round(face.measure([0.0, 10000.0, 0.0], [0.0, -100.0, 0.0]), 9)   # on the boresight, closing
    array([10000.,     0.,    -0.,  -100.,     0.,    -0.])
    """

    __slots__ = {"azimuth": "The boresight's azimuth, clockwise from north (rad).",
                 "tilt": "The boresight's elevation, by which the face leans back (rad).",
                 "site": "The antenna's (lat, lon, h) in rad, rad, m, or None; :meth:`measure_ecef` needs it."}

    def __init__(self, azimuth: float, tilt: float, *, site: tuple[float, float, float] | None = None,
                 deg: bool = True) -> None:
        s = _scale(deg)
        self.azimuth = float(azimuth) * s
        self.tilt = float(tilt) * s
        self.site = None if site is None else _site(*site, deg=deg)
        _k.radar_attitude(self.azimuth, self.tilt)  # validates

    @property
    def q_enu_radar(self) -> Quaternion:
        """Rotation from radar-face vectors to ENU vectors (scalar first)."""
        return Quaternion(np.array(_k.radar_attitude(self.azimuth, self.tilt)))

    def measure(self, r_enu: ArrayLike, v_enu: ArrayLike | None = None) -> F64:
        """(..., 6) = (R, u_left, u_up, Ṙ, u̇_left, u̇_up) of targets at ENU positions/velocities (m, m/s).

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.frames as fr
        >>> face = fr.RadarFace(0.0, 0.0)                               # X left (west), Y up, Z out (north)
        >>> np.round(face.measure([-1000.0, 10000.0, 0.0]), 6)          # 1 km west of the boresight
        array([ 1.00498756e+04,  9.95040000e-02, -0.00000000e+00,  0.00000000e+00,
                0.00000000e+00,  0.00000000e+00])
        """
        r = _vec3(r_enu, "r_enu")
        v = np.zeros_like(r) if v_enu is None else _vec3(v_enu, "v_enu")
        r, v = np.broadcast_arrays(r, v)
        return _k.radar_measure(np.ascontiguousarray(np.concatenate([r, v], axis=-1)), self.azimuth, self.tilt)

    def unmeasure(self, measurement: ArrayLike) -> tuple[F64, F64]:
        """ENU position and velocity from (..., 6) radar measurements.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.frames as fr
        >>> face = fr.RadarFace(30.0, 20.0)
        >>> r, v = face.unmeasure(face.measure([45e3, 70e3, 45e3], [-900.0, -1400.0, -300.0]))
        >>> np.round(r, 6), np.round(v, 6)
        (array([45000., 70000., 45000.]), array([ -900., -1400.,  -300.]))
        """
        out = _k.radar_unmeasure(np.asarray(measurement, dtype=np.float64), self.azimuth, self.tilt)
        return out[..., :3], out[..., 3:]

    def measure_ecef(self, xyz: ArrayLike, v_ecef: ArrayLike | None = None) -> F64:
        """The same from ECEF positions (and velocities, relative to the Earth); needs ``site``.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.frames as fr
        >>> face = fr.RadarFace(90.0, 0.0, site=(0.0, 0.0, 0.0))       # at (0°, 0°), looking east
        >>> np.round(face.measure_ecef([6378137.0, 10000.0, 0.0]), 6)   # 10 km east: on the boresight
        array([10000.,     0.,    -0.,     0.,     0.,     0.])
        """
        if self.site is None:
            raise InputError("RadarFace.measure_ecef needs the antenna `site` (lat, lon, h)")
        enu = _k.ecef_to_local(_vec3(xyz, "xyz"), self.site, False)
        v = None if v_ecef is None else _k.ecef_to_local(_vec3(v_ecef, "v_ecef"), self.site, False, True)
        return self.measure(enu, v)
