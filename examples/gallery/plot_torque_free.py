"""
Torque-free motion and the Dzhanibekov flip
===========================================

A body spun almost exactly about its intermediate axis (moments 1, 2, 3 kg·m²) flips over and back again at
regular intervals: the tennis-racket theorem, seen on the ISS by Vladimir Dzhanibekov. The numerical solution of
Euler's equations with the quaternion kinematics (:func:`quatdyn.dynamics.simulate_attitude`) lies on the closed
form in Jacobi elliptic functions (:func:`quatdyn.dynamics.torque_free_jacobi`), and energy and angular momentum
stay constant.
"""

import matplotlib.pyplot as plt
import numpy as np

import quatdyn.dynamics as dyn

moments = np.array([1.0, 2.0, 3.0])  # kg·m²
omega0_b = np.array([1e-3, 2.0, 1e-3])  # rad/s, almost about the intermediate axis y_b
t = np.linspace(0.0, 60.0, 3001)

num = dyn.simulate_attitude(moments, [1, 0, 0, 0], omega0_b, (0.0, 60.0), t_eval=t, rtol=1e-12, atol=1e-12)
exact = dyn.torque_free_jacobi(moments, omega0_b, t)

fig, ax = plt.subplots(figsize=(8, 3.8))
for k, (name, color) in enumerate(zip("xyz", ("tab:red", "tab:green", "tab:blue"))):
    ax.plot(t, exact["omega_b"][:, k], color=color, lw=3, alpha=0.35, label=f"ω_{name} closed form")
    ax.plot(num.t, num.omega_b[:, k], "--", color=color, lw=1, label=f"ω_{name} DOP853")
ax.set(xlabel="t [s]", ylabel="body rate [rad/s]", title="the intermediate-axis flip")
ax.legend(ncol=3, fontsize=7)
fig.tight_layout()

print("largest |ω_num − ω_exact|:", f"{np.max(np.abs(num.omega_b - exact['omega_b'])):.1e} rad/s")
print("energy drift:", f"{num.energy[-1] - num.energy[0]:.1e} J")
