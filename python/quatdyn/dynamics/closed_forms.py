"""Closed forms of torque-free motion (the axisymmetric top, Jacobi's elliptic solution) and seed 001's kinematics-
accuracy comparison against them."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from quatdyn import _quatdyn as _k
from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError
from quatdyn.dynamics._common import F64, _quat_wxyz, _renamed, _vec
from quatdyn.dynamics.propagation import PropagationOptions, _ACCURACY_MAX_STEPS



@_renamed(q0="q0_nb")
def torque_free_axisymmetric(i_t: float, i_a: float, omega0_b: ArrayLike, q0_nb: Any, t: ArrayLike) -> dict[str, Any]:
    """Closed-form torque-free motion of an axisymmetric body (symmetry axis = body z).

    Returns ``q_nb`` (N, 4; also under the old key ``q``) and ``omega_b`` (N, 3) at times ``t``, the body-frame precession rate
    λ = (I_a − I_t)n/I_t, the inertial coning rate ‖h‖/I_t and the nutation (space-cone half-) angle, rad.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> sol = dyn.torque_free_axisymmetric(2.0, 1.0, [0.1, 0.0, 1.0], [1, 0, 0, 0], [0.0, 1.0])
    >>> round(sol["body_precession_rate"], 12)                        # λ = (I_a − I_t) n / I_t
    -0.5
    >>> num = dyn.simulate_attitude([2.0, 2.0, 1.0], [1, 0, 0, 0], [0.1, 0.0, 1.0], (0.0, 1.0), t_eval=[0.0, 1.0],
    ...                             rtol=1e-12)
    >>> bool(np.allclose(num.q_nb, sol["q_nb"], atol=1e-9))
    True
    """
    q, w, lam, rate, nut = _k.torque_free_axisymmetric(float(i_t), float(i_a), _vec(omega0_b, 3, "omega0_b").tolist(),
                                                       _quat_wxyz(q0_nb, "q0_nb").tolist(),
                                                       np.asarray(t, dtype=np.float64))
    return {"q_nb": q, "q": q, "omega_b": w, "body_precession_rate": lam, "inertial_precession_rate": rate,
            "nutation_angle": nut}


@_renamed(q0="q0_nb")
def torque_free_jacobi(moments: ArrayLike, omega0_b: ArrayLike, t: ArrayLike,
                       q0_nb: Any = (1.0, 0.0, 0.0, 0.0)) -> dict[str, Any]:
    """Closed-form torque-free motion of an asymmetric body: ω_b(t) by Jacobi elliptic functions and the attitude by
    Landau & Lifshitz's Euler angles about h (Mechanics §37), φ by quadrature of its analytic rate.

    ``moments``: the three distinct principal moments along body x, y, z; ``q0_nb`` the initial attitude
    (scalar-first, body → inertial reference). Returns ``omega_b`` (N, 3), ``q_nb`` (N, 4; also as ``q``), the period 4K(k)/r of ω (the
    intermediate-axis component changes sign twice per period) and the parameter m = k².

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> t = np.linspace(0.0, 20.0, 5)
    >>> sol = dyn.torque_free_jacobi([1.0, 2.0, 3.0], [0.1, 2.0, 0.1], t)
    >>> num = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 2.0, 0.1], (0.0, 20.0), t_eval=t, rtol=1e-12)
    >>> bool(np.allclose(num.omega_b, sol["omega_b"], atol=1e-8))
    True
    >>> bool(np.allclose(np.abs(np.sum(num.q_nb * sol["q_nb"], axis=1)), 1.0))   # the same rotations (q or −q)
    True
    """
    w, q, period, m = _k.torque_free_jacobi(_vec(moments, 3, "moments").tolist(),
                                            _vec(omega0_b, 3, "omega0_b").tolist(), np.asarray(t, dtype=np.float64),
                                            _quat_wxyz(q0_nb, "q0_nb").tolist())
    return {"omega_b": w, "q_nb": q, "q": q, "period": period, "parameter": m}


def _angle_between(q: F64, q_ref: F64) -> F64:
    """Rotation angle of q_ref* ⊗ q (rad), both scalar-first; Rotation.magnitude keeps small angles exact."""
    r = Rotation.from_quat(q, scalar_first=True)
    return (Rotation.from_quat(q_ref, scalar_first=True).inv() * r).magnitude()


def kinematics_accuracy(t_end: float = 600.0, dt: float = 0.02, *, i_t: float = 3.0, i_a: float = 1.2,
                        omega0_b: ArrayLike = (0.02, 0.5, 0.15), stabilization: float = 1.0) -> dict[str, Any]:
    """Seed 001's "Why are quaternions more accurate": the same torque-free body propagated with fixed-step RK4 by
    quaternions (with and without the stabilizing term), by a direction-cosine matrix (Ȧ = A·S(ω)) and by
    yaw-pitch-roll angles, against the closed-form attitude of an axisymmetric body. The default body tumbles
    end over end (mostly about body y), so the pitch angle passes through ±90° every revolution.

    Returns ``t`` and, per method, ``attitude_error`` (rad) and ``constraint_error`` (‖q‖ − 1 for quaternions,
    ‖AᵀA − I‖_F for the DCM; the Euler angles have none), plus ``pitch`` (rad) of the exact solution.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.kinematics_accuracy(t_end=60.0, dt=0.02)
    >>> worst = {k: float(res[k]["attitude_error"].max()) for k in ("quaternion_stabilized", "dcm", "euler")}
    >>> worst["quaternion_stabilized"] < worst["dcm"] < worst["euler"]
    True
    """
    if not (math.isfinite(dt) and dt > 0 and math.isfinite(t_end) and t_end > dt):
        raise InputError(f"need 0 < dt < t_end, got dt = {dt}, t_end = {t_end}")
    if t_end / dt > _ACCURACY_MAX_STEPS:
        # five methods keep several arrays of n samples each: 10⁷ steps is already ≈ 3 GB
        raise InputError(f"t_end/dt = {t_end / dt:.3g} steps; at most {_ACCURACY_MAX_STEPS:.0e} (shorten t_end or "
                         "lengthen dt)")
    j = np.diag([i_t, i_t, i_a])
    w0 = _vec(omega0_b, 3, "omega0_b")
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    t_eval = np.arange(0.0, t_end + 0.5 * dt, dt)
    exact = torque_free_axisymmetric(i_t, i_a, w0, q0, t_eval)
    out: dict[str, Any] = {"t": t_eval, "dt": dt}
    span = (0.0, float(t_eval[-1]))
    def rk4(k: float) -> Any:
        return PropagationOptions(method="rk4", dt=dt, stabilization=k, t_eval=t_eval)

    for name, k in (("quaternion", 0.0), ("quaternion_stabilized", stabilization)):
        t, y, *_ = _k.propagate_attitude(j, np.concatenate([q0, w0]), span, rk4(k))
        out[name] = {"attitude_error": _angle_between(y[:, :4], exact["q"]),
                     "constraint_error": np.linalg.norm(y[:, :4], axis=1) - 1.0}
    t, y, *_ = _k.propagate_dcm(j, np.concatenate([np.eye(3).ravel(), w0]), span, rk4(0.0))
    a = y[:, :9].reshape(-1, 3, 3)
    ata = np.einsum("nki,nkj->nij", a, a) - np.eye(3)
    q_dcm = _k.from_matrix(np.ascontiguousarray(a), False)
    q_dcm = np.asarray(q_dcm)[:, [3, 0, 1, 2]]
    out["dcm"] = {"attitude_error": _angle_between(q_dcm, exact["q"]),
                  "constraint_error": np.linalg.norm(ata, axis=(1, 2))}
    try:
        t, y, *_ = _k.propagate_euler_angles(j, np.concatenate([[0.0, 0.0, 0.0], w0]), span, rk4(0.0))
        n = len(t)
        ypr = y[:, :3]
        q_e = Rotation.from_euler("ZYX", ypr).as_quat(scalar_first=True)
        err = np.full(len(t_eval), np.nan)
        err[:n] = _angle_between(q_e, exact["q"][:n])
        out["euler"] = {"attitude_error": err, "constraint_error": None}
    except ValueError as e:  # the angles blew up at the ±90° pitch singularity
        out["euler"] = {"attitude_error": np.full(len(t_eval), np.nan), "constraint_error": None, "failure": str(e)}
    out["pitch"] = np.arcsin(np.clip(2 * (exact["q"][:, 0] * exact["q"][:, 2] - exact["q"][:, 3] * exact["q"][:, 1]),
                                     -1, 1))
    return out
