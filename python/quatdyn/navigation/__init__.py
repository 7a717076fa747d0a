"""quatdyn.navigation: strapdown inertial navigation on WGS-84 (Rust: ``quatdyn-nav``) — IMU increments, Ignagni's
coning and sculling, the mechanization on the position quaternion, and the trajectory-to-IMU generator that is
its oracle (docs/navigation.md)."""

from quatdyn.navigation.strapdown import ImuData, NavSolution, NavState, rotation_increments, strapdown
from quatdyn.navigation.trajectory import Segment, imu_from_trajectory

__all__ = ["ImuData", "NavSolution", "NavState", "Segment", "imu_from_trajectory", "rotation_increments",
           "strapdown"]
