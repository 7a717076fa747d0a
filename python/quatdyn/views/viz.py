"""quatdyn.viz: the motion seen in 3D — the body drawn in the velocity frame (re-entry) or the reference frame
(attitude), as GIF/MP4 (matplotlib + Pillow, ffmpeg for MP4) and as an interactive plotly animation.

Conventions (CONVENTIONS.md): velocity frame w with x_w along the air-relative velocity and z_w toward local
down in the vertical plane, so R_nw = R_z(heading)·R_y(flight-path angle) from NED; body axes x_b out of the
nose; ``q_wb`` rotates body vectors into w. Scene coordinates are metres about the CG.

Examples
--------
>>> import quatdyn.reentry as reentry
>>> import quatdyn.viz as viz
>>> scene = viz.reentry_scene(reentry.run(case="warhead"), n_frames=20)
>>> scene.frame_name, len(scene.frames)
('w', 20)
"""

from __future__ import annotations

import contextlib
import math
import os
import pathlib
import shutil
import subprocess
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np
from numpy.typing import NDArray

from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError, QuatdynError
from quatdyn._core.extras import needs

if TYPE_CHECKING:
    from quatdyn.dynamics import AttitudeResult

__all__ = ["Scene", "attitude_scene", "box_mesh", "equivalent_box", "ffmpeg_executable", "plotly_animation",
           "sphere_cone_mesh", "write_animation"]

F64 = NDArray[np.float64]


def sphere_cone_mesh(half_angle: float, base_radius: float, nose_radius: float, length: float,
                     n_azimuth: int = 24, n_cap: int = 6) -> tuple[F64, NDArray[np.int64]]:
    """Surface of a sphere-cone in body axes (x_b out of the nose, nose tip at the origin, surface at x ≤ 0):
    vertices (N, 3) and triangles (M, 3), closed by the base disk. ``half_angle`` in radians.

    The cap is the sphere of radius r_n centred at x = −r_n, tangent to the cone at x = −r_n(1 − sin θ_c),
    r = r_n cos θ_c (the geometry of quatdyn-sim's ``SphereCone``).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.viz as viz
    >>> v, tri = viz.sphere_cone_mesh(np.radians(10.0), 0.25, 0.025, 1.6)
    >>> round(float(v[:, 0].max()), 12), round(float(v[:, 0].min()), 3), round(float(np.hypot(v[:, 1], v[:, 2]).max()), 3)
    (0.0, -1.6, 0.25)
    """
    # the cap's meridian from the tip to the tangency, polar angle 0 … 90° − θ_c
    prof = [(-nose_radius * (1.0 - math.cos(b)), nose_radius * math.sin(b))
            for b in np.linspace(0.0, math.pi / 2 - half_angle, n_cap + 1)] if nose_radius > 0 else [(0.0, 0.0)]
    prof.append((-length, base_radius))
    phi = np.linspace(0.0, 2.0 * math.pi, n_azimuth, endpoint=False)
    verts = [(0.0, 0.0, 0.0)]
    rings = []
    for x, r in prof[1:]:
        rings.append(len(verts))
        verts.extend((x, r * math.cos(p), r * math.sin(p)) for p in phi)
    verts.append((-length, 0.0, 0.0))
    base_centre = len(verts) - 1
    tris = []
    n = n_azimuth
    for k in range(n):
        tris.append((0, rings[0] + k, rings[0] + (k + 1) % n))
    for a, b in zip(rings[:-1], rings[1:]):
        for k in range(n):
            k1 = (k + 1) % n
            tris.append((a + k, b + k, b + k1))
            tris.append((a + k, b + k1, a + k1))
    last = rings[-1]
    for k in range(n):
        tris.append((base_centre, last + (k + 1) % n, last + k))
    return np.array(verts, dtype=np.float64), np.array(tris, dtype=np.int64)


def box_mesh(half_extents: "Sequence[float] | F64") -> tuple[F64, NDArray[np.int64]]:
    """A box about the origin with the given half extents along x_b, y_b, z_b: 8 vertices, 12 triangles.

    Examples
    --------
    >>> import quatdyn.viz as viz
    >>> v, tri = viz.box_mesh([1.0, 0.5, 0.25])
    >>> v.shape, tri.shape, v.max(axis=0)
    ((8, 3), (12, 3), array([1.  , 0.5 , 0.25]))
    """
    a, b, c = (float(v) for v in half_extents)
    v = np.array([[sx * a, sy * b, sz * c] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
    return v, np.array(tris, dtype=np.int64)


@dataclass
class Scene:
    """What an animation shows, sampled at the frames: the body mesh (about the CG, body axes) turned by
    ``r_db`` (body → display frame) at each ``frame`` index of ``t``; ``arrow_d`` a unit vector per frame in the
    display frame (velocity, or angular momentum) named ``arrow_label``; ``trail_d`` the nose/axis tip at every
    sample (display frame) so a frame can show the path since the previous one; ``captions`` per frame;
    ``rosette_deg`` (re-entry) the nose direction about the velocity per sample (:func:`nose_rosette_deg`), drawn
    as an inset that scales itself so a coning of hundredths of a degree is seen.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> import quatdyn.viz as viz
    >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 2.0, 0.1], (0.0, 10.0))
    >>> scene = viz.attitude_scene(res, inertia=[1.0, 2.0, 3.0], n_frames=20)
    >>> len(scene.frames), scene.triangles.shape, scene.arrow_label
    (20, (12, 3), 'H')
    """

    title: str
    frame_name: str
    t: F64
    frames: NDArray[np.int64]
    r_db: Rotation
    vertices_b: F64
    triangles: NDArray[np.int64]
    axis_lengths: tuple[float, float, float]
    arrow_d: F64
    arrow_label: str
    trail_d: F64
    captions: list[str]
    extent: float
    rosette_deg: F64 | None = None

    def axis_label(self, axis: str) -> str:
        """``x_w (m)`` for a one-letter frame name, else ``x (m)``.

        Examples
        --------
        >>> import quatdyn.reentry as reentry
        >>> import quatdyn.viz as viz
        >>> viz.reentry_scene(reentry.run(case="empty"), n_frames=10).axis_label("x")
        'x_w (m)'
        """
        return f"{axis}_{self.frame_name} (m)" if len(self.frame_name) == 1 else f"{axis} (m)"

    def vertices(self, k: int) -> F64:
        """Mesh vertices at frame k in the display frame (m about the CG).

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> import quatdyn.viz as viz
        >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.0, 0.0, 1.0], (0.0, 10.0))
        >>> scene = viz.attitude_scene(res, n_frames=5)
        >>> scene.vertices(0).shape                              # the box's 8 corners in the reference frame
        (8, 3)
        """
        return np.asarray(self.r_db[int(self.frames[k])].apply(self.vertices_b))

    def body_axes(self, k: int) -> F64:
        """(3, 3): rows are x_b, y_b, z_b at frame k in the display frame, ``axis_lengths`` long (out of the
        body, so they stay visible).

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> import quatdyn.viz as viz
        >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.0, 0.0, 0.0], (0.0, 1.0))
        >>> axes = viz.attitude_scene(res, n_frames=2).body_axes(1)
        >>> np.round(axes / np.linalg.norm(axes, axis=1)[:, None], 12)    # not turning: the reference axes
        array([[1., 0., 0.],
               [0., 1., 0.],
               [0., 0., 1.]])
        """
        return np.asarray(self.r_db[int(self.frames[k])].as_matrix()).T * np.asarray(self.axis_lengths)[:, None]

    def _since_last(self, k: int, max_points: int) -> NDArray[np.int64]:
        i0 = int(self.frames[k - 1]) if k > 0 else int(self.frames[0])
        i1 = int(self.frames[k])
        return np.unique(np.linspace(i0, i1, min(max_points, i1 - i0 + 1)).round().astype(np.int64))

    def trail(self, k: int, max_points: int = 200) -> F64:
        """Tip path from the previous frame to frame k (every sample, thinned to ``max_points``).

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> import quatdyn.viz as viz
        >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 2.0, 0.1], (0.0, 10.0))
        >>> scene = viz.attitude_scene(res, n_frames=10)
        >>> trail = scene.trail(5, max_points=50)
        >>> trail.shape[1], len(trail) <= 50
        (3, True)
        """
        return self.trail_d[self._since_last(k, max_points)]

    def rosette(self, k: int, max_points: int = 400) -> tuple[F64, float]:
        """The nose direction (deg, right +y_w, up −z_w) from the previous frame to frame k, and a half-width
        for the inset's axes that holds it (at least 0.01°, rounded up to 1, 2 or 5 × 10ⁿ).

        Examples
        --------
        >>> import quatdyn.reentry as reentry
        >>> import quatdyn.viz as viz
        >>> scene = viz.reentry_scene(reentry.run(case="warhead"), n_frames=10)
        >>> points, half_width = scene.rosette(1)
        >>> points.shape[1], half_width >= 0.01
        (2, True)
        """
        if self.rosette_deg is None:
            raise InputError("this scene has no rosette")
        pts = self.rosette_deg[self._since_last(k, max_points)]
        m = max(float(np.max(np.abs(pts))) * 1.15, 0.01)
        decade = 10.0 ** math.floor(math.log10(m))
        return pts, next(c * decade for c in (1.0, 2.0, 5.0, 10.0) if c * decade >= m)


def _check_frames(n_frames: int) -> None:
    if n_frames < 2:
        raise InputError(f"n_frames must be at least 2, got {n_frames}")


def _check_exaggerate(factor: float) -> None:
    if not (math.isfinite(factor) and 1.0 <= factor <= 100.0):
        raise InputError(f"exaggerate must be between 1 and 100, got {factor}")


def _frame_indices(t: F64, n_frames: int) -> NDArray[np.int64]:
    """Indices of the samples nearest n_frames equally spaced times from t[0] to t[-1]."""
    _check_frames(n_frames)
    times = np.linspace(t[0], t[-1], min(n_frames, len(t)))
    idx = np.clip(np.searchsorted(t, times), 0, len(t) - 1)
    return np.unique(idx)


def equivalent_box(mass: float, inertia: Any) -> tuple[F64, F64]:
    """Half extents and axes (columns, body axes) of the uniform box with the same mass and principal moments:
    a box 2a × 2b × 2c has I1 = m(b² + c²)/3 and cyclic, so a² = 3(I2 + I3 − I1)/(2m).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.viz as viz
    >>> half, axes = viz.equivalent_box(12.0, np.diag([5.0, 8.0, 5.0]))     # a 2 m × 1 m × 2 m box of 12 kg
    >>> np.round(half, 12), np.abs(axes[:, 2])                    # half extents along the principal axes
    (array([1. , 1. , 0.5]), array([0., 1., 0.]))
    """
    j, r_bp = np.linalg.eigh(np.asarray(inertia, dtype=np.float64))
    if np.linalg.det(r_bp) < 0:
        r_bp[:, 2] = -r_bp[:, 2]
    sq = np.maximum(np.array([j[1] + j[2] - j[0], j[0] + j[2] - j[1], j[0] + j[1] - j[2]]), 1e-12 * j.max())
    return np.sqrt(1.5 * sq / mass), r_bp


def attitude_scene(result: "AttitudeResult", inertia: Any = None, n_frames: int = 150,
                   title: str = "attitude") -> Scene:
    """A box with the inertia's proportions (the uniform box with the same principal moments, along the
    principal axes) turned by the integrated q (body → reference); the arrow is the angular momentum direction
    in the reference frame. Without ``inertia`` a 1 × 0.7 × 0.4 box along the body axes.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> import quatdyn.viz as viz
    >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 2.0, 0.1], (0.0, 10.0))
    >>> scene = viz.attitude_scene(res, inertia=[1.0, 2.0, 3.0], n_frames=15, title="tennis racket")
    >>> scene.title, len(scene.captions)
    ('tennis racket', 15)
    """
    from quatdyn.dynamics.mass import _inertia

    q = np.asarray(result.q_nb)
    r = Rotation.from_quat(q / np.linalg.norm(q, axis=1, keepdims=True), scalar_first=True)
    r_bp = np.eye(3)
    if inertia is None:
        half = np.array([0.5, 0.35, 0.2])
    else:
        half, r_bp = equivalent_box(1.0, _inertia(inertia))
        half = half / half.max() * 0.5
    box, tris = box_mesh(half)
    verts = box @ r_bp.T
    t = np.asarray(result.t)
    frames = _frame_indices(t, n_frames)
    h = np.asarray(result.momentum_ref)
    hn = np.linalg.norm(h, axis=1, keepdims=True)
    arrow = np.where(hn > 0, h / np.where(hn > 0, hn, 1.0), np.array([0.0, 0.0, 1.0]))[frames]
    tip = np.asarray(r.apply(r_bp[:, 0] * half[0]))  # end of the minor-moment axis
    w = np.asarray(result.omega_b)
    captions = [f"t = {t[i]:7.2f} s   |ω| = {np.linalg.norm(w[i]):.3f} rad/s" for i in frames]
    reach = float(np.max(np.linalg.norm(verts, axis=1)))
    return Scene(title=title, frame_name="reference", t=t, frames=frames, r_db=r, vertices_b=verts,
                 triangles=tris, axis_lengths=(reach + 0.2, reach + 0.2, reach + 0.2), arrow_d=arrow,
                 arrow_label="H", trail_d=tip, captions=captions, extent=reach + 0.3)


def ffmpeg_executable() -> str | None:
    """An ffmpeg to write MP4 with: ``$QUATDYN_FFMPEG``, then ``ffmpeg`` on PATH, then imageio-ffmpeg's binary
    (``pip install quatdyn[video]``); None if there is none.

    Examples
    --------
    >>> import quatdyn.viz as viz
    >>> exe = viz.ffmpeg_executable()                         # None when MP4 cannot be written here
    >>> exe is None or "ffmpeg" in exe.lower()
    True
    """
    env = os.environ.get("QUATDYN_FFMPEG")
    if env:
        return env if shutil.which(env) else None
    found = shutil.which("ffmpeg")
    if found:
        return found
    try:
        import imageio_ffmpeg  # type: ignore[import-untyped]

        exe = str(imageio_ffmpeg.get_ffmpeg_exe())
        return exe if os.path.exists(exe) else None
    except (ImportError, RuntimeError):
        return None


_BODY_COLORS = ("#d62728", "#2ca02c", "#1f77b4")
_BODY_RGB = np.array([0.69, 0.72, 0.76])
_LIGHT = np.array([0.3, -0.5, -0.8]) / np.linalg.norm([0.3, -0.5, -0.8])  # from above (−z), front-left


def _shade(tri: F64) -> F64:
    """Lambert shading per triangle, light fixed in the display frame: RGBA (M, 4)."""
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    k = 0.45 + 0.55 * np.abs(n @ _LIGHT)  # two-sided: the base disk faces away from the cone
    return np.column_stack([np.clip(k[:, None] * _BODY_RGB, 0, 1), np.full(len(k), 0.75)])


def write_animation(scene: Scene, gif: str | pathlib.Path | None = None, mp4: str | pathlib.Path | None = None,
                    fps: int = 15, size_px: tuple[int, int] = (640, 480)) -> list[pathlib.Path]:
    """Renders the scene once per frame (matplotlib 3D, Agg) into a GIF (Pillow) and/or an MP4 (H.264,
    yuv420p, through ffmpeg; ValueError if none is found — see :func:`ffmpeg_executable`). Returns the paths.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import quatdyn.dynamics as dyn
    >>> import quatdyn.viz as viz
    >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 2.0, 0.1], (0.0, 10.0))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     paths = viz.write_animation(viz.attitude_scene(res, n_frames=3), gif=pathlib.Path(d) / "spin.gif",
    ...                                 size_px=(160, 120))
    ...     print([p.name for p in paths], paths[0].read_bytes()[:6])
    ['spin.gif'] b'GIF89a'
    """
    from PIL import Image

    from quatdyn.views.plotting import _pyplot

    if gif is None and mp4 is None:
        raise InputError("give a gif and/or an mp4 path")
    if not 1 <= fps <= 120:
        raise InputError(f"fps must be between 1 and 120, got {fps}")
    w_px, h_px = (int(v) for v in size_px)
    if w_px % 2 or h_px % 2 or w_px < 64 or h_px < 64:
        raise InputError(f"size_px must be even and at least 64 pixels, got {size_px}")
    ffmpeg = None
    if mp4 is not None:
        ffmpeg = ffmpeg_executable()
        if ffmpeg is None:
            raise InputError("MP4 needs ffmpeg: install it (Debian: apt install ffmpeg) or pip install "
                             "'quatdyn[video]', or write a GIF")
    plt = _pyplot()
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # type: ignore[import-untyped]

    dpi = 80
    fig = plt.figure(figsize=(w_px / dpi, h_px / dpi), dpi=dpi)
    wide = scene.rosette_deg is None
    ax = fig.add_axes((0.0, 0.04, 1.0 if wide else 0.72, 0.88), projection="3d")
    e = scene.extent
    ax.set_xlim(-e, e)
    ax.set_ylim(-e, e)
    ax.set_zlim(e, -e)  # z toward local down drawn downward
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=18, azim=-58, vertical_axis="z")
    ax.set_xlabel(scene.axis_label("x"))
    ax.set_ylabel(scene.axis_label("y"))
    ax.set_zlabel(scene.axis_label("z"))
    fig.suptitle(scene.title, fontsize=11)
    caption = fig.text(0.5, 0.015, "", ha="center", family="monospace", fontsize=9)
    body = Poly3DCollection([], edgecolor="none")
    ax.add_collection3d(body)
    axes_lines = [ax.plot([], [], [], color=c, lw=2.2, label=n)[0]
                  for c, n in zip(_BODY_COLORS, ("x_b", "y_b", "z_b"))]
    arrow_line = ax.plot([], [], [], color="k", lw=1.6, ls="--", label=scene.arrow_label)[0]
    trail_line = ax.plot([], [], [], color="#ff7f0e", lw=1.0, label="nose path since last frame")[0]
    ax.legend(loc="upper left", fontsize=8)
    # Blitting: the axes, ticks, legend and title are drawn once; each frame restores them and draws only what
    # moves (text layout was 80 % of a full redraw). Lines first, then the translucent body over them, as
    # Axes3D.draw orders lines and collections: the axes inside the body show through it.
    moving = [*axes_lines, arrow_line, trail_line, body]
    inset = None
    if scene.rosette_deg is not None:
        with needs("plot", "animations"):
            from matplotlib.ticker import MaxNLocator

        inset = fig.add_axes((0.77, 0.3, 0.21, 0.3))
        inset.set_aspect("equal")
        inset.tick_params(labelsize=7)
        inset.xaxis.set_major_locator(MaxNLocator(4, symmetric=True))
        inset.yaxis.set_major_locator(MaxNLocator(4, symmetric=True))
        inset.set_title("nose about v_air, deg\n(true; right +y_w, up −z_w)", fontsize=7.5)
        inset.axhline(0, color="0.8", lw=0.5)
        inset.axvline(0, color="0.8", lw=0.5)
        rosette_line = inset.plot([], [], color="#ff7f0e", lw=0.8)[0]
        rosette_dot = inset.plot([], [], "o", color="#d62728", ms=3)[0]
        inset.set_animated(True)
    for art in (*moving, caption):
        art.set_animated(True)
    fig.canvas.draw()
    background = fig.canvas.copy_from_bbox(fig.bbox)  # type: ignore[attr-defined]
    from quatdyn._core.files import atomic_path

    proc = None
    # the MP4 is encoded under a hidden temporary name, renamed once ffmpeg has finished: an interrupted or failed
    # encode leaves no partial file
    encoding = contextlib.ExitStack()
    if mp4 is not None:
        assert ffmpeg is not None
        mp4 = pathlib.Path(mp4)
        mp4.parent.mkdir(parents=True, exist_ok=True)
        mp4_tmp = encoding.enter_context(atomic_path(mp4))
        proc = subprocess.Popen(
            [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{w_px}x{h_px}",
             "-r", str(fps), "-i", "-", "-an", "-vcodec", "libx264", "-pix_fmt", "yuv420p", "-movflags",
             "+faststart", str(mp4_tmp)], stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    images = []
    with encoding:
        try:
            for k in range(len(scene.frames)):
                v = scene.vertices(k)
                tri = v[scene.triangles]
                body.set_verts(tri)
                body.set_facecolor(_shade(tri))
                for line, axis in zip(axes_lines, scene.body_axes(k)):
                    line.set_data_3d([0.0, axis[0]], [0.0, axis[1]], [0.0, axis[2]])
                a = scene.arrow_d[k] * 0.98 * e
                arrow_line.set_data_3d([0.0, a[0]], [0.0, a[1]], [0.0, a[2]])
                tr = scene.trail(k)
                trail_line.set_data_3d(tr[:, 0], tr[:, 1], tr[:, 2])
                caption.set_text(scene.captions[k])
                fig.canvas.restore_region(background)  # type: ignore[attr-defined]
                body.do_3d_projection()
                for art in moving:
                    ax.draw_artist(art)
                fig.draw_artist(caption)
                if inset is not None:
                    pts, lim = scene.rosette(k)
                    rosette_line.set_data(pts[:, 0], pts[:, 1])
                    rosette_dot.set_data(pts[-1:, 0], pts[-1:, 1])
                    inset.set_xlim(-lim, lim)
                    inset.set_ylim(-lim, lim)
                    fig.draw_artist(inset)
                rgb = np.asarray(fig.canvas.buffer_rgba())[..., :3]  # type: ignore[attr-defined]
                if proc is not None:
                    assert proc.stdin is not None
                    proc.stdin.write(np.ascontiguousarray(rgb).tobytes())
                if gif is not None:
                    images.append(Image.fromarray(rgb).quantize(colors=96, method=Image.Quantize.FASTOCTREE))
        except BaseException:
            if proc is not None:  # stop the encoder; the temporary file goes with the atomic write
                proc.kill()
                proc.wait()
                proc = None
            raise
        finally:
            plt.close(fig)
            if proc is not None:
                assert proc.stdin is not None
                proc.stdin.close()
                err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
                if proc.wait() != 0:
                    raise QuatdynError(f"ffmpeg failed writing {mp4}: {err.strip()[-500:]}")
    out = []
    if gif is not None:
        gif = pathlib.Path(gif)
        gif.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(gif) as tmp:
            images[0].save(tmp, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)
        out.append(gif)
    if mp4 is not None:
        out.append(pathlib.Path(mp4))
    return out


def _plotly_go() -> Any:
    with needs("plot", "the interactive animation and report"):
        import plotly.graph_objects as go  # type: ignore[import-untyped]
    return go


def plotly_animation(scene: Scene) -> Any:
    """An interactive plotly figure of the scene: the mesh, body axes, arrow and the tip's path since the
    previous frame (re-entry: and the nose-direction inset), with play/pause buttons and a time slider; drag to
    rotate, scroll to zoom.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> import quatdyn.viz as viz
    >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 2.0, 0.1], (0.0, 10.0))
    >>> fig = viz.plotly_animation(viz.attitude_scene(res, n_frames=10))    # in Jupyter: shown inline
    >>> len(fig.frames), type(fig).__name__
    (10, 'Figure')
    """
    go = _plotly_go()
    e = scene.extent
    tri = scene.triangles

    def xyz(p: F64) -> dict[str, Any]:
        p32 = np.asarray(p, dtype=np.float32)  # 0.1 µm resolution on a metre scene; halves the page
        return {"x": p32[:, 0], "y": p32[:, 1], "z": p32[:, 2]}

    def traces(k: int, first: bool) -> list[Any]:
        # frames carry only what moves; the first frame also the styling and the triangles
        v = scene.vertices(k)
        if first:
            out = [go.Mesh3d(**xyz(v), i=tri[:, 0], j=tri[:, 1], k=tri[:, 2], color="#b0b7c3", flatshading=True,
                             lighting={"ambient": 0.45, "diffuse": 0.8}, name="body", hoverinfo="skip")]
        else:
            out = [go.Mesh3d(**xyz(v))]
        lines = [np.array([[0.0, 0.0, 0.0], axis]) for axis in scene.body_axes(k)]
        lines.append(np.array([[0.0, 0.0, 0.0], scene.arrow_d[k] * 0.98 * e]))
        lines.append(scene.trail(k))
        styles = [({"color": c, "width": 7}, n) for c, n in zip(_BODY_COLORS, ("x_b", "y_b", "z_b"))]
        styles += [({"color": "black", "width": 4, "dash": "dash"}, scene.arrow_label),
                   ({"color": "#ff7f0e", "width": 3}, "nose path since last frame")]
        for p, (line, name) in zip(lines, styles):
            out.append(go.Scatter3d(**xyz(p), mode="lines", line=line, name=name) if first
                       else go.Scatter3d(**xyz(p)))
        if rosette:
            pts = np.asarray(scene.rosette(k)[0], dtype=np.float32)
            if first:
                out.append(go.Scatter(x=pts[:, 0], y=pts[:, 1], mode="lines", line={"color": "#ff7f0e", "width": 1.5},
                                      name="nose about v_air (deg)", xaxis="x", yaxis="y", showlegend=False))
                out.append(go.Scatter(x=pts[-1:, 0], y=pts[-1:, 1], mode="markers", marker={"color": "#d62728"},
                                      xaxis="x", yaxis="y", showlegend=False, name="nose now"))
            else:
                out += [go.Scatter(x=pts[:, 0], y=pts[:, 1]), go.Scatter(x=pts[-1:, 0], y=pts[-1:, 1])]
        return out

    def frame_layout(k: int) -> dict[str, Any]:
        lay: dict[str, Any] = {"title": {"text": f"{scene.title}<br><sub>{scene.captions[k]}</sub>"}}
        if rosette:
            lim = scene.rosette(k)[1]
            lay["xaxis"] = {"range": [-lim, lim]}
            lay["yaxis"] = {"range": [-lim, lim]}
        return lay

    rosette = scene.rosette_deg is not None
    n_traces = 8 if rosette else 6
    names = [f"{scene.t[i]:.3f}" for i in scene.frames]
    frames = [go.Frame(data=traces(k, False), name=names[k], traces=list(range(n_traces)), layout=frame_layout(k))
              for k in range(len(scene.frames))]
    inset: dict[str, Any] = {}
    if rosette:
        # the inset scales itself per frame so coning of hundredths of a degree is seen
        lim0 = scene.rosette(0)[1]
        inset = {"xaxis": {"domain": [0.8, 0.98], "range": [-lim0, lim0], "zeroline": True, "title":
                           {"text": "nose about v_air (deg)<br>right +y_w, up −z_w", "font": {"size": 11}}},
                 "yaxis": {"domain": [0.25, 0.75], "range": [-lim0, lim0], "scaleanchor": "x", "zeroline": True},
                 "legend": {"x": 0.8, "y": 1.0, "xanchor": "left"}}
    scene_domain = {"x": [0.0, 0.76] if rosette else [0.0, 1.0], "y": [0.0, 1.0]}
    play = {"frame": {"duration": 66, "redraw": True}, "fromcurrent": True, "transition": {"duration": 0}}
    fig = go.Figure(
        data=traces(0, True), frames=frames,
        layout=go.Layout(
            title={"text": f"{scene.title}<br><sub>{scene.captions[0]}</sub>"},
            scene={"xaxis": {"range": [-e, e], "title": {"text": scene.axis_label("x")}},
                   "yaxis": {"range": [-e, e], "title": {"text": scene.axis_label("y")}},
                   "zaxis": {"range": [e, -e], "title": {"text": scene.axis_label("z")}},
                   "aspectmode": "cube", "domain": scene_domain,
                   "camera": {"eye": {"x": 1.3, "y": -1.5, "z": -0.7}, "up": {"x": 0, "y": 0, "z": -1}}},
            **inset,
            height=680, margin={"l": 0, "r": 0, "t": 70, "b": 110}, uirevision="keep",
            updatemenus=[{"type": "buttons", "direction": "left", "x": 0.02, "y": -0.02, "xanchor": "left",
                          "yanchor": "top", "showactive": False,
                          "buttons": [{"label": "▶ play", "method": "animate", "args": [None, play]},
                                      {"label": "❚❚ pause", "method": "animate",
                                       "args": [[None], {"frame": {"duration": 0, "redraw": False},
                                                         "mode": "immediate"}]}]}],
            sliders=[{"active": 0, "x": 0.2, "len": 0.78, "y": 0.0, "yanchor": "top",
                      "currentvalue": {"prefix": "t = ", "suffix": " s"},
                      "steps": [{"label": f"{scene.t[i]:.1f}", "method": "animate",
                                 "args": [[names[k]], {"frame": {"duration": 0, "redraw": True},
                                                       "mode": "immediate"}]}
                                for k, i in enumerate(scene.frames)]}]))
    return fig
