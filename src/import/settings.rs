//! The import stage's settings for one run: how its turntable and thermostat logs are
//! read.

use serde::{Deserialize, Serialize};

use super::{ThermostatMapping, TurntableMapping};

/// How one run's logs are read: the column mapping of each log (a header, or `None`
/// to guess from the header).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImportSettings {
    /// The turntable log's columns.
    pub turntable: TurntableMapping,
    /// The thermostat log's columns.
    pub thermostat: ThermostatMapping,
}
