"""Wahba's problem with covariance: TRIAD, Davenport's q method, QUEST, FOAM and the SVD solution, each with the
attitude's error covariance (Shuster & Oh 1981; Markley & Crassidis 2014, ch. 5)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import f64
from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError
from quatdyn.estimation.attitude._common import F64, _rotation_of



#: the solvers of Wahba's problem :func:`solve` takes as ``method``
METHODS = ("triad", "davenport", "quest", "foam", "svd")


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
        from quatdyn._core.tables import WXYZ, frame

        return frame([("q_nb", self.q_nb[None, :], "1", WXYZ), ("covariance", self.covariance[None], "rad²", None),
                      ("loss", np.array([self.loss]), "1", None)], "AttitudeSolution.to_pandas", method=self.method)

    def _repr_html_(self) -> str:
        """Jupyter's view: the attitude, its 1σ per body axis and the loss."""
        from quatdyn._core.tables import html_table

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
