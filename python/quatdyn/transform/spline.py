"""``RotationSpline``: rotations interpolated with continuous angular rate and acceleration (scipy's interface).

Segment i between knots tᵢ and tᵢ₊₁ is R(t) = Rᵢ ⊗ Exp(θᵢ(τ)), τ = t − tᵢ, with θᵢ a cubic in τ, θᵢ(0) = 0 and
θᵢ(Δᵢ) = φᵢ = Log(Rᵢ⁻¹ Rᵢ₊₁). The body rate is ω = J_r(θ)·θ̇ and the angular acceleration
α = J_r(θ)·θ̈ + (dJ_r/dt)·θ̇ (Solà et al. 2018 for J_r; the derivative term is worked out below). Knot rates make
α continuous: for interior knots,

    2 J_r(φᵢ₋₁) ωᵢ₋₁/Δᵢ₋₁ + 4(1/Δᵢ₋₁ + 1/Δᵢ) ωᵢ + 2 J_r⁻¹(φᵢ) ωᵢ₊₁/Δᵢ
        = 6(φᵢ₋₁/Δᵢ₋₁² + φᵢ/Δᵢ²) − N(φᵢ₋₁, J_r⁻¹(φᵢ₋₁) ωᵢ),

with the end rates φ₀/Δ₀ and φ_last/Δ_last, as scipy sets them. N is nonlinear in ω, so the block-tridiagonal
system is solved repeatedly (block Thomas algorithm) until the rates change by < 1e-12 relative.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from quatdyn._core.arrays import F64, f64
from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError


def _skew(x: F64) -> F64:
    s = np.zeros(x.shape[:-1] + (3, 3))
    s[..., 0, 1], s[..., 0, 2] = -x[..., 2], x[..., 1]
    s[..., 1, 0], s[..., 1, 2] = x[..., 2], -x[..., 0]
    s[..., 2, 0], s[..., 2, 1] = -x[..., 1], x[..., 0]
    return s


def _coeffs(n: F64) -> tuple[F64, F64, F64, F64, F64]:
    """(1−cos n)/n², (n−sin n)/n³, 1/n² − (1+cos n)/(2n sin n), and the derivative factors
    (2(1−cos n) − n sin n)/n⁴ and (3 sin n − 2n − n cos n)/n⁵, each by its Taylor series below n = 0.02."""
    small = n < 0.02
    m = np.where(small, 1.0, n)
    s, c = np.sin(m), np.cos(m)
    n2 = n * n
    a = np.where(small, 0.5 - n2 / 24 + n2 * n2 / 720, (1 - c) / m**2)
    b = np.where(small, 1 / 6 - n2 / 120 + n2 * n2 / 5040, (m - s) / m**3)
    ci = np.where(small, 1 / 12 + n2 / 720 + n2 * n2 / 30240, 1 / m**2 - (1 + c) / (2 * m * s))
    d1 = np.where(small, 1 / 12 - n2 / 180 + n2 * n2 / 6720, (2 * (1 - c) - m * s) / m**4)
    d2 = np.where(small, -1 / 60 + n2 / 1260 - n2 * n2 / 60480, (3 * s - 2 * m - m * c) / m**5)
    return a, b, ci, d1, d2


def _jr(theta: F64) -> F64:
    a, b, _, _, _ = _coeffs(np.linalg.norm(theta, axis=-1))
    s = _skew(theta)
    return np.eye(3) - a[..., None, None] * s + b[..., None, None] * (s @ s)


def _jr_inv(theta: F64) -> F64:
    _, _, ci, _, _ = _coeffs(np.linalg.norm(theta, axis=-1))
    s = _skew(theta)
    return np.eye(3) + 0.5 * s + ci[..., None, None] * (s @ s)


def _nonlinear(theta: F64, theta_dot: F64) -> F64:
    """(dJ_r/dt)·θ̇ for J_r = I − A(n)S + B(n)S², n = |θ|: with ṅ = θ·θ̇/n,
    −A'ṅ θ×θ̇ + B'ṅ θ×(θ×θ̇) + B θ̇×(θ×θ̇), A'/n = −d1, B'/n = d2 of `_coeffs`."""
    _, b, _, d1, d2 = _coeffs(np.linalg.norm(theta, axis=-1))
    dp = np.sum(theta * theta_dot, axis=-1)[..., None]
    cp = np.cross(theta, theta_dot)
    return dp * (d1[..., None] * cp + d2[..., None] * np.cross(theta, cp)) + b[..., None] * np.cross(theta_dot, cp)


def _block_thomas(lower: F64, diag: F64, upper: F64, rhs: F64) -> F64:
    """Solves the block-tridiagonal system with 3×3 blocks lower[i] (row i+1, col i), diag[i] (scalar × I),
    upper[i] (row i, col i+1)."""
    n = len(diag)
    c = np.zeros((n, 3, 3))
    d = np.zeros((n, 3))
    m = diag[0] * np.eye(3)
    c[0] = np.linalg.solve(m, upper[0]) if n > 1 else 0
    d[0] = np.linalg.solve(m, rhs[0])
    for i in range(1, n):
        m = diag[i] * np.eye(3) - lower[i - 1] @ c[i - 1]
        if i < n - 1:
            c[i] = np.linalg.solve(m, upper[i])
        d[i] = np.linalg.solve(m, rhs[i] - lower[i - 1] @ d[i - 1])
    for i in range(n - 2, -1, -1):
        d[i] = d[i] - c[i] @ d[i + 1]
    return d


class RotationSpline:
    """Interpolate rotations with continuous angular rate and acceleration (scipy's ``RotationSpline``).

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation, RotationSpline
    >>> times = [0.0, 1.0, 2.0, 3.0]
    >>> spline = RotationSpline(times, Rotation.from_rotvec(np.outer(times, [0.0, 0.0, 0.5])))   # 0.5 rad/s about z
    >>> np.round(spline(1.5).as_rotvec(), 9)
    array([0.  , 0.  , 0.75])
    >>> np.round(spline(1.5, 1), 9)                        # the angular rate (rad/s)
    array([0. , 0. , 0.5])
    """

    MAX_ITER = 50
    TOL = 1e-12

    def __init__(self, times: Any, rotations: Rotation) -> None:
        if not isinstance(rotations, Rotation):
            raise TypeError("`rotations` must be a `Rotation` instance.")
        if rotations.single:
            raise InputError("`rotations` must be a sequence of rotations.")
        if len(rotations.shape) > 1:
            raise InputError("Rotations with more than 1 leading dimension are not supported.")
        if len(rotations) == 1:
            raise InputError("`rotations` must contain at least 2 rotations.")
        t = f64(times)
        if t.ndim != 1:
            raise InputError("`times` must be 1-dimensional.")
        if len(t) != len(rotations):
            raise InputError(
                "Expected number of rotations to be equal to number of timestamps given, "
                f"got {len(rotations)} rotations and {len(t)} timestamps."
            )
        dt = np.diff(t)
        if np.any(dt <= 0):
            raise InputError("Values in `times` must be in a strictly increasing order.")
        phi = (rotations[:-1].inv() * rotations[1:]).as_rotvec()
        n_seg = len(dt)
        omega = np.zeros((n_seg + 1, 3))
        omega[0] = phi[0] / dt[0]
        omega[-1] = phi[-1] / dt[-1]
        omega[1:-1] = (phi[:-1] / dt[:-1, None] + phi[1:] / dt[1:, None]) / 2
        if n_seg > 1:
            jr, jri = _jr(phi), _jr_inv(phi)
            lower = 2 * jr[1:-1] / dt[1:-1, None, None]
            upper = 2 * jri[1:-1] / dt[1:-1, None, None]
            diag = 4 * (1 / dt[:-1] + 1 / dt[1:])
            base = 6 * (phi[:-1] / dt[:-1, None] ** 2 + phi[1:] / dt[1:, None] ** 2)
            base[0] -= 2 / dt[0] * jr[0] @ omega[0]
            base[-1] -= 2 / dt[-1] * jri[-1] @ omega[-1]
            for _ in range(self.MAX_ITER):
                theta_dot_end = np.einsum("nij,nj->ni", jri[:-1], omega[1:-1])
                rhs = base - _nonlinear(phi[:-1], theta_dot_end)
                new = _block_thomas(lower, diag, upper, rhs)
                done = np.all(np.abs(new - omega[1:-1]) <= self.TOL * (1 + np.abs(new)))
                omega[1:-1] = new
                if done:
                    break
        theta_dot_end = np.einsum("nij,nj->ni", _jr_inv(phi), omega[1:])
        d = dt[:, None]
        c = omega[:-1]
        self._a = (-2 * phi + d * c + d * theta_dot_end) / d**3
        self._b = (3 * phi - 2 * d * c - d * theta_dot_end) / d**2
        self._c = c
        self.times = t
        self.rotations = rotations

    def __call__(self, times: Any, order: int = 0) -> Any:
        if order not in (0, 1, 2):
            raise InputError("`order` must be 0, 1 or 2.")
        t = f64(times)
        if t.ndim > 1:
            raise InputError("`times` must be at most 1-dimensional.")
        single = t.ndim == 0
        t = np.atleast_1d(t)
        i = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2)
        tau = (t - self.times[i])[:, None]
        a, b, c = self._a[i], self._b[i], self._c[i]
        theta = ((a * tau + b) * tau + c) * tau
        if order == 0:
            result: Any = self.rotations[i] * Rotation.from_rotvec(theta)
        else:
            theta_dot = (3 * a * tau + 2 * b) * tau + c
            jr = _jr(theta)
            if order == 1:
                result = np.einsum("nij,nj->ni", jr, theta_dot)
            else:
                theta_ddot = 6 * a * tau + 2 * b
                result = np.einsum("nij,nj->ni", jr, theta_ddot) + _nonlinear(theta, theta_dot)
        return result[0] if single else result
