//! The INS/GNSS filter against known truth (the generator's): PX4-ECL's accelBiasEstimation case — a 0.1 m/s²
//! accelerometer bias estimated within 0.01 m/s² after 30 s of GNSS — and a 60 s GNSS outage whose drift stays
//! inside the filter's 3σ. GNSS noise is drawn from a fixed-seed generator (xorshift64* and Box–Muller).

use quatdyn_est::filter::Method;
use quatdyn_nav::ins_gnss::{run, GnssFix, ImuNoise, Output, Settings};
use quatdyn_nav::trajectory::{generate, Generated, Segment, Start};
use quatdyn_nav::{Coning, Increment, Wgs84};

struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn next(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (core::f64::consts::TAU * v).cos()
    }
}

fn trajectory() -> Generated {
    let start =
        Start { lat: 45f64.to_radians(), lon: 7f64.to_radians(), h: 300.0, speed: 20.0, heading: 0.3, pitch: 0.0 };
    let segs = [
        Segment::straight(20.0),
        Segment::turn(10.0, core::f64::consts::FRAC_PI_2),
        Segment { duration: 10.0, accel: 1.0, yaw_rate: 0.0, pitch_rate: 0.0 },
        Segment::turn(10.0, -core::f64::consts::FRAC_PI_2),
        Segment::straight(30.0),
        Segment::turn(20.0, core::f64::consts::PI),
        Segment::straight(80.0),
    ];
    generate(&start, &segs, 100.0).unwrap()
}

const BIAS_A: [f64; 3] = [0.0, 0.0, 0.1];
const BIAS_G: [f64; 3] = [2e-5, -1e-5, 1.5e-5];

fn biased(g: &Generated) -> Vec<Increment<f64>> {
    g.increments
        .iter()
        .map(|s| Increment {
            delta_theta_b: core::array::from_fn(|i| s.delta_theta_b[i] + BIAS_G[i] * 0.01),
            delta_v_b: core::array::from_fn(|i| s.delta_v_b[i] + BIAS_A[i] * 0.01),
        })
        .collect()
}

fn fixes(g: &Generated, every: usize, outage: Option<(f64, f64)>, rng: &mut Normal) -> Vec<GnssFix> {
    let e = Wgs84::<f64>::new();
    let (sp, sv) = (0.5, 0.05);
    (every..g.truth.len())
        .step_by(every)
        .filter(|&k| outage.is_none_or(|(a, b)| g.t[k] < a || g.t[k] > b))
        .map(|k| {
            let s = &g.truth[k];
            let (lat, lon, _) = s.position();
            let (rn, re) = e.radii(lat);
            let v = s.v_ned();
            GnssFix {
                t: g.t[k],
                lat: lat + sp * rng.next() / (rn + s.h),
                lon: lon + sp * rng.next() / ((re + s.h) * lat.cos()),
                h: s.h + sp * rng.next(),
                sigma_pos: [sp; 3],
                v_ned: Some([v[0] + sv * rng.next(), v[1] + sv * rng.next(), v[2] + sv * rng.next()]),
                sigma_vel: [sv; 3],
            }
        })
        .collect()
}

fn filter(g: &Generated, gnss: &[GnssFix], smooth: bool) -> Output {
    let noise = ImuNoise {
        arw: 1e-4,
        vrw: 1e-3,
        gyro_bias: 1e-4,
        gyro_bias_tau: f64::INFINITY,
        accel_bias: 0.2,
        accel_bias_tau: f64::INFINITY,
    };
    let sigma0 = [1.0, 1.0, 1.0, 0.1, 0.1, 0.1, 1e-3, 1e-3, 5e-3, 1e-4, 1e-4, 1e-4, 0.2, 0.2, 0.2];
    let settings =
        Settings { coning: Coning::Samples(2), method: Method::Joseph, lever_arm_b: [0.0; 3], interval: 0.1, smooth };
    run(g.truth[0], &sigma0, &g.t, &biased(g), gnss, &noise, &settings).unwrap()
}

#[test]
fn an_accelerometer_bias_is_found_within_a_hundredth_after_30_s() {
    let g = trajectory();
    let mut rng = Normal(0x9e37_79b9_7f4a_7c15);
    let out = filter(&g, &fixes(&g, 20, None, &mut rng), false);
    let ep = out.epochs.iter().find(|e| e.t >= 30.0 - 1e-9).unwrap();
    let err = (ep.accel_bias[2] - BIAS_A[2]).abs();
    println!(
        "after 30 s: b_a,z = {:.4} m/s² (truth 0.1), 1σ {:.4}; NIS mean {:.2} over {} fixes",
        ep.accel_bias[2],
        ep.sigma[14],
        out.nis.iter().map(|n| n.1).sum::<f64>() / out.nis.len() as f64,
        out.nis.len()
    );
    assert!(err < 0.01, "{err}");
}

#[test]
fn a_60_s_outage_drifts_inside_three_sigma() {
    let g = trajectory();
    let mut rng = Normal(7);
    let out = filter(&g, &fixes(&g, 20, Some((100.0, 160.0)), &mut rng), false);
    let e = Wgs84::<f64>::new();
    let ep = out.epochs.iter().rfind(|e| e.t <= 160.0 - 0.05).unwrap();
    let k = (ep.t * 100.0).round() as usize;
    let truth = &g.truth[k];
    let ((la, lo, _), (lt, lot, _)) = (ep.state.position(), truth.position());
    let (rn, re) = e.radii(lt);
    let d = [(la - lt) * rn, (lo - lot) * re * lt.cos(), truth.h - ep.state.h];
    println!("end of the outage: error {d:?} m, 3σ {:?} m", [3.0 * ep.sigma[0], 3.0 * ep.sigma[1], 3.0 * ep.sigma[2]]);
    for (i, di) in d.iter().enumerate() {
        assert!(di.abs() < 3.0 * ep.sigma[i], "axis {i}: {di} m against 3σ = {} m", 3.0 * ep.sigma[i]);
    }
    assert!(ep.sigma[0] > 0.5, "the outage grows the position σ");
}

#[test]
fn the_smoother_is_closer_to_the_truth_than_the_filter() {
    let g = trajectory();
    let gnss = fixes(&g, 20, Some((100.0, 160.0)), &mut Normal(11));
    let (f, s) = (filter(&g, &gnss, false), filter(&g, &gnss, true));
    let e = Wgs84::<f64>::new();
    let rms = |o: &Output| {
        let sq: f64 = o
            .epochs
            .iter()
            .map(|ep| {
                let k = (ep.t * 100.0).round() as usize;
                let ((la, lo, _), (lt, lot, _)) = (ep.state.position(), g.truth[k].position());
                let (rn, re) = e.radii(lt);
                ((la - lt) * rn).powi(2) + ((lo - lot) * re * lt.cos()).powi(2)
            })
            .sum();
        (sq / o.epochs.len() as f64).sqrt()
    };
    let (rf, rs) = (rms(&f), rms(&s));
    println!("horizontal RMS: filter {rf:.3} m, smoother {rs:.3} m");
    assert!(rs < 0.7 * rf);
}
