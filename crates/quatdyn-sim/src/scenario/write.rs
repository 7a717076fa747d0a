//! The resolved scenario as TOML text: SI units, angles in the fewest degrees that read back to the same radians
//! (`units`), so that the text reads back to the scenario it was written from.

use super::build::at;
use super::schema::Scenario;
use crate::error::SimError;

impl Scenario {
    /// This scenario resolved ([`Scenario::resolved`]; the preset `case`'s vehicle when given) as TOML.
    pub fn to_toml(&self, case: Option<&str>) -> Result<String, SimError> {
        self.resolved(case)?.write()
    }

    /// This scenario as TOML, as it stands (resolve it first for the defaults).
    pub fn write(&self) -> Result<String, SimError> {
        toml::to_string(self).map_err(|e| at("", format!("cannot write the scenario: {e}")))
    }
}
