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

from quatdyn.estimation.attitude import wahba
from quatdyn.estimation.attitude.bingham import Bingham, TangentNormal
from quatdyn.estimation.attitude.mekf import MEKF, MEKFRun, Update
from quatdyn.estimation.attitude.sensors import simulate_gyro, simulate_star_tracker, simulate_vectors
from quatdyn.estimation.attitude.wahba import AttitudeSolution, davenport, foam, quest, solve, svd, triad

__all__ = ["MEKF", "METHODS", "AttitudeSolution", "Bingham", "MEKFRun", "TangentNormal", "Update", "davenport", "foam",
           "quest", "simulate_gyro", "simulate_star_tracker", "simulate_vectors", "solve", "svd", "triad"]

#: the solvers of Wahba's problem :func:`solve` takes as ``method``
METHODS = wahba.METHODS
