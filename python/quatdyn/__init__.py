"""quatdyn: characterize rotating and spinning bodies with quaternions.

``Rotation``, ``Slerp``, ``RotationSpline`` and ``RigidTransform`` are drop-ins for ``scipy.spatial.transform`` (scipy's conventions:
scalar-last quaternions by default). ``Quaternion`` is the seeds' algebra on numpy arrays, scalar first
(w, x, y, z), Hamilton product; ``DualQuaternion`` likewise for rigid motions. Conventions: CONVENTIONS.md. Every error quatdyn raises on purpose is a
``QuatdynError`` (a ``ValueError``): see ``quatdyn.errors``.

Examples
--------
>>> import numpy as np
>>> import quatdyn
>>> r = quatdyn.Rotation.from_euler("ZYX", [90, 0, 0], degrees=True)      # scipy's interface
>>> q = quatdyn.Quaternion.from_rotation(r)                              # the seeds' algebra, scalar first
>>> bool(np.allclose(r.apply([1.0, 0.0, 0.0]), q.rotate([1.0, 0.0, 0.0])))
True
"""

from quatdyn._quatdyn import __version__
from quatdyn.transform import DualQuaternion, Quaternion, RigidTransform, Rotation, RotationSpline, Slerp
from quatdyn.errors import (InputError, IntegrationError, InternalError, MissingExtraError, QuatdynError, ResultFileError,
                             ScenarioError, ZeroNormError, ZeroWeightsError)

__all__ = ["DualQuaternion", "InputError", "IntegrationError", "InternalError", "MissingExtraError", "QuatdynError",
           "Quaternion", "ResultFileError", "RigidTransform", "Rotation", "RotationSpline", "ScenarioError", "Slerp", "ZeroNormError",
           "ZeroWeightsError", "__version__"]
