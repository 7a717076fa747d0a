"""quatdyn: characterize rotating and spinning bodies with quaternions.

``Rotation``, ``Slerp`` and ``RotationSpline`` are drop-ins for ``scipy.spatial.transform`` (scipy's conventions:
scalar-last quaternions by default). ``Quaternion`` is the seeds' algebra on numpy arrays, scalar first
(w, x, y, z), Hamilton product. Conventions: CONVENTIONS.md. Every error quatdyn raises on purpose is a
``QuatdynError`` (a ``ValueError``): see ``quatdyn.errors``.
"""

from ._quatdyn import __version__
from ._quaternion import Quaternion
from ._rotation import Rotation, Slerp
from ._spline import RotationSpline
from .errors import (InputError, IntegrationError, InternalError, MissingExtraError, QuatdynError, ResultFileError,
                     ScenarioError, ZeroNormError)

__all__ = ["InputError", "IntegrationError", "InternalError", "MissingExtraError", "QuatdynError", "Quaternion",
           "ResultFileError", "Rotation", "RotationSpline", "ScenarioError", "Slerp", "ZeroNormError", "__version__"]
