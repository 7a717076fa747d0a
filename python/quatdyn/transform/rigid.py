"""A drop-in for ``scipy.spatial.transform.RigidTransform`` (scipy 1.17) and the dual-quaternion algebra, on
quatdyn's native kernels (``quatdyn_rot::RigidTransform`` in Rust).

Conventions are scipy's (CONVENTIONS.md): a transform ``tf_A_B`` maps points of frame B to frame A,
``p_A = tf_A_B.apply(p_B) = R p_B + t``; ``tf_A_B * tf_B_C`` applies the right factor first; stored as
(..., 4, 4) homogeneous matrices; exponential coordinates are ``[rotation vector, translation part]``; dual
quaternions are ``[real, dual]`` with each part scalar-last unless ``scalar_first=True``. ``DualQuaternion``
is scalar first, (w, x, y, z) per part, like ``Quaternion``.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import F64, f64
from quatdyn.transform.rotation import Rotation, _broadcast, _exponent, _take
from quatdyn.errors import InputError

_new = object.__new__
_EYE4 = np.eye(4)
_F64_DTYPE = np.dtype(np.float64)


def _flat(m: F64) -> F64:
    return m.reshape(m.shape[:-2] + (16,))


def _square(m: F64) -> F64:
    return m.reshape(m.shape[:-1] + (4, 4))


def _as_rotation(rotation: Any) -> Rotation:
    """A quatdyn ``Rotation`` from quatdyn's or scipy's."""
    if isinstance(rotation, Rotation):
        return rotation
    if type(rotation).__name__ == "Rotation" and hasattr(rotation, "as_quat"):
        return Rotation.from_scipy(rotation)
    raise TypeError(f"Expected `rotation` to be a `Rotation` instance, got {type(rotation)}.")


def _check_last_row(m: F64) -> None:
    ok = np.all(m[..., 3, :] == np.array([0.0, 0.0, 0.0, 1.0]), axis=-1)
    if not np.all(ok):
        idx: tuple[int, ...] = () if ok.shape == () else tuple(int(i[0]) for i in np.nonzero(~ok))
        row = m[idx][3] if idx else m[3]
        raise InputError(f"Expected last row of transformation matrix {idx} to be exactly [0, 0, 0, 1], got {row}")


class RigidTransform:
    """Rigid transforms (rotation and translation) in 3 dimensions, with scipy's interface
    (``scipy.spatial.transform.RigidTransform``, scipy 1.17).

    >>> import numpy as np
    >>> from quatdyn import RigidTransform, Rotation
    >>> tf = RigidTransform.from_components([1.0, 0.0, 0.0], Rotation.from_euler("z", 90, degrees=True))
    >>> np.round(tf.apply([1.0, 0.0, 0.0]), 12)  # rotate, then translate
    array([1., 1., 0.])
    """

    __slots__ = ("_matrix",)
    _matrix: F64

    def __init__(self, matrix: Any, normalize: bool = True, copy: bool = True) -> None:
        m = matrix if type(matrix) is np.ndarray and matrix.dtype == np.float64 else f64(matrix, "matrix")
        if m.ndim < 2 or m.shape[-2:] != (4, 4):
            raise InputError(f"Expected `matrix` to have shape (..., 4, 4), got {m.shape}.")
        if not normalize and not copy and m.flags.c_contiguous and m.flags.aligned:
            _check_last_row(m)
            self._matrix = m
            return
        try:
            # checks the last rows and orthonormalizes in one native pass, into a new array
            self._matrix = _square(_k.rt_from_matrix(_flat(np.ascontiguousarray(m)), bool(normalize)))
        except InputError:
            _check_last_row(m)  # scipy's message, naming the first offending matrix and its row
            raise

    @classmethod
    def _raw(cls, matrix: F64) -> RigidTransform:
        tf = _new(cls)
        tf._matrix = matrix
        return tf

    # ------------------------------------------------------------------ construction
    @staticmethod
    def from_matrix(matrix: Any) -> RigidTransform:
        """From (..., 4, 4) homogeneous matrices; the rotation block is orthonormalized, the last row must be
        exactly [0, 0, 0, 1].

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import RigidTransform
        >>> m = np.eye(4)
        >>> m[:3, 3] = [1.0, 2.0, 3.0]
        >>> RigidTransform.from_matrix(m).translation
        array([1., 2., 3.])
        """
        return RigidTransform(matrix, normalize=True, copy=True)

    @staticmethod
    def from_rotation(rotation: Any) -> RigidTransform:
        """A pure rotation (zero translation) from a :class:`quatdyn.Rotation` (or scipy's).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import RigidTransform, Rotation
        >>> tf = RigidTransform.from_rotation(Rotation.from_euler("z", 90, degrees=True))
        >>> np.round(tf.apply([1.0, 0.0, 0.0]), 12)
        array([0., 1., 0.])
        """
        r = _as_rotation(rotation)
        rot = r.as_matrix()
        m = np.zeros(rot.shape[:-2] + (4, 4))
        m[..., :3, :3] = rot
        m[..., 3, 3] = 1.0
        return RigidTransform._raw(m)

    @staticmethod
    def from_translation(translation: Any) -> RigidTransform:
        """A pure translation (..., 3): x ↦ x + t.

        Examples
        --------
        >>> from quatdyn import RigidTransform
        >>> RigidTransform.from_translation([1.0, 2.0, 3.0]).apply([1.0, 1.0, 1.0])
        array([2., 3., 4.])
        """
        t = f64(translation, "translation")
        if t.ndim == 0 or t.shape[-1] != 3:
            raise InputError(f"Expected `translation` to have shape (..., 3), got {t.shape}.")
        m = np.zeros(t.shape[:-1] + (4, 4))
        m[...] = _EYE4
        m[..., :3, 3] = t
        return RigidTransform._raw(m)

    @staticmethod
    def from_components(translation: Any, rotation: Any) -> RigidTransform:
        """Rotate, then translate: x ↦ R x + t.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import RigidTransform, Rotation
        >>> tf = RigidTransform.from_components([1.0, 2.0, 3.0], Rotation.from_euler("z", 90, degrees=True))
        >>> np.round(tf.apply([1.0, 0.0, 0.0]), 12)            # R x̂ = ŷ, then + t
        array([1., 3., 3.])
        """
        t = f64(translation, "translation")
        if t.ndim == 0 or t.shape[-1] != 3:
            raise InputError(f"Expected `translation` to have shape (..., 3), got {t.shape}.")
        rot = _as_rotation(rotation).as_matrix()
        st, sr = t.shape[:-1], rot.shape[:-2]
        if st == sr:
            shape = st
        else:
            try:
                shape = np.broadcast_shapes(st, sr)
            except ValueError:
                raise InputError(f"Cannot broadcast {st} translations to {sr} rotations.") from None
        m = np.zeros(shape + (4, 4))
        m[..., :3, :3] = rot
        m[..., :3, 3] = t
        m[..., 3, 3] = 1.0
        return RigidTransform._raw(m)

    @staticmethod
    def from_exp_coords(exp_coords: Any) -> RigidTransform:
        """From exponential coordinates [φ, ρ]: R = Exp(φ), t = J_l(φ)·ρ.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import RigidTransform
        >>> tf = RigidTransform.from_exp_coords([0.0, 0.0, np.pi / 2, 1.0, 0.0, 0.0])   # a quarter screw about z
        >>> np.round(tf.translation, 6)
        array([0.63662, 0.63662, 0.     ])
        """
        x = f64(exp_coords, "exp_coords")
        if x.ndim == 0 or x.shape[-1] != 6:
            raise InputError(f"Expected `exp_coords` to have shape (..., 6), got {x.shape}.")
        return RigidTransform._raw(_square(_k.rt_from_exp_coords(x)))

    @staticmethod
    def from_dual_quat(dual_quat: Any, *, scalar_first: bool = False) -> RigidTransform:
        """From dual quaternions (..., 8) = [real, dual]; any with a non-zero real part is normalized.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import RigidTransform
        >>> dq = [1.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0]              # real (w, x, y, z), then dual
        >>> RigidTransform.from_dual_quat(dq, scalar_first=True).translation
        array([1., 0., 0.])
        """
        d = f64(dual_quat, "dual_quat")
        if d.ndim == 0 or d.shape[-1] != 8:
            raise InputError(f"Expected `dual_quat` to have shape (..., 8), got {d.shape}.")
        return RigidTransform._raw(_square(_k.rt_from_dual_quat(d, bool(scalar_first))))

    @staticmethod
    def identity(num: int | None = None, *, shape: int | tuple[int, ...] | None = None) -> RigidTransform:
        """The identity transform: one (``num`` and ``shape`` None), ``num`` of them, or an array of ``shape``.

        Examples
        --------
        >>> from quatdyn import RigidTransform
        >>> RigidTransform.identity().single, RigidTransform.identity(3).shape
        (True, (3,))
        """
        if num is not None and shape is not None:
            raise InputError("Only one of `num` and `shape` can be specified.")
        if num is None and shape is None:
            dims: tuple[int, ...] = ()
        elif num is not None:
            dims = (int(num),)
        elif isinstance(shape, (int, np.integer)):
            dims = (int(shape),)
        elif isinstance(shape, tuple):
            dims = tuple(int(s) for s in shape)
        else:
            raise InputError("`shape` must be an int or a tuple of ints or None.")
        return RigidTransform._raw(np.tile(_EYE4, dims + (1, 1)))

    @staticmethod
    def concatenate(transforms: RigidTransform | Iterable[RigidTransform]) -> RigidTransform:
        """One stack of transforms from several single or stacked ones, in order.

        Examples
        --------
        >>> from quatdyn import RigidTransform
        >>> a = RigidTransform.from_translation([1.0, 0.0, 0.0])
        >>> both = RigidTransform.concatenate([a, RigidTransform.identity(2)])
        >>> both.shape, both.translation[:, 0]
        ((3,), array([1., 0., 0.]))
        """
        if isinstance(transforms, RigidTransform):
            return RigidTransform._raw(transforms._matrix.copy())
        items = list(transforms)
        if not all(isinstance(x, RigidTransform) for x in items):
            raise TypeError("input must contain RigidTransform objects only")
        return RigidTransform._raw(np.concatenate([x._matrix[None] if x.single else x._matrix for x in items]))

    @staticmethod
    def from_scipy(transform: Any) -> RigidTransform:
        """From a ``scipy.spatial.transform.RigidTransform``.

        Examples
        --------
        >>> from scipy.spatial.transform import RigidTransform as ScipyRigidTransform
        >>> from quatdyn import RigidTransform
        >>> RigidTransform.from_scipy(ScipyRigidTransform.from_translation([1.0, 2.0, 3.0])).translation
        array([1., 2., 3.])
        """
        return RigidTransform(np.asarray(transform.as_matrix(), dtype=np.float64), normalize=False)

    def to_scipy(self) -> Any:
        """As a ``scipy.spatial.transform.RigidTransform`` (requires scipy).

        Examples
        --------
        >>> from quatdyn import RigidTransform
        >>> tf = RigidTransform.from_translation([1.0, 2.0, 3.0]).to_scipy()
        >>> type(tf).__module__.startswith("scipy"), tf.translation
        (True, array([1., 2., 3.]))
        """
        from quatdyn._core.extras import needs

        with needs(None, "RigidTransform.to_scipy"):
            from scipy.spatial.transform import RigidTransform as ScipyRigidTransform  # type: ignore[import-untyped]

        return ScipyRigidTransform(self._matrix, normalize=False)  # as stored, bit for bit

    # ------------------------------------------------------------------ representations
    def as_matrix(self) -> F64:
        """The (..., 4, 4) homogeneous matrices [[R, t], [0, 1]] (a copy).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import RigidTransform, Rotation
        >>> tf = RigidTransform.from_components([1.0, 2.0, 3.0], Rotation.from_euler("z", 90, degrees=True))
        >>> np.round(tf.as_matrix(), 12)
        array([[ 0., -1.,  0.,  1.],
               [ 1.,  0.,  0.,  2.],
               [ 0.,  0.,  1.,  3.],
               [ 0.,  0.,  0.,  1.]])
        """
        return self._matrix.copy()

    def as_components(self) -> tuple[F64, Rotation]:
        """``(translation, rotation)``: x ↦ rotation.apply(x) + translation.

        Examples
        --------
        >>> from quatdyn import RigidTransform
        >>> t, r = RigidTransform.from_translation([1.0, 2.0, 3.0]).as_components()
        >>> t, r.magnitude()
        (array([1., 2., 3.]), np.float64(0.0))
        """
        return self.translation, self.rotation

    def as_exp_coords(self) -> F64:
        """The exponential coordinates (..., 6): [φ, ρ] with R = Exp(φ) and t = J_l(φ)·ρ (the inverse of :meth:`from_exp_coords`).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import RigidTransform, Rotation
        >>> tf = RigidTransform.from_components([1.0, 2.0, 3.0], Rotation.from_euler("z", 90, degrees=True))
        >>> np.round(tf.as_exp_coords(), 6)
        array([0.      , 0.      , 1.570796, 2.356194, 0.785398, 3.      ])
        """
        return _k.rt_as_exp_coords(_flat(self._matrix))

    def as_dual_quat(self, *, scalar_first: bool = False) -> F64:
        """The unit dual quaternions (..., 8): real part r then dual part d = ½ t ⊗ r, each scalar last unless ``scalar_first``.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import RigidTransform
        >>> np.round(RigidTransform.from_translation([2.0, 0.0, 0.0]).as_dual_quat(scalar_first=True), 12)
        array([1., 0., 0., 0., 0., 1., 0., 0.])
        """
        return _k.rt_as_dual_quat(_flat(self._matrix), bool(scalar_first))

    @property
    def rotation(self) -> Rotation:
        """The rotation part R as a :class:`quatdyn.Rotation`."""
        return Rotation.from_matrix(self._matrix[..., :3, :3])

    @property
    def translation(self) -> F64:
        """The translation part t (..., 3), a copy."""
        return self._matrix[..., :3, 3].copy()

    # ------------------------------------------------------------------ operations
    def apply(self, vector: Any, inverse: bool = False) -> F64:
        """p ↦ R p + t for each transform and vector (either may be one; otherwise numpy broadcasting).

        Examples
        --------
        >>> from quatdyn import RigidTransform
        >>> tf = RigidTransform.from_translation([1.0, 0.0, 0.0])
        >>> tf.apply([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])
        array([[1., 0., 0.],
               [2., 1., 1.]])
        >>> tf.apply([1.0, 0.0, 0.0], inverse=True)
        array([0., 0., 0.])
        """
        m = self._matrix
        if type(vector) is np.ndarray and vector.dtype is _F64_DTYPE:
            # float64 vectors: the kernel reads the (…, 4, 4) matrices as they are, checks the shapes and pairs
            # them where numpy's broadcast is one to one or one-to-all; its error falls through to the checks
            # below, for scipy's message or the general broadcast
            try:
                return _k.rt_apply(m, vector, bool(inverse))
            except InputError:
                pass
        v = vector if type(vector) is np.ndarray and vector.dtype == np.float64 else f64(vector, "vector")
        if v.ndim == 0 or v.shape[-1] != 3:
            raise InputError(f"Expected vector to have shape (..., 3), got {v.shape}.")
        m = _flat(self._matrix)
        m, v, shape = _broadcast(m, v, "operands could not be broadcast together")
        out = _k.rt_apply(m, v, bool(inverse))
        return out if shape is None else out.reshape(shape + (3,))

    def __mul__(self, other: RigidTransform) -> RigidTransform:
        if not isinstance(other, RigidTransform):
            return NotImplemented
        a, b, shape = _broadcast(_flat(self._matrix), _flat(other._matrix),
                                 "Cannot broadcast {sa} transforms in first to {sb} transforms in second object.")
        out = _k.rt_compose(a, b)
        return RigidTransform._raw(_square(out if shape is None else out.reshape(shape + (16,))))

    def __pow__(self, n: Any, modulus: None = None) -> RigidTransform:
        n = _exponent(n)
        if n == 0:
            return RigidTransform.identity(shape=self.shape)
        if n == -1:
            return self.inv()
        if n == 1:
            return RigidTransform._raw(self._matrix.copy())
        return RigidTransform.from_exp_coords(self.as_exp_coords() * n)

    def inv(self) -> RigidTransform:
        """The inverse transforms: x ↦ Rᵀ(x − t).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import RigidTransform, Rotation
        >>> tf = RigidTransform.from_components([1.0, 2.0, 3.0], Rotation.from_euler("x", 30, degrees=True))
        >>> np.round(tf.inv().apply(tf.apply([1.0, 2.0, 3.0])), 12)
        array([1., 2., 3.])
        """
        return RigidTransform._raw(_square(_k.rt_inv(_flat(self._matrix))))

    def mean(self, weights: Any = None, axis: None | int | tuple[int, ...] = None) -> RigidTransform:
        """The mean rotation (:meth:`Rotation.mean`) and the (weighted) mean translation, as scipy's.

        Examples
        --------
        >>> from quatdyn import RigidTransform
        >>> RigidTransform.from_translation([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]]).mean().translation
        array([1., 0., 0.])
        """
        m = self._matrix[None] if self.single else self._matrix
        if m.shape[0] == 0:
            raise InputError("Mean of an empty rotation set is undefined.")
        nd = m.ndim - 2
        axes = tuple(range(nd)) if axis is None else (axis,) if isinstance(axis, (int, np.integer)) else axis
        if not isinstance(axes, tuple):
            raise InputError("`axis` must be None, int, or tuple of ints.")
        if axes and (min(axes) < -nd or max(axes) > nd - 1):
            raise InputError(f"axis {axis} is out of bounds for transform with shape {m.shape[:-2]}.")
        axes = tuple(sorted({int(a) % nd for a in axes}))
        w = None
        if weights is not None:
            w = f64(weights, "weights")
            if np.any(w < 0):
                raise InputError("`weights` must be non-negative.")
            if w.shape != m.shape[:-2]:
                raise InputError(f"Expected `weights` to match transform shape, got shape {w.shape} for "
                                 f"{m.shape[:-2]} transformations.")
        r = self.rotation.mean(weights=w, axis=axes)
        t = m[..., :3, 3]
        if w is None:
            t_mean = t.mean(axis=axes)
        else:
            t_mean = (t * w[..., None]).sum(axis=axes) / w[..., None].sum(axis=axes)
        out = np.zeros(t_mean.shape[:-1] + (4, 4))
        out[..., :3, :3] = r.as_matrix()
        out[..., :3, 3] = t_mean
        out[..., 3, 3] = 1.0
        return RigidTransform._raw(out)

    # ------------------------------------------------------------------ container protocol
    @property
    def single(self) -> bool:
        """Whether this is one transform rather than an array of them."""
        return self._matrix.ndim == 2

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape: ``()`` for one transform."""
        return tuple(self._matrix.shape[:-2])

    def __len__(self) -> int:
        if self.single:
            raise TypeError("Single transform has no len")
        return int(self._matrix.shape[0])

    def __getitem__(self, indexer: Any) -> RigidTransform:
        if self.single:
            raise TypeError("Single transform is not subscriptable.")
        return RigidTransform._raw(_take(self._matrix, indexer, "cannot take from an empty array"))

    def __setitem__(self, indexer: Any, value: RigidTransform) -> None:
        if self.single:
            raise TypeError("Single transform is not subscriptable.")
        if not isinstance(value, RigidTransform):
            raise TypeError("value must be a RigidTransform object")
        m = self._matrix.copy()
        if indexer is Ellipsis:
            m[indexer] = value._matrix
        else:
            m[indexer, ...] = value._matrix
        self._matrix = m

    def __iter__(self) -> Iterator[RigidTransform]:
        if self.single:
            raise TypeError("Single transform is not iterable.")
        for i in range(self._matrix.shape[0]):
            yield RigidTransform._raw(self._matrix[i])

    def __reduce__(self) -> tuple[Any, tuple[F64, bool]]:
        # as stored, bit for bit (scipy's re-normalizes through from_matrix)
        return (RigidTransform, (self._matrix, False))

    def __repr__(self) -> str:
        m = f"{self.as_matrix()!r}".splitlines()
        m[1:] = [" " * 27 + line for line in m[1:]]
        return "RigidTransform.from_matrix(" + "\n".join(m) + ")"
