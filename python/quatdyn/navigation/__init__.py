"""quatdyn.navigation: strapdown inertial navigation and INS/GNSS on WGS-84 (Rust: ``quatdyn-nav``) — IMU
increments, Ignagni's coning and sculling, the mechanization on the position quaternion, the trajectory-to-IMU
generator that is its oracle, the IMU error model with three grades and the Allan deviation, and the loosely
coupled error-state filter with its smoother (docs/navigation.md)."""

from quatdyn.navigation.imu import IMU_GRADES, AllanDeviation, ImuErrors, allan_deviation
from quatdyn.navigation.ins_gnss import ERROR_STATES, GnssData, InsGnssSolution, ins_gnss
from quatdyn.navigation.strapdown import ImuData, NavSolution, NavState, rotation_increments, strapdown
from quatdyn.navigation.trajectory import Segment, imu_from_trajectory

__all__ = ["ERROR_STATES", "IMU_GRADES", "AllanDeviation", "GnssData", "ImuData", "ImuErrors", "InsGnssSolution",
           "NavSolution", "NavState", "Segment", "allan_deviation", "imu_from_trajectory", "ins_gnss",
           "rotation_increments", "strapdown"]
