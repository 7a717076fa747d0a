//! Seed 001's "Why are quaternions more accurate", as numbers: one torque-free tumbling body propagated by RK4
//! (dt = 0.02 s, 600 s) with quaternions (gain 0 and 1), a direction-cosine matrix and yaw-pitch-roll angles,
//! compared with the closed-form attitude. `cargo run --release -p quatdyn-dyn --example kinematics_accuracy`;
//! `quatdyn accuracy` draws the same comparison as a PNG.

use quatdyn_dyn::attitude::{AttitudeOde, DcmOde, EulerAngleOde, NoTorque, RigidBody};
use quatdyn_dyn::ode::{single_step, OdeSystem};
use quatdyn_dyn::oracle::AxisymmetricTorqueFree;
use quatdyn_rot::{Quaternion, UnitQuaternion};

const DT: f64 = 0.02;
const STEPS: usize = 30_000;

fn run<const N: usize, S: OdeSystem<N>>(
    mut sys: S,
    y0: [f64; N],
    attitude: impl Fn(&[f64; N]) -> UnitQuaternion<f64>,
    constraint: impl Fn(&[f64; N]) -> f64,
    exact: &AxisymmetricTorqueFree,
) -> (f64, f64, f64) {
    let mut y = y0;
    let (mut worst, mut worst_pitch) = (0.0f64, 0.0f64);
    for i in 0..STEPS {
        y = single_step(&mut sys, quatdyn_dyn::ode::Method::Rk4, i as f64 * DT, &y, DT).unwrap();
        let q_exact = exact.q_nb((i + 1) as f64 * DT);
        worst = worst.max(attitude(&y).angle_to(&q_exact));
        worst_pitch = worst_pitch.max(q_exact.to_yaw_pitch_roll().angles[1].abs());
    }
    (worst, constraint(&y), worst_pitch)
}

fn main() {
    let (i_t, i_a) = (3.0, 1.2);
    let w0 = [0.02, 0.5, 0.15];
    let body = RigidBody::new([[i_t, 0.0, 0.0], [0.0, i_t, 0.0], [0.0, 0.0, i_a]]).unwrap();
    let exact = AxisymmetricTorqueFree::new(i_t, i_a, w0, UnitQuaternion::identity()).unwrap();
    let quat = |y: &[f64; 7]| UnitQuaternion::new_normalize(Quaternion::new(y[0], y[1], y[2], y[3])).unwrap();
    let qnorm = |y: &[f64; 7]| (y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]).sqrt() - 1.0;
    let q0 = [1.0, 0.0, 0.0, 0.0, w0[0], w0[1], w0[2]];
    println!("torque-free tumbling body, RK4 at dt = {DT} s for {} s", STEPS as f64 * DT);
    println!("{:<26} {:>22} {:>24}", "kinematics", "max attitude error rad", "final constraint error");
    for (label, k) in [("quaternion, k = 0", 0.0), ("quaternion, k = 1 1/s", 1.0)] {
        let (e, c, _) = run(AttitudeOde { body, torque: NoTorque, stabilization: k }, q0, quat, qnorm, &exact);
        println!("{label:<26} {e:>22.3e} {:>24.3e}", c.abs());
    }
    let a0 = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, w0[0], w0[1], w0[2]];
    let dcm_q = |y: &[f64; 12]| {
        UnitQuaternion::from_matrix_unchecked(&[[y[0], y[1], y[2]], [y[3], y[4], y[5]], [y[6], y[7], y[8]]])
            .renormalized()
    };
    let ortho = |y: &[f64; 12]| {
        let mut s = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                let d: f64 = (0..3).map(|k| y[3 * k + i] * y[3 * k + j]).sum::<f64>() - if i == j { 1.0 } else { 0.0 };
                s += d * d;
            }
        }
        s.sqrt()
    };
    let (e, c, _) = run(DcmOde { body, torque: NoTorque }, a0, dcm_q, ortho, &exact);
    println!("{:<26} {e:>22.3e} {c:>24.3e}", "direction cosines (|AᵀA−I|)");
    let e0 = [0.0, 0.0, 0.0, w0[0], w0[1], w0[2]];
    let ypr = |y: &[f64; 6]| UnitQuaternion::from_yaw_pitch_roll(y[0], y[1], y[2]).unwrap();
    let (e, _, pitch) = run(EulerAngleOde { body, torque: NoTorque }, e0, ypr, |_| 0.0, &exact);
    println!("{:<26} {e:>22.3e} {:>24}", "yaw-pitch-roll", "-");
    println!("(the exact pitch reaches {:.2}°: the Euler-angle rates are singular at ±90°)", pitch.to_degrees());
}
