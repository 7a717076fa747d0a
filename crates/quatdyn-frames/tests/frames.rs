//! Frames against independent libraries (tools/gen_frames_reference.py: pymap3d 3.2, pyerfa 2.0) and published
//! examples (Vallado 4th ed.), with tolerances in physical units.

use std::f64::consts::PI;

use quatdyn_frames::earth::{
    aer_to_enu, ecef_to_geodetic, enu_to_aer, geodetic_to_ecef, q_ecef_ned, RadarFace, RadarMeasurement, Site,
};
use quatdyn_frames::eci::*;
use quatdyn_frames::gravity::{rotating_frame_acceleration, ZonalGravity};
use quatdyn_frames::orbit::*;
use quatdyn_frames::time::*;
use quatdyn_frames::FrameError;
use quatdyn_rot::vector::{mat_vec, Mat3};
use serde_json::Value;

const MAS: f64 = PI / 648_000.0 / 1000.0;

fn reference() -> Value {
    serde_json::from_str(include_str!("data/reference.json")).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn v3(v: &Value) -> [f64; 3] {
    [f(&v[0]), f(&v[1]), f(&v[2])]
}

fn m3(v: &Value) -> Mat3<f64> {
    quatdyn_rot::Mat3([v3(&v[0]), v3(&v[1]), v3(&v[2])])
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Largest rotation angle between two rotation matrices (rad): |vec(axial(AᵀB))| to first order.
fn mat_angle(a: &Mat3<f64>, b: &Mat3<f64>) -> f64 {
    let qa = quatdyn_rot::UnitQuaternion::from_matrix_unchecked(a).renormalized();
    let qb = quatdyn_rot::UnitQuaternion::from_matrix_unchecked(b).renormalized();
    qa.angle_to(&qb)
}

#[test]
fn geodesy_matches_pymap3d() {
    let r = reference();
    for row in r["geodetic_to_ecef"].as_array().unwrap() {
        let (lat, lon, h) = (f(&row["lat"]).to_radians(), f(&row["lon"]).to_radians(), f(&row["h"]));
        let x = geodetic_to_ecef(lat, lon, h).unwrap();
        assert!(dist(&x, &v3(&row["ecef"])) < 1e-6, "{row}");
        // exact inverse of pymap3d's forward transform: 2e-15 rad in latitude, ~1e-8 m in height
        let g = ecef_to_geodetic(&v3(&row["ecef"])).unwrap();
        assert!((g[0] - lat).abs() < 2e-15, "{row}: {:e} rad", g[0] - lat);
        assert!((g[2] - h).abs() < 2e-8 * (1.0 + h.abs() / 1e6), "{row}: {:e} m", g[2] - h);
        if lat.abs() < PI / 2.0 - 1e-9 {
            let dl = (g[1] - lon + PI).rem_euclid(2.0 * PI) - PI;
            assert!(dl.abs() < 1e-15, "{row}");
        }
    }
    // pymap3d's own inverse (an iteration) against ours (closed form), on points made from known geodetic
    // coordinates: ours must match the truth, and pymap3d to within its own recorded error (≤ 1e-11° below 100 km,
    // up to 6e-7° at 2000 km; heights to 3e-9 m)
    let (mut n, mut worst_lat, mut worst_h) = (0, 0.0f64, 0.0f64);
    for row in r["ecef_to_geodetic"].as_array().unwrap() {
        let g = ecef_to_geodetic(&v3(&row["ecef"])).unwrap();
        let (truth, own) = (v3(&row["truth"]), v3(&row["pymap3d_error"]));
        assert!((g[0].to_degrees() - truth[0]).abs() < 1e-12 && (g[2] - truth[2]).abs() < 1e-8, "{row}");
        let dlat = (g[0].to_degrees() - f(&row["lat"])).abs();
        let dlon = ((g[1].to_degrees() - f(&row["lon"]) + 180.0).rem_euclid(360.0) - 180.0).abs();
        let dh = (g[2] - f(&row["h"])).abs();
        assert!(dlat < 1e-12 + 1.01 * own[0], "{row}: latitude {dlat:e}°");
        assert!(dlon < 1e-12 + 1.01 * own[1] && dh < 1e-8 + 1.01 * own[2], "{row}: {dlon:e}°, {dh:e} m");
        if truth[2] <= 1e5 {
            worst_lat = worst_lat.max(dlat);
            worst_h = worst_h.max(dh);
        }
        n += 1;
    }
    println!("ecef_to_geodetic vs pymap3d on {n} rows: below 100 km {worst_lat:.1e}° and {worst_h:.1e} m");
    assert_eq!(n, 40);
    assert!(worst_lat < 1e-10 && worst_h < 1e-7, "{worst_lat:e}°, {worst_h:e} m");
    // poles, equator and the geocentre region
    let north = ecef_to_geodetic(&[0.0, 0.0, 6_356_752.314_245_179]).unwrap();
    assert!((north[0] - PI / 2.0).abs() < 1e-15 && north[2].abs() < 1e-8);
    assert!(matches!(ecef_to_geodetic(&[1000.0, 0.0, 0.0]), Err(FrameError::OutOfRange(_))));
    assert!(geodetic_to_ecef(1.6, 0.0, 0.0).is_err());
}

#[test]
fn local_frames_match_pymap3d() {
    let r = reference();
    for row in r["local"].as_array().unwrap() {
        let s = v3(&row["site"]);
        let site = Site::new(s[0].to_radians(), s[1].to_radians(), s[2]).unwrap();
        let x = v3(&row["ecef"]);
        let enu = site.ecef_to_enu(&x);
        assert!(dist(&enu, &v3(&row["enu"])) < 1e-6, "{row}");
        assert!(dist(&site.enu_to_ecef(&enu), &x) < 1e-6);
        let ned = q_ecef_ned(s[0].to_radians(), s[1].to_radians()).transform_frame([
            x[0] - site.origin_ecef[0],
            x[1] - site.origin_ecef[1],
            x[2] - site.origin_ecef[2],
        ]);
        assert!(dist(&ned, &v3(&row["ned"])) < 1e-6);
        let aer = enu_to_aer(&enu);
        let want = v3(&row["aer"]);
        assert!((aer[0].to_degrees() - want[0]).abs() < 1e-9 && (aer[1].to_degrees() - want[1]).abs() < 1e-9);
        assert!((aer[2] - want[2]).abs() < 1e-6);
        assert!(dist(&aer_to_enu(&aer), &enu) < 1e-6);
    }
}

#[test]
fn time_scales_era_gmst_and_nutation_match_erfa() {
    let r = reference();
    let (mut worst_b, mut worst_a) = (0.0f64, 0.0f64);
    for row in r["earth_orientation"].as_array().unwrap() {
        let u = &row["utc"];
        let off = TimeOffsets { ut1_minus_utc: Some(f(&row["dut1"])), tai_minus_utc: None };
        let e = Epoch::from_utc(
            u[0].as_i64().unwrap() as i32,
            u[1].as_u64().unwrap() as u32,
            u[2].as_u64().unwrap() as u32,
            u[3].as_u64().unwrap() as u32,
            u[4].as_u64().unwrap() as u32,
            f(&u[5]),
            off,
        )
        .unwrap();
        assert_eq!(
            tai_minus_utc(u[0].as_i64().unwrap() as i32, u[1].as_u64().unwrap() as u32).unwrap(),
            f(&row["dat"])
        );
        let tt_ref = f(&row["tt"][0]) + f(&row["tt"][1]);
        assert!(
            ((e.tt.0 + e.tt.1) - tt_ref).abs() * 86400.0 < 2e-5,
            "TT differs by {} s",
            ((e.tt.0 + e.tt.1) - tt_ref) * 86400.0
        );
        // the remaining checks use erfa's own two-part dates, so they test the models, not the date arithmetic
        let e = Epoch {
            tt: (f(&row["tt"][0]), f(&row["tt"][1])),
            ut1: (f(&row["ut1"][0]), f(&row["ut1"][1])),
            ut1_assumed: false,
        };
        let t = e.tt_centuries();
        let wrap = |a: f64| (a + PI).rem_euclid(2.0 * PI) - PI;
        assert!(wrap(earth_rotation_angle(&e) - f(&row["era"])).abs() < 1e-12);
        assert!(wrap(gmst(&e) - f(&row["gmst"])).abs() < 1e-12);
        let (dpsi, deps) = nutation_2000b(t);
        assert!((dpsi - f(&row["nut00b"][0])).abs() < 1e-15 && (deps - f(&row["nut00b"][1])).abs() < 1e-15);
        let fw = precession_fw2006(t);
        for k in 0..4 {
            assert!((fw[k] - f(&row["pfw06"][k])).abs() < 1e-15, "pfw06[{k}]");
        }
        let c = gcrs_to_itrs_matrix(&e, None);
        let cp =
            gcrs_to_itrs_matrix(&e, Some((f(&row["xp_arcsec"]) * 1000.0 * MAS, f(&row["yp_arcsec"]) * 1000.0 * MAS)));
        // against the same model built from erfa's pieces: only the truncated equation of the equinoxes differs
        assert!(mat_angle(&c, &m3(&row["c2t_2000b_nopm"])) < 0.04 * MAS);
        assert!(mat_angle(&cp, &m3(&row["c2t_2000b_pm"])) < 0.04 * MAS);
        // against the full IAU 2006/2000A transformation: the goal, < 1 mas
        assert!(
            mat_angle(&c, &m3(&row["c2t06a_nopm"])) < 1.0 * MAS,
            "{} mas",
            mat_angle(&c, &m3(&row["c2t06a_nopm"])) / MAS
        );
        assert!(mat_angle(&cp, &m3(&row["c2t06a_pm"])) < 1.0 * MAS);
        worst_b = worst_b.max(mat_angle(&cp, &m3(&row["c2t_2000b_pm"])) / MAS);
        worst_a = worst_a.max(mat_angle(&cp, &m3(&row["c2t06a_pm"])) / MAS);
        let q = q_itrs_gcrs(&e, None);
        let v = [0.3, -0.5, 0.8];
        assert!(dist(&q.rotate_vector(v), &mat_vec(&c, &v)) < 1e-15);
    }
    println!("GCRS→ITRS vs erfa: {worst_b:.4} mas (same 2000B model), {worst_a:.3} mas (IAU 2006/2000A c2t06a)");
    // at the measured level (0.0217 and 0.696 mas): the differences are model truncations on fixed dates, not
    // noise, so a small margin is the one that catches a changed term
    assert!(worst_b < 0.03 && worst_a < 0.75, "{worst_b} mas, {worst_a} mas (measured 0.0217, 0.696)");
}

#[test]
fn velocity_transforms_include_earth_rotation() {
    // a point fixed on the equator in ITRS moves at ω·a in GCRS
    let e = Epoch::from_utc(2024, 3, 20, 12, 0, 0.0, TimeOffsets { ut1_minus_utc: Some(-0.01), tai_minus_utc: None })
        .unwrap();
    let c = gcrs_to_itrs_matrix(&e, None);
    let (r, v) = itrs_to_gcrs_state(&c, &[WGS84_A_TEST, 0.0, 0.0], &[0.0; 3]);
    let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    assert!((speed - OMEGA_EARTH_ERA * WGS84_A_TEST).abs() < 1e-9);
    let (rt, vt) = gcrs_to_itrs_state(&c, &r, &v);
    assert!(dist(&rt, &[WGS84_A_TEST, 0.0, 0.0]) < 1e-8 && dist(&vt, &[0.0; 3]) < 1e-12);
    // launch frame: after a quarter sidereal turn, ECEF x̂ of t0 lies along −ŷ of ECEF
    let t = (PI / 2.0) / OMEGA_EARTH_WGS84;
    let (re, ve) = launch_to_ecef_state(t, &[1.0, 0.0, 0.0], &[0.0; 3]);
    // a point fixed in inertial space drifts westward in ECEF: at −ŷ that is −x̂, speed ω·r
    assert!(dist(&re, &[0.0, -1.0, 0.0]) < 1e-12 && dist(&ve, &[-OMEGA_EARTH_WGS84, 0.0, 0.0]) < 1e-16);
    let (rl, vl) = ecef_to_launch_state(t, &re, &ve);
    assert!(dist(&rl, &[1.0, 0.0, 0.0]) < 1e-12 && dist(&vl, &[0.0; 3]) < 1e-16);
    assert!(dist(&q_ecef_launch(t).rotate_vector([1.0, 0.0, 0.0]), &re) < 1e-12);
}

const WGS84_A_TEST: f64 = 6_378_137.0;

#[test]
fn dates_and_leap_seconds() {
    assert_eq!(calendar_to_mjd(2000, 1, 1).unwrap(), 51544); // J2000 is MJD 51544.5 (12h TT)
    assert_eq!(calendar_to_mjd(1858, 11, 17).unwrap(), 0);
    assert_eq!(tai_minus_utc(2016, 12).unwrap(), 36.0);
    assert_eq!(tai_minus_utc(2017, 1).unwrap(), 37.0);
    assert!(tai_minus_utc(1970, 1).is_err());
    assert!(calendar_to_mjd(2023, 2, 29).is_err());
    assert!(calendar_to_mjd(2024, 2, 29).is_ok());
    let e = Epoch::from_utc(2000, 1, 1, 11, 58, 55.816, TimeOffsets::default()).unwrap();
    assert!(e.ut1_assumed);
    assert!((e.tt_centuries()).abs() * 36525.0 * 86400.0 < 1e-6); // 11:58:55.816 UTC is J2000.0 TT
}

#[test]
fn radar_face_frame_round_trips_and_has_the_seed_axes() {
    // boresight north, level: X points west (left looking out), Y up, Z north
    let face = RadarFace::new(0.0, 0.0).unwrap();
    let x = face.q_enu_radar.rotate_vector([1.0, 0.0, 0.0]);
    assert!(dist(&x, &[-1.0, 0.0, 0.0]) < 1e-15);
    let face = RadarFace::new(30f64.to_radians(), 20f64.to_radians()).unwrap();
    let z = face.q_enu_radar.rotate_vector([0.0, 0.0, 1.0]);
    let aer = enu_to_aer(&z);
    assert!((aer[0] - 30f64.to_radians()).abs() < 1e-15 && (aer[1] - 20f64.to_radians()).abs() < 1e-15);
    let r = [20_000.0, 60_000.0, 15_000.0];
    let v = [-300.0, -2000.0, 150.0];
    let m = face.measure(&r, &v).unwrap();
    assert!(m.u_left * m.u_left + m.u_up * m.u_up <= 1.0);
    let (r2, v2) = face.unmeasure(&m).unwrap();
    assert!(dist(&r, &r2) < 1e-9 && dist(&v, &v2) < 1e-9);
    // range rate and direction-cosine rates against finite differences of the geometry
    let h = 1e-3;
    let ahead = face.measure(&[r[0] + h * v[0], r[1] + h * v[1], r[2] + h * v[2]], &v).unwrap();
    let back = face.measure(&[r[0] - h * v[0], r[1] - h * v[1], r[2] - h * v[2]], &v).unwrap();
    assert!(((ahead.range - back.range) / (2.0 * h) - m.range_rate).abs() < 1e-6);
    assert!(((ahead.u_left - back.u_left) / (2.0 * h) - m.u_left_rate).abs() < 1e-10);
    assert!(((ahead.u_up - back.u_up) / (2.0 * h) - m.u_up_rate).abs() < 1e-10);
    let bad = RadarMeasurement { u_left: 0.9, u_up: 0.9, ..m };
    assert!(face.unmeasure(&bad).is_err());
}

#[test]
fn orbital_elements_match_vallado_example_2_5_and_round_trip() {
    // Vallado, Fundamentals of Astrodynamics, 4th ed., Example 2-5 (rv2coe): km, km/s
    let mu_km = 398_600.441_8;
    let r = [6524.834, 6862.875, 6448.296];
    let v = [4.901327, 5.533756, -1.976341];
    let el = state_to_elements(&r, &v, mu_km).unwrap();
    let d = |x: f64| x.to_degrees();
    // the book's inputs are rounded to 1 m and 1 mm/s, which moves a by up to ≈ 0.05 km and p by ≈ 0.01 km
    assert!((el.p - 11_067.790).abs() < 1e-2, "p = {}", el.p);
    assert!((el.elements.a - 36_127.343).abs() < 5e-2, "a = {}", el.elements.a);
    assert!((el.elements.e - 0.832_853).abs() < 1e-6);
    assert!((d(el.elements.i) - 87.870).abs() < 1e-3);
    assert!((d(el.elements.raan) - 227.898).abs() < 1e-3);
    assert!((d(el.elements.argp) - 53.38).abs() < 1e-2);
    assert!((d(el.elements.nu) - 92.335).abs() < 1e-3);
    let (r2, v2) = elements_to_state(&el.elements, mu_km).unwrap();
    assert!(dist(&r, &r2) < 1e-9 && dist(&v, &v2) < 1e-12);
    // Vallado Example 2-6 (coe2rv): p = 11067.790 km, e = 0.83285, i = 87.87°, Ω = 227.89°, ω = 53.38°, ν = 92.335°
    let e6 = 0.83285;
    let el6 = Elements {
        a: 11_067.790 / (1.0 - e6 * e6),
        e: e6,
        i: 87.87f64.to_radians(),
        raan: 227.89f64.to_radians(),
        argp: 53.38f64.to_radians(),
        nu: 92.335f64.to_radians(),
    };
    let (r6, v6) = elements_to_state(&el6, mu_km).unwrap();
    assert!(dist(&r6, &[6525.368, 6861.532, 6449.119]) < 2e-3, "{r6:?}");
    assert!(dist(&v6, &[4.902279, 5.533140, -1.975710]) < 2e-6, "{v6:?}");
    // near-circular and near-equatorial: documented fallbacks, still exact round trips
    for (a, e, i) in [(7.0e6, 0.0, 0.0), (7.0e6, 0.0, 0.5), (7.0e6, 0.1, 0.0), (-2.0e7, 1.5, 0.3), (6.6e6, 0.9, 2.0)] {
        let el = Elements { a, e, i, raan: 0.7, argp: 1.1, nu: 0.4 };
        let (r, v) = elements_to_state(&el, MU_EARTH).unwrap();
        let back = state_to_elements(&r, &v, MU_EARTH).unwrap();
        let (r2, v2) = elements_to_state(&back.elements, MU_EARTH).unwrap();
        assert!(dist(&r, &r2) < 1e-6 && dist(&v, &v2) < 1e-9, "{el:?} -> {back:?}");
        assert_eq!(back.circular, e == 0.0);
        assert_eq!(back.equatorial, i == 0.0);
    }
    assert!(state_to_elements(&[7e6, 0.0, 0.0], &[1000.0, 0.0, 0.0], MU_EARTH).is_err());
}

#[test]
fn kepler_equation_for_all_eccentricities() {
    for e in [0.0, 0.1, 0.5, 0.9, 0.99, 0.999_999, 1.5, 5.0] {
        for m in [-7.0, -1.0, 0.0, 1e-8, 0.5, 3.0, 3.1, 12.0] {
            let x = solve_kepler(m, e).unwrap();
            let back = if e < 1.0 { x - e * x.sin() } else { e * x.sinh() - x };
            assert!((back - m).abs() < 1e-12 * (1.0 + m.abs()), "e={e} m={m}: {back}");
            if e < 1.0 || m.abs() < 5.0 {
                let nu = mean_to_true_anomaly(m, e).unwrap();
                let m2 = true_to_mean_anomaly(nu, e).unwrap();
                let dm = if e < 1.0 { (m2 - m + PI).rem_euclid(2.0 * PI) - PI } else { m2 - m };
                assert!(dm.abs() < 1e-9, "e={e} m={m}: {m2}");
            }
        }
    }
    assert!(solve_kepler(1.0, 1.0).is_err());
}

#[test]
fn zonal_gravity_is_the_gradient_of_its_potential() {
    let g = ZonalGravity::j4();
    for r in [[7.0e6, 1.0e6, 2.0e6], [0.0, 0.0, 6.4e6], [-3.0e6, 5.0e6, -4.0e6], [6.5e6, 0.0, 0.0]] {
        let a = g.acceleration(&r).unwrap();
        let h = 1.0;
        for k in 0..3 {
            let (mut p, mut m) = (r, r);
            p[k] += h;
            m[k] -= h;
            let num = (g.potential(&p) - g.potential(&m)) / (2.0 * h);
            assert!((num - a[k]).abs() < 1e-8, "{r:?}[{k}]: {num} vs {}", a[k]);
        }
    }
    // J2 alone: the classical closed form (Vallado eq. 8-30)
    let j2 = ZonalGravity::j2();
    let r = [5.0e6, 3.0e6, 4.0e6];
    let a = j2.acceleration(&r).unwrap();
    let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    let s2 = (r[2] / rn).powi(2);
    let k = 1.5 * j2.j[0] * (j2.radius / rn).powi(2);
    let want = [
        -j2.mu * r[0] / rn.powi(3) * (1.0 - k * (5.0 * s2 - 1.0)),
        -j2.mu * r[1] / rn.powi(3) * (1.0 - k * (5.0 * s2 - 1.0)),
        -j2.mu * r[2] / rn.powi(3) * (1.0 - k * (5.0 * s2 - 3.0)),
    ];
    assert!(dist(&a, &want) < 1e-12);
    // at the equator on the surface, total gravity ≈ 9.814 m/s² (μ/a² = 9.798 plus the J2 bulge term)
    let a = ZonalGravity::point_mass().acceleration(&[6_378_137.0, 0.0, 0.0]).unwrap();
    assert!((a[0] + 3.986_004_418e14 / 6_378_137.0f64.powi(2)).abs() < 1e-12);
    // centrifugal at the equator: ω²a outward = 0.0339 m/s²
    let c = rotating_frame_acceleration(&[0.0, 0.0, OMEGA_EARTH_WGS84], &[6_378_137.0, 0.0, 0.0], &[0.0; 3]);
    assert!((c[0] - OMEGA_EARTH_WGS84.powi(2) * 6_378_137.0).abs() < 1e-15);
    let cor = rotating_frame_acceleration(&[0.0, 0.0, 1.0], &[0.0; 3], &[1.0, 0.0, 0.0]);
    assert!(dist(&cor, &[0.0, -2.0, 0.0]) < 1e-15);
}
