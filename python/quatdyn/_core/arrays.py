"""Input conversion on the Python side.

The native kernels convert their own inputs (`ro` in crates/quatdyn-py: the array itself when it is C-contiguous,
aligned float64, else numpy's copy). Python code needs arrays only to look at shapes before calling them.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from quatdyn.errors import InputError

F64 = NDArray[np.float64]


def f64(x: Any, name: str = "input") -> F64:
    """``x`` as a float64 ndarray (a view when possible); a ragged list is an InputError, a non-numeric dtype a
    TypeError."""
    try:
        a = np.asarray(x)
    except ValueError as e:
        raise InputError(f"`{name}` is not an array of real numbers: {e}", argument=name) from None
    if a.dtype != np.float64:
        if a.dtype.kind not in "fiub":
            raise TypeError(f"expected a real numeric array, got dtype {a.dtype}")
        a = a.astype(np.float64)
    return a


def floats(x: Any, name: str) -> F64:
    """``x`` as a float64 ndarray; what numpy cannot read as real numbers (a string, a ragged list) is an
    :class:`~quatdyn.InputError` naming ``name`` — a ValueError, as numpy's own; a wrong type (None) stays the
    TypeError numpy raises."""
    try:
        return np.asarray(x, dtype=np.float64)
    except ValueError as e:
        raise InputError(f"`{name}` is not an array of real numbers: {e}", argument=name) from None
