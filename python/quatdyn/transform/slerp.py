"""A drop-in for ``scipy.spatial.transform.Slerp``: spherical linear interpolation between key rotations, scipy's
conventions (CONVENTIONS.md)."""

from __future__ import annotations

from typing import Any

import numpy as np

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import f64
from quatdyn.errors import InputError
from quatdyn.transform.rotation import Rotation


class Slerp:
    """Spherical linear interpolation of rotations at given times (scipy's ``Slerp``).

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation, Slerp
    >>> s = Slerp([0.0, 1.0], Rotation.from_euler("z", [[0.0], [90.0]], degrees=True))
    >>> np.round(np.degrees(s([0.25, 0.5]).magnitude()), 9)
    array([22.5, 45. ])
    """

    def __init__(self, times: Any, rotations: Rotation) -> None:
        if not isinstance(rotations, Rotation):
            raise TypeError("`rotations` must be a `Rotation` instance.")
        if rotations.single or len(rotations) <= 1:
            raise InputError("`rotations` must be a sequence of at least 2 rotations.")
        if len(rotations.shape) > 1:
            raise InputError("Rotations with more than 1 leading dimension are not supported.")
        t = f64(times)
        if t.ndim != 1:
            raise InputError(f"Expected times to be specified in a 1 dimensional array, got {t.ndim} dimensions.")
        if t.shape[0] != len(rotations):
            raise InputError(
                "Expected number of rotations to be equal to number of timestamps given, got "
                f"{len(rotations)} rotations and {t.shape[0]} timestamps."
            )
        self.times = t
        self.timedelta = np.diff(t)
        if np.any(self.timedelta <= 0):
            raise InputError("Times must be in strictly increasing order.")
        self.rotations = rotations[:-1]
        self.rotvecs = (self.rotations.inv() * rotations[1:]).as_rotvec()
        self._keys = rotations._quat

    def __call__(self, times: Any) -> Rotation:
        t = f64(times)
        if t.ndim > 1:
            raise InputError("`times` must be at most 1-dimensional.")
        # one native pass: interval search, range check, fraction and slerp (a 0-d time gives a single rotation)
        return Rotation._raw(_k.slerp(self._keys, self.times, t))
