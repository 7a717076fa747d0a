"""The second hostile user's findings (issue 31, F1–F25 at c328313), one test per finding that reaches Python: each
failed on c328313. The C ABI's findings (F1, F2, F3, F18) are tested from C (crates/quatdyn-c/tests/c) and in the
Rust core (crates/quatdyn-rot/tests/edge_cases.rs)."""

from __future__ import annotations

import numpy as np
import pytest

from quatdyn import attitude as at
from quatdyn.cli import main
from quatdyn.errors import InputError

B = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
R = [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]


@pytest.mark.parametrize("solver", [at.triad, at.davenport, at.quest, at.foam, at.svd])
def test_f8_static_solver_messages_name_the_real_problem(solver) -> None:
    with pytest.raises(InputError, match=r"^no vector pairs: Wahba's problem needs at least two$"):
        solver(np.zeros((0, 3)), np.zeros((0, 3)))
    with pytest.raises(InputError, match=r"^`sigma` item 0 = 1e-200 rad is too small: 1/σ² overflows$"):
        solver(B, R, sigma=[1e-200, 1e-200])
    with pytest.raises(InputError, match=r"^`sigma` item 0 = 1e\+200 rad is too large: 1/σ² underflows to 0$"):
        solver(B, R, sigma=[1e200, 1e200])
    with pytest.raises(InputError, match=r"^body vector 0 has norm 0; unit vectors expected"):
        solver([[0, 0, 0], [0, 1, 0]], R)
    with pytest.raises(InputError, match=r"^body vector 0 contains NaN or infinity$"):
        solver([[np.nan, 0, 0], [0, 1, 0]], R)
    with pytest.raises(InputError, match=r"^body vector 0 has norm 2; unit vectors expected"):
        solver(2 * np.array(B), R)


def test_f9_mekf_refuses_a_negative_sigma_and_takes_one_vector_per_sample() -> None:
    for kw in ({"sigma_attitude0": -0.01, "sigma_bias0": 1e-4}, {"sigma_attitude0": 0.01, "sigma_bias0": -1e-4},
               {"sigma_attitude0": 0.0, "sigma_bias0": 1e-4}):
        with pytest.raises(InputError, match=r"must be positive and finite"):
            at.MEKF([1, 0, 0, 0], sigma_v=3e-6, sigma_u=3e-9, **kw)
    gyro = np.tile([0.0, 0.0, 0.01], (10, 1))
    def f() -> at.MEKF:  # a run moves the filter to its end: each run from a new one
        return at.MEKF([1, 0, 0, 0], sigma_v=3e-6, sigma_u=3e-9, sigma_attitude0=0.01, sigma_bias0=1e-4)

    x = np.tile([1.0, 0.0, 0.0], (10, 1))
    one = f().run(gyro, 0.1, vectors=(x, x, 1e-3))
    many = f().run(gyro, 0.1, vectors=(x[:, None, :], x[:, None, :], [1e-3]))
    np.testing.assert_array_equal(one.q_nb, many.q_nb)
    with pytest.raises(InputError, match=r"got \(10, 2, 3\), \(10, 2, 3\) and \(1,\)\.$"):
        f().run(gyro, 0.1, vectors=(np.tile(x[:, None, :], (1, 2, 1)), np.tile(x[:, None, :], (1, 2, 1)), [1e-3]))
    bad = gyro.copy()
    bad[5, 0] = np.nan
    with pytest.raises(InputError, match=r"^sample 5: omega_meas_b contains NaN or infinity$"):
        f().run(bad, 0.1)


def test_f19_bingham_errors_speak_of_the_distribution() -> None:
    with pytest.raises(InputError) as e:
        at.Bingham(np.eye(4), [-1e300, -1e300, -1e300, 0])
    assert "filter" not in str(e.value)
    with pytest.raises(InputError, match=r"zero scatter .* concentration is unbounded"):
        at.Bingham.fit(np.tile([1.0, 0.0, 0.0, 0.0], (100, 1)))


@pytest.mark.parametrize(("duration", "message"), [("0.15", "at least 2 s"), ("0.5", "at least 2 s"),
                                                    ("1", "at least 2 s"), ("1e-9", "at least 2 s"),
                                                    ("1e12", "at most 86400 s")])
def test_f20_attitude_duration_is_checked_against_what_the_demo_runs(duration, message, capsys, tmp_path) -> None:
    with pytest.raises(SystemExit) as e:
        main(["attitude", "--runs", "1", "--duration", duration, "--out", str(tmp_path), "--force"])
    assert e.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    # argparse's usage, then the one line
    assert err[-1].startswith("quatdyn attitude: error: argument --duration: ") and message in err[-1], err
    assert sum("error" in line for line in err) == 1
    assert not list(tmp_path.iterdir())


def test_f20_the_shortest_duration_runs(tmp_path) -> None:
    assert main(["attitude", "--runs", "1", "--duration", "2", "--out", str(tmp_path), "--force"]) == 0


def test_f10_a_mean_whose_weights_sum_to_zero_is_refused_everywhere() -> None:
    import scipy.spatial.transform as st

    from quatdyn import RigidTransform, Rotation
    from quatdyn.errors import ZeroWeightsError

    x = [[0.1, 0.2, 0.3, 1, 2, 3], [0.3, 0.1, -0.2, 0, 1, 0]]
    with pytest.raises(ZeroDivisionError):  # scipy 1.17's type, the oracle
        st.RigidTransform.from_exp_coords(x).mean(weights=[0, 0])
    for call in (lambda: RigidTransform.from_exp_coords(x).mean(weights=[0, 0]),
                 lambda: Rotation.from_rotvec(np.array(x)[:, :3]).mean(weights=[0, 0]),
                 lambda: Rotation.from_rotvec(np.array(x)[:, :3]).mean(weights=[0, 0], axis=0),
                 lambda: Rotation.from_rotvec(np.ones((2, 2, 3))).mean(weights=[[1, 2], [0, 0]], axis=1)):
        with pytest.raises(ZeroWeightsError, match="sum to zero") as e:
            call()
        assert isinstance(e.value, InputError) and isinstance(e.value, ZeroDivisionError)


def test_f11_a_huge_but_finite_rotation_vector_gives_its_rotation() -> None:
    from quatdyn import RigidTransform, Rotation

    # θ = 1e200 rad on x is exact: R = R_x(1e200), with numpy's own cos and sin as the oracle; J_l(φ)·ρ → ρ_x x̂
    c, s = np.cos(1e200), np.sin(1e200)
    m = RigidTransform.from_exp_coords([1e200, 0, 0, 1, 2, 3]).as_matrix()
    np.testing.assert_allclose(m[:3, :3], [[1, 0, 0], [0, c, -s], [0, s, c]], atol=1e-15)
    np.testing.assert_allclose(m[:3, 3], [1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_array_equal(Rotation.from_rotvec([1e200, 0, 0]).as_matrix(), m[:3, :3])
    for call, name in ((lambda: RigidTransform.from_exp_coords([1.7e308, 1.7e308, 0, 1, 2, 3]), "exp_coords"),
                       (lambda: Rotation.from_rotvec([1.7e308, 1.7e308, 0]), "rot_vec")):
        with pytest.raises(InputError, match="finite, but its size overflows") as e:
            call()
        assert e.value.argument == name


def test_f12_dual_quaternion_errors_name_it_and_scipy_transforms_are_taken() -> None:
    import scipy.spatial.transform as st

    from quatdyn import DualQuaternion, RigidTransform

    m = [[1, 0, 0, 1], [0, -1, 0, 2], [0, 0, -1, 3], [0, 0, 0, 1]]
    d = DualQuaternion.from_rigid(m)
    # a scaled σ is normalized by transform_point as by to_rigid (and scipy's from_dual_quat): one behaviour
    np.testing.assert_allclose(DualQuaternion(2 * d.array).transform_point([1, 1, 1]),
                               st.RigidTransform.from_matrix(m).apply([1, 1, 1]), atol=1e-15)
    np.testing.assert_array_equal(DualQuaternion.from_rigid(st.RigidTransform.from_matrix(m)).array, d.array)
    np.testing.assert_array_equal(DualQuaternion.from_rigid(RigidTransform.from_matrix(m)).array, d.array)
    zero_real = DualQuaternion(np.r_[0, 0, 0, 0, 1, 0, 0, 0.0])
    for call in (zero_real.normalize, zero_real.to_rigid, lambda: zero_real.transform_point([1, 2, 3])):
        with pytest.raises(InputError, match="zero norm") as e:
            call()
        assert e.value.argument == "dual_quat"


def test_f13_latitude_is_the_intersected_bodys_for_any_size() -> None:
    import pymap3d

    from quatdyn import sensors as se

    # a sphere: the geocentric latitude asin(z/R), exact through the centre (45°)
    h = se.intersect([1e7, 0, 1e7], [-1, 0, -1], earth=6378137.0)
    assert h.latitude == pytest.approx(45.0, abs=1e-12) and h.longitude == 0.0
    moon = 1737400.0
    h = se.intersect([moon + 1e5, 0, 0], [-1, 0.05, 0.05], earth=moon)
    assert h.latitude == pytest.approx(np.degrees(np.arcsin(h.point_ecef[2] / moon)), abs=1e-12)
    assert h.longitude == pytest.approx(np.degrees(np.arctan2(h.point_ecef[1], h.point_ecef[0])), abs=1e-12)
    # a 1 km sphere and a (1000, 990) m spheroid: pymap3d's geodetic coordinates on that ellipsoid are the oracle
    h = se.intersect([2000, 0, 0], [-1, 0.1, 0], earth=1000.0)
    assert h.latitude == 0.0 and h.longitude == pytest.approx(np.degrees(np.arctan2(h.point_ecef[1], h.point_ecef[0])))
    ell = pymap3d.Ellipsoid(semimajor_axis=1000.0, semiminor_axis=990.0)
    for o, d in (([2000, 0, 1000], [-1, 0, -0.3]), ([2000, 300, 1000], [-1, -0.2, -0.4])):
        h = se.intersect(o, d, earth=(1000.0, 990.0))
        lat, lon, alt = pymap3d.ecef2geodetic(*h.point_ecef, ell=ell)
        assert h.latitude == pytest.approx(lat, abs=1e-9) and h.longitude == pytest.approx(lon, abs=1e-9)
        assert abs(alt) < 1e-9
    # and WGS-84 as before, against pymap3d's default ellipsoid
    h = se.intersect([1e7, 2e6, 3e6], [-1, -0.1, -0.35])
    lat, lon, _ = pymap3d.ecef2geodetic(*h.point_ecef)
    assert h.latitude == pytest.approx(lat, abs=1e-9) and h.longitude == pytest.approx(lon, abs=1e-9)


def test_f14_incidence_at_nadir_is_zero_and_messages_name_the_problem() -> None:
    from quatdyn import sensors as se

    a = 6378137.0
    assert se.intersect([a + 1e6, 0, 0], [-1, 0, 0]).incidence == 0.0
    assert se.intersect([1e7, 0, 1e7], [-1, 0, -1], earth=a).incidence == 0.0
    with pytest.raises(InputError, match=r"^`boresight_b` has zero length"):
        se.Sensor.along([0, 0, 0], half_angle=5)
    np.testing.assert_array_equal(se.dipole_field([1e300, 0, 0]), [0.0, 0.0, 0.0])  # (a/r)³ underflows, finite
    with pytest.raises(InputError, match=r"geocentre"):
        se.dipole_field([0.0, 0.0, 0.0])


# ---------------------------------------------------------------- flight, view and Monte Carlo (F4–F7, F15–F17, F21–F25)

BALL = """
[vehicle]
model = "rigid"
name = "ball"
mass = "1 kg"
cg = ["0 m", "0 m", "0 m"]
inertia = { xx = "0.01 kg*m^2", yy = "0.01 kg*m^2", zz = "0.01 kg*m^2" }
reference_area = "0.01 m^2"

[aerodynamics]
model = "coefficients"
C_D = 0.5

[initial]
altitude = "500 m"
velocity_ned = ["0 m/s", "0 m/s", "0 m/s"]

[stop]
time = "20 s"

[output]
interval = "0.5 s"
"""
STUDY = BALL + """
[montecarlo]
runs = 8
seed = 3
chunk = 4

[dispersion.cd]
key = "aerodynamics.C_D"
distribution = "uniform"
low = 0.4
high = 0.6
"""


def one_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_f4_an_interrupted_rewrite_leaves_the_old_result_set(tmp_path, monkeypatch) -> None:
    from quatdyn import flight

    old = flight.run(BALL)
    old.write(tmp_path)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    new = flight.run(BALL.replace("C_D = 0.5", "C_D = 2.0"))

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savetxt", interrupted)  # the CSV, the second file of four
    with pytest.raises(KeyboardInterrupt):
        new.write(tmp_path)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before  # all four as they were, no temporary
    monkeypatch.undo()
    # a rewrite in one format leaves no file of the other one describing the older flight
    new.write(tmp_path, formats=("parquet",))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ball.parquet", "ball.scenario.toml", "ball.summary.json"]
    assert "C_D = 2.0" in (tmp_path / "ball.scenario.toml").read_text()


@pytest.mark.parametrize(("table", "message"), [
    ('C_m = { mach = [0.5, 2.0], alpha = [0, 10], values = [[0.0, -0.02], [0.0, -0.01]] }',
     'aerodynamics.C_m: alpha: 0 needs a unit: write it as a string, e.g. "0 deg"'),
    ('C_m = { mach = [0.5, 2.0], alpha = ["0 m", "10 m"], values = [[0.0, -0.02], [0.0, -0.01]] }',
     "aerodynamics.C_m: alpha: '0 m' is a length, expected an angle (rad, deg, °)"),
    ('C_L = { mach = ["0.5 m/s", "1.0 m/s"], values = [0.3, 0.5] }',
     'aerodynamics.C_L: mach is dimensionless: write plain numbers, got "0.5 m/s"'),
    ('C_L = { mach = [0.5, 1.0], values = ["0.3", 0.5] }',
     'aerodynamics.C_L: values holds the string "0.3": coefficients are plain numbers'),
])
def test_f5_a_table_error_says_what_is_wrong_with_which_entry(table, message, tmp_path, capsys) -> None:
    f = tmp_path / "t.toml"
    f.write_text(BALL.replace("C_D = 0.5", f"C_D = 0.5\n{table}"))
    assert main(["fly", str(f), "--out", str(tmp_path / "o")]) == 2
    line = one_line(capsys)
    assert line.startswith(f"quatdyn: error: {f}:13:7: ") and message in line, line


def test_f6_a_huge_study_starts_at_once_and_a_resume_lists_runs_once(tmp_path, monkeypatch, dask_client) -> None:
    from quatdyn import montecarlo as mc
    from quatdyn.studies.montecarlo import store

    checked: list[int] = []
    real = store.part_failures
    monkeypatch.setattr(store, "part_failures", lambda path, study, c: checked.append(c) or real(path, study, c))

    def stop_at_once(done, failed, total):
        raise KeyboardInterrupt

    with pytest.raises(mc.StudyInterrupted):
        mc.run(STUDY, runs=10**8, out=tmp_path / "big", client=dask_client, progress=stop_at_once)
    assert checked == []  # a new study probes no part file
    for c in (0, 7):  # two chunks of another run of the same study, on disk
        (tmp_path / "big" / "runs" / f"part-{c:06d}.parquet").write_bytes(b"not parquet")
    with pytest.raises(mc.StudyInterrupted):
        mc.run(STUDY, runs=10**8, out=tmp_path / "big", client=dask_client, resume=True, progress=stop_at_once)
    assert checked == [0, 7]  # only what the listing found
    with pytest.raises(mc.SpecError, match="more than any run id can hold"):
        mc.load(STUDY, runs=2**53 + 1)
    with pytest.raises(mc.SpecError, match="Sobol' sampling gives at most"):
        mc.load(STUDY, runs=2**30 + 1, sampling="sobol")


def test_f7_a_chunk_without_its_kept_histories_is_run_again(tmp_path, dask_client) -> None:
    from quatdyn import montecarlo as mc

    text = STUDY.replace("chunk = 4", "chunk = 4\nkeep_histories = [1, 6]")
    res = mc.run(text, out=tmp_path / "s", client=dask_client)
    h1 = res.path / "histories" / "run-000001.parquet"
    kept = h1.read_bytes()
    h1.unlink()  # as a kill between a part file and its histories left it (part files used to come first)
    seen: list[int] = []
    again = mc.run(text, out=tmp_path / "s", client=dask_client, resume=True, progress=lambda d, f, t: seen.append(d))
    assert seen[0] == 4  # chunk 1 (runs 4–7) kept; chunk 0, whose history was missing, run again
    assert h1.read_bytes() == kept and len(again.runs) == 8


def test_f15_f16_a_cluster_that_cannot_be_reached_leaves_no_study(tmp_path, monkeypatch, capsys) -> None:
    import distributed

    from quatdyn import montecarlo as mc

    f = tmp_path / "s.toml"
    f.write_text(STUDY)
    out = tmp_path / "o"
    assert main(["montecarlo", str(f), "--scheduler-file", str(tmp_path / "none.json"), "--out", str(out)]) == 2
    assert "none.json: no such scheduler file" in one_line(capsys) and not out.exists()

    def unreachable(*args, **kwargs):
        raise OSError("Timed out trying to connect to tcp://127.0.0.1:1")

    monkeypatch.setattr(distributed, "Client", unreachable)
    with pytest.raises(mc.StudyError, match="cannot reach the Dask scheduler"):
        mc.run(STUDY, out=out, scheduler="tcp://127.0.0.1:1")
    assert not out.exists()  # so the corrected command starts afresh


def test_f17_attitude_and_cg_dispersions_work_on_a_rigid_vehicle(tmp_path, dask_client) -> None:
    from scipy.spatial.transform import Rotation as R

    from quatdyn import montecarlo as mc
    from quatdyn import reentry as rt

    text = STUDY.replace("yaw", "yaw") + """
[dispersion.att]
key = "attitude.rotation_error"
distribution = "normal"
sigma = ["1 deg", "2 deg", "3 deg"]

[dispersion.cg]
key = "vehicle.cg_offset"
distribution = "normal"
sigma = "1 cm"
"""
    res = mc.run(text, out=tmp_path / "s", client=dask_client)
    assert res.n_failed == 0 and set(res.inputs) >= {"att_x", "att_y", "att_z", "cg_y", "cg_z"}
    study = mc.load(text)
    row = res.runs.iloc[3]
    v = rt.vehicle(None, rt.Scenario(mc.scenario_of(study, 3)))
    np.testing.assert_array_equal(v.cg_b, [0.0, row["cg_y"], row["cg_z"]])  # the CG moved in y–z
    entry, _, same = mc.rerun(res.path, 3)
    assert same
    # the initial attitude is the 3-2-1 one (all zero here) times Exp(δθ_b): scipy's rotation of the row's δθ
    want = R.from_rotvec([row["att_x"], row["att_y"], row["att_z"]]).as_euler("ZYX", degrees=True)
    np.testing.assert_allclose([entry["yaw"][0], entry["pitch"][0], entry["roll"][0]], want, atol=1e-9)


def test_f21_gravity_none_on_a_flat_earth_is_honoured_and_a_round_model_refused(capsys, tmp_path) -> None:
    from quatdyn import flight

    flat = BALL.replace('model = "coefficients"\nC_D = 0.5', 'model = "none"') + \
        '[earth]\nmodel = "flat"\nrotating = false\ngravity = "none"\n'
    r = flight.run(flat)
    assert np.all(r["v_down"] == 0.0) and np.all(r["altitude"] == 500.0)  # no force at all: it stays put
    assert 'g = "0 m/s^2"' in r.scenario and "gravity" not in r.scenario.split("[earth]")[1].split("[")[0]
    f = tmp_path / "j2.toml"
    f.write_text(flat.replace('gravity = "none"', 'gravity = "j2"'))
    assert main(["fly", str(f), "--out", str(tmp_path / "o")]) == 2
    assert 'earth.gravity: "j2" belongs to a round Earth' in one_line(capsys)


def test_f22_view_opens_rerun_files_and_kept_histories(tmp_path, dask_client) -> None:
    from quatdyn import montecarlo as mc

    for name, text in (("rigid", STUDY.replace("chunk = 4", "chunk = 4\nkeep_histories = [0]")),
                       ("cone", "[vehicle]\npreset = \"warhead\"\n[output]\ninterval = \"0.05 s\"\n[integrator]\n"
                                "rtol = 1e-6\natol = 1e-6\n[montecarlo]\nruns = 2\nkeep_histories = [0]\n"
                                "[dispersion.m]\nkey = \"vehicle.component.warhead.mass\"\n"
                                "distribution = \"normal\"\nsigma = \"1 kg\"\n")):
        f = tmp_path / f"{name}.toml"
        f.write_text(text)
        out = tmp_path / name
        assert main(["montecarlo", str(f), "--out", str(out), "--workers", "1"]) == 0
        assert main(["montecarlo", str(f), "--out", str(out), "--rerun", "1"]) == 0
        for p in (out / "rerun" / "run-000001.parquet", out / "histories" / "run-000000.parquet"):
            assert main(["view", str(p), "--video", "none", "--out", str(tmp_path / f"v-{name}-{p.parent.name}")]) == 0
        html = (tmp_path / f"v-{name}-rerun" / "report.html").read_text()
        assert ("dashboard" in html) == (name == "cone")  # a cone is drawn as a cone, a rigid body as a flight


def test_f23_the_report_of_a_study_whose_every_run_failed_lists_the_failures(tmp_path, capsys) -> None:
    f = tmp_path / "s.toml"
    f.write_text(STUDY.replace('key = "aerodynamics.C_D"\ndistribution = "uniform"\nlow = 0.4\nhigh = 0.6',
                               'key = "vehicle.mass"\ndistribution = "uniform"\nlow = "-3 kg"\nhigh = "-1 kg"'))
    out = tmp_path / "o"
    assert main(["montecarlo", str(f), "--out", str(out), "--workers", "1", "--report"]) == 0
    html = (out / "report.html").read_text()
    assert "0 of 8 runs succeeded" in html and html.count("vehicle.mass: must be positive") == 8
    assert not (out / "convergence.png").exists() and (out / "footprint.png").exists()


def test_f24_messages_say_file_key_and_line_once_with_units_and_short_numbers(tmp_path, capsys) -> None:
    from quatdyn import montecarlo as mc

    for edit, want in ((('mass = "1 kg"', 'mass = "-1 kg"'), ":5:8: vehicle.mass: must be positive, got -1 kg"),
                       (('mass = "1 kg"', 'mass = "-1.9224253081500668e307 kg"'),
                        ":5:8: vehicle.mass: must be positive, got -1.92243e+307 kg"),
                       (('reference_area = "0.01 m^2"', 'reference_area = "-0.01 m^2"'),
                        ":8:18: vehicle.reference_area: must be positive, got -0.01 m^2")):
        f = tmp_path / "s.toml"
        f.write_text(BALL.replace(*edit))
        assert main(["fly", str(f), "--out", str(tmp_path / "o")]) == 2
        line = one_line(capsys)
        assert line == f"quatdyn: error: {f}{want}", line
    tri = STUDY.replace('distribution = "uniform"\nlow = 0.4\nhigh = 0.6',
                        'distribution = "triangular"\nlow = 0.4\nhigh = 0.6\nmode = 0.7')
    with pytest.raises(mc.SpecError, match=r"the mode \(0\.7\) must lie within \[low, high\] = \[0\.4, 0\.6\]$"):
        mc.load(tri)
    tri = STUDY.replace('key = "aerodynamics.C_D"\ndistribution = "uniform"\nlow = 0.4\nhigh = 0.6',
                        'key = "vehicle.mass"\ndistribution = "triangular"\nlow = "1 kg"\nhigh = "3 kg"\n'
                        'mode = "4 kg"')
    with pytest.raises(mc.SpecError, match=r"the mode \(4 kg\) must lie within \[low, high\] = \[1 kg, 3 kg\]$"):
        mc.load(tri)
    with pytest.raises(mc.SpecError, match=r"^dispersion.cd: missing `distribution`; expected one of normal"):
        mc.load(STUDY.replace('distribution = "uniform"\n', ""))
    from quatdyn import flight, reentry as rt

    steps = dict((label, cells) for label, _, cells in rt.summary_rows([flight.run(BALL)]))["integrator steps"]
    assert steps[0].isdigit(), steps
    # a bad spec is one line, with no progress bar drawn before it
    f = tmp_path / "bad.toml"
    f.write_text(STUDY.replace('distribution = "uniform"', 'distribution = "gaussian"'))
    assert main(["montecarlo", str(f), "--out", str(tmp_path / "b")]) == 2
    captured = capsys.readouterr()
    assert "runs" not in captured.out and "dispersion.cd.distribution: 'gaussian'" in captured.err.strip()


def test_f24_worker_start_up_is_not_booked_as_sampling(tmp_path, dask_client) -> None:
    from quatdyn import montecarlo as mc

    s = mc.run(STUDY, out=tmp_path / "s", client=dask_client).session
    assert set(s) >= {"worker_startup_seconds", "worker_sampling_seconds", "worker_run_seconds"}


@pytest.mark.parametrize(("v_down", "stops"), [("10 m/s", True), ("0 m/s", True), ("-10 m/s", False)])
def test_f25_a_start_on_the_ground_that_is_not_climbing_stops_at_once(v_down, stops) -> None:
    from quatdyn import flight

    text = BALL.replace('model = "coefficients"\nC_D = 0.5', 'model = "none"').replace(
        'altitude = "500 m"', 'altitude = "0 m"').replace('["0 m/s", "0 m/s", "0 m/s"]', f'["0 m/s", "0 m/s", "{v_down}"]')
    r = flight.run(text)
    assert r.stopped_by == "altitude" and np.all(r["altitude"] >= -1e-6)
    if stops:
        assert len(r) == 1 and r["t"][-1] == 0.0
    else:  # thrown up at 10 m/s from the equator: back after 2v/γ_e, WGS-84's normal gravity there
        # (gravitation less the centrifugal term, 9.7803253359 m/s², NIMA TR8350.2 Table 3.4)
        assert r["t"][-1] == pytest.approx(2 * 10 / 9.7803253359, rel=1e-4)
