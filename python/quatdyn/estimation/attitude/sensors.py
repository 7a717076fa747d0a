"""The sensor models that drive the estimators: a gyro with random-walk bias (Farrenkopf's model), a star tracker and
unit-vector sensors."""

from __future__ import annotations

from typing import Any

import numpy as np

from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError
from quatdyn.estimation.attitude._common import F64, _rng, _rotation_of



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
