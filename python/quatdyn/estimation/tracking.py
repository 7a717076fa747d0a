"""quatdyn.tracking: Kalman filters in four numerical forms, the EKF on the same forms, a whole-track batch call with
RTS smoothing, motion models, consistency statistics and seed 001's radar tracker.

Forms (``method``): "conventional" (P⁺ = (I − KH)P⁻), "joseph" (Joseph's stabilized form), "ud" (U-D-Uᵀ: Bierman
measurement update after whitening a correlated R, Thornton time update) and "srif" (square-root information
filter by Householder triangularization; unknown initial components allowed through
:meth:`KalmanFilter.from_information`). All give the same answer on well-conditioned problems (to 1e-10 against
FilterPy in the tests) and differ when the arithmetic is hard: see docs/tracking.md.

Examples
--------
>>> import numpy as np
>>> import quatdyn.tracking as tr
>>> F, Q = tr.constant_velocity(1.0, 1e-3)
>>> zs = np.arange(10.0) + 0.1 * np.random.default_rng(0).standard_normal(10)
>>> fits = [tr.run([0.0, 1.0], np.eye(2), F, Q, [[1.0, 0.0]], [[0.01]], zs, method=m).x[-1] for m in tr.METHODS]
>>> bool(np.allclose(fits, fits[0], atol=1e-10))                  # the four forms agree
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import floats
from quatdyn.errors import InputError

__all__ = ["METHODS", "ExtendedKalmanFilter", "KalmanFilter", "RadarTracker", "TrackResult", "chi2_bounds",
           "constant_acceleration", "constant_velocity", "nees", "run", "singer", "van_loan"]

F64 = NDArray[np.float64]
#: the numerical forms of the Kalman filter (``method`` of :class:`KalmanFilter` and :func:`run`)
METHODS = ("conventional", "joseph", "ud", "srif")


def _m(a: ArrayLike, name: str = "matrix") -> F64:
    return np.ascontiguousarray(np.atleast_2d(floats(a, name)))


def _v(a: ArrayLike, name: str = "vector") -> F64:
    return np.ascontiguousarray(np.atleast_1d(floats(a, name)))


class KalmanFilter:
    """Linear Kalman filter x_{k+1} = F x_k + w (w ~ N(0, Q)), z = H x + v (v ~ N(0, R)).

    ``predict(F, Q)`` and ``update(z, H, R)``; ``x`` and ``P`` on request (U-D: U D Uᵀ; SRIF: R̃⁻¹R̃⁻ᵀ), and of the
    last update ``nis``, ``innovation`` (ν = z − Hx⁻) and ``S`` (HP⁻Hᵀ + R).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.tracking as tr
    >>> F, Q = tr.constant_velocity(1.0, 0.01)                      # [position, velocity], dt = 1 s
    >>> kf = tr.KalmanFilter([0.0, 1.0], np.diag([100.0, 1.0]), method="ud")
    >>> kf.predict(F, Q)
    >>> nis = kf.update([1.2], [[1.0, 0.0]], [[0.25]])
    >>> np.round(kf.x, 6), round(nis, 6)
    (array([1.199506, 1.001985]), 0.000395)
    """

    __slots__ = ("_core",)

    def __init__(self, x0: ArrayLike, P0: ArrayLike, *, method: str = "joseph") -> None:
        if method not in METHODS:
            raise InputError(f"unknown method {method!r}; use one of {', '.join(METHODS)}")
        self._core = _k.KalmanCore(_v(x0, "x0"), _m(P0, "P0"), method)

    @classmethod
    def from_information(cls, R0: ArrayLike, z0: ArrayLike) -> KalmanFilter:
        """A square-root information filter from R̃₀ (R̃₀ᵀR̃₀ = P₀⁻¹; zero rows = no information, infinite variance)
        and z̃₀ = R̃₀ x₀. ``x``/``P`` raise ValueError until every component is determined.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.tracking as tr
        >>> kf = tr.KalmanFilter.from_information(np.zeros((2, 2)), np.zeros(2))    # no prior at all
        >>> round(kf.update([3.0], [[1.0, 0.0]], [[1.0]]), 12)   # the first information: nothing to contradict
        0.0
        >>> round(kf.update([5.0], [[0.0, 1.0]], [[4.0]]), 12)
        0.0
        >>> kf.x, kf.P
        (array([3., 5.]), array([[1., 0.],
               [0., 4.]]))
        """
        obj = cls.__new__(cls)
        obj._core = _k.KalmanCore.from_information(_m(R0, "R0"), _v(z0, "z0"))
        return obj

    @property
    def method(self) -> str:
        """The numerical form: "conventional", "joseph", "ud" or "srif" (:data:`METHODS`)."""
        return str(self._core.method)

    def predict(self, F: ArrayLike, Q: ArrayLike) -> None:
        """The time update x⁻ = F x, P⁻ = F P Fᵀ + Q (in the filter's form).

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.tracking as tr
        >>> kf = tr.KalmanFilter([0.0, 1.0], np.eye(2))
        >>> kf.predict([[1.0, 1.0], [0.0, 1.0]], np.zeros((2, 2)))
        >>> kf.x, kf.P
        (array([1., 1.]), array([[2., 1.],
               [1., 1.]]))
        """
        self._core.predict(_m(F, "F"), _m(Q, "Q"))

    def update(self, z: ArrayLike, H: ArrayLike, R: ArrayLike) -> float:
        """Measurement update; returns the NIS νᵀS⁻¹ν.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.tracking as tr
        >>> kf = tr.KalmanFilter([0.0], [[1.0]])
        >>> kf.update([2.0], [[1.0]], [[1.0]])                  # ν = 2, S = 2: NIS = 2
        2.0
        >>> kf.x, kf.P                                          # equal weights: halfway, half the variance
        (array([1.]), array([[0.5]]))
        """
        return float(self._core.update(_v(z, "z"), _m(H, "H"), _m(R, "R")))

    @property
    def x(self) -> F64:
        """The state estimate (a copy); settable, as the EKF does after its time update."""
        return self._core.x()

    @x.setter
    def x(self, value: ArrayLike) -> None:
        self._core.set_x(_v(value, "x"))

    @property
    def P(self) -> F64:
        """The state covariance, formed from the filter's factors (U D Uᵀ for "ud", R̃⁻¹R̃⁻ᵀ for "srif")."""
        return self._core.P()

    def _last(self) -> tuple[F64, F64, float]:
        last = self._core.last_update()
        if last is None:
            raise InputError("no measurement update yet")
        return last

    @property
    def nis(self) -> float:
        """The normalized innovation squared νᵀS⁻¹ν of the last update (χ² with m degrees of freedom when consistent)."""
        return float(self._last()[2])

    @property
    def innovation(self) -> F64:
        """The last update's innovation ν = z − H x⁻."""
        return self._last()[0]

    @property
    def S(self) -> F64:
        """The last update's innovation covariance S = H P⁻ Hᵀ + R."""
        return self._last()[1]

    @property
    def ud(self) -> tuple[F64, F64]:
        """(U, d) of the U-D form."""
        out = self._core.ud()
        if out is None:
            raise AttributeError("only the 'ud' form has U-D factors")
        return out

    @property
    def information(self) -> tuple[F64, F64]:
        """(R̃, z̃) of the SRIF."""
        out = self._core.information()
        if out is None:
            raise AttributeError("only the 'srif' form has an information square root")
        return out


@dataclass
class TrackResult:
    """Output of :func:`run`: filtered ``x`` (N, n) and ``P`` (N, n, n), ``innovation`` (N, m), ``nis`` (N,), and
    the RTS-smoothed ``x_smooth``/``P_smooth`` when asked for.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.tracking as tr
    >>> F, Q = tr.constant_velocity(1.0, 1e-4)
    >>> res = tr.run([0.0, 0.0], np.eye(2) * 100.0, F, Q, [[1.0, 0.0]], [[1.0]], np.arange(1.0, 21.0), smooth=True)
    >>> np.round(res.x[-1], 3), res.x_smooth.shape
    (array([20.,  1.]), (20, 2))
    """

    x: F64
    P: F64
    innovation: F64
    nis: F64
    x_smooth: F64 | None = None
    P_smooth: F64 | None = None

    def to_pandas(self) -> Any:
        """One row per step: ``x_<i>``, ``P_<i>_<j>``, ``innovation_<j>``, ``nis`` and, when smoothed,
        ``x_smooth_<i>``, ``P_smooth_<i>_<j>``. The state's units are the model's (``.attrs['units']`` leaves
        them empty); the NIS is dimensionless. Needs pandas.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.tracking as tr
        >>> F, Q = tr.constant_velocity(1.0, 1e-4)
        >>> df = tr.run([0.0, 0.0], np.eye(2), F, Q, [[1.0, 0.0]], [[1.0]], [1.0, 2.0, 3.0]).to_pandas()
        >>> list(df.columns)
        ['x_0', 'x_1', 'P_0_0', 'P_0_1', 'P_1_0', 'P_1_1', 'innovation_0', 'nis']
        """
        from quatdyn._core.tables import frame

        return frame([("x", self.x, "", None), ("P", self.P, "", None), ("innovation", self.innovation, "", None),
                      ("nis", self.nis, "1", None), ("x_smooth", self.x_smooth, "", None),
                      ("P_smooth", self.P_smooth, "", None)], "TrackResult.to_pandas")

    def _repr_html_(self) -> str:
        """Jupyter's view: steps, final estimate and its 1σ, the mean NIS against its degrees of freedom."""
        from quatdyn._core.tables import html_table

        nis = self.nis[np.isfinite(self.nis)]
        rows = [("steps", float(len(self.x)), ""), ("final x", self.x[-1], ""),
                ("final 1σ", np.sqrt(np.diagonal(self.P[-1])), ""),
                ("mean NIS", float(nis.mean()) if nis.size else math.nan, f"χ² with {self.innovation.shape[1]} dof")]
        return html_table(f"<b>TrackResult</b>{' (smoothed)' if self.x_smooth is not None else ''}", rows)


def run(x0: ArrayLike, P0: ArrayLike, F: ArrayLike, Q: ArrayLike, H: ArrayLike, R: ArrayLike, zs: ArrayLike, *,
        method: str = "joseph", smooth: bool = False) -> TrackResult:
    """A whole track in one call: for each row of ``zs`` predict with (F, Q), then update with (z, H, R); a row of
    NaNs is a missed measurement (predict only). ``smooth=True`` adds the Rauch–Tung–Striebel smoother.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.tracking as tr
    >>> F, Q = tr.constant_velocity(1.0, 1e-4)
    >>> z = np.array([1.0, 2.0, np.nan, 4.0])                 # the third measurement missed
    >>> res = tr.run([0.0, 1.0], np.eye(2), F, Q, [[1.0, 0.0]], [[0.01]], z)
    >>> np.round(res.x[:, 0], 3), np.isnan(res.nis[2])
    (array([1., 2., 3., 4.]), np.True_)
    """
    if method not in METHODS:
        raise InputError(f"unknown method {method!r}; use one of {', '.join(METHODS)}")
    z = np.ascontiguousarray(np.asarray(zs, dtype=np.float64))
    if z.ndim == 1:
        z = z[:, None]
    x, p, inn, nis, sm = _k.kf_run(_v(x0), _m(P0), method, _m(F), _m(Q), _m(H), _m(R), z, smooth)
    out = TrackResult(x, p, inn, nis)
    if sm is not None:
        out.x_smooth, out.P_smooth = sm
    return out


def _ekf_predict(kf: KalmanFilter, x_new: ArrayLike, F: ArrayLike, Q: ArrayLike) -> None:
    """EKF time update: covariance through the form with F = ∂f/∂x, mean x⁻ = f(x)."""
    kf.predict(F, Q)
    kf.x = x_new


def _ekf_update(kf: KalmanFilter, z: ArrayLike, hx: ArrayLike, H: ArrayLike, R: ArrayLike) -> float:
    """EKF measurement update: the linear update of z̃ = z − h(x⁻) + H x⁻, whose innovation is z − h(x⁻)."""
    hm = _m(H)
    return kf.update(_v(z) - _v(hx) + hm @ kf.x, hm, R)


class ExtendedKalmanFilter:
    """EKF on any of the four forms: ``f(x) -> x⁻`` and its Jacobian ``F(x)``, ``h(x) -> z`` and ``H(x)``
    (Python callables). The covariance goes through the chosen form; the mean through f and h.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.tracking as tr
    >>> ekf = tr.ExtendedKalmanFilter([10.0], [[4.0]], f=lambda x: x, F=lambda x: [[1.0]],
    ...                               h=lambda x: x**2, H=lambda x: [[2.0 * x[0]]])
    >>> nis = ekf.update([121.0], [[1.0]])                  # measures x²
    >>> np.round(ekf.x, 4)
    array([11.0493])
    """

    def __init__(self, x0: ArrayLike, P0: ArrayLike, *, f: Callable[[F64], ArrayLike], F: Callable[[F64], ArrayLike],
                 h: Callable[[F64], ArrayLike], H: Callable[[F64], ArrayLike], method: str = "joseph") -> None:
        self.kf = KalmanFilter(x0, P0, method=method)
        self.f, self.F, self.h, self.H = f, F, h, H

    @property
    def x(self) -> F64:
        """The state estimate."""
        return self.kf.x

    @property
    def P(self) -> F64:
        """The state covariance."""
        return self.kf.P

    def predict(self, Q: ArrayLike) -> None:
        """The time update: the mean through ``f``, the covariance through ``F(x)`` and ``Q`` in the chosen form.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.tracking as tr
        >>> ekf = tr.ExtendedKalmanFilter([1.0], [[0.01]], f=lambda x: 2.0 * x, F=lambda x: [[2.0]],
        ...                               h=lambda x: x, H=lambda x: [[1.0]])
        >>> ekf.predict([[0.0]])
        >>> ekf.x, ekf.P
        (array([2.]), array([[0.04]]))
        """
        x = self.kf.x
        _ekf_predict(self.kf, _v(self.f(x)), _m(self.F(x)), Q)

    def update(self, z: ArrayLike, R: ArrayLike) -> float:
        """The measurement update with ``z`` and its covariance ``R``, linearized by ``H(x⁻)`` about ``h(x⁻)``; returns the NIS.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.tracking as tr
        >>> ekf = tr.ExtendedKalmanFilter([0.0, 0.0], np.eye(2), f=lambda x: x, F=lambda x: np.eye(2),
        ...                               h=lambda x: [np.hypot(x[0] - 3.0, x[1] - 4.0)],
        ...                               H=lambda x: [[(x[0] - 3.0) / 5.0, (x[1] - 4.0) / 5.0]])
        >>> round(ekf.update([5.0], [[1.0]]), 12)               # the predicted range is the measured one
        0.0
        """
        x = self.kf.x
        return _ekf_update(self.kf, z, self.h(x), self.H(x), R)


class RadarTracker:
    """Seed 001's tracker in radar-face coordinates: state [ln(R/R0), u_left, u_up, Ṙ/R, u̇_left, u̇_up],
    measurement [R/R0, u_left, u_up, Ṙ/R], exact range-free constant-velocity dynamics, white-acceleration process
    noise ``q_accel`` (m²/s³), raw measurement errors ``sigma_range`` (m), ``sigma_range_rate`` (m/s), ``sigma_u``;
    the correlation of Ṙ/R (formed from measured R and Ṙ) with R/R0 is included; the guard u² + v² ≤ 1 holds.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.tracking as tr
    >>> r, v = np.array([1000.0, 2000.0, 50000.0]), np.array([10.0, -20.0, -1000.0])   # radar-face axes
    >>> trk = tr.RadarTracker(50e3, sigma_range=5.0, sigma_range_rate=0.5, sigma_u=1e-4, q_accel=1.0)
    >>> x = tr.RadarTracker.state_from_cartesian(r, v, 50e3)
    >>> R = np.linalg.norm(r)
    >>> trk.initialize(R, r[0] / R, r[1] / R, r @ v / R)
    >>> r1 = r + v
    >>> R1 = np.linalg.norm(r1)
    >>> nis = trk.step(1.0, R1, r1[0] / R1, r1[1] / R1, r1 @ v / R1)
    >>> bool(abs(trk.range - R1) < 0.01)                    # noise-free measurements: within a centimetre
    True
    """

    def __init__(self, R0: float, *, sigma_range: float, sigma_range_rate: float, sigma_u: float,
                 q_accel: float = 1.0, method: str = "joseph") -> None:
        if not all(math.isfinite(v) and v > 0 for v in (R0, sigma_range, sigma_range_rate, sigma_u)):
            raise InputError("R0 and the measurement sigmas must be positive")
        self.R0 = float(R0)
        self.sigmas = (float(sigma_range), float(sigma_range_rate), float(sigma_u))
        self.q_accel = float(q_accel)
        self.method = method
        self.kf: KalmanFilter | None = None

    @staticmethod
    def state_from_cartesian(r: ArrayLike, v: ArrayLike, R0: float) -> F64:
        """The tracker state of a target at r, v (m, m/s) in radar-face axes.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.tracking as tr
        >>> x = tr.RadarTracker.state_from_cartesian([0.0, 0.0, 100e3], [0.0, 0.0, -1000.0], 50e3)
        >>> np.round(x, 6)                                      # [ln(R/R0), u, v, Ṙ/R, u̇, v̇]
        array([ 0.693147,  0.      ,  0.      , -0.01    ,  0.      ,  0.      ])
        """
        rr, vv = _v(r), _v(v)
        return _k.radar_state_from_cartesian(rr.tolist(), vv.tolist(), float(R0))

    def initialize(self, range_m: float, u_left: float, u_up: float, range_rate: float,
                   P0: ArrayLike | None = None) -> None:
        """Starts from one measurement; unmeasured direction-cosine rates start at 0 with σ = 1e-2 rad/s unless P0.

        Examples
        --------
        >>> import quatdyn.tracking as tr
        >>> trk = tr.RadarTracker(50e3, sigma_range=5.0, sigma_range_rate=0.5, sigma_u=1e-4)
        >>> trk.initialize(100e3, 0.01, 0.02, -1000.0)
        >>> round(trk.range), trk.x.shape
        (100000, (6,))
        """
        sr, srd, su = self.sigmas
        x0 = np.array([math.log(range_m / self.R0), u_left, u_up, range_rate / range_m, 0.0, 0.0])
        if P0 is None:
            ycov = _k.radar_measurement_cov(range_m, range_rate, sr, srd, su, self.R0)
            P0 = np.diag([ycov[0, 0] / (range_m / self.R0) ** 2, su**2, su**2, ycov[3, 3], 1e-4, 1e-4])
        self.kf = KalmanFilter(x0, P0, method=self.method)

    def step(self, dt: float, range_m: float, u_left: float, u_up: float, range_rate: float) -> float:
        """Predicts over dt and updates with one measurement; returns the NIS.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.tracking as tr
        >>> trk = tr.RadarTracker(50e3, sigma_range=5.0, sigma_range_rate=0.5, sigma_u=1e-4)
        >>> trk.initialize(100e3, 0.0, 0.0, -1000.0)
        >>> nis = trk.step(1.0, 99e3, 0.0, 0.0, -1000.0)         # closing at 1 km/s, straight along the boresight
        >>> round(trk.range), round(nis, 6)
        (99000, 0.0)
        """
        if self.kf is None:
            raise InputError("call initialize() first")
        sr, srd, su = self.sigmas
        xm, phi = _k.radar_transition(self.kf.x, float(dt))
        q = _k.radar_process_noise(self.R0 * math.exp(xm[0]), float(dt), self.q_accel)
        _ekf_predict(self.kf, xm, phi, q)
        y = np.array([range_m / self.R0, u_left, u_up, range_rate / range_m])
        hx, hm = _k.radar_measurement(xm)
        r = _k.radar_measurement_cov(range_m, range_rate, sr, srd, su, self.R0)
        nis = _ekf_update(self.kf, y, hx, hm, r)
        guarded, moved = _k.radar_guard(self.kf.x)  # u² + v² ≤ 1
        if moved:
            self.kf.x = guarded
        return nis

    @property
    def x(self) -> F64:
        """The state [ln(R/R0), u_left, u_up, Ṙ/R, u̇_left, u̇_up] (after :meth:`initialize`)."""
        if self.kf is None:
            raise InputError("call initialize() first")
        return self.kf.x

    @property
    def P(self) -> F64:
        """The state covariance (after :meth:`initialize`)."""
        if self.kf is None:
            raise InputError("call initialize() first")
        return self.kf.P

    @property
    def range(self) -> float:
        """Estimated range (m)."""
        return float(self.R0 * math.exp(self.x[0]))


def constant_velocity(dt: float, q: float, dims: int = 1) -> tuple[F64, F64]:
    """(F, Q) of the constant-velocity model with white acceleration of PSD q (m²/s³); states ordered
    [positions (dims), velocities (dims)].

    Examples
    --------
    >>> import quatdyn.tracking as tr
    >>> F, Q = tr.constant_velocity(2.0, 3.0)              # Q = q [[dt³/3, dt²/2], [dt²/2, dt]]
    >>> F, Q
    (array([[1., 2.],
           [0., 1.]]), array([[8., 6.],
           [6., 6.]]))
    """
    return _stack(_k.motion_model("cv", float(dt), [float(q)]), dims)


def constant_acceleration(dt: float, q: float, dims: int = 1) -> tuple[F64, F64]:
    """(F, Q) of the constant-acceleration model with white jerk of PSD q (m²/s⁵).

    Examples
    --------
    >>> import quatdyn.tracking as tr
    >>> F, Q = tr.constant_acceleration(1.0, 20.0)
    >>> F[0], Q[2, 2]                                     # x + v dt + a dt²/2; Q_aa = q dt
    (array([1. , 1. , 0.5]), np.float64(20.0))
    """
    return _stack(_k.motion_model("ca", float(dt), [float(q)]), dims)


def singer(dt: float, alpha: float, sigma_m: float, dims: int = 1) -> tuple[F64, F64]:
    """(F, Q) of Singer's model: acceleration a Gauss–Markov process with rate α (1/s) and σ_m (m/s²).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.tracking as tr
    >>> F, Q = tr.singer(1.0, 0.1, 5.0)
    >>> round(float(F[2, 2]), 12) == round(float(np.exp(-0.1)), 12), Q.shape     # the acceleration decays as e^(−α dt)
    (True, (3, 3))
    """
    return _stack(_k.motion_model("singer", float(dt), [float(alpha), float(sigma_m)]), dims)


def _stack(fq: tuple[F64, F64], dims: int) -> tuple[F64, F64]:
    if dims < 1:
        raise InputError("dims must be >= 1")
    eye = np.eye(dims)
    return np.asarray(np.kron(fq[0], eye), dtype=np.float64), np.asarray(np.kron(fq[1], eye), dtype=np.float64)


def van_loan(A: ArrayLike, G: ArrayLike, Qc: ArrayLike, dt: float) -> tuple[F64, F64]:
    """Exact discretization (F, Q) of ẋ = Ax + Gw, E[wwᵀ] = Qc δ(t) (Van Loan 1978).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.tracking as tr
    >>> F, Q = tr.van_loan([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[3.0]], 2.0)
    >>> bool(np.allclose((F, Q), tr.constant_velocity(2.0, 3.0)))       # the constant-velocity model, exactly
    True
    """
    return _k.van_loan(_m(A), _m(G), _m(Qc), float(dt))


def nees(err: ArrayLike, P: ArrayLike) -> F64:
    """eᵀP⁻¹e over leading dimensions (normalized estimation error squared; also the NIS with ν and S).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.tracking as tr
    >>> tr.nees([1.0, 2.0], np.diag([1.0, 4.0]))
    np.float64(2.0)
    """
    e = np.asarray(err, dtype=np.float64)
    p = np.asarray(P, dtype=np.float64)
    return np.einsum("...i,...i->...", e, np.linalg.solve(p, e[..., None])[..., 0])


def chi2_bounds(dim: int, runs: int = 1, confidence: float = 0.95) -> tuple[float, float]:
    """Two-sided bounds for the average over ``runs`` Monte Carlo runs of a ``dim``-dimensional NEES or NIS.

    Examples
    --------
    >>> import quatdyn.tracking as tr
    >>> lo, hi = tr.chi2_bounds(6, runs=30, confidence=0.95)      # the mean NEES of 30 runs of a 6-state filter
    >>> round(lo, 3), round(hi, 3)
    (4.825, 7.302)
    """
    lo, hi = _k.chi2_bounds(int(dim), int(runs), float(confidence))
    return float(lo), float(hi)

