//! TOML scenarios. Every dimensional value carries its unit ("120 km"); unknown keys, missing keys and bad
//! units are errors that name the key and line. Omitted sections take the defaults documented in
//! docs/reentry.md (the study's standard entry). [`Scenario::to_toml`] writes the scenario back with every
//! default filled in and the vehicle expanded to its geometry, in SI.

use quatdyn_rot::display::G;
use serde::{Deserialize, Serialize};

use quatdyn_dyn::ode::Method;
use quatdyn_frames::eci::OMEGA_EARTH_WGS84;
use quatdyn_frames::gravity::ZonalGravity;

use crate::aero::{Aerodynamics, CpMax, NewtonianAero, PitchDamping};
use crate::atmosphere::Atmosphere;
use crate::coefficients::{Coefficient, CoefficientAero, Reference};
use crate::entry::{Earth, EntryCase, EntryState, InitialAttitude, InitialState, Integrator, Start, Stop, Wind};
use crate::error::SimError;
use crate::units::*;
use crate::vehicle::{preset, Component, Layer, Shape, Vehicle, VehicleSpec, Window};
use quatdyn_dyn::mass::MassProperties;

fn sc(msg: impl Into<String>) -> SimError {
    SimError::Scenario(msg.into())
}

/// A model's parameter error as a scenario error: its message already names the scenario key.
fn rekey(e: SimError) -> SimError {
    match e {
        SimError::BadParameter(m) => sc(m),
        other => other,
    }
}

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
    pub model: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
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

/// `[initial]`: a start relative to the Earth (see [`InitialState`]).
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
    /// "inertial" or "earth".
    pub body_rates_relative_to: String,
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
            body_rates_relative_to: "inertial".into(),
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

/// A rotation vector in body axes applied after the three attitude angles (see [`InitialAttitude`]).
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
    pub shape: String,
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
    /// "ussa76" or "exponential".
    pub model: String,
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
            model: "ussa76".into(),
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
    /// "wgs84", "sphere" (with `radius`) or "flat".
    pub model: String,
    pub rotating: bool,
    /// "j2" (the default), "j4", "point" or "none" on a round Earth; on the flat Earth only "none" (no gravity),
    /// which sets g to 0 — otherwise it has the uniform `g`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity: Option<String>,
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
            model: "wgs84".into(),
            rotating: true,
            gravity: None,
            g: Acceleration(9.806_65),
            radius: None,
            mu: None,
            j2: None,
        }
    }
}

/// A number or a keyword.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum NumberOr {
    Number(f64),
    Keyword(String),
}

/// A coefficient in a scenario: a number, or a table in Mach (and angle of attack).
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(untagged)]
pub enum CoefficientValue {
    Constant(f64),
    Table(CoefficientTable),
}

// by hand rather than untagged, so a bad table says what is wrong in it instead of "did not match any variant"
impl<'de> Deserialize<'de> for CoefficientValue {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        match toml::Value::deserialize(d)? {
            toml::Value::Float(x) => Ok(CoefficientValue::Constant(x)),
            toml::Value::Integer(i) => Ok(CoefficientValue::Constant(i as f64)),
            toml::Value::Table(t) => CoefficientTable::from_toml(t).map(CoefficientValue::Table).map_err(D::Error::custom),
            other => Err(D::Error::custom(format!(
                "expected a number or a table {{ mach = [...], values = [...] }} (optionally with alpha), got {}",
                other.type_str()
            ))),
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CoefficientTable {
    pub mach: Vec<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<Vec<Angle>>,
    pub values: TableValues,
}

impl CoefficientTable {
    /// The table read entry by entry, so that an error names the entry and what is wrong with it ("alpha: 0
    /// needs a unit, e.g. "0 deg"", "mach is dimensionless: …") rather than serde's innermost type message.
    fn from_toml(t: toml::Table) -> Result<Self, String> {
        if let Some(k) = t.keys().find(|k| !["mach", "alpha", "values"].contains(&k.as_str())) {
            return Err(format!("unknown entry `{k}` in the coefficient table (expected mach, alpha and values)"));
        }
        let array = |key: &str| -> Result<Vec<toml::Value>, String> {
            match t.get(key) {
                Some(toml::Value::Array(a)) => Ok(a.clone()),
                Some(other) => Err(format!("{key} must be an array, got a {}", other.type_str())),
                None => Err(format!("the coefficient table needs `{key}`")),
            }
        };
        let number = |key: &str, v: &toml::Value| -> Result<f64, String> {
            match v {
                toml::Value::Float(x) => Ok(*x),
                toml::Value::Integer(i) => Ok(*i as f64),
                toml::Value::String(s) if key == "mach" => {
                    Err(format!("mach is dimensionless: write plain numbers, got \"{s}\""))
                }
                toml::Value::String(s) => {
                    Err(format!("{key} holds the string \"{s}\": coefficients are plain numbers"))
                }
                other => Err(format!("{key} holds a {}: expected plain numbers", other.type_str())),
            }
        };
        let mach = array("mach")?.iter().map(|v| number("mach", v)).collect::<Result<Vec<_>, _>>()?;
        let alpha = match t.get("alpha") {
            None => None,
            Some(_) => Some(
                array("alpha")?
                    .iter()
                    .map(|v| match v {
                        toml::Value::String(s) => parse_quantity(s, Dim::Angle).map(Angle).map_err(|e| format!("alpha: {e}")),
                        toml::Value::Float(_) | toml::Value::Integer(_) => {
                            Err(format!("alpha: {v} needs a unit: write it as a string, e.g. \"{v} deg\""))
                        }
                        other => Err(format!("alpha holds a {}: expected angles such as \"5 deg\"", other.type_str())),
                    })
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        };
        let rows = array("values")?;
        let values = if rows.iter().all(|v| matches!(v, toml::Value::Array(_))) && !rows.is_empty() {
            TableValues::Two(
                rows.iter()
                    .map(|row| match row {
                        toml::Value::Array(r) => r.iter().map(|v| number("values", v)).collect(),
                        _ => unreachable!("checked above"),
                    })
                    .collect::<Result<Vec<_>, _>>()?,
            )
        } else if rows.iter().any(|v| matches!(v, toml::Value::Array(_))) {
            return Err("values mixes numbers and rows: give one number per Mach number, or one row per Mach \
                        number (with alpha)"
                .into());
        } else {
            TableValues::One(rows.iter().map(|v| number("values", v)).collect::<Result<_, _>>()?)
        };
        Ok(CoefficientTable { mach, alpha, values })
    }
}

/// One value per Mach number, or one row (per angle of attack) per Mach number.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum TableValues {
    One(Vec<f64>),
    Two(Vec<Vec<f64>>),
}

impl CoefficientValue {
    fn to_coefficient(&self, key: &str) -> Result<Coefficient, SimError> {
        let c = match self {
            CoefficientValue::Constant(c) => Coefficient::Constant(*c),
            CoefficientValue::Table(t) => match (&t.alpha, &t.values) {
                (None, TableValues::One(v)) => Coefficient::Mach { mach: t.mach.clone(), values: v.clone() },
                (Some(a), TableValues::Two(v)) => Coefficient::MachAlpha {
                    mach: t.mach.clone(),
                    alpha: a.iter().map(|a| a.0).collect(),
                    values: v.clone(),
                },
                (None, TableValues::Two(_)) => {
                    return Err(sc(format!("{key}: rows of values need an `alpha` axis")));
                }
                (Some(_), TableValues::One(_)) => {
                    return Err(sc(format!("{key}: with an `alpha` axis, values are one row per Mach number")));
                }
            },
        };
        c.validate(key).map_err(rekey)?;
        Ok(c)
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AeroSection {
    /// "newtonian", "constant-drag", "coefficients" or "none".
    pub model: String,
    /// "stagnation" (at the flight Mach number) or a number (2 = Newton).
    pub cp_max: NumberOr,
    /// "newtonian" or a C_mq + C_mα̇ per radian.
    pub pitch_damping: NumberOr,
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
    fn any(&self) -> bool {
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

    fn to_aero(&self) -> Result<CoefficientAero, SimError> {
        let c = |v: &Option<CoefficientValue>, k: &str| {
            v.as_ref().map_or(Ok(Coefficient::Constant(0.0)), |v| v.to_coefficient(&format!("aerodynamics.{k}")))
        };
        Ok(CoefficientAero {
            c_d: c(&self.c_d, "C_D")?,
            c_y: c(&self.c_y, "C_Y")?,
            c_lift: c(&self.c_lift, "C_L")?,
            c_roll: c(&self.c_roll, "C_l")?,
            c_m: c(&self.c_m, "C_m")?,
            c_n: c(&self.c_n, "C_n")?,
            c_lift_alpha: c(&self.c_lift_alpha, "C_L_alpha")?,
            c_y_beta: c(&self.c_y_beta, "C_Y_beta")?,
            c_m_alpha: c(&self.c_m_alpha, "C_m_alpha")?,
            c_n_beta: c(&self.c_n_beta, "C_n_beta")?,
            c_lp: c(&self.c_lp, "C_lp")?,
            c_mq: c(&self.c_mq, "C_mq")?,
            c_nr: c(&self.c_nr, "C_nr")?,
        })
    }
}

impl Default for AeroSection {
    fn default() -> Self {
        Self {
            model: "newtonian".into(),
            cp_max: NumberOr::Keyword("stagnation".into()),
            pitch_damping: NumberOr::Keyword("newtonian".into()),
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
    /// "dop853", "rk45", "rk4" or "rkmk4".
    pub method: String,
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
            method: "dop853".into(),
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
    /// Any of "parquet", "csv".
    pub formats: Vec<String>,
}

impl Default for OutputSection {
    fn default() -> Self {
        Self { interval: Time(0.002), every_step: false, formats: vec!["parquet".into(), "csv".into()] }
    }
}

fn one_of(key: &str, value: &str, allowed: &[&str]) -> Result<(), SimError> {
    if allowed.contains(&value) {
        Ok(())
    } else {
        Err(sc(format!("{key} = \"{value}\" is not one of {}", allowed.join(", "))))
    }
}

impl Scenario {
    /// Parses and validates a scenario (the whole conversion is tried, so errors surface here).
    pub fn from_toml(text: &str) -> Result<Self, SimError> {
        let s: Scenario = toml::from_str(text).map_err(|e| sc(e.to_string().trim_end().to_string()))?;
        s.to_case(None)?;
        Ok(s)
    }

    /// The vehicle spec of this scenario, or of the preset `case` when given (which replaces the vehicle).
    pub fn vehicle_spec(&self, case: Option<&str>) -> Result<VehicleSpec, SimError> {
        let v = &self.vehicle;
        if let Some(c) = case {
            return preset(c).map_err(|e| sc(e.to_string()));
        }
        let mut spec = match (&v.preset, &v.geometry, &v.shell) {
            (Some(p), _, _) => {
                preset(p).map_err(|_| sc(format!("vehicle.preset = \"{p}\" is not one of empty, window, warhead")))?
            }
            (None, Some(_), Some(_)) => preset("empty")?,
            // nothing about the vehicle: the study's warhead; a name, base, window or component alone describe a
            // vehicle of their own, which needs its geometry
            (None, None, None)
                if v.name.is_none() && v.base.is_none() && v.window.is_none() && v.component.is_empty() =>
            {
                preset("warhead")?
            }
            (None, _, _) => {
                return Err(sc("vehicle: without a preset both [vehicle.geometry] and [vehicle.shell] are required"));
            }
        };
        if v.preset.is_none() && v.geometry.is_some() {
            spec.window = None;
            spec.components.clear();
            spec.base = None;
        }
        if let Some(n) = &v.name {
            spec.name = n.clone();
        } else if v.preset.is_none() && v.geometry.is_some() {
            spec.name = "custom".into();
        }
        if let Some(g) = &v.geometry {
            spec.shape = crate::aero::SphereCone::new(g.half_angle.0, g.base_radius.0, g.nose_radius.0)
                .map_err(|e| sc(format!("vehicle.geometry: {e}")))?;
        }
        if let Some(s) = &v.shell {
            let (tn, tb) = match (s.thickness, s.thickness_nose, s.thickness_base) {
                (Some(t), None, None) => (t.0, t.0),
                (None, Some(n), Some(b)) => (n.0, b.0),
                _ => {
                    return Err(sc(
                        "vehicle.shell: give either `thickness` or both `thickness_nose` and `thickness_base`",
                    ));
                }
            };
            spec.shell_nose = Layer { density: s.density.0, thickness: tn };
            spec.shell_base = Layer { density: s.density.0, thickness: tb };
        }
        if let Some(b) = &v.base {
            spec.base = Some(Layer { density: b.density.0, thickness: b.thickness.0 });
        }
        if let Some(w) = &v.window {
            spec.window = Some(Window {
                slant: (w.slant_start.0, w.slant_end.0),
                azimuth: (w.azimuth_start.0, w.azimuth_end.0),
                layer: Layer { density: w.density.0, thickness: w.thickness.0 },
                boresight_b: w.boresight,
                fuze_range: w.fuze_range.map(|r| r.0),
            });
        }
        if !v.component.is_empty() {
            spec.components.clear();
            for (i, c) in v.component.iter().enumerate() {
                let key = format!("vehicle.component[{i}] ('{}')", c.name);
                let need = |o: Option<Length>, what: &str| {
                    o.map(|l| l.0).ok_or_else(|| sc(format!("{key}: shape \"{}\" needs `{what}`", c.shape)))
                };
                let shape = match c.shape.as_str() {
                    "cylinder" => {
                        Shape::Cylinder { radius: need(c.radius, "radius")?, length: need(c.length, "length")? }
                    }
                    "cone" => Shape::Cone {
                        base_radius: need(c.base_radius, "base_radius")?,
                        length: need(c.length, "length")?,
                    },
                    "lumped" => Shape::Lumped {
                        axial: c
                            .axial_inertia
                            .map(|x| x.0)
                            .ok_or_else(|| sc(format!("{key}: \"lumped\" needs `axial_inertia`")))?,
                        transverse: c
                            .transverse_inertia
                            .map(|x| x.0)
                            .ok_or_else(|| sc(format!("{key}: \"lumped\" needs `transverse_inertia`")))?,
                    },
                    other => {
                        return Err(sc(format!("{key}: shape = \"{other}\" is not one of cylinder, cone, lumped")));
                    }
                };
                spec.components.push(Component { name: c.name.clone(), mass: c.mass.0, station: c.station.0, shape });
            }
        }
        Ok(spec)
    }

    /// Whether the vehicle is `model = "rigid"` (after checking the model name).
    pub fn is_rigid(&self) -> Result<bool, SimError> {
        match self.vehicle.model.as_deref() {
            None | Some("sphere-cone") => Ok(false),
            Some("rigid") => Ok(true),
            Some(m) => Err(sc(format!("vehicle.model = \"{m}\" is not one of sphere-cone, rigid"))),
        }
    }

    /// The vehicle's name (the preset `case` when given).
    pub fn vehicle_name(&self, case: Option<&str>) -> Result<String, SimError> {
        if case.is_none() && self.is_rigid()? {
            return Ok(self.vehicle.name.clone().unwrap_or_else(|| "rigid".into()));
        }
        Ok(self.vehicle_spec(case)?.name)
    }

    /// The start altitude (m): `[initial]`'s or `[entry]`'s.
    #[must_use]
    pub fn start_altitude(&self) -> f64 {
        match (&self.initial, &self.entry) {
            (Some(i), _) => i.altitude.0,
            (None, Some(e)) => e.altitude.0,
            (None, None) => EntrySection::default().altitude.0,
        }
    }

    /// The rigid vehicle of `model = "rigid"`, with its reference lengths when given.
    fn rigid_vehicle(&self) -> Result<(Vehicle, Option<Reference>), SimError> {
        let v = &self.vehicle;
        let geometric = [
            ("preset", v.preset.is_some()),
            ("geometry", v.geometry.is_some()),
            ("shell", v.shell.is_some()),
            ("base", v.base.is_some()),
            ("window", v.window.is_some()),
            ("component", !v.component.is_empty()),
        ];
        if let Some((k, _)) = geometric.iter().find(|(_, given)| *given) {
            return Err(sc(format!(
                "vehicle.{k}: a rigid vehicle (model = \"rigid\") has no geometry; give mass, cg and inertia"
            )));
        }
        let mass = v.mass.ok_or_else(|| sc("vehicle.mass is missing: model = \"rigid\" needs it"))?.0;
        let inertia = v.inertia.ok_or_else(|| {
            sc("vehicle.inertia is missing: model = \"rigid\" needs it (xx, yy, zz; products xy, yz, xz)")
        })?;
        if !(mass.is_finite() && mass > 0.0) {
            return Err(sc(format!("vehicle.mass must be positive, got {} kg", G(mass))));
        }
        let mut cg = v.cg.map_or([0.0; 3], |c| [c[0].0, c[1].0, c[2].0]);
        // a CG offset shifts the given CG in the body y–z plane, as it shifts a sphere-cone's
        if let Some(o) = v.cg_offset {
            if !(o.y.0.is_finite() && o.z.0.is_finite()) {
                return Err(sc("vehicle.cg_offset must be finite"));
            }
            cg = [cg[0], cg[1] + o.y.0, cg[2] + o.z.0];
        }
        let mp = MassProperties::new(mass, cg, inertia.tensor())
            .map_err(|e| sc(format!("vehicle.inertia is not a valid inertia tensor: {e}")))?;
        let name = v.name.clone().unwrap_or_else(|| "rigid".into());
        let vehicle = Vehicle::rigid(&name, mp).map_err(|e| sc(format!("vehicle.inertia: {e}")))?;
        let reference = match (v.reference_area, v.reference_span, v.reference_chord) {
            (None, None, None) => None,
            (Some(a), b, c) => {
                // one length given stands for both (a body of revolution has b = c = d)
                let (b, c) = match (b, c) {
                    (Some(b), Some(c)) => (b.0, c.0),
                    (Some(x), None) | (None, Some(x)) => (x.0, x.0),
                    (None, None) => {
                        let d = (4.0 * a.0 / core::f64::consts::PI).sqrt();
                        (d, d)
                    }
                };
                let r = Reference { area: a.0, span: b, chord: c };
                r.validate().map_err(rekey)?;
                Some(r)
            }
            (None, _, _) => return Err(sc("vehicle: reference_span and reference_chord need `reference_area`")),
        };
        Ok((vehicle, reference))
    }

    fn vehicle_keys_for_rigid_only(&self) -> Result<(), SimError> {
        let v = &self.vehicle;
        let rigid_only = [
            ("mass", v.mass.is_some()),
            ("cg", v.cg.is_some()),
            ("inertia", v.inertia.is_some()),
            ("reference_area", v.reference_area.is_some()),
            ("reference_span", v.reference_span.is_some()),
            ("reference_chord", v.reference_chord.is_some()),
        ];
        match rigid_only.iter().find(|(_, given)| *given) {
            Some((k, _)) => Err(sc(format!(
                "vehicle.{k} belongs to model = \"rigid\"; a sphere-cone's mass properties come from its geometry"
            ))),
            None => Ok(()),
        }
    }

    /// The runnable case (vehicle built, models chosen); `case` overrides the vehicle with a preset.
    pub fn to_case(&self, case: Option<&str>) -> Result<EntryCase, SimError> {
        let rigid = case.is_none() && self.is_rigid()?;
        let (vehicle, spec, rigid_reference) = if rigid {
            let (v, r) = self.rigid_vehicle()?;
            (v, None, r)
        } else {
            if case.is_none() {
                self.vehicle_keys_for_rigid_only()?;
            }
            let spec = self.vehicle_spec(case)?;
            let mut vehicle = spec.build().map_err(|e| sc(format!("vehicle '{}': {e}", spec.name)))?;
            if let Some(o) = self.vehicle.cg_offset {
                if !(o.y.0.is_finite() && o.z.0.is_finite()) {
                    return Err(sc("vehicle.cg_offset must be finite"));
                }
                vehicle.mass = vehicle.mass.translated([0.0, o.y.0, o.z.0]);
            }
            (vehicle, Some(spec), None)
        };
        // a sphere-cone's reference: base area and diameter for span and chord alike
        let reference = match (&spec, rigid_reference) {
            (Some(sp), _) => Some(Reference {
                area: sp.shape.reference_area(),
                span: sp.shape.reference_length(),
                chord: sp.shape.reference_length(),
            }),
            (None, r) => r,
        };
        let a = &self.aerodynamics;
        one_of("aerodynamics.model", &a.model, &["newtonian", "constant-drag", "coefficients", "none"])?;
        if a.model != "coefficients" && a.any() {
            return Err(sc(format!(
                "aerodynamics: coefficients such as C_D belong to model = \"coefficients\", not \"{}\"",
                a.model
            )));
        }
        let need_reference = || {
            reference.ok_or_else(|| {
                sc(format!(
                    "aerodynamics.model = \"{}\" needs the vehicle's reference_area (and reference_span, \
                     reference_chord)",
                    a.model
                ))
            })
        };
        let aero = match a.model.as_str() {
            "newtonian" => {
                let Some(spec) = &spec else {
                    return Err(sc("aerodynamics.model = \"newtonian\" needs a sphere-cone; a rigid vehicle takes \
                         \"coefficients\", \"constant-drag\" or \"none\" in [aerodynamics]"));
                };
                let cp = match &a.cp_max {
                    NumberOr::Number(x) => CpMax::Fixed(*x),
                    NumberOr::Keyword(k) if k == "stagnation" => CpMax::Stagnation,
                    NumberOr::Keyword(k) => {
                        return Err(sc(format!("aerodynamics.cp_max = \"{k}\": expected \"stagnation\" or a number")))
                    }
                };
                let pd = match &a.pitch_damping {
                    NumberOr::Number(x) => PitchDamping::Coefficient(*x),
                    NumberOr::Keyword(k) if k == "newtonian" => PitchDamping::Newtonian,
                    NumberOr::Keyword(k) => {
                        return Err(sc(format!(
                            "aerodynamics.pitch_damping = \"{k}\": expected \"newtonian\" or a number"
                        )));
                    }
                };
                Aerodynamics::Newtonian(
                    NewtonianAero::new(spec.shape, cp, pd, a.roll_damping)
                        .map_err(|e| sc(format!("aerodynamics: {e}")))?,
                )
            }
            "constant-drag" => {
                let cd = a
                    .drag_coefficient
                    .ok_or_else(|| sc("aerodynamics: model \"constant-drag\" needs `drag_coefficient`"))?;
                if !(cd.is_finite() && cd > 0.0) {
                    return Err(sc("aerodynamics.drag_coefficient must be positive"));
                }
                Aerodynamics::ConstantDrag { drag_coefficient: cd, reference_area: need_reference()?.area }
            }
            "coefficients" => {
                Aerodynamics::Coefficients { coefficients: Box::new(a.to_aero()?), reference: need_reference()? }
            }
            // no aerodynamics: an all-zero coefficient set, so every load and column stays defined
            _ => Aerodynamics::Coefficients {
                coefficients: Box::default(),
                reference: reference.unwrap_or(Reference { area: 1.0, span: 1.0, chord: 1.0 }),
            },
        };
        let at = &self.atmosphere;
        one_of("atmosphere.model", &at.model, &["ussa76", "exponential"])?;
        let atmosphere = if at.model == "ussa76" {
            Atmosphere::Ussa76 { density_scale: at.density_scale }
        } else {
            Atmosphere::Exponential {
                rho0: at.rho0.0,
                scale_height: at.scale_height.0,
                temperature: at.temperature.0,
                density_scale: at.density_scale,
            }
        };
        let wind = match (&at.wind_ned, &at.wind_profile) {
            (None, None) => Wind::Calm,
            (Some(w), None) => Wind::Steady(quatdyn_rot::Vec3([w[0].0, w[1].0, w[2].0])),
            (None, Some(p)) => {
                let n = p.altitude.len();
                if [p.north.len(), p.east.len(), p.down.len()] != [n; 3] {
                    return Err(sc(format!(
                        "atmosphere.wind_profile: {n} altitudes but {} north, {} east and {} down values",
                        p.north.len(),
                        p.east.len(),
                        p.down.len()
                    )));
                }
                Wind::Profile {
                    altitude: p.altitude.iter().map(|h| h.0).collect(),
                    ned: (0..n).map(|k| quatdyn_rot::Vec3([p.north[k].0, p.east[k].0, p.down[k].0])).collect(),
                }
            }
            (Some(_), Some(_)) => {
                return Err(sc("atmosphere: give either wind_ned or [atmosphere.wind_profile], not both"));
            }
        };
        let e = &self.earth;
        one_of("earth.model", &e.model, &["wgs84", "sphere", "flat"])?;
        // `radius` is read by the sphere only; a file that switches `model` keeps it (the issue's own example)
        let earth = if e.model == "flat" {
            if e.rotating {
                return Err(sc("earth: the flat Earth does not rotate; set rotating = false"));
            }
            if !(e.g.0.is_finite() && e.g.0 >= 0.0) {
                return Err(sc("earth.g must be >= 0"));
            }
            if e.mu.is_some() || e.j2.is_some() {
                return Err(sc("earth: mu and j2 belong to a round Earth; the flat Earth uses `g`"));
            }
            match e.gravity.as_deref() {
                None => Earth::Flat { g: e.g.0 },
                Some("none") => Earth::Flat { g: 0.0 },
                Some(other) => {
                    return Err(sc(format!(
                        "earth.gravity = \"{other}\" belongs to a round Earth; the flat Earth has a uniform `g` \
                         (or gravity = \"none\" for none)"
                    )))
                }
            }
        } else {
            let gravity_model = e.gravity.as_deref().unwrap_or("j2");
            one_of("earth.gravity", gravity_model, &["j2", "j4", "point", "none"])?;
            let radius = match (e.model.as_str(), e.radius) {
                ("sphere", Some(r)) if r.0.is_finite() && r.0 > 0.0 => Some(r.0),
                ("sphere", Some(r)) => return Err(sc(format!("earth.radius must be positive, got {} m", G(r.0)))),
                ("sphere", None) => return Err(sc("earth.radius is missing: model = \"sphere\" needs it")),
                _ => None,
            };
            let mut gravity = match gravity_model {
                "j2" => Some(ZonalGravity::j2()),
                "j4" => Some(ZonalGravity::j4()),
                "point" => Some(ZonalGravity::point_mass()),
                _ => None,
            };
            if let Some(g) = gravity.as_mut() {
                if let Some(mu) = e.mu {
                    if !(mu.0.is_finite() && mu.0 > 0.0) {
                        return Err(sc("earth.mu must be positive"));
                    }
                    g.mu = mu.0;
                }
                if let Some(j2) = e.j2 {
                    if !j2.is_finite() {
                        return Err(sc("earth.j2 must be finite"));
                    }
                    g.j[0] = j2;
                }
                // the sphere's harmonics are referred to its own radius
                if let Some(r) = radius {
                    g.radius = r;
                }
            } else if e.mu.is_some() || e.j2.is_some() {
                return Err(sc("earth: mu and j2 need a gravity model (gravity = \"none\")"));
            }
            let rotation_rate = if e.rotating { OMEGA_EARTH_WGS84 } else { 0.0 };
            match radius {
                Some(radius) => Earth::Sphere { radius, gravity, rotation_rate },
                None => Earth::Ellipsoid { gravity, rotation_rate },
            }
        };
        let start = match (&self.initial, &self.entry, &self.attitude) {
            (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                return Err(sc("[initial] replaces [entry] and [attitude]: give one or the other"));
            }
            (Some(i), None, None) => {
                one_of("initial.body_rates_relative_to", &i.body_rates_relative_to, &["inertial", "earth"])?;
                let v = &i.velocity_ned;
                let w = &i.body_rates;
                Start::Initial(InitialState {
                    latitude: i.latitude.0,
                    longitude: i.longitude.0,
                    altitude: i.altitude.0,
                    velocity_ned: quatdyn_rot::Vec3([v[0].0, v[1].0, v[2].0]),
                    yaw: i.yaw.0,
                    pitch: i.pitch.0,
                    roll: i.roll.0,
                    body_rates: quatdyn_rot::Vec3([w[0].0, w[1].0, w[2].0]),
                    rates_relative_to_earth: i.body_rates_relative_to == "earth",
                    rotation_error_b: quatdyn_rot::Vec3([
                        i.rotation_error.x.0,
                        i.rotation_error.y.0,
                        i.rotation_error.z.0,
                    ]),
                })
            }
            (None, en, t) => {
                let en = en.clone().unwrap_or_default();
                let t = t.clone().unwrap_or_default();
                Start::Entry {
                    entry: EntryState {
                        altitude: en.altitude.0,
                        speed: en.speed.0,
                        flight_path_angle: en.flight_path_angle.0,
                        heading: en.heading.0,
                        latitude: en.latitude.0,
                        longitude: en.longitude.0,
                    },
                    attitude: InitialAttitude {
                        alpha_total: t.total_angle_of_attack.0,
                        alpha_plane: t.plane.0,
                        roll: t.roll.0,
                        rotation_error_b: quatdyn_rot::Vec3([
                            t.rotation_error.x.0,
                            t.rotation_error.y.0,
                            t.rotation_error.z.0,
                        ]),
                        omega_b: quatdyn_rot::Vec3([t.spin_rate.0, t.pitch_rate.0, t.yaw_rate.0]),
                    },
                }
            }
        };
        let st = &self.stop;
        let stop = Stop { altitude: st.altitude.0, time: st.time.0, mach: st.mach };
        let ig = &self.integrator;
        let method = Method::parse(&ig.method).ok_or_else(|| {
            sc(format!("integrator.method = \"{}\" is not one of dop853, rk45, rk4, rkmk4", ig.method))
        })?;
        let integrator = Integrator {
            method,
            rtol: ig.rtol,
            atol: ig.atol,
            max_step: ig.max_step.0,
            dt: ig.step.map(|s| s.0),
            stabilization: ig.stabilization.0,
        };
        let o = &self.output;
        for f in &o.formats {
            one_of("output.formats", f, &["parquet", "csv"])?;
        }
        let output_dt = if o.every_step { None } else { Some(o.interval.0) };
        let case = EntryCase { vehicle, aero, atmosphere, earth, wind, start, stop, integrator, output_dt };
        case.validate().map_err(|e| match e {
            SimError::BadParameter(m) => sc(m),
            other => sc(other.to_string()),
        })?;
        if let Aerodynamics::Coefficients { coefficients, .. } = &case.aero {
            coefficients.validate().map_err(rekey)?;
        }
        Ok(case)
    }

    /// This scenario with the vehicle expanded to its geometry (for `case`, when given) and every default
    /// written out, in SI units.
    pub fn to_toml(&self, case: Option<&str>) -> Result<String, SimError> {
        let mut s = self.clone();
        // the gravity in effect written out: a round Earth's model, or the flat Earth's g (0 for "none")
        if s.earth.model == "flat" {
            if s.earth.gravity.take().as_deref() == Some("none") {
                s.earth.g = Acceleration(0.0);
            }
        } else {
            s.earth.gravity.get_or_insert_with(|| "j2".into());
        }
        if s.initial.is_none() {
            s.entry.get_or_insert_with(EntrySection::default);
            s.attitude.get_or_insert_with(AttitudeSection::default);
        }
        if case.is_none() && self.is_rigid()? {
            let v = &mut s.vehicle;
            v.model = Some("rigid".into());
            v.name.get_or_insert_with(|| "rigid".into());
            v.cg.get_or_insert([Length(0.0); 3]);
            // written out, so that a Monte Carlo study can disperse it as for a sphere-cone
            v.cg_offset.get_or_insert_with(CgOffsetSection::default);
            return toml::to_string(&s).map_err(|e| sc(format!("cannot write the scenario: {e}")));
        }
        let spec = self.vehicle_spec(case)?;
        s.vehicle = VehicleSection {
            model: None,
            preset: None,
            name: Some(spec.name.clone()),
            geometry: Some(GeometrySection {
                half_angle: Angle(spec.shape.half_angle),
                base_radius: Length(spec.shape.base_radius),
                nose_radius: Length(spec.shape.nose_radius),
            }),
            shell: Some(ShellSection {
                density: Density(spec.shell_nose.density),
                thickness: None,
                thickness_nose: Some(Length(spec.shell_nose.thickness)),
                thickness_base: Some(Length(spec.shell_base.thickness)),
            }),
            base: spec.base.map(|b| LayerSection { density: Density(b.density), thickness: Length(b.thickness) }),
            window: spec.window.map(|w| WindowSection {
                slant_start: Length(w.slant.0),
                slant_end: Length(w.slant.1),
                azimuth_start: Angle(w.azimuth.0),
                azimuth_end: Angle(w.azimuth.1),
                density: Density(w.layer.density),
                thickness: Length(w.layer.thickness),
                boresight: w.boresight_b,
                fuze_range: w.fuze_range.map(Length),
            }),
            component: spec
                .components
                .iter()
                .map(|c| {
                    let mut cs = ComponentSection {
                        name: c.name.clone(),
                        shape: String::new(),
                        mass: Mass(c.mass),
                        station: Length(c.station),
                        radius: None,
                        base_radius: None,
                        length: None,
                        axial_inertia: None,
                        transverse_inertia: None,
                    };
                    match c.shape {
                        Shape::Cylinder { radius, length } => {
                            cs.shape = "cylinder".into();
                            cs.radius = Some(Length(radius));
                            cs.length = Some(Length(length));
                        }
                        Shape::Cone { base_radius, length } => {
                            cs.shape = "cone".into();
                            cs.base_radius = Some(Length(base_radius));
                            cs.length = Some(Length(length));
                        }
                        Shape::Lumped { axial, transverse } => {
                            cs.shape = "lumped".into();
                            cs.axial_inertia = Some(Inertia(axial));
                            cs.transverse_inertia = Some(Inertia(transverse));
                        }
                    }
                    cs
                })
                .collect(),
            cg_offset: Some(self.vehicle.cg_offset.unwrap_or_default()),
            ..VehicleSection::default()
        };
        toml::to_string(&s).map_err(|e| sc(format!("cannot write the scenario: {e}")))
    }
}
