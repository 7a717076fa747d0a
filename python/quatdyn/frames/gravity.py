"""The Earth's gravity: point mass, J2 and J4 zonal fields in ECEF and GCRS."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from quatdyn import _quatdyn as _k
from quatdyn.errors import InputError
from quatdyn.frames.time import Epoch
from quatdyn.frames._common import F64, MU_EARTH, _vec3
from quatdyn.frames.inertial import gcrs_to_itrs_matrix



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
