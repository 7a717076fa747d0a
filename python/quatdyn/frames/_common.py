"""Shared by the frames modules: the Earth's constants and argument helpers."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import floats
from quatdyn.errors import InputError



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
