"""Attitude determination and estimation: Wahba's problem with covariance, the multiplicative EKF with gyro bias,
and the sensor models to drive it.

Conventions (CONVENTIONS.md, "Attitude estimation"): the attitude is ``q_nb``, body → reference frame n, scalar
first ``(w, x, y, z)`` (``v_n = q_nb ⊗ v_b ⊗ q_nb*``); ``.rotation`` is the same attitude as a
:class:`quatdyn.Rotation`, so ``rotation.apply(body) ≈ reference``. The attitude error is the body-axes rotation
vector ``δθ_b = Log(q_nb,est* ⊗ q_nb,true)``; covariances are of δθ_b in rad². Weights are inverse variances
``1/σ²`` (rad⁻²) of the noise per axis perpendicular to each measured unit vector; give ``sigma`` (rad) instead
to say σ directly.

>>> import numpy as np
>>> from quatdyn import attitude
>>> reference = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
>>> body = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0]])       # 90° about z: reference x seen along body −y
>>> s = attitude.quest(body, reference, sigma=[1e-3, 1e-3])
>>> np.round(s.q_nb, 12).tolist()
[0.707106781187, 0.0, 0.0, 0.707106781187]
>>> np.allclose(s.rotation.apply(body), reference)
True
>>> bool(np.all(np.diag(s.covariance) > 0))
True
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from . import _quatdyn as _k
from ._arrays import f64
from ._rotation import Rotation
from .errors import InputError

__all__ = ["MEKF", "METHODS", "AttitudeSolution", "Bingham", "MEKFRun", "TangentNormal", "Update", "davenport", "foam",
           "quest", "simulate_gyro", "simulate_star_tracker", "simulate_vectors", "solve", "svd", "triad"]

F64 = NDArray[np.float64]
#: the solvers of Wahba's problem :func:`solve` takes as ``method``
METHODS = ("triad", "davenport", "quest", "foam", "svd")


def _rotation_of(q_nb: F64) -> Rotation:
    q = np.asarray(q_nb, dtype=np.float64)
    return Rotation.from_quat(q, scalar_first=True)


@dataclass(frozen=True)
class AttitudeSolution:
    """A solution of Wahba's problem: ``q_nb`` (w, x, y, z), the 3×3 ``covariance`` of δθ_b (rad²), the ``loss``
    L = ½ Σ wᵢ ‖bᵢ − R_bn rᵢ‖² (with wᵢ = 1/σᵢ², 2L is χ² with 2n − 3 degrees of freedom for the optimal
    solvers), and the ``method``.

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import attitude
    >>> body = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    >>> s = attitude.quest(body, body, sigma=[1e-3, 1e-3])
    >>> s.q_nb, s.method, np.round(s.sigma, 6)
    (array([1., 0., 0., 0.]), 'quest', array([0.001   , 0.001   , 0.000707]))
    """

    q_nb: F64
    covariance: F64
    loss: float
    method: str

    @cached_property
    def rotation(self) -> Rotation:
        """The attitude as a :class:`quatdyn.Rotation` (body → reference: ``rotation.apply(body) ≈ reference``)."""
        return _rotation_of(self.q_nb)

    @property
    def sigma(self) -> F64:
        """1σ of the attitude error about each body axis (rad)."""
        return np.sqrt(np.diag(self.covariance))

    def to_pandas(self) -> Any:
        """One row: ``q_nb_w…z``, ``covariance_<i>_<j>`` (rad²), ``loss``, and the method in ``.attrs``.
        Needs pandas.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import attitude
        >>> s = attitude.svd(np.eye(3)[:2], np.eye(3)[:2])
        >>> df = s.to_pandas()
        >>> list(df.columns[:4]), df.attrs["units"]["covariance_0_0"]
        (['q_nb_w', 'q_nb_x', 'q_nb_y', 'q_nb_z'], 'rad²')
        """
        from ._pandas import WXYZ, frame

        return frame([("q_nb", self.q_nb[None, :], "1", WXYZ), ("covariance", self.covariance[None], "rad²", None),
                      ("loss", np.array([self.loss]), "1", None)], "AttitudeSolution.to_pandas", method=self.method)

    def _repr_html_(self) -> str:
        """Jupyter's view: the attitude, its 1σ per body axis and the loss."""
        from ._pandas import html_table

        rows = [("q_nb", self.q_nb, "1"), ("1σ (body x, y, z)", self.sigma, "rad"), ("loss", self.loss, "1")]
        return html_table(f"<b>AttitudeSolution</b> ({self.method})", rows)


def _vectors(v: Any, name: str) -> F64:
    a = v if type(v) is np.ndarray and v.dtype == np.float64 else f64(v, name)
    if a.ndim != 2 or a.shape[1] != 3:
        raise InputError(f"Expected `{name}` of shape (n, 3), got {a.shape}.", argument=name)
    return a


def solve(method: str, body: Any, reference: Any, weights: Any = None, *, sigma: Any = None) -> AttitudeSolution:
    """Wahba's problem by ``method`` ('triad', 'davenport', 'quest', 'foam' or 'svd'): the attitude q_nb with
    ``reference ≈ R_nb·body``. ``body`` and ``reference`` are (n, 3) unit vectors; ``weights`` 1/σ² or ``sigma``
    per pair (default: weights of 1, so the covariance is per unit variance). Errors (:class:`InputError`): fewer
    than two pairs, parallel vectors (the rotation about them is free), non-unit or non-finite vectors, weights
    ≤ 0, counts that differ; TRIAD takes exactly two pairs, the more accurate (larger weight) as primary.

    >>> import numpy as np
    >>> from quatdyn import attitude
    >>> r = np.eye(3)[:2]
    >>> s = attitude.solve("triad", r, r, sigma=[1e-4, 1e-2])
    >>> np.round(s.sigma, 6).tolist()    # about b₁ set by the less accurate vector, tilt by the primary
    [0.01, 0.0001, 0.0001]
    """
    if method not in METHODS:
        raise InputError(f"unknown method `{method}`; use one of {', '.join(METHODS)}", argument="method")
    b, r = _vectors(body, "body"), _vectors(reference, "reference")
    if weights is not None and sigma is not None:
        raise InputError("give `weights` (1/σ², rad⁻²) or `sigma` (rad), not both", argument="sigma")
    # σ → 1/σ² and the checks in Rust: numpy's per-call cost on two numbers is several µs
    if sigma is not None:
        q, cov, loss = _k.wahba(method, b, r, sigma, True)
    else:
        q, cov, loss = _k.wahba(method, b, r, 1.0 if weights is None else weights)
    return AttitudeSolution(q, cov, float(loss), method)


def triad(body: Any, reference: Any, weights: Any = None, *, sigma: Any = None) -> AttitudeSolution:
    """TRIAD (Black 1964) on two pairs, the more accurate as primary; Shuster & Oh's covariance. See :func:`solve`.

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation, attitude
    >>> truth = Rotation.from_euler("zyx", [30.0, 10.0, 5.0], degrees=True)   # body → reference
    >>> body = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    >>> s = attitude.triad(body, truth.apply(body))
    >>> np.round(s.rotation.as_euler("zyx", degrees=True), 9)
    array([30., 10.,  5.])
    """
    return solve("triad", body, reference, weights, sigma=sigma)


def davenport(body: Any, reference: Any, weights: Any = None, *, sigma: Any = None) -> AttitudeSolution:
    """Davenport's q-method (the eigenvector of K's largest eigenvalue). See :func:`solve`.

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation, attitude
    >>> truth = Rotation.from_euler("zyx", [30.0, 10.0, 5.0], degrees=True)
    >>> body = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.6, 0.8]])
    >>> s = attitude.davenport(body, truth.apply(body), sigma=[1e-3, 1e-3, 2e-3])
    >>> np.round(s.rotation.as_euler("zyx", degrees=True), 9), round(s.loss, 12)
    (array([30., 10.,  5.]), 0.0)
    """
    return solve("davenport", body, reference, weights, sigma=sigma)


def quest(body: Any, reference: Any, weights: Any = None, *, sigma: Any = None) -> AttitudeSolution:
    """QUEST (Shuster & Oh 1981) with sequential rotations near 180°. See :func:`solve`.

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation, attitude
    >>> truth = Rotation.from_euler("zyx", [30.0, 10.0, 5.0], degrees=True)
    >>> body = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.6, 0.8]])
    >>> s = attitude.quest(body, truth.apply(body), sigma=[1e-3, 1e-3, 2e-3])
    >>> np.round(s.rotation.as_euler("zyx", degrees=True), 9)
    array([30., 10.,  5.])
    """
    return solve("quest", body, reference, weights, sigma=sigma)


def foam(body: Any, reference: Any, weights: Any = None, *, sigma: Any = None) -> AttitudeSolution:
    """FOAM (Markley 1993). See :func:`solve`.

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation, attitude
    >>> truth = Rotation.from_euler("zyx", [30.0, 10.0, 5.0], degrees=True)
    >>> body = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.6, 0.8]])
    >>> s = attitude.foam(body, truth.apply(body), sigma=[1e-3, 1e-3, 2e-3])
    >>> np.round(s.rotation.as_euler("zyx", degrees=True), 9)
    array([30., 10.,  5.])
    """
    return solve("foam", body, reference, weights, sigma=sigma)


def svd(body: Any, reference: Any, weights: Any = None, *, sigma: Any = None) -> AttitudeSolution:
    """The SVD solution (Markley 1988). See :func:`solve`.

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation, attitude
    >>> truth = Rotation.from_euler("zyx", [30.0, 10.0, 5.0], degrees=True)
    >>> body = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.6, 0.8]])
    >>> s = attitude.svd(body, truth.apply(body), sigma=[1e-3, 1e-3, 2e-3])
    >>> np.round(s.rotation.as_euler("zyx", degrees=True), 9), s.covariance.shape
    (array([30., 10.,  5.]), (3, 3))
    """
    return solve("svd", body, reference, weights, sigma=sigma)


class Update(NamedTuple):
    """One measurement update: ``residual`` (body axes, rad), ``nis`` = νᵀS⁻¹ν and its χ² ``dof``.

    Examples
    --------
    >>> from quatdyn.attitude import MEKF
    >>> f = MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.01, sigma_bias0=1e-4)
    >>> u = f.update_vector([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], sigma=1e-3)
    >>> u.dof, u.nis, u.residual
    (2, 0.0, array([0., 0., 0.]))
    """

    residual: F64
    nis: float
    dof: int


@dataclass(frozen=True)
class MEKFRun:
    """A whole run: posterior at each sample time ``t`` (s): ``q_nb`` (N, 4) scalar first, ``bias_b`` (N, 3)
    rad/s, ``covariance`` (N, n, n) of (δθ_b, δβ_b[, δm]), NIS of each vector sensor ``nis_vectors`` (N, M; χ²
    with 2 degrees of freedom each) and of the star tracker ``nis_star_tracker`` (N,; 3), NaN where none; with
    gyro calibration, ``scale_misalignment`` (N, 3, 3) M.

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn.attitude import MEKF
    >>> f = MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.01, sigma_bias0=1e-4)
    >>> run = f.run(np.tile([0.0, 0.0, 0.01], (100, 1)), 0.1, star_tracker=(np.tile([1.0, 0, 0, 0], (100, 1)), 1e-8))
    >>> run.q_nb.shape, run.covariance.shape, bool(run.sigma_attitude[-1, 0] < run.sigma_attitude[0, 0])
    ((100, 4), (100, 6, 6), True)
    """

    t: F64
    q_nb: F64
    bias_b: F64
    covariance: F64
    nis_vectors: F64
    nis_star_tracker: F64
    scale_misalignment: F64 | None = None

    @property
    def sigma_attitude(self) -> F64:
        """(N, 3) 1σ of δθ_b (rad)."""
        return np.sqrt(np.diagonal(self.covariance, axis1=1, axis2=2)[:, :3])

    @property
    def sigma_bias(self) -> F64:
        """(N, 3) 1σ of the bias (rad/s)."""
        return np.sqrt(np.diagonal(self.covariance, axis1=1, axis2=2)[:, 3:])

    def to_pandas(self) -> Any:
        """One row per sample: ``t`` (s), ``q_nb_w…z``, ``bias_b_x…z`` (rad/s), ``covariance_<i>_<j>`` (rad², rad²/s,
        rad²/s² by block; the calibration states are dimensionless), ``nis_vectors_<k>``, ``nis_star_tracker`` and,
        with calibration, ``scale_misalignment_<i>_<j>``; units in ``.attrs['units']``. Needs pandas.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import MEKF
        >>> f = MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.01, sigma_bias0=1e-4)
        >>> df = f.run(np.zeros((10, 3)), 0.1).to_pandas()
        >>> df.shape, df.attrs["units"]["bias_b_x"]
        ((10, 45), 'rad/s')
        """
        from ._pandas import WXYZ, XYZ, frame, product_units

        states = ["rad"] * 3 + ["rad/s"] * 3 + ["1"] * (self.covariance.shape[1] - 6)
        return frame([("t", self.t, "s", None), ("q_nb", self.q_nb, "1", WXYZ), ("bias_b", self.bias_b, "rad/s", XYZ),
                      ("covariance", self.covariance, product_units(states), None),
                      ("nis_vectors", self.nis_vectors, "1", None), ("nis_star_tracker", self.nis_star_tracker, "1", None),
                      ("scale_misalignment", self.scale_misalignment, "1", None)], "MEKFRun.to_pandas",
                     frames="q_nb: body → reference n; bias_b: gyro bias in body axes")

    def _repr_html_(self) -> str:
        """Jupyter's view: the span, the final estimate and its 1σ."""
        from ._pandas import html_table

        rows = [("samples", float(len(self.t)), ""), ("t", self.t[[0, -1]], "s"), ("final q_nb", self.q_nb[-1], "1"),
                ("final bias_b", self.bias_b[-1], "rad/s"), ("final 1σ attitude", self.sigma_attitude[-1], "rad"),
                ("final 1σ bias", self.sigma_bias[-1], "rad/s")]
        return html_table("<b>MEKFRun</b>", rows)

    def attitude_error(self, q_true_nb: Any) -> F64:
        """δθ_b = Log(q_est* ⊗ q_true) at each sample (N, 3), rad.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import MEKF
        >>> f = MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.01, sigma_bias0=1e-4)
        >>> run = f.run(np.zeros((10, 3)), 0.1)
        >>> truth = np.tile([np.cos(0.0005), 0.0, 0.0, np.sin(0.0005)], (10, 1))     # 1 mrad about z
        >>> np.round(run.attitude_error(truth)[-1], 9)
        array([0.   , 0.   , 0.001])
        """
        est = _rotation_of(self.q_nb)
        return (est.inv() * _rotation_of(np.asarray(q_true_nb))).as_rotvec()


def _p0(p0: Any, sigma_attitude0: float | None, sigma_bias0: float | None, calibrate: bool,
        sigma_scale0: float | None, sigma_misalignment0: float | None) -> F64:
    n = 15 if calibrate else 6
    if p0 is not None:
        if any(v is not None for v in (sigma_attitude0, sigma_bias0, sigma_scale0, sigma_misalignment0)):
            raise InputError("give `p0` or the initial sigmas, not both", argument="p0")
        p = np.ascontiguousarray(p0, dtype=np.float64)
        if p.shape != (n, n):
            raise InputError(f"Expected `p0` of shape ({n}, {n}), got {p.shape}.", argument="p0")
        return p
    if sigma_attitude0 is None or sigma_bias0 is None:
        raise InputError(f"give `p0` ({n}, {n}) or both `sigma_attitude0` (rad) and `sigma_bias0` (rad/s)",
                         argument="p0")
    named = {"sigma_attitude0": sigma_attitude0, "sigma_bias0": sigma_bias0}
    if calibrate:
        if sigma_scale0 is None or sigma_misalignment0 is None:
            raise InputError("gyro calibration needs `sigma_scale0` and `sigma_misalignment0` (or `p0`)",
                             argument="sigma_scale0")
        named.update(sigma_scale0=sigma_scale0, sigma_misalignment0=sigma_misalignment0)
    for name, value in named.items():
        # squared below: a negative σ would pass as its magnitude, a zero one as a singular P0
        v = float(value)
        if not (np.isfinite(v) and v > 0.0):
            raise InputError(f"`{name}` is {v:g}; a standard deviation must be positive and finite", argument=name)
    d = [sigma_attitude0**2] * 3 + [sigma_bias0**2] * 3
    if calibrate:
        assert sigma_scale0 is not None and sigma_misalignment0 is not None  # checked above
        d += [sigma_scale0**2 if i % 4 == 0 else sigma_misalignment0**2 for i in range(9)]
    elif sigma_scale0 is not None or sigma_misalignment0 is not None:
        raise InputError("`sigma_scale0` and `sigma_misalignment0` need `calibrate=True`", argument="calibrate")
    return np.ascontiguousarray(np.diag(d))


class MEKF:
    """The multiplicative EKF (Lefferts, Markley & Shuster 1982) with gyro bias: global ``q_nb``, 6 error states
    (δθ_b, δβ_b), exact discrete Φ and Q of the angle/rate random-walk gyro model (``sigma_v`` rad/√s,
    ``sigma_u`` rad/s^1.5), Joseph-form updates from unit vectors and from a measured attitude, the error reset
    into the quaternion after each update.

    The initial covariance is ``p0`` (6×6) or ``sigma_attitude0`` (rad) and ``sigma_bias0`` (rad/s) per axis.
    ``calibrate=True`` adds the gyro's scale factors and misalignments M (ω̃ = (I + M)ω + β + η_v; 15 error states,
    M's entries row by row after the bias; ``m0`` the initial M, ``sigma_scale0`` and ``sigma_misalignment0``
    their initial σ, or a 15×15 ``p0``). ``form="ud"`` carries the covariance as U D Uᵀ (Bierman's updates,
    Thornton's time update) instead of the Joseph form: the same estimates to rounding.
    Linearization needs a start within a few tens of degrees: :meth:`from_vectors` starts from a static solution
    with its covariance (for a large initial error, e.g. 180°).

    >>> import numpy as np
    >>> from quatdyn.attitude import MEKF
    >>> f = MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.01, sigma_bias0=1e-4)
    >>> f.propagate([0.0, 0.0, 0.1], dt=1.0)     # 0.1 rad/s about z for a second
    >>> round(float(f.rotation.magnitude()), 12)
    0.1
    >>> u = f.update_vector([1.0, 0.0, 0.0], f.rotation.apply([1.0, 0.0, 0.0]), sigma=1e-3)
    >>> u.dof, round(u.nis, 12)
    (2, 0.0)
    """

    def __init__(self, q0_nb: Any, bias0_b: Any = (0.0, 0.0, 0.0), p0: Any = None, *, sigma_v: float,
                 sigma_u: float, sigma_attitude0: float | None = None, sigma_bias0: float | None = None,
                 calibrate: bool = False, m0: Any = None, sigma_scale0: float | None = None,
                 sigma_misalignment0: float | None = None, form: str = "joseph") -> None:
        q = np.ascontiguousarray(q0_nb, dtype=np.float64)
        b = np.ascontiguousarray(bias0_b, dtype=np.float64)
        if m0 is not None and not calibrate:
            raise InputError("`m0` needs `calibrate=True`", argument="m0")
        p = _p0(p0, sigma_attitude0, sigma_bias0, calibrate, sigma_scale0, sigma_misalignment0)
        m = None if m0 is None else np.ascontiguousarray(m0, dtype=np.float64)
        if form not in ("joseph", "ud"):
            raise InputError(f"unknown covariance form `{form}`; use 'joseph' or 'ud'", argument="form")
        self._core = _k.MekfCore(q, b, p, float(sigma_v), float(sigma_u), m, form == "ud")

    @classmethod
    def from_vectors(cls, body: Any, reference: Any, *, sigma: Any, sigma_v: float, sigma_u: float,
                     sigma_bias0: float, bias0_b: Any = (0.0, 0.0, 0.0), method: str = "quest",
                     calibrate: bool = False, sigma_scale0: float | None = None,
                     sigma_misalignment0: float | None = None) -> MEKF:
        """Starts from the static solution of simultaneous vector measurements and its covariance: no initial
        guess needed.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn import Rotation
        >>> from quatdyn.attitude import MEKF
        >>> truth = Rotation.from_euler("z", 180, degrees=True)                      # far from any initial guess
        >>> body = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
        >>> f = MEKF.from_vectors(body, truth.apply(body), sigma=[1e-3, 1e-3], sigma_v=1e-5, sigma_u=1e-8,
        ...                       sigma_bias0=1e-4)
        >>> np.round(np.degrees(f.rotation.magnitude()), 6)
        np.float64(180.0)
        """
        s = solve(method, body, reference, sigma=sigma)
        p0 = _p0(None, 1.0, sigma_bias0, calibrate, sigma_scale0, sigma_misalignment0)
        p0[:3, :3] = s.covariance
        return cls(s.q_nb, bias0_b, p0, sigma_v=sigma_v, sigma_u=sigma_u, calibrate=calibrate)

    @property
    def q_nb(self) -> F64:
        """The estimated attitude q_nb (w, x, y, z): body → reference frame n."""
        return self._core.q_nb()

    @property
    def rotation(self) -> Rotation:
        """The estimated attitude as a :class:`quatdyn.Rotation` (``rotation.apply(v_b)`` gives v_n)."""
        return _rotation_of(self.q_nb)

    @property
    def bias_b(self) -> F64:
        """The estimated gyro bias β_b (rad/s, body axes)."""
        return self._core.bias_b()

    @property
    def covariance(self) -> F64:
        """(n, n) over (δθ_b, δβ_b[, δm]), n = 6 or 15."""
        return self._core.covariance()

    @property
    def form(self) -> str:
        """'joseph' or 'ud': how the covariance is carried."""
        return "ud" if self._core.is_ud() else "joseph"

    @property
    def calibrates(self) -> bool:
        """Whether the filter estimates the gyro's scale factors and misalignments (15 error states instead of 6)."""
        return bool(self._core.n_states() == 15)

    @property
    def scale_misalignment(self) -> F64:
        """M (3, 3): scale factors on the diagonal, misalignments off it (zero without calibration)."""
        return self._core.scale_misalignment()

    def copy(self) -> MEKF:
        """An independent copy of the filter's state (estimate, covariance, noise model), e.g. to try an update.

        Examples
        --------
        >>> from quatdyn.attitude import MEKF
        >>> f = MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.01, sigma_bias0=1e-4)
        >>> g = f.copy()
        >>> g.propagate([0.0, 0.0, 0.1], 1.0)
        >>> f.q_nb, bool(g.q_nb[3] > 0)
        (array([1., 0., 0., 0.]), True)
        """
        new = MEKF.__new__(MEKF)
        new._core = self._core.copy()
        return new

    def __reduce__(self) -> tuple[Any, ...]:
        sv, su = self._core.noise()
        m = self.scale_misalignment if self.calibrates else None
        return (_rebuild, (self.q_nb, self.bias_b, self.covariance, sv, su, m, self.form))

    def __repr__(self) -> str:
        return f"MEKF(q_nb={np.round(self.q_nb, 6).tolist()}, bias_b={self.bias_b.tolist()})"

    def propagate(self, omega_meas_b: Any, dt: float) -> None:
        """Over ``dt`` (s) with the gyro sample ``omega_meas_b`` (rad/s, body axes) held constant.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import MEKF
        >>> f = MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.01, sigma_bias0=1e-4)
        >>> f.propagate([0.0, 0.0, 0.1], dt=1.0)
        >>> np.round(f.rotation.as_rotvec(), 12), bool(f.covariance[0, 0] > 1e-4)
        (array([0. , 0. , 0.1]), True)
        """
        self._core.propagate(np.ascontiguousarray(omega_meas_b, dtype=np.float64), float(dt))

    def update_vector(self, body: Any, reference: Any, sigma: float) -> Update:
        """A unit vector measured in body axes of the known unit direction ``reference`` (frame n), σ in rad.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import MEKF
        >>> f = MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.01, sigma_bias0=1e-4)
        >>> u = f.update_vector([1.0, 0.0, 0.0], [np.cos(0.001), np.sin(0.001), 0.0], sigma=1e-3)   # 1 mrad off
        >>> np.round(u.residual, 6), u.dof
        (array([ 0.   , -0.001,  0.   ]), 2)
        """
        r, nis, dof = self._core.update_vector(np.ascontiguousarray(body, dtype=np.float64),
                                               np.ascontiguousarray(reference, dtype=np.float64), float(sigma))
        return Update(r, nis, dof)

    def update_quaternion(self, q_meas_nb: Any, cov: Any) -> Update:
        """A measured attitude q̃_nb = q_nb ⊗ Exp(v) (w, x, y, z), v ~ N(0, ``cov``) in body axes (rad²; a scalar
        is σ² on every axis).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import MEKF
        >>> f = MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.01, sigma_bias0=1e-4)
        >>> u = f.update_quaternion([np.cos(0.0005), 0.0, 0.0, np.sin(0.0005)], np.eye(3) * 1e-8)
        >>> u.dof, np.round(f.rotation.as_rotvec(), 6)
        (3, array([0.   , 0.   , 0.001]))
        """
        c = np.asarray(cov, dtype=np.float64)
        c = np.eye(3) * float(c) if c.ndim == 0 else np.ascontiguousarray(c)
        r, nis, dof = self._core.update_quaternion(np.ascontiguousarray(q_meas_nb, dtype=np.float64), c)
        return Update(r, nis, dof)

    def run(self, gyro: Any, dt: float, *, vectors: tuple[Any, Any, Any] | None = None,
            star_tracker: tuple[Any, Any] | None = None, t0: float = 0.0) -> MEKFRun:
        """A whole run in one call (Rust, without the GIL). Sample k at t_k = t0 + k·dt: the measurements at
        t_k, the posterior recorded, then propagation with ``gyro[k]`` (N, 3) over dt. ``vectors`` =
        (body (N, M, 3), reference (N, M, 3) or (M, 3), sigma (M,)), or for one vector per sample (body (N, 3),
        reference (N, 3) or (3,), sigma); ``star_tracker`` = (q_nb (N, 4), cov
        (3, 3)); a row starting with NaN is a missing measurement. The filter ends at t0 + N·dt; on an error it
        is left as it was.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import MEKF, simulate_gyro
        >>> gyro, bias = simulate_gyro(np.tile([0.0, 0.0, 0.01], (600, 1)), 0.1, sigma_v=1e-5, sigma_u=1e-8,
        ...                            bias0_b=[1e-4, 0.0, 0.0], seed=3)
        >>> f = MEKF([1.0, 0.0, 0.0, 0.0], sigma_v=1e-5, sigma_u=1e-8, sigma_attitude0=0.01, sigma_bias0=1e-3)
        >>> q_true = np.column_stack([np.cos(0.0005 * np.arange(600)), np.zeros((600, 2)), np.sin(0.0005 * np.arange(600))])
        >>> run = f.run(gyro, 0.1, star_tracker=(q_true, 1e-8))
        >>> bool(abs(run.bias_b[-1, 0] - 1e-4) < 3 * run.sigma_bias[-1, 0])        # the bias found within 3σ
        True
        """
        g = np.ascontiguousarray(gyro, dtype=np.float64)
        if g.ndim != 2 or g.shape[1] != 3:
            raise InputError(f"Expected `gyro` of shape (N, 3), got {g.shape}.", argument="gyro")
        n = g.shape[0]
        kw: dict[str, Any] = {}
        if vectors is not None:
            vb = np.ascontiguousarray(vectors[0], dtype=np.float64)
            vr = np.asarray(vectors[1], dtype=np.float64)
            if vb.ndim == 2 and vb.shape[0] == n:
                # one vector per sample, (N, 3): M = 1; its reference (N, 3) per sample or (3,) for all
                vb = vb[:, None, :]
                vr = vr[:, None, :] if vr.ndim == 2 and vr.shape[0] == n else vr
            if vr.ndim in (1, 2) and vb.ndim == 3 and vr.shape[-1:] == (3,) and vr.shape[:-1] in ((), vb.shape[1:2]):
                vr = np.broadcast_to(vr, vb.shape)
            kw.update(vec_body=vb, vec_reference=np.ascontiguousarray(vr),
                      vec_sigma=np.ascontiguousarray(np.atleast_1d(np.asarray(vectors[2], dtype=np.float64))))
        if star_tracker is not None:
            c = np.asarray(star_tracker[1], dtype=np.float64)
            c = np.eye(3) * float(c) if c.ndim == 0 else c
            kw.update(st_q=np.ascontiguousarray(star_tracker[0], dtype=np.float64), st_cov=np.ascontiguousarray(c))
        q, b, p, m, nv, ns = self._core.run(g, float(dt), **kw)
        return MEKFRun(np.asarray(t0 + dt * np.arange(n), dtype=np.float64), q, b, p, nv, ns,
                       m if self.calibrates else None)


def _rebuild(q: F64, b: F64, p: F64, sv: float, su: float, m: F64 | None = None, form: str = "joseph") -> MEKF:
    return MEKF(q, b, p, sigma_v=sv, sigma_u=su, calibrate=m is not None, m0=m, form=form)


def _rng(seed: Any) -> np.random.Generator:
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def simulate_gyro(omega_b: Any, dt: float, *, sigma_v: float, sigma_u: float, bias0_b: Any = (0.0, 0.0, 0.0),
                  scale_misalignment: Any = None, seed: Any = None) -> tuple[F64, F64]:
    """Gyro samples for true body rates ``omega_b`` (N, 3) at interval ``dt``: the gyro's mean rate over each interval under the ARW/RRW
    model (the mean of a Wiener bias over [t_k, t_k+1] is its endpoints' midpoint plus a Brownian-bridge term of
    variance σ_u² dt/12; white noise averages to variance σ_v²/dt): β_{k+1} = β_k + σ_u √dt·N, ω̃_k = ω_k + ½(β_{k+1} + β_k) + √(σ_v²/dt + σ_u² dt/12)·N.
    With ``scale_misalignment`` M (3, 3) the rate is read as (I + M)ω. Returns (ω̃ (N, 3), the true bias β_k
    (N, 3)). ``seed``: an int or a numpy Generator.

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn.attitude import simulate_gyro
    >>> gyro, bias = simulate_gyro(np.zeros((1000, 3)), 0.1, sigma_v=1e-4, sigma_u=0.0, bias0_b=[1e-3, 0, 0], seed=1)
    >>> gyro.shape, bool(abs(gyro[:, 0].mean() - 1e-3) < 1e-4), float(bias[0, 0])
    ((1000, 3), True, 0.001)
    """
    w = np.asarray(omega_b, dtype=np.float64)
    if w.ndim != 2 or w.shape[1] != 3:
        raise InputError(f"Expected `omega_b` of shape (N, 3), got {w.shape}.", argument="omega_b")
    if not (dt > 0 and np.isfinite(dt)):
        raise InputError("`dt` must be positive and finite (s)", argument="dt")
    if not (sigma_v >= 0 and sigma_u >= 0):
        raise InputError("`sigma_v` and `sigma_u` must be ≥ 0", argument="sigma_v")
    rng = _rng(seed)
    n = w.shape[0]
    steps = sigma_u * np.sqrt(dt) * rng.standard_normal((n, 3))
    bias = np.asarray(bias0_b, dtype=np.float64) + np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])
    white = np.sqrt(sigma_v**2 / dt + sigma_u**2 * dt / 12.0) * rng.standard_normal((n, 3))
    if scale_misalignment is not None:
        m = np.asarray(scale_misalignment, dtype=np.float64)
        if m.shape != (3, 3) or not np.all(np.isfinite(m)):
            raise InputError("`scale_misalignment` must be a finite (3, 3) matrix", argument="scale_misalignment")
        w = w @ (np.eye(3) + m).T
    return w + 0.5 * (bias[1:] + bias[:-1]) + white, bias[:-1]


def simulate_star_tracker(q_nb: Any, *, sigma_cross: float, sigma_boresight: float, q_bs: Any = (1.0, 0, 0, 0),
                          seed: Any = None) -> tuple[F64, F64]:
    """Measured attitudes q̃_nb = q_nb ⊗ Exp(v) for true ``q_nb`` (N, 4) (w, x, y, z): v is noise of σ
    ``sigma_cross`` about the sensor's x and y axes and ``sigma_boresight`` about its boresight z (rad), the
    sensor frame s mounted by ``q_bs``. Returns (q̃ (N, 4), its covariance in body axes (3, 3)).

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn.attitude import simulate_star_tracker
    >>> q, cov = simulate_star_tracker(np.tile([1.0, 0, 0, 0], (500, 1)), sigma_cross=1e-5, sigma_boresight=1e-4, seed=2)
    >>> q.shape, np.sqrt(np.diag(cov))                                           # boresight +z in body axes here
    ((500, 4), array([1.e-05, 1.e-05, 1.e-04]))
    """
    q = np.asarray(q_nb, dtype=np.float64)
    rng = _rng(seed)
    cov_s = np.diag([sigma_cross**2, sigma_cross**2, sigma_boresight**2])
    m_bs = _rotation_of(np.asarray(q_bs, dtype=np.float64)).as_matrix()
    cov_b = m_bs @ cov_s @ m_bs.T
    v_s = rng.standard_normal(q.shape[:-1] + (3,)) * np.sqrt(np.diag(cov_s))
    v_b = v_s @ m_bs.T
    meas = _rotation_of(q) * Rotation.from_rotvec(v_b)
    return meas.as_quat(scalar_first=True), cov_b


def simulate_vectors(q_nb: Any, reference: Any, sigma: Any, *, seed: Any = None) -> F64:
    """Body measurements of unit ``reference`` directions (M, 3) or (N, M, 3) for true ``q_nb`` (N, 4): the
    QUEST model, noise of σ (rad, per sensor (M,)) per axis perpendicular to the true direction, renormalized.
    Returns (N, M, 3).

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn.attitude import simulate_vectors
    >>> b = simulate_vectors(np.tile([1.0, 0, 0, 0], (5, 1)), [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], [1e-3, 1e-3], seed=4)
    >>> b.shape, np.round(np.linalg.norm(b, axis=-1), 12)[0]
    ((5, 2, 3), array([1., 1.]))
    """
    q = np.asarray(q_nb, dtype=np.float64)
    r = np.asarray(reference, dtype=np.float64)
    n = q.shape[0]
    r = np.broadcast_to(r, (n,) + r.shape[-2:])
    s = np.atleast_1d(np.asarray(sigma, dtype=np.float64))
    rot = _rotation_of(q)
    b = np.stack([rot.apply(r[:, j], inverse=True) for j in range(r.shape[1])], axis=1)
    noise = _rng(seed).standard_normal(b.shape) * s[None, :, None]
    noise -= np.sum(noise * b, axis=-1, keepdims=True) * b
    out = b + noise
    return out / np.linalg.norm(out, axis=-1, keepdims=True)


def _quat_rows(q: Any, name: str) -> F64:
    a = f64(q, name)
    if a.shape[-1:] != (4,):
        raise InputError(f"Expected `{name}` of shape (..., 4), scalar first (w, x, y, z); got {a.shape}.",
                         argument=name)
    n = np.linalg.norm(a, axis=-1)
    if not np.all(np.isfinite(n)) or np.any(n == 0):
        raise InputError(f"`{name}` holds zero or non-finite quaternions", argument=name)
    return a / n[..., None]


def _hamilton(p: F64, q: F64) -> F64:
    """p ⊗ q, scalar first (seed 000's product, ij = k)."""
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack([pw * qw - px * qx - py * qy - pz * qz, pw * qx + px * qw + py * qz - pz * qy,
                     pw * qy - px * qz + py * qw + pz * qx, pw * qz + px * qy - py * qx + pz * qw], axis=-1)


class TangentNormal:
    """A normal distribution of attitude on SO(3) in the tangent space at ``mean``: q = mean ⊗ Exp(δθ_b),
    δθ_b ~ N(0, ``cov``) (rad², body axes: the conventions' attitude error).

    >>> import numpy as np
    >>> from quatdyn.attitude import TangentNormal
    >>> d = TangentNormal([1.0, 0, 0, 0], np.diag([1e-4, 4e-4, 1e-6]))
    >>> pts, wm, wc = d.sigma_points()
    >>> pts.shape, round(float(wm.sum()), 12)
    ((7, 4), 1.0)
    """

    def __init__(self, mean_nb: Any, cov: Any) -> None:
        self.mean_nb = _quat_rows(mean_nb, "mean_nb").reshape(4)
        c = np.array(cov, dtype=np.float64)
        if c.shape != (3, 3) or not np.all(np.isfinite(c)) or not np.allclose(c, c.T, rtol=1e-9, atol=0):
            raise InputError("`cov` must be a finite symmetric (3, 3) matrix (rad²)", argument="cov")
        try:
            self._chol = np.linalg.cholesky(c)
        except np.linalg.LinAlgError:
            raise InputError("`cov` must be positive definite", argument="cov") from None
        self.cov = c

    @property
    def rotation(self) -> Rotation:
        """The mean attitude as a :class:`quatdyn.Rotation`."""
        return _rotation_of(self.mean_nb)

    def __repr__(self) -> str:
        return f"TangentNormal(mean_nb={self.mean_nb.tolist()}, sigma={np.sqrt(np.diag(self.cov)).tolist()})"

    def _at(self, dtheta: F64) -> F64:
        d = Rotation.from_rotvec(dtheta).as_quat(scalar_first=True)
        return _hamilton(np.broadcast_to(self.mean_nb, d.shape), d)

    def sample(self, n: int, *, seed: Any = None) -> F64:
        """(n, 4) quaternions q_nb (w, x, y, z).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import TangentNormal
        >>> d = TangentNormal([1.0, 0, 0, 0], np.diag([1e-4, 4e-4, 1e-6]))
        >>> q = d.sample(20000, seed=5)
        >>> np.round(np.std(d.errors(q), axis=0), 3)                       # σ of δθ_b per axis (rad)
        array([0.01 , 0.02 , 0.001])
        """
        return self._at(_rng(seed).standard_normal((int(n), 3)) @ self._chol.T)

    def sigma_points(self, alpha: float = 1.0, beta: float = 0.0, kappa: float = 0.0) -> tuple[F64, F64, F64]:
        """The 2·3 + 1 unscented sigma points mean ⊗ Exp(±√(3 + λ)·Lᵢ), λ = α²(3 + κ) − 3, L the Cholesky factor
        of ``cov`` (Julier & Uhlmann 1997; weights as Wan & van der Merwe 2000): (points (7, 4), mean weights,
        covariance weights).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import TangentNormal
        >>> pts, wm, wc = TangentNormal([1.0, 0, 0, 0], np.eye(3) * 1e-4).sigma_points()
        >>> pts.shape, np.round(wm, 6)
        ((7, 4), array([0.      , 0.166667, 0.166667, 0.166667, 0.166667, 0.166667,
               0.166667]))
        """
        lam = alpha**2 * (3 + kappa) - 3
        cols = np.sqrt(3 + lam) * self._chol.T
        d = np.vstack([np.zeros(3), cols, -cols])
        wm = np.full(7, 0.5 / (3 + lam))
        wc = wm.copy()
        wm[0] = lam / (3 + lam)
        wc[0] = wm[0] + 1 - alpha**2 + beta
        return self._at(d), wm, wc

    def errors(self, q_nb: Any) -> F64:
        """δθ_b = Log(mean* ⊗ q) of attitudes (…, 4), rad.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import TangentNormal
        >>> d = TangentNormal([1.0, 0, 0, 0], np.eye(3) * 1e-4)
        >>> np.round(d.errors([[np.cos(0.005), 0.0, np.sin(0.005), 0.0]]), 9)          # 10 mrad about y
        array([[0.  , 0.01, 0.  ]])
        """
        q = _quat_rows(q_nb, "q_nb")
        return (self.rotation.inv() * _rotation_of(q)).as_rotvec()

    @classmethod
    def fit(cls, q_nb: Any, iterations: int = 10) -> TangentNormal:
        """The intrinsic mean (Gauss–Newton on Σ Log(mean* ⊗ qᵢ) = 0 from the chordal mean) and the sample
        covariance of the errors there.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import TangentNormal
        >>> d = TangentNormal([0.6, 0.8, 0.0, 0.0], np.diag([1e-4, 4e-4, 9e-4]))
        >>> e = TangentNormal.fit(d.sample(20000, seed=6))
        >>> np.round(e.mean_nb, 3), np.round(np.sqrt(np.diag(e.cov)), 3)
        (array([ 0.6,  0.8, -0. ,  0. ]), array([0.01, 0.02, 0.03]))
        """
        q = _quat_rows(q_nb, "q_nb")
        if q.ndim != 2 or q.shape[0] < 4:
            raise InputError("fit needs at least 4 quaternions (n, 4)", argument="q_nb")
        mean = _rotation_of(q).mean()
        for _ in range(iterations):
            step = (mean.inv() * _rotation_of(q)).as_rotvec().mean(axis=0)
            mean = mean * Rotation.from_rotvec(step)
            if np.linalg.norm(step) < 1e-15:
                break
        d = (mean.inv() * _rotation_of(q)).as_rotvec()
        return cls(mean.as_quat(scalar_first=True), np.cov(d.T))


class Bingham:
    """The Bingham distribution on unit quaternions (Bingham 1974; seed 001's Kunze & Schaeben 2004):
    p(q) = exp(qᵀ M diag(z) Mᵀ q) / F(z) with respect to the surface measure of S³ (its area is 2π²), q and −q alike.
    ``m`` (4, 4) orthogonal, its columns scalar-first quaternions; ``z`` (4,), shifted so that max z = 0 (the mode
    is the column of M with z = 0).

    F(z) and the moments E[(Mᵀq)ᵢ²] come from an exact one-dimensional integral (the S³ integral reduced by two
    Bessel integrals, adaptive Gauss–Kronrod; `quatdyn_est::attitude::bingham`): they agree with a
    three-dimensional quadrature over S³ to 1e-15 relative. Sampling is the angular-central-Gaussian rejection
    of Kent, Ganeiber & Mardia (2018); the fit is maximum likelihood (the scatter matrix's eigenvectors, and z
    solving E_z[qᵢ²] = its eigenvalues).

    >>> import numpy as np
    >>> from quatdyn.attitude import Bingham
    >>> b = Bingham(np.eye(4), [0.0, 0.0, 0.0, 0.0])           # the uniform distribution on S³
    >>> round(b.normalizer / (2 * np.pi**2), 12)
    1.0
    """

    def __init__(self, m: Any, z: Any) -> None:
        mm = np.array(m, dtype=np.float64)
        zz = np.array(z, dtype=np.float64)
        if mm.shape != (4, 4) or not np.allclose(mm.T @ mm, np.eye(4), atol=1e-9):
            raise InputError("`m` must be an orthogonal (4, 4) matrix", argument="m")
        if zz.shape != (4,) or not np.all(np.isfinite(zz)):
            raise InputError("`z` must be 4 finite numbers", argument="z")
        self.m = mm
        self.z = zz - zz.max()
        self.log_normalizer, mom = _k.bingham_log_normalizer(self.z.tolist())
        self._moments = np.array(mom)

    @property
    def normalizer(self) -> float:
        """F(z), the normalizing constant (with respect to the surface measure of S³)."""
        return float(np.exp(self.log_normalizer))

    @property
    def mode(self) -> F64:
        """The most likely quaternion (w, x, y, z) (and its negative)."""
        return self.m[:, int(np.argmax(self.z))].copy()

    @property
    def scatter(self) -> F64:
        """E[q qᵀ] = M diag(E[(Mᵀq)ᵢ²]) Mᵀ."""
        return (self.m * self._moments) @ self.m.T

    def __repr__(self) -> str:
        return f"Bingham(z={self.z.tolist()}, mode={np.round(self.mode, 6).tolist()})"

    def log_pdf(self, q: Any) -> F64:
        """log p(q) for quaternions (..., 4), normalized first; q and −q alike.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import Bingham
        >>> b = Bingham(np.eye(4), [0.0, -10.0, -10.0, -10.0])              # concentrated about the identity
        >>> bool(b.log_pdf([1.0, 0, 0, 0]) > b.log_pdf([0.0, 1.0, 0, 0])), bool(b.log_pdf([-1.0, 0, 0, 0]) == b.log_pdf([1.0, 0, 0, 0]))
        (True, True)
        """
        x = _quat_rows(q, "q") @ self.m
        return np.asarray(np.sum(self.z * x * x, axis=-1) - self.log_normalizer)

    def pdf(self, q: Any) -> F64:
        """p(q) for quaternions (..., 4), normalized first.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import Bingham
        >>> round(float(Bingham(np.eye(4), [0.0, 0.0, 0.0, 0.0]).pdf([0.5, 0.5, 0.5, 0.5]) * 2 * np.pi**2), 12)   # uniform: 1/(2π²)
        1.0
        """
        return np.exp(self.log_pdf(q))

    def sample(self, n: int, *, seed: Any = None) -> F64:
        """(n, 4) quaternions: ACG-envelope rejection (Kent, Ganeiber & Mardia 2018, §3): with A = −M diag(z) Mᵀ
        (eigenvalues λᵢ = −zᵢ ≥ 0) and b solving Σ 1/(b + 2λᵢ) = 1, draw x = y/‖y‖, y ~ N(0, Ω⁻¹), Ω = I + 2A/b,
        and accept with probability exp(−xᵀAx)·(xᵀΩx)²·e^{(4 − b)/2}·(b/4)².

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import Bingham
        >>> b = Bingham(np.eye(4), [0.0, -50.0, -50.0, -200.0])
        >>> q = b.sample(20000, seed=7)
        >>> np.round(np.mean(q**2, axis=0), 3)                        # E[qᵢ²] ≈ the distribution's own moments
        array([0.977, 0.01 , 0.01 , 0.003])
        >>> np.round(np.diag(b.scatter), 3)
        array([0.977, 0.01 , 0.01 , 0.003])
        """
        rng = _rng(seed)
        lam = -self.z
        lo, hi = 1e-12, 4.0
        for _ in range(200):
            b = 0.5 * (lo + hi)
            if np.sum(1.0 / (b + 2 * lam)) > 1.0:
                lo = b
            else:
                hi = b
        b = 0.5 * (lo + hi)
        omega_diag = 1.0 + 2.0 * lam / b               # in the M frame
        log_m = 0.5 * (4 - b) + 2.0 * np.log(b / 4.0)
        out: list[F64] = []
        have, n = 0, int(n)
        while have < n:
            k = max(64, int(1.3 * (n - have)) + 16)
            y = rng.standard_normal((k, 4)) / np.sqrt(omega_diag)
            x = y / np.linalg.norm(y, axis=1, keepdims=True)
            log_ratio = np.sum(self.z * x * x, axis=1) + 2.0 * np.log(np.sum(omega_diag * x * x, axis=1)) + log_m
            keep = x[np.log(rng.uniform(size=k)) < log_ratio]
            out.append(keep)
            have += keep.shape[0]
        return np.vstack(out)[:n] @ self.m.T

    @classmethod
    def fit(cls, q: Any) -> Bingham:
        """Maximum likelihood from samples (n, 4).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import Bingham
        >>> b = Bingham(np.eye(4), [0.0, -50.0, -100.0, -200.0])
        >>> e = Bingham.fit(b.sample(50000, seed=8))
        >>> np.round(np.sort(e.z)[::-1] / 10) * 10                      # z recovered (to sampling error)
        array([   0.,  -50., -100., -200.])
        """
        x = _quat_rows(q, "q")
        if x.ndim != 2 or x.shape[0] < 4:
            raise InputError("fit needs at least 4 quaternions (n, 4)", argument="q")
        s, m = np.linalg.eigh(x.T @ x / x.shape[0])
        s = np.clip(s, 0.0, None)  # rounding can leave a zero eigenvalue slightly negative
        return cls(m, _k.bingham_fit_z((s / s.sum()).tolist()))

    @classmethod
    def from_tangent_normal(cls, d: TangentNormal) -> Bingham:
        """The concentrated-limit match: q = mean ⊗ Exp(δθ) ≈ mean + mean ⊗ (0, δθ/2), so along the tangent
        directions mean ⊗ (0, vᵢ) (vᵢ, λᵢ the eigenpairs of cov) the exponent −(δθ·vᵢ)²/(2λᵢ) is zᵢ(qᵀtᵢ)² with
        zᵢ = −2/λᵢ.

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import Bingham, TangentNormal
        >>> b = Bingham.from_tangent_normal(TangentNormal([1.0, 0, 0, 0], np.diag([1e-4, 4e-4, 1e-6])))
        >>> b.mode, np.round(np.sort(b.z), 1)                     # zᵢ = −2/λᵢ
        (array([1., 0., 0., 0.]), array([-2000000.,   -20000.,    -5000.,        0.]))
        """
        lam, v = np.linalg.eigh(d.cov)
        pure = np.hstack([np.zeros((3, 1)), v.T])
        cols = _hamilton(np.broadcast_to(d.mean_nb, (3, 4)), pure)
        m = np.column_stack([cols[0], cols[1], cols[2], d.mean_nb])
        return cls(m, np.concatenate([-2.0 / lam, [0.0]]))

    def to_tangent_normal(self) -> TangentNormal:
        """The inverse of :meth:`from_tangent_normal` (meaningful when the distribution is concentrated).

        Examples
        --------
        >>> import numpy as np
        >>> from quatdyn.attitude import Bingham, TangentNormal
        >>> d = TangentNormal([1.0, 0, 0, 0], np.diag([1e-4, 4e-4, 1e-6]))
        >>> np.round(Bingham.from_tangent_normal(d).to_tangent_normal().cov / 1e-4, 9)
        array([[1.  , 0.  , 0.  ],
               [0.  , 4.  , 0.  ],
               [0.  , 0.  , 0.01]])
        """
        k = int(np.argmax(self.z))
        mean = self.m[:, k]
        others = [i for i in range(4) if i != k]
        conj = mean * np.array([1.0, -1.0, -1.0, -1.0])
        v = _hamilton(np.broadcast_to(conj, (3, 4)), self.m[:, others].T)[:, 1:]
        lam = -2.0 / self.z[others]
        return TangentNormal(mean, (v.T * lam) @ v)
