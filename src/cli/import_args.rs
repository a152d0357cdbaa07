//! Command-line flags shared by every subcommand that reads lab logs: how to read the
//! logs (onto `fogcal::import::ImportSettings`) and plateau detection (onto
//! `fogcal::points::PlateauOptions`), flattened into each subcommand's arguments.
//! Defaults are the library's, read from its `Default`s.

use std::path::Path;

use fogcal::import::{
    ImportSettings, LogSource, RateUnit, TempSource, TempUnit, ThermostatMapping, TimeFormat,
    TimeUnit, TurntableMapping, VoltageUnit,
};
use fogcal::points::{
    ExtractInput, Extraction, PlateauOptions, PlateauOptionsError, PlateauParams, extract_points,
};
use fogcal::progress::{CancelToken, Progress};

/// How to read the turntable and thermostat logs. A column not named is guessed from
/// the header (names and units such as `rate_cmd [deg/s]`, `u [V]`, `gyro_mV`,
/// `T_gyro [°C]`); a column that never changes is never guessed as time, rate or
/// voltage, and when two columns fit a role equally the import stops and lists them.
#[derive(Debug, Clone, clap::Args)]
pub struct MappingArgs {
    /// Turntable log: header of the time column.
    #[arg(long, value_name = "HEADER")]
    pub time_col: Option<String>,
    /// Turntable log: header of the commanded-rate column.
    #[arg(long, value_name = "HEADER")]
    pub command_col: Option<String>,
    /// Turntable log: header of the measured table rate column.
    #[arg(long, value_name = "HEADER")]
    pub rate_col: Option<String>,
    /// Turntable log: header of the gyro output voltage column.
    #[arg(long, value_name = "HEADER")]
    pub voltage_col: Option<String>,
    /// Turntable log: header of the gyro temperature column (°C). Whether it is used
    /// depends on --temp-source.
    #[arg(long, value_name = "HEADER")]
    pub temp_col: Option<String>,
    /// Turntable log: a column never to guess for any role (repeat for several).
    #[arg(long, value_name = "HEADER")]
    pub unused_col: Vec<String>,
    /// Thermostat log: header of the time column.
    #[arg(long, value_name = "HEADER")]
    pub thermo_time_col: Option<String>,
    /// Thermostat log: header of the chamber temperature column (°C), not the set
    /// point. Used when --temp-source picks the chamber.
    #[arg(long, value_name = "HEADER")]
    pub thermo_temp_col: Option<String>,
    /// Thermostat log: a column never to guess for any role (repeat for several).
    #[arg(long, value_name = "HEADER")]
    pub thermo_unused_col: Vec<String>,
    /// Which temperature the points get. auto: the turntable log's gyro temperature
    /// column if it has one (saying so on stderr when a thermostat log is given
    /// too), else the thermostat log's chamber temperature; gyro: the gyro column,
    /// an error without one; chamber: the thermostat log's chamber temperature
    /// interpolated in time, an error without --thermostat.
    #[arg(long, value_name = "auto|gyro|chamber", default_value_t = ImportSettings::default().temp_source)]
    pub temp_source: TempSource,
    /// Unit of the gyro voltage column, V or mV; overrides the header. Without it the
    /// header's unit is used (`[mV]`, `_mV`), else V.
    #[arg(long, value_name = "V|mV")]
    pub voltage_unit: Option<VoltageUnit>,
    /// Unit of both the commanded and the measured rate, deg/s, rad/s or rpm;
    /// overrides the headers. Without it each header's unit is used (`[rad/s]`,
    /// `_rad_s`, `rpm`), else deg/s.
    #[arg(long, value_name = "deg/s|rad/s|rpm")]
    pub rate_unit: Option<RateUnit>,
    /// Turntable log: unit of a numeric time column, s, ms, us, min or h; overrides
    /// the header. Without it the header's unit is used (`[ms]`, `t_us`, `time [µs]`),
    /// else s.
    #[arg(long, value_name = "s|ms|us|min|h")]
    pub time_unit: Option<TimeUnit>,
    /// Turntable log: unit of the gyro temperature column, C, K or F; overrides the
    /// header. Without it the header's unit is used (`[°F]`, `_degF`, `_K`), else °C.
    #[arg(long, value_name = "C|K|F")]
    pub temp_unit: Option<TempUnit>,
    /// Thermostat log: unit of a numeric time column, as --time-unit.
    #[arg(long, value_name = "s|ms|us|min|h")]
    pub thermo_time_unit: Option<TimeUnit>,
    /// Thermostat log: unit of the chamber temperature column, as --temp-unit.
    #[arg(long, value_name = "C|K|F")]
    pub thermo_temp_unit: Option<TempUnit>,
    /// Both logs: N lines come before the data (blank and `#` lines not counted),
    /// the first holding the column names; a later one holding units
    /// (`s,rad/s,V,degC`) applies them. Without it a units row right under the names
    /// is recognised by itself.
    #[arg(long, value_name = "N")]
    pub header_rows: Option<usize>,
    /// How time stamps are written in both logs. auto: numbers (s, or the header's
    /// unit) if the first time stamp is a number, else ISO 8601; seconds; iso8601
    /// (`2026-03-05T08:00:00.000` or with a space, fraction after `.` or `,`, with
    /// `Z`, an offset or no zone = UTC); or a pattern such as `%d.%m.%Y %H:%M:%S`.
    /// Date-times become seconds since 1970-01-01 UTC.
    #[arg(long, value_name = "FORMAT", default_value_t = ImportSettings::default().time_format)]
    pub time_format: TimeFormat,
    /// Seconds added to every thermostat time stamp, to put the thermostat log on the
    /// turntable log's clock (e.g. -3600 when the chamber's clock is an hour ahead).
    #[arg(long, value_name = "S", default_value_t = ImportSettings::default().thermo_offset_s, allow_negative_numbers = true)]
    pub thermo_offset_s: f64,
    /// Skip rows with an empty, non-numeric or non-finite value in a used column
    /// (a sensor dropout) instead of stopping; the summary says how many and lists
    /// the first line numbers. Without it the error lists the first 10 bad lines.
    #[arg(long)]
    pub skip_bad_rows: bool,
    /// With --skip-bad-rows, the largest share of a log's rows that may be skipped, %;
    /// more stops the import (the rows are then misread, not dropouts).
    #[arg(long, value_name = "PCT", default_value_t = ImportSettings::default().max_bad_rows_pct)]
    pub max_bad_rows_pct: f64,
}

impl MappingArgs {
    /// The import settings these flags give (the library's defaults where no flag
    /// is given).
    pub fn import_settings(&self) -> ImportSettings {
        ImportSettings {
            turntable: TurntableMapping {
                time: self.time_col.clone(),
                command: self.command_col.clone(),
                rate: self.rate_col.clone(),
                voltage: self.voltage_col.clone(),
                temp: self.temp_col.clone(),
                unused: self.unused_col.clone(),
            },
            thermostat: ThermostatMapping {
                time: self.thermo_time_col.clone(),
                temp: self.thermo_temp_col.clone(),
                unused: self.thermo_unused_col.clone(),
            },
            voltage_unit: self.voltage_unit,
            rate_unit: self.rate_unit,
            time_unit: self.time_unit,
            temp_unit: self.temp_unit,
            thermo_time_unit: self.thermo_time_unit,
            thermo_temp_unit: self.thermo_temp_unit,
            header_rows: self.header_rows,
            temp_source: self.temp_source,
            time_format: self.time_format.clone(),
            thermo_offset_s: self.thermo_offset_s,
            skip_bad_rows: self.skip_bad_rows,
            max_bad_rows_pct: self.max_bad_rows_pct,
        }
    }
}

/// Plateau detection settings (defaults from `fogcal::points::PlateauOptions`).
#[derive(Debug, Clone, clap::Args)]
pub struct PlateauArgs {
    /// Time dropped at the start of each plateau while the table settles, s.
    #[arg(long, value_name = "S", default_value_t = PlateauOptions::default().settle_s)]
    pub settle_s: f64,
    /// Shortest averaged dwell (after settling) that makes a calibration point, s.
    #[arg(long, value_name = "S", default_value_t = PlateauOptions::default().min_dwell_s)]
    pub min_dwell_s: f64,
    /// How far the measured rate may be from the commanded rate (or from the plateau
    /// mean, without a command column), deg/s.
    #[arg(long, value_name = "DPS", default_value_t = PlateauOptions::default().rate_tol_dps)]
    pub rate_tol_dps: f64,
    /// Largest temperature excursion over a plateau still counted as stable, °C.
    #[arg(long, value_name = "C", default_value_t = PlateauOptions::default().temp_tol_c)]
    pub temp_tol_c: f64,
    /// Longest step between time stamps inside one plateau, s; a longer gap ends it.
    #[arg(long, value_name = "S", default_value_t = PlateauOptions::default().max_gap_s)]
    pub max_gap_s: f64,
}

impl PlateauArgs {
    /// The plateau settings these flags give, unchecked.
    pub fn plateau_settings(&self) -> PlateauOptions {
        PlateauOptions {
            settle_s: self.settle_s,
            min_dwell_s: self.min_dwell_s,
            rate_tol_dps: self.rate_tol_dps,
            temp_tol_c: self.temp_tol_c,
            max_gap_s: self.max_gap_s,
        }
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
    let settings = mapping.import_settings();
    let input = ExtractInput {
        turntable: &turntable,
        thermostat: thermostat.as_ref(),
        settings: &settings,
    };
    Ok(extract_points(
        &input,
        params,
        progress,
        &CancelToken::new(),
    )?)
}
