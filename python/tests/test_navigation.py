"""quatdyn.navigation against closed forms and scipy: an hour at rest stays put (pyins's thresholds; the exact
increments and the normal gravity are computed here from TR8350.2's formulas, not by the package); the Schuler
ring of a north accelerometer bias; the N-sample rotation vectors against scipy's composition of the exact
classical-coning attitude; bad input named by sample."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation as R

import quatdyn
from quatdyn import navigation as nav

OMEGA_E = 7.292115e-5  # WGS-84 Earth rate, rad/s (NIMA TR8350.2 Table 3.1)
A, E2 = 6378137.0, 6.69437999014e-3


def somigliana(lat: float, h: float) -> float:
    """TR8350.2 eq. 4-1 with the height correction of eq. 4-3 (constants of its Tables 3.1 and 3.4)."""
    s2 = math.sin(lat) ** 2
    f, m = 1 / 298.257223563, 0.00344978650684
    g0 = 9.7803253359 * (1 + 0.00193185265241 * s2) / math.sqrt(1 - E2 * s2)
    return g0 * (1 - 2 / A * (1 + f + m - 2 * f * s2) * h + 3 * h * h / A**2)


def at_rest(lat_deg: float, h: float, q_nb: R, dt: float, n: int, bias_b=(0.0, 0.0, 0.0)) -> nav.ImuData:
    lat = math.radians(lat_deg)
    w_n = OMEGA_E * np.array([math.cos(lat), 0.0, -math.sin(lat)])
    f_n = np.array([0.0, 0.0, -somigliana(lat, h)])
    w_b, f_b = q_nb.inv().apply(w_n), q_nb.inv().apply(f_n) + np.asarray(bias_b)
    return nav.ImuData(np.arange(n + 1) * dt, np.tile(w_b * dt, (n, 1)), np.tile(f_b * dt, (n, 1)))


def wxyz(r: R) -> np.ndarray:
    x, y, z, w = r.as_quat()
    return np.array([w, x, y, z])


def test_an_hour_at_rest_at_55_north_is_inside_pyins_thresholds() -> None:
    q = R.from_euler("ZYX", [30.0, 5.0, -3.0], degrees=True)
    start = nav.NavState(55.0, 37.6, 150.0, [0.0, 0.0, 0.0], wxyz(q))
    sol = nav.strapdown(start, at_rest(55.0, 150.0, q, 0.1, 36_000), coning=2)
    rn = A * (1 - E2) / (1 - E2 * math.sin(math.radians(55.0)) ** 2) ** 1.5
    north = math.radians(sol.lat[-1] - 55.0) * rn
    east = math.radians(sol.lon[-1] - 37.6) * A * math.cos(math.radians(55.0))
    assert math.hypot(north, east) < 1e-3
    assert abs(sol.alt[-1] - 150.0) < 1e-2
    assert np.hypot(*sol.v_ned[-1, :2]) < 1e-6
    q_end = R.from_quat(np.roll(sol.q_nb[-1], -1))
    assert (q_end * q.inv()).magnitude() < math.radians(1e-8)
    assert sol.t[-1] == pytest.approx(3600.0) and len(sol) == 18_001


def test_a_north_accelerometer_bias_rings_at_the_schuler_period() -> None:
    # (bR/g)(1 − cos ω_s t) at the equator: the first peak at π√(R/g), 2bR/g high
    b, dt = 100e-6 * 9.80665, 0.1
    imu = at_rest(0.0, 0.0, R.identity(), dt, 30_000, bias_b=(b, 0.0, 0.0))
    sol = nav.strapdown(nav.NavState(0.0, 10.0, 0.0, [0, 0, 0], [1, 0, 0, 0]), imu, coning=1, vertical="held")
    rm, g = A * (1 - E2), somigliana(0.0, 0.0)
    north = np.radians(sol.lat) * rm
    k = int(np.argmax(north))
    assert sol.t[k] == pytest.approx(math.pi * math.sqrt(rm / g), rel=2e-3)
    assert north[k] == pytest.approx(2 * b * rm / g, rel=1e-2)


def test_rotation_vectors_against_scipys_exact_coning_attitude() -> None:
    # classical coning, q(t) = (cos a/2, 0, sin a/2 cos Ωt, sin a/2 sin Ωt); the increments in closed form
    a, om, h = 0.05, 4 * math.pi, 0.01
    t = np.arange(41) * h / 2
    th = np.column_stack([-om * (1 - math.cos(a)) * np.diff(t), math.sin(a) * np.diff(np.cos(om * t)),
                          math.sin(a) * np.diff(np.sin(om * t))])
    truth = R.from_quat(np.column_stack([np.zeros_like(t), math.sin(a / 2) * np.cos(om * t),
                                         math.sin(a / 2) * np.sin(om * t), np.full_like(t, math.cos(a / 2))]))
    exact = (truth[:-1:2].inv() * truth[2::2]).as_rotvec()
    two = nav.rotation_increments(th, samples=2)
    plain = th[0::2] + th[1::2]
    err2, err0 = np.abs(two - exact).max(), np.abs(plain - exact).max()
    # Ignagni: the 2-sample error per update is ~a²(Ωh)⁵/960 against the uncorrected a²(Ωh)³/12
    assert err2 < 1e-10 and err0 > 100 * err2


def test_the_turn_case_of_gnss_ins_sim_43() -> None:
    start = nav.NavState(32.0, 120.0, 0.0, [100.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    segs = [nav.Segment.straight(20.0), nav.Segment.turn(10.0, 180.0), nav.Segment.straight(30.0)]
    imu, truth = nav.imu_from_trajectory(start, segs, rate_hz=100.0)
    sol = nav.strapdown(start, imu, coning=2)
    rn = A * (1 - E2) / (1 - E2 * math.sin(math.radians(32.0)) ** 2) ** 1.5
    re = A / math.sqrt(1 - E2 * math.sin(math.radians(32.0)) ** 2)
    dn = np.radians(sol.lat - truth.lat[::2]) * rn
    de = np.radians(sol.lon - truth.lon[::2]) * re * math.cos(math.radians(32.0))
    assert np.hypot(dn, de).max() < 0.01
    assert np.abs(sol.v_ned - truth.v_ned[::2]).max() < 1e-4
    # the geometry: 1000 m south and 2V/ψ̇ = 636.6 m east of the start
    assert math.radians(truth.lat[-1] - 32.0) * rn == pytest.approx(-1000.0, abs=0.5)
    assert math.radians(truth.lon[-1] - 120.0) * re * math.cos(math.radians(32.0)) == pytest.approx(
        2000 / math.pi, abs=0.5)


def test_bad_input_names_the_sample() -> None:
    ok = np.zeros((3, 3))
    with pytest.raises(quatdyn.InputError, match="does not increase at sample 1") as e:
        nav.ImuData([0.0, 0.1, 0.1, 0.3], ok, ok)
    assert e.value.index == 1 and e.value.argument == "t"
    bad = ok.copy()
    bad[2, 1] = np.nan
    with pytest.raises(quatdyn.InputError, match="`delta_v_b` sample 2") as e:
        nav.ImuData([0.0, 0.1, 0.2, 0.3], ok, bad)
    assert e.value.index == 2
    with pytest.raises(quatdyn.InputError, match="one more time"):
        nav.ImuData([0.0, 0.1], ok, ok)
    with pytest.raises(quatdyn.InputError, match="beyond ±90°"):
        nav.NavState(-90.5, 0.0, 0.0, [0, 0, 0], [1, 0, 0, 0])
    with pytest.raises(quatdyn.InputError, match="coning"):
        nav.strapdown(nav.NavState(0.0, 0.0, 0.0, [0, 0, 0], [1, 0, 0, 0]), nav.ImuData([0.0, 0.1], ok[:1], ok[:1]),
                      coning=5)
    with pytest.raises(quatdyn.InputError, match="roll 0"):
        nav.imu_from_trajectory(nav.NavState(0.0, 0.0, 0.0, [10.0, 0, 0], wxyz(R.from_euler("x", 5, degrees=True))),
                                [nav.Segment.straight(1.0)])


def _mc_case():
    start = nav.NavState(45.0, 7.0, 300.0, [20.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])
    segs = [nav.Segment.straight(20.0), nav.Segment.turn(10.0, 90.0), nav.Segment.accelerate(10.0, 10.0),
            nav.Segment.turn(10.0, -90.0), nav.Segment.straight(30.0), nav.Segment.turn(20.0, 180.0),
            nav.Segment.straight(20.0)]
    imu, truth = nav.imu_from_trajectory(start, segs, rate_hz=100.0)
    return start, imu, truth


def test_ins_gnss_is_consistent_over_50_runs_of_a_tactical_imu() -> None:
    # NEES of position and velocity per component, and NIS of the 6-D fixes, averaged over 50 runs at each epoch,
    # against the two-sided 95 % χ² bands (Bar-Shalom, Li & Kirubarajan 2001, §5.4). The 15-state filter models
    # the tactical grade without its scale factors, so the truth is drawn without them too.
    from dataclasses import replace

    from scipy import stats

    start, imu, truth = _mc_case()
    err = replace(nav.IMU_GRADES["tactical"], gyro_scale=0.0, accel_scale=0.0)
    runs, sp, sv = 50, 2.0, 0.1
    k = np.arange(100, len(truth.t), 100)  # 1 Hz fixes
    lat0 = math.radians(45.0)
    rn = A * (1 - E2) / (1 - E2 * math.sin(lat0) ** 2) ** 1.5
    re = A / math.sqrt(1 - E2 * math.sin(lat0) ** 2)
    sigma0 = [2, 2, 2, 0.1, 0.1, 0.1, 1e-3, 1e-3, 1e-3, *([err.gyro_bias] * 3), *([err.accel_bias] * 3)]
    nees, nis = [], []
    for run in range(runs):
        rng = np.random.default_rng(1000 + run)
        meas, _ = err.corrupt(imu, seed=run)
        g = nav.GnssData(truth.t[k], truth.lat[k] + np.degrees(sp * rng.standard_normal(len(k)) / rn),
                         truth.lon[k] + np.degrees(sp * rng.standard_normal(len(k)) / (re * math.cos(lat0))),
                         truth.alt[k] + sp * rng.standard_normal(len(k)), sp,
                         truth.v_ned[k] + sv * rng.standard_normal((len(k), 3)), sv)
        sol = nav.ins_gnss(start, meas, g, err, sigma0=sigma0)
        i = np.rint((sol.t - truth.t[0]) * 100).astype(int)
        e = np.column_stack([np.radians(truth.lat[i] - sol.lat) * rn,
                             np.radians(truth.lon[i] - sol.lon) * re * math.cos(lat0),
                             sol.alt - truth.alt[i], truth.v_ned[i] - sol.v_ned])
        nees.append((e / sol.sigma[:, :6]) ** 2)
        nis.append(sol.nis)
    anees = np.mean(nees, axis=0)[10:]  # from 1 s on
    lo, hi = stats.chi2.ppf([0.025, 0.975], runs) / runs
    inside = ((anees > lo) & (anees < hi)).mean(axis=0)
    assert (inside > 0.8).all(), inside
    assert np.all(np.abs(anees.mean(axis=0) - 1.0) < 0.2), anees.mean(axis=0)
    anis = np.mean(nis, axis=0)
    lo6, hi6 = stats.chi2.ppf([0.025, 0.975], 6 * runs) / runs
    assert ((anis > lo6) & (anis < hi6)).mean() > 0.9
    assert abs(anis.mean() - 6.0) < 0.3


def test_an_imu_record_is_drawn_the_same_from_the_same_seed() -> None:
    _, imu, _ = _mc_case()
    a, da = nav.IMU_GRADES["consumer"].corrupt(imu, seed=3)
    b, db = nav.IMU_GRADES["consumer"].corrupt(imu, seed=3)
    c, _ = nav.IMU_GRADES["consumer"].corrupt(imu, seed=4)
    assert np.array_equal(a.delta_theta_b, b.delta_theta_b) and np.array_equal(da["accel_bias"], db["accel_bias"])
    assert not np.array_equal(a.delta_v_b, c.delta_v_b)


def test_allan_deviation_reads_back_the_noise_it_was_made_of() -> None:
    # white rate noise of ARW N gives σ(τ) = N/√τ; a rate random walk K gives K√(τ/3) (IEEE Std 952-1997, C.1, C.3)
    rng = np.random.default_rng(5)
    dt, n = 0.01, 400_000
    arw, rrw = 2e-4, 3e-6
    white = arw * math.sqrt(dt) * rng.standard_normal(n)
    walk = np.cumsum(rrw * math.sqrt(dt) * rng.standard_normal(n)) * dt
    ad = nav.allan_deviation(white, dt)
    assert ad.arw == pytest.approx(arw, rel=0.03)
    ad2 = nav.allan_deviation(walk, dt)
    assert ad2.rrw == pytest.approx(rrw, rel=0.15)
    assert ad.slope[:10].mean() == pytest.approx(-0.5, abs=0.05)


def test_gnss_and_ins_gnss_refuse_bad_input_by_fix() -> None:
    with pytest.raises(quatdyn.InputError, match="`sigma_pos` of fix 1 is not positive"):
        nav.GnssData([1.0, 2.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [[1, 1, 1], [1, 0, 1]])
    with pytest.raises(quatdyn.InputError, match="`lat` of fix 0"):
        nav.GnssData([1.0], [95.0], [0.0], [0.0], 1.0)
    with pytest.raises(quatdyn.InputError, match="does not increase at fix 0"):
        nav.GnssData([2.0, 1.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], 1.0)
    start, imu, truth = _mc_case()
    late = nav.GnssData([1000.0], [45.0], [7.0], [300.0], 1.0)
    with pytest.raises(quatdyn.InputError, match="outside the IMU's span"):
        nav.ins_gnss(start, imu, late, nav.IMU_GRADES["tactical"])
    with pytest.raises(quatdyn.InputError, match="`arw` is -1"):
        nav.ImuErrors(-1.0, 0.0, 0.0, 0.0)


def test_gyrocompassing_turns_the_heading_by_the_east_bias_over_the_horizontal_earth_rate() -> None:
    # at rest facing 30° at 45°N, exact increments from the generator plus an east gyro bias ε_E: the heading
    # comes out atan(ε_E/(Ω cos φ)) off, true minus estimate (Titterton & Weston 2004, eq. 10.15)
    q = R.from_euler("ZYX", [30.0, 1.0, 0.0], degrees=True)
    start = nav.NavState(45.0, 7.0, 100.0, [0.0, 0.0, 0.0], wxyz(q))
    imu, _ = nav.imu_from_trajectory(start, [nav.Segment.straight(60.0)], rate_hz=100.0)
    eps = math.radians(0.1 / 3600)
    east_b = q.inv().apply([0.0, eps, 0.0])
    s = nav.align_coarse(nav.ImuData(imu.t, imu.delta_theta_b + east_b * 0.01, imu.delta_v_b), 45.0, 7.0, 100.0)
    yaw_est = R.from_quat(np.roll(s.q_nb, -1)).as_euler("ZYX")[0]
    want = math.atan(eps / (OMEGA_E * math.cos(math.radians(45.0))))
    assert math.radians(30.0) - yaw_est == pytest.approx(want, rel=1e-3)
    with pytest.raises(quatdyn.InputError, match="pole"):
        nav.align_coarse(at_rest(90.0, 0.0, R.identity(), 0.1, 10), 90.0, 0.0, 0.0)


def test_fine_alignment_with_zupts_converges_inside_its_own_sigma() -> None:
    # five minutes at rest at 45°N with a tactical IMU (no scale factors): the tilt and heading errors at the end
    # inside the filter's 3σ, the velocity held near zero, the tilt σ far below its 0.5° prior (levelling is
    # observable through the ZUPTs), and the heading σ under the gyrocompass bound σ_ε/(Ω cos φ), 5.4° here
    q = R.from_euler("ZYX", [120.0, 0.5, 0.0], degrees=True)
    start = nav.NavState(45.0, 7.0, 100.0, [0.0, 0.0, 0.0], wxyz(q))
    imu, _ = nav.imu_from_trajectory(start, [nav.Segment.straight(300.0)], rate_hz=100.0)
    from dataclasses import replace

    err = replace(nav.IMU_GRADES["tactical"], gyro_scale=0.0, accel_scale=0.0)
    meas, _ = err.corrupt(imu, seed=8)
    sol = nav.align_fine(meas, 45.0, 7.0, 100.0, err)
    psi = (q * R.from_quat(np.roll(sol.q_nb[-1], -1)).inv()).as_rotvec()  # C_true = (I + [ψ×]) C_est, NED
    assert np.all(np.abs(psi) < 3 * sol.sigma[-1, 6:9]), (psi, sol.sigma[-1, 6:9])
    assert np.abs(sol.v_ned[-1]).max() < 0.05
    assert np.all(sol.sigma[-1, 6:8] < math.radians(0.5) / 5)
    assert sol.sigma[-1, 8] < 1.1 * err.gyro_bias / (OMEGA_E * math.cos(math.radians(45.0)))


def test_a_barometer_holds_the_vertical_channel_that_an_accelerometer_bias_runs_away() -> None:
    # at rest for 30 min with a 0.01 m/s² vertical accelerometer bias: free, the height runs away as
    # (b/2)·t² grown by the channel's instability (beyond b/2·t² = 16 km here); with the barometer at the true
    # height the third-order loop (Widnall & Sinha 1980) brings the error back under 0.1 m
    imu = at_rest(45.0, 200.0, R.identity(), 0.1, 18_000, bias_b=(0.0, 0.0, 0.01))
    start = nav.NavState(45.0, 7.0, 200.0, [0, 0, 0], [1, 0, 0, 0])
    free = nav.strapdown(start, imu, coning=1)
    baro = nav.strapdown(start, imu, coning=1, vertical="baro", baro=np.full(len(imu.t), 200.0), baro_tau=60.0)
    assert abs(free.alt[-1] - 200.0) > 0.5 * 0.01 * 1800.0**2
    assert abs(baro.alt[-1] - 200.0) < 0.1 and abs(baro.v_ned[-1, 2]) < 1e-3
    with pytest.raises(quatdyn.InputError, match="needs `baro`"):
        nav.strapdown(start, imu, vertical="baro")


def test_the_ud_form_gives_the_joseph_forms_answer() -> None:
    # the two numerical forms of one filter (Bierman's U-D and Joseph's, quatdyn-est) agree to rounding
    start, imu, truth = _mc_case()
    err = nav.IMU_GRADES["navigation"]
    k = np.arange(100, len(truth.t), 100)
    g = nav.GnssData(truth.t[k], truth.lat[k], truth.lon[k], truth.alt[k], 1.0, truth.v_ned[k], 0.05)
    a = nav.ins_gnss(start, imu, g, err, method="joseph")
    b = nav.ins_gnss(start, imu, g, err, method="ud")
    assert np.abs(a.lat - b.lat).max() * 111e3 < 1e-6 and np.abs(a.sigma - b.sigma).max() < 1e-9
    assert np.allclose(a.nis, b.nis, rtol=1e-6)
