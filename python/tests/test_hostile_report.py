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
