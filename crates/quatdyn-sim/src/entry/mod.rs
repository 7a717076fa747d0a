//! One 6-DOF flight through the atmosphere: vehicle, aerodynamics, atmosphere, wind and Earth plugged into
//! quatdyn-dyn's 6-DOF equations and integrators, with terminal events at impact, a time limit or a Mach floor.
//! A run starts either from entry conditions relative to the air ([`Start::Entry`], the re-entry study's) or
//! from a state relative to the Earth in local NED ([`Start::Initial`], any vehicle's).
//!
//! Frames: see [`crate::environment`]. The state is quatdyn-dyn's [r_i, v_i, q_ib, ω_b] for the CG; body axes
//! as in [`crate::aero`] (x_b forward) for a sphere-cone, the user's for a rigid vehicle. The velocity frame w:
//! x_w along v_air, z_w toward the local down in the vertical plane, y_w = z_w × x_w.

use core::f64::consts::PI;

use quatdyn_dyn::error::DynError;
use quatdyn_dyn::ode::Method;
use quatdyn_dyn::sixdof::RigidState;
use quatdyn_rot::display::G;
use quatdyn_rot::vector::{cross, dot, norm, normalize, scale, sub, Vec3};
use quatdyn_rot::UnitQuaternion;

use crate::aero::{AeroLoads, Aerodynamics};
use crate::atmosphere::{AirState, Atmosphere};
pub use crate::environment::{Earth, Wind};
use crate::error::{bad, invalid, Field, SimError};
use crate::vehicle::Vehicle;

mod rows;
mod run;

pub use crate::table::{Row, COLUMNS};
pub use rows::{captive_attitude, FlightCondition};
pub use run::{StopReason, Trajectory};

/// Most integrator steps a run may take (a normal entry takes 2–5 thousand).
pub const MAX_STEPS: usize = 5_000_000;

/// Most output samples a run may write.
pub const MAX_SAMPLES: usize = 20_000_000;

/// Standard gravity for load factors (m/s², CGPM 1901).
pub const G0: f64 = 9.806_65;

/// Entry conditions relative to the rotating Earth (angles in rad, SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EntryState {
    pub altitude: f64,
    /// Speed relative to the atmosphere (m/s).
    pub speed: f64,
    /// Flight-path angle of the air-relative velocity above the local horizontal (negative descending).
    pub flight_path_angle: f64,
    /// Heading of the air-relative velocity, from north toward east.
    pub heading: f64,
    pub latitude: f64,
    pub longitude: f64,
}

/// Initial attitude and rates: the body axis is α_t from the velocity in the plane turned φ_α about the
/// velocity from "nose up" (φ_α = 0) toward the right (90°), then rolled by `roll` about x_b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialAttitude {
    pub alpha_total: f64,
    pub alpha_plane: f64,
    pub roll: f64,
    /// A small extra rotation of the body about its own axes (rotation vector, rad), applied after the three
    /// angles: q_ib = q_iw ⊗ q_wb ⊗ Exp(δθ_b). Zero for the nominal; Monte Carlo attitude dispersions set it.
    pub rotation_error_b: Vec3<f64>,
    /// Body rates relative to inertial space (rad/s): p (spin, about x_b), q, r.
    pub omega_b: Vec3<f64>,
}

/// A start relative to the Earth (the NESC check cases' form): position, velocity relative to the Earth in
/// local NED, body attitude relative to local NED as 3-2-1 yaw, pitch, roll, and body rates (rad, m, m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialState {
    pub latitude: f64,
    pub longitude: f64,
    pub altitude: f64,
    pub velocity_ned: Vec3<f64>,
    pub yaw: f64,
    pub pitch: f64,
    pub roll: f64,
    /// Body rates p, q, r (rad/s), relative to the inertial frame, or to the Earth when `rates_relative_to_earth`.
    pub body_rates: Vec3<f64>,
    pub rates_relative_to_earth: bool,
    /// A small rotation δθ_b (rad, body axes) applied after yaw, pitch and roll: q_ned,b ⊗ Exp(δθ_b), the
    /// initial-attitude error a Monte Carlo study disperses (zero by default).
    pub rotation_error_b: Vec3<f64>,
}

/// How a run starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    /// The re-entry study's `[entry]` + `[attitude]`.
    Entry { entry: EntryState, attitude: InitialAttitude },
    /// `[initial]`.
    Initial(InitialState),
}

impl Start {
    /// Altitude, latitude and longitude at t = 0.
    #[must_use]
    pub fn position(&self) -> (f64, f64, f64) {
        match self {
            Start::Entry { entry: e, .. } => (e.altitude, e.latitude, e.longitude),
            Start::Initial(s) => (s.altitude, s.latitude, s.longitude),
        }
    }
}

/// The fastest entry a scenario may start with (m/s) and the largest initial body rate (rad/s): 100 km/s and
/// 100 rev/s.
pub const MAX_ENTRY_SPEED: f64 = 100e3;
pub const MAX_BODY_RATE: f64 = 100.0 * core::f64::consts::TAU;

/// Stop conditions (a run also stops at `time`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stop {
    pub altitude: f64,
    pub time: f64,
    pub mach: Option<f64>,
}

impl Default for Stop {
    fn default() -> Self {
        Self { altitude: 0.0, time: 1800.0, mach: None }
    }
}

/// Integrator settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integrator {
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub max_step: f64,
    /// Fixed step of RK4/RKMK4 and first step of the adaptive methods (s).
    pub dt: Option<f64>,
    pub stabilization: f64,
}

impl Default for Integrator {
    fn default() -> Self {
        Self { method: Method::Dop853, rtol: 1e-8, atol: 1e-8, max_step: 0.5, dt: None, stabilization: 1.0 }
    }
}

/// Everything one run needs.
#[derive(Clone, Debug)]
pub struct EntryCase {
    pub vehicle: Vehicle,
    pub aero: Aerodynamics,
    pub atmosphere: Atmosphere,
    pub earth: Earth,
    pub wind: Wind,
    pub start: Start,
    pub stop: Stop,
    pub integrator: Integrator,
    /// Output interval (s); None = every integrator step.
    pub output_dt: Option<f64>,
}

/// Where the vehicle is and how it moves through the air there.
struct AirRelative {
    geodetic: Vec3<f64>,
    air: AirState,
    v_air_i: Vec3<f64>,
    wind_ned: Vec3<f64>,
}

/// Physical quantities at one instant, shared by the equations of motion and the outputs.
#[derive(Clone, Copy, Debug)]
pub struct Flight {
    pub geodetic: Vec3<f64>,
    pub r_fixed: Vec3<f64>,
    pub v_air_i: Vec3<f64>,
    pub v_air_b: Vec3<f64>,
    pub air: AirState,
    pub aero: AeroLoads,
    pub gravity_i: Vec3<f64>,
    pub q_ib: UnitQuaternion<f64>,
    /// The wind at the vehicle, local NED (m/s).
    pub wind_ned: Vec3<f64>,
}

impl EntryCase {
    /// Geodetic position, the air there, the air-relative velocity in i and the wind (NED) at (t, state).
    fn air_relative(&self, t: f64, s: &RigidState) -> Result<AirRelative, SimError> {
        let geodetic = self.earth.geodetic(t, &s.r_i)?;
        let air = self.atmosphere.at(geodetic[2])?;
        let v_e = self.earth.v_earth_relative(&s.r_i, &s.v_i);
        if self.wind.is_calm() {
            return Ok(AirRelative { geodetic, air, v_air_i: v_e, wind_ned: Vec3::zero() });
        }
        let wind_ned = self.wind.ned_at(geodetic[2]);
        let wind_i = self.earth.q_i_ned(t, geodetic[0], geodetic[1]).rotate_vector(wind_ned);
        Ok(AirRelative { geodetic, air, v_air_i: v_e - wind_i, wind_ned })
    }

    /// The quantities at (t, state).
    pub fn flight(&self, t: f64, s: &RigidState) -> Result<Flight, SimError> {
        let AirRelative { geodetic, air, v_air_i, wind_ned } = self.air_relative(t, s)?;
        let q_ib = s.attitude();
        let v_air_b = q_ib.transform_frame(v_air_i);
        let cg = self.vehicle.mass.cg_b();
        let aero = self.aero.loads(&v_air_b, &s.omega_b, &cg, air.density, air.speed_of_sound);
        let gravity_i = self.earth.gravity_i(t, &s.r_i)?;
        Ok(Flight {
            geodetic,
            r_fixed: self.earth.fixed_from_inertial(t, &s.r_i),
            v_air_i,
            v_air_b,
            air,
            aero,
            gravity_i,
            q_ib,
            wind_ned,
        })
    }

    /// Checks everything a run needs that the types do not: the entry state, the stop conditions, the
    /// integrator settings and the output grid. An error names the [`Field`] (the scenario layer, its key).
    pub fn validate(&self) -> Result<(), SimError> {
        self.atmosphere.validate()?;
        self.wind.validate()?;
        if let Earth::Sphere { radius, .. } = self.earth {
            if !(radius.is_finite() && radius > 0.0) {
                return Err(invalid(Field::SphereRadius, "must be positive"));
            }
        }
        match &self.start {
            Start::Entry { entry, attitude } => Self::validate_entry(entry, attitude)?,
            Start::Initial(s) => Self::validate_initial(s)?,
        }
        let st = &self.stop;
        if let Some(m) = st.mach {
            if !(m.is_finite() && m > 0.0) {
                return Err(invalid(Field::StopMach, "must be positive"));
            }
            // the run stops once Mach ≤ stop.mach: at or above the entry Mach it would stop before it starts
            if let Start::Entry { entry: e, .. } = &self.start {
                let entry_mach = e.speed / self.atmosphere.at(e.altitude)?.speed_of_sound;
                if m >= entry_mach {
                    return Err(invalid(
                        Field::StopMach,
                        format!(
                            "{} is not below the entry Mach number {entry_mach:.2}: the run would end at once",
                            G(m)
                        ),
                    ));
                }
            }
        }
        if !(st.time.is_finite() && st.time > 0.0) {
            return Err(invalid(Field::StopTime, "must be positive"));
        }
        match &self.start {
            Start::Entry { entry: e, .. } if st.altitude >= e.altitude => {
                return Err(invalid(Field::StopAltitude, "must be below the entry altitude"));
            }
            // a start on the ground (stop.altitude = initial.altitude) flies until it comes back down to it
            Start::Initial(s) if st.altitude > s.altitude => {
                return Err(invalid(Field::StopAltitude, "must not be above the initial altitude"));
            }
            _ => {}
        }
        let i = &self.integrator;
        if !i.method.is_adaptive() && i.dt.is_none() {
            return Err(invalid(Field::IntegratorMethod, format!("the fixed-step method {:?} needs a step", i.method)));
        }
        if !(i.rtol > 0.0 && i.rtol.is_finite()) {
            return Err(invalid(Field::Rtol, format!("must be positive and finite, got {}", G(i.rtol))));
        }
        if !(i.atol >= 0.0 && i.atol.is_finite()) {
            return Err(invalid(Field::Atol, format!("must be >= 0 and finite, got {}", G(i.atol))));
        }
        if i.max_step.is_nan() || i.max_step <= 0.0 {
            return Err(invalid(Field::MaxStep, "must be positive"));
        }
        if let Some(dt) = i.dt {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(invalid(Field::Step, format!("must be positive, got {} s", G(dt))));
            }
        }
        // scipy's floor for rtol (100 ε): below it the error control asks for digits f64 does not have
        if i.rtol < 100.0 * f64::EPSILON {
            return Err(invalid(
                Field::Rtol,
                format!("{} is below what f64 can deliver (at least {})", G(i.rtol), G(100.0 * f64::EPSILON)),
            ));
        }
        // a step size that cannot reach the time limit within MAX_STEPS is refused up front, not after minutes
        let smallest = if i.method.is_adaptive() { i.max_step } else { i.dt.unwrap_or(i.max_step) };
        if smallest.is_nan() || smallest <= 0.0 || st.time / smallest > MAX_STEPS as f64 {
            let field = if i.method.is_adaptive() { Field::MaxStep } else { Field::Step };
            return Err(invalid(
                field,
                format!(
                    "a step of {} s needs more than {MAX_STEPS} steps to reach the time limit of {} s",
                    G(smallest),
                    G(st.time)
                ),
            ));
        }
        if let Some(dt) = self.output_dt {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(invalid(Field::OutputInterval, "must be positive"));
            }
            if st.time / dt > MAX_SAMPLES as f64 {
                return Err(invalid(
                    Field::OutputInterval,
                    format!("{} s gives more than {MAX_SAMPLES} samples up to the time limit", G(dt)),
                ));
            }
        }
        Ok(())
    }

    fn validate_entry(e: &EntryState, a: &InitialAttitude) -> Result<(), SimError> {
        for (f, v) in [
            (Field::EntryAltitude, e.altitude),
            (Field::EntrySpeed, e.speed),
            (Field::EntryFlightPathAngle, e.flight_path_angle),
            (Field::EntryHeading, e.heading),
            (Field::EntryLatitude, e.latitude),
            (Field::EntryLongitude, e.longitude),
            (Field::AngleOfAttack, a.alpha_total),
            (Field::AttackPlane, a.alpha_plane),
            (Field::AttitudeRoll, a.roll),
            (Field::SpinRate, a.omega_b[0]),
            (Field::PitchRate, a.omega_b[1]),
            (Field::YawRate, a.omega_b[2]),
        ] {
            if !v.is_finite() {
                return Err(invalid(f, "must be finite"));
            }
        }
        if !a.rotation_error_b.iter().all(|v| v.is_finite()) {
            return Err(invalid(Field::AttitudeRotationError, "must be finite"));
        }
        if e.speed <= 0.0 {
            return Err(invalid(Field::EntrySpeed, "must be positive"));
        }
        // meteors, the fastest natural entries, arrive below 72 km/s
        if e.speed > MAX_ENTRY_SPEED {
            return Err(invalid(Field::EntrySpeed, format!("{} m/s is beyond {MAX_ENTRY_SPEED} m/s", G(e.speed))));
        }
        for (f, w) in
            [(Field::SpinRate, a.omega_b[0]), (Field::PitchRate, a.omega_b[1]), (Field::YawRate, a.omega_b[2])]
        {
            check_rate(f, w)?;
        }
        if e.latitude.abs() > PI / 2.0 {
            return Err(invalid(Field::EntryLatitude, "must be within ±90 deg"));
        }
        // beyond ±90° the angle would describe a flight backwards along `heading`
        if e.flight_path_angle.abs() > PI / 2.0 {
            return Err(invalid(Field::EntryFlightPathAngle, "must be within ±90 deg (negative: descending)"));
        }
        Ok(())
    }

    fn validate_initial(s: &InitialState) -> Result<(), SimError> {
        let v = &s.velocity_ned;
        let w = &s.body_rates;
        for (f, x) in [
            (Field::InitialLatitude, s.latitude),
            (Field::InitialLongitude, s.longitude),
            (Field::InitialAltitude, s.altitude),
            (Field::InitialYaw, s.yaw),
            (Field::InitialPitch, s.pitch),
            (Field::InitialRoll, s.roll),
        ] {
            if !x.is_finite() {
                return Err(invalid(f, "must be finite"));
            }
        }
        for (f, xs) in [
            (Field::InitialVelocity, v),
            (Field::InitialBodyRates, w),
            (Field::InitialRotationError, &s.rotation_error_b),
        ] {
            if !xs.iter().all(|x| x.is_finite()) {
                return Err(invalid(f, "must be finite"));
            }
        }
        if s.latitude.abs() > PI / 2.0 {
            return Err(invalid(Field::InitialLatitude, "must be within ±90 deg"));
        }
        let speed = norm(v);
        if speed > MAX_ENTRY_SPEED {
            return Err(invalid(Field::InitialVelocity, format!("{} m/s is beyond {MAX_ENTRY_SPEED} m/s", G(speed))));
        }
        w.iter().try_for_each(|&r| check_rate(Field::InitialBodyRates, r))
    }

    /// Initial 6-DOF state [r_i, v_i, q_ib, ω_b] (after [`validate`](Self::validate)).
    pub fn initial_state(&self) -> Result<[f64; 13], SimError> {
        self.validate()?;
        match &self.start {
            Start::Entry { entry, attitude } => self.entry_state(entry, attitude),
            Start::Initial(s) => self.state_from_initial(s),
        }
    }

    fn entry_state(&self, e: &EntryState, a: &InitialAttitude) -> Result<[f64; 13], SimError> {
        let (sg, cg) = e.flight_path_angle.sin_cos();
        let (sh, ch) = e.heading.sin_cos();
        let v_ned = [e.speed * cg * ch, e.speed * cg * sh, -e.speed * sg];
        let r_i = self.earth.position(e.latitude, e.longitude, e.altitude)?;
        let q_i_ned = self.earth.q_i_ned(0.0, e.latitude, e.longitude);
        let v_air_i = q_i_ned.rotate_vector(v_ned);
        let w = self.earth.omega();
        let v_i = [v_air_i[0] - w * r_i[1], v_air_i[1] + w * r_i[0], v_air_i[2]];
        let q_iw = velocity_frame(&v_air_i, &q_i_ned.rotate_vector([0.0, 0.0, 1.0]))?;
        // q_wb = R_x(φ_α)·R_y(α_t)·R_x(roll): R_y(α) turns the nose up (toward −z_w) by α
        let q_wb = UnitQuaternion::about_axis(0, a.alpha_plane)
            * UnitQuaternion::about_axis(1, a.alpha_total)
            * UnitQuaternion::about_axis(0, a.roll);
        let q_err = UnitQuaternion::from_rotation_vector(a.rotation_error_b)
            .map_err(|_| invalid(Field::AttitudeRotationError, "must be finite"))?;
        let q_ib = (q_iw * q_wb * q_err).quaternion();
        Ok(RigidState { r_i, v_i: quatdyn_rot::Vec3(v_i), q_ib, omega_b: a.omega_b }.to_array())
    }

    /// r_i = r_ecef(φ, λ, h) at t = 0; v_i = C_i,ned·v_ned + ω_E ẑ × r_i; q_ib = q_i,ned ⊗ q_ned,b with
    /// q_ned,b = R_z(ψ)·R_y(θ)·R_x(φ)·Exp(δθ_b) (3-2-1, then the rotation error); Earth-relative rates get ω_E added: ω_b = ω_b,e + C_bi·ω_E ẑ.
    fn state_from_initial(&self, s: &InitialState) -> Result<[f64; 13], SimError> {
        let r_i = self.earth.position(s.latitude, s.longitude, s.altitude)?;
        let q_i_ned = self.earth.q_i_ned(0.0, s.latitude, s.longitude);
        let v_e_i = q_i_ned.rotate_vector(s.velocity_ned);
        let w = self.earth.omega();
        let v_i = Vec3([v_e_i[0] - w * r_i[1], v_e_i[1] + w * r_i[0], v_e_i[2]]);
        let mut q_ned_b = UnitQuaternion::about_axis(2, s.yaw)
            * UnitQuaternion::about_axis(1, s.pitch)
            * UnitQuaternion::about_axis(0, s.roll);
        if s.rotation_error_b != [0.0; 3] {
            q_ned_b = q_ned_b * UnitQuaternion::exp_map(&s.rotation_error_b);
        }
        let q_ib = q_i_ned * q_ned_b;
        let mut omega_b = s.body_rates;
        if s.rates_relative_to_earth {
            omega_b += q_ib.transform_frame([0.0, 0.0, w]);
        }
        Ok(RigidState { r_i, v_i, q_ib: q_ib.quaternion(), omega_b }.to_array())
    }

    fn altitude(&self, t: f64, y: &[f64; 13]) -> Result<f64, DynError> {
        Ok(self.earth.geodetic(t, &RigidState::from_array(y).r_i)?[2])
    }

    /// The radar fuze's boresight in body axes, when the vehicle has a window.
    #[must_use]
    pub fn fuze_boresight_b(&self) -> Option<[f64; 3]> {
        self.vehicle.spec.as_ref().and_then(|v| v.window.map(|w| w.boresight(v.shape.half_angle)))
    }

    /// The window's fuze range (m), when one is set.
    #[must_use]
    pub fn fuze_range(&self) -> Option<f64> {
        self.vehicle.spec.as_ref().and_then(|v| v.window.and_then(|w| w.fuze_range))
    }

    /// Where the fuze boresight meets the ground from state `y` at `t` (None: no window, or it misses).
    pub fn fuze_hit(&self, t: f64, y: &[f64; 13]) -> Result<Option<crate::environment::GroundHit>, SimError> {
        let Some(b) = self.fuze_boresight_b() else { return Ok(None) };
        let s = RigidState::from_array(y);
        let g = self.earth.geodetic(t, &s.r_i)?;
        let q_ib = UnitQuaternion::new_normalize(s.q_ib).map_err(|_| bad("the attitude quaternion is zero"))?;
        self.earth.ground_hit(t, &s.r_i, &q_ib.rotate_vector(b).0, g[0], g[1])
    }
}

/// Refuses a body rate beyond [`MAX_BODY_RATE`]; spin-stabilized entry vehicles turn a few rev/s, and 100 rev/s
/// would need ~10⁵ steps per minute of flight.
fn check_rate(field: Field, w: f64) -> Result<(), SimError> {
    if w.abs() > MAX_BODY_RATE {
        return Err(invalid(
            field,
            format!(
                "a body rate of {} rev/s is beyond {} rev/s",
                G(w / core::f64::consts::TAU),
                G(MAX_BODY_RATE / core::f64::consts::TAU)
            ),
        ));
    }
    Ok(())
}

/// q_iw of the velocity frame (x_w along v, z_w toward `down_i` in the vertical plane).
fn velocity_frame(v_i: &[f64; 3], down_i: &[f64; 3]) -> Result<UnitQuaternion<f64>, SimError> {
    let x = normalize(v_i).map_err(|_| bad("zero velocity"))?;
    let z0 = sub(down_i, &scale(&x, dot(down_i, &x)));
    // vertical flight: any horizontal direction will do for z_w
    let z = match normalize(&z0) {
        Ok(z) => z,
        Err(_) => normalize(&quatdyn_rot::vector::any_perpendicular(&x)).map_err(|_| bad("zero velocity"))?,
    };
    let y = cross(&z, &x);
    let m = [[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]];
    Ok(UnitQuaternion::from_matrix_unchecked(&m))
}
