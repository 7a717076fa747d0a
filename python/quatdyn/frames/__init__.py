"""quatdyn.frames: time scales, ECI/ECEF, WGS-84 geodesy, local and radar frames, orbital elements, gravity.

Conventions (CONVENTIONS.md): SI units; angles in degrees where a function takes ``deg=True`` (the default for
geodetic and local-frame functions, as in pymap3d), radians otherwise; positions (..., 3) in metres, vectorized
over leading dimensions. ECEF = ITRS (WGS-84 axes); ECI = GCRS, or the launch-epoch inertial frame for simulations.
Rotations come back as :class:`quatdyn.Quaternion` (scalar first) mapping the second-named frame's vectors into the
first (``q_itrs_gcrs`` maps GCRS vectors to ITRS).

Examples
--------
>>> import numpy as np
>>> import quatdyn.frames as fr
>>> xyz = fr.geodetic_to_ecef(34.0, -117.5, 400.0)
>>> np.round(fr.ecef_to_geodetic(xyz), 6)                           # WGS-84 there and back
array([  34. , -117.5,  400. ])
"""

from quatdyn.frames import _common
from quatdyn.frames.geodesy import (RadarFace, aer_to_ecef, aer_to_enu, ecef_to_aer, ecef_to_enu, ecef_to_geodetic,
                                    ecef_to_ned, enu_to_aer, enu_to_ecef, geodetic_to_ecef, ned_to_ecef)
from quatdyn.frames.gravity import gravity_ecef, gravity_gcrs
from quatdyn.frames.inertial import ecef_to_launch, gcrs_to_itrs, gcrs_to_itrs_matrix, itrs_to_gcrs, launch_to_ecef, q_itrs_gcrs
from quatdyn.frames.orbits import OrbitalElements, elements_to_state, mean_to_true_anomaly, solve_kepler, state_to_elements
from quatdyn.frames.time import Epoch, earth_rotation_angle, gast, gmst

__all__ = ["MU_EARTH", "OMEGA_EARTH", "Epoch", "OrbitalElements", "RadarFace", "aer_to_ecef", "aer_to_enu",
           "earth_rotation_angle", "ecef_to_aer", "ecef_to_enu", "ecef_to_geodetic", "ecef_to_launch", "ecef_to_ned",
           "elements_to_state", "enu_to_aer", "enu_to_ecef", "gast", "gcrs_to_itrs", "gcrs_to_itrs_matrix",
           "geodetic_to_ecef", "gmst", "gravity_ecef", "gravity_gcrs", "itrs_to_gcrs", "launch_to_ecef",
           "mean_to_true_anomaly", "ned_to_ecef", "q_itrs_gcrs", "solve_kepler", "state_to_elements"]

#: the Earth's gravitational parameter GM (m³/s², WGS-84 / EGM2008)
MU_EARTH: float = _common.MU_EARTH
#: the Earth's rotation rate relative to the stars (rad/s, WGS-84)
OMEGA_EARTH: float = _common.OMEGA_EARTH
