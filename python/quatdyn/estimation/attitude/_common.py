"""Shared by the attitude modules: the float64 quaternion rows and the attitude as a Rotation."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from quatdyn._core.arrays import f64
from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError



F64 = NDArray[np.float64]


def _rotation_of(q_nb: F64) -> Rotation:
    q = np.asarray(q_nb, dtype=np.float64)
    return Rotation.from_quat(q, scalar_first=True)


def _rng(seed: Any) -> np.random.Generator:
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def _quat_rows(q: Any, name: str) -> F64:
    a = f64(q, name)
    if a.shape[-1:] != (4,):
        raise InputError(f"Expected `{name}` of shape (..., 4), scalar first (w, x, y, z); got {a.shape}.",
                         argument=name)
    n = np.linalg.norm(a, axis=-1)
    if not np.all(np.isfinite(n)) or np.any(n == 0):
        raise InputError(f"`{name}` holds zero or non-finite quaternions", argument=name)
    return a / n[..., None]
