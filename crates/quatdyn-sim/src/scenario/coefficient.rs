//! An aerodynamic coefficient as a scenario gives it: a number, or a table in Mach (and angle of attack), read
//! entry by entry so that an error names the entry and what is wrong with it.

use serde::{Deserialize, Serialize};

use crate::units::{parse_quantity, Angle, Dim};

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
            toml::Value::Table(t) => {
                CoefficientTable::from_toml(t).map(CoefficientValue::Table).map_err(D::Error::custom)
            }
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
                        toml::Value::String(s) => {
                            parse_quantity(s, Dim::Angle).map(Angle).map_err(|e| format!("alpha: {e}"))
                        }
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
