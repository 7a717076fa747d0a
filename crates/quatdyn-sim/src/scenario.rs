//! TOML scenarios. Every dimensional value carries its unit ("120 km"); unknown keys, missing keys and bad
//! units are errors that name the key and line. Omitted sections take the defaults documented in
//! docs/reentry.md (the study's standard entry). [`Scenario::to_toml`] writes the scenario back with every
//! default filled in and the vehicle expanded to its geometry, in SI.

use serde::{Deserialize, Serialize};

use quatdyn_dyn::ode::Method;
use quatdyn_frames::eci::OMEGA_EARTH_WGS84;
use quatdyn_frames::gravity::ZonalGravity;

use crate::aero::{Aerodynamics, CpMax, NewtonianAero, PitchDamping};
use crate::atmosphere::Atmosphere;
use crate::entry::{Earth, EntryCase, EntryState, InitialAttitude, Integrator, Stop};
use crate::error::SimError;
use crate::units::*;
use crate::vehicle::{preset, Component, Layer, Shape, VehicleSpec, Window};

fn sc(msg: impl Into<String>) -> SimError {
    SimError::Scenario(msg.into())
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<String>,
    #[serde(default)]
    pub vehicle: VehicleSection,
    #[serde(default)]
    pub entry: EntrySection,
    #[serde(default)]
    pub attitude: AttitudeSection,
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

/// A preset (`empty`, `window`, `warhead`) and/or explicit geometry; explicit sections replace the preset's.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSection {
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
}

impl Default for AtmosphereSection {
    fn default() -> Self {
        Self {
            model: "ussa76".into(),
            density_scale: 1.0,
            rho0: Density(1.225),
            scale_height: Length(7200.0),
            temperature: Temperature(288.15),
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EarthSection {
    /// "wgs84" or "flat".
    pub model: String,
    pub rotating: bool,
    /// "j2", "j4", "point" or "none" (WGS-84); the flat Earth uses `g`.
    pub gravity: String,
    pub g: Acceleration,
}

impl Default for EarthSection {
    fn default() -> Self {
        Self { model: "wgs84".into(), rotating: true, gravity: "j2".into(), g: Acceleration(9.806_65) }
    }
}

/// A number or a keyword.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum NumberOr {
    Number(f64),
    Keyword(String),
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AeroSection {
    /// "newtonian" or "constant-drag".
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
}

impl Default for AeroSection {
    fn default() -> Self {
        Self {
            model: "newtonian".into(),
            cp_max: NumberOr::Keyword("stagnation".into()),
            pitch_damping: NumberOr::Keyword("newtonian".into()),
            roll_damping: 0.0,
            drag_coefficient: None,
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

    /// The runnable case (vehicle built, models chosen); `case` overrides the vehicle with a preset.
    pub fn to_case(&self, case: Option<&str>) -> Result<EntryCase, SimError> {
        let spec = self.vehicle_spec(case)?;
        let mut vehicle = spec.build().map_err(|e| sc(format!("vehicle '{}': {e}", spec.name)))?;
        if let Some(o) = self.vehicle.cg_offset {
            if !(o.y.0.is_finite() && o.z.0.is_finite()) {
                return Err(sc("vehicle.cg_offset must be finite"));
            }
            vehicle.mass = vehicle.mass.translated([0.0, o.y.0, o.z.0]);
        }
        let a = &self.aerodynamics;
        one_of("aerodynamics.model", &a.model, &["newtonian", "constant-drag"])?;
        let aero = if a.model == "newtonian" {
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
                NewtonianAero::new(spec.shape, cp, pd, a.roll_damping).map_err(|e| sc(format!("aerodynamics: {e}")))?,
            )
        } else {
            let cd = a
                .drag_coefficient
                .ok_or_else(|| sc("aerodynamics: model \"constant-drag\" needs `drag_coefficient`"))?;
            if !(cd.is_finite() && cd > 0.0) {
                return Err(sc("aerodynamics.drag_coefficient must be positive"));
            }
            Aerodynamics::ConstantDrag { drag_coefficient: cd, reference_area: spec.shape.reference_area() }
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
        let e = &self.earth;
        one_of("earth.model", &e.model, &["wgs84", "flat"])?;
        let earth = if e.model == "wgs84" {
            one_of("earth.gravity", &e.gravity, &["j2", "j4", "point", "none"])?;
            let gravity = match e.gravity.as_str() {
                "j2" => Some(ZonalGravity::j2()),
                "j4" => Some(ZonalGravity::j4()),
                "point" => Some(ZonalGravity::point_mass()),
                _ => None,
            };
            Earth::Ellipsoid { gravity, rotation_rate: if e.rotating { OMEGA_EARTH_WGS84 } else { 0.0 } }
        } else {
            if e.rotating {
                return Err(sc("earth: the flat Earth does not rotate; set rotating = false"));
            }
            if !(e.g.0.is_finite() && e.g.0 >= 0.0) {
                return Err(sc("earth.g must be >= 0"));
            }
            Earth::Flat { g: e.g.0 }
        };
        let en = &self.entry;
        let entry = EntryState {
            altitude: en.altitude.0,
            speed: en.speed.0,
            flight_path_angle: en.flight_path_angle.0,
            heading: en.heading.0,
            latitude: en.latitude.0,
            longitude: en.longitude.0,
        };
        let t = &self.attitude;
        let attitude = InitialAttitude {
            alpha_total: t.total_angle_of_attack.0,
            alpha_plane: t.plane.0,
            roll: t.roll.0,
            rotation_error_b: quatdyn_rot::Vec3([t.rotation_error.x.0, t.rotation_error.y.0, t.rotation_error.z.0]),
            omega_b: quatdyn_rot::Vec3([t.spin_rate.0, t.pitch_rate.0, t.yaw_rate.0]),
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
        let case = EntryCase { vehicle, aero, atmosphere, earth, entry, attitude, stop, integrator, output_dt };
        case.validate().map_err(|e| match e {
            SimError::BadParameter(m) => sc(m),
            other => sc(other.to_string()),
        })?;
        Ok(case)
    }

    /// This scenario with the vehicle expanded to its geometry (for `case`, when given) and every default
    /// written out, in SI units.
    pub fn to_toml(&self, case: Option<&str>) -> Result<String, SimError> {
        let spec = self.vehicle_spec(case)?;
        let mut s = self.clone();
        s.vehicle = VehicleSection {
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
        };
        toml::to_string(&s).map_err(|e| sc(format!("cannot write the scenario: {e}")))
    }
}
