"""Plots, animations and the HTML report: geometry and frames against closed forms, images that are not blank,
a self-contained page, and the page as a person sees it in headless Chromium."""

from __future__ import annotations

import math
import os
import pathlib
import re
import shutil

import numpy as np
import pytest
from hypothesis import given, strategies as st
from PIL import Image

from quatdyn import Rotation, dynamics, reentry as rt, report, viz
from quatdyn.cli import main
from quatdyn.plotting import REENTRY_FIGURES, plot_attitude
from quatdyn.studies.flight_plots import _allen_eggers
from quatdyn.views import plotting as views_plotting, viz as views_viz

from conftest import skip_unless_required
from strategies import quat_arrays

ROOT = pathlib.Path(__file__).parents[2]
FLAT_DRAG = (ROOT / "crates/quatdyn-sim/tests/data/allen_eggers.toml").read_text()
CHROMIUM = os.environ.get("QUATDYN_CHROMIUM", "/usr/bin/chromium")
# Where the browser test leaves its screenshot for a person to look at (out/ is git-ignored).
SCREENSHOT_DIR = ROOT / "out" / "browser-test"


@pytest.fixture(scope="module")
def results() -> list[rt.EntryResult]:
    return [rt.run(case=c) for c in rt.PRESETS]


@pytest.fixture(scope="module")
def views(results: list[rt.EntryResult], tmp_path_factory: pytest.TempPathFactory) -> list[pathlib.Path]:
    return report.write_reentry_views(results, tmp_path_factory.mktemp("views"), video="gif", n_frames=24)


def _image_stats(path: pathlib.Path) -> tuple[tuple[int, int], float, int]:
    """(size, fraction of pixels differing from the most common (background) colour, distinct colours)."""
    im = np.asarray(Image.open(path).convert("RGB")).reshape(-1, 3).astype(np.int32)
    packed = (im[:, 0] << 16) | (im[:, 1] << 8) | im[:, 2]
    colors, counts = np.unique(packed, return_counts=True)
    bg = colors[np.argmax(counts)]
    background = np.array([bg >> 16, (bg >> 8) & 255, bg & 255])
    ink = np.mean(np.any(np.abs(im - background) > 24, axis=1))
    return Image.open(path).size, float(ink), len(colors)


def test_velocity_frame_reproduces_the_runs_angle_of_attack(results: list[rt.EntryResult]) -> None:
    # R_wb is built from yaw/pitch/roll and heading/flight-path angle; Rust computed α_t and φ_α from the
    # air-relative velocity in body axes: v̂_b = (cos α_t, sin α_t sin φ_α, sin α_t cos φ_α) (CONVENTIONS.md)
    for r in results:
        v_b = viz.velocity_frame_attitude(r).apply(np.array([1.0, 0.0, 0.0]), inverse=True)
        a, p = np.radians(r["alpha_total"]), np.radians(r["alpha_plane"])
        expect = np.column_stack([np.cos(a), np.sin(a) * np.sin(p), np.sin(a) * np.cos(p)])
        assert np.max(np.abs(v_b - expect)) < 1e-9, r.case
        # the rosette's distance from the centre is α_t (azimuthal equidistant)
        uv = viz.nose_rosette_deg(viz.velocity_frame_attitude(r))
        assert np.max(np.abs(np.hypot(uv[:, 0], uv[:, 1]) - r["alpha_total"])) < 1e-9


@pytest.mark.parametrize("k", [1.0, 3.0, 10.0])
def test_exaggerated_tilt_keeps_the_wind_plane(results: list[rt.EntryResult], k: float) -> None:
    # drawn ×k: the angle between x_b and v_air is k·α_t (capped at 180°) and the wind-plane angle φ_α in body
    # axes (the run's column) is unchanged
    r = results[1]
    v_b = viz.exaggerate_swing(viz.velocity_frame_attitude(r), k).apply(np.array([1.0, 0.0, 0.0]), inverse=True)
    a, p = np.radians(np.minimum(k * r["alpha_total"], 180.0)), np.radians(r["alpha_plane"])
    expect = np.column_stack([np.cos(a), np.sin(a) * np.sin(p), np.sin(a) * np.cos(p)])
    assert np.max(np.abs(v_b - expect)) < 1e-9


@given(q=quat_arrays(shapes=[(8,)]), k=st.floats(1.0, 100.0))
def test_exaggerated_tilt_on_any_rotation(q: np.ndarray, k: float) -> None:
    # adversarial rotations (0° and 180° tilts, tiny angles): tilt ×k capped at 180°, its azimuth about x_w and
    # the wind-plane angle in body axes kept
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    r = Rotation.from_quat(q)
    out = viz.exaggerate_swing(r, k)
    x_b, x_b2 = r.as_matrix()[:, :, 0], out.as_matrix()[:, :, 0]
    tilt = np.arctan2(np.hypot(x_b[:, 1], x_b[:, 2]), x_b[:, 0])
    tilt2 = np.arctan2(np.hypot(x_b2[:, 1], x_b2[:, 2]), x_b2[:, 0])
    assert np.allclose(tilt2, np.minimum(k * tilt, np.pi), atol=1e-9)
    ok = (tilt > 1e-6) & (k * tilt < np.pi - 1e-6)  # the azimuth exists and the cap did not fold it
    az = np.arctan2(x_b[ok, 2], x_b[ok, 1])
    az2 = np.arctan2(x_b2[ok, 2], x_b2[ok, 1])
    assert np.allclose(np.angle(np.exp(1j * (az2 - az))), 0.0, atol=1e-6)
    v_b, v_b2 = r.apply([1.0, 0.0, 0.0], inverse=True), out.apply([1.0, 0.0, 0.0], inverse=True)
    plane = np.arctan2(v_b[ok, 1], v_b[ok, 2])
    plane2 = np.arctan2(v_b2[ok, 1], v_b2[ok, 2])
    assert np.allclose(np.angle(np.exp(1j * (plane2 - plane))), 0.0, atol=1e-6)


def test_sphere_cone_mesh_is_closed_and_has_the_solid_volume() -> None:
    v = rt.vehicle("warhead")
    th = math.radians(v.half_angle_deg)
    n = 64
    verts, tris = viz.sphere_cone_mesh(th, v.base_radius, v.nose_radius, v.length, n_azimuth=n, n_cap=32)
    # closed and consistently oriented: every directed edge appears once and its reverse once
    edges = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    assert len({tuple(e) for e in edges}) == len(edges)
    assert {tuple(e) for e in edges} == {(b, a) for a, b in edges}
    # divergence theorem vs spherical cap π d²(3 r_n − d)/3 plus frustum π h (r_t² + r_t R + R²)/3, each
    # cross-section being the regular n-gon inscribed in its circle (area ratio n sin(2π/n)/(2π))
    a, b, c = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
    volume = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0
    d = v.nose_radius * (1 - math.sin(th))
    r_t = v.nose_radius * math.cos(th)
    h = v.length - d
    expect = math.pi * d * d * (3 * v.nose_radius - d) / 3 + math.pi * h * (r_t**2 + r_t * v.base_radius
                                                                          + v.base_radius**2) / 3
    # (the cap meridian is 32 chords: 1.4e-8 m³ of its 3e-5 m³)
    assert volume == pytest.approx(expect * n * math.sin(2 * math.pi / n) / (2 * math.pi), rel=1e-6)
    # the vehicle's length is consistent with a cone of its half angle tangent to the cap
    assert (v.base_radius - r_t) / h == pytest.approx(math.tan(th), rel=1e-12)
    assert verts[:, 0].min() == pytest.approx(-v.length) and verts[:, 0].max() == 0.0


def test_allen_eggers_curve_matches_the_closed_form() -> None:
    # exponential atmosphere: ∫_h^{h_E} ρ dh = ρ0 H (e^{−h/H} − e^{−h_E/H}), NACA TR 1381 eq. 17
    res = rt.run(FLAT_DRAG)
    h, v, label = _allen_eggers(res)
    v_w = rt.vehicle("warhead")
    beta = v_w.mass / (0.05 * v_w.reference_area)  # the scenario's constant C_D = 0.05
    k = 1.225 * 7200.0 / (2 * beta * math.sin(math.radians(25)))
    expect = 7000.0 * np.exp(-k * (np.exp(-h / 7200.0) - math.exp(-120e3 / 7200.0)))
    assert np.max(np.abs(v / expect - 1)) < 1e-5
    assert "β" in label and "-25°" in label


def test_png_plots_are_real_images(views: list[pathlib.Path], results: list[rt.EntryResult]) -> None:
    pngs = [p for p in views if p.suffix == ".png"]
    assert {p.stem for p in pngs} == {f"reentry_{k}" for k in REENTRY_FIGURES} | {f"{c}_dashboard" for c in rt.PRESETS}
    for p in pngs:
        (w, h), ink, ncolors = _image_stats(p)
        assert w >= 600 and h >= 400, p.name
        assert 0.01 < ink < 0.6, (p.name, ink)  # drawn on, not a blank or a flood-filled canvas
        assert ncolors > 50, (p.name, ncolors)  # lines, text and antialiasing, not a flat image


def test_every_panel_has_units_title_and_legend(results: list[rt.EntryResult], tmp_path: pathlib.Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    from quatdyn import plotting

    seen = []
    real_save = views_plotting._save

    def capture(fig: object, path: pathlib.Path, dpi: int = 100) -> pathlib.Path:
        for ax in fig.axes:  # type: ignore[attr-defined]
            if ax.axison and ax.get_label() != "<colorbar>":
                seen.append((path.name, ax.get_title(), ax.get_xlabel(), ax.get_ylabel(), ax.get_legend()))
        return real_save(fig, path, dpi)

    monkeypatch.setattr(views_plotting, "_save", capture)
    plotting.plot_reentry(results, tmp_path)
    # 10 overlaid panels and one rosette per case, then 11 panels per dashboard
    assert len(seen) == 10 + len(results) + 11 * len(results)
    unit = re.compile(r"\((deg|km|km/s|g|kPa|rad/s|Hz|s)\)")
    for name, title, xlabel, ylabel, legend in seen:
        assert title, name
        assert unit.search(xlabel) and unit.search(ylabel), (name, title, xlabel, ylabel)
        assert legend is not None or title.startswith("nose rosette"), (name, title)


def test_attitude_plot_and_report(tmp_path: pathlib.Path) -> None:
    j = np.array([2.0, 3.0, 4.0])
    res = dynamics.simulate_attitude(j, [1, 0, 0, 0], [0.1, 1.5, 0.05], (0.0, 30.0), t_eval=np.linspace(0, 30, 601))
    (w, h), ink, ncolors = _image_stats(plot_attitude(res, tmp_path / "att.png"))
    assert w >= 600 and 0.01 < ink < 0.6 and ncolors > 50
    page = report.attitude_report(res, tmp_path / "att.html", inertia=j, n_frames=10).read_text()
    assert "data:image/png;base64," in page and 'id="anim-0"' in page
    # the drawn box has the inertia of a uniform box with these moments: its vertices' second moments
    # (8 point masses at the corners of a box give the same ratios as the solid box) ∝ the inertia tensor
    rot = Rotation.from_rotvec([0.3, -0.5, 0.8]).as_matrix()
    for inertia in (np.diag(j), rot @ np.diag(j) @ rot.T):
        v = viz.attitude_scene(res, inertia, n_frames=10).vertices_b
        tensor = np.trace(v.T @ v) * np.eye(3) - v.T @ v
        assert tensor / tensor[0, 0] == pytest.approx(inertia / inertia[0, 0], abs=1e-12)


def test_attitude_result_round_trip_and_view(tmp_path: pathlib.Path) -> None:
    j = np.diag([2.0, 3.0, 4.0]) + 0.1 * (np.ones((3, 3)) - np.eye(3))
    res = dynamics.simulate_attitude(j, [0.9, 0.1, 0.3, 0.2], [0.3, 1.0, -0.2], (0.0, 20.0),
                                     t_eval=np.linspace(0, 20, 401))
    path = res.to_parquet(tmp_path / "spin.parquet", inertia=j)
    back, inertia = dynamics.read_attitude_result(path)
    assert np.array_equal(back.q_nb, res.q_nb) and np.array_equal(back.momentum_ref, res.momentum_ref)
    assert np.array_equal(inertia, j) and back.n_steps == res.n_steps
    with pytest.raises(ValueError, match="not a re-entry result"):
        rt.read_result(path)
    assert main(["view", str(path), "--frames", "6", "--video", "gif"]) == 0
    view = tmp_path / "spin_view"
    assert {p.name for p in view.iterdir()} == {"attitude.png", "attitude.gif", "report.html"}
    assert Image.open(view / "attitude.gif").n_frames == 6
    assert main(["view", str(path), str(path)]) == 2  # one attitude result at a time


def test_gif_animates(views: list[pathlib.Path]) -> None:
    for p in (v for v in views if v.suffix == ".gif"):
        im = Image.open(p)
        assert im.n_frames == 24 and im.size == (640, 480)
        first = np.asarray(im.convert("RGB"), dtype=int)
        im.seek(im.n_frames - 1)
        last = np.asarray(im.convert("RGB"), dtype=int)
        assert np.mean(np.any(first != last, axis=2)) > 0.002  # the caption and the cone moved


def test_mp4_is_h264_yuv420p(results: list[rt.EntryResult], tmp_path: pathlib.Path) -> None:
    if viz.ffmpeg_executable() is None:
        skip_unless_required("mp4", "no ffmpeg (PATH or imageio-ffmpeg): MP4 not testable here")
    import imageio_ffmpeg  # type: ignore[import-untyped]

    out = viz.write_animation(viz.reentry_scene(results[2], n_frames=30), mp4=tmp_path / "w.mp4")[0]
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    assert meta["codec"].startswith("h264") and meta["pix_fmt"].startswith("yuv420p") and meta["size"] == (640, 480)
    frames = [np.frombuffer(f, dtype=np.uint8) for f in reader]
    assert len(frames) == 30 and np.std(frames[0]) > 5


def test_an_interrupted_mp4_leaves_no_partial_file(results: list[rt.EntryResult], tmp_path: pathlib.Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    # (issue 16) the MP4 was streamed into ffmpeg under its final name: Ctrl-C mid-encode left a partial file
    if viz.ffmpeg_executable() is None:
        skip_unless_required("mp4", "no ffmpeg (PATH or imageio-ffmpeg): MP4 not testable here")
    scene = viz.reentry_scene(results[0], n_frames=20)
    calls = {"n": 0}
    real = scene.captions.__class__.__getitem__

    class Interrupting(list):  # the Ctrl-C arrives while frame 10 is drawn
        def __getitem__(self, k):  # type: ignore[no-untyped-def]
            calls["n"] += 1
            if calls["n"] == 10:
                raise KeyboardInterrupt
            return real(self, k)

    monkeypatch.setattr(scene, "captions", Interrupting(scene.captions))
    (tmp_path / "w.mp4").write_bytes(b"the previous video")
    with pytest.raises(KeyboardInterrupt):
        viz.write_animation(scene, mp4=tmp_path / "w.mp4")
    assert (tmp_path / "w.mp4").read_bytes() == b"the previous video"
    assert [p.name for p in tmp_path.iterdir()] == ["w.mp4"]


def test_no_ffmpeg_gives_a_clear_error(results: list[rt.EntryResult], tmp_path: pathlib.Path,
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("QUATDYN_FFMPEG", "/nonexistent/ffmpeg")
    with pytest.raises(ValueError, match="MP4 needs ffmpeg"):
        viz.write_animation(viz.reentry_scene(results[0], n_frames=5), mp4=tmp_path / "x.mp4")
    assert not (tmp_path / "x.mp4").exists()
    with pytest.raises(ValueError, match="n_frames must be at least 2"):
        report.write_reentry_views(results[:1], tmp_path, n_frames=1)
    with pytest.raises(ValueError, match="unknown video choice"):
        report.write_reentry_views(results[:1], tmp_path, video="avi")


def test_report_is_self_contained(views: list[pathlib.Path]) -> None:
    page = views[-1].read_text(encoding="utf-8")
    assert views[-1].name == "report.html"
    # nothing loaded from elsewhere: no external scripts, styles or images
    assert not re.search(r"""<(script|img|link|iframe)[^>]+(src|href)=["']?(https?:)?//""", page)
    assert len(re.findall(r'<img alt="[^"]+" src="data:image/png;base64,', page)) == len(REENTRY_FIGURES) + len(rt.PRESETS)
    for k, case in enumerate(rt.PRESETS):
        assert f'id="anim-{k}"' in page and f"<h3>{case}</h3>" in page
    assert "peak deceleration" in page and "principal moments" in page and "[vehicle.geometry]" in page


def test_view_cli_rebuilds_the_report_from_parquet(results: list[rt.EntryResult], tmp_path: pathlib.Path) -> None:
    paths = [p for r in results[:2] for p in r.write(tmp_path, ("parquet",)) if p.suffix == ".parquet"]
    assert main(["view", *map(str, paths), "--out", str(tmp_path / "v"), "--video", "none", "--frames", "8"]) == 0
    page = (tmp_path / "v" / "report.html").read_text(encoding="utf-8")
    assert 'id="anim-1"' in page and 'id="anim-2"' not in page
    assert main(["view", str(tmp_path / "missing.parquet")]) == 2
    (tmp_path / "bad.parquet").write_text("not parquet")
    assert main(["view", str(tmp_path / "bad.parquet")]) == 2


def _browser_or_skip() -> object:
    if not os.path.exists(CHROMIUM):
        skip_unless_required("browser", f"browser test skipped: no Chromium at {CHROMIUM} (Debian: apt install "
                             "chromium; `make test` tries to install it; or set QUATDYN_CHROMIUM)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        skip_unless_required("browser",
                             "browser test skipped: the playwright package is missing (pip install playwright)")
    return sync_playwright


# Chromium as the machine notes start it: headless, no background networking; WebGL through SwiftShader.
CHROMIUM_ARGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                 "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-default-apps", "--disable-extensions"]


def test_report_in_headless_chromium(views: list[pathlib.Path], tmp_path: pathlib.Path) -> None:
    sync_playwright = _browser_or_skip()
    page_path = views[-1]
    requests: list[str] = []
    SCREENSHOT_DIR.mkdir(parents=True, exist_ok=True)
    with sync_playwright() as pw:  # type: ignore[operator]
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.on("request", lambda req: requests.append(req.url))
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(page_path.resolve().as_uri())
            n_cases = len(rt.PRESETS)
            page.wait_for_function(
                f"() => [...Array({n_cases}).keys()].every(k => {{ const g = document.getElementById('anim-' + k);"
                " return g && g._fullLayout && g._fullData && g._fullData.length === 8; })", timeout=60_000)
            for k in range(n_cases):
                gl = page.evaluate(
                    f"() => [...document.querySelectorAll('#anim-{k} canvas')].map(c => {{"
                    " const ctx = c.getContext('webgl') || c.getContext('webgl2');"
                    " return [c.width, c.height, !!ctx && !ctx.isContextLost()]; })")
                assert any(w > 300 and h > 300 and ok for w, h, ok in gl), (k, gl)
            assert page.locator("text=WebGL is not supported").count() == 0
            scene = page.locator("#anim-0")
            scene.scroll_into_view_if_needed()
            before = tmp_path / "before.png"
            scene.screenshot(path=str(before))
            _, ink, ncolors = _image_stats(before)
            assert ink > 0.02 and ncolors > 50, (ink, ncolors)  # the cone, axes and grid drew
            # play: plotly reports each animated frame; the slider and the mesh follow
            page.evaluate("() => { window.__frames = []; document.getElementById('anim-0')"
                          ".on('plotly_animatingframe', e => window.__frames.push(e.name)); }")
            x0 = page.evaluate("() => document.getElementById('anim-0')._fullData[0].x[0]")
            page.locator("#anim-0 .updatemenu-button").filter(has_text="play").click()
            page.wait_for_function("() => window.__frames.length >= 3", timeout=60_000)
            assert not errors, errors
            page.locator("#anim-0 .updatemenu-button").filter(has_text="pause").click()
            page.wait_for_timeout(200)
            state = page.evaluate("() => { const g = document.getElementById('anim-0');"
                                  " return [g._fullLayout.sliders[0].active, g._fullData[0].x[0]]; }")
            assert state[0] >= 2 and state[1] != x0, state
            after = tmp_path / "after.png"
            scene.screenshot(path=str(after))
            diff = np.asarray(Image.open(before).convert("RGB"), dtype=int) - np.asarray(
                Image.open(after).convert("RGB"), dtype=int)
            assert np.mean(np.any(diff != 0, axis=2)) > 0.001  # the picture moved
            # scrub: a click three quarters along the slider's rail jumps to that frame
            rail = page.locator("#anim-0 .slider-rail-rect").bounding_box()
            assert rail is not None
            page.mouse.click(rail["x"] + 0.75 * rail["width"], rail["y"] + rail["height"] / 2)
            page.wait_for_timeout(300)
            n_frames = page.evaluate("() => document.getElementById('anim-0')._fullLayout.sliders[0].steps.length")
            active = page.evaluate("() => document.getElementById('anim-0')._fullLayout.sliders[0].active")
            assert abs(active - 0.75 * (n_frames - 1)) <= 1.5, (active, n_frames)
            # rotate: dragging across the scene turns the camera
            # the live camera (layout.scene.camera is written back only on relayout)
            camera = "() => ({...document.getElementById('anim-0')._fullLayout.scene._scene.getCamera().eye})"
            eye0 = page.evaluate(camera)
            box = scene.bounding_box()
            assert box is not None
            moved = 0.0
            for _ in range(3):  # a drag that starts while plotly is still busy with the scrub can be dropped
                page.mouse.move(box["x"] + 0.3 * box["width"], box["y"] + 0.45 * box["height"])
                page.wait_for_timeout(150)
                page.mouse.down()
                page.mouse.move(box["x"] + 0.5 * box["width"], box["y"] + 0.55 * box["height"], steps=20)
                page.mouse.up()
                page.wait_for_timeout(300)
                eye1 = page.evaluate(camera)
                moved = max(abs(eye1[c] - eye0[c]) for c in "xyz")
                if moved > 0.05:
                    break
            assert moved > 0.05, (eye0, eye1)
            page.evaluate("() => window.scrollTo(0, 0)")
            page.screenshot(path=str(SCREENSHOT_DIR / "report.png"))
            shutil.copy(after, SCREENSHOT_DIR / "animation.png")
            assert not errors, errors
        finally:
            browser.close()
    outside = [u for u in requests if not u.startswith(("file://", "data:", "blob:", "about:"))]
    assert not outside, f"the report asked the network for {outside[:5]}"
    assert requests and requests[0].startswith("file://")


def test_bad_inputs_name_the_problem(results: list[rt.EntryResult], tmp_path: pathlib.Path) -> None:
    import dataclasses

    bare = dataclasses.replace(results[0], scenario="")
    with pytest.raises(ValueError, match="carries no scenario"):
        viz.reentry_scene(bare)
    with pytest.raises(ValueError, match="fps must be"):
        viz.write_animation(viz.reentry_scene(results[0], n_frames=3), gif=tmp_path / "a.gif", fps=0)
    with pytest.raises(ValueError, match="even"):
        viz.write_animation(viz.reentry_scene(results[0], n_frames=3), gif=tmp_path / "a.gif", size_px=(641, 480))
    with pytest.raises(ValueError, match="give a gif"):
        viz.write_animation(viz.reentry_scene(results[0], n_frames=3))
    with pytest.raises(ValueError, match="exaggerate must be"):
        viz.reentry_scene(results[0], exaggerate=0.5)
    with pytest.raises(ValueError, match="no results"):
        report.reentry_report([], tmp_path / "r.html")
    import pyarrow as pa
    import pyarrow.parquet as pq

    pq.write_table(pa.table({"t": [0.0, 1.0]}), tmp_path / "foreign.parquet")
    assert main(["view", str(tmp_path / "foreign.parquet")]) == 2
    assert not list(tmp_path.glob("*.gif"))


def test_reentry_report_cli(tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch) -> None:
    scenario = tmp_path / "short.toml"
    scenario.write_text('[stop]\ntime = "3 s"\n')
    args = ["reentry", "--case", "window", "--scenario", str(scenario), "--out", str(tmp_path / "o"), "--report",
            "--frames", "4", "--video", "gif", "--exaggerate", "5"]
    assert main(args) == 0
    out = tmp_path / "o"
    assert (out / "report.html").stat().st_size > 1e6 and Image.open(out / "window.gif").n_frames == 4
    assert re.search(r"drawn (×|\\u00d7)5", (out / "report.html").read_text(encoding="utf-8"))  # JSON-escaped

    # a missing plotting library is reported before anything runs or is written
    def no_plotly() -> None:
        raise ImportError("the interactive animation and report need plotly: pip install 'quatdyn[plot]'")

    monkeypatch.setattr(views_viz, "_plotly_go", no_plotly)
    base = ["reentry", "--case", "window", "--scenario", str(scenario), "--report"]
    assert main([*base, "--out", str(tmp_path / "p")]) == 2
    assert not (tmp_path / "p").exists()
    monkeypatch.undo()
    assert main([*base, "--out", str(tmp_path / "q"), "--frames", "1"]) == 2
    assert main([*base, "--out", str(tmp_path / "q"), "--exaggerate", "0"]) == 2
    assert not (tmp_path / "q").exists()
