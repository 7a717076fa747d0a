"""Input normalization for the native kernels.

The kernels need C-contiguous, aligned float64. ``f64c`` returns the input itself when it already is (no copy),
and copies otherwise: other dtypes, Fortran order, strided views and misaligned buffers (e.g. arrays unpickled on
Dask workers, toolchain note 1), so the Rust side can read a plain slice.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

F64 = NDArray[np.float64]


def f64(x: Any) -> F64:
    """``x`` as a float64 ndarray (a view when possible)."""
    a = np.asarray(x)
    if a.dtype != np.float64:
        if a.dtype.kind not in "fiub":
            raise TypeError(f"expected a real numeric array, got dtype {a.dtype}")
        a = a.astype(np.float64)
    return a


def f64c(x: Any) -> F64:
    """``x`` as a C-contiguous, aligned float64 ndarray."""
    a = f64(x)
    flags = a.flags
    if not (flags.c_contiguous and flags.aligned):
        a = np.array(a, dtype=np.float64, order="C", copy=True)
    return a
