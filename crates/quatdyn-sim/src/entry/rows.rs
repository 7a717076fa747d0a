//! The output table of a run — one [`Row`] per sample — and attitude motion at a frozen flight condition
//! ([`captive_attitude`]).

use core::f64::consts::PI;

use quatdyn_dyn::attitude::RigidBody;
use quatdyn_dyn::ode::{solve, Options};
use quatdyn_dyn::sixdof::RigidState;
use quatdyn_rot::vector::{dot, norm, Vec3};
use quatdyn_rot::UnitQuaternion;

use super::{EntryCase, Trajectory, G0};
use crate::aero::{total_angle_of_attack, Aerodynamics};
use crate::atmosphere::AirState;
use crate::environment::Earth;
use crate::error::SimError;
use crate::table::Row;
use crate::vehicle::Vehicle;

impl EntryCase {
    /// Output table, one row per output sample, columns [`COLUMNS`](crate::table::COLUMNS).
    pub fn table(&self, traj: &Trajectory) -> Result<Vec<Row>, SimError> {
        self.rows(&traj.t, &traj.y)
    }

    /// The same columns at every step the integrator took (its own error control chose them, whatever the output
    /// interval): what the figures of merit are computed from.
    pub fn step_table(&self, traj: &Trajectory) -> Result<Vec<Row>, SimError> {
        if traj.step_t.is_empty() {
            return self.rows(&traj.t, &traj.y);
        }
        self.rows(&traj.step_t, &traj.step_y)
    }

    fn rows(&self, ts: &[f64], ys: &[[f64; 13]]) -> Result<Vec<Row>, SimError> {
        let m = self.vehicle.mass.mass();
        let (s_ref, d_ref) = self.reference();
        // C_mα about the CG per unit C_p,max: every Newtonian coefficient scales with C_p,max
        let cg = self.vehicle.mass.cg_b();
        let cma_unit = match &self.aero {
            Aerodynamics::Newtonian(n) => n.slopes(&cg, 20.0).1 / n.cp_max_at(20.0),
            Aerodynamics::ConstantDrag { .. } | Aerodynamics::Coefficients { .. } => f64::NAN,
        };
        let (_, lat0, lon0) = self.start.position();
        let pa = self.vehicle.mass.principal_axes().moments;
        let i_t = 0.5 * (pa[1] + pa[2]);
        let fuze_b = self.fuze_boresight_b();
        let mut rows = Vec::with_capacity(ts.len());
        for (t, y) in ts.iter().zip(ys) {
            let s = RigidState::from_array(y);
            let f = self.flight(*t, &s)?;
            let v = norm(&f.v_air_i);
            let q_dyn = 0.5 * f.air.density * v * v;
            let (alpha, plane) = total_angle_of_attack(&f.v_air_b);
            let (lat, lon, h) = (f.geodetic[0], f.geodetic[1], f.geodetic[2]);
            let (lat_o, lon_o) = match self.earth {
                Earth::Flat { .. } => (lat0, lon0),
                _ => (lat, lon),
            };
            let q_i_ned = self.earth.q_i_ned(*t, lat, lon);
            let v_ned = q_i_ned.transform_frame(f.v_air_i);
            let gamma = (-v_ned[2]).atan2(v_ned[0].hypot(v_ned[1]));
            let heading = v_ned[1].atan2(v_ned[0]);
            let v_e_ned = q_i_ned.transform_frame(self.earth.v_earth_relative(&s.r_i, &s.v_i));
            let q_ned_b = q_i_ned.inverse() * f.q_ib;
            let ypr = q_ned_b.to_yaw_pitch_roll().angles;
            let fb = f.aero.force_b;
            let mb = f.aero.moment_b;
            let (_, alpha_b, beta_b) = crate::coefficients::air_data(&f.v_air_b);
            let pitch_frequency = match &self.aero {
                Aerodynamics::Coefficients { coefficients: c, reference: r } => {
                    (-c.c_m_alpha.at(v / f.air.speed_of_sound, alpha_b) * q_dyn * r.area * r.chord / i_t)
                        .max(0.0)
                        .sqrt()
                }
                _ => (-cma_unit * f.aero.cp_max * q_dyn * s_ref * d_ref / i_t).max(0.0).sqrt(),
            } / core::f64::consts::TAU;
            let qs = if q_dyn > 0.0 { q_dyn * s_ref } else { f64::NAN };
            let qi = s.q_ib;
            let qn = (qi.w * qi.w + qi.x * qi.x + qi.y * qi.y + qi.z * qi.z).sqrt();
            let nan = f64::NAN;
            let (mut fuze_look, mut hit) = (nan, None);
            if let Some(b) = fuze_b {
                let d_i = f.q_ib.rotate_vector(b);
                let down_i = q_i_ned.rotate_vector([0.0, 0.0, 1.0]);
                fuze_look = dot(&d_i.0, &down_i.0).clamp(-1.0, 1.0).acos().to_degrees();
                hit = self.earth.ground_hit(*t, &s.r_i.0, &d_i.0, lat, lon)?;
            }
            let fz = |g: fn(&crate::environment::GroundHit) -> f64| hit.as_ref().map_or(nan, g);
            rows.push(Row {
                t: *t,
                altitude: h,
                latitude: lat_o.to_degrees(),
                longitude: lon_o.to_degrees(),
                speed: v,
                speed_inertial: norm(&s.v_i),
                flight_path_angle: gamma.to_degrees(),
                heading: heading.to_degrees(),
                mach: v / f.air.speed_of_sound,
                dynamic_pressure: q_dyn,
                density: f.air.density,
                alpha_total: alpha.to_degrees(),
                alpha_plane: plane.to_degrees(),
                p: s.omega_b[0],
                q: s.omega_b[1],
                r: s.omega_b[2],
                axial_load: -fb[0] / (m * G0),
                normal_load: fb[1].hypot(fb[2]) / (m * G0),
                c_a: -fb[0] / qs,
                c_n: fb[1].hypot(fb[2]) / qs,
                cp_max: f.aero.cp_max,
                x_i: s.r_i[0],
                y_i: s.r_i[1],
                z_i: s.r_i[2],
                vx_i: s.v_i[0],
                vy_i: s.v_i[1],
                vz_i: s.v_i[2],
                qw_ib: qi.w,
                qx_ib: qi.x,
                qy_ib: qi.y,
                qz_ib: qi.z,
                yaw: ypr[0].to_degrees(),
                pitch: ypr[1].to_degrees(),
                roll: ypr[2].to_degrees(),
                x_ecef: f.r_fixed[0],
                y_ecef: f.r_fixed[1],
                z_ecef: f.r_fixed[2],
                qnorm_error: qn - 1.0,
                energy_specific: 0.5 * dot(&s.v_i, &s.v_i) + G0 * h,
                pitch_frequency,
                v_north: v_e_ned[0],
                v_east: v_e_ned[1],
                v_down: v_e_ned[2],
                wind_north: f.wind_ned[0],
                wind_east: f.wind_ned[1],
                wind_down: f.wind_ned[2],
                alpha: alpha_b.to_degrees(),
                beta: beta_b.to_degrees(),
                force_x: fb[0],
                force_y: fb[1],
                force_z: fb[2],
                moment_x: mb[0],
                moment_y: mb[1],
                moment_z: mb[2],
                speed_of_sound: f.air.speed_of_sound,
                pressure: f.air.pressure,
                temperature: f.air.temperature,
                fuze_range: fz(|h| h.range),
                fuze_look,
                fuze_incidence: fz(|h| h.incidence.to_degrees()),
                fuze_latitude: fz(|h| h.lat_lon.0.to_degrees()),
                fuze_longitude: fz(|h| h.lat_lon.1.to_degrees()),
                fuze_east: fz(|h| h.north_east.1),
                fuze_north: fz(|h| h.north_east.0),
            });
        }
        Ok(rows)
    }

    /// Reference area and length of the aerodynamic model (m², m).
    #[must_use]
    pub fn reference(&self) -> (f64, f64) {
        match &self.aero {
            Aerodynamics::Newtonian(n) => (n.geometry.reference_area(), n.geometry.reference_length()),
            Aerodynamics::ConstantDrag { reference_area, .. } => (*reference_area, (4.0 * reference_area / PI).sqrt()),
            Aerodynamics::Coefficients { reference, .. } => (reference.area, reference.chord),
        }
    }
}

/// A fixed flight condition for [`captive_attitude`]: the CG moves at `speed` along +x_i through still air.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlightCondition {
    pub air: AirState,
    pub speed: f64,
}

/// Attitude motion at a fixed flight condition (a "wind-tunnel" run: the trajectory is frozen, so q∞ and Mach
/// stay constant). State [q_iw, ω_b] of quatdyn-dyn's attitude ODE, where i has x_i along the flight velocity;
/// the body starts at α_t = `alpha0` in the x_i–z_i plane (nose toward −z_i) with rates `omega_b0`.
pub fn captive_attitude(
    vehicle: &Vehicle,
    aero: &Aerodynamics,
    condition: FlightCondition,
    alpha0: f64,
    omega_b0: impl Into<Vec3<f64>>,
    t_end: f64,
    options: &Options,
) -> Result<quatdyn_dyn::ode::Solution<7>, SimError> {
    let omega_b0: Vec3<f64> = omega_b0.into();
    use quatdyn_dyn::attitude::{AttitudeOde, TorqueFn};
    let cg = vehicle.mass.cg_b();
    let v_i = [condition.speed, 0.0, 0.0];
    let air = condition.air;
    let torque = TorqueFn(move |_t: f64, q: &quatdyn_rot::Quaternion<f64>, w: &Vec3<f64>| {
        let q = quatdyn_dyn::attitude::attitude_of(q);
        let v_b = q.transform_frame(v_i);
        Ok(aero.loads(&v_b, w, &cg, air.density, air.speed_of_sound).moment_b)
    });
    let body = RigidBody::new(vehicle.mass.inertia_cg_b())?;
    let mut ode = AttitudeOde { body, torque, stabilization: 1.0 };
    let q0 = UnitQuaternion::about_axis(1, alpha0).quaternion();
    let y0 = [q0.w, q0.x, q0.y, q0.z, omega_b0[0], omega_b0[1], omega_b0[2]];
    Ok(solve(&mut ode, (0.0, t_end), y0, options, &mut [])?)
}
