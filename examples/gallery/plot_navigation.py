"""
Strapdown navigation, free and aided
====================================

gnss-ins-sim's issue 43 case: 100 m/s north, then a 180° turn in 10 s. From the generator's exact increments
(:func:`quatdyn.navigation.imu_from_trajectory`), the 2-sample strapdown stays within millimetres of the truth.
A tactical-grade IMU drawn from :data:`quatdyn.navigation.IMU_GRADES` drifts by metres over the same minute.
The INS/GNSS filter (:func:`quatdyn.navigation.ins_gnss`) with 1 Hz fixes holds that error inside its own 3σ.
"""

import math
from dataclasses import replace

import matplotlib.pyplot as plt
import numpy as np

import quatdyn.navigation as nav

start = nav.NavState(32.0, 120.0, 0.0, [100.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
segments = [nav.Segment.straight(20.0), nav.Segment.turn(10.0, 180.0), nav.Segment.straight(30.0)]
imu, truth = nav.imu_from_trajectory(start, segments, rate_hz=100.0)

A, E2 = 6378137.0, 6.69437999014e-3
lat0 = math.radians(32.0)
rn = A * (1 - E2) / (1 - E2 * math.sin(lat0) ** 2) ** 1.5
re = A / math.sqrt(1 - E2 * math.sin(lat0) ** 2)


def north_east(sol, idx):
    return np.column_stack([np.radians(truth.lat[idx] - sol.lat) * rn,
                            np.radians(truth.lon[idx] - sol.lon) * re * math.cos(lat0)])


perfect = nav.strapdown(start, imu, coning=2)
errors = replace(nav.IMU_GRADES["tactical"], gyro_scale=0.0, accel_scale=0.0)
measured, _ = errors.corrupt(imu, seed=4)
free = nav.strapdown(start, measured, coning=2)
rng = np.random.default_rng(1)
k = np.arange(100, len(truth.t), 100)
gnss = nav.GnssData(truth.t[k], truth.lat[k] + np.degrees(2.0 * rng.standard_normal(len(k)) / rn),
                    truth.lon[k] + np.degrees(2.0 * rng.standard_normal(len(k)) / (re * math.cos(lat0))),
                    truth.alt[k] + 2.0 * rng.standard_normal(len(k)), 2.0)
aided = nav.ins_gnss(start, measured, gnss, errors)

fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
axes[0].plot(truth.lon, truth.lat, "k", lw=3, alpha=0.3, label="truth")
axes[0].plot(free.lon, free.lat, label="tactical IMU, free")
axes[0].plot(aided.lon, aided.lat, "--", label="INS/GNSS")
axes[0].set(xlabel="longitude [°]", ylabel="latitude [°]", title="the turn")
axes[0].legend(fontsize=7)
ia = np.rint(aided.t * 100).astype(int)
e_aided = north_east(aided, ia)
axes[1].semilogy(perfect.t, np.hypot(*north_east(perfect, np.arange(0, len(truth.t), 2)).T) + 1e-9,
                 label="exact increments, 2-sample")
axes[1].semilogy(free.t, np.hypot(*north_east(free, np.arange(0, len(truth.t), 2)).T) + 1e-9,
                 label="tactical IMU, free inertial")
axes[1].semilogy(aided.t, np.hypot(*e_aided.T) + 1e-9, label="tactical IMU with 1 Hz GNSS")
axes[1].semilogy(aided.t, 3 * np.hypot(aided.sigma[:, 0], aided.sigma[:, 1]), ":", label="its 3σ")
axes[1].set(xlabel="t [s]", ylabel="horizontal error [m]", title="error against the truth")
axes[1].legend(fontsize=7)
fig.tight_layout()
