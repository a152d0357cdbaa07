//! Turntable logs, streamed: time, commanded rate, measured rate, gyro voltage and
//! (optionally) the gyro's temperature sensor, at tens to hundreds of Hz.

use std::path::PathBuf;

use crate::location::Location;
use crate::progress::{CancelToken, Progress};

use super::dialect::Dialect;
use super::error::{ImportError, Role, Span, SpanMismatch};
use super::roles::{Found, Want, resolve};
use super::source::{LogSource, OpenLog};
use super::thermostat::{Cursor, ThermostatLog};

/// Rows between progress reports and cancellation checks.
const REPORT_EVERY_ROWS: u64 = 1 << 16;

/// Which columns of a turntable log to use; `None` guesses from the header.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TurntableMapping {
    /// Header of the time column, s.
    pub time: Option<String>,
    /// Header of the commanded-rate column, deg/s (optional in the log).
    pub command: Option<String>,
    /// Header of the measured table rate column, deg/s.
    pub rate: Option<String>,
    /// Header of the gyro output voltage column, V.
    pub voltage: Option<String>,
    /// Header of the gyro temperature column, °C (optional when a thermostat log is given).
    pub temp: Option<String>,
}

/// One row of a turntable log, in base units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurntableSample {
    /// Time stamp, s.
    pub time_s: f64,
    /// Commanded table rate, deg/s, when the log has a command column.
    pub command_dps: Option<f64>,
    /// Measured table rate (the true input rate ω), deg/s.
    pub rate_dps: f64,
    /// Gyro output voltage u, V.
    pub voltage_v: f64,
    /// Temperature T, °C: the gyro's sensor, or the chamber interpolated in time.
    pub temp_c: f64,
}

/// Where the temperature of each sample came from.
#[derive(Clone, Debug, PartialEq)]
pub enum TempSource {
    /// The turntable log's own temperature column (its header).
    Column(String),
    /// A thermostat log, interpolated linearly in time.
    Thermostat {
        /// The thermostat log.
        file: PathBuf,
        /// Its temperature column's header.
        column: String,
    },
}

/// The headers of the columns an import used.
#[derive(Clone, Debug, PartialEq)]
pub struct TurntableColumns {
    /// Time column.
    pub time: String,
    /// Commanded-rate column, if any.
    pub command: Option<String>,
    /// Measured-rate column.
    pub rate: String,
    /// Voltage column.
    pub voltage: String,
    /// Temperature column, if the log has one.
    pub temp: Option<String>,
}

/// What an import read.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportSummary {
    /// The turntable log, as named in messages.
    pub file: PathBuf,
    /// How it was written.
    pub dialect: Dialect,
    /// The columns used.
    pub columns: TurntableColumns,
    /// Where temperatures came from.
    pub temperature: TempSource,
    /// Data rows read.
    pub rows: u64,
    /// Bytes read.
    pub bytes: u64,
    /// First and last time stamps, s.
    pub span: Span,
}

/// A role to find, named by `explicit` or guessed.
fn want(role: Role, explicit: &Option<String>, required: bool) -> Want<'_> {
    Want {
        role,
        explicit: explicit.as_deref(),
        required,
    }
}

/// Read a turntable log row by row, calling `sink` for each sample in file order.
///
/// Temperature comes from the log's temperature column when it has one (guessed or
/// mapped), else from `thermostat` interpolated linearly at each time stamp; a
/// thermostat log that does not cover the turntable log's span is an error naming
/// both spans. `progress` is called every 65,536 rows with bytes read of the total;
/// `cancel` is checked as often. On error the samples already passed to `sink` are
/// not a complete log: the caller must discard them.
pub fn stream_turntable(
    source: &LogSource,
    mapping: &TurntableMapping,
    thermostat: Option<&ThermostatLog>,
    progress: &mut dyn FnMut(Progress),
    cancel: &CancelToken,
    sink: &mut dyn FnMut(&TurntableSample),
) -> Result<ImportSummary, ImportError> {
    let mut log = OpenLog::open(source)?;
    let wants = [
        want(Role::Command, &mapping.command, false),
        want(Role::Time, &mapping.time, true),
        want(Role::Voltage, &mapping.voltage, true),
        want(Role::Temp, &mapping.temp, false),
        want(Role::Rate, &mapping.rate, true),
    ];
    let found = resolve(&log.headers, &wants, &log.header_at())?;
    let [command, Some(time), Some(voltage), temp, Some(rate)] = found[..] else {
        // `resolve` returns a column for every required role or an error.
        return Err(ImportError::MissingColumn {
            at: log.header_at(),
            role: Role::Rate,
            available: String::new(),
        });
    };
    let header = |f: Found| log.headers[f.index].raw.clone();
    let columns = TurntableColumns {
        time: header(time),
        command: command.map(header),
        rate: header(rate),
        voltage: header(voltage),
        temp: temp.map(header),
    };
    let temperature = match (temp, thermostat) {
        (Some(t), _) => TempSource::Column(header(t)),
        (None, Some(th)) => TempSource::Thermostat {
            file: th.file.clone(),
            column: th.temp_column.clone(),
        },
        (None, None) => return Err(ImportError::NoTemperature(log.header_at())),
    };
    let mut cursor = thermostat.map(Cursor::new);
    let mut rows: u64 = 0;
    let mut first: Option<f64> = None;
    let mut previous: Option<(f64, u64)> = None;
    let mut outside: Option<Location> = None;
    let total = Some(log.total_bytes);
    while log.next_row()? {
        let time_s = log.number(time)?;
        if let Some((t0, line0)) = previous
            && time_s < t0
        {
            return Err(ImportError::TimeBackwards {
                at: log.cell_at(time.index),
                found_s: time_s,
                previous_s: t0,
                previous_line: line0,
            });
        }
        previous = Some((time_s, log.records.line_no()));
        first.get_or_insert(time_s);
        let command_dps = match command {
            Some(c) => Some(log.number(c)?),
            None => None,
        };
        let rate_dps = log.number(rate)?;
        let voltage_v = log.number(voltage)?;
        let temp_c = match (temp, cursor.as_mut()) {
            (Some(t), _) => Some(log.number(t)?),
            (None, Some(c)) => c.temp_at(time_s),
            (None, None) => None,
        };
        rows += 1;
        match temp_c {
            Some(temp_c) if outside.is_none() => sink(&TurntableSample {
                time_s,
                command_dps,
                rate_dps,
                voltage_v,
                temp_c,
            }),
            Some(_) => {}
            None => {
                // Keep reading (and checking) to the end, to report the whole span.
                outside.get_or_insert_with(|| log.cell_at(time.index));
            }
        }
        if rows.is_multiple_of(REPORT_EVERY_ROWS) {
            progress(Progress {
                done: log.records.bytes_read(),
                total,
            });
            if cancel.is_cancelled() {
                return Err(ImportError::Cancelled(Location::file(&log.name)));
            }
        }
    }
    let (Some(start_s), Some((end_s, _))) = (first, previous) else {
        return Err(log.header_only());
    };
    let span = Span { start_s, end_s };
    if let (Some(first_outside), Some(th)) = (outside, thermostat) {
        return Err(ImportError::ThermostatSpan(Box::new(SpanMismatch {
            thermostat: th.file.clone(),
            thermostat_span: th.span(),
            turntable: log.name.clone(),
            turntable_span: span,
            first_outside,
        })));
    }
    progress(Progress {
        done: log.records.bytes_read(),
        total,
    });
    Ok(ImportSummary {
        file: log.name.clone(),
        dialect: log.dialect,
        columns,
        temperature,
        rows,
        bytes: log.records.bytes_read(),
        span,
    })
}
