"""Shared helpers of the dynamics layer: argument checks and the renamed-keyword shims."""

from __future__ import annotations

import functools
import math
import warnings
from typing import Any, Callable, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from quatdyn._core.arrays import floats
from quatdyn.transform.quaternion import Quaternion
from quatdyn.errors import InputError



F64 = NDArray[np.float64]


_METHODS = ("rk4", "rkmk4", "rk45", "dop853")


_F = TypeVar("_F", bound=Callable[..., Any])


def _renamed(**old_to_new: str) -> Callable[[_F], _F]:
    """Accepts the old keyword names (without their frame) as deprecated aliases of the new ones."""

    def wrap(f: _F) -> _F:
        @functools.wraps(f)
        def inner(*args: Any, **kw: Any) -> Any:
            for old, new in old_to_new.items():
                if old in kw:
                    if new in kw:
                        raise TypeError(f"{f.__name__}() got both `{old}` and its new name `{new}`")
                    warnings.warn(f"`{old}` is deprecated; use `{new}`", DeprecationWarning, stacklevel=2)
                    kw[new] = kw.pop(old)
            return f(*args, **kw)

        return inner  # type: ignore[return-value]

    return wrap


def _deprecated_alias(new: str) -> property:
    def get(self: Any) -> Any:
        warnings.warn(f"`.q` is deprecated; use `.{new}`", DeprecationWarning, stacklevel=2)
        return getattr(self, new)

    return property(get, doc=f"Deprecated alias of ``{new}``.")


def _vec(x: ArrayLike, n: int, name: str) -> F64:
    a = floats(x, name)
    if a.shape != (n,):
        raise InputError(f"Expected `{name}` to have shape ({n},), got {a.shape}.")
    if not np.all(np.isfinite(a)):
        raise InputError(f"`{name}` contains NaN or infinity.")
    return a


def _quat_wxyz(q: Any, name: str = "q0") -> F64:
    if isinstance(q, Quaternion):
        q = np.concatenate([np.atleast_1d(q.scalar), q.vector])
    a = _vec(q, 4, name)
    n = float(np.linalg.norm(a))
    if n == 0.0:
        raise InputError(f"`{name}` has zero norm.")
    return a / n


def _rad(x: float, deg: bool) -> float:
    return math.radians(x) if deg else float(x)
