//! The scenario file's schema: serde types, one per table, with an enum for every model choice and units
//! parsed into SI as the values are read (`units`). What the types cannot say — ranges, combinations of
//! tables — is `validate`'s; what the engine is built from is `build`'s.

use serde::{Deserialize, Serialize};

use crate::entry::{Integrator, Stop};
use crate::units::*;

pub use super::coefficient::{CoefficientTable, CoefficientValue, TableValues};

pub use super::choice::*;

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<String>,
    #[serde(default)]
    pub vehicle: VehicleSection,
    /// The re-entry study's start, relative to the air (default when there is no `[initial]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub entry: Option<EntrySection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attitude: Option<AttitudeSection>,
    /// Any vehicle's start, relative to the Earth in local NED; replaces `[entry]` and `[attitude]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialSection>,
    #[serde(default)]
    pub atmosphere: AtmosphereSection,
    #[serde(default)]
    pub earth: EarthSection,
    #[serde(default)]
    pub aerodynamics: AeroSection,
    #[serde(default)]
    pub integrator: IntegratorSection,
    #[serde(default)]
    pub stop: StopSection,
    #[serde(default)]
    pub output: OutputSection,
    /// A Monte Carlo study's `[montecarlo]` and `[dispersion.NAME]` tables: read by `quatdyn.montecarlo`,
    /// carried here so a study file is also a runnable scenario (its nominal); never written back.
    #[serde(default, skip_serializing)]
    pub montecarlo: Option<toml::Table>,
    #[serde(default, skip_serializing)]
    pub dispersion: Option<toml::Table>,
}

/// A sphere-cone (the default `model`): a preset (`empty`, `window`, `warhead`) and/or explicit geometry, explicit
/// sections replacing the preset's. Or `model = "rigid"`: mass properties and reference lengths, no geometry.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSection {
    /// "sphere-cone" (default) or "rigid".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<VehicleModel>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<Preset>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geometry: Option<GeometrySection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shell: Option<ShellSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<LayerSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<WindowSection>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub component: Vec<ComponentSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_offset: Option<CgOffsetSection>,
    /// Rigid vehicle: mass, CG in body axes, inertia about the CG, aerodynamic reference area and lengths.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<Mass>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg: Option<[Length; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<InertiaSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_area: Option<Area>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_span: Option<Length>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_chord: Option<Length>,
}

/// Moments and products of inertia about the CG in body axes. Products as I_xy = ∫ x y dm: the tensor's
/// off-diagonal entries are −I_xy, −I_yz, −I_xz (CONVENTIONS.md).
#[derive(Clone, Copy, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaSection {
    pub xx: Inertia,
    pub yy: Inertia,
    pub zz: Inertia,
    #[serde(default = "zero_inertia")]
    pub xy: Inertia,
    #[serde(default = "zero_inertia")]
    pub yz: Inertia,
    #[serde(default = "zero_inertia")]
    pub xz: Inertia,
}

fn zero_inertia() -> Inertia {
    Inertia(0.0)
}

impl InertiaSection {
    /// The inertia tensor J (kg·m²).
    #[must_use]
    pub fn tensor(&self) -> [[f64; 3]; 3] {
        let (xy, yz, xz) = (self.xy.0, self.yz.0, self.xz.0);
        [[self.xx.0, -xy, -xz], [-xy, self.yy.0, -yz], [-xz, -yz, self.zz.0]]
    }
}

/// `[initial]`: a start relative to the Earth (see [`InitialState`](crate::entry::InitialState)).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialSection {
    pub latitude: Angle,
    pub longitude: Angle,
    pub altitude: Length,
    pub velocity_ned: [Speed; 3],
    pub yaw: Angle,
    pub pitch: Angle,
    pub roll: Angle,
    pub body_rates: [AngularRate; 3],
    pub body_rates_relative_to: RatesFrame,
    /// A rotation error δθ_b applied after yaw, pitch and roll (what `attitude.rotation_error` disperses for a
    /// start from `[initial]`).
    pub rotation_error: RotationErrorSection,
}

impl Default for InitialSection {
    fn default() -> Self {
        Self {
            latitude: Angle(0.0),
            longitude: Angle(0.0),
            altitude: Length(0.0),
            velocity_ned: [Speed(0.0); 3],
            yaw: Angle(0.0),
            pitch: Angle(0.0),
            roll: Angle(0.0),
            body_rates: [AngularRate(0.0); 3],
            body_rates_relative_to: RatesFrame::Inertial,
            rotation_error: RotationErrorSection::default(),
        }
    }
}

/// A lateral shift of the built vehicle's CG in the body y–z plane, inertia about the CG unchanged: the
/// manufacturing asymmetry a Monte Carlo study disperses (the resolved scenario always writes it).
#[derive(Clone, Copy, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct CgOffsetSection {
    pub y: Length,
    pub z: Length,
}

impl Default for CgOffsetSection {
    fn default() -> Self {
        Self { y: Length(0.0), z: Length(0.0) }
    }
}

/// A rotation vector in body axes applied after the three attitude angles (see [`InitialAttitude`](crate::entry::InitialAttitude)).
#[derive(Clone, Copy, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RotationErrorSection {
    pub x: Angle,
    pub y: Angle,
    pub z: Angle,
}

impl Default for RotationErrorSection {
    fn default() -> Self {
        Self { x: Angle(0.0), y: Angle(0.0), z: Angle(0.0) }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySection {
    pub half_angle: Angle,
    pub base_radius: Length,
    pub nose_radius: Length,
}

/// Heat shield: `thickness` for a uniform shell, or `thickness_nose` and `thickness_base` for a linear taper.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ShellSection {
    pub density: Density,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness: Option<Length>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness_nose: Option<Length>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness_base: Option<Length>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LayerSection {
    pub density: Density,
    pub thickness: Length,
}

/// The radar-fuze window: slant distances from the cone's virtual apex, azimuths about +x_b from +y_b.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WindowSection {
    pub slant_start: Length,
    pub slant_end: Length,
    pub azimuth_start: Angle,
    pub azimuth_end: Angle,
    pub density: Density,
    pub thickness: Length,
    /// The radar fuze's boresight in body axes (default: the window's outward normal at its middle azimuth).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boresight: Option<[f64; 3]>,
    /// A fuze range: the summary gives the altitude and time where the boresight's slant range first reaches it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuze_range: Option<Length>,
}

/// An internal component: `shape` = "cylinder" (radius, length), "cone" (base_radius, length; apex forward) or
/// "lumped" (axial_inertia, transverse_inertia); `station` is its CG's distance aft of the nose tip.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ComponentSection {
    pub name: String,
    pub shape: ComponentShape,
    pub mass: Mass,
    pub station: Length,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<Length>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_radius: Option<Length>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<Length>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_inertia: Option<Inertia>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transverse_inertia: Option<Inertia>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EntrySection {
    pub altitude: Length,
    pub speed: Speed,
    pub flight_path_angle: Angle,
    pub heading: Angle,
    pub latitude: Angle,
    pub longitude: Angle,
}

impl Default for EntrySection {
    fn default() -> Self {
        Self {
            altitude: Length(120e3),
            speed: Speed(7e3),
            flight_path_angle: Angle((-25f64).to_radians()),
            heading: Angle(90f64.to_radians()),
            latitude: Angle(10f64.to_radians()),
            longitude: Angle((-150f64).to_radians()),
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AttitudeSection {
    pub total_angle_of_attack: Angle,
    pub plane: Angle,
    pub roll: Angle,
    pub spin_rate: AngularRate,
    pub pitch_rate: AngularRate,
    pub yaw_rate: AngularRate,
    pub rotation_error: RotationErrorSection,
}

impl Default for AttitudeSection {
    fn default() -> Self {
        Self {
            total_angle_of_attack: Angle(10f64.to_radians()),
            plane: Angle(0.0),
            roll: Angle(0.0),
            spin_rate: AngularRate(2.0 * core::f64::consts::TAU),
            pitch_rate: AngularRate(0.0),
            yaw_rate: AngularRate(0.0),
            rotation_error: RotationErrorSection::default(),
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AtmosphereSection {
    pub model: AtmosphereModel,
    pub density_scale: f64,
    pub rho0: Density,
    pub scale_height: Length,
    pub temperature: Temperature,
    /// A steady wind (air velocity relative to the Earth), local NED.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_ned: Option<[Speed; 3]>,
    /// A wind varying with altitude, linear between the points and clamped outside them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_profile: Option<WindProfileSection>,
}

impl Default for AtmosphereSection {
    fn default() -> Self {
        Self {
            model: AtmosphereModel::Ussa76,
            density_scale: 1.0,
            rho0: Density(1.225),
            scale_height: Length(7200.0),
            temperature: Temperature(288.15),
            wind_ned: None,
            wind_profile: None,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WindProfileSection {
    pub altitude: Vec<Length>,
    pub north: Vec<Speed>,
    pub east: Vec<Speed>,
    pub down: Vec<Speed>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EarthSection {
    /// The sphere takes `radius`.
    pub model: EarthModel,
    pub rotating: bool,
    /// "j2" (the default), "j4", "point" or "none" on a round Earth; on the flat Earth only "none" (no gravity),
    /// which sets g to 0 — otherwise it has the uniform `g`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity: Option<GravityModel>,
    pub g: Acceleration,
    /// The sphere's radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius: Option<Length>,
    /// Overrides of the gravity model's μ and J2 (EGM96's by default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mu: Option<GravitationalParameter>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub j2: Option<f64>,
}

impl Default for EarthSection {
    fn default() -> Self {
        Self {
            model: EarthModel::Wgs84,
            rotating: true,
            gravity: None,
            g: Acceleration(9.806_65),
            radius: None,
            mu: None,
            j2: None,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AeroSection {
    pub model: AeroModel,
    pub cp_max: CpMaxSetting,
    pub pitch_damping: PitchDampingSetting,
    /// C_lp per radian.
    pub roll_damping: f64,
    /// For "constant-drag".
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drag_coefficient: Option<f64>,
    // `model = "coefficients"` (see [`crate::coefficients`]); absent ones are zero.
    #[serde(rename = "C_D", default, skip_serializing_if = "Option::is_none")]
    pub c_d: Option<CoefficientValue>,
    #[serde(rename = "C_Y", default, skip_serializing_if = "Option::is_none")]
    pub c_y: Option<CoefficientValue>,
    #[serde(rename = "C_L", default, skip_serializing_if = "Option::is_none")]
    pub c_lift: Option<CoefficientValue>,
    #[serde(rename = "C_l", default, skip_serializing_if = "Option::is_none")]
    pub c_roll: Option<CoefficientValue>,
    #[serde(rename = "C_m", default, skip_serializing_if = "Option::is_none")]
    pub c_m: Option<CoefficientValue>,
    #[serde(rename = "C_n", default, skip_serializing_if = "Option::is_none")]
    pub c_n: Option<CoefficientValue>,
    #[serde(rename = "C_L_alpha", default, skip_serializing_if = "Option::is_none")]
    pub c_lift_alpha: Option<CoefficientValue>,
    #[serde(rename = "C_Y_beta", default, skip_serializing_if = "Option::is_none")]
    pub c_y_beta: Option<CoefficientValue>,
    #[serde(rename = "C_m_alpha", default, skip_serializing_if = "Option::is_none")]
    pub c_m_alpha: Option<CoefficientValue>,
    #[serde(rename = "C_n_beta", default, skip_serializing_if = "Option::is_none")]
    pub c_n_beta: Option<CoefficientValue>,
    #[serde(rename = "C_lp", default, skip_serializing_if = "Option::is_none")]
    pub c_lp: Option<CoefficientValue>,
    #[serde(rename = "C_mq", default, skip_serializing_if = "Option::is_none")]
    pub c_mq: Option<CoefficientValue>,
    #[serde(rename = "C_nr", default, skip_serializing_if = "Option::is_none")]
    pub c_nr: Option<CoefficientValue>,
}

impl AeroSection {
    /// Whether any coefficient of `model = "coefficients"` is given.
    pub(crate) fn has_coefficients(&self) -> bool {
        [
            &self.c_d,
            &self.c_y,
            &self.c_lift,
            &self.c_roll,
            &self.c_m,
            &self.c_n,
            &self.c_lift_alpha,
            &self.c_y_beta,
            &self.c_m_alpha,
            &self.c_n_beta,
            &self.c_lp,
            &self.c_mq,
            &self.c_nr,
        ]
        .iter()
        .any(|c| c.is_some())
    }
}

impl Default for AeroSection {
    fn default() -> Self {
        Self {
            model: AeroModel::Newtonian,
            cp_max: CpMaxSetting::Stagnation,
            pitch_damping: PitchDampingSetting::Newtonian,
            roll_damping: 0.0,
            drag_coefficient: None,
            c_d: None,
            c_y: None,
            c_lift: None,
            c_roll: None,
            c_m: None,
            c_n: None,
            c_lift_alpha: None,
            c_y_beta: None,
            c_m_alpha: None,
            c_n_beta: None,
            c_lp: None,
            c_mq: None,
            c_nr: None,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorSection {
    pub method: IntegratorMethod,
    pub rtol: f64,
    pub atol: f64,
    pub max_step: Time,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step: Option<Time>,
    pub stabilization: Rate,
}

impl Default for IntegratorSection {
    fn default() -> Self {
        let d = Integrator::default();
        Self {
            method: IntegratorMethod::Dop853,
            rtol: d.rtol,
            atol: d.atol,
            max_step: Time(d.max_step),
            step: None,
            stabilization: Rate(d.stabilization),
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct StopSection {
    pub altitude: Length,
    pub time: Time,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mach: Option<f64>,
}

impl Default for StopSection {
    fn default() -> Self {
        let d = Stop::default();
        Self { altitude: Length(d.altitude), time: Time(d.time), mach: None }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSection {
    /// Sample interval of the written time series; "every_step" = false uses it.
    pub interval: Time,
    pub every_step: bool,
    pub formats: Vec<OutputFormat>,
}

impl Default for OutputSection {
    fn default() -> Self {
        Self { interval: Time(0.002), every_step: false, formats: vec![OutputFormat::Parquet, OutputFormat::Csv] }
    }
}
