"""Inertial and Earth-fixed frames: GCRS ↔ ITRS (IAU 2006/2000A, polar motion), and the launch-epoch inertial frame of
the simulations."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from quatdyn import _quatdyn as _k
from quatdyn.transform.quaternion import Quaternion
from quatdyn.frames.time import Epoch
from quatdyn.frames._common import F64, _OMEGA_ERA, _vec3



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
    from quatdyn.transform.rotation import Rotation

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
