"""quatdyn.frames: time scales, ECI/ECEF, WGS-84 geodesy, local and radar frames, orbital elements, gravity.

Conventions (CONVENTIONS.md): SI units; angles in degrees where a function takes ``deg=True`` (the default for
geodetic and local-frame functions, as in pymap3d), radians otherwise; positions (..., 3) in metres, vectorized
over leading dimensions. ECEF = ITRS (WGS-84 axes); ECI = GCRS, or the launch-epoch inertial frame for simulations.
Rotations come back as :class:`quatdyn.Quaternion` (scalar first) mapping the second-named frame's vectors into the
first (``q_itrs_gcrs`` maps GCRS vectors to ITRS).

Examples
--------
>>> import numpy as np
>>> import quatdyn.frames as fr
>>> xyz = fr.geodetic_to_ecef(34.0, -117.5, 400.0)
>>> np.round(fr.ecef_to_geodetic(xyz), 6)                           # WGS-84 there and back
array([  34. , -117.5,  400. ])
"""

from __future__ import annotations

import datetime as _dt
import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _quatdyn as _k
from ._arrays import floats
from ._quaternion import Quaternion
from .errors import InputError

__all__ = ["MU_EARTH", "OMEGA_EARTH", "Epoch", "OrbitalElements", "RadarFace", "aer_to_ecef", "aer_to_enu",
           "earth_rotation_angle", "ecef_to_aer", "ecef_to_enu", "ecef_to_geodetic", "ecef_to_launch", "ecef_to_ned",
           "elements_to_state", "enu_to_aer", "enu_to_ecef", "gast", "gcrs_to_itrs", "gcrs_to_itrs_matrix",
           "geodetic_to_ecef", "gmst", "gravity_ecef", "gravity_gcrs", "itrs_to_gcrs", "launch_to_ecef",
           "mean_to_true_anomaly", "ned_to_ecef", "q_itrs_gcrs", "solve_kepler", "state_to_elements"]

F64 = NDArray[np.float64]
#: the Earth's gravitational parameter GM (m³/s², WGS-84 / EGM2008)
MU_EARTH: float = _k.MU_EARTH
#: the Earth's rotation rate relative to the stars (rad/s, WGS-84)
OMEGA_EARTH: float = _k.OMEGA_EARTH_WGS84
_OMEGA_ERA: float = _k.OMEGA_EARTH_ERA
_D2R = math.pi / 180.0


def _scale(deg: bool) -> float:
    return _D2R if deg else 1.0


def _stack(*parts: ArrayLike) -> F64:
    arrs = np.broadcast_arrays(*[floats(p, "input") for p in parts])
    return np.ascontiguousarray(np.stack(arrs, axis=-1))


def _vec3(x: ArrayLike, name: str) -> F64:
    a = floats(x, name)
    if a.ndim == 0 or a.shape[-1] != 3:
        raise InputError(f"Expected `{name}` to have shape (..., 3), got {a.shape}.")
    return a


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


# time -------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Epoch:
    """Instants as two-part Julian dates in TT and UT1, arrays of shape (...). Build with :meth:`from_utc`.

    ``ut1_assumed`` is True where ΔUT1 was not given (then UT1 = UTC, up to 0.9 s off: 13.5″ of Earth rotation).

    Examples
    --------
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_utc("2024-03-20T12:00:00", ut1_minus_utc=-0.0103)
    >>> round(float(e.jd_tt), 6), e.ut1_assumed                    # TT = UTC + 37 s + 32.184 s
    (2460390.000801, False)
    """

    tt1: F64
    tt2: F64
    ut1_1: F64
    ut1_2: F64
    ut1_assumed: bool

    @classmethod
    def from_utc(cls, utc: Any, *, ut1_minus_utc: ArrayLike | None = None,
                 tai_minus_utc: ArrayLike | None = None) -> Epoch:
        """From UTC: a ``datetime`` (naive = UTC), an ISO string, numpy ``datetime64`` (arrays too).

        ΔUT1 = UT1 − UTC (s) comes from IERS Bulletin A; without it 0 is used and a warning is issued.
        TAI − UTC defaults to the built-in leap-second table (1972 to the 2017 step, that value after it); before
        1972 give it. Years 1000 to 2999 are accepted (the precession-nutation models' span).

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.frames as fr
        >>> e = fr.Epoch.from_utc(np.array(["2024-01-01T00:00", "2024-07-01T00:00"], dtype="datetime64[s]"),
        ...                       ut1_minus_utc=[-0.01, -0.02])
        >>> e.shape, np.round((e.jd_tt - e.jd_ut1) * 86400.0, 3)           # TT − UT1 (s)
        ((2,), array([69.194, 69.204]))
        """
        t = np.asarray(np.datetime64(utc) if isinstance(utc, (str, _dt.datetime)) else utc)
        if not np.issubdtype(t.dtype, np.datetime64):
            raise InputError(f"`utc` must be datetimes, ISO strings or datetime64, got {t.dtype}")
        if np.any(np.isnat(t)):
            raise InputError("`utc` contains NaT")
        # in the input's own unit (seconds at least): datetime64[ns] ends in 2262 and its distance from 1858 in
        # 2152, where the nanoseconds since the MJD epoch overflowed into a 2015 date
        unit = np.datetime_data(t.dtype)[0]
        if unit not in ("s", "ms", "us", "ns", "ps", "fs", "as"):
            t, unit = t.astype("datetime64[s]"), "s"
        since = t - np.datetime64("1858-11-17T00:00:00").astype(f"datetime64[{unit}]")
        day = np.timedelta64(1, "D").astype(f"timedelta64[{unit}]")
        mjd = np.floor_divide(since, day).astype(np.int64)
        frac_s = (since - mjd * day) / np.timedelta64(1, "s")
        assumed = ut1_minus_utc is None
        if ut1_minus_utc is None:
            warnings.warn("UT1 - UTC not given: using 0 s (Earth rotation angle off by up to 13.5 arcsec); pass "
                          "ut1_minus_utc from IERS Bulletin A", stacklevel=2)
            ut1_minus_utc = 0.0
        dat = np.nan if tai_minus_utc is None else tai_minus_utc
        e = _k.epochs_from_utc(_stack(mjd.astype(np.float64), frac_s, ut1_minus_utc, dat))
        return cls(e[..., 0].copy(), e[..., 1].copy(), e[..., 2].copy(), e[..., 3].copy(), assumed)

    @classmethod
    def from_tt_jd(cls, jd_tt: ArrayLike, ut1_minus_tt: ArrayLike) -> Epoch:
        """From a TT Julian date (one part) and UT1 − TT in seconds (≈ −69.2 s in 2025).

        Examples
        --------
        >>> import quatdyn.frames as fr
        >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8)                    # J2000.0
        >>> round(float(e.jd_tt), 9), round(float((e.ut1_2 - e.tt2) * 86400.0), 6)   # the parts keep the µs
        (2451545.0, -63.8)
        """
        jd = np.asarray(jd_tt, dtype=np.float64)
        j1 = np.floor(jd - 0.5) + 0.5
        j2 = jd - j1
        u = j2 + np.asarray(ut1_minus_tt, dtype=np.float64) / 86_400.0
        j1, j2, u = np.broadcast_arrays(j1, j2, u)
        return cls(j1.copy(), j2.copy(), j1.copy(), u.copy(), False)

    @property
    def shape(self) -> tuple[int, ...]:
        """The shape of the array of instants (``()`` for one)."""
        return tuple(np.shape(self.tt1))

    @property
    def jd_tt(self) -> F64:
        """TT Julian date (one part; use tt1 + tt2 for full precision)."""
        return np.asarray(self.tt1 + self.tt2, dtype=np.float64)

    @property
    def jd_ut1(self) -> F64:
        """UT1 Julian date (one part)."""
        return np.asarray(self.ut1_1 + self.ut1_2, dtype=np.float64)

    def _packed(self) -> F64:
        return _stack(self.tt1, self.tt2, self.ut1_1, self.ut1_2)

    def plus_seconds(self, seconds: ArrayLike) -> Epoch:
        """The instants ``seconds`` later (SI seconds added to TT and to UT1 alike); broadcasts.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.frames as fr
        >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8).plus_seconds(np.array([0.0, 43200.0]))
        >>> e.jd_tt
        array([2451545. , 2451545.5])
        """
        d = np.asarray(seconds, dtype=np.float64) / 86_400.0
        a, b, c, e = np.broadcast_arrays(self.tt1, self.tt2 + d, self.ut1_1, self.ut1_2 + d)
        return Epoch(a.copy(), b.copy(), c.copy(), e.copy(), self.ut1_assumed)


def earth_rotation_angle(epoch: Epoch, deg: bool = False) -> F64:
    """Earth rotation angle (IERS 2010 eq. 5.15).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_tt_jd(2451545.0, 0.0)                      # UT1 = J2000.0 exactly
    >>> round(float(fr.earth_rotation_angle(e, deg=True)), 9)        # θ = 2π·0.7790572732640 (IERS 2010 eq. 5.15)
    280.460618375
    """
    return _k.sidereal(epoch._packed(), 0) / _scale(deg)


def gmst(epoch: Epoch, deg: bool = False) -> F64:
    """Greenwich mean sidereal time, IAU 2006.

    Examples
    --------
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8)
    >>> round(float(fr.gmst(e, deg=True)), 6)
    280.194061
    """
    return _k.sidereal(epoch._packed(), 1) / _scale(deg)


def gast(epoch: Epoch, deg: bool = False) -> F64:
    """Greenwich apparent sidereal time, IAU 2006/2000B.

    Examples
    --------
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8)
    >>> round(float(fr.gast(e, deg=True) - fr.gmst(e, deg=True)) * 3600, 3)     # the equation of the equinoxes (″)
    -12.78
    """
    return _k.sidereal(epoch._packed(), 2) / _scale(deg)


def _polar(polar_motion: tuple[float, float] | None) -> tuple[float, float] | None:
    if polar_motion is None:
        return None
    xp, yp = polar_motion
    asec = math.pi / 648_000.0
    return (float(xp) * asec, float(yp) * asec)


def gcrs_to_itrs_matrix(epoch: Epoch, polar_motion: tuple[float, float] | None = None) -> F64:
    """C (..., 3, 3) with v_itrs = C v_gcrs: IAU 2006 precession, IAU 2000B nutation, GAST, and polar motion
    (x_p, y_p) in arcsec (IERS Bulletin A) if given.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> c = fr.gcrs_to_itrs_matrix(fr.Epoch.from_tt_jd(2451545.0, -63.8))
    >>> np.round(c @ c.T, 12)
    array([[ 1., -0., -0.],
           [-0.,  1.,  0.],
           [-0.,  0.,  1.]])
    """
    return _k.gcrs_to_itrs_matrix(epoch._packed(), _polar(polar_motion))


def q_itrs_gcrs(epoch: Epoch, polar_motion: tuple[float, float] | None = None) -> Quaternion:
    """The GCRS → ITRS rotation as a quaternion (maps GCRS vectors to ITRS vectors).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8)
    >>> q = fr.q_itrs_gcrs(e)
    >>> bool(np.allclose(q.rotate([1.0, 0.0, 0.0]), fr.gcrs_to_itrs_matrix(e) @ [1.0, 0.0, 0.0], atol=1e-15))
    True
    """
    from ._rotation import Rotation

    c = gcrs_to_itrs_matrix(epoch, polar_motion)
    return Quaternion(Rotation.from_matrix(c).as_quat(scalar_first=True))


def _omega_cross(r: F64, w: float) -> F64:
    return np.stack([-w * r[..., 1], w * r[..., 0], np.zeros(r.shape[:-1])], axis=-1)


def gcrs_to_itrs(r: ArrayLike, epoch: Epoch, v: ArrayLike | None = None,
                 polar_motion: tuple[float, float] | None = None) -> F64 | tuple[F64, F64]:
    """GCRS positions (and velocities) → ITRS; velocities include −ω_E × r.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8)
    >>> r_itrs = fr.gcrs_to_itrs([0.0, 0.0, 7e6], e)                      # near the pole: precession-nutation only
    >>> np.round(r_itrs / 1e3, 3)
    array([-1.6e-01,  2.2e-01,  7.0e+03])
    """
    c = gcrs_to_itrs_matrix(epoch, polar_motion)
    rt = np.einsum("...ij,...j->...i", c, _vec3(r, "r"))
    if v is None:
        return rt
    vt = np.einsum("...ij,...j->...i", c, _vec3(v, "v")) - _omega_cross(rt, _OMEGA_ERA)
    return rt, vt


def itrs_to_gcrs(r: ArrayLike, epoch: Epoch, v: ArrayLike | None = None,
                 polar_motion: tuple[float, float] | None = None) -> F64 | tuple[F64, F64]:
    """ITRS positions (and velocities relative to the Earth) → GCRS; velocities include +ω_E × r.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_utc("2024-03-20T12:00:00", ut1_minus_utc=-0.0103)
    >>> r, v = fr.itrs_to_gcrs([6378137.0, 0.0, 0.0], e, v=[0.0, 0.0, 0.0])   # a point on the equator
    >>> round(float(np.linalg.norm(v)), 3)                                   # ω_E·R: the Earth's surface speed
    465.101
    """
    c = gcrs_to_itrs_matrix(epoch, polar_motion)
    rt = _vec3(r, "r")
    ri = np.einsum("...ji,...j->...i", c, rt)
    if v is None:
        return ri
    vi = np.einsum("...ji,...j->...i", c, _vec3(v, "v") + _omega_cross(rt, _OMEGA_ERA))
    return ri, vi


def launch_to_ecef(t: ArrayLike, r: ArrayLike, v: ArrayLike) -> tuple[F64, F64]:
    """Launch-epoch inertial frame (ECEF frozen at t = 0, the Earth turning at ω_E = 7.292115e-5 rad/s) → ECEF at
    time t (s); the velocity includes −ω_E × r.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> r, v = fr.launch_to_ecef(3600.0, [6378137.0, 0.0, 0.0], [0.0, 0.0, 0.0])   # a point fixed in inertial space
    >>> np.round(np.degrees(np.arctan2(r[1], r[0])), 6)                           # an hour later it is 15.04° west
    np.float64(-15.041067)
    """
    out = _k.launch_ecef(_stack_state(t, r, v), True)
    return out[..., :3], out[..., 3:]


def ecef_to_launch(t: ArrayLike, r: ArrayLike, v: ArrayLike) -> tuple[F64, F64]:
    """ECEF at time t (s) → the launch-epoch inertial frame: the inverse of :func:`launch_to_ecef`.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> r, v = fr.ecef_to_launch(0.0, [6378137.0, 0.0, 0.0], [0.0, 0.0, 0.0])    # at t = 0 the axes agree
    >>> r, np.round(v, 3)                                                       # the velocity gains ω_E × r
    (array([6378137.,       0.,       0.]), array([  0.   , 465.101,   0.   ]))
    """
    out = _k.launch_ecef(_stack_state(t, r, v), False)
    return out[..., :3], out[..., 3:]


def _stack_state(t: ArrayLike, r: ArrayLike, v: ArrayLike) -> F64:
    r3, v3 = np.broadcast_arrays(_vec3(r, "r"), _vec3(v, "v"))
    tt = np.broadcast_to(np.asarray(t, dtype=np.float64)[..., None], r3.shape[:-1] + (1,))
    return np.ascontiguousarray(np.concatenate([tt, r3, v3], axis=-1))


# orbits and gravity -----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class OrbitalElements:
    """Classical elements: a (m; < 0 for hyperbolae), e, i, raan, argp, nu (rad unless built with deg=True),
    semi-latus rectum p (m), and the flags of the documented fallbacks: ``circular`` (argp = 0, nu is the argument
    of latitude) and ``equatorial`` (raan = 0, argp is the longitude of periapsis).

    Examples
    --------
    >>> import quatdyn.frames as fr
    >>> el = fr.state_to_elements([7e6, 0.0, 0.0], [0.0, 7546.053290107541, 0.0])    # circular, equatorial
    >>> round(float(el.a)), bool(el.circular), bool(el.equatorial)
    (7000000, True, True)
    """

    a: F64
    e: F64
    i: F64
    raan: F64
    argp: F64
    nu: F64
    p: F64
    circular: NDArray[np.bool_]
    equatorial: NDArray[np.bool_]


def elements_to_state(a: ArrayLike, e: ArrayLike, i: ArrayLike, raan: ArrayLike, argp: ArrayLike, nu: ArrayLike,
                      *, mu: float = MU_EARTH, deg: bool = False) -> tuple[F64, F64]:
    """Classical elements → position and velocity (m, m/s), by seed 001's z-x-z (Ω, i, ω + ν) sequence.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> r, v = fr.elements_to_state(7e6, 0.0, 90.0, 0.0, 0.0, 90.0, deg=True)      # polar orbit, over the pole
    >>> np.round(r, 3), np.round(v, 3)
    (array([      0.,       0., 7000000.]), array([-7546.053,     0.   ,     0.   ]))
    """
    s = _scale(deg)
    el = _stack(a, e, np.asarray(i) * s, np.asarray(raan) * s, np.asarray(argp) * s, np.asarray(nu) * s)
    out = _k.elements_to_state(el, float(mu))
    return out[..., :3], out[..., 3:]


def state_to_elements(r: ArrayLike, v: ArrayLike, *, mu: float = MU_EARTH, deg: bool = False) -> OrbitalElements:
    """Position and velocity → classical elements (Vallado Algorithm 9, with the fallbacks of OrbitalElements).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> r, v = fr.elements_to_state(8e6, 0.1, 51.6, 40.0, 30.0, 60.0, deg=True)
    >>> el = fr.state_to_elements(r, v, deg=True)
    >>> np.round([el.a, el.e, el.i, el.raan, el.argp, el.nu], 6)
    array([8.00e+06, 1.00e-01, 5.16e+01, 4.00e+01, 3.00e+01, 6.00e+01])
    """
    r3, v3 = np.broadcast_arrays(_vec3(r, "r"), _vec3(v, "v"))
    o = _k.state_to_elements(np.ascontiguousarray(np.concatenate([r3, v3], axis=-1)), float(mu))
    s = _scale(deg)
    return OrbitalElements(o[..., 0], o[..., 1], o[..., 2] / s, o[..., 3] / s, o[..., 4] / s, o[..., 5] / s,
                           o[..., 6], o[..., 7] > 0.5, o[..., 8] > 0.5)


def solve_kepler(mean_anomaly: ArrayLike, e: ArrayLike) -> F64:
    """Eccentric anomaly E (e < 1) or hyperbolic anomaly H (e > 1), rad.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> E = fr.solve_kepler(1.0, 0.5)
    >>> round(float(E - 0.5 * np.sin(E)), 15)                         # M = E − e sin E
    1.0
    """
    return _k.kepler(_stack(mean_anomaly, e), 0)


def mean_to_true_anomaly(mean_anomaly: ArrayLike, e: ArrayLike) -> F64:
    """The true anomaly ν (rad) from the mean anomaly M (rad) and eccentricity e, through :func:`solve_kepler`; elliptic and hyperbolic orbits.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> np.round(fr.mean_to_true_anomaly([0.0, np.pi], 0.3), 12)      # periapsis and apoapsis
    array([0.        , 3.14159265])
    """
    return _k.kepler(_stack(mean_anomaly, e), 1)


def gravity_ecef(xyz: ArrayLike, model: str = "j2", *, mu: float = MU_EARTH) -> F64:
    """Gravitational acceleration (m/s²) at ECEF positions: ``model`` "point", "j2", "j3" or "j4" (EGM96 zonals).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> g_point = fr.gravity_ecef([6378137.0, 0.0, 0.0], "point")
    >>> g_j2 = fr.gravity_ecef([6378137.0, 0.0, 0.0], "j2")
    >>> np.round(g_point, 5), np.round(g_j2, 5)                          # J2 pulls harder at the equator
    (array([-9.79829, -0.     , -0.     ]), array([-9.8142, -0.    , -0.    ]))
    """
    degree = {"point": 1, "j2": 2, "j3": 3, "j4": 4}.get(model)
    if degree is None:
        raise InputError(f"unknown gravity model {model!r}; use 'point', 'j2', 'j3' or 'j4'")
    return _k.gravity_ecef(_vec3(xyz, "xyz"), degree, float(mu))


def gravity_gcrs(r_gcrs: ArrayLike, epoch: Epoch, model: str = "j2", *, mu: float = MU_EARTH,
                 polar_motion: tuple[float, float] | None = None) -> F64:
    """Gravitational acceleration in GCRS (m/s²): the zonal field evaluated in ITRS, rotated back, a = Cᵀ g(C r).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8)
    >>> g = fr.gravity_gcrs([7e6, 0.0, 0.0], e, "point")
    >>> np.round(g, 6)                                                   # a point field is the same in any frame
    array([-8.134703, -0.      ,  0.      ])
    """
    c = gcrs_to_itrs_matrix(epoch, polar_motion)
    r_itrs = np.einsum("...ij,...j->...i", c, _vec3(r_gcrs, "r_gcrs"))
    return np.einsum("...ji,...j->...i", c, gravity_ecef(r_itrs, model, mu=mu))
