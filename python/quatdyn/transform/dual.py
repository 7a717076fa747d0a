"""Dual quaternions q_r + ε q_d for rigid motions, scalar first (w, x, y, z) per part like ``Quaternion``: the
screw algebra, ScLERP and the bridge to ``RigidTransform`` (CONVENTIONS.md)."""

from __future__ import annotations

from typing import Any

import numpy as np

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import F64, f64
from quatdyn.errors import InputError
from quatdyn.transform.rigid import RigidTransform

_new = object.__new__

class DualQuaternion:
    """Dual quaternions σ = r + εd on numpy arrays of shape (..., 8): the real part r then the dual part d, each
    scalar first (w, x, y, z), Hamilton product — as :class:`quatdyn.Quaternion` is for quaternions.

    >>> import numpy as np
    >>> from quatdyn import DualQuaternion
    >>> s = DualQuaternion.from_rigid(np.eye(4) + np.array([[0, 0, 0, 1.0], [0] * 4, [0] * 4, [0] * 4]))
    >>> s.transform_point([0.0, 0.0, 0.0])  # a pure translation by x̂
    array([1., 0., 0.])
    """

    __slots__ = {"array": "The (..., 8) float64 array: the real part (w, x, y, z), then the dual part."}
    array: F64

    def __init__(self, array: Any) -> None:
        a = f64(array, "dual_quat")
        if a.ndim == 0 or a.shape[-1] != 8:
            raise InputError(f"Expected a dual quaternion array of shape (..., 8), got {a.shape}.")
        self.array = np.array(a, dtype=np.float64, order="C", copy=True)

    @classmethod
    def _raw(cls, a: F64) -> DualQuaternion:
        d = _new(cls)
        d.array = a
        return d

    @staticmethod
    def from_parts(real: Any, dual: Any) -> DualQuaternion:
        """From real and dual parts (..., 4), scalar first.

        Examples
        --------
        >>> from quatdyn import DualQuaternion
        >>> DualQuaternion.from_parts([1.0, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0]).transform_point([0.0, 0.0, 0.0])
        array([1., 0., 0.])
        """
        r, d = np.broadcast_arrays(f64(real, "real"), f64(dual, "dual"))
        return DualQuaternion(np.concatenate([r, d], axis=-1))

    @staticmethod
    def from_rigid(transform: RigidTransform | Any) -> DualQuaternion:
        """The unit dual quaternion of a :class:`RigidTransform`, scipy's ``RigidTransform`` or (..., 4, 4)
        matrices.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import DualQuaternion, RigidTransform, Rotation
        >>> tf = RigidTransform.from_components([1.0, 2.0, 3.0], Rotation.from_euler("z", 90, degrees=True))
        >>> d = DualQuaternion.from_rigid(tf)
        >>> np.round(d.real, 6), np.round(d.dual, 6)          # d = ½ t ⊗ r
        (array([0.707107, 0.      , 0.      , 0.707107]), array([-1.06066 ,  1.06066 ,  0.353553,  1.06066 ]))
        """
        if isinstance(transform, RigidTransform):
            tf = transform
        elif hasattr(transform, "as_matrix") and not isinstance(transform, np.ndarray):
            tf = RigidTransform.from_matrix(transform.as_matrix())  # scipy's RigidTransform, or any such
        else:
            tf = RigidTransform.from_matrix(transform)
        return DualQuaternion._raw(tf.as_dual_quat(scalar_first=True))

    def to_rigid(self) -> RigidTransform:
        """The rigid transform of the normalized self; a zero real part is an :class:`InputError`.

        Examples
        --------
        >>> from quatdyn import DualQuaternion
        >>> DualQuaternion.from_parts([2.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]).to_rigid().translation   # normalized first
        array([1., 0., 0.])
        """
        # normalized here, so a zero real part is refused as by normalize() (scipy's from_dual_quat would give
        # the identity rotation)
        return RigidTransform.from_dual_quat(self.normalize().array, scalar_first=True)

    @property
    def real(self) -> F64:
        """The real part r (..., 4), scalar first: the rotation."""
        return self.array[..., :4].copy()

    @property
    def dual(self) -> F64:
        """The dual part d (..., 4), scalar first: ½ t ⊗ r for a unit dual quaternion."""
        return self.array[..., 4:].copy()

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape: ``()`` for one dual quaternion."""
        return tuple(self.array.shape[:-1])

    def __mul__(self, other: DualQuaternion | float) -> DualQuaternion:
        if isinstance(other, DualQuaternion):
            return DualQuaternion._raw(_k.dq_mul(self.array, other.array))
        return DualQuaternion._raw(self.array * float(other))

    def __rmul__(self, other: float) -> DualQuaternion:
        return DualQuaternion._raw(self.array * float(other))

    def __add__(self, other: DualQuaternion) -> DualQuaternion:
        return DualQuaternion._raw(self.array + other.array)

    def __sub__(self, other: DualQuaternion) -> DualQuaternion:
        return DualQuaternion._raw(self.array - other.array)

    def __neg__(self) -> DualQuaternion:
        return DualQuaternion._raw(-self.array)

    def conj(self) -> DualQuaternion:
        """Quaternion conjugate r* + εd*.

        Examples
        --------
        >>> from quatdyn import DualQuaternion
        >>> DualQuaternion.from_parts([1.0, 2.0, 0.0, 0.0], [3.0, 4.0, 0.0, 0.0]).conj().array
        array([ 1., -2., -0., -0.,  3., -4., -0., -0.])
        """
        return DualQuaternion._raw(_k.dq_unary(self.array, "conj"))

    def dual_conj(self) -> DualQuaternion:
        """Dual conjugate r − εd.

        Examples
        --------
        >>> from quatdyn import DualQuaternion
        >>> DualQuaternion.from_parts([1.0, 2.0, 0.0, 0.0], [3.0, 4.0, 0.0, 0.0]).dual_conj().array
        array([ 1.,  2.,  0.,  0., -3., -4., -0., -0.])
        """
        return DualQuaternion._raw(_k.dq_unary(self.array, "dual_conj"))

    def full_conj(self) -> DualQuaternion:
        """Both conjugates r* − εd* (the one that moves points: σ(1 + εp)σ̄*).

        Examples
        --------
        >>> from quatdyn import DualQuaternion
        >>> DualQuaternion.from_parts([1.0, 2.0, 0.0, 0.0], [3.0, 4.0, 0.0, 0.0]).full_conj().array
        array([ 1., -2., -0., -0., -3.,  4.,  0.,  0.])
        """
        return DualQuaternion._raw(_k.dq_unary(self.array, "full_conj"))

    def inverse(self) -> DualQuaternion:
        """σ⁻¹ = r⁻¹ − ε r⁻¹ d r⁻¹; a zero real part is a ZeroNormError.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import DualQuaternion
        >>> s = DualQuaternion.from_parts([1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0])
        >>> np.round((s * s.inverse()).array, 12)
        array([1., 0., 0., 0., 0., 0., 0., 0.])
        """
        return DualQuaternion._raw(_k.dq_unary(self.array, "inverse"))

    def normalize(self) -> DualQuaternion:
        """The nearest unit dual quaternion (‖r‖ = 1, r ⟂ d).

        Examples
        --------
        >>> from quatdyn import DualQuaternion
        >>> DualQuaternion.from_parts([2.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]).normalize().array
        array([1. , 0. , 0. , 0. , 0. , 0.5, 0. , 0. ])
        """
        return DualQuaternion._raw(_k.dq_unary(self.array, "normalize"))

    def norm(self) -> F64:
        """The dual-number norm, (..., 2): ‖r‖ and ⟨r, d⟩/‖r‖.

        Examples
        --------
        >>> from quatdyn import DualQuaternion
        >>> DualQuaternion.from_parts([2.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0]).norm()
        array([2., 1.])
        """
        return _k.dq_norm(self.array)

    def transform_point(self, points: Any) -> F64:
        """Points moved by the dual quaternions, normalized first (as :meth:`to_rigid`): σ(1 + εp)σ̄*.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import DualQuaternion, RigidTransform, Rotation
        >>> tf = RigidTransform.from_components([1.0, 2.0, 3.0], Rotation.from_euler("z", 90, degrees=True))
        >>> np.round(DualQuaternion.from_rigid(tf).transform_point([1.0, 0.0, 0.0]), 12)   # = tf.apply
        array([1., 3., 3.])
        """
        return _k.dq_transform_point(self.array, f64(points, "points"))

    def sclerp(self, other: DualQuaternion, s: float) -> DualQuaternion:
        """Screw linear interpolation from self (s = 0) to other (s = 1), both normalized first.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import DualQuaternion, RigidTransform
        >>> a = DualQuaternion.from_rigid(RigidTransform.identity())
        >>> b = DualQuaternion.from_rigid(RigidTransform.from_translation([2.0, 0.0, 0.0]))
        >>> np.round(a.sclerp(b, 0.25).transform_point([0.0, 0.0, 0.0]), 12)
        array([0.5, 0. , 0. ])
        """
        return DualQuaternion._raw(_k.dq_sclerp(self.array, other.array, float(s)))

    def __repr__(self) -> str:
        return f"DualQuaternion({self.array!r})"
