//! Re-entry vehicles from geometry: a sphere-cone shell (tapered heat shield), a base plate, a radar-fuze
//! window and internal components. Mass properties come from the closed-form primitives of quatdyn-dyn,
//! placed in body axes (origin at the nose tip, x_b forward; see [`crate::aero`]); nothing is typed in.

use core::f64::consts::PI;

use quatdyn_dyn::mass::MassProperties;
use quatdyn_rot::display::G;
use quatdyn_rot::UnitQuaternion;

use crate::aero::SphereCone;
use crate::error::{bad, SimError};

/// A shell layer: material density (kg/m³) and thickness (m), thin-shell approximation (σ = ρ·t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layer {
    pub density: f64,
    pub thickness: f64,
}

impl Layer {
    #[must_use]
    pub fn areal_density(&self) -> f64 {
        self.density * self.thickness
    }
}

/// The radar-fuze window: a patch of the conical shell between slant distances `slant` (from the virtual
/// apex, m) and azimuths `azimuth` (rad, about +x_b from +y_b toward +z_b), replacing the shell there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    pub slant: (f64, f64),
    pub azimuth: (f64, f64),
    pub layer: Layer,
    /// The fuze's boresight in body axes; None: the window's outward normal at its middle azimuth.
    pub boresight_b: Option<[f64; 3]>,
    /// A fuze range (m): the summary gives the altitude and time where the boresight's slant range to the
    /// ground first falls to it.
    pub fuze_range: Option<f64>,
}

impl Window {
    /// The fuze boresight (unit, body axes): as set, or the cone's outward normal at the window's middle azimuth
    /// φ, n = (sin θ_c, cos θ_c cos φ, cos θ_c sin φ) for a cone of half-angle θ_c widening aft from a forward
    /// apex (the generator (−cos θ_c, sin θ_c e_r(φ)) is perpendicular to it).
    #[must_use]
    pub fn boresight(&self, cone_half_angle: f64) -> [f64; 3] {
        if let Some(b) = self.boresight_b {
            let n = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
            return [b[0] / n, b[1] / n, b[2] / n];
        }
        let phi = 0.5 * (self.azimuth.0 + self.azimuth.1);
        let (s, c) = cone_half_angle.sin_cos();
        [s, c * phi.cos(), c * phi.sin()]
    }
}

/// Shape of an internal component (its own axis along x_b).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Solid cylinder of radius and length (m).
    Cylinder { radius: f64, length: f64 },
    /// Solid cone with its apex forward: base radius and length (m).
    Cone { base_radius: f64, length: f64 },
    /// A lumped mass with its own principal moments about its CG (axial, transverse), kg·m².
    Lumped { axial: f64, transverse: f64 },
}

/// An internal component: mass (kg), the station of its CG (m aft of the nose tip) and its shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub name: String,
    pub mass: f64,
    pub station: f64,
    pub shape: Shape,
}

/// Geometry and materials of a vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleSpec {
    pub name: String,
    pub shape: SphereCone,
    /// Heat shield at the nose cap and at the base rim; the areal density varies linearly along the slant.
    pub shell_nose: Layer,
    pub shell_base: Layer,
    /// Flat base closure (None: open base).
    pub base: Option<Layer>,
    pub window: Option<Window>,
    pub components: Vec<Component>,
}

/// A built vehicle: its name, the geometry it was built from (None for a rigid body given by its mass
/// properties), the total mass properties in body axes and each part's.
#[derive(Clone, Debug)]
pub struct Vehicle {
    pub name: String,
    pub spec: Option<VehicleSpec>,
    pub mass: MassProperties,
    pub parts: Vec<(String, MassProperties)>,
}

impl Vehicle {
    /// A rigid body known only by its mass properties (`model = "rigid"`): the inertia must be a physical
    /// tensor (positive definite, principal moments obeying the triangle inequality), which
    /// [`MassProperties::new`] checks.
    pub fn rigid(name: &str, mass: MassProperties) -> Result<Self, SimError> {
        if mass.principal_axes().moments[0] <= 0.0 {
            return Err(bad("the inertia tensor is singular (a principal moment is zero)"));
        }
        Ok(Vehicle { name: name.to_string(), spec: None, mass, parts: vec![(name.to_string(), mass)] })
    }

    /// The sphere-cone geometry, if the vehicle was built from one.
    #[must_use]
    pub fn geometry(&self) -> Option<&SphereCone> {
        self.spec.as_ref().map(|s| &s.shape)
    }
}

/// Local primitive frame (symmetry axis +z) → body with +z_local = −x_b (apex forward), +x_local = +y_b.
fn q_b_apex_forward() -> UnitQuaternion<f64> {
    UnitQuaternion::from_matrix_unchecked(&[[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
}

/// Local primitive frame → body with +z_local = +x_b, +x_local = +y_b.
fn q_b_axis_forward() -> UnitQuaternion<f64> {
    UnitQuaternion::from_matrix_unchecked(&[[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
}

fn positive(name: &str, v: f64) -> Result<(), SimError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(format!("{name} must be finite and positive, got {}", G(v))))
    }
}

impl VehicleSpec {
    /// Builds the mass properties from the geometry.
    pub fn build(&self) -> Result<Vehicle, SimError> {
        let g = &self.shape;
        for (n, l) in [("shell (nose)", &self.shell_nose), ("shell (base)", &self.shell_base)] {
            positive(&format!("{n} density"), l.density)?;
            positive(&format!("{n} thickness"), l.thickness)?;
            if l.thickness >= g.base_radius {
                return Err(bad(format!(
                    "{n} thickness {} m is not below the base radius {} m",
                    l.thickness, g.base_radius
                )));
            }
        }
        let (s_t, s_b) = g.slant_range();
        let apex = [g.x_apex(), 0.0, 0.0];
        let q_af = q_b_apex_forward();
        let q_fw = q_b_axis_forward();
        // σ varies linearly along the slant of the cone; the nose cap carries the nose value
        let sigma_n = self.shell_nose.areal_density();
        let sigma_b = self.shell_base.areal_density();
        let sigma_at = |s: f64| sigma_n + (sigma_b - sigma_n) * (s - s_t) / (s_b - s_t);
        let mut parts: Vec<(String, MassProperties)> = Vec::new();
        if g.nose_radius > 0.0 {
            let cap = MassProperties::spherical_shell_zone(sigma_n, g.nose_radius, 0.0, PI / 2.0 - g.half_angle)?;
            parts.push(("nose cap".into(), cap.placed(&q_fw, [-g.nose_radius, 0.0, 0.0])));
        }
        let cone =
            MassProperties::conical_shell_patch_tapered(sigma_n, sigma_b, g.half_angle, s_t, s_b, 0.0, 2.0 * PI)?;
        let mut cone_b = cone.placed(&q_af, apex);
        if let Some(w) = &self.window {
            positive("window density", w.layer.density)?;
            positive("window thickness", w.layer.thickness)?;
            let (s1, s2) = w.slant;
            if !(s1 >= s_t && s2 <= s_b * (1.0 + 1e-12) && s2 > s1) {
                return Err(bad(format!(
                    "window slant range [{s1:.4}, {s2:.4}] m must lie on the cone, within [{s_t:.4}, {s_b:.4}] m from the apex"
                )));
            }
            let (a1, a2) = w.azimuth;
            if !(a1.is_finite() && a2.is_finite() && a2 > a1 && a2 - a1 <= 2.0 * PI) {
                return Err(bad("window azimuth span must satisfy 0 < end - start <= 360°"));
            }
            if let Some(b) = w.boresight_b {
                let n = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
                if !(n.is_finite() && n > 0.0) {
                    return Err(bad("window boresight must be a finite non-zero vector (body axes)"));
                }
            }
            if w.fuze_range.is_some_and(|r| !(r.is_finite() && r > 0.0)) {
                return Err(bad("window fuze_range must be positive"));
            }
            // body azimuth about +x_b is minus the local azimuth about +z_local = −x_b
            let cut = MassProperties::conical_shell_patch_tapered(
                sigma_at(s1),
                sigma_at(s2),
                g.half_angle,
                s1,
                s2,
                -a2,
                -a1,
            )?;
            cone_b = cone_b.subtract(&cut.placed(&q_af, apex))?;
            let win = MassProperties::conical_shell_patch(w.layer.areal_density(), g.half_angle, s1, s2, -a2, -a1)?;
            parts.push(("radar-fuze window".into(), win.placed(&q_af, apex)));
        }
        parts.insert(usize::from(g.nose_radius > 0.0), ("conical shell".into(), cone_b));
        if let Some(b) = &self.base {
            positive("base density", b.density)?;
            positive("base thickness", b.thickness)?;
            let m = b.areal_density() * g.reference_area();
            let disk = MassProperties::thin_disk(m, g.base_radius)?;
            parts.push(("base plate".into(), disk.placed(&q_fw, [g.x_base(), 0.0, 0.0])));
        }
        let length = g.length();
        for c in &self.components {
            positive(&format!("component '{}' mass", c.name), c.mass)?;
            if !(c.station.is_finite() && c.station > 0.0 && c.station < length) {
                return Err(bad(format!(
                    "component '{}' station {} m must lie inside the body (0, {length:.4}) m aft of the nose",
                    c.name, c.station
                )));
            }
            // the part must lie within the body: no wider than the base, fore and aft ends between nose and base
            let (r, fore, aft) = match c.shape {
                Shape::Cylinder { radius, length: l } => (radius, c.station - l / 2.0, c.station + l / 2.0),
                Shape::Cone { base_radius, length: l } => (base_radius, c.station - 0.75 * l, c.station + 0.25 * l),
                Shape::Lumped { .. } => (0.0, c.station, c.station),
            };
            if r > g.base_radius {
                return Err(bad(format!(
                    "component '{}' radius {r} m is wider than the body (base radius {} m)",
                    c.name, g.base_radius
                )));
            }
            if fore < 0.0 || aft > length {
                return Err(bad(format!(
                    "component '{}' spans stations {fore:.4} … {aft:.4} m, outside the body (0 … {length:.4} m)",
                    c.name
                )));
            }
            let x = -c.station;
            let mp = match c.shape {
                Shape::Cylinder { radius, length: l } => {
                    positive(&format!("component '{}' radius", c.name), radius)?;
                    positive(&format!("component '{}' length", c.name), l)?;
                    MassProperties::solid_cylinder(c.mass, radius, l)?.placed(&q_fw, [x, 0.0, 0.0])
                }
                Shape::Cone { base_radius, length: l } => {
                    positive(&format!("component '{}' base radius", c.name), base_radius)?;
                    positive(&format!("component '{}' length", c.name), l)?;
                    // solid cone CG is 3/4 of its length behind the apex
                    MassProperties::solid_cone(c.mass, base_radius, l)?.placed(&q_af, [x + 0.75 * l, 0.0, 0.0])
                }
                Shape::Lumped { axial, transverse } => {
                    let j = [[axial, 0.0, 0.0], [0.0, transverse, 0.0], [0.0, 0.0, transverse]];
                    MassProperties::lumped(c.mass, [x, 0.0, 0.0], j)?
                }
            };
            parts.push((c.name.clone(), mp));
        }
        let all: Vec<MassProperties> = parts.iter().map(|(_, m)| *m).collect();
        let mass = MassProperties::sum(&all)?;
        Ok(Vehicle { name: self.name.clone(), spec: Some(self.clone()), mass, parts })
    }
}

/// The built-in cases of seed 001's study (names `empty`, `window`, `warhead`).
pub const PRESETS: [&str; 3] = ["empty", "window", "warhead"];

/// A preset vehicle. Dimensions: 8° half-angle, 0.50 m base diameter, 25 mm nose radius (1.59 m long);
/// carbon-phenolic heat shield (1450 kg/m³) 30 mm thick at the nose tapering to 6 mm at the base; 4 mm
/// aluminium base plate; quartz-polyimide window (1900 kg/m³, 20 mm) spanning 60° of azimuth over 0.30 m of
/// slant; warhead a 120 kg cylinder (r 0.14 m, 0.45 m long) with its CG 0.80 m aft of the nose.
pub fn preset(name: &str) -> Result<VehicleSpec, SimError> {
    let shape = SphereCone::new(8f64.to_radians(), 0.25, 0.025)?;
    let mut spec = VehicleSpec {
        name: name.to_string(),
        shape,
        shell_nose: Layer { density: 1450.0, thickness: 0.030 },
        shell_base: Layer { density: 1450.0, thickness: 0.006 },
        base: Some(Layer { density: 2700.0, thickness: 0.004 }),
        window: None,
        components: Vec::new(),
    };
    let window = Window {
        slant: (1.05, 1.35),
        azimuth: (-30f64.to_radians(), 30f64.to_radians()),
        layer: Layer { density: 1900.0, thickness: 0.020 },
        boresight_b: None,
        fuze_range: None,
    };
    match name {
        "empty" => {}
        "window" => spec.window = Some(window),
        "warhead" => {
            spec.window = Some(window);
            spec.components.push(Component {
                name: "warhead".into(),
                mass: 120.0,
                station: 0.80,
                shape: Shape::Cylinder { radius: 0.14, length: 0.45 },
            });
        }
        other => {
            return Err(bad(format!("unknown vehicle preset '{other}' (expected one of empty, window, warhead)")));
        }
    }
    Ok(spec)
}

/// Angle (rad) between x_b and the principal axis nearest to it.
#[must_use]
pub fn principal_axis_tilt(m: &MassProperties) -> f64 {
    let pa = m.principal_axes();
    let r = pa.q_bp.to_matrix();
    r[0].iter().fold(0.0f64, |b, x| b.max(x.abs())).min(1.0).acos()
}
