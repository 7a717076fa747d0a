"""quatdyn.reentry from Python: analytic and peer oracles, written files and their metadata, errors, the CLI."""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np
import pyarrow.parquet as pq
import pytest
from scipy.integrate import solve_ivp

from quatdyn import reentry as rt
from quatdyn.cli import main

# Allen & Eggers' assumptions, shared with the Rust tests
FLAT_DRAG = (pathlib.Path(__file__).parents[2] / "crates/quatdyn-sim/tests/data/allen_eggers.toml").read_text()


@pytest.fixture(scope="module")
def warhead() -> rt.EntryResult:
    return rt.run(case="warhead")


def test_allen_eggers_speed_altitude_law() -> None:
    # NACA TR 1381: V = V_E exp[-rho0 H exp(-h/H) / (2 beta sin gamma)] for constant C_D, no gravity, no lift
    res = rt.run(FLAT_DRAG)
    v = rt.vehicle("warhead")
    beta = v.mass / (0.05 * v.reference_area)
    k = 1.225 * 7200.0 / (2 * beta * math.sin(math.radians(25)))
    v_e = 7000.0 * math.exp(k * math.exp(-120e3 / 7200.0))
    expect = v_e * np.exp(-k * np.exp(-res["altitude"] / 7200.0))
    err = np.max(np.abs(res["speed"] / expect - 1))
    print(f"Allen-Eggers V(h): {err:.2e}")
    assert err < 1e-11, f"{err:.2e} (measured 9.5e-14, as in the Rust test)"
    assert res.stopped_by == "altitude" and abs(res["altitude"][-1] - 2e3) < 1e-6


def test_vacuum_arc_matches_scipy_two_body() -> None:
    # no air (density scaled to 1e-300), non-rotating WGS-84 with point-mass gravity: the CG must follow
    # r'' = -mu r/|r|^3 (scipy DOP853 as the peer; mu from IERS 2010 Table 1.1)
    text = """
    [atmosphere]
    density_scale = 1e-300
    [earth]
    rotating = false
    gravity = "point"
    [entry]
    flight_path_angle = "5 deg"
    speed = "6 km/s"
    [stop]
    time = "600 s"
    [output]
    interval = "1 s"
    """
    res = rt.run(text, case="empty")
    mu = 3.986004418e14
    y0 = np.array([res["x_i"][0], res["y_i"][0], res["z_i"][0], res["vx_i"][0], res["vy_i"][0], res["vz_i"][0]])

    def f(t: float, y: np.ndarray) -> np.ndarray:
        r = y[:3]
        return np.concatenate([y[3:], -mu * r / np.linalg.norm(r) ** 3])

    t = res["t"]
    sol = solve_ivp(f, (0, t[-1]), y0, method="DOP853", rtol=1e-12, atol=1e-6, t_eval=t)
    err = np.max(np.linalg.norm(sol.y[:3].T - np.column_stack([res["x_i"], res["y_i"], res["z_i"]]), axis=1))
    print(f"vacuum arc vs scipy two-body: {err:.3e} m")
    assert err < 2e-4, f"{err:.3e} m (measured 1.8e-5 m)"
    assert res.stopped_by == "altitude" and abs(res["altitude"][-1]) < 1e-3


def test_atmosphere_is_the_standard() -> None:
    # NASA-TM-X-74335 Table I (geometric altitude): density and pressure
    a = rt.atmosphere(np.array([0.0, 50e3, 86e3, 100e3, 120e3 - 5e3, 300e3]))
    assert np.allclose(a["density"], [1.2250, 1.0269e-3, 6.958e-6, 5.604e-7, 4.289e-8, 1.916e-11], rtol=1e-4)
    assert np.allclose(a["pressure"][:2], [101325.0, 79.779], rtol=1e-4)
    with pytest.raises(ValueError, match="below the atmosphere"):
        rt.atmosphere([-6e3])


def test_custom_vehicle_runs_and_files_are_named_safely(tmp_path: pathlib.Path) -> None:
    text = """
    [vehicle]
    name = "my cone / v2"
    [vehicle.geometry]
    half_angle = "10 deg"
    base_radius = "0.3 m"
    nose_radius = "5 cm"
    [vehicle.shell]
    density = "1800 kg/m^3"
    thickness = "12 mm"
    [[vehicle.component]]
    name = "ballast"
    shape = "lumped"
    mass = "60 kg"
    station = "0.5 m"
    axial_inertia = "0.3 kg*m^2"
    transverse_inertia = "0.5 kg*m^2"
    [stop]
    altitude = "20 km"
    """
    res = rt.run(text)
    assert res.case == "my cone / v2" and res.stopped_by == "altitude"
    names = sorted(p.name for p in res.write(tmp_path))
    assert names == ["my_cone_v2.csv", "my_cone_v2.parquet", "my_cone_v2.scenario.toml", "my_cone_v2.summary.json"]
    v = rt.vehicle(scenario=text)
    assert [n for n, _, _ in v.parts] == ["nose cap", "conical shell", "ballast"]


def test_newtonian_sharp_cone_closed_form() -> None:
    # Newtonian sharp cone (C_p,max = 2, alpha <= theta_c): C_N = cos^2(th) sin(2a), C_A = 2 sin^2(th) + sin^2(a)(1 - 3 sin^2(th))
    text = """
    [vehicle.geometry]
    half_angle = "12 deg"
    base_radius = "0.3 m"
    nose_radius = "0 m"
    [vehicle.shell]
    density = "2000 kg/m^3"
    thickness = "8 mm"
    """
    a = np.radians([0.0, 3.0, 7.0, 12.0])
    c = rt.newtonian_coefficients(a, scenario=text, cp_max=2.0, deg=False)
    th = math.radians(12)
    assert np.allclose(c["c_n"], np.cos(th) ** 2 * np.sin(2 * a), atol=1e-12)
    assert np.allclose(c["c_a"], 2 * np.sin(th) ** 2 + np.sin(a) ** 2 * (1 - 3 * np.sin(th) ** 2), atol=1e-12)


def test_presets_and_mass_properties() -> None:
    e, w, h = (rt.vehicle(c) for c in rt.PRESETS)
    for v in (e, w, h):
        assert 1.5 <= v.length <= 2.0 and abs(2 * v.base_radius - 0.5) < 0.05 and 8 <= v.half_angle_deg <= 12
        total = sum(m for _, m, _ in v.parts)
        assert abs(total - v.mass) < 1e-9 * v.mass
        cg = sum(m * c for _, m, c in v.parts) / total
        assert np.allclose(cg, v.cg_b, atol=1e-12)
    assert e.cg_offset < 1e-12 and w.cg_offset > 1e-3 and w.principal_axis_tilt_deg > 0.05
    assert h.cg_station < w.cg_station and h.derivatives["static_margin"] > w.derivatives["static_margin"]
    assert 5e3 < h.derivatives["ballistic_coefficient"] < 30e3


def test_run_summary_and_columns(warhead: rt.EntryResult) -> None:
    r = warhead
    assert r.stopped_by == "altitude" and abs(r["altitude"][-1]) < 1e-3
    assert [c[0] for c in rt.COLUMNS] == list(r.columns)
    q = np.column_stack([r["qw_ib"], r["qx_ib"], r["qy_ib"], r["qz_ib"]])
    # the integrated quaternion stays unit to the integrator's tolerance (rtol 1e-8), stabilizing term on
    assert np.max(np.abs(np.linalg.norm(q, axis=1) - 1)) < 1e-6
    assert np.allclose(np.linalg.norm(q, axis=1) - 1, r["qnorm_error"], atol=1e-15)
    i = int(np.argmax(r["axial_load"]))
    # the summary's peak is the largest over the integrator's steps, the column's over 2 ms output samples of its
    # dense output: the two agree to the sampling of either (here 2.5e-7 relative)
    assert math.isclose(r.summary["peak_axial_load"], r["axial_load"][i], rel_tol=1e-6)
    assert math.isclose(r.summary["flight_time"], r["t"][-1])
    assert r.summary_units["peak_axial_load"] == "g" and r.units["altitude"] == "m"
    assert np.all(np.diff(r["t"]) > 0)
    # dynamic pressure column is rho V^2 / 2 of the density and speed columns
    assert np.allclose(r["dynamic_pressure"], 0.5 * r["density"] * r["speed"] ** 2, rtol=1e-12)


def test_written_files_carry_the_interface_control_data(warhead: rt.EntryResult, tmp_path: pathlib.Path) -> None:
    paths = warhead.write(tmp_path)
    pq_path = tmp_path / "warhead.parquet"
    assert pq_path in paths
    t = pq.read_table(pq_path)
    meta = {k.decode(): v.decode() for k, v in t.schema.metadata.items()}
    conv = json.loads(meta["quatdyn.conventions"])
    assert "scalar-first" in conv["quaternion"] and "z-y'-x''" in conv["euler_sequence"]
    assert "frozen" in conv["inertial_frame"] and "NED" in conv["local_frame"]
    units = json.loads(meta["quatdyn.units"])
    assert units["altitude"] == "m" and units["alpha_total"] == "deg"
    assert t.schema.field("speed").metadata[b"unit"] == b"m/s"
    assert "[vehicle.geometry]" in meta["quatdyn.scenario"]
    back = rt.read_result(pq_path)
    assert np.array_equal(back["alpha_total"], warhead["alpha_total"])
    assert back.summary["peak_axial_load"] == warhead.summary["peak_axial_load"]
    csv = tmp_path / "warhead.csv"
    lines = csv.read_text().splitlines()
    n_comment = sum(1 for ln in lines if ln.startswith("#"))
    header = lines[n_comment].split(",")
    assert header[0] == "t [s]" and "alpha_total [deg]" in header
    data = np.loadtxt(csv, delimiter=",", skiprows=n_comment + 1)
    assert np.array_equal(data[:, header.index("speed [m/s]")], warhead["speed"])
    sc = rt.Scenario((tmp_path / "warhead.scenario.toml").read_text())
    assert rt.vehicle(scenario=sc).mass == pytest.approx(rt.vehicle("warhead").mass, rel=1e-15)


@pytest.mark.parametrize(
    "text, words",
    [
        ('[entry]\naltitude = "7 km/s"', ["altitude", "a speed", "expected a length"]),
        ('[entry]\naltitud = "120 km"', ["unknown field", "altitud"]),
        ("[entry]\nspeed = 7000", ["needs a unit"]),
        ('[atmosphere]\nmodel = "msis"', ["atmosphere.model", "ussa76"]),
        ('[[vehicle.component]]\nname = "w"\nshape = "cylinder"\nmass = "1 kg"', ["missing field", "station"]),
        ('[vehicle]\npreset = "full"', ["empty, window, warhead"]),
        ("[entry\n", ["unclosed table", "line 1"]),
    ],
)
def test_bad_scenarios_name_the_problem(text: str, words: list[str]) -> None:
    with pytest.raises(ValueError) as e:
        rt.Scenario(text)
    for w in words:
        assert w in str(e.value)


def test_progress_callback_is_called_and_can_cancel() -> None:
    seen: list[tuple[float, float]] = []
    rt.run(FLAT_DRAG, progress=lambda t, h: seen.append((t, h)))
    assert len(seen) > 50 and seen[0][1] == pytest.approx(120e3) and all(np.diff([h for _, h in seen]) < 0)
    with pytest.raises(ValueError, match="cancelled"):
        rt.run(FLAT_DRAG, progress=lambda t, h: h > 60e3)

    def boom(t: float, h: float) -> None:
        if h < 80e3:
            raise RuntimeError("user stop")

    with pytest.raises(RuntimeError, match="user stop"):
        rt.run(FLAT_DRAG, progress=boom)
    with pytest.raises(ValueError, match="unknown case"):
        rt.run(case="heavy")


def test_cli_reentry(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["reentry", "--case", "window", "--out", str(tmp_path), "--format", "csv"]) == 0
    out = capsys.readouterr().out
    assert "peak deceleration" in out and "α envelope 30 km" in out and "window" in out
    assert (tmp_path / "window.csv").exists() and not (tmp_path / "window.parquet").exists()
    bad = tmp_path / "bad.toml"
    bad.write_text('[entry]\nheading = "90 km"\n')
    assert main(["reentry", "--scenario", str(bad), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "heading" in err and "expected an angle" in err
    assert main(["reentry", "--scenario", str(tmp_path / "missing.toml")]) == 2
    assert "cannot read scenario" in capsys.readouterr().err
    assert main(["reentry", "--show-scenario", "--case", "empty"]) == 0
    shown = capsys.readouterr().out
    assert 'name = "empty"' in shown and "[entry]" in shown
    own = tmp_path / "own.toml"
    own.write_text(shown.replace('speed = "7000 m/s"', 'speed = "6.5 km/s"'))
    assert rt.Scenario.from_file(own).resolved().count('speed = "6500 m/s"') == 1


FUZE_SCENARIO = """
[vehicle]
preset = "window"

[vehicle.window]
slant_start = "1.05 m"
slant_end = "1.35 m"
azimuth_start = "-30 deg"
azimuth_end = "30 deg"
density = "1900 kg/m^3"
thickness = "0.02 m"
fuze_range = "3 km"
"""


def test_radar_fuze_columns_match_pymap3d_line_of_sight() -> None:
    # the window's outward normal at its middle azimuth (0°) on the 8° cone: (sin 8°, cos 8°, 0) in body axes;
    # to ECEF by q_ib and R_z(−ω t), to ENU at the CG by pymap3d, then pymap3d's own line-of-sight intersection
    import pymap3d
    from pymap3d.los import lookAtSpheroid
    from scipy.spatial.transform import Rotation as SR

    omega_earth = 7.292115e-5  # WGS-84's defining rotation rate (NIMA TR8350.2), rad/s
    r = rt.run(rt.Scenario(FUZE_SCENARIO))
    c = r.columns
    th = np.radians(8.0)
    b = np.array([np.sin(th), np.cos(th), 0.0])
    rows = np.where(np.isfinite(c["fuze_range"]))[0]
    assert len(rows) > 1000
    checked = 0
    for k in rows[:: max(1, len(rows) // 200)]:
        if c["altitude"][k] <= 1.0:
            continue
        q_ib = SR.from_quat([c["qx_ib"][k], c["qy_ib"][k], c["qz_ib"][k], c["qw_ib"][k]])
        d_e = SR.from_rotvec([0.0, 0.0, -omega_earth * c["t"][k]]).apply(q_ib.apply(b))
        lat, lon, h = c["latitude"][k], c["longitude"][k], c["altitude"][k]
        e, n, u = pymap3d.uvw2enu(*d_e, lat, lon)
        tilt = np.degrees(np.arccos(-u / np.linalg.norm(d_e)))
        assert c["fuze_look"][k] == pytest.approx(tilt, abs=1e-9)
        want_lat, want_lon, want_range = lookAtSpheroid(lat, lon, h, np.degrees(np.arctan2(e, n)), tilt)
        assert c["fuze_range"][k] == pytest.approx(want_range, rel=1e-9, abs=1e-6)
        assert c["fuze_latitude"][k] == pytest.approx(want_lat, abs=1e-9)
        assert c["fuze_longitude"][k] == pytest.approx(want_lon, abs=1e-9)
        checked += 1
    assert checked > 100
    # the fuze range reached: between the samples around the crossing, below the range itself
    h_f, t_f = r.summary["fuze_altitude"], r.summary["fuze_time"]
    assert 0 < h_f < 3000 and r.summary_units["fuze_altitude"] == "m"
    i = int(np.argmax(c["fuze_range"] <= 3000.0))
    assert c["t"][i - 1] <= t_f <= c["t"][i] and c["altitude"][i] <= h_f <= c["altitude"][i - 1]
    # no window, no fuze
    empty = rt.run(case="empty")
    assert np.all(np.isnan(empty.columns["fuze_range"])) and "fuze_altitude" not in empty.summary
