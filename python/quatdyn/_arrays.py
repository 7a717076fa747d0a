"""Input conversion on the Python side.

The native kernels convert their own inputs (`ro` in crates/quatdyn-py: the array itself when it is C-contiguous,
aligned float64, else numpy's copy). Python code needs arrays only to look at shapes before calling them.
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
