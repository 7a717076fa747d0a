"""Native kernels of quatdyn (Rust, pyo3). Private: use quatdyn.Rotation and quatdyn.Quaternion.

Array arguments are converted by the kernels (C-contiguous aligned float64 passes through). Rotation kernels use
scalar-last (x, y, z, w) quaternions; q_* kernels use scalar-first (w, x, y, z).
"""

from typing import Any, Callable, Sequence

import numpy as np
from numpy.typing import NDArray

_F64 = NDArray[np.float64]

__all__ = [
    "PARALLEL_MIN_ITEMS",
    "__version__",
    "align_vectors",
    "apply",
    "as_davenport",
    "as_euler",
    "as_matrix",
    "as_mrp",
    "as_rotvec",
    "compose",
    "from_euler",
    "from_matrix",
    "from_mrp",
    "from_rotvec",
    "inv",
    "magnitude",
    "mean",
    "normalize_quat",
    "num_threads",
    "q_mul",
    "q_rotate",
    "q_unary",
    "slerp",
    "mp_combine",
    "mp_from_elements",
    "mp_inertia_about",
    "mp_new",
    "mp_placed",
    "mp_primitive",
    "mp_principal",
    "mp_subtract",
    "propagate",
    "torque_free_axisymmetric",
    "torque_free_jacobi",
]
__version__: str
PARALLEL_MIN_ITEMS: int

def normalize_quat(quat: _F64) -> _F64: ...
def as_matrix(quat: _F64) -> _F64: ...
def from_matrix(matrix: _F64, assume_valid: bool) -> _F64: ...
def from_rotvec(rotvec: _F64, scale: float) -> _F64: ...
def as_rotvec(quat: _F64, scale: float) -> _F64: ...
def from_mrp(mrp: _F64) -> _F64: ...
def as_mrp(quat: _F64) -> _F64: ...
def from_euler(axes: list[int] | tuple[int, ...], intrinsic: bool, angles: object, scale: float) -> _F64: ...
def as_euler(quat: _F64, axes: list[int] | tuple[int, ...], intrinsic: bool, scale: float) -> tuple[_F64, int]: ...
def as_davenport(quat: _F64, axes: _F64, intrinsic: bool, scale: float) -> tuple[_F64, int]: ...
def compose(p: _F64, q: _F64) -> _F64: ...
def apply(quat: _F64, vectors: _F64, inverse: bool) -> _F64: ...
def inv(quat: _F64) -> _F64: ...
def magnitude(quat: _F64) -> _F64: ...
def slerp(keys: _F64, times: _F64, t: _F64) -> _F64: ...
def mean(quat: _F64, weights: _F64 | None = None) -> _F64: ...
def align_vectors(a: _F64, b: _F64, weights: _F64) -> tuple[_F64, float]: ...
def q_mul(p: _F64, q: _F64) -> _F64: ...
def q_unary(q: _F64, op: str, exponent: float) -> _F64: ...
def q_rotate(q: _F64, vectors: _F64, frame: bool) -> _F64: ...
def num_threads() -> int: ...

_Mp = tuple[float, list[float], list[list[float]]]
_MpIn = tuple[float, Sequence[float], Sequence[Sequence[float]]]
_Event = tuple[Callable[..., float], int, bool]

def mp_primitive(kind: str, params: Sequence[float]) -> _Mp: ...
def mp_new(mass: float, cg_b: Sequence[float], inertia_cg_b: Sequence[Sequence[float]]) -> _Mp: ...
def mp_combine(parts: Sequence[_MpIn]) -> _Mp: ...
def mp_subtract(a: _MpIn, cutout: _MpIn) -> _Mp: ...
def mp_placed(a: _MpIn, q_ab: Sequence[float], origin_a: Sequence[float]) -> _Mp: ...
def mp_inertia_about(a: _MpIn, point_b: Sequence[float]) -> list[list[float]]: ...
def mp_from_elements(masses: _F64, points: _F64) -> _Mp: ...
def mp_principal(inertia: Sequence[Sequence[float]], rel_tol: float) -> tuple[list[float], list[float]]: ...
def propagate(
    system: str,
    inertia: _F64,
    y0: _F64,
    t_span: tuple[float, float],
    method: str,
    rtol: float,
    atol: float,
    dt: float | None,
    max_step: float,
    max_steps: int,
    stabilization: float,
    t_eval: _F64 | None = None,
    torque_b: _F64 | None = None,
    torque_ref: _F64 | None = None,
    torque_fn: Callable[..., Any] | None = None,
    mass: float = 1.0,
    mu: float | None = None,
    gravity_i: _F64 | None = None,
    force_b: _F64 | None = None,
    force_i: _F64 | None = None,
    loads_fn: Callable[..., Any] | None = None,
    events: Sequence[_Event] = ...,
) -> tuple[_F64, _F64, list[tuple[int, float, _F64]], int | None, tuple[int, int, int]]: ...
def torque_free_axisymmetric(
    i_t: float, i_a: float, omega0_b: Sequence[float], q0_nb: Sequence[float], t: _F64
) -> tuple[_F64, _F64, float, float, float]: ...
def torque_free_jacobi(
    moments: Sequence[float], omega0_b: Sequence[float], t: _F64, q0_nb: Sequence[float] = ...
) -> tuple[_F64, _F64, float, float]: ...
