"""A drop-in for ``scipy.spatial.transform.Rotation`` on quatdyn's native kernels (``Slerp``: slerp.py).

Conventions are scipy's (CONVENTIONS.md): quaternions scalar-last ``(x, y, z, w)`` unless ``scalar_first=True``;
``p * q`` applies q first; ``apply`` rotates vectors (the active reading); Euler strings upper-case intrinsic,
lower-case extrinsic. Rotations are stored as a float64 array of shape ``(*shape, 4)``; a single rotation has
``shape == ()``.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import F64, f64
from quatdyn.errors import InputError, ZeroWeightsError
from quatdyn._core.extras import needs

_DEG = np.pi / 180.0
_F64_DTYPE = np.dtype(np.float64)
_new = object.__new__
_LOCK_MSG = (
    "Gimbal lock detected. Setting third angle to zero since it is not possible to uniquely determine all angles."
)


_SEQ_CACHE: dict[tuple[str, bool], tuple[tuple[int, ...], bool]] = {}


def _parse_seq(seq: Any, exact3: bool) -> tuple[tuple[int, ...], bool]:
    """(axes, intrinsic) of a validated Euler sequence string; valid ones are cached (a dict hit on hot paths)."""
    try:
        return _SEQ_CACHE[seq, exact3]
    except (KeyError, TypeError):
        pass
    if not isinstance(seq, str):
        raise InputError(f"Expected `seq` to be a string, got {type(seq).__name__}")
    if exact3 and len(seq) != 3:
        raise InputError(f"Expected 3 axes, got {seq}.")
    if not 1 <= len(seq) <= 3:
        raise InputError(f"Expected axis specification to be a non-empty string of upto 3 characters, got {seq}")
    intrinsic = re.fullmatch(r"[XYZ]{1,3}", seq) is not None
    extrinsic = re.fullmatch(r"[xyz]{1,3}", seq) is not None
    if not (intrinsic or extrinsic):
        raise InputError(f"Expected axes from `seq` to be from ['x', 'y', 'z'] or ['X', 'Y', 'Z'], got {seq}")
    if any(seq[i] == seq[i + 1] for i in range(len(seq) - 1)):
        raise InputError(f"Expected consecutive axes to be different, got {seq}")
    out = (tuple("xyz".index(c) for c in seq.lower()), intrinsic)
    _SEQ_CACHE[seq, exact3] = out
    return out


def _order(order: Any) -> bool:
    """True for intrinsic."""
    if order in ("e", "extrinsic"):
        return False
    if order in ("i", "intrinsic"):
        return True
    raise InputError(
        "order should be 'e'/'extrinsic' for extrinsic sequences or 'i'/'intrinsic' for intrinsic sequences, "
        f"got {order}"
    )


def _broadcast(a: F64, b: F64, what: str) -> tuple[F64, F64, tuple[int, ...] | None]:
    """Operands (…, k) and (…, m) ready for a kernel that pairs n items with n or 1 items. The returned shape is
    None when the kernel's own output shape is already right (equal shapes, or one side a single item)."""
    sa, sb = a.shape[:-1], b.shape[:-1]
    if sa == sb or not sa or not sb:
        return a, b, None
    try:
        shape = np.broadcast_shapes(sa, sb)
    except ValueError:
        raise InputError(what.format(sa=sa, sb=sb)) from None
    na, nb = math.prod(sa), math.prod(sb)
    if not ((sa == shape or na == 1) and (sb == shape or nb == 1)):
        a = np.ascontiguousarray(np.broadcast_to(a, shape + a.shape[-1:]))
        b = np.ascontiguousarray(np.broadcast_to(b, shape + b.shape[-1:]))
    return a, b, shape


def _compose(p: F64, q: F64) -> F64:
    p, q, shape = _broadcast(
        p, q, "Cannot broadcast {sa} rotations in first to {sb} rotations in second object."
    )
    out = _k.compose(p, q)
    return out if shape is None else out.reshape(shape + (4,))


def _shape(num: int | None, shape: int | tuple[int, ...] | None) -> tuple[int, ...]:
    if num is not None:
        return (int(num),)
    if shape is None:
        return ()
    if isinstance(shape, (int, np.integer)):
        return (int(shape),)
    if not isinstance(shape, tuple):
        raise InputError("`shape` must be an int or a tuple of ints or None.")
    return tuple(int(s) for s in shape)


def _take(a: F64, indexer: Any, empty: str) -> F64:
    """Items of a stack (…, k) or (…, 4, 4) picked by a scipy indexer, contiguous; `empty` is scipy's IndexError
    message for an integer array indexing an empty stack."""
    if isinstance(indexer, np.ndarray) and indexer.dtype.kind in "iu" and a.shape[0] == 0:
        raise IndexError(empty)
    if indexer is Ellipsis or (isinstance(indexer, tuple) and Ellipsis in indexer):
        return np.ascontiguousarray(a[indexer])
    return np.ascontiguousarray(a[indexer, ...])


def _exponent(n: Any) -> float:
    """A power's exponent as scipy takes it: a number, a 0-d array or an array of one item."""
    if isinstance(n, np.ndarray):
        if n.shape == (1,):
            n = n[0]
        elif n.ndim != 0:
            raise InputError("Array exponent must be a scalar")
    return float(n)


def _canonical(q: F64) -> F64:
    x, y, z, w = (q[..., i] for i in range(4))
    flip = (w < 0) | ((w == 0) & ((x < 0) | ((x == 0) & ((y < 0) | ((y == 0) & (z < 0))))))
    return np.where(flip[..., None], -q, q)


class Rotation:
    """Rotations in 3 dimensions, with scipy's interface (``scipy.spatial.transform.Rotation``, scipy 1.17).

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation
    >>> r = Rotation.from_euler("ZYX", [90, 0, 0], degrees=True)
    >>> np.round(r.apply([1.0, 0.0, 0.0]), 12)
    array([0., 1., 0.])
    >>> r.as_quat()                          # scipy's order: scalar last
    array([0.        , 0.        , 0.70710678, 0.70710678])
    """

    __slots__ = ("_quat",)
    _quat: F64

    def __init__(self, quat: Any, normalize: bool = True, copy: bool = True, scalar_first: bool = False) -> None:
        if scalar_first:
            quat = np.roll(f64(quat), -1, axis=-1)
        if normalize:
            # converts, checks the (..., 4) shape and normalizes in one native call
            self._quat = _k.normalize_quat(quat)
            return
        q = f64(quat)
        if q.ndim == 0 or q.shape[-1] != 4:
            raise InputError(f"Expected `quat` to have shape (..., 4), got {q.shape}.")
        if copy or not (q.flags.c_contiguous and q.flags.aligned):
            q = np.array(q, dtype=np.float64, order="C", copy=True)
        self._quat = q

    @classmethod
    def _raw(cls, quat: F64) -> Rotation:
        r = _new(cls)
        r._quat = quat
        return r

    # ------------------------------------------------------------------ construction
    @staticmethod
    def from_quat(quat: Any, *, scalar_first: bool = False) -> Rotation:
        """From quaternions (..., 4), scalar last (x, y, z, w) unless ``scalar_first``; each is normalized, and a zero one raises :class:`quatdyn.InputError` naming its index.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> r = Rotation.from_quat([0.0, 0.0, 1.0, 1.0])           # normalized: 90° about z
        >>> np.round(r.as_rotvec(degrees=True), 12)
        array([ 0.,  0., 90.])
        >>> Rotation.from_quat([1.0, 0.0, 0.0, 0.0], scalar_first=True).magnitude()
        np.float64(0.0)
        """
        if scalar_first:
            return Rotation(quat, normalize=True, scalar_first=True)
        r = _new(Rotation)
        r._quat = _k.normalize_quat(quat)
        return r

    @staticmethod
    def from_matrix(matrix: Any, *, assume_valid: bool = False) -> Rotation:
        """From (..., 3, 3) rotation matrices; a matrix that is not orthogonal is projected onto the nearest rotation (the polar factor), a reflection is refused.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> r = Rotation.from_matrix([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
        >>> np.round(r.as_euler("zyx", degrees=True), 12)
        array([90.,  0., -0.])
        """
        return Rotation._raw(_k.from_matrix(matrix, bool(assume_valid)))

    @staticmethod
    def from_rotvec(rotvec: Any, degrees: bool = False) -> Rotation:
        """From rotation vectors (..., 3): axis times angle, in radians unless ``degrees``.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> np.round(Rotation.from_rotvec([0.0, 0.0, 90.0], degrees=True).apply([1.0, 0.0, 0.0]), 12)
        array([0., 1., 0.])
        """
        return Rotation._raw(_k.from_rotvec(rotvec, _DEG if degrees else 1.0))

    @staticmethod
    def from_mrp(mrp: Any) -> Rotation:
        """From modified Rodrigues parameters (..., 3): axis times tan(angle/4).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> np.round(Rotation.from_mrp([0.0, 0.0, 1.0]).as_rotvec(degrees=True), 12)   # tan(180°/4) = 1
        array([  0.,   0., 180.])
        """
        return Rotation._raw(_k.from_mrp(mrp))

    @staticmethod
    def from_euler(seq: str, angles: Any, degrees: bool = False) -> Rotation:
        """From Euler angles: ``seq`` of up to three axes, upper case for intrinsic (about the rotating axes: "ZYX" is seed 001's yaw-pitch-roll), lower case for extrinsic (about fixed axes); radians unless ``degrees``.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> yaw_pitch_roll = Rotation.from_euler("ZYX", [30.0, 20.0, 10.0], degrees=True)
        >>> np.round(yaw_pitch_roll.as_euler("xyz", degrees=True), 12)               # the same as extrinsic x-y-z
        array([10., 20., 30.])
        """
        axes_t, intrinsic = _parse_seq(seq, exact3=False)
        if len(axes_t) == 3:
            try:
                return Rotation._raw(_k.from_euler(seq, angles, _DEG if degrees else 1.0))
            except InputError:
                a = f64(angles)
                if a.ndim == 0 or a.shape[-1] != 3:
                    raise InputError("Expected last dimension of `angles` to match number of sequence axes "
                                     f"specified, got {a.shape[-1] if a.ndim else 1}.") from None
                raise
        axes = list(axes_t)
        a = f64(angles)
        if a.ndim == 0:
            a = a.reshape(1)
        if a.shape[-1] != len(axes):
            raise InputError(
                "Expected last dimension of `angles` to match number of sequence axes specified, "
                f"got {a.shape[-1]}."
            )
        # one or two axes: pad with zero angles about axes that keep consecutive axes different
        while len(axes) < 3:
            axes.append(next(c for c in range(3) if c != axes[-1]))
        a = np.concatenate([a, np.zeros(a.shape[:-1] + (3 - a.shape[-1],))], axis=-1)
        padded = "".join("xyz"[c] for c in axes)
        return Rotation._raw(_k.from_euler(padded.upper() if intrinsic else padded, a, _DEG if degrees else 1.0))

    @staticmethod
    def from_davenport(axes: Any, order: str, angles: Any, degrees: bool = False) -> Rotation:
        """From Davenport angles: rotations about three arbitrary unit axes ``axes`` (3, 3), each perpendicular to the next, in ``order`` "extrinsic" or "intrinsic".

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> r = Rotation.from_davenport(np.eye(3)[[2, 1, 0]], "intrinsic", [30.0, 20.0, 10.0], degrees=True)
        >>> np.round(r.as_euler("ZYX", degrees=True), 12)                           # z-y-x axes: the Euler sequence
        array([30., 20., 10.])
        """
        intrinsic = _order(order)
        ax = f64(axes)
        if ax.shape[-1] != 3:
            raise InputError("Axes must be vectors of length 3.")
        ax = np.atleast_2d(ax)
        n_axes = ax.shape[-2]
        if not 1 <= n_axes <= 3:
            raise InputError(f"Expected up to 3 axes, got {n_axes}")
        norms = np.linalg.norm(ax, axis=-1, keepdims=True)
        if np.any(norms == 0) or not np.all(np.isfinite(ax)):
            raise InputError("Axes must be finite, non-zero vectors.")
        ax = ax / norms
        for i in range(n_axes - 1):
            if np.any(np.abs(np.sum(ax[..., i, :] * ax[..., i + 1, :], axis=-1)) > 1e-7):
                raise InputError("Consecutive axes must be orthogonal.")
        a = np.atleast_1d(f64(angles))
        if degrees:
            a = a * _DEG
        try:
            np.broadcast_shapes(ax.shape[:-1], a.shape)
            ok = ax.shape[-2] == a.shape[-1]
        except ValueError:
            ok = False
        if not ok:
            raise InputError(f"Expected `angles` to match number of axes, got {a.shape} angles and {ax.shape} axes.")
        q = np.zeros(a.shape[:-1] + (4,))
        q[..., 3] = 1.0
        for i in range(n_axes):
            qi = _k.from_rotvec(a[..., i, None] * ax[..., i, :], 1.0)
            q = _compose(q, qi) if intrinsic else _compose(qi, q)
        return Rotation._raw(np.ascontiguousarray(q))

    @staticmethod
    def identity(num: int | None = None, *, shape: int | tuple[int, ...] | None = None) -> Rotation:
        """The identity rotation: one (``num`` and ``shape`` None), ``num`` of them, or an array of ``shape``.

        Examples
        --------
        >>> from quatdyn import Rotation
        >>> Rotation.identity().as_quat(), Rotation.identity(3).shape
        (array([0., 0., 0., 1.]), (3,))
        """
        if num is not None and shape is not None:
            raise InputError("Only one of `num` or `shape` can be specified.")
        shp = _shape(num, shape)
        q = np.zeros(shp + (4,))
        q[..., 3] = 1.0
        return Rotation._raw(q)

    @staticmethod
    def random(
        num: int | None = None,
        rng: Any = None,
        *,
        shape: int | tuple[int, ...] | None = None,
        random_state: Any = None,
    ) -> Rotation:
        """Uniform random rotations: normalized 4-d standard normal samples, as scipy draws them, so the same
        generator state gives the same rotations.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> r = Rotation.random(1000, rng=1)
        >>> r.shape, bool(abs(r.magnitude().mean() - (np.pi / 2 + 2 / np.pi)) < 0.05)   # uniform: E[angle] = π/2 + 2/π
        ((1000,), True)
        """
        if num is not None and shape is not None:
            raise InputError("Only one of `num` or `shape` can be specified.")
        if random_state is not None:
            if rng is not None:
                raise InputError("Use only one of `rng` and `random_state`.")
            gen: Any = (
                random_state
                if isinstance(random_state, (np.random.RandomState, np.random.Generator))
                else np.random.RandomState(random_state)
            )
        else:
            gen = np.random.default_rng(rng)
        shp = _shape(num, shape)
        return Rotation(gen.normal(size=shp + (4,)), normalize=True, copy=False)

    @staticmethod
    def concatenate(rotations: Rotation | Iterable[Rotation]) -> Rotation:
        """One stack of rotations from several single or stacked ones, in order.

        Examples
        --------
        >>> from quatdyn import Rotation
        >>> both = Rotation.concatenate([Rotation.identity(), Rotation.from_rotvec([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])])
        >>> both.shape, both.magnitude()
        ((3,), array([0., 1., 1.]))
        """
        if isinstance(rotations, Rotation):
            return Rotation(rotations.as_quat(), normalize=False, copy=True)
        rots = list(rotations)
        if not all(isinstance(x, Rotation) for x in rots):
            raise TypeError("input must contain Rotation objects only")
        return Rotation._raw(np.ascontiguousarray(np.concatenate([np.atleast_2d(x._quat) for x in rots])))

    @staticmethod
    def align_vectors(
        a: Any, b: Any, weights: Any = None, return_sensitivity: bool = False
    ) -> tuple[Rotation, float] | tuple[Rotation, float, F64]:
        """Rotation C minimizing Σ wᵢ ‖aᵢ − C bᵢ‖² (Wahba's problem; SVD per Markley 1988).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> truth = Rotation.from_euler("zyx", [40.0, 10.0, -5.0], degrees=True)
        >>> b = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        >>> r, rssd = Rotation.align_vectors(truth.apply(b), b)     # C maps b onto a
        >>> np.round(r.as_euler("zyx", degrees=True), 9), round(float(rssd), 12)
        (array([40., 10., -5.]), 0.0)
        """
        a0, b0 = f64(a), f64(b)
        a2, b2 = np.atleast_2d(a0), np.atleast_2d(b0)
        if a2.shape[-1] != 3:
            raise InputError(f"Expected input `a` to have shape (3,) or (N, 3), got {a0.shape}")
        if b2.shape[-1] != 3:
            raise InputError(f"Expected input `b` to have shape (3,) or (N, 3), got {b0.shape}")
        if a2.shape != b2.shape:
            raise InputError(
                f"Expected inputs `a` and `b` to have same shapes, got {a0.shape} and {b0.shape} respectively."
            )
        if a2.ndim > 2:
            raise InputError(
                f"Expected inputs `a` and `b` to have shape (3,) or (N, 3), got {a0.shape} and {b0.shape} "
                "respectively."
            )
        n = a2.shape[0]
        if weights is not None:
            w_in = f64(weights)
            if w_in.ndim != 1:
                raise InputError(f"Expected `weights` to be 1 dimensional, got shape {w_in.shape}.")
            if n > 1 and w_in.shape[0] != n:
                raise InputError(
                    "Expected `weights` to have number of values equal to number of input vectors, "
                    f"got {w_in.shape[0]} values and {n} vectors."
                )
        # B = Σ w a bᵀ = 0 (zero vectors): every rotation is as good; the kernel returns the identity, as scipy
        if weights is None and n > 1 and not return_sensitivity:
            # the common case in one native call (it rejects NaN/inf vectors itself)
            q, rssd = _k.align_vectors(a2, b2, np.ones(n))
            return Rotation._raw(q), np.float64(rssd)
        if weights is None:
            w = np.ones(n)
        else:
            w = w_in
            if np.any(w < 0):
                raise InputError("`weights` may not contain negative values")
            if np.any(np.isnan(w)):
                raise InputError("`weights` may not contain NaN")
        w_user = w
        inf = np.isinf(w) if n > 1 else np.array([True])
        if inf.sum() > 1:
            raise InputError("Only one infinite weight is allowed")
        if inf.sum() == 1 and return_sensitivity:
            raise InputError("Cannot return sensitivity matrix with an infinite weight or one vector pair")
        if inf.any():
            k = int(np.argmax(inf))
            if np.linalg.norm(a2[k]) == 0 or np.linalg.norm(b2[k]) == 0:
                raise InputError("Cannot align zero length primary vectors")
            w = w.copy()
            w[k] = np.inf
        if not (np.all(np.isfinite(a2)) and np.all(np.isfinite(b2))):
            raise InputError("`a` and `b` must be finite")
        q, rssd = _k.align_vectors(a2, b2, w[:n] if w.shape[0] >= n else np.repeat(w, n))
        rot = Rotation._raw(q)
        if n == 1 and np.isfinite(w_user[0]):
            # scipy's rssd: a lone pair counts with its own finite weight (infinite weights count as 0)
            rssd = math.sqrt(w_user[0] * float(np.sum((a2[0] - rot.apply(b2[0])) ** 2)))
        if not return_sensitivity:
            return rot, np.float64(rssd)
        # Markley & Crassidis (2014), Fundamentals of Spacecraft Attitude Determination and Control, eq. 5.68:
        # covariance of the attitude error ∝ (κ I + B Bᵀ)/ζ with the SVD of the attitude profile matrix B
        bm = (w[:, None] * a2).T @ b2
        u, s, vh = np.linalg.svd(bm)
        if np.linalg.det(u @ vh) < 0:
            s[-1] = -s[-1]
        zeta = (s[0] + s[1]) * (s[1] + s[2]) * (s[2] + s[0])
        kappa = s[0] * s[1] + s[1] * s[2] + s[2] * s[0]
        sens = np.mean(w) / zeta * (kappa * np.eye(3) + bm @ bm.T)
        return rot, np.float64(rssd), sens

    @classmethod
    def create_group(cls, group: str, axis: str = "Z") -> Rotation:
        """The rotations of a finite symmetry group: "I" (icosahedral, 60), "O" (octahedral, 24), "T" (tetrahedral, 12), "Dn" (dihedral, 2n) or "Cn" (cyclic, n) with its main axis along ``axis``.

        Examples
        --------
        >>> from quatdyn import Rotation
        >>> len(Rotation.create_group("O")), len(Rotation.create_group("D3"))
        (24, 6)
        """
        from quatdyn.transform.groups import create_group

        return Rotation._raw(create_group(group, axis))

    @staticmethod
    def from_scipy(rotation: Any) -> Rotation:
        """From a ``scipy.spatial.transform.Rotation`` (scipy need not be installed otherwise).

        Examples
        --------
        >>> from scipy.spatial.transform import Rotation as ScipyRotation
        >>> from quatdyn import Rotation
        >>> Rotation.from_scipy(ScipyRotation.from_quat([0.0, 0.0, 1.0, 1.0])).as_quat()
        array([0.        , 0.        , 0.70710678, 0.70710678])
        """
        q = np.asarray(rotation.as_quat(), dtype=np.float64)
        return Rotation(q, normalize=False, copy=True)

    def to_scipy(self) -> Any:
        """As a ``scipy.spatial.transform.Rotation`` (requires scipy).

        Examples
        --------
        >>> from quatdyn import Rotation
        >>> r = Rotation.from_quat([0.0, 0.0, 1.0, 1.0]).to_scipy()
        >>> type(r).__module__.startswith("scipy"), r.as_quat()
        (True, array([0.        , 0.        , 0.70710678, 0.70710678]))
        """
        with needs(None, "Rotation.to_scipy"):
            from scipy.spatial.transform import Rotation as ScipyRotation  # type: ignore[import-untyped]

        return ScipyRotation.from_quat(self._quat)

    # ------------------------------------------------------------------ representations
    def as_quat(self, canonical: bool = False, *, scalar_first: bool = False) -> F64:
        """The unit quaternions (..., 4), scalar last (x, y, z, w) unless ``scalar_first``; ``canonical`` picks the one of ±q with w ≥ 0.

        Examples
        --------
        >>> from quatdyn import Rotation
        >>> r = Rotation.from_quat([0.0, 0.0, -1.0, -1.0])
        >>> r.as_quat(), r.as_quat(canonical=True, scalar_first=True)
        (array([ 0.        ,  0.        , -0.70710678, -0.70710678]), array([ 0.70710678, -0.        , -0.        ,  0.70710678]))
        """
        if not (canonical or scalar_first):  # the common call: one copy, nothing else
            return self._quat.copy()
        q = _canonical(self._quat) if canonical else self._quat.copy()
        if scalar_first:
            q = np.roll(q, 1, axis=-1)
        return q

    def as_matrix(self) -> F64:
        """The rotation matrices (..., 3, 3): ``r.as_matrix() @ v == r.apply(v)``.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> np.round(Rotation.from_euler("z", 90, degrees=True).as_matrix(), 12)
        array([[ 0., -1.,  0.],
               [ 1.,  0.,  0.],
               [ 0.,  0.,  1.]])
        """
        return _k.as_matrix(self._quat)

    def as_rotvec(self, degrees: bool = False) -> F64:
        """The rotation vectors (..., 3), angle in [0, π] (radians unless ``degrees``) times the axis.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> np.round(Rotation.from_euler("x", 270, degrees=True).as_rotvec(degrees=True), 12)   # the short way
        array([-90.,  -0.,  -0.])
        """
        return _k.as_rotvec(self._quat, 1.0 / _DEG if degrees else 1.0)

    def as_mrp(self) -> F64:
        """The modified Rodrigues parameters (..., 3), of norm ≤ 1 (the shadow set is used past 180°).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> np.round(Rotation.from_rotvec([0.0, 0.0, np.pi / 2]).as_mrp(), 12)   # tan(90°/4) ẑ
        array([0.        , 0.        , 0.41421356])
        """
        return _k.as_mrp(self._quat)

    def as_euler(self, seq: str, degrees: bool = False, *, suppress_warnings: bool = False) -> F64:
        """The Euler angles of ``seq`` (see :meth:`from_euler`), radians unless ``degrees``. At gimbal lock (the middle angle at 0 or ±90°, by sequence) the third angle is set to zero with a UserWarning, as scipy does, unless ``suppress_warnings``.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> r = Rotation.from_euler("ZYX", [30.0, 20.0, 10.0], degrees=True)
        >>> np.round(r.as_euler("ZYX", degrees=True), 12)
        array([30., 20., 10.])
        >>> np.round(r.as_euler("ZXZ", degrees=True), 6)                   # seed 001's orbital 3-1-3
        array([ 92.72683 ,  22.268744, -64.49445 ])
        """
        try:
            angles, locked = _k.as_euler(self._quat, seq, 1.0 / _DEG if degrees else 1.0)
        except (InputError, TypeError):
            _parse_seq(seq, exact3=True)  # scipy's messages for a bad sequence
            raise
        if locked and not suppress_warnings:
            warnings.warn(_LOCK_MSG, UserWarning, stacklevel=2)
        return angles

    def as_davenport(
        self, axes: Any, order: str, degrees: bool = False, *, suppress_warnings: bool = False
    ) -> F64:
        """The Davenport angles about the three unit axes ``axes`` (each perpendicular to the next) in ``order`` "extrinsic" or "intrinsic".

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> r = Rotation.from_euler("ZYX", [30.0, 20.0, 10.0], degrees=True)
        >>> np.round(r.as_davenport(np.eye(3)[[2, 1, 0]], "intrinsic", degrees=True), 12)
        array([30., 20., 10.])
        """
        intrinsic = _order(order)
        ax = f64(axes)
        if ax.ndim < 2 or ax.shape[-2] != 3:
            raise InputError(f"Expected 3 axes, got {ax.shape}.")
        if ax.shape[-1] != 3:
            raise InputError("Axes must be vectors of length 3.")
        scale = 1.0 / _DEG if degrees else 1.0
        if ax.shape != (3, 3):
            # a set of axes per rotation (broadcast): one kernel call per set
            shape = self._quat.shape[:-1]
            try:
                shape = np.broadcast_shapes(shape, ax.shape[:-2])
            except ValueError:
                raise InputError(f"Expected `axes` of shape (..., 3, 3) broadcastable to the rotations' "
                                 f"{shape}, got {ax.shape}.") from None
            q = np.broadcast_to(self._quat, shape + (4,))
            axs = np.broadcast_to(ax, shape + (3, 3))
            angles = np.empty(shape + (3,))
            locked = False
            for i in np.ndindex(*shape):
                a, lk = _k.as_davenport(np.ascontiguousarray(q[i]), np.ascontiguousarray(axs[i]), intrinsic, scale)
                angles[i] = a
                locked = locked or bool(lk)
        else:
            angles, lk = _k.as_davenport(self._quat, ax, intrinsic, scale)
            locked = bool(lk)
        if locked and not suppress_warnings:
            warnings.warn(_LOCK_MSG, UserWarning, stacklevel=2)
        return angles

    # ------------------------------------------------------------------ algebra
    def apply(self, vectors: Any, inverse: bool = False) -> F64:
        """The rotated vectors R v (or Rᵀ v with ``inverse``), one rotation or vector broadcast against many.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> r = Rotation.from_euler("z", 90, degrees=True)
        >>> np.round(r.apply([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]), 12)
        array([[ 0.,  1.,  0.],
               [-1.,  0.,  0.]])
        >>> np.round(r.apply([0.0, 1.0, 0.0], inverse=True), 12)
        array([1., 0., 0.])
        """
        q = self._quat
        if type(vectors) is np.ndarray and vectors.dtype is _F64_DTYPE:
            # the kernel checks the shapes and pairs them where numpy's broadcast is one to one or one-to-all; its
            # error falls through to the checks below, for scipy's message or the general broadcast
            try:
                return _k.apply(q, vectors, inverse)
            except InputError:
                pass
        v = vectors if type(vectors) is np.ndarray else f64(vectors)
        if v.ndim == 0 or v.shape[-1] != 3:
            raise InputError(f"Expected input of shape (..., 3), got {v.shape}.")
        if q.ndim == 1 or v.ndim == 1 or q.shape[:-1] == v.shape[:-1]:
            return _k.apply(q, v, inverse)
        q, v, shape = _broadcast(q, v, "Cannot broadcast {sa} rotations to {sb} vectors.")
        out = _k.apply(q, v, bool(inverse))
        return out if shape is None else out.reshape(shape + (3,))

    def __mul__(self, other: Rotation) -> Rotation:
        if not isinstance(other, Rotation):
            return NotImplemented
        a, b = self._quat, other._quat
        r = _new(Rotation)
        if a.ndim == 1 or b.ndim == 1 or a.shape == b.shape:
            r._quat = _k.compose(a, b)
        else:
            r._quat = _compose(a, b)
        return r

    def __pow__(self, n: Any, modulus: None = None) -> Rotation:
        if modulus is not None:
            raise NotImplementedError("modulus not supported")
        n = _exponent(n)
        if n == 0:
            return Rotation.identity(shape=self.shape)
        if n == -1:
            return self.inv()
        if n == 1:
            return Rotation._raw(self._quat.copy())
        return Rotation._raw(_k.from_rotvec(_k.as_rotvec(self._quat, n), 1.0))

    def inv(self) -> Rotation:
        """The inverse rotations.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> r = Rotation.from_euler("xyz", [10.0, 20.0, 30.0], degrees=True)
        >>> np.round((r * r.inv()).magnitude(), 12)
        np.float64(0.0)
        """
        r = _new(Rotation)  # as _raw, without its call
        r._quat = _k.inv(self._quat)
        return r

    def magnitude(self) -> Any:
        """The rotation angles in [0, π] (rad).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> round(float(np.degrees(Rotation.from_euler("x", 270, degrees=True).magnitude())), 9)
        90.0
        """
        m = _k.magnitude(self._quat)
        return m[()] if m.ndim == 0 else m

    def approx_equal(self, other: Rotation, atol: float | None = None, degrees: bool = False) -> Any:
        """Whether the rotations differ by less than ``atol`` (rad unless ``degrees``; 1e-8 rad by default), element-wise; q and −q are equal.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> a = Rotation.from_quat([0.0, 0.0, 1.0, 1.0])
        >>> bool(a.approx_equal(Rotation.from_quat([0.0, 0.0, -1.0, -1.0]))), bool(a.approx_equal(Rotation.identity()))
        (True, False)
        """
        if atol is None:
            if degrees:
                warnings.warn(
                    "atol must be set to use the degrees flag, defaulting to 1e-8 radians.", UserWarning, stacklevel=2
                )
            atol = 1e-8
        elif degrees:
            atol = atol * _DEG
        sa, sb = self._quat.shape[:-1], other._quat.shape[:-1]
        try:
            np.broadcast_shapes(sa, sb)
        except ValueError:
            raise InputError(f"Expected broadcastable shapes in both rotations, got {sa} and {sb}.") from None
        d = _compose(other._quat, _k.inv(self._quat))
        out = _k.magnitude(d) < atol
        return out[()] if out.ndim == 0 else out

    def mean(self, weights: Any = None, axis: None | int | tuple[int, ...] = None) -> Rotation:
        """Weighted mean rotation (Markley et al. 2007): the dominant eigenvector of Σ wᵢ qᵢ qᵢᵀ.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> r = Rotation.from_euler("z", [[-10.0], [10.0], [30.0]], degrees=True)
        >>> np.round(r.mean().as_euler("zyx", degrees=True), 9)
        array([10.,  0.,  0.])
        """
        if weights is None and axis is None:
            if self._quat.size == 0:
                raise InputError("Mean of an empty rotation set is undefined.")
            return Rotation._raw(_k.mean(self._quat.reshape(-1, 4)))
        q = np.atleast_2d(self._quat)
        if q.shape[0] == 0 or q.size == 0:
            raise InputError("Mean of an empty rotation set is undefined.")
        nd = q.ndim - 1
        if weights is not None:
            w = f64(weights)
            if np.any(w < 0):
                raise InputError("`weights` must be non-negative.")
            try:
                w = np.broadcast_to(w, q.shape[:-1])
            except ValueError:
                raise InputError(
                    "Expected `weights` to be broadcastable to rotation shape, got shape "
                    f"{w.shape} for {q.shape[:-1]} rotations."
                ) from None
        else:
            w = None
        if axis is None:
            if w is not None and not np.any(w > 0):
                raise ZeroWeightsError("`weights` sum to zero, can't be normalized.")
            m = _k.mean(q.reshape(-1, 4), None if w is None else w.reshape(-1))
            return Rotation._raw(m)
        axes = (axis,) if isinstance(axis, (int, np.integer)) else axis
        if not isinstance(axes, tuple):
            raise InputError("`axis` must be None, int, or tuple of ints.")
        if axes and (min(axes) < -nd or max(axes) > nd - 1):
            raise InputError(f"axis {axis} is out of bounds for rotation with shape {q.shape[:-1]}.")
        axes = tuple(sorted({int(a) % nd for a in axes}))
        keep = tuple(i for i in range(nd) if i not in axes)
        if w is not None and np.any(w.sum(axis=axes) == 0):
            # a zero weight sum leaves Σ wᵢ qᵢ qᵢᵀ = 0, whose "dominant" eigenvector is arbitrary
            raise ZeroWeightsError("`weights` sum to zero over the averaged axes, can't be normalized.")
        wq = q if w is None else q * w[..., None]
        k = np.einsum("...i,...j->...ij", wq, q)
        k = np.moveaxis(k, keep + axes, tuple(range(nd)))
        k = k.reshape(k.shape[: len(keep)] + (-1, 4, 4)).mean(axis=-3)
        _, v = np.linalg.eigh(k)
        return Rotation._raw(np.ascontiguousarray(v[..., -1]))

    def reduce(
        self, left: Rotation | None = None, right: Rotation | None = None, return_indices: bool = False
    ) -> Rotation | tuple[Rotation, Any, Any]:
        """Reduce to the smallest-magnitude rotation l ⊗ p ⊗ r over l in ``left``, r in ``right``.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> quarter_turns = Rotation.create_group("C4")                  # symmetry about z
        >>> r = Rotation.from_euler("z", 100, degrees=True).reduce(left=quarter_turns)
        >>> np.round(np.degrees(r.magnitude()), 9)
        np.float64(10.0)
        """
        if left is None and right is None:
            reduced: Rotation = Rotation._raw(self._quat.copy())
            return (reduced, None, None) if return_indices else reduced
        p = np.atleast_2d(self._quat).reshape(-1, 4)
        lq = np.atleast_2d(left._quat).reshape(-1, 4) if left is not None else np.array([[0.0, 0.0, 0.0, 1.0]])
        rq = np.atleast_2d(right._quat).reshape(-1, 4) if right is not None else np.array([[0.0, 0.0, 0.0, 1.0]])
        # scalar part of l ⊗ p ⊗ r for every (l, p, r): the larger |w|, the smaller the rotation
        lp = _k.compose(np.repeat(lq, len(p), axis=0), np.tile(p, (len(lq), 1))).reshape(len(lq), len(p), 4)
        w = np.abs(lp[..., 3, None] * rq[None, None, :, 3] - np.einsum("lpi,ri->lpr", lp[..., :3], rq[:, :3]))
        best = w.transpose(1, 0, 2).reshape(len(p), -1).argmax(axis=1)
        li, ri = best // len(rq), best % len(rq)
        out = _k.compose(lp[li, np.arange(len(p))], rq[ri])
        shape = self._quat.shape[:-1]
        reduced = Rotation._raw(np.ascontiguousarray(out.reshape(shape + (4,))))
        if not return_indices:
            return reduced
        return reduced, (li if left is not None else None), (ri if right is not None else None)

    # ------------------------------------------------------------------ container protocol
    @property
    def single(self) -> bool:
        """Whether this is one rotation rather than an array of them."""
        return self._quat.ndim == 1

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape: ``()`` for one rotation."""
        return tuple(self._quat.shape[:-1])

    def __len__(self) -> int:
        if self.single:
            raise TypeError("Single rotation has no len().")
        return int(self._quat.shape[0])

    def __bool__(self) -> bool:
        return True

    def __getitem__(self, indexer: Any) -> Rotation:
        if self.single:
            raise TypeError("Single rotation is not subscriptable.")
        return Rotation._raw(_take(self._quat, indexer, "cannot do a non-empty take from an empty axes."))

    def __setitem__(self, indexer: Any, value: Rotation) -> None:
        if self.single:
            raise TypeError("Single rotation is not subscriptable.")
        if not isinstance(value, Rotation):
            raise TypeError("value must be a Rotation object")
        q = self._quat.copy()
        q[indexer, ...] = value._quat
        self._quat = q

    def __iter__(self) -> Iterator[Rotation]:
        if self.single:
            raise TypeError("Single rotation is not iterable.")
        for i in range(self._quat.shape[0]):
            yield Rotation._raw(self._quat[i])

    def __getstate__(self) -> tuple[F64, bool]:
        return (self._quat, self.single)

    def __setstate__(self, state: tuple[Any, bool]) -> None:
        quat, single = state
        q = np.array(quat, dtype=np.float64, order="C", copy=True)
        if single and q.ndim == 2 and q.shape[0] == 1:
            q = q[0]
        self._quat = np.ascontiguousarray(q)

    def __repr__(self) -> str:
        m = f"{self.as_matrix()!r}".splitlines()
        m[1:] = [" " * 21 + line for line in m[1:]]
        return "Rotation.from_matrix(" + "\n".join(m) + ")"
