"""quatdyn.dynamics: mass properties, attitude and 6-DOF propagation, torque-free closed forms.

Conventions (CONVENTIONS.md): quaternions scalar-first (w, x, y, z), Hamilton product; ``q_nb`` rotates body
vectors into the inertial reference frame n, v_n = q_nb ⊗ v_b ⊗ q_nb* (``q_ib`` in the 6-DOF, i the inertial
frame); ``omega_b`` is the body rate relative to that inertial frame, in body axes (rad/s) — Euler's equations hold
only for the rate relative to an inertial frame; inertia about the CG in body axes (kg·m²); SI units throughout.
The names without a frame (``q0``, ``omega0``, ``result.q``) still work and warn (DeprecationWarning).

Options of a run are a :class:`PropagationOptions` (validated once, picklable) or the same keywords given to
:func:`simulate_attitude` / :func:`simulate` directly.

Each propagation is one call into Rust. Python callables (torques, loads, events) are accepted for prototyping;
they are called several times per step with the GIL held, so such runs are much slower than the built-in models.

Examples
--------
>>> import numpy as np
>>> import quatdyn.dynamics as dyn
>>> body = dyn.MassProperties.solid_cylinder(10.0, 0.2, 1.0)
>>> res = dyn.simulate_attitude(body, [1, 0, 0, 0], [0.0, 0.0, 3.0], (0.0, 10.0), t_eval=[0.0, 10.0])
>>> np.round(res.omega_b[-1], 12)                       # a steady spin about the symmetry axis
array([0., 0., 3.])
"""

from quatdyn.dynamics import propagation
from quatdyn.dynamics.closed_forms import kinematics_accuracy, torque_free_axisymmetric, torque_free_jacobi
from quatdyn.dynamics.mass import MassProperties, PrincipalAxes
from quatdyn.dynamics.propagation import (AttitudeResult, EventRecord, SixDofResult, read_attitude_result, simulate,
                                          simulate_attitude, stop_below_radius)

__all__ = ["ATTITUDE_COLUMNS", "AttitudeResult", "EventRecord", "MassProperties", "PrincipalAxes", "PropagationOptions",
           "SixDofResult", "kinematics_accuracy", "read_attitude_result", "simulate", "simulate_attitude",
           "stop_below_radius", "torque_free_axisymmetric", "torque_free_jacobi"]

#: Propagation options, validated once in Rust (method, rtol, atol, dt, max_step, max_steps, stabilization, t_eval,
#: max_output); keyword-only, picklable.
PropagationOptions = propagation.PropagationOptions
#: (name, unit, description) of the columns :meth:`AttitudeResult.to_parquet` writes.
ATTITUDE_COLUMNS = propagation.ATTITUDE_COLUMNS
