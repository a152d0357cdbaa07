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

use super::chunks::{self, Chunk, ChunkError, Row, RowSpec};
use super::dialect::Dialect;
use super::error::{
    BadCell, ImportError, MAX_LISTED, MAX_VOLTAGE_V, RateMismatch, Role, Span, SpanMismatch,
    TimeKind,
};
use super::header::Header;
use super::header_rows::{check_bad_rows_pct, check_skipped_share};
use super::probe::constant_columns;
use super::roles::{ColumnFacts, Found, Want, quoted_list, resolve};
use super::settings::{ImportSettings, TempSource};
use super::source::{LogSource, OpenLog};
use super::thermostat::{Cursor, ThermostatLog};
use super::time::TimeParser;
use super::warning::ImportWarning;

/// Rows looked at to detect the time format.
const TIME_PROBE_ROWS: usize = 100;

/// A step between time stamps longer than this many of the shortest step is a gap in
/// logging.
const GAP_STEPS: f64 = 5.0;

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
    /// The first [`MAX_LISTED`] skipped lines.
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
/// (the first [`MAX_LISTED`] are listed) or, with `skip_bad_rows`, skipped and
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

/// The in-order part of a turntable import.
struct Stream<'h> {
    name: PathBuf,
    headers: &'h [Header],
    header_line: u64,
    skip_bad_rows: bool,
    max_bad_rows_pct: f64,
    /// The first bad cell, for the message when too many rows are bad.
    first_bad: Option<BadCell>,
    cursor: Option<Cursor<'h>>,
    /// Command, rate, voltage, gyro temperature.
    columns: [Option<Found>; 4],
    time: Found,
    /// Physical lines before the next chunk.
    lines_before: u64,
    rows: u64,
    first: Option<f64>,
    previous: Option<(f64, u64)>,
    outside: Option<Location>,
    bad: Vec<BadCell>,
    bad_more: bool,
    skipped: u64,
    skipped_lines: Vec<u64>,
    unterminated: Option<u64>,
    /// `Σ ω·ω_cmd` and `Σ ω_cmd²` over the ends of the command steps.
    ratio: (f64, f64),
    /// The shortest positive step between time stamps so far, s.
    min_step_s: f64,
    /// Gaps inside a commanded step: the first [`MAX_LISTED`], and how many.
    gaps: Vec<ImportWarning>,
    gap_count: u64,
    /// The current command step's value and the last measured rate in it.
    step: Option<(f64, f64)>,
    /// Whether time, rate and voltage changed, and their first values.
    varies: [bool; 3],
    firsts: [f64; 3],
    bytes: u64,
}

impl Stream<'_> {
    /// Check and pass on the rows of the next chunk.
    fn consume(
        &mut self,
        chunk: Chunk,
        sink: &mut dyn FnMut(&TurntableSample),
    ) -> Result<(), ImportError> {
        let base = self.lines_before;
        let mut bad = chunk.bad.iter().peekable();
        for row in &chunk.rows {
            while let Some(b) = bad.next_if(|b| b.line < row.line) {
                self.bad_row(base + u64::from(b.line), b.column, b.expected, &b.found)?;
            }
            self.row(base, row, sink)?;
        }
        for b in bad {
            self.bad_row(base + u64::from(b.line), b.column, b.expected, &b.found)?;
        }
        let kept = chunk.bad.len() as u64;
        if chunk.bad_count > kept {
            // Bad rows past those kept by the chunk: counted, not listed.
            self.skipped += chunk.bad_count - kept;
            if !self.skip_bad_rows {
                self.bad_more = true;
                return Err(self.bad_rows_error());
            }
        }
        if let Some(e) = chunk.error {
            return Err(match e {
                ChunkError::FieldCount { line, found } => ImportError::FieldCount {
                    at: Location::line(&self.name, base + u64::from(line)),
                    expected: self.headers.len(),
                    found,
                    header_line: self.header_line,
                },
                ChunkError::Records(e) => chunks::shift_line(e, base),
            });
        }
        if let Some(line) = chunk.unterminated {
            self.unterminated = Some(base + u64::from(line));
        }
        self.lines_before += chunk.lines;
        self.bytes = chunk.end;
        Ok(())
    }

    /// One good row.
    #[inline]
    fn row(
        &mut self,
        base: u64,
        row: &Row,
        sink: &mut dyn FnMut(&TurntableSample),
    ) -> Result<(), ImportError> {
        let line = base + u64::from(row.line);
        let time_s = row.time_s;
        if let Some((t0, line0)) = self.previous
            && time_s < t0
        {
            return Err(ImportError::TimeBackwards {
                at: self.cell(line, self.time),
                found_s: time_s,
                previous_s: t0,
                previous_line: line0,
            });
        }
        let [command, rate_dps, voltage_v, gyro_temp] = row.values;
        if voltage_v.abs() > MAX_VOLTAGE_V {
            let voltage = self.columns[2].unwrap_or(self.time);
            return Err(ImportError::ImplausibleVoltage {
                at: self.cell(line, voltage),
                found_v: voltage_v,
            });
        }
        let before = self.previous.replace((time_s, line));
        if self.first.is_none() {
            self.first = Some(time_s);
            self.firsts = [time_s, rate_dps, voltage_v];
        } else {
            for (k, x) in [time_s, rate_dps, voltage_v].into_iter().enumerate() {
                self.varies[k] |= x != self.firsts[k];
            }
        }
        let command_dps = self.columns[0].map(|_| command);
        if let Some((t0, line0)) = before {
            let dt = time_s - t0;
            if dt > GAP_STEPS * self.min_step_s
                && let (Some(c), Some((c0, _))) = (command_dps, self.step)
                && c == c0
            {
                self.gap(line0, line, dt, c);
            }
            if dt > 0.0 && dt < self.min_step_s {
                self.min_step_s = dt;
            }
        }
        if let Some(c) = command_dps {
            match self.step {
                Some((c0, _)) if c0 == c => {}
                _ => self.end_step(),
            }
            self.step = Some((c, rate_dps));
        }
        let temp_c = match (self.columns[3], self.cursor.as_mut()) {
            (Some(_), _) => Some(gyro_temp),
            (None, Some(c)) => c.temp_at(time_s),
            (None, None) => None,
        };
        self.rows += 1;
        match temp_c {
            Some(temp_c) if self.outside.is_none() => sink(&TurntableSample {
                time_s,
                command_dps,
                rate_dps,
                voltage_v,
                temp_c,
            }),
            Some(_) => {}
            None => {
                // Keep reading (and checking) to the end, to report the whole span.
                if self.outside.is_none() {
                    self.outside = Some(self.cell(line, self.time));
                }
            }
        }
        Ok(())
    }

    /// A gap in logging inside one commanded step, between `line0` and `line`.
    #[cold]
    fn gap(&mut self, line0: u64, line: u64, gap_s: f64, command_dps: f64) {
        self.gap_count += 1;
        if self.gaps.len() < MAX_LISTED {
            self.gaps.push(ImportWarning::TimeGap {
                file: self.name.clone(),
                line_before: line0,
                line_after: line,
                gap_s,
                interval_s: self.min_step_s,
                command_dps,
            });
        }
    }

    /// A row with a bad cell: skipped, or collected for the error.
    fn bad_row(
        &mut self,
        line: u64,
        column: usize,
        expected: &'static str,
        found: &str,
    ) -> Result<(), ImportError> {
        let at = Location::cell(&self.name, line, self.headers[column].raw.clone());
        self.skipped += 1;
        if self.skipped_lines.len() < MAX_LISTED {
            self.skipped_lines.push(line);
        }
        let cell = BadCell {
            at,
            expected,
            found: found.to_owned(),
        };
        if self.first_bad.is_none() {
            self.first_bad = Some(cell.clone());
        }
        if self.skip_bad_rows {
            return Ok(());
        }
        if self.bad.len() == MAX_LISTED {
            self.bad_more = true;
            return Err(self.bad_rows_error());
        }
        self.bad.push(cell);
        Ok(())
    }

    fn bad_rows_error(&mut self) -> ImportError {
        ImportError::BadRows {
            file: Location::file(&self.name),
            cells: std::mem::take(&mut self.bad),
            more: self.bad_more,
        }
    }

    /// `e`, or the bad rows collected before it (they come first in the file).
    fn with_bad_rows(&mut self, e: ImportError) -> ImportError {
        match e {
            ImportError::BadRows { .. } | ImportError::Cancelled(_) => e,
            _ if !self.bad.is_empty() => self.bad_rows_error(),
            e => e,
        }
    }

    /// Close the current command step: by its end the table has reached the commanded
    /// rate, so the measured rate there is compared with it.
    fn end_step(&mut self) {
        if let Some((c, w)) = self.step.take() {
            self.ratio.0 += w * c;
            self.ratio.1 += c * c;
        }
    }

    fn cell(&self, line: u64, col: Found) -> Location {
        Location::cell(&self.name, line, self.headers[col.index].raw.clone())
    }

    /// The checks that need the whole log, and the summary.
    fn finish(
        mut self,
        thermostat: Option<&ThermostatLog>,
        columns: &TurntableColumns,
        temperature: TempUsed,
        time_kind: TimeKind,
        dialect: Dialect,
        mut warnings: Vec<ImportWarning>,
    ) -> Result<ImportSummary, ImportError> {
        if !self.bad.is_empty() {
            return Err(self.bad_rows_error());
        }
        check_skipped_share(
            &self.name,
            self.rows,
            self.skipped,
            self.max_bad_rows_pct,
            self.first_bad.as_ref(),
        )?;
        if let Some(line) = self.unterminated {
            warnings.insert(
                0,
                ImportWarning::IncompleteLastLine {
                    file: self.name.clone(),
                    line,
                },
            );
        }
        let (Some(start_s), Some((end_s, _))) = (self.first, self.previous) else {
            return Err(ImportError::HeaderOnly(Location::line(
                &self.name,
                self.header_line,
            )));
        };
        let span = Span { start_s, end_s };
        if let (Some(first_outside), Some(th)) = (self.outside.take(), thermostat) {
            return Err(ImportError::ThermostatSpan(Box::new(SpanMismatch {
                thermostat: th.file.clone(),
                thermostat_span: th.span(),
                turntable: self.name.clone(),
                turntable_span: span,
                first_outside,
            })));
        }
        self.end_step();
        let (rc, cc) = self.ratio;
        if let Some(command_column) = &columns.command
            && cc > 0.0
        {
            // Least squares over the step ends: `Σ ω·ω_cmd / Σ ω_cmd²`.
            let ratio = rc / cc;
            if !(0.5..=2.0).contains(&ratio) {
                return Err(ImportError::RateMismatch(Box::new(RateMismatch {
                    file: Location::file(&self.name),
                    rate_column: columns.rate.clone(),
                    command_column: command_column.clone(),
                    ratio,
                    hint: ratio_hint(ratio),
                })));
            }
        }
        warnings.append(&mut self.gaps);
        if self.skipped > 0 {
            warnings.push(ImportWarning::SkippedRows {
                file: self.name.clone(),
                count: self.skipped,
                lines: self.skipped_lines.clone(),
            });
        }
        let constant_columns = [&columns.time, &columns.rate, &columns.voltage]
            .into_iter()
            .zip(self.varies)
            .filter(|&(_, varies)| !varies && self.rows > 1)
            .map(|(c, _)| c.clone())
            .collect();
        Ok(ImportSummary {
            file: self.name.clone(),
            dialect,
            columns: columns.clone(),
            temperature,
            time_kind,
            rows: self.rows,
            skipped_rows: self.skipped,
            skipped_lines: self.skipped_lines,
            constant_columns,
            warnings,
            bytes: self.bytes,
            span,
        })
    }
}

/// What a factor between measured and commanded rate suggests (with a leading `; `).
fn ratio_hint(ratio: f64) -> String {
    let deg_per_rad = 180.0 / std::f64::consts::PI;
    let known = [
        (
            deg_per_rad,
            "the commanded rate looks like rad/s read as deg/s, or the measured rate deg/s read as rad/s",
        ),
        (
            1.0 / deg_per_rad,
            "the measured rate looks like rad/s read as deg/s",
        ),
        (6.0, "the commanded rate looks like rpm read as deg/s"),
        (1.0 / 6.0, "the measured rate looks like rpm read as deg/s"),
        (-1.0, "one of the rates has the opposite sign"),
    ];
    known
        .iter()
        .find(|(f, _)| (ratio / f - 1.0).abs() < 0.1)
        .map_or_else(String::new, |(_, what)| format!("; {what}"))
}
