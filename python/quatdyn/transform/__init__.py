"""Rotations and rigid motions: Rotation, Slerp, RotationSpline, RigidTransform (scipy's drop-ins),
DualQuaternion and Quaternion (the seeds' algebra, scalar first), finite rotation groups.

>>> from quatdyn.transform import Quaternion, Rotation
>>> Rotation.from_quat([0, 0, 0, 1]).as_quat().tolist(), float(Quaternion(1, 0, 0, 0).w)
([0.0, 0.0, 0.0, 1.0], 1.0)
"""

from quatdyn.transform.quaternion import Quaternion
from quatdyn.transform.dual import DualQuaternion
from quatdyn.transform.rigid import RigidTransform
from quatdyn.transform.rotation import Rotation
from quatdyn.transform.slerp import Slerp
from quatdyn.transform.spline import RotationSpline

__all__ = ["DualQuaternion", "Quaternion", "RigidTransform", "Rotation", "RotationSpline", "Slerp"]
