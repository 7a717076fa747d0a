"""quatdyn.navigation: strapdown inertial navigation and INS/GNSS on WGS-84 (Rust: ``quatdyn-nav``) — IMU
increments, Ignagni's coning and sculling, the mechanization on the position quaternion, the trajectory-to-IMU
generator that is its oracle, the IMU error model with three grades and the Allan deviation, and the loosely
coupled error-state filter with its smoother (docs/navigation.md).

>>> import quatdyn.navigation as nav
>>> s = nav.NavState(55.0, 37.6, 150.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
>>> imu, truth = nav.imu_from_trajectory(s, [nav.Segment.straight(10.0)], rate_hz=10.0)
>>> float(abs(nav.strapdown(s, imu).lat[-1] - 55.0)) < 1e-12
True
"""

from quatdyn.navigation import imu as _imu
from quatdyn.navigation import integrated as _integrated
from quatdyn.navigation.imu import AllanDeviation, ImuErrors, allan_deviation
from quatdyn.navigation.integrated import GnssData, InsGnssSolution, align_fine, ins_gnss
from quatdyn.navigation.strapdown import ImuData, NavSolution, NavState, align_coarse, rotation_increments, strapdown
from quatdyn.navigation.trajectory import Segment, imu_from_trajectory

__all__ = ["ERROR_STATES", "IMU_GRADES", "AllanDeviation", "GnssData", "ImuData", "ImuErrors", "InsGnssSolution",
           "NavSolution", "NavState", "Segment", "align_coarse", "align_fine", "allan_deviation", "imu_from_trajectory", "ins_gnss",
           "rotation_increments", "strapdown"]

#: Representative IMU grades, ``consumer``, ``tactical`` and ``navigation``, each an :class:`ImuErrors` naming its
#: source (after Groves 2013, Tables 4.1–4.3, and the datasheets named).
IMU_GRADES = _imu.IMU_GRADES
#: (name, unit) of the 15 error states of :func:`ins_gnss`, in order: δr and δv in NED, ψ, δb_g, δb_a.
ERROR_STATES = _integrated.ERROR_STATES
