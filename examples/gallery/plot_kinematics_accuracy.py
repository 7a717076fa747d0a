"""
Why quaternions are more accurate
=================================

Seed 001's comparison: one torque-free body tumbling end over end, propagated with fixed-step RK4 by
quaternions (with and without the norm-stabilizing term), by a direction-cosine matrix and by yaw-pitch-roll
angles, each against the closed-form attitude of an axisymmetric body
(:func:`quatdyn.dynamics.kinematics_accuracy`). The Euler angles fail each time the pitch passes ±90°; the
DCM drifts off orthogonality; the stabilized quaternion keeps ‖q‖ = 1 to rounding.
"""

import matplotlib.pyplot as plt
import numpy as np

import quatdyn.dynamics as dyn

res = dyn.kinematics_accuracy(t_end=120.0, dt=0.02)
methods = {"quaternion": "quaternion", "quaternion_stabilized": "quaternion, stabilized", "dcm": "DCM",
           "euler": "yaw-pitch-roll"}

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
for key, label in methods.items():
    err = np.maximum(res[key]["attitude_error"], 1e-17)
    ax1.semilogy(res["t"], err, label=label)
    if key != "euler":
        ax2.semilogy(res["t"], np.maximum(np.abs(res[key]["constraint_error"]), 1e-17), label=label)
ax1.set_ylabel("attitude error [rad]")
ax1.legend(fontsize=8)
ax2.set_ylabel("constraint error")
ax2.set_xlabel("t [s]")
ax2.legend(fontsize=8)
ax1.set_title(f"RK4 at dt = {res['dt']} s")
fig.tight_layout()

for key, label in methods.items():
    print(f"{label:24s} worst attitude error {np.max(res[key]['attitude_error']):.2e} rad")
