"""Two-body orbits: classical elements ↔ state, Kepler's equation."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from quatdyn import _quatdyn as _k
from quatdyn.frames._common import F64, MU_EARTH, _scale, _stack, _vec3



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
