"""
The radar tracker and its ±2σ bands
===================================

Seed 001's tracker in radar-face coordinates (:class:`quatdyn.tracking.RadarTracker`): log-range and direction
cosines with their rates, exact range-free constant-velocity dynamics, Joseph-form updates. The target is a
ballistic arc in uniform gravity (:func:`quatdyn.dynamics.simulate`); the radar measures range, range rate and two
direction cosines with white noise. A consistent filter keeps about 95 % of its errors inside ±2σ.
"""

import matplotlib.pyplot as plt
import numpy as np

import quatdyn.dynamics as dyn
import quatdyn.frames as fr
import quatdyn.tracking as tr

t = np.arange(0.0, 61.0, 1.0)
truth = dyn.simulate(1.0, np.eye(3), [45e3, 70e3, 45e3], [-900.0, -1400.0, -300.0], [1, 0, 0, 0], [0, 0, 0],
                     (0.0, 60.0), gravity=[0.0, 0.0, -9.80665], t_eval=t, rtol=1e-12, atol=1e-9)
q_enu_radar = fr.RadarFace(30.0, 20.0).q_enu_radar  # face boresight azimuth 30°, tilt 20°
r = q_enu_radar.rotate_frame(truth.r_i)  # ENU → radar face: the frame operator L_q*
v = q_enu_radar.rotate_frame(truth.v_i)

sigma_range, sigma_rate, sigma_u, R0 = 15.0, 0.5, 5e-4, 100e3
rng = np.random.default_rng(7)
rn = np.linalg.norm(r, axis=1)
z = np.column_stack([rn + sigma_range * rng.normal(size=t.size), r[:, 0] / rn + sigma_u * rng.normal(size=t.size),
                     r[:, 1] / rn + sigma_u * rng.normal(size=t.size),
                     np.einsum("ij,ij->i", r, v) / rn + sigma_rate * rng.normal(size=t.size)])

trk = tr.RadarTracker(R0, sigma_range=sigma_range, sigma_range_rate=sigma_rate, sigma_u=sigma_u, q_accel=40.0)
trk.initialize(*z[0], P0=np.diag([(sigma_range / rn[0]) ** 2, sigma_u**2, sigma_u**2,
                                  (2 * sigma_rate / rn[0]) ** 2, 2e-3**2, 2e-3**2]))
err, sig = [], []
for k in range(1, t.size):
    trk.step(t[k] - t[k - 1], *z[k])
    err.append(trk.x - tr.RadarTracker.state_from_cartesian(r[k], v[k], R0))
    sig.append(np.sqrt(np.diag(trk.P)))
err, sig = np.array(err), np.array(sig)

# %%
names = ["ln(R/R0)", "u_left", "u_up", "Ṙ/R [1/s]", "u̇_left [1/s]", "u̇_up [1/s]"]
fig, axes = plt.subplots(2, 3, figsize=(11, 5.5), sharex=True)
for k, ax in enumerate(axes.flat):
    ax.fill_between(t[1:], -2 * sig[:, k], 2 * sig[:, k], color="tab:blue", alpha=0.2, label="±2σ")
    ax.plot(t[1:], err[:, k], color="k", lw=1, label="error")
    ax.set_title(names[k], fontsize=9)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
for ax in axes[1]:
    ax.set_xlabel("t [s]")
axes[0, 0].legend(fontsize=7)
fig.suptitle("estimation error and the filter's ±2σ, one noisy run")
fig.tight_layout()

inside = np.mean(np.abs(err) <= 2 * sig)
print(f"{100 * inside:.0f} % of the errors inside ±2σ (95 % for a consistent filter)")
