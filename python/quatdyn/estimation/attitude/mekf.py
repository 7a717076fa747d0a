"""The multiplicative EKF of attitude and gyro bias (Markley & Crassidis 2014, §6.2), Joseph or U-D, and its runs."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from quatdyn import _quatdyn as _k
from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError
from quatdyn.estimation.attitude._common import F64, _rotation_of
from quatdyn.estimation.attitude.wahba import quest, solve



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
        from quatdyn._core.tables import WXYZ, XYZ, frame, product_units

        states = ["rad"] * 3 + ["rad/s"] * 3 + ["1"] * (self.covariance.shape[1] - 6)
        return frame([("t", self.t, "s", None), ("q_nb", self.q_nb, "1", WXYZ), ("bias_b", self.bias_b, "rad/s", XYZ),
                      ("covariance", self.covariance, product_units(states), None),
                      ("nis_vectors", self.nis_vectors, "1", None), ("nis_star_tracker", self.nis_star_tracker, "1", None),
                      ("scale_misalignment", self.scale_misalignment, "1", None)], "MEKFRun.to_pandas",
                     frames="q_nb: body → reference n; bias_b: gyro bias in body axes")

    def _repr_html_(self) -> str:
        """Jupyter's view: the span, the final estimate and its 1σ."""
        from quatdyn._core.tables import html_table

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
