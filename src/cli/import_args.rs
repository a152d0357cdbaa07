//! Command-line flags shared by every subcommand that reads lab logs: column mapping
//! and plateau detection settings (flattened into each subcommand's arguments).

use std::path::Path;

use fogcal::import::{ImportSettings, LogSource, ThermostatMapping, TurntableMapping};
use fogcal::points::{
    ExtractInput, Extraction, PlateauOptions, PlateauOptionsError, PlateauParams, extract_points,
};
use fogcal::progress::{CancelToken, Progress};

/// Column mapping of the turntable and thermostat logs; a column not named is guessed
/// from the header (names and units such as `rate_cmd [deg/s]`, `u [V]`, `T_gyro [°C]`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct MappingArgs {
    /// Turntable log: header of the time column (s).
    #[arg(long, value_name = "HEADER")]
    pub time_col: Option<String>,
    /// Turntable log: header of the commanded-rate column (deg/s).
    #[arg(long, value_name = "HEADER")]
    pub command_col: Option<String>,
    /// Turntable log: header of the measured table rate column (deg/s).
    #[arg(long, value_name = "HEADER")]
    pub rate_col: Option<String>,
    /// Turntable log: header of the gyro output voltage column (V).
    #[arg(long, value_name = "HEADER")]
    pub voltage_col: Option<String>,
    /// Turntable log: header of the gyro temperature column (°C); without one the
    /// thermostat log's chamber temperature is used.
    #[arg(long, value_name = "HEADER")]
    pub temp_col: Option<String>,
    /// Thermostat log: header of the time column (s).
    #[arg(long, value_name = "HEADER")]
    pub thermo_time_col: Option<String>,
    /// Thermostat log: header of the chamber temperature column (°C), not the set point.
    #[arg(long, value_name = "HEADER")]
    pub thermo_temp_col: Option<String>,
}

impl MappingArgs {
    /// The turntable log's mapping.
    pub fn turntable(&self) -> TurntableMapping {
        TurntableMapping {
            time: self.time_col.clone(),
            command: self.command_col.clone(),
            rate: self.rate_col.clone(),
            voltage: self.voltage_col.clone(),
            temp: self.temp_col.clone(),
        }
    }

    /// The import settings these flags give.
    pub fn import_settings(&self) -> ImportSettings {
        ImportSettings {
            turntable: self.turntable(),
            thermostat: self.thermostat(),
        }
    }

    /// The thermostat log's mapping.
    pub fn thermostat(&self) -> ThermostatMapping {
        ThermostatMapping {
            time: self.thermo_time_col.clone(),
            temp: self.thermo_temp_col.clone(),
        }
    }
}

/// Plateau detection settings (defaults as in `fogcal::points::PlateauOptions`).
#[derive(Debug, Clone, clap::Args)]
pub struct PlateauArgs {
    /// Time dropped at the start of each plateau while the table settles, s.
    #[arg(long, value_name = "S", default_value_t = 1.0)]
    pub settle_s: f64,
    /// Shortest averaged dwell (after settling) that makes a calibration point, s.
    #[arg(long, value_name = "S", default_value_t = 2.0)]
    pub min_dwell_s: f64,
    /// How far the measured rate may be from the commanded rate (or from the plateau
    /// mean, without a command column), deg/s.
    #[arg(long, value_name = "DPS", default_value_t = 0.5)]
    pub rate_tol_dps: f64,
    /// Largest temperature excursion over a plateau still counted as stable, °C.
    #[arg(long, value_name = "C", default_value_t = 0.5)]
    pub temp_tol_c: f64,
    /// Longest step between time stamps inside one plateau, s; a longer gap ends it.
    #[arg(long, value_name = "S", default_value_t = 1.0)]
    pub max_gap_s: f64,
}

impl PlateauArgs {
    /// The plateau settings these flags give.
    pub fn plateau_settings(&self) -> PlateauOptions {
        PlateauOptions::new()
            .settle_s(self.settle_s)
            .min_dwell_s(self.min_dwell_s)
            .rate_tol_dps(self.rate_tol_dps)
            .temp_tol_c(self.temp_tol_c)
            .max_gap_s(self.max_gap_s)
    }

    /// The checked settings.
    pub fn params(&self) -> Result<PlateauParams, PlateauOptionsError> {
        self.plateau_settings().check()
    }
}

/// Extract the calibration points of a turntable log (with its thermostat log, if
/// any) under these flags, reporting progress to `progress`.
pub fn extract_from_logs(
    turntable: &Path,
    thermostat: Option<&Path>,
    mapping: &MappingArgs,
    params: PlateauParams,
    progress: &mut dyn FnMut(Progress),
) -> anyhow::Result<Extraction> {
    let turntable = LogSource::file(turntable);
    let thermostat = thermostat.map(LogSource::file);
    let (turntable_mapping, thermostat_mapping) = (mapping.turntable(), mapping.thermostat());
    let input = ExtractInput {
        turntable: &turntable,
        turntable_mapping: &turntable_mapping,
        thermostat: thermostat.as_ref(),
        thermostat_mapping: &thermostat_mapping,
    };
    Ok(extract_points(
        &input,
        params,
        progress,
        &CancelToken::new(),
    )?)
}
