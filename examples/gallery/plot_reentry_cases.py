"""
The three re-entry cone cases
=============================

Seed 001's 6-DOF study of a spinning sphere-cone entering at 7 km/s and −25°: the empty cone, the cone with a
radar-fuze window cut into its side (a CG offset and a product of inertia), and the cone with the warhead's mass
as well (:func:`quatdyn.reentry.run`). The total angle of attack converges as the dynamic pressure builds; the
window's asymmetry trims the body and couples pitch into roll.
"""

import matplotlib.pyplot as plt
import numpy as np

import quatdyn.reentry as reentry

results = {case: reentry.run(case=case) for case in ("empty", "window", "warhead")}

# %%
fig, axes = plt.subplots(2, 2, figsize=(10, 7))
for case, res in results.items():
    km = res["altitude"] / 1e3
    axes[0, 0].plot(res["speed"] / 1e3, km, label=case)
    axes[0, 1].semilogx(res["alpha_total"].clip(1e-3), km, label=case)
    axes[1, 0].plot(res["axial_load"], km, label=case)
    axes[1, 1].plot(res["t"], res["p"] / (2 * np.pi), label=case)
axes[0, 0].set(xlabel="speed [km/s]", ylabel="altitude [km]", title="speed")
axes[0, 1].set(xlabel="total angle of attack [deg]", ylabel="altitude [km]", title="angle of attack")
axes[1, 0].set(xlabel="axial load [g]", ylabel="altitude [km]", title="deceleration")
axes[1, 1].set(xlabel="t [s]", ylabel="spin [rev/s]", title="roll rate")
for ax in axes.flat:
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
fig.tight_layout()

# %%
# The summaries side by side (``summary_frame()`` is one row per result, units in ``.attrs``):
import pandas as pd

summary = pd.concat([r.summary_frame() for r in results.values()])  # indexed by case
summary[["peak_axial_load", "peak_axial_load_altitude", "peak_dynamic_pressure",
         "spin_at_peak_q", "final_speed", "flight_time", "trim_angle"]].T

# %%
# The warhead case in 3-D, interactive: drag to turn it, play to fly it. The body is drawn in the velocity
# frame, so what moves is its attitude relative to the air (:func:`quatdyn.viz.plotly_animation`; in a Jupyter
# notebook the figure shows itself the same way).
import quatdyn.viz as viz

viz.plotly_animation(viz.reentry_scene(results["warhead"], n_frames=60))
