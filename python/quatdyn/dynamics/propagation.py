"""Attitude and 6-DOF propagation (one call into Rust each), their results and events."""

from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike

from quatdyn import _quatdyn as _k
from quatdyn._core.tables import WXYZ, XYZ, frame, html_table
from quatdyn.transform.quaternion import Quaternion
from quatdyn.errors import InputError, ResultFileError
from quatdyn.dynamics._common import F64, _METHODS, _deprecated_alias, _quat_wxyz, _renamed, _vec
from quatdyn.dynamics.mass import _inertia



#: Propagation options, validated once in Rust (method, rtol, atol, dt, max_step, max_steps, stabilization, t_eval,
#: max_output); keyword-only, picklable.
PropagationOptions = _k.PropagationOptions


# doctest does not look inside the native module: its class's example runs with this module's
__test__ = {"PropagationOptions": _k.PropagationOptions.__doc__ or ""}


def _events(events: Sequence[Callable[..., float]]) -> list[tuple[Callable[..., float], int, bool]]:
    out = []
    for e in events:
        if not callable(e):
            raise TypeError("events must be callables g(t, y) with optional attributes `terminal`, `direction`")
        d = getattr(e, "direction", 0)
        out.append((e, int(np.sign(d)), bool(getattr(e, "terminal", False))))
    return out


#: the largest kinematics-accuracy comparison (steps)
_ACCURACY_MAX_STEPS = 10_000_000


def _options(options: Any, t_eval: ArrayLike | None, **kw: Any) -> Any:
    """The run's :class:`PropagationOptions`: ``options`` as given, else built from the keywords (validated in
    Rust: the one place an option is defined)."""
    if options is not None:
        if not isinstance(options, PropagationOptions):
            raise InputError(f"`options` must be a PropagationOptions, got {type(options).__name__}")
        return options
    if not isinstance(kw["method"], str):  # None would silently mean the default
        raise InputError(f"`method` must be one of {', '.join(_METHODS)}, got {kw['method']!r}")
    te = None if t_eval is None else np.ascontiguousarray(t_eval, dtype=np.float64)
    return PropagationOptions(t_eval=te, **kw)


def _span(t_span: Sequence[float]) -> tuple[float, float]:
    if len(t_span) != 2:
        raise InputError("`t_span` must be (t_start, t_end)")
    return float(t_span[0]), float(t_span[1])


@dataclass
class EventRecord:
    """A located event: which event (index into ``events``), when, and the state there.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> def spin_past_half_turn(t, y):
    ...     return t - 2.0
    >>> spin_past_half_turn.terminal = True
    >>> res = dyn.simulate_attitude([1.0, 1.0, 1.0], [1, 0, 0, 0], [0.0, 0.0, 1.0], (0.0, 10.0),
    ...                             events=[spin_past_half_turn])
    >>> ev = res.events[0]
    >>> ev.index, round(ev.t, 9), res.terminated_by
    (0, 2.0, 0)
    """

    index: int
    t: float
    y: F64


@dataclass
class AttitudeResult:
    """Output of :func:`simulate_attitude`: ``t`` (N,), ``q_nb`` (N, 4) scalar-first body → inertial reference
    frame n as integrated (its norm shows the integrator's drift), ``omega_b`` (N, 3) the body rate relative to n
    in body axes, ``energy`` (N,) J, ``momentum_ref`` (N, 3) kg·m²/s in n, and the located ``events``.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.simulate_attitude([1.0, 1.0, 1.0], [1, 0, 0, 0], [0.0, 0.0, 0.5], (0.0, 2.0), t_eval=[0.0, 1.0, 2.0])
    >>> res.t, np.round(res.q_nb[-1], 9)                            # 1 rad about z after 2 s
    (array([0., 1., 2.]), array([0.87758256, 0.        , 0.        , 0.47942554]))
    """

    t: F64
    q_nb: F64
    omega_b: F64
    energy: F64
    momentum_ref: F64
    events: list[EventRecord] = field(default_factory=list)
    terminated_by: int | None = None
    nfev: int = 0
    n_steps: int = 0
    n_rejected: int = 0

    def to_pandas(self) -> Any:
        """One row per sample: ``t`` (s), ``q_nb_w…z``, ``omega_b_x…z`` (rad/s), ``energy`` (J),
        ``momentum_ref_x…z`` (kg·m²/s); units in ``.attrs['units']``. Needs pandas.

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> df = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.0, 0.0], (0.0, 1.0), t_eval=[0.0, 1.0]).to_pandas()
        >>> list(df.columns[:5]), df.attrs["units"]["energy"]
        (['t', 'q_nb_w', 'q_nb_x', 'q_nb_y', 'q_nb_z'], 'J')
        """
        return frame([("t", self.t, "s", None), ("q_nb", self.q_nb, "1", WXYZ), ("omega_b", self.omega_b, "rad/s", XYZ),
                      ("energy", self.energy, "J", None), ("momentum_ref", self.momentum_ref, "kg·m²/s", XYZ)],
                     "AttitudeResult.to_pandas", frames="q_nb: body → reference n; omega_b: body rate relative to n, "
                     "in body axes; momentum_ref: in n")

    def _repr_html_(self) -> str:
        """Jupyter's view: the span, the final state and the drifts the integrator left (‖q‖ − 1, energy)."""
        norm = np.linalg.norm(self.q_nb, axis=1)
        rows = [("samples", float(len(self.t)), ""), ("t", self.t[[0, -1]], "s"), ("final q_nb", self.q_nb[-1], "1"),
                ("final omega_b", self.omega_b[-1], "rad/s"), ("max |‖q‖ − 1|", float(np.max(np.abs(norm - 1))), "1"),
                ("energy drift", float(self.energy[-1] - self.energy[0]), "J"), ("steps", float(self.n_steps), "")]
        return html_table(f"<b>AttitudeResult</b>: {len(self.events)} events", rows)

    q = _deprecated_alias("q_nb")

    @property
    def quaternion(self) -> Quaternion:
        """``q_nb`` as a :class:`quatdyn.Quaternion` array (scalar first), for the quaternion algebra."""
        return Quaternion(self.q_nb)

    @property
    def q_norm_error(self) -> F64:
        """‖q_nb‖ − 1 at each sample: the integrator's drift off the unit sphere."""
        return np.linalg.norm(self.q_nb, axis=1) - 1.0

    def to_parquet(self, path: Any, inertia: Any = None, name: str = "attitude") -> pathlib.Path:
        """Writes the run as Parquet (columns in :data:`ATTITUDE_COLUMNS`, units and conventions in the
        metadata, the inertia tensor when given) for ``quatdyn view``; returns the path.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> import quatdyn.dynamics as dyn
        >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.0, 0.0], (0.0, 1.0), t_eval=[0.0, 1.0])
        >>> with tempfile.TemporaryDirectory() as d:
        ...     path = res.to_parquet(pathlib.Path(d) / "spin.parquet", inertia=[1.0, 2.0, 3.0])
        ...     back, inertia = dyn.read_attitude_result(path)
        >>> bool((back.q_nb == res.q_nb).all()), inertia.diagonal()
        (True, array([1., 2., 3.]))
        """
        import json

        from quatdyn._core.files import write_parquet

        data = np.column_stack([self.t, self.q_nb, self.omega_b, self.energy, self.momentum_ref])
        meta = {"quatdyn.kind": "attitude", "quatdyn.case": name,
                "quatdyn.units": json.dumps({n: u for n, u, _ in ATTITUDE_COLUMNS}),
                "quatdyn.conventions": json.dumps({
                    "quaternion": "Hamilton product, scalar-first (w, x, y, z); q_rb rotates body vectors into the "
                    "reference frame: v_ref = q_rb * v_b * conj(q_rb)", "units": "SI"}),
                "quatdyn.integrator": json.dumps({"n_steps": self.n_steps, "n_rejected": self.n_rejected,
                                                  "nfev": self.nfev})}
        if inertia is not None:
            meta["quatdyn.inertia_b"] = json.dumps(_inertia(inertia).tolist())
        p = pathlib.Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        return write_parquet(p, ((n, u, d, np.ascontiguousarray(data[:, i]))
                                 for i, (n, u, d) in enumerate(ATTITUDE_COLUMNS)), meta)


#: (name, unit, description) of the columns :meth:`AttitudeResult.to_parquet` writes.
ATTITUDE_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("t", "s", "time"),
    ("qw_rb", "1", "attitude q_rb (body -> reference), scalar part, as integrated"),
    ("qx_rb", "1", "attitude q_rb, x"), ("qy_rb", "1", "attitude q_rb, y"), ("qz_rb", "1", "attitude q_rb, z"),
    ("wx_b", "rad/s", "body rate about x_b relative to the (inertial) reference frame, in b"),
    ("wy_b", "rad/s", "body rate about y_b"), ("wz_b", "rad/s", "body rate about z_b"),
    ("energy", "J", "rotational kinetic energy"),
    ("hx_ref", "kg m^2/s", "angular momentum about the CG in the reference frame, x"),
    ("hy_ref", "kg m^2/s", "angular momentum, y"), ("hz_ref", "kg m^2/s", "angular momentum, z"),
)


def read_attitude_result(path: Any) -> tuple[AttitudeResult, F64 | None]:
    """Reads :meth:`AttitudeResult.to_parquet` back: the result and the inertia tensor (None if not saved).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.0, 0.0], (0.0, 1.0), t_eval=[0.0, 1.0])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     back, inertia = dyn.read_attitude_result(res.to_parquet(pathlib.Path(d) / "spin.parquet"))
    >>> back.t, inertia is None
    (array([0., 1.]), True)
    """
    import json

    from quatdyn._core.files import read_parquet

    p = pathlib.Path(path)
    table, meta = read_parquet(p)
    if meta.get("quatdyn.kind") != "attitude":
        raise ResultFileError(f"{p} is not a quatdyn attitude result (no quatdyn.kind = attitude metadata)", path=str(p))
    missing = [n for n, _, _ in ATTITUDE_COLUMNS if n not in table.column_names]
    if missing:
        raise ResultFileError(f"{p} lacks the columns {', '.join(missing)}", path=str(p))
    if table.num_rows < 2:
        raise ResultFileError(f"{p} holds {table.num_rows} samples: a result needs at least two", path=str(p))
    col = {n: table.column(n).to_numpy() for n, _, _ in ATTITUDE_COLUMNS}
    for n, arr in col.items():
        if not np.isfinite(arr).any():
            raise ResultFileError(f"{p}: column {n!r} holds no finite value", path=str(p))

    def stack(*names: str) -> F64:
        return np.ascontiguousarray(np.column_stack([col[n] for n in names]))

    from quatdyn._core.files import meta_json

    work = meta_json(meta, "quatdyn.integrator", p, {})
    inertia_list = meta_json(meta, "quatdyn.inertia_b", p, None)
    try:
        nfev, n_steps, n_rejected = (int(work.get(k, 0)) for k in ("nfev", "n_steps", "n_rejected"))
        inertia = None if inertia_list is None else np.array(inertia_list, dtype=np.float64).reshape(3, 3)
    except (AttributeError, TypeError, ValueError):
        raise ResultFileError(f"{p}: the integrator or inertia metadata is damaged", path=str(p)) from None
    res = AttitudeResult(col["t"], stack("qw_rb", "qx_rb", "qy_rb", "qz_rb"), stack("wx_b", "wy_b", "wz_b"),
                         np.ascontiguousarray(col["energy"]), stack("hx_ref", "hy_ref", "hz_ref"),
                         nfev=nfev, n_steps=n_steps, n_rejected=n_rejected)
    return res, inertia


def _energy_momentum(j: F64, q: F64, w: F64) -> tuple[F64, F64]:
    h_b = w @ j.T
    energy = 0.5 * np.einsum("ij,ij->i", w, h_b)
    momentum = _k.q_rotate(np.ascontiguousarray(q), np.ascontiguousarray(h_b), False)
    return energy, np.asarray(momentum)


@_renamed(q0="q0_nb", omega0="omega0_b")
def simulate_attitude(inertia: Any, q0_nb: Any, omega0_b: ArrayLike, t_span: Sequence[float], *,
                      torque: ArrayLike | Callable[[float, F64, F64], ArrayLike] | None = None,
                      torque_frame: str = "body", method: str = "dop853", rtol: float = 1e-9, atol: float = 1e-12,
                      dt: float | None = None, stabilization: float = 1.0, t_eval: ArrayLike | None = None,
                      events: Sequence[Callable[[float, F64], float]] = (), max_step: float = math.inf,
                      max_steps: int = 50_000_000, max_output: int = 20_000_000,
                      options: Any = None) -> AttitudeResult:
    """Propagates Euler's equations and q̇ = ½ q ⊗ (s, ω_b) with the stabilizing scalar s (gain ``stabilization``,
    1/s; 0 disables it).

    ``inertia`` (3, 3) about the CG in body axes, (3,) principal moments, or a :class:`MassProperties`; ``q0_nb``
    scalar-first body → inertial reference frame n (normalized); ``omega0_b`` body rates relative to n (rad/s).
    ``torque``: None, a constant 3-vector (in body axes, or in the reference frame with
    ``torque_frame="reference"``), or a callable ``torque(t, q_nb, omega_b) -> (3,)`` in body axes (slow path).
    ``method``: "rk4" or "rkmk4" (fixed step ``dt``; rkmk4 keeps ‖q‖ = 1 by construction), "rk45" or "dop853"
    (adaptive, ``rtol``/``atol``; dense output at ``t_eval``). ``events``: callables g(t, y) on the state
    y = [q_nb, ω_b] with optional ``terminal`` and ``direction`` attributes, as in scipy. ``options``: a
    :class:`PropagationOptions` instead of the separate keywords. Ctrl-C stops a long run (KeyboardInterrupt);
    a run that would keep more than ``max_output`` samples stops with an IntegrationError.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.simulate_attitude([2.0, 3.0, 4.0], [1, 0, 0, 0], [0.3, 0.2, 1.5], (0.0, 100.0), rtol=1e-12)
    >>> np.round(res.omega_b[-1], 6)                                # body rates at 100 s (rad/s)
    array([ 0.145917, -0.362782,  1.488505])
    >>> bool(abs(res.energy[-1] - res.energy[0]) < 1e-11)           # energy kept (J)
    True
    """
    j = _inertia(inertia)
    span = _span(t_span)
    opts = _options(options, t_eval, method=method, rtol=rtol, atol=atol, dt=dt, max_step=max_step,
                    max_steps=max_steps, stabilization=stabilization, max_output=max_output)
    y0 = np.concatenate([_quat_wxyz(q0_nb, "q0_nb"), _vec(omega0_b, 3, "omega0_b")])
    kw: dict[str, Any] = {}
    if callable(torque):
        kw["torque_fn"] = torque
    elif torque is not None:
        if torque_frame not in ("body", "reference"):
            raise InputError("`torque_frame` must be 'body' or 'reference'")
        kw["torque_b" if torque_frame == "body" else "torque_ref"] = _vec(torque, 3, "torque")
    t, y, ev, term, (nfev, nst, nrej) = _k.propagate_attitude(j, y0, span, opts, events=_events(events), **kw)
    q, w = np.ascontiguousarray(y[:, :4]), np.ascontiguousarray(y[:, 4:])
    energy, momentum = _energy_momentum(j, q, w)
    return AttitudeResult(t, q, w, energy, momentum, [EventRecord(i, ti, yi) for i, ti, yi in ev], term, nfev, nst,
                          nrej)


@dataclass
class SixDofResult:
    """Output of :func:`simulate`: ``t`` (N,), ``r_i`` and ``v_i`` (N, 3) in the inertial frame (m, m/s),
    ``q_ib`` (N, 4) scalar-first body → inertial, ``omega_b`` (N, 3) the body rate relative to the inertial frame
    in body axes, ``y`` the raw (N, 13) state, ``events``.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.simulate(1.0, [1.0, 1.0, 1.0], [0, 0, 100.0], [10.0, 0, 0], [1, 0, 0, 0], [0, 0, 0], (0.0, 2.0),
    ...                    gravity=[0.0, 0.0, -9.80665], t_eval=[0.0, 2.0])
    >>> res.r_i[-1]                                                 # 20 m downrange, ½ g t² lower
    array([20.    ,  0.    , 80.3867])
    """

    t: F64
    r_i: F64
    v_i: F64
    q_ib: F64
    omega_b: F64
    y: F64
    events: list[EventRecord] = field(default_factory=list)
    terminated_by: int | None = None
    nfev: int = 0
    n_steps: int = 0
    n_rejected: int = 0

    def to_pandas(self) -> Any:
        """One row per sample: ``t`` (s), ``r_i_x…z`` (m), ``v_i_x…z`` (m/s), ``q_ib_w…z``, ``omega_b_x…z``
        (rad/s); units in ``.attrs['units']``. Needs pandas.

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> res = dyn.simulate(1.0, [1.0, 1.0, 1.0], [0, 0, 100.0], [10.0, 0, 0], [1, 0, 0, 0], [0, 0, 0], (0.0, 2.0),
        ...                    gravity=[0.0, 0.0, -9.80665], t_eval=[0.0, 1.0, 2.0])
        >>> df = res.to_pandas()
        >>> df.shape, df.attrs["units"]["v_i_z"]
        ((3, 14), 'm/s')
        """
        return frame([("t", self.t, "s", None), ("r_i", self.r_i, "m", XYZ), ("v_i", self.v_i, "m/s", XYZ),
                      ("q_ib", self.q_ib, "1", WXYZ), ("omega_b", self.omega_b, "rad/s", XYZ)],
                     "SixDofResult.to_pandas", frames="r_i, v_i: inertial frame i; q_ib: body → i; omega_b: body "
                     "rate relative to i, in body axes")

    def _repr_html_(self) -> str:
        """Jupyter's view: the span and the final state."""
        rows = [("samples", float(len(self.t)), ""), ("t", self.t[[0, -1]], "s"), ("final r_i", self.r_i[-1], "m"),
                ("final v_i", self.v_i[-1], "m/s"), ("final q_ib", self.q_ib[-1], "1"),
                ("final omega_b", self.omega_b[-1], "rad/s"), ("steps", float(self.n_steps), "")]
        return html_table(f"<b>SixDofResult</b>: {len(self.events)} events", rows)

    q = _deprecated_alias("q_ib")


def stop_below_radius(radius: float) -> Callable[[float, F64], float]:
    """A terminal event for :func:`simulate`: ‖r_i‖ falls to ``radius`` (m) — e.g. impact on a spherical Earth.

    Events are found from a sign change of g between accepted steps, as in scipy's ``solve_ivp``: an adaptive
    step on a smooth trajectory can be long enough to cross the radius and come back, so bound ``max_step``.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.simulate(1.0, [1.0, 1.0, 1.0], [0, 0, 100.0], [0, 0, 0], [1, 0, 0, 0], [0, 0, 0], (0.0, 100.0),
    ...                    gravity=[0.0, 0.0, -9.80665], events=[dyn.stop_below_radius(50.0)], max_step=1.0)
    >>> round(float(res.t[-1]), 4), res.terminated_by                # √(2·50 m/g) = 3.1933 s to fall 50 m
    (3.1933, 0)
    """

    def g(t: float, y: F64) -> float:
        return float(math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) - radius)

    g.terminal = True  # type: ignore[attr-defined]
    g.direction = -1  # type: ignore[attr-defined]
    return g


@_renamed(r0="r0_i", v0="v0_i", q0="q0_ib", omega0="omega0_b")
def simulate(mass: float, inertia: Any, r0_i: ArrayLike, v0_i: ArrayLike, q0_ib: Any, omega0_b: ArrayLike,
             t_span: Sequence[float], *, mu: float | None = None, gravity: ArrayLike | None = None,
             force_b: ArrayLike | None = None, force_i: ArrayLike | None = None, torque_b: ArrayLike | None = None,
             loads: Callable[[float, F64], tuple[ArrayLike, ArrayLike]] | None = None, method: str = "dop853",
             rtol: float = 1e-9, atol: float = 1e-9, dt: float | None = None, stabilization: float = 1.0,
             t_eval: ArrayLike | None = None, events: Sequence[Callable[[float, F64], float]] = (),
             max_step: float = math.inf, max_steps: int = 50_000_000, max_output: int = 20_000_000,
             options: Any = None) -> SixDofResult:
    """Full 6-DOF of a constant-mass rigid body in an inertial frame i.

    State y = [r_i (3), v_i (3), q_ib (4, body → inertial), ω_b (3, relative to i)]. Loads add up: point-mass
    gravity ``mu`` (m³/s², e.g. 3.986004418e14 for the Earth), uniform ``gravity`` (m/s², inertial axes),
    constant ``force_b`` (body axes), ``force_i`` (inertial axes) and ``torque_b`` (about the CG, body axes), and
    an optional callable ``loads(t, y) -> (force_i, torque_b)`` (slow path). Events as in
    :func:`simulate_attitude`, on the 13-state; :func:`stop_below_radius` makes an impact event.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> r0 = [6778137.0, 0.0, 0.0]                                  # a circular orbit at 400 km
    >>> v0 = [0.0, float(np.sqrt(3.986004418e14 / 6778137.0)), 0.0]
    >>> res = dyn.simulate(500.0, [100.0, 120.0, 80.0], r0, v0, [1, 0, 0, 0], [0.0, 0.0, 0.01], (0.0, 5400.0),
    ...                    mu=3.986004418e14, rtol=1e-11, atol=1e-6)
    >>> bool(abs(np.linalg.norm(res.r_i, axis=1) - 6778137.0).max() < 1e-3)   # the radius kept to 1 mm
    True
    """
    j = _inertia(inertia)
    span = _span(t_span)
    opts = _options(options, t_eval, method=method, rtol=rtol, atol=atol, dt=dt, max_step=max_step,
                    max_steps=max_steps, stabilization=stabilization, max_output=max_output)
    y0 = np.concatenate([_vec(r0_i, 3, "r0_i"), _vec(v0_i, 3, "v0_i"), _quat_wxyz(q0_ib, "q0_ib"),
                         _vec(omega0_b, 3, "omega0_b")])
    kw: dict[str, Any] = {}
    for name, val in (("gravity_i", gravity), ("force_b", force_b), ("force_i", force_i), ("torque_b", torque_b)):
        if val is not None:
            kw[name] = _vec(val, 3, name)
    if loads is not None:
        if not callable(loads):
            raise TypeError("`loads` must be a callable loads(t, y) -> (force_i, torque_b)")
        kw["loads_fn"] = loads
    t, y, ev, term, (nfev, nst, nrej) = _k.propagate_sixdof(float(mass), j, y0, span, opts, mu=mu,
                                                           events=_events(events), **kw)
    return SixDofResult(t, y[:, 0:3], y[:, 3:6], y[:, 6:10], y[:, 10:13], y,
                        [EventRecord(i, ti, yi) for i, ti, yi in ev], term, nfev, nst, nrej)
