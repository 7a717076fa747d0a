"""quatdyn.flight and ``quatdyn fly``: any rigid vehicle through the re-entry engine — against scipy's integrator,
through the files, views and Monte Carlo the study uses, and its errors."""

from __future__ import annotations

import os
import pathlib
import signal
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation as ScipyRotation

from quatdyn import flight
from quatdyn.studies import nesc as _nesc
from quatdyn import montecarlo as mc
from quatdyn import reentry as rt
from quatdyn.cli import main
from quatdyn.errors import ScenarioError

CASE2 = _nesc.scenario_path(2)
SLUG_FT2 = 14.593902937206364 * 0.3048**2


def test_torque_free_brick_matches_scipy_euler_equations() -> None:
    # NESC case 2's brick with no aerodynamics: body rates from Euler's equations alone (Euler 1765), integrated
    # independently by scipy's DOP853, and the attitude from q̇ = ½ q ⊗ ω against the same integration
    r = flight.run(CASE2)
    j = np.array([0.00189422, 0.006211019, 0.007194665]) * SLUG_FT2
    w0 = np.radians([10.0, 20.0, 30.0])

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        w, q = y[:3], y[3:]
        wd = np.array([(j[1] - j[2]) * w[1] * w[2] / j[0], (j[2] - j[0]) * w[2] * w[0] / j[1],
                       (j[0] - j[1]) * w[0] * w[1] / j[2]])
        qw, qx, qy, qz = q
        qd = 0.5 * np.array([-qx * w[0] - qy * w[1] - qz * w[2], qw * w[0] + qy * w[2] - qz * w[1],
                             qw * w[1] + qz * w[0] - qx * w[2], qw * w[2] + qx * w[1] - qy * w[0]])
        return np.concatenate([wd, qd])

    q0 = np.array([r["qw_ib"][0], r["qx_ib"][0], r["qy_ib"][0], r["qz_ib"][0]])
    sol = solve_ivp(rhs, (0, 30), np.concatenate([w0, q0]), method="DOP853", rtol=1e-12, atol=1e-14,
                    t_eval=r["t"])
    rates = np.column_stack([r["p"], r["q"], r["r"]])
    assert np.max(np.abs(rates - sol.y[:3].T)) < 1e-9  # rad/s
    ours = ScipyRotation.from_quat(np.column_stack([r["qx_ib"], r["qy_ib"], r["qz_ib"], r["qw_ib"]]))
    theirs = ScipyRotation.from_quat(sol.y[[4, 5, 6, 3]].T)
    assert np.max((ours.inv() * theirs).magnitude()) < 1e-9  # rad


def test_run_takes_text_paths_and_scenarios_alike() -> None:
    text = CASE2.read_text()
    a = flight.run(CASE2)
    for s in (text, str(CASE2), rt.Scenario(text)):
        b = flight.run(s)
        assert np.array_equal(a["yaw"], b["yaw"])
    assert a.case == "nesc-02-tumbling-brick" and a.stopped_by == "time"
    for name in ("t", "altitude", "latitude", "longitude", "yaw", "pitch", "roll", "p", "q", "r", "v_north",
                 "v_east", "v_down", "speed", "mach", "dynamic_pressure", "density", "x_ecef", "y_ecef", "z_ecef",
                 "wind_north", "wind_east", "wind_down", "force_x", "force_y", "force_z", "moment_x", "moment_y",
                 "moment_z"):
        assert name in a.columns and a.units[name], name
    assert a.units["p"] == "rad/s" and a.units["v_north"] == "m/s" and a.units["yaw"] == "deg"
    # the re-entry presets run here too
    cone = flight.run(rt.Scenario('[vehicle]\npreset = "empty"\n[stop]\ntime = "30 s"\n'))
    assert cone.case == "empty" and len(cone) > 100


def test_resolved_rigid_scenario_runs_the_same_flight() -> None:
    a = flight.run(CASE2)
    b = flight.run(a.scenario)
    assert np.array_equal(a["roll"], b["roll"])
    assert 'model = "rigid"' in a.scenario


def test_fly_writes_results_that_view_reads(tmp_path: pathlib.Path) -> None:
    out = tmp_path / "fly"
    assert main(["fly", str(CASE2), "--out", str(out), "--video", "none"]) == 0
    stem = "nesc-02-tumbling-brick"
    for ext in (".parquet", ".csv", ".scenario.toml", ".summary.json"):
        assert (out / f"{stem}{ext}").is_file()
    back = rt.read_result(out / f"{stem}.parquet")
    assert np.array_equal(back["pitch"], flight.run(CASE2)["pitch"])
    assert main(["view", str(out / f"{stem}.parquet"), "--out", str(tmp_path / "view"), "--video", "none"]) == 0
    html = (tmp_path / "view" / "report.html").read_text()
    assert "equivalent uniform box" in html and f"{stem}_flight" in html
    assert (tmp_path / "view" / f"{stem}_flight.png").is_file()
    # an existing result is not overwritten without --force
    assert main(["fly", str(CASE2), "--out", str(out), "--video", "none"]) != 0
    assert main(["fly", str(CASE2), "--out", str(out), "--video", "none", "--force"]) == 0


def test_flight_scene_draws_the_equivalent_box() -> None:
    from quatdyn.viz import equivalent_box, reentry_scene

    r = flight.run(CASE2)
    scene = reentry_scene(r, n_frames=20)
    assert scene.frame_name == "NED" and len(scene.frames) == 20
    # the case's moments are those of a uniform 8 × 4 × 2.25 in brick (I_zz = m(8² + 4²)/12 in²): the box
    # recovers its size
    m = 0.155404754 * 14.593902937206364
    half, _ = equivalent_box(m, np.diag([0.00189422, 0.006211019, 0.007194665]) * SLUG_FT2)
    assert np.allclose(sorted(2 * half / 0.0254), [2.25, 4.0, 8.0], rtol=1e-6)


@pytest.mark.parametrize("edit, key, needle", [
    (('xx = "0.00189422 slug*ft^2"', 'xx = "0.0189422 slug*ft^2"'), "vehicle.inertia", "triangle inequality"),
    (('xx = "0.00189422 slug*ft^2"', 'xx = "-0.00189422 slug*ft^2"'), "vehicle.inertia", "not a valid inertia"),
    (('reference_area = "0.22222 ft^2"', 'reference_area = "-0.22222 ft^2"'), "vehicle.reference_area",
     "must be positive"),
    (('mass = "0.155404754 slug"\n', ''), "vehicle.mass", "is missing"),
    (('model = "none"', 'model = "coefficients"\nC_D = { mach = [0.9, 0.5], values = [0.1, 0.2] }'),
     "aerodynamics.C_D.mach", "strictly increasing"),
    (('model = "none"', 'model = "coefficients"\nC_D = { mach = [0.5, 0.9], values = [0.1] }'),
     "aerodynamics.C_D", "1 values for 2 Mach numbers"),
])
def test_bad_vehicles_name_key_and_line_and_write_nothing(tmp_path: pathlib.Path, edit: tuple[str, str], key: str,
                                                          needle: str, capsys: pytest.CaptureFixture[str]) -> None:
    text = CASE2.read_text()
    assert edit[0] in text
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace(edit[0], edit[1]))
    with pytest.raises(ScenarioError) as e:
        flight.run(bad)
    assert e.value.key == key and e.value.line is not None and needle in str(e.value)
    assert bad.read_text().splitlines()[e.value.line - 1].lstrip().startswith((key.split(".")[-1], "[", "C_"))
    out = tmp_path / "out"
    assert main(["fly", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0] and needle in err[0], err
    assert not out.exists() or not any(out.iterdir())


def test_wind_profile_with_repeated_altitudes_is_refused() -> None:
    text = _nesc.scenario_path(8).read_text().replace('altitude = ["0 ft", "30000 ft"]',
                                                      'altitude = ["0 ft", "0 ft"]')
    with pytest.raises(ScenarioError, match="altitudes must be strictly increasing") as e:
        flight.run(text)
    assert e.value.key == "atmosphere.wind_profile" and e.value.line is not None


def test_fly_is_interrupted_cleanly(tmp_path: pathlib.Path) -> None:
    # a long fixed-step flight stopped by Ctrl-C: exit 130 and no half-written result
    text = CASE2.read_text().replace('time = "30 s"', 'time = "1e6 s"').replace(
        'method = "dop853"', 'method = "rk4"\nstep = "0.2 s"').replace('altitude = "30000 ft"',
                                                                      'altitude = "3e8 ft"')
    text = text.replace('interval = "0.1 s"', 'interval = "100 s"')
    f = tmp_path / "long.toml"
    f.write_text(text)
    out = tmp_path / "out"
    p = subprocess.Popen([sys.executable, "-m", "quatdyn", "fly", str(f), "--out", str(out)],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env={**os.environ, "COLUMNS": "100"},
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    import time

    time.sleep(2.5)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 130, err
    assert not out.exists() or not list(out.glob("*.parquet"))


def test_monte_carlo_disperses_a_rigid_vehicle(tmp_path: pathlib.Path, dask_client: object) -> None:
    # case 10's cannonball flown to the ground, its drag coefficient, mass and launch yaw dispersed
    text = _nesc.scenario_path(10).read_text().replace('time = "30 s"', 'time = "120 s"').replace(
        'interval = "0.1 s"', 'interval = "1 s"')
    text += """
[montecarlo]
runs = 12
seed = 7
chunk = 4

[dispersion.drag]
key = "aerodynamics.C_D"
distribution = "uniform"
low = 0.09
high = 0.11

[dispersion.ball_mass]
key = "vehicle.mass"
distribution = "normal"
sigma = "0.01 slug"

[dispersion.yaw]
key = "initial.yaw"
distribution = "normal"
sigma = "1 deg"
"""
    res = mc.run(text, out=tmp_path / "mc", client=dask_client)
    t = res.table
    assert res.n_failed == 0 and t.num_rows == 12
    cd = t.column("drag").to_numpy()
    rng = t.column("downrange").to_numpy()
    assert np.all((cd >= 0.09) & (cd <= 0.11))
    # more drag, shorter flight: downrange falls with C_D (Spearman's ρ near −1)
    order = np.argsort(np.argsort(cd)), np.argsort(np.argsort(rng))
    rho = np.corrcoef(*order)[0, 1]
    assert rho < -0.9, rho
    one = mc.rerun(tmp_path / "mc", 3)
    assert one[2] is True


def test_module_example_runs() -> None:
    import doctest

    assert doctest.testmod(flight).failed == 0


def test_the_interface_example_runs_as_written() -> None:
    # examples/flight_brick.toml is the key reference of docs/flight.md, every key as the interface spells it
    r = flight.run(pathlib.Path(__file__).parents[2] / "examples" / "flight_brick.toml")
    assert r.stopped_by == "time" and r["wind_east"][0] == pytest.approx(20 * 0.3048)
    # damped tumbling: the rotation rates fall as the brick speeds up through denser air
    w = np.hypot(np.hypot(r["p"], r["q"]), r["r"])
    assert w[-1] < 0.2 * w[0]
