"""The flights in 3-D: the attitude in the velocity frame, the nose rosette, and the cone — or a rigid vehicle's
equivalent box — as a :class:`~quatdyn.views.viz.Scene`.

Conventions (CONVENTIONS.md): velocity frame w with x_w along the air-relative velocity and z_w toward local
down in the vertical plane, so R_nw = R_z(heading)·R_y(flight-path angle) from NED; body axes x_b out of the
nose; ``q_wb`` rotates body vectors into w.

Examples
--------
>>> import quatdyn.reentry as reentry
>>> from quatdyn.studies import flight_scenes
>>> scene = flight_scenes.reentry_scene(reentry.run(case="warhead"), n_frames=20)
>>> scene.frame_name, len(scene.frames)
('w', 20)
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from quatdyn.errors import InputError
from quatdyn.studies.flight import FlightResult, Scenario, VehicleProperties, vehicle
from quatdyn.transform.rotation import Rotation
from quatdyn.views.viz import Scene, _check_exaggerate, _frame_indices, box_mesh, equivalent_box, sphere_cone_mesh

__all__ = ["exaggerate_swing", "flight_scene", "nose_rosette_deg", "reentry_scene", "velocity_frame_attitude"]

EntryResult = FlightResult
F64 = NDArray[np.float64]


def velocity_frame_attitude(result: "EntryResult") -> Rotation:
    """R_wb per sample of a re-entry result: body → velocity frame w, from the table's yaw/pitch/roll (q_ned_b)
    and air-relative heading/flight-path angle (R_ned_w = R_z(ψ)·R_y(γ), CONVENTIONS.md "Re-entry study").

    The angle between x_b and x_w is the total angle of attack: 90° nose-right of the velocity puts x_w on −y_b.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.reentry as reentry
    >>> import quatdyn.viz as viz
    >>> res = reentry.run(case="warhead")
    >>> r_wb = viz.velocity_frame_attitude(res)
    >>> x_b = r_wb.apply([1.0, 0.0, 0.0])                   # the nose in the velocity frame
    >>> bool(np.allclose(np.degrees(np.arccos(x_b[:, 0])), res["alpha_total"], atol=1e-6))   # its angle is α_t
    True
    """
    deg = np.radians
    r_nb = Rotation.from_euler("ZYX", np.column_stack([deg(result["yaw"]), deg(result["pitch"]),
                                                        deg(result["roll"])]))
    r_nw = Rotation.from_euler("ZYX", np.column_stack([deg(result["heading"]), deg(result["flight_path_angle"]),
                                                        np.zeros(len(result))]))
    return r_nw.inv() * r_nb


def nose_rosette_deg(r_wb: Rotation) -> F64:
    """x_b on the unit sphere about the velocity in azimuthal equidistant projection (N, 2) in degrees: the
    distance from the centre is α_t, first column toward +y_w, second toward −z_w (up).

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation
    >>> import quatdyn.viz as viz
    >>> r_wb = Rotation.from_euler("z", [[5.0]], degrees=True)          # nose 5° to the right of the velocity
    >>> np.round(viz.nose_rosette_deg(r_wb), 9)
    array([[ 5., -0.]])
    """
    x_b_w = np.asarray(r_wb.as_matrix())[:, :, 0]
    lateral = np.hypot(x_b_w[:, 1], x_b_w[:, 2])
    alpha = np.degrees(np.arctan2(lateral, x_b_w[:, 0]))
    scale = np.where(lateral > 0, alpha / np.where(lateral > 0, lateral, 1.0), 0.0)  # 0° branch: the centre
    return np.column_stack([x_b_w[:, 1] * scale, -x_b_w[:, 2] * scale])


def vehicle_of(result: "EntryResult") -> "VehicleProperties":
    """The vehicle a result flew, rebuilt from the scenario it carries."""
    if not result.scenario.strip():
        raise InputError(f"result {result.case!r} carries no scenario, so its vehicle is unknown: pass vehicle=")
    return vehicle(None, Scenario(result.scenario))


def exaggerate_swing(r_wb: Rotation, factor: float) -> Rotation:
    """R_wb with the tilt of x_b away from x_w (the swing, angle α_t) multiplied by ``factor`` and the rotation
    about x_b (the twist) kept: R = R_swing·R_twist, R_swing the shortest rotation taking x_w to x_b.

    Examples
    --------
    >>> import numpy as np
    >>> from quatdyn import Rotation
    >>> import quatdyn.viz as viz
    >>> r = viz.exaggerate_swing(Rotation.from_euler("zx", [[0.5, 30.0]], degrees=True), 10.0)
    >>> x_b = r.apply([1.0, 0.0, 0.0])
    >>> np.round(np.degrees(np.arccos(x_b[:, 0])), 9)           # the 0.5° tilt drawn as 5°
    array([5.])
    """
    if factor == 1.0:
        return r_wb
    x_b = np.asarray(r_wb.as_matrix())[:, :, 0]
    axis = np.cross([1.0, 0.0, 0.0], x_b)
    s = np.linalg.norm(axis, axis=1)
    alpha = np.arctan2(s, x_b[:, 0])
    unit = np.where(s[:, None] > 0, axis / np.where(s > 0, s, 1.0)[:, None], 0.0)  # 0° branch: no swing
    swing = Rotation.from_rotvec(unit * alpha[:, None])
    twist = swing.inv() * r_wb
    return Rotation.from_rotvec(unit * np.minimum(factor * alpha, math.pi)[:, None]) * twist


def reentry_scene(result: "EntryResult", vehicle: "VehicleProperties | None" = None, n_frames: int = 150,
                  exaggerate: float = 1.0) -> Scene:
    """The cone in the velocity frame w for a re-entry result (vehicle geometry from its scenario).
    ``exaggerate`` > 1 multiplies the drawn angle between x_b and the velocity (the title says so; the captions
    keep the true α_t) so a coning of tenths of a degree can be seen.

    Examples
    --------
    >>> import quatdyn.reentry as reentry
    >>> import quatdyn.viz as viz
    >>> scene = viz.reentry_scene(reentry.run(case="window"), n_frames=30, exaggerate=5.0)
    >>> len(scene.frames), scene.frame_name, "×5" in scene.title or "5" in scene.title
    (30, 'w', True)
    """
    _check_exaggerate(exaggerate)
    if len(result) < 2:
        raise InputError("the result has fewer than two samples; nothing to animate")
    v = vehicle if vehicle is not None else vehicle_of(result)
    if not math.isfinite(v.length):
        return flight_scene(result, v, n_frames)
    verts, tris = sphere_cone_mesh(math.radians(v.half_angle_deg), v.base_radius, v.nose_radius, v.length)
    verts = verts - v.cg_b
    r_true = velocity_frame_attitude(result)
    r_wb = exaggerate_swing(r_true, float(exaggerate))
    t = result["t"]
    frames = _frame_indices(t, n_frames)
    nose_w = np.asarray(r_wb.apply(-v.cg_b))
    h, speed, alpha = result["altitude"], result["speed"], result["alpha_total"]
    captions = [f"t = {t[i]:6.2f} s   h = {h[i] / 1e3:6.1f} km   V = {speed[i]:5.0f} m/s   "
                f"α_t = {alpha[i]:5.2f}°" for i in frames]
    title = f"{result.case}: cone in the velocity frame w"
    if exaggerate != 1.0:
        title += f" (tilt from v_air drawn ×{exaggerate:g})"
    return Scene(title=title, frame_name="w", t=t, frames=frames,
                 r_db=r_wb, vertices_b=verts, triangles=tris,
                 axis_lengths=(-float(v.cg_b[0]) + 0.2 * v.length, 2.2 * v.base_radius, 2.2 * v.base_radius),
                 arrow_d=np.tile([1.0, 0.0, 0.0], (len(frames), 1)), arrow_label="v_air", trail_d=nose_w,
                 captions=captions, extent=0.8 * v.length, rosette_deg=nose_rosette_deg(r_true))


def flight_scene(result: "EntryResult", vehicle: "VehicleProperties | None" = None, n_frames: int = 150) -> Scene:
    """A rigid vehicle (no geometry) drawn as its equivalent uniform box (:func:`equivalent_box`) turned by its
    attitude relative to local NED (the yaw/pitch/roll columns); the arrow is the air-relative velocity.

    Examples
    --------
    >>> import quatdyn.flight as flight
    >>> import quatdyn.viz as viz
    >>> scene = viz.flight_scene(flight.run("examples/nesc/case02.toml"), n_frames=12)
    >>> len(scene.frames), scene.triangles.shape
    (12, (12, 3))
    """
    if len(result) < 2:
        raise InputError("the result has fewer than two samples; nothing to animate")
    v = vehicle if vehicle is not None else vehicle_of(result)
    half, r_bp = equivalent_box(v.mass, v.inertia_cg_b)
    box, tris = box_mesh(half)
    verts = box @ r_bp.T
    ypr = np.column_stack([result["yaw"], result["pitch"], result["roll"]])
    r_nb = Rotation.from_euler("ZYX", ypr, degrees=True)
    t = result["t"]
    frames = _frame_indices(t, n_frames)
    v_ned = np.column_stack([result["v_north"] - result["wind_north"], result["v_east"] - result["wind_east"],
                             result["v_down"] - result["wind_down"]])
    vn = np.linalg.norm(v_ned, axis=1, keepdims=True)
    arrow = np.where(vn > 0, v_ned / np.where(vn > 0, vn, 1.0), np.array([0.0, 0.0, 1.0]))[frames]
    reach = float(np.max(np.linalg.norm(verts, axis=1)))
    tip = np.asarray(r_nb.apply([reach, 0.0, 0.0]))
    h, speed = result["altitude"], result["speed"]
    captions = [f"t = {t[i]:6.2f} s   h = {h[i]:8.1f} m   V_air = {speed[i]:6.1f} m/s" for i in frames]
    return Scene(title=f"{result.case}: attitude relative to local NED (x north, y east, z down)",
                 frame_name="NED", t=t, frames=frames, r_db=r_nb, vertices_b=verts, triangles=tris,
                 axis_lengths=(1.4 * reach, 1.4 * reach, 1.4 * reach), arrow_d=arrow, arrow_label="v_air",
                 trail_d=tip, captions=captions, extent=1.5 * reach)
