"""
A ground track: ECI to ECEF
===========================

An orbit like the International Space Station's, propagated by Kepler's equation in the inertial frame (GCRS),
turned into Earth-fixed coordinates (ITRS, IAU 2006/2000B precession-nutation and the Earth rotation angle,
:func:`quatdyn.frames.gcrs_to_itrs`) and into WGS-84 latitude and longitude. In the inertial frame the orbit
closes on itself; on the rotating Earth each pass lands about 23° further west.
"""

import matplotlib.pyplot as plt
import numpy as np

import quatdyn.frames as fr

a, e, inc, raan, argp = 6_778_137.0, 0.0005, 51.6, 40.0, 0.0  # m, 1, deg, deg, deg
n = np.sqrt(fr.MU_EARTH / a**3)  # mean motion, rad/s
t = np.arange(0.0, 3 * 2 * np.pi / n, 30.0)  # three orbits, every 30 s
nu = fr.mean_to_true_anomaly(n * t, e)
r_gcrs, v_gcrs = fr.elements_to_state(a, e, np.radians(inc), np.radians(raan), np.radians(argp), nu)

epochs = fr.Epoch.from_utc("2024-03-20T12:00:00", ut1_minus_utc=-0.0103).plus_seconds(t)
r_itrs = fr.gcrs_to_itrs(r_gcrs, epochs)
lat, lon, h = fr.ecef_to_geodetic(r_itrs).T

# %%
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1.6, 1]})
wrap = np.flatnonzero(np.abs(np.diff(lon)) > 180) + 1  # break the line where it crosses ±180°
for seg_lat, seg_lon in zip(np.split(lat, wrap), np.split(lon, wrap)):
    ax1.plot(seg_lon, seg_lat, color="tab:blue")
ax1.set(xlim=(-180, 180), ylim=(-90, 90), xlabel="longitude [deg]", ylabel="geodetic latitude [deg]",
        title="ground track, three orbits")
ax1.grid(alpha=0.3)

ax2.plot(r_gcrs[:, 0] / 1e3, r_gcrs[:, 1] / 1e3, label="GCRS (inertial)")
ax2.plot(r_itrs[:, 0] / 1e3, r_itrs[:, 1] / 1e3, label="ITRS (Earth-fixed)")
ax2.add_patch(plt.Circle((0, 0), 6378.137, color="0.85"))
ax2.set(aspect="equal", xlabel="x [km]", ylabel="y [km]", title="seen from the north pole")
ax2.legend(fontsize=8, loc="lower left")
fig.tight_layout()

print(f"period {2 * np.pi / n / 60:.2f} min; altitude {h.min() / 1e3:.1f}–{h.max() / 1e3:.1f} km; "
      f"max latitude {lat.max():.2f}°")
