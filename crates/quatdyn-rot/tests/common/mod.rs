#![allow(dead_code)]
use quatdyn_rot::{Quaternion, UnitQuaternion};
use serde_json::Value;

pub fn reference() -> Value {
    let text = include_str!("../data/scipy_reference.json");
    serde_json::from_str(text).expect("reference JSON parses")
}

pub fn f(v: &Value) -> f64 {
    match v {
        Value::String(s) if s == "inf" => f64::INFINITY,
        _ => v.as_f64().expect("number"),
    }
}

pub fn v3(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap();
    [f(&a[0]), f(&a[1]), f(&a[2])]
}

pub fn m3(v: &Value) -> [[f64; 3]; 3] {
    let a = v.as_array().unwrap();
    [v3(&a[0]), v3(&a[1]), v3(&a[2])]
}

pub fn uq(v: &Value) -> UnitQuaternion<f64> {
    let a = v.as_array().unwrap();
    UnitQuaternion::from_wxyz(f(&a[0]), f(&a[1]), f(&a[2]), f(&a[3])).unwrap()
}

pub fn q4(v: &Value) -> Quaternion<f64> {
    let a = v.as_array().unwrap();
    Quaternion::new(f(&a[0]), f(&a[1]), f(&a[2]), f(&a[3]))
}

/// Angle (rad) between two rotations; the tolerance unit for every rotation comparison.
pub fn ang(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    a.angle_to(b)
}

/// |a − b| wrapped to (−π, π].
pub fn wrap_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * std::f64::consts::PI);
    d.min(2.0 * std::f64::consts::PI - d)
}

pub fn max_abs(a: impl AsRef<[f64]>, b: impl AsRef<[f64]>) -> f64 {
    let (a, b) = (a.as_ref(), b.as_ref());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}
