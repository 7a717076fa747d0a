"""quatdyn.frames against pymap3d (geodesy, ENU/NED/AER), pyerfa (time scales, ERA, GMST, GCRS->ITRS) and published
orbital examples (Vallado, Fundamentals of Astrodynamics, 4th ed.). Tolerances in physical units."""

from __future__ import annotations

import datetime as dt
import math
import warnings

import erfa
import numpy as np
import pymap3d
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import quatdyn.frames as fr

MAS = math.pi / 648_000.0 / 1000.0


def test_geodesy_matches_pymap3d_and_round_trips_exactly():
    rng = np.random.default_rng(1)
    lat = np.concatenate([[90, -90, 0, 0, 45], rng.uniform(-90, 90, 500)])
    lon = np.concatenate([[0, 10, 0, 180, -45], rng.uniform(-180, 180, 500)])
    h = np.concatenate([[0, -1000, 1e7, -1000, 0], rng.uniform(-1000, 1e7, 500)])
    x = fr.geodetic_to_ecef(lat, lon, h)
    ref = np.stack(pymap3d.geodetic2ecef(lat, lon, h), axis=-1)
    assert np.max(np.abs(x - ref)) < 1e-6  # m
    back = fr.ecef_to_geodetic(x)
    assert np.max(np.abs(back[:, 0] - lat)) < 1e-12  # deg
    assert np.max(np.abs(back[:, 2] - h)) < 1e-6  # m
    ok = np.abs(lat) < 89.9999
    dlon = (back[ok, 1] - lon[ok] + 180) % 360 - 180
    assert np.max(np.abs(dlon)) < 1e-11
    # pymap3d's inverse agrees where it is accurate (low altitude)
    low = h < 1e5
    ref_inv = np.stack(pymap3d.ecef2geodetic(x[low, 0], x[low, 1], x[low, 2]), axis=-1)
    assert np.max(np.abs(ref_inv[:, 0] - lat[low])) < 1e-9 and np.max(np.abs(ref_inv[:, 2] - h[low])) < 1e-3
    # vectorized over leading dimensions
    grid = fr.geodetic_to_ecef(np.zeros((2, 3)), np.zeros((2, 3)), 0.0)
    assert grid.shape == (2, 3, 3) and fr.ecef_to_geodetic(grid).shape == (2, 3, 3)


def test_local_frames_and_aer_match_pymap3d():
    rng = np.random.default_rng(2)
    lat0, lon0, h0 = 34.0, -117.5, 400.0
    lat = lat0 + rng.uniform(-2, 2, 200)
    lon = lon0 + rng.uniform(-2, 2, 200)
    h = rng.uniform(0, 3e5, 200)
    x = fr.geodetic_to_ecef(lat, lon, h)
    enu = fr.ecef_to_enu(x, lat0, lon0, h0)
    assert np.max(np.abs(enu - np.stack(pymap3d.ecef2enu(*x.T, lat0, lon0, h0), -1))) < 1e-6
    ned = fr.ecef_to_ned(x, lat0, lon0, h0)
    assert np.max(np.abs(ned - np.stack(pymap3d.ecef2ned(*x.T, lat0, lon0, h0), -1))) < 1e-6
    aer = fr.ecef_to_aer(x, lat0, lon0, h0)
    ref = np.stack(pymap3d.ecef2aer(*x.T, lat0, lon0, h0), -1)
    assert np.max(np.abs(aer[:, :2] - ref[:, :2])) < 1e-9 and np.max(np.abs(aer[:, 2] - ref[:, 2])) < 1e-6
    assert np.max(np.abs(fr.aer_to_ecef(aer, lat0, lon0, h0) - x)) < 1e-6
    assert np.max(np.abs(fr.ned_to_ecef(ned, lat0, lon0, h0) - x)) < 1e-6


def _erfa_dates(n, seed):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        when = dt.datetime(2000, 1, 1) + dt.timedelta(seconds=float(rng.uniform(0, 30 * 365.25 * 86400)))
        out.append((when, float(rng.uniform(-0.9, 0.9))))
    return out


def test_time_scales_and_earth_orientation_match_erfa():
    worst = 0.0
    for when, dut1 in _erfa_dates(25, 3):
        e = fr.Epoch.from_utc(when, ut1_minus_utc=dut1)
        u1, u2 = erfa.dtf2d("UTC", when.year, when.month, when.day, when.hour, when.minute,
                            when.second + when.microsecond * 1e-6)
        t1, t2 = erfa.taitt(*erfa.utctai(u1, u2))
        b1, b2 = erfa.utcut1(u1, u2, dut1)
        assert abs(((e.tt1 - t1) + (e.tt2 - t2)) * 86400) < 1e-5  # s
        assert abs(((e.ut1_1 - b1) + (e.ut1_2 - b2)) * 86400) < 1e-5
        d = (fr.earth_rotation_angle(e) - erfa.era00(b1, b2) + math.pi) % (2 * math.pi) - math.pi
        assert abs(d) < 1e-9  # rad (1e-5 s of time ≈ 7e-10 rad)
        d = (fr.gmst(e) - erfa.gmst06(b1, b2, t1, t2) + math.pi) % (2 * math.pi) - math.pi
        assert abs(d) < 1e-9
        c = fr.gcrs_to_itrs_matrix(e, polar_motion=(0.1, 0.3))
        ref = erfa.c2t06a(t1, t2, b1, b2, 0.1 * 1000 * MAS, 0.3 * 1000 * MAS)
        ang = np.linalg.norm(erfa.rm2v(c @ ref.T))
        worst = max(worst, ang / MAS)
    assert worst < 1.0, f"{worst} mas"


def test_vectorized_epochs_quaternion_and_velocity():
    times = np.array(["2020-01-01T00:00:00", "2025-06-30T18:30:00"], dtype="datetime64[ns]")
    e = fr.Epoch.from_utc(times, ut1_minus_utc=[-0.177, 0.05])
    assert e.shape == (2,)
    r_itrs = fr.geodetic_to_ecef(0.0, 0.0, 0.0)
    r_gcrs, v_gcrs = fr.itrs_to_gcrs(np.broadcast_to(r_itrs, (2, 3)), e, v=np.zeros((2, 3)))
    speed = np.linalg.norm(v_gcrs, axis=1)
    assert np.allclose(speed, 7.292115146706979e-5 * 6378137.0, rtol=1e-9)  # ω·a at the equator
    r_back, v_back = fr.gcrs_to_itrs(r_gcrs, e, v=v_gcrs)
    assert np.max(np.abs(r_back - r_itrs)) < 1e-8 and np.max(np.abs(v_back)) < 1e-9
    q = fr.q_itrs_gcrs(fr.Epoch.from_utc("2020-01-01T00:00:00", ut1_minus_utc=-0.177))
    c = fr.gcrs_to_itrs_matrix(fr.Epoch.from_utc("2020-01-01T00:00:00", ut1_minus_utc=-0.177))
    assert np.allclose(q.rotate([0.3, -0.4, 0.5]), c @ [0.3, -0.4, 0.5], atol=1e-15)
    with pytest.warns(UserWarning, match="UT1 - UTC not given"):
        fr.Epoch.from_utc("2024-01-01T00:00:00")
    with pytest.raises(ValueError, match="before 1972"):
        fr.Epoch.from_utc("1960-01-01T00:00:00", ut1_minus_utc=0.0)


def test_launch_frame_and_radar_face():
    t = (math.pi / 2) / fr.OMEGA_EARTH
    r, v = fr.launch_to_ecef(t, [1.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    assert np.allclose(r, [0, -1, 0], atol=1e-12) and np.allclose(v, [-fr.OMEGA_EARTH, 0, 0], atol=1e-18)
    rl, vl = fr.ecef_to_launch(t, r, v)
    assert np.allclose(rl, [1, 0, 0], atol=1e-12) and np.allclose(vl, 0, atol=1e-18)
    face = fr.RadarFace(azimuth=30.0, tilt=20.0, site=(34.0, -117.5, 400.0))
    # the radar axis Z points at the boresight azimuth/elevation
    z_enu = face.q_enu_radar.rotate([0.0, 0.0, 1.0])
    az, el, _ = fr.enu_to_aer(z_enu)
    assert az == pytest.approx(30.0, abs=1e-12) and el == pytest.approx(20.0, abs=1e-12)
    x_enu = face.q_enu_radar.rotate([1.0, 0.0, 0.0])
    left = np.cross([0.0, 0.0, 1.0], z_enu)  # up × forward points left
    assert abs(x_enu[2]) < 1e-15 and np.dot(left, x_enu) > 0.9  # X horizontal, to the left looking out
    r = np.array([[20e3, 60e3, 15e3], [-5e3, 80e3, 30e3]])
    v = np.array([[-300.0, -2000.0, 150.0], [10.0, -1500.0, -400.0]])
    m = face.measure(r, v)
    assert m.shape == (2, 6) and np.all(m[:, 1] ** 2 + m[:, 2] ** 2 <= 1)
    assert np.allclose(m[:, 0], np.linalg.norm(r, axis=1))
    assert np.allclose(m[:, 3], np.einsum("ij,ij->i", r, v) / np.linalg.norm(r, axis=1))
    r2, v2 = face.unmeasure(m)
    assert np.max(np.abs(r2 - r)) < 1e-8 and np.max(np.abs(v2 - v)) < 1e-9
    xyz = fr.enu_to_ecef(r, 34.0, -117.5, 400.0)
    assert np.allclose(face.measure_ecef(xyz)[:, :3], m[:, :3], atol=1e-9)
    v_ecef = fr.enu_to_ecef(r + v, 34.0, -117.5, 400.0) - xyz  # a velocity only rotates between the frames
    assert np.allclose(face.measure_ecef(xyz, v_ecef), m, rtol=1e-9, atol=1e-9)
    with pytest.raises(ValueError, match="u"):
        face.unmeasure([1e4, 0.9, 0.9, 0, 0, 0])


def test_orbital_elements_vallado_and_kepler():
    mu_km = 398600.4418
    # Vallado Example 2-5 (rv2coe), inputs rounded in the book to 1 m and 1 mm/s
    el = fr.state_to_elements([6524.834, 6862.875, 6448.296], [4.901327, 5.533756, -1.976341], mu=mu_km, deg=True)
    assert el.p == pytest.approx(11067.790, abs=1e-2) and el.a == pytest.approx(36127.343, abs=5e-2)
    assert el.e == pytest.approx(0.832853, abs=1e-6) and el.i == pytest.approx(87.870, abs=1e-3)
    assert el.raan == pytest.approx(227.898, abs=1e-3) and el.argp == pytest.approx(53.38, abs=1e-2)
    assert el.nu == pytest.approx(92.335, abs=1e-3)
    # Vallado Example 2-6 (coe2rv)
    e = 0.83285
    r, v = fr.elements_to_state(11067.790 / (1 - e * e), e, 87.87, 227.89, 53.38, 92.335, mu=mu_km, deg=True)
    assert np.allclose(r, [6525.368, 6861.532, 6449.119], atol=2e-3)
    assert np.allclose(v, [4.902279, 5.533140, -1.975710], atol=2e-6)
    # circular equatorial fallback is flagged and still round-trips
    r, v = fr.elements_to_state(7.0e6, 0.0, 0.0, 0.0, 0.0, 1.0)
    c = fr.state_to_elements(r, v)
    assert c.circular and c.equatorial and c.nu == pytest.approx(1.0, abs=1e-12)
    big_e = fr.solve_kepler([0.5, 3.0, -2.0], [0.999, 0.2, 3.0])
    assert np.allclose(big_e[:2] - np.array([0.999, 0.2]) * np.sin(big_e[:2]), [0.5, 3.0], atol=1e-13)
    assert 3.0 * math.sinh(big_e[2]) - big_e[2] == pytest.approx(-2.0, abs=1e-12)
    with pytest.raises(ValueError, match="rectilinear"):
        fr.state_to_elements([7e6, 0, 0], [1e3, 0, 0])


def test_gravity_models():
    g = fr.gravity_ecef([[6378137.0, 0, 0], [0, 0, 6356752.314]], "j2")
    # equator: μ/a²(1 + 1.5 J2) ≈ 9.814 m/s²; pole: μ/b²(1 − 3 J2 (a/b)²) ≈ 9.832 m/s² (gravitation, no rotation)
    assert -g[0, 0] == pytest.approx(3.986004418e14 / 6378137.0**2 * (1 + 1.5 * 1.0826266835531513e-3), rel=1e-12)
    assert 9.82 < -g[1, 2] < 9.84
    # in GCRS the field is the ITRS field rotated: same magnitude, and the point mass is exactly radial
    e = fr.Epoch.from_utc("2022-06-01T00:00:00", ut1_minus_utc=-0.1)
    r = np.array([4.0e6, -3.0e6, 5.0e6])
    g_i = fr.gravity_gcrs(r, e, "j4")
    r_t = fr.gcrs_to_itrs(r, e)
    assert np.linalg.norm(g_i) == pytest.approx(np.linalg.norm(fr.gravity_ecef(r_t, "j4")), rel=1e-14)
    assert np.allclose(fr.gravity_gcrs(r, e, "point"), -3.986004418e14 * r / np.linalg.norm(r) ** 3, rtol=1e-13)
    assert e.jd_tt == pytest.approx(2459731.5 + (37 + 32.184) / 86400, abs=1e-9)
    with pytest.raises(ValueError, match="unknown gravity model"):
        fr.gravity_ecef([7e6, 0, 0], "j9")


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: fr.geodetic_to_ecef(100.0, 0.0, 0.0), "latitude"),
        (lambda: fr.geodetic_to_ecef(np.nan, 0.0, 0.0), "NaN"),
        (lambda: fr.ecef_to_geodetic([1.0, 2.0]), "shape"),
        (lambda: fr.ecef_to_geodetic([[7e6, 0, 0], [100.0, 0, 0]]), "item 1"),
        (lambda: fr.RadarFace(0.0, 95.0), "tilt"),
        (lambda: fr.elements_to_state(7e6, 1.0, 0, 0, 0, 0), "parabolic"),
        (lambda: fr.Epoch.from_utc("2020-01-01", ut1_minus_utc=1.5), "below 1 s"),
    ],
)
def test_bad_input_is_a_clear_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@settings(max_examples=80, deadline=None)
@given(st.floats(-90, 90), st.floats(-180, 180), st.floats(-1000, 1e7))
def test_geodetic_round_trip_property(lat, lon, h):
    back = fr.ecef_to_geodetic(fr.geodetic_to_ecef(lat, lon, h))
    assert abs(back[0] - lat) < 1e-12 and abs(back[2] - h) < 1e-6
    if abs(lat) < 89.9999:
        assert abs((back[1] - lon + 180) % 360 - 180) < 1e-11


def test_no_warning_when_offsets_are_given():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fr.Epoch.from_utc(dt.datetime(2021, 5, 1, 3, 4, 5), ut1_minus_utc=-0.2)
