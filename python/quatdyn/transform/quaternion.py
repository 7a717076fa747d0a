"""``Quaternion``: the seeds' quaternion algebra on numpy arrays.

Convention (CONVENTIONS.md): scalar first ``(w, x, y, z)``, Hamilton product (ij = k). A ``Quaternion`` holds an
array of shape ``(*shape, 4)``; every operation broadcasts over the leading shape like numpy.
``rotate(v)`` is seed 000's point rotation L_Q(v) = q v q⁻¹; ``rotate_frame(v)`` is its frame rotation
L_Q*(v) = q⁻¹ v q (for unit q, q⁻¹ = q*).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import F64, f64
from quatdyn.errors import InputError, ZeroNormError


def _pair(a: F64, b: F64, what: str) -> tuple[F64, F64, tuple[int, ...]]:
    try:
        shape = np.broadcast_shapes(a.shape[:-1], b.shape[:-1])
    except ValueError:
        raise InputError(f"cannot broadcast {what} shapes {a.shape[:-1]} and {b.shape[:-1]}") from None
    if not ((a.shape[:-1] == shape or a[..., 0].size == 1) and (b.shape[:-1] == shape or b[..., 0].size == 1)):
        a = np.ascontiguousarray(np.broadcast_to(a, shape + a.shape[-1:]))
        b = np.ascontiguousarray(np.broadcast_to(b, shape + b.shape[-1:]))
    return a, b, shape


def hamilton(p: F64, q: F64) -> F64:
    """p ⊗ q of scalar-first (…, 4) arrays, broadcast against each other: seed 000's product (ij = k), natively.

    >>> import numpy as np
    >>> hamilton(np.array([0.0, 1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, 0.0]))     # i j = k
    array([0., 0., 0., 1.])
    """
    a, b, shape = _pair(np.asarray(p, dtype=np.float64), np.asarray(q, dtype=np.float64), "quaternion")
    return np.asarray(_k.q_mul(np.ascontiguousarray(a), np.ascontiguousarray(b)).reshape(shape + (4,)))


class Quaternion:
    """Quaternions w + x·i + y·j + z·k, scalar first, of any leading shape.

    ``Quaternion(w, x, y, z)`` with scalars or broadcastable arrays, or ``Quaternion(array[..., 4])``.

    >>> import numpy as np
    >>> q = Quaternion(3, 1, -2, 1) * Quaternion(2, -1, 2, 3)   # seed 000's example
    >>> np.asarray(q).tolist()
    [8.0, -9.0, -2.0, 11.0]
    >>> r = Quaternion(np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4))  # 90° about z
    >>> np.round(r.rotate([1.0, 0.0, 0.0]), 12).tolist()            # maps x̂ to ŷ
    [0.0, 1.0, 0.0]
    """

    __array_priority__ = 1000.0
    __hash__ = None  # type: ignore[assignment]
    _q: F64

    def __init__(self, w: Any, x: Any = None, y: Any = None, z: Any = None) -> None:
        if x is None and y is None and z is None:
            if isinstance(w, Quaternion):
                q = w._q.copy()
            else:
                q = np.array(f64(w), dtype=np.float64, order="C", copy=True)
                if q.ndim == 0 or q.shape[-1] != 4:
                    raise InputError(f"Quaternion(array) needs shape (..., 4) in (w, x, y, z) order, got {q.shape}")
        else:
            if x is None or y is None or z is None:
                raise InputError("Quaternion(w, x, y, z) needs all four components (or one array of shape (..., 4))")
            parts = np.broadcast_arrays(f64(w), f64(x), f64(y), f64(z))
            q = np.ascontiguousarray(np.stack(parts, axis=-1))
        self._q = q

    @classmethod
    def _raw(cls, q: F64) -> Quaternion:
        out = cls.__new__(cls)
        out._q = q
        return out

    @classmethod
    def from_parts(cls, scalar: Any, vector: Any) -> Quaternion:
        """From a scalar part and a vector part (..., 3): ⟨q₀, q⟩.

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> Quaternion.from_parts(1.0, [2.0, 3.0, 4.0])
        Quaternion(1.0, 2.0, 3.0, 4.0)
        """
        v = f64(vector)
        if v.ndim == 0 or v.shape[-1] != 3:
            raise InputError(f"`vector` must have shape (..., 3), got {v.shape}")
        s = f64(scalar)
        shape = np.broadcast_shapes(s.shape, v.shape[:-1])
        q = np.empty(shape + (4,))
        q[..., 0] = s
        q[..., 1:] = v
        return cls._raw(q)

    @classmethod
    def pure(cls, vector: Any) -> Quaternion:
        """The pure quaternion ⟨0, v⟩ of a vector (seed 000).

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> Quaternion.pure([1.0, 0.0, 0.0])
        Quaternion(0.0, 1.0, 0.0, 0.0)
        """
        return cls.from_parts(0.0, vector)

    @classmethod
    def from_rotation(cls, rotation: Any) -> Quaternion:
        """From a ``quatdyn.Rotation`` (or scipy's): the unit quaternion, scalar first.

        Examples
        --------
        >>> from quatdyn import Quaternion, Rotation
        >>> Quaternion.from_rotation(Rotation.from_euler("z", 180, degrees=True))
        Quaternion(6.123233995736766e-17, 0.0, 0.0, 1.0)
        """
        return cls._raw(np.ascontiguousarray(rotation.as_quat(scalar_first=True)))

    def to_rotation(self) -> Any:
        """As a ``quatdyn.Rotation`` (normalizing; zero quaternions raise ValueError).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Quaternion
        >>> r = Quaternion(2.0, 0.0, 0.0, 2.0).to_rotation()      # normalized: 90° about z
        >>> np.round(r.as_rotvec(), 12)
        array([0.        , 0.        , 1.57079633])
        """
        from quatdyn.transform.rotation import Rotation

        return Rotation.from_quat(self._q, scalar_first=True)

    # ------------------------------------------------------------------ parts and shape
    @property
    def w(self) -> F64:
        """The scalar part w (q₀), shape ``self.shape``; the same as :attr:`scalar`."""
        return self._q[..., 0]

    @property
    def x(self) -> F64:
        """The i component x (q₁), shape ``self.shape``."""
        return self._q[..., 1]

    @property
    def y(self) -> F64:
        """The j component y (q₂), shape ``self.shape``."""
        return self._q[..., 2]

    @property
    def z(self) -> F64:
        """The k component z (q₃), shape ``self.shape``."""
        return self._q[..., 3]

    @property
    def scalar(self) -> F64:
        """The scalar part q₀ of ⟨q₀, q⟩, shape ``self.shape``."""
        return self._q[..., 0]

    @property
    def vector(self) -> F64:
        """The vector part q of ⟨q₀, q⟩, shape ``self.shape + (3,)``."""
        return self._q[..., 1:]

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape: ``()`` for one quaternion, ``(n,)`` for n of them (the components are not counted)."""
        return tuple(self._q.shape[:-1])

    @property
    def ndim(self) -> int:
        """The number of batch dimensions, ``len(self.shape)``."""
        return self._q.ndim - 1

    def __len__(self) -> int:
        if self.ndim == 0:
            raise TypeError("a single Quaternion has no len()")
        return int(self._q.shape[0])

    def __getitem__(self, index: Any) -> Quaternion:
        if self.ndim == 0:
            raise TypeError("a single Quaternion is not subscriptable")
        return Quaternion._raw(np.ascontiguousarray(self._q[index, ...] if index is not Ellipsis else self._q))

    def __setitem__(self, index: Any, value: Any) -> None:
        if self.ndim == 0:
            raise TypeError("a single Quaternion is not subscriptable")
        self._q[index, ...] = value._q if isinstance(value, Quaternion) else f64(value)

    def __iter__(self) -> Any:
        for i in range(len(self)):
            yield self[i]

    def __array__(self, dtype: Any = None, copy: Any = None) -> F64:
        if copy:
            return np.array(self._q, dtype=dtype, copy=True)
        return self._q if dtype is None else self._q.astype(dtype)

    def __repr__(self) -> str:
        if self.ndim == 0:
            w, x, y, z = self._q.tolist()
            return f"Quaternion({w!r}, {x!r}, {y!r}, {z!r})"
        return f"Quaternion({np.array2string(self._q, separator=', ')})"

    def __getstate__(self) -> F64:
        return self._q

    def __setstate__(self, state: Any) -> None:
        self._q = np.array(state, dtype=np.float64, order="C", copy=True)

    # ------------------------------------------------------------------ algebra
    def _other(self, o: Any) -> F64 | None:
        if isinstance(o, Quaternion):
            return o._q
        return None

    def __add__(self, o: Any) -> Quaternion:
        q = self._other(o)
        if q is not None:
            return Quaternion._raw(self._q + q)
        out = self._q.copy() if np.ndim(o) == 0 else np.array(np.broadcast_to(self._q, np.broadcast_shapes(self.shape, np.shape(o)) + (4,)))
        out[..., 0] = out[..., 0] + f64(o)
        return Quaternion._raw(out)

    __radd__ = __add__

    def __neg__(self) -> Quaternion:
        return Quaternion._raw(-self._q)

    def __pos__(self) -> Quaternion:
        return Quaternion._raw(self._q.copy())

    def __sub__(self, o: Any) -> Quaternion:
        return self + (-o)

    def __rsub__(self, o: Any) -> Quaternion:
        return (-self) + o

    def __mul__(self, o: Any) -> Quaternion:
        q = self._other(o)
        if q is not None:
            a, b, shape = _pair(self._q, q, "quaternion")
            return Quaternion._raw(_k.q_mul(a, b).reshape(shape + (4,)))
        return Quaternion._raw(self._q * f64(o)[..., None])

    def __rmul__(self, o: Any) -> Quaternion:
        q = self._other(o)
        if q is not None:
            return Quaternion._raw(q) * self
        return Quaternion._raw(f64(o)[..., None] * self._q)

    def __truediv__(self, o: Any) -> Quaternion:
        """``q / p`` = q ⊗ p⁻¹ (right division, as numpy-quaternion); ``q / s`` divides by a real s."""
        if isinstance(o, Quaternion):
            return self.div_right(o)
        s = f64(o)
        if np.any(s == 0):
            raise ZeroNormError("division of a quaternion by zero")
        return Quaternion._raw(self._q / s[..., None])

    def __rtruediv__(self, o: Any) -> Quaternion:
        return self.inverse() * o

    def div_right(self, p: Quaternion) -> Quaternion:
        """q ⊗ p⁻¹.

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> i, j = Quaternion(0, 1, 0, 0), Quaternion(0, 0, 1, 0)
        >>> (i * j).div_right(j)                        # (i ⊗ j) ⊗ j⁻¹ = i
        Quaternion(0.0, 1.0, 0.0, 0.0)
        """
        return self * p.inverse()

    def div_left(self, p: Quaternion) -> Quaternion:
        """p⁻¹ ⊗ q.

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> i, j = Quaternion(0, 1, 0, 0), Quaternion(0, 0, 1, 0)
        >>> (i * j).div_left(i)                         # i⁻¹ ⊗ (i ⊗ j) = j
        Quaternion(0.0, 0.0, 1.0, 0.0)
        """
        return p.inverse() * self

    def __eq__(self, o: object) -> Any:  # type: ignore[override]
        if not isinstance(o, Quaternion):
            return NotImplemented
        eq = np.all(self._q == o._q, axis=-1)
        return bool(eq) if eq.ndim == 0 else eq

    def __ne__(self, o: object) -> Any:  # type: ignore[override]
        eq = self.__eq__(o)
        if eq is NotImplemented:
            return eq
        return not eq if isinstance(eq, bool) else ~eq

    def allclose(self, o: Quaternion, rtol: float = 1e-12, atol: float = 1e-12) -> bool:
        """Whether every component is within ``atol + rtol·|other|`` of the other's (q and −q are *not* close here).

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> q = Quaternion(1.0, 2.0, 3.0, 4.0)
        >>> q.allclose(q.inverse().inverse()), q.allclose(-q)
        (True, False)
        """
        return bool(np.allclose(self._q, o._q, rtol=rtol, atol=atol))

    def conj(self) -> Quaternion:
        """Q* = q₀ − q (seed 000).

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> Quaternion(1.0, 2.0, 3.0, 4.0).conj()
        Quaternion(1.0, -2.0, -3.0, -4.0)
        """
        return Quaternion._raw(self._q * np.array([1.0, -1.0, -1.0, -1.0]))

    conjugate = conj

    def norm(self) -> F64:
        """Length ‖Q‖ = √(q₀² + q₁² + q₂² + q₃²), scaled by the largest component first so that tiny (1e-200) and
        huge (1e200) quaternions neither underflow to 0 nor overflow to ∞.

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> Quaternion(1.0, 2.0, 2.0, 4.0).norm()
        array(5.)
        >>> Quaternion(1e-200, 0.0, 0.0, 0.0).norm()    # no underflow
        array(1.e-200)
        """
        m = np.max(np.abs(self._q), axis=-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            s = self._q / np.where(m > 0, m, 1.0)[..., None]
        return np.asarray(m * np.sqrt(np.einsum("...i,...i->...", s, s)), dtype=np.float64)

    def norm2(self) -> F64:
        """The seeds' N(Q) = Q Q* = q₀² + q₁² + q₂² + q₃² — the *squared* length.

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> float(Quaternion(1.0, 2.0, 2.0, 4.0).norm2())
        25.0
        """
        return np.einsum("...i,...i->...", self._q, self._q)

    norm_squared = norm2

    def dot(self, o: Quaternion) -> F64:
        """Euclidean dot product of the 4-vectors.

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> float(Quaternion(1.0, 2.0, 3.0, 4.0).dot(Quaternion(1.0, 0.0, 0.0, 1.0)))
        5.0
        """
        return np.einsum("...i,...i->...", self._q, o._q)

    def inverse(self) -> Quaternion:
        """Q⁻¹ = Q*/N(Q). Raises :class:`quatdyn.ZeroNormError` (a ZeroDivisionError) for a zero quaternion.

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> q = Quaternion(1.0, 1.0, 1.0, 1.0)
        >>> q.inverse()
        Quaternion(0.25, -0.25, -0.25, -0.25)
        >>> q * q.inverse()
        Quaternion(1.0, 0.0, 0.0, 0.0)
        """
        n = self.norm()
        if np.any(n == 0):
            raise ZeroNormError("inverse of a zero quaternion")
        # Q*/|Q|/|Q| rather than Q*/|Q|²: |Q|² under- or overflows for |Q| beyond ~1e±154
        return Quaternion._raw(self.conj()._q / n[..., None] / n[..., None])

    def normalized(self) -> Quaternion:
        """Q/‖Q‖. Raises ValueError for zero or non-finite quaternions.

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> Quaternion(2.0, 0.0, 0.0, 0.0).normalized()
        Quaternion(1.0, 0.0, 0.0, 0.0)
        """
        if not np.all(np.isfinite(self._q)):
            raise InputError("cannot normalize a quaternion containing NaN or infinity")
        n = self.norm()
        if np.any(n == 0):
            raise InputError("cannot normalize a zero quaternion")
        return Quaternion._raw(self._q / n[..., None])

    def _unary(self, op: str, t: float = 0.0) -> Quaternion:
        return Quaternion._raw(_k.q_unary(self._q, op, float(t)))

    def exp(self) -> Quaternion:
        """e^q = e^w (cos‖v‖ + v̂ sin‖v‖).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Quaternion
        >>> q = Quaternion(0.0, 0.0, 0.0, np.pi / 4).exp()         # e^(kπ/4) = cos 45° + k sin 45°
        >>> np.round(np.asarray(q), 12)
        array([0.70710678, 0.        , 0.        , 0.70710678])
        """
        return self._unary("exp")

    def log(self) -> Quaternion:
        """Principal logarithm ln‖q‖ + v̂·atan2(‖v‖, w); ValueError for zero (negative reals take the i axis).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Quaternion
        >>> np.round(np.asarray(Quaternion(0.0, 0.0, 0.0, 1.0).log()), 12)   # ln k = kπ/2
        array([0.        , 0.        , 0.        , 1.57079633])
        """
        return self._unary("log")

    def sqrt(self) -> Quaternion:
        """Principal square root (w ≥ 0).

        Examples
        --------
        >>> from quatdyn import Quaternion
        >>> r = Quaternion(-1.0, 0.0, 0.0, 0.0).sqrt()          # a root of −1: the i axis by convention
        >>> r, (r * r).allclose(Quaternion(-1.0, 0.0, 0.0, 0.0))
        (Quaternion(0.0, 1.0, 0.0, 0.0), True)
        """
        return self._unary("sqrt")

    def __pow__(self, t: Any) -> Quaternion:
        """qᵗ = exp(t·log q) for a real scalar t."""
        if np.ndim(t) != 0:
            raise InputError("quaternion power takes a real scalar exponent")
        return self._unary("pow", float(t))

    def left_matrix(self) -> F64:
        """4×4 L(q) with q ⊗ p = L(q) p on (w, x, y, z) (seed 001).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Quaternion
        >>> q, p = Quaternion(1.0, 2.0, 3.0, 4.0), Quaternion(0.5, -1.0, 0.0, 2.0)
        >>> bool(np.allclose(q.left_matrix() @ np.asarray(p), np.asarray(q * p)))
        True
        """
        w, x, y, z = (self._q[..., i] for i in range(4))
        rows = [[w, -x, -y, -z], [x, w, -z, y], [y, z, w, -x], [z, -y, x, w]]
        return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)

    def right_matrix(self) -> F64:
        """4×4 R(p) with q ⊗ p = R(p) q.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Quaternion
        >>> q, p = Quaternion(1.0, 2.0, 3.0, 4.0), Quaternion(0.5, -1.0, 0.0, 2.0)
        >>> bool(np.allclose(p.right_matrix() @ np.asarray(q), np.asarray(q * p)))
        True
        """
        w, x, y, z = (self._q[..., i] for i in range(4))
        rows = [[w, -x, -y, -z], [x, w, z, -y], [y, -z, w, x], [z, y, -x, w]]
        return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)

    def rotate(self, v: Any) -> F64:
        """L_Q(v) = q v q⁻¹: the point rotation of seed 000 (q need not be unit; zero raises ValueError).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Quaternion
        >>> q = Quaternion(np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4))   # 90° about z
        >>> np.round(q.rotate([1.0, 0.0, 0.0]), 12)                         # the point turns to +y
        array([0., 1., 0.])
        """
        return self._rot(v, frame=False)

    def rotate_frame(self, v: Any) -> F64:
        """L_Q*(v) = q⁻¹ v q: the coordinates of a fixed vector in the frame rotated by q (seed 000).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Quaternion
        >>> q = Quaternion(np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4))   # axes turned 90° about z
        >>> np.round(q.rotate_frame([1.0, 0.0, 0.0]), 12)                   # x seen from the turned axes
        array([ 0., -1.,  0.])
        """
        return self._rot(v, frame=True)

    def _rot(self, v: Any, frame: bool) -> F64:
        vv = f64(v)
        if vv.ndim == 0 or vv.shape[-1] != 3:
            raise InputError(f"vectors must have shape (..., 3), got {vv.shape}")
        a, b, shape = _pair(self._q, vv, "quaternion/vector")
        return _k.q_rotate(a, b, frame).reshape(shape + (3,))
