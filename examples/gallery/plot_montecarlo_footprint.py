"""
A Monte Carlo footprint on Dask
===============================

The warhead case of seed 001's re-entry study with twelve dispersed inputs (entry angle, speed and heading, the
warhead's mass, shell and window thicknesses, aerodynamic and atmospheric errors: ``examples/montecarlo_warhead.toml``
in the repository), flown 64 times on a local Dask cluster (:func:`quatdyn.montecarlo.run`). The impacts scatter
about the nominal; the χ² ellipses and the circular error probable come from the study's summary. The full study
is 10⁴ runs: ``quatdyn montecarlo examples/montecarlo_warhead.toml``.
"""

import math
import pathlib
import tempfile

import matplotlib.pyplot as plt
import numpy as np

import quatdyn.montecarlo as mc

study = pathlib.Path("../montecarlo_warhead.toml")  # the gallery runs from examples/gallery
with tempfile.TemporaryDirectory() as out:
    res = mc.run(study, runs=64, chunk=16, out=pathlib.Path(out) / "warhead", workers=2)
    # the statistics come with the result; the columns and the table are read from the study directory
    summary = res.summary()
    x, y = res.column("downrange"), res.column("crossrange")
    runs = res.runs

# %%
fig, ax = plt.subplots(figsize=(7, 5.5))
ax.scatter(x, y, s=10, alpha=0.6, label=f"impacts ({np.isfinite(x).sum()} runs)")
fp = summary["footprint"]
theta = np.linspace(0, 2 * np.pi, 200)
for ell, color in zip(fp["ellipses"], ("tab:green", "tab:olive", "tab:red")):
    a, b = ell["semi_axes"]
    ang = math.radians(ell["angle_deg"])
    ex, ey = a * np.cos(theta), b * np.sin(theta)
    ax.plot(ell["center"][0] + ex * math.cos(ang) - ey * math.sin(ang),
            ell["center"][1] + ex * math.sin(ang) + ey * math.cos(ang), color=color,
            label=f"{ell['probability']:.0%} ellipse")
m = fp["mean_point"]
r50 = fp["cep50"][0]
ax.plot(m[0] + r50 * np.cos(theta), m[1] + r50 * np.sin(theta), "k--", lw=1, label=f"CEP50 = {r50:.0f} m")
ax.plot(0, 0, "rx", ms=10, label="nominal impact")
ax.set(aspect="equal", xlabel="downrange [m]", ylabel="crossrange, right of track [m]", title="impact footprint")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
fig.tight_layout()

# %%
# The runs as a table (pandas), one row per run with its sampled inputs and figures of merit:
runs[["downrange", "crossrange", "impact_speed", "peak_axial_load"]].describe()
