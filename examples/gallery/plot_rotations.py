"""
Rotations and Euler sequences
=============================

One attitude in the forms the seeds use: the aerospace 3-2-1 sequence (yaw ψ, pitch θ, roll φ), the orbital
3-1-3 sequence (Ω, i, ω), the quaternion and the matrix. quatdyn's :class:`~quatdyn.Rotation` speaks scipy's
conventions (scalar-last quaternions); :class:`~quatdyn.Quaternion` is the seeds' algebra, scalar first, with the
point-rotation operator L_q(v) = q v q* and the frame-rotation operator L_q*(v) = q* v q.
"""

import matplotlib.pyplot as plt
import numpy as np

from quatdyn import Quaternion, Rotation

# %%
# The aerospace sequence: body axes from local-level axes by yaw about z, pitch about the new y, roll about the
# newest x (intrinsic "ZYX" in scipy's spelling).
yaw, pitch, roll = 30.0, 20.0, 10.0
r_nb = Rotation.from_euler("ZYX", [yaw, pitch, roll], degrees=True)
q_nb = Quaternion.from_rotation(r_nb)
print("q_nb (w, x, y, z):", np.round(np.asarray(q_nb), 6))
print("R_nb:\n", np.round(r_nb.as_matrix(), 6))

# %%
# The same attitude read back in the orbital 3-1-3 sequence, and the round trip to 3-2-1.
print("3-1-3 (deg):", np.round(r_nb.as_euler("ZXZ", degrees=True), 6))
print("3-2-1 (deg):", np.round(r_nb.as_euler("ZYX", degrees=True), 6))

# %%
# Point rotation and frame rotation are inverse operators: L_q turns a body vector into its local-level
# components, L_q* takes them back.
v_b = np.array([1.0, 0.0, 0.0])
v_n = q_nb.rotate(v_b)
print("v_n = L_q(v_b):", np.round(v_n, 6), " back:", np.round(q_nb.rotate_frame(v_n), 6))

# %%
# Each elementary rotation of the sequence, drawn as the body axes after it. At pitch = ±90° the first and third
# axes line up (gimbal lock): yaw and roll are then only defined together, and ``as_euler`` says so.
fig = plt.figure(figsize=(10, 3.4))
steps = [("level", Rotation.identity()), (f"yaw {yaw:g}°", Rotation.from_euler("Z", yaw, degrees=True)),
         (f"+ pitch {pitch:g}°", Rotation.from_euler("ZY", [yaw, pitch], degrees=True)),
         (f"+ roll {roll:g}°", r_nb)]
for k, (title, r) in enumerate(steps):
    ax = fig.add_subplot(1, 4, k + 1, projection="3d")
    for axis, color in zip(r.as_matrix().T, ("tab:red", "tab:green", "tab:blue")):
        ax.quiver(0, 0, 0, *axis, color=color, linewidth=2)
    ax.set(xlim=(-1, 1), ylim=(-1, 1), zlim=(-1, 1), xticks=[], yticks=[], zticks=[], title=title)
    ax.view_init(elev=25, azim=-60)
fig.suptitle("body axes x (red), y (green), z (blue) in the local-level frame")
fig.tight_layout()

# %%
import warnings

with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    angles = Rotation.from_euler("ZYX", [30, 90, 10], degrees=True).as_euler("ZYX", degrees=True)
print("at pitch 90°:", np.round(angles, 6), "—", caught[0].message if caught else "no warning")
