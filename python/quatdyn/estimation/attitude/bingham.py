"""Distributions of attitude: the tangent-space normal on SO(3) and the Bingham distribution on the unit quaternions,
and the match between them."""

from __future__ import annotations

from typing import Any

import numpy as np

from quatdyn import _quatdyn as _k
from quatdyn.transform.quaternion import hamilton
from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError
from quatdyn.estimation.attitude._common import F64, _quat_rows, _rng, _rotation_of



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
        return hamilton(np.broadcast_to(self.mean_nb, d.shape), d)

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
        cols = hamilton(np.broadcast_to(d.mean_nb, (3, 4)), pure)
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
        v = hamilton(np.broadcast_to(conj, (3, 4)), self.m[:, others].T)[:, 1:]
        lam = -2.0 / self.z[others]
        return TangentNormal(mean, (v.T * lam) @ v)
