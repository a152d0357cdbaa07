//! From lab logs to calibration points in one pass: import the turntable log (with the
//! thermostat log joined by time when needed) and segment it into plateaus.

use std::path::PathBuf;

use crate::import::{
    ImportError, ImportSettings, ImportSummary, ImportWarning, LogSource, Span,
    read_thermostat_from, stream_turntable,
};
use crate::location::Location;
use crate::progress::{CancelToken, Progress};

use super::{
    CalibrationPoint, FahrenheitAsCelsius, PlateauDetector, PlateauParams,
    check_gyro_against_chamber,
};
use crate::import::TempUsed;

/// The logs of one run and how to read them.
#[derive(Clone, Copy, Debug)]
pub struct ExtractInput<'a> {
    /// The turntable log.
    pub turntable: &'a LogSource,
    /// The thermostat log, when there is one.
    pub thermostat: Option<&'a LogSource>,
    /// How to read both (`Default` guesses every column).
    pub settings: &'a ImportSettings,
}

/// What a thermostat log contributed.
#[derive(Clone, Debug, PartialEq)]
pub struct ThermostatSummary {
    /// The file, as named in messages.
    pub file: PathBuf,
    /// Its temperature column.
    pub temp_column: String,
    /// Samples read.
    pub rows: usize,
    /// Rows skipped for a bad value.
    pub skipped_rows: u64,
    /// First and last time stamps, s (offset applied).
    pub span: Span,
    /// The median step between its time stamps, s.
    pub interval_s: f64,
}

/// What an extraction read and found.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtractSummary {
    /// The turntable import.
    pub import: ImportSummary,
    /// The thermostat log, when one was given.
    pub thermostat: Option<ThermostatSummary>,
    /// Plateaus found (= points).
    pub plateaus: u64,
    /// Plateaus dropped as shorter than the minimum dwell.
    pub rejected_short: u64,
    /// Points whose temperature span exceeded the tolerance (`temp_stable == false`).
    pub unstable: usize,
    /// Notices from both logs, to show the user (dropped last lines, skipped rows,
    /// the temperature source chosen when both exist, unit overrides).
    pub warnings: Vec<ImportWarning>,
}

/// Calibration points and how they were obtained.
#[derive(Clone, Debug, PartialEq)]
pub struct Extraction {
    /// One point per plateau, in time order.
    pub points: Vec<CalibrationPoint>,
    /// Counts and provenance.
    pub summary: ExtractSummary,
}

/// Why no points could be extracted.
#[derive(Debug, thiserror::Error)]
pub enum ExtractError {
    /// A log could not be read.
    #[error(transparent)]
    Import(#[from] ImportError),
    /// The log was read but holds no plateau long enough.
    #[error("{0}")]
    NoPlateaus(Box<NoPlateaus>),
    /// The gyro and chamber temperatures are related as °F and °C.
    #[error(transparent)]
    FahrenheitAsCelsius(Box<FahrenheitAsCelsius>),
}

/// A log that was read but holds no plateau long enough.
#[derive(Debug, thiserror::Error)]
#[error(
    "{file}: no rate plateaus found in {rows} rows ({rejected_short} too short) using \
     {columns}{constant}; expected the table to dwell at each rate for the settle time \
     plus the minimum dwell (check --settle-s, --min-dwell-s and --rate-tol-dps)"
)]
pub struct NoPlateaus {
    /// The turntable log.
    pub file: Location,
    /// Rows read.
    pub rows: u64,
    /// Plateaus dropped as too short.
    pub rejected_short: u64,
    /// The columns used, e.g. `time 't', command 'cmd', rate 'w', voltage 'u'`.
    pub columns: String,
    /// `; column 'x' never changes (name another with --rate-col)` for each used
    /// column that is constant, or empty.
    pub constant: String,
}

/// Import `input` and return one calibration point per plateau (see
/// [`PlateauDetector`]), reading both logs with `input.settings` (see
/// [`stream_turntable`] for the rules). `progress` reports bytes of the turntable log
/// read; `cancel` stops the work with [`ImportError::Cancelled`]. Nothing partial is
/// returned: a bad row is an error unless `skip_bad_rows` is set, and then the
/// summary counts and lists the skipped rows.
pub fn extract_points(
    input: &ExtractInput<'_>,
    params: PlateauParams,
    progress: &mut dyn FnMut(Progress),
    cancel: &CancelToken,
) -> Result<Extraction, ExtractError> {
    let thermostat = input
        .thermostat
        .map(|source| read_thermostat_from(source, input.settings))
        .transpose()?;
    let mut detector = PlateauDetector::new(params);
    let mut points = Vec::new();
    let import = stream_turntable(
        input.turntable,
        input.settings,
        thermostat.as_ref(),
        progress,
        cancel,
        &mut |s| points.extend(detector.push(s)),
    )?;
    points.extend(detector.finish());
    if points.is_empty() {
        return Err(no_plateaus(&import, detector.rejected_short()));
    }
    let unstable = points.iter().filter(|p| !p.temp_stable).count();
    let mut warnings = Vec::new();
    if let Some(t) = &thermostat {
        warnings.extend(t.warnings.iter().cloned());
        if let TempUsed::Gyro { column } = &import.temperature {
            let gyro = Location {
                column: Some(column.clone()),
                ..Location::file(&import.file)
            };
            let apart = check_gyro_against_chamber(&points, &gyro, t)
                .map_err(|e| ExtractError::FahrenheitAsCelsius(Box::new(e)))?;
            warnings.extend(apart);
        }
    }
    warnings.extend(import.warnings.iter().cloned());
    Ok(Extraction {
        summary: ExtractSummary {
            thermostat: thermostat.map(|t| ThermostatSummary {
                file: t.file.clone(),
                temp_column: t.temp_column.clone(),
                rows: t.len(),
                skipped_rows: t.skipped_rows,
                span: t.span(),
                interval_s: t.interval_s(),
            }),
            import,
            plateaus: detector.plateaus(),
            rejected_short: detector.rejected_short(),
            unstable,
            warnings,
        },
        points,
    })
}

/// The "no plateaus" error for an import, naming the columns used and any of them
/// that never changes.
pub fn no_plateaus(import: &ImportSummary, rejected_short: u64) -> ExtractError {
    let c = &import.columns;
    let columns = format!(
        "time '{}', command {}, rate '{}', voltage '{}'",
        c.time,
        c.command
            .as_deref()
            .map_or("none".to_owned(), |h| format!("'{h}'")),
        c.rate,
        c.voltage
    );
    let flag = |col: &str| {
        if col == c.time {
            "--time-col"
        } else if col == c.rate {
            "--rate-col"
        } else {
            "--voltage-col"
        }
    };
    let constant = import
        .constant_columns
        .iter()
        .map(|col| {
            format!(
                "; column '{col}' never changes (name the right one with {})",
                flag(col)
            )
        })
        .collect::<String>();
    ExtractError::NoPlateaus(Box::new(NoPlateaus {
        file: Location::file(&import.file),
        rows: import.rows,
        rejected_short,
        columns,
        constant,
    }))
}
