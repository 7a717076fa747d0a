"""quatdyn.sensors against independent computations: pymap3d's line-of-sight intersection (lookAtSpheroid, a
different algebra) and look angles (ecef2aer), a bisection on pymap3d's geodetic height along the ray, and the
tangency of the limb checked with the ellipsoid's normal. Tolerances in m and rad."""

from __future__ import annotations

import doctest

import numpy as np
import pymap3d
import pytest
from pymap3d.los import lookAtSpheroid
from scipy.spatial.transform import Rotation as SR

import quatdyn.sensors as sensors
from quatdyn import InputError

A, B = sensors.WGS84


def test_docstring_examples_run() -> None:
    assert doctest.testmod(sensors).failed == 0


def enu_basis(lat: float, lon: float) -> np.ndarray:
    """Columns east, north, up at a geodetic site (deg), from pymap3d's enu2uvw."""
    return np.column_stack([pymap3d.enu2uvw(*e, lat, lon) for e in np.eye(3)])


def test_intersection_matches_pymap3d_look_at_spheroid() -> None:
    rng = np.random.default_rng(19)
    n_hit = 0
    for _ in range(300):
        lat, lon, h = rng.uniform(-89, 89), rng.uniform(-180, 180), rng.uniform(1e3, 2e6)
        az, tilt = rng.uniform(0, 360), rng.uniform(0, 80)
        want_lat, want_lon, want_range = lookAtSpheroid(lat, lon, h, az, tilt)
        o = np.array(pymap3d.geodetic2ecef(lat, lon, h))
        # the line of sight in ENU: tilt from nadir, azimuth clockwise from north
        t, a = np.radians(tilt), np.radians(az)
        d = enu_basis(lat, lon) @ np.array([np.sin(t) * np.sin(a), np.sin(t) * np.cos(a), -np.cos(t)])
        hit = sensors.intersect(o, d)
        if np.isnan(want_range):
            assert np.isnan(hit.range)
            continue
        n_hit += 1
        assert hit.range == pytest.approx(want_range, abs=1e-6 * max(1.0, want_range / 1e6))
        assert hit.latitude == pytest.approx(want_lat, abs=1e-9)
        assert (hit.longitude - want_lon + 180) % 360 - 180 == pytest.approx(0, abs=1e-9)
    assert n_hit > 200


def test_intersection_by_bisection_on_the_geodetic_height() -> None:
    # a third method: where pymap3d's geodetic height along the ray crosses zero
    rng = np.random.default_rng(5)
    for _ in range(50):
        o = np.array(pymap3d.geodetic2ecef(rng.uniform(-80, 80), rng.uniform(-180, 180), rng.uniform(1e4, 1e6)))
        d = -o / np.linalg.norm(o) + 0.2 * rng.normal(size=3)
        d /= np.linalg.norm(d)
        hit = sensors.intersect(o, d)
        lo, hi = 0.0, float(hit.range) * 1.01
        assert pymap3d.ecef2geodetic(*(o + hi * d))[2] < 0
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            if pymap3d.ecef2geodetic(*(o + mid * d))[2] > 0:
                lo = mid
            else:
                hi = mid
        assert float(hit.range) == pytest.approx(lo, abs=1e-6)
        # incidence: the angle between −d and the geodetic vertical (pymap3d's up)
        lat, lon, _ = pymap3d.ecef2geodetic(*hit.point_ecef)
        up = enu_basis(lat, lon)[:, 2]
        assert float(hit.incidence) == pytest.approx(np.arccos(-d @ up), abs=1e-12)


def test_look_angles_match_pymap3d_aer() -> None:
    # a sensor whose axes are the local east, north, up: clock = 90° − azimuth, off-boresight = 90° − elevation
    rng = np.random.default_rng(8)
    lat, lon, h = 35.0, -106.6, 1600.0
    r = np.array(pymap3d.geodetic2ecef(lat, lon, h))
    q_eb = SR.from_matrix(enu_basis(lat, lon)).as_quat(scalar_first=True)
    s = sensors.Sensor(half_angle=90.0)
    targets = np.array([pymap3d.geodetic2ecef(lat + rng.uniform(-2, 2), lon + rng.uniform(-2, 2), rng.uniform(0, 3e5))
                        for _ in range(200)])
    los_b = SR.from_quat(q_eb, scalar_first=True).apply(targets - r, inverse=True)
    look = s.look(los_b)
    az, el, _ = pymap3d.ecef2aer(*targets.T, lat, lon, h)
    np.testing.assert_allclose(look.off_boresight, 90 - el, atol=1e-9)
    np.testing.assert_allclose((90 - look.clock - az + 180) % 360 - 180, 0, atol=1e-9)
    np.testing.assert_array_equal(look.in_view, el >= 0)


def test_limb_points_lie_on_the_ellipsoid_and_graze_it() -> None:
    o = np.array(pymap3d.geodetic2ecef(40.0, 10.0, 8e5))
    pts = sensors.limb(o, n=90)
    h = np.array([pymap3d.ecef2geodetic(*p)[2] for p in pts])
    np.testing.assert_allclose(h, 0.0, atol=1e-6)
    normal = pts / np.array([A**2, A**2, B**2])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    los = (pts - o) / np.linalg.norm(pts - o, axis=1, keepdims=True)
    np.testing.assert_allclose(np.sum(normal * los, axis=1), 0.0, atol=1e-12)
    # on a sphere the limb is a circle at angle asin(R/|r|) from nadir
    r = 7.0e6 * np.array([0.3, -0.4, np.sqrt(0.75)])
    pts = sensors.limb(r, n=12, earth=6.371e6)
    ang = np.degrees(np.arccos(np.sum(-r * (pts - r), axis=1) / (np.linalg.norm(r) * np.linalg.norm(pts - r, axis=1))))
    np.testing.assert_allclose(ang, np.degrees(np.arcsin(6.371e6 / 7.0e6)), atol=1e-9)


def test_fields_of_view_and_occultation() -> None:
    cone = sensors.Sensor.along([1.0, 0.0, 0.0], half_angle=5.0)
    np.testing.assert_allclose(cone.boresight_b, [1.0, 0.0, 0.0], atol=1e-15)
    v = [[1.0, np.tan(np.radians(4.999)), 0.0], [1.0, np.tan(np.radians(5.001)), 0.0]]
    assert cone.in_view(v).tolist() == [True, False]
    rect = sensors.Sensor(half_x=10.0, half_y=5.0)
    dirs = [[np.tan(np.radians(9.9)), np.tan(np.radians(4.9)), 1.0], [np.tan(np.radians(9.9)), np.tan(np.radians(5.1)), 1.0],
            [np.tan(np.radians(10.1)), 0.0, 1.0], [0.0, 0.0, -1.0]]
    assert rect.in_view(dirs).tolist() == [True, False, False, False]
    # a point on the far side of the Earth is in the field of view but hidden
    r = np.array([7.0e6, 0.0, 0.0])
    q_eb = SR.align_vectors([[-1.0, 0.0, 0.0]], [[0.0, 0.0, 1.0]])[0].as_quat(scalar_first=True)  # boresight down
    wide = sensors.Sensor(half_angle=60.0)
    near, far = [6.378137e6, 0.0, 0.0], [-6.378137e6, 0.0, 0.0]
    assert wide.sees(np.array([near, far]), r, q_eb).tolist() == [True, False]
    hit = wide.boresight_intercept(r, q_eb)
    assert float(hit.range) == pytest.approx(7.0e6 - A, abs=1e-6)
    assert float(hit.latitude) == pytest.approx(0.0, abs=1e-12)


def test_sensor_bad_input() -> None:
    with pytest.raises(InputError, match="half_angle"):
        sensors.Sensor()
    with pytest.raises(InputError, match="field of view"):
        sensors.Sensor(half_angle=0.0)
    with pytest.raises(InputError, match="field of view"):
        sensors.Sensor(half_x=95.0, half_y=5.0)
    with pytest.raises(InputError, match="inside"):
        sensors.intersect([1e6, 0, 0], [1.0, 0, 0])
    with pytest.raises(InputError, match="zero length"):
        sensors.intersect([7e6, 0, 0], [0.0, 0, 0])
    with pytest.raises(InputError, match="outside"):
        sensors.limb([1e6, 0.0, 0.0])
    with pytest.raises(InputError, match="earth"):
        sensors.intersect([7e6, 0, 0], [-1.0, 0, 0], earth="mars")


def test_dipole_field_is_minus_the_gradient_of_the_igrf_degree_one_potential() -> None:
    # V = a Σ (a/r)² [g₁⁰ cos θ + (g₁¹ cos φ + h₁¹ sin φ) sin θ] in spherical coordinates (IGRF's own form),
    # differentiated numerically: an independent route to B = −∇V
    a = 6371.2e3
    g10, g11, h11 = (c * 1e-9 for c in sensors.IGRF13_DIPOLE_2020)

    def potential(x: np.ndarray) -> float:
        r = np.linalg.norm(x)
        th, ph = np.arccos(x[2] / r), np.arctan2(x[1], x[0])
        return a * (a / r) ** 2 * (g10 * np.cos(th) + (g11 * np.cos(ph) + h11 * np.sin(ph)) * np.sin(th))

    rng = np.random.default_rng(3)
    for _ in range(20):
        x = rng.normal(size=3)
        x *= rng.uniform(6.4e6, 4.2e7) / np.linalg.norm(x)
        h = 1.0
        grad = np.array([(potential(x + h * e) - potential(x - h * e)) / (2 * h) for e in np.eye(3)])
        np.testing.assert_allclose(sensors.dipole_field(x), -grad, rtol=1e-7, atol=1e-15)
    # on the dipole's equator at r = a the magnitude is |g|; at its poles twice that
    m = np.array([g11, h11, g10])
    pole = -m / np.linalg.norm(m)
    eq = np.cross(pole, [1.0, 0.0, 0.0])
    eq /= np.linalg.norm(eq)
    assert np.linalg.norm(sensors.dipole_field(a * eq)) == pytest.approx(np.linalg.norm(m), rel=1e-12)
    assert np.linalg.norm(sensors.dipole_field(a * pole)) == pytest.approx(2 * np.linalg.norm(m), rel=1e-12)
    with pytest.raises(InputError, match="geocentre"):
        sensors.dipole_field([0.0, 0.0, 0.0])
