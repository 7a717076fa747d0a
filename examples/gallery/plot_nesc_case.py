"""
An NESC check case: the tumbling brick
======================================

NASA's Engineering and Safety Center compared six-degree-of-freedom simulation tools on a set of check cases
(NASA/TM-2015-218675). Case 2 is a brick dropped from 30 000 ft over a rotating spherical Earth, tumbling with
body rates of (10, 20, 30) °/s and no aerodynamics. quatdyn flies the case's scenario
(:func:`quatdyn.flight.run`, ``examples/nesc/case02.toml`` in the repository) and is drawn over the reference
tools' time histories, which the repository keeps in the report's units (feet, degrees).
"""

import csv
import pathlib

import matplotlib.pyplot as plt
import numpy as np

import quatdyn.flight as flight

nesc = pathlib.Path("../nesc")  # the gallery runs from examples/gallery
res = flight.run(nesc / "case02.toml")

tools = {}
for f in sorted((nesc / "reference" / "atmos_02").glob("sim_*.csv")):
    with f.open() as fh:
        rows = list(csv.reader(fh))
    data = np.array([r[: len(rows[0])] for r in rows[1:]], dtype=float)
    tools[f.stem.replace("sim_", "tool ")] = dict(zip(rows[0], data.T))

# %%
panels = [("altitude", "altitudeMsl_ft", 1 / 0.3048, "altitude [ft]"),
          ("p", "bodyAngularRateWrtEi_deg_s_Roll", np.degrees(1.0), "roll rate [deg/s]"),
          ("q", "bodyAngularRateWrtEi_deg_s_Pitch", np.degrees(1.0), "pitch rate [deg/s]"),
          ("r", "bodyAngularRateWrtEi_deg_s_Yaw", np.degrees(1.0), "yaw rate [deg/s]")]
fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
for ax, (ours, theirs, factor, label) in zip(axes.flat, panels):
    for name, d in tools.items():
        if theirs in d:
            ax.plot(d["time"], d[theirs], lw=3, alpha=0.4, label=name)
    ax.plot(res["t"], res[ours] * factor, "k--", lw=1, label="quatdyn")
    ax.set(ylabel=label)
    ax.grid(alpha=0.3)
for ax in axes[1]:
    ax.set_xlabel("t [s]")
axes[0, 0].legend(fontsize=7)
fig.suptitle("NESC check case 2: quatdyn (dashed) over the reference tools")
fig.tight_layout()

# %%
# The largest difference from the tools' mean, over the samples all of them wrote:
for ours, theirs, factor, label in panels:
    curves = [np.interp(res["t"], d["time"], d[theirs]) for d in tools.values() if theirs in d]
    spread = np.ptp(curves, axis=0).max()
    worst = np.abs(res[ours] * factor - np.mean(curves, axis=0)).max()
    print(f"{label:20s} quatdyn vs the tools' mean {worst:.2e}; the tools' own spread {spread:.2e}")
