//! Turntable logs, streamed: time, commanded rate, measured rate, gyro voltage and
//! (optionally) the gyro's temperature sensor, at tens to hundreds of Hz.
//!
//! The rows are parsed in parallel chunks ([`super::chunks`]) and checked and handed
//! on in file order here: time never going backwards, plausible voltages, the
//! temperature from the chosen source, measured and commanded rates agreeing.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use crate::location::Location;
use crate::progress::{CancelToken, Progress};

use super::chunks::{self, RowSpec};
use super::dialect::Dialect;
use super::error::{ImportError, Role, Span, TimeKind};
use super::header::Header;
use super::header_rows::check_bad_rows_pct;
use super::probe::constant_columns;
use super::roles::{ColumnFacts, Found, Want, looks_like_temperature, quoted_list, resolve};
use super::settings::{ImportSettings, TempSource};
use super::source::{LogSource, OpenLog};
use super::thermostat::{Cursor, ThermostatLog};
use super::time::TimeParser;
use super::turntable_stream::Stream;
use super::warning::{ImportWarning, UsedTemperature};

/// Rows looked at to detect the time format.
const TIME_PROBE_ROWS: usize = 100;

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
pub enum TempUsed {
    /// The turntable log's own gyro temperature column (its header).
    Gyro {
        /// The column's header.
        column: String,
    },
    /// A thermostat log's chamber temperature, interpolated linearly in time.
    Chamber {
        /// The thermostat log.
        file: PathBuf,
        /// Its temperature column's header.
        column: String,
    },
}

impl TempUsed {
    /// `Gyro` or `Chamber` (never `Auto`).
    pub fn source(&self) -> TempSource {
        match self {
            Self::Gyro { .. } => TempSource::Gyro,
            Self::Chamber { .. } => TempSource::Chamber,
        }
    }

    /// The header of the temperature column used.
    pub fn column(&self) -> &str {
        match self {
            Self::Gyro { column } | Self::Chamber { column, .. } => column,
        }
    }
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
    /// Gyro temperature column, if the log has one and it was used.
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
    pub temperature: TempUsed,
    /// What the time stamps were.
    pub time_kind: TimeKind,
    /// Data rows read (skipped rows not counted).
    pub rows: u64,
    /// Rows skipped for a bad value (`skip_bad_rows`).
    pub skipped_rows: u64,
    /// The first [`MAX_LISTED`](super::MAX_LISTED) skipped lines.
    pub skipped_lines: Vec<u64>,
    /// Used columns (time, rate, voltage) whose value never changed.
    pub constant_columns: Vec<String>,
    /// Notices for the user (dropped last line, temperature choice, unit overrides).
    pub warnings: Vec<ImportWarning>,
    /// Bytes read.
    pub bytes: u64,
    /// First and last time stamps, s.
    pub span: Span,
}

/// A role to find, named by `explicit` or guessed.
fn want(
    role: Role,
    explicit: &Option<String>,
    required: bool,
    unit: Option<super::header::Unit>,
) -> Want<'_> {
    Want {
        role,
        explicit: explicit.as_deref(),
        required,
        unit,
    }
}

/// Read a turntable log, calling `sink` for each sample in file order.
///
/// Columns come from `settings.turntable` (guessed where not named; constant columns
/// are never guessed as time, rate or voltage). Temperature follows
/// `settings.temp_source`: the log's gyro column, or `thermostat` interpolated
/// linearly at each time stamp (a thermostat log may end up to one of its sample
/// intervals short; further is an error naming both spans). Bad rows are refused
/// (the first [`MAX_LISTED`](super::MAX_LISTED) are listed) or, with `skip_bad_rows`, skipped and
/// counted. A last line without a line end is dropped with a warning. `progress` is
/// called with bytes read of the total; `cancel` is checked as often. On error the
/// samples already passed to `sink` are not a complete log: discard them.
pub fn stream_turntable(
    source: &LogSource,
    settings: &ImportSettings,
    thermostat: Option<&ThermostatLog>,
    progress: &mut dyn FnMut(Progress),
    cancel: &CancelToken,
    sink: &mut dyn FnMut(&TurntableSample),
) -> Result<ImportSummary, ImportError> {
    check_bad_rows_pct(settings.max_bad_rows_pct)?;
    let mut log = OpenLog::open(source, settings.header_rows)?;
    let data_start = log.records.bytes_read();
    let mapping = &settings.turntable;
    let constant = constant_columns(
        source,
        log.dialect.delimiter,
        log.data_line,
        log.headers.len(),
    );
    let facts = ColumnFacts::new(&log.headers, &mapping.unused, constant);
    let rate_unit = settings.rate_unit.map(|u| u.unit());
    let wants = [
        want(Role::Command, &mapping.command, false, rate_unit),
        want(
            Role::Time,
            &mapping.time,
            true,
            settings.time_unit.map(|u| u.unit()),
        ),
        want(
            Role::Voltage,
            &mapping.voltage,
            true,
            settings.voltage_unit.map(|u| u.unit()),
        ),
        want(
            Role::Temp,
            &mapping.temp,
            false,
            settings.temp_unit.map(|u| u.unit()),
        ),
        want(Role::Rate, &mapping.rate, true, rate_unit),
    ];
    let found = resolve(&log.headers, &wants, &facts, &log.header_at())?;
    let [command, Some(time), Some(voltage), temp, Some(rate)] = found[..] else {
        // `resolve` returns a column for every required role or an error.
        return Err(ImportError::MissingColumn {
            at: log.header_at(),
            role: Role::Rate,
            available: String::new(),
            note: String::new(),
        });
    };
    let headers = log.headers.clone();
    let header = |f: Found| headers[f.index].raw.clone();
    let mut warnings = Vec::new();
    let rate_used = settings.rate_unit.map(|u| u.as_str());
    for (col, flag, used) in [
        (command, "--rate-unit", rate_used),
        (Some(rate), "--rate-unit", rate_used),
        (
            Some(voltage),
            "--voltage-unit",
            settings.voltage_unit.map(|u| u.as_str()),
        ),
        (
            Some(time),
            "--time-unit",
            settings.time_unit.map(|u| u.as_str()),
        ),
        (temp, "--temp-unit", settings.temp_unit.map(|u| u.as_str())),
    ] {
        if let Some(c) = col
            && let Some(header_unit) = c.overridden
        {
            warnings.push(ImportWarning::UnitOverridden {
                column: header(c),
                header_unit: format!("{header_unit:?}"),
                used: used.unwrap_or_default().to_owned(),
                flag,
            });
        }
    }
    let (temperature, temp) = choose_temperature(
        settings.temp_source,
        temp,
        thermostat,
        &log,
        &headers,
        &mut warnings,
    )?;
    unused_temperatures(&log, &found, &facts, &temperature, &mut warnings);
    let time_parser = detect_time(&mut log, settings, time)?;
    if let Some(th) = thermostat
        && matches!(temperature, TempUsed::Chamber { .. })
        && th.time_kind != time_parser.kind()
    {
        return Err(ImportError::MixedTimeKinds {
            turntable: log.name.clone(),
            turntable_kind: time_parser.kind(),
            thermostat: th.file.clone(),
            thermostat_kind: th.time_kind,
        });
    }
    let columns = TurntableColumns {
        time: header(time),
        command: command.map(header),
        rate: header(rate),
        voltage: header(voltage),
        temp: temp.map(header),
    };
    let spec = RowSpec {
        delimiter: log.dialect.delimiter,
        decimal_comma: log.dialect.decimal_comma,
        fields: headers.len(),
        time,
        time_parser: time_parser.clone(),
        values: [command, Some(rate), Some(voltage), temp],
    };
    let mut state = Stream {
        name: log.name.clone(),
        headers: &headers,
        header_line: log.header_line,
        skip_bad_rows: settings.skip_bad_rows,
        max_bad_rows_pct: settings.max_bad_rows_pct,
        first_bad: None,
        cursor: thermostat.filter(|_| temp.is_none()).map(Cursor::new),
        columns: [command, Some(rate), Some(voltage), temp],
        time,
        lines_before: log.data_line,
        rows: 0,
        first: None,
        previous: None,
        outside: None,
        bad: Vec::new(),
        bad_more: false,
        skipped: 0,
        skipped_lines: Vec::new(),
        unterminated: None,
        ratio: (0.0, 0.0),
        min_step_s: f64::INFINITY,
        gaps: Vec::new(),
        gap_count: 0,
        step: None,
        varies: [false; 3],
        firsts: [f64::NAN; 3],
        bytes: data_start,
    };
    let total = log.total_bytes;
    let (input, _) = chunks::input_of(source);
    let stop = AtomicBool::new(false);
    let token = cancel.clone();
    let consumed = chunks::for_each_chunk(
        input,
        &log.name,
        data_start,
        total,
        &spec,
        &stop,
        &mut |chunk| {
            state.consume(chunk, sink)?;
            progress(Progress {
                done: state.bytes,
                total: Some(total),
            });
            if token.is_cancelled() {
                return Err(ImportError::Cancelled(Location::file(&state.name)));
            }
            Ok(())
        },
    );
    if let Err(e) = consumed {
        // A token cancelled while the workers run also stops them.
        stop.store(true, std::sync::atomic::Ordering::Relaxed);
        return Err(state.with_bad_rows(e));
    }
    state.finish(
        thermostat,
        &columns,
        temperature,
        time_parser.kind(),
        log.dialect,
        warnings,
    )
}

/// The temperature source to use, with the gyro column when that is it.
fn choose_temperature(
    choice: TempSource,
    temp: Option<Found>,
    thermostat: Option<&ThermostatLog>,
    log: &OpenLog<'_>,
    headers: &[Header],
    warnings: &mut Vec<ImportWarning>,
) -> Result<(TempUsed, Option<Found>), ImportError> {
    let gyro = |t: Found| TempUsed::Gyro {
        column: headers[t.index].raw.clone(),
    };
    let chamber = |th: &ThermostatLog| TempUsed::Chamber {
        file: th.file.clone(),
        column: th.temp_column.clone(),
    };
    match (choice, temp, thermostat) {
        (TempSource::Auto, Some(t), th) => {
            if let Some(th) = th {
                warnings.push(ImportWarning::BothTemperatures {
                    gyro_column: headers[t.index].raw.clone(),
                    thermostat: th.file.clone(),
                    chamber_column: th.temp_column.clone(),
                });
            }
            Ok((gyro(t), Some(t)))
        }
        (TempSource::Gyro, Some(t), _) => Ok((gyro(t), Some(t))),
        (TempSource::Auto | TempSource::Chamber, _, Some(th)) => Ok((chamber(th), None)),
        (TempSource::Auto, None, None) => Err(ImportError::NoTemperature(log.header_at())),
        (TempSource::Gyro, None, _) => Err(ImportError::NoGyroTemperature {
            at: log.header_at(),
            available: quoted_list(headers.iter().map(|h| h.raw.as_str())),
        }),
        (TempSource::Chamber, _, None) => Err(ImportError::NoChamberTemperature(log.header_at())),
    }
}

/// A warning for each column that looks like a temperature but no role took (nor the
/// user marked unused), saying which temperature the import uses instead.
fn unused_temperatures(
    log: &OpenLog<'_>,
    found: &[Option<Found>],
    facts: &ColumnFacts,
    temperature: &TempUsed,
    warnings: &mut Vec<ImportWarning>,
) {
    let used = match temperature {
        TempUsed::Gyro { column } => UsedTemperature::Gyro(column.clone()),
        TempUsed::Chamber { file, column } => {
            UsedTemperature::Chamber(file.clone(), column.clone())
        }
    };
    for (i, h) in log.headers.iter().enumerate() {
        let taken = found.iter().flatten().any(|f| f.index == i);
        if !taken && !facts.unused(i) && looks_like_temperature(h) {
            warnings.push(ImportWarning::UnusedTemperatureColumn {
                file: log.name.clone(),
                column: h.raw.clone(),
                used: used.clone(),
            });
        }
    }
}

/// The time parser for this log: forced by the settings, or detected from the first
/// rows' time cells.
fn detect_time(
    log: &mut OpenLog<'_>,
    settings: &ImportSettings,
    time: Found,
) -> Result<TimeParser, ImportError> {
    let mut cells = Vec::new();
    while cells.len() < TIME_PROBE_ROWS && log.records.next_record()? {
        if log.records.len() == log.headers.len() {
            cells.push(log.records.field(time.index).to_vec());
        }
    }
    Ok(TimeParser::new(
        &settings.time_format,
        cells.iter().map(Vec::as_slice),
        log.dialect.decimal_comma,
    ))
}
