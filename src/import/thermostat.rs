//! Thermostat (climatic chamber) logs: time and chamber temperature at about 1 Hz,
//! read whole (a day's log is a few hundred kB) and interpolated in time.

use std::path::{Path, PathBuf};

use crate::location::Location;

use super::dialect::Dialect;
use super::error::{BadCell, ImportError, MAX_LISTED, Role, Span, TimeKind};
use super::header_rows::{check_bad_rows_pct, check_skipped_share};
use super::number::{NumberError, parse_cell, quoted_decimal_comma};
use super::probe::constant_columns;
use super::roles::{ColumnFacts, Want, resolve};
use super::settings::ImportSettings;
use super::source::{LogSource, OpenLog};
use super::time::{TimeError, TimeParser};
use super::warning::ImportWarning;

/// A thermostat log: chamber temperature against time, on the turntable log's clock
/// (the settings' `thermo_offset_s` already added).
#[derive(Clone, Debug, PartialEq)]
pub struct ThermostatLog {
    /// The file, as named in messages.
    pub file: PathBuf,
    /// How the file was written.
    pub dialect: Dialect,
    /// The header of the time column used.
    pub time_column: String,
    /// The header of the temperature column used.
    pub temp_column: String,
    /// What its time stamps were.
    pub time_kind: TimeKind,
    /// Rows skipped for a bad value (`skip_bad_rows`).
    pub skipped_rows: u64,
    /// The first skipped lines.
    pub skipped_lines: Vec<u64>,
    /// Notices (a dropped incomplete last line, skipped rows).
    pub warnings: Vec<ImportWarning>,
    times_s: Vec<f64>,
    temps_c: Vec<f64>,
    /// The median step between time stamps, s (0 for a single sample): how far
    /// past either end the log still answers, with the end value.
    interval_s: f64,
}

impl ThermostatLog {
    /// Chamber temperature at `t_s`, °C, linearly interpolated between the samples
    /// around it. Up to one sample interval (the median step) before the first or
    /// after the last sample the end value holds; further out `None`. At a repeated
    /// time stamp the later sample wins.
    pub fn temp_at(&self, t_s: f64) -> Option<f64> {
        let i = self.times_s.partition_point(|&x| x < t_s);
        self.interpolate(i, t_s)
    }

    /// `T(t)` given `i`, the first index with `times[i] >= t`.
    #[inline]
    fn interpolate(&self, i: usize, t_s: f64) -> Option<f64> {
        let Some(&t1) = self.times_s.get(i) else {
            let last = *self.times_s.last()?;
            return (t_s - last <= self.interval_s)
                .then(|| self.temps_c.last().copied())
                .flatten();
        };
        if t1 == t_s {
            // The last of equal time stamps.
            let j = i + self.times_s[i..].partition_point(|&x| x == t_s) - 1;
            return Some(self.temps_c[j]);
        }
        if i == 0 {
            return (t1 - t_s <= self.interval_s).then_some(self.temps_c[0]);
        }
        let (t0, y0, y1) = (self.times_s[i - 1], self.temps_c[i - 1], self.temps_c[i]);
        Some(y0 + (y1 - y0) * (t_s - t0) / (t1 - t0))
    }

    /// First and last time stamps, s.
    pub fn span(&self) -> Span {
        // A log always has at least one sample: reading rejects a header-only file.
        Span {
            start_s: self.times_s.first().copied().unwrap_or(f64::NAN),
            end_s: self.times_s.last().copied().unwrap_or(f64::NAN),
        }
    }

    /// The median step between time stamps, s: the slack allowed at either end.
    pub fn interval_s(&self) -> f64 {
        self.interval_s
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times_s.len()
    }

    /// Whether the log has no samples (never true for a log that was read).
    pub fn is_empty(&self) -> bool {
        self.times_s.is_empty()
    }

    /// Time stamps, s, never decreasing.
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }

    /// Chamber temperatures, °C, one per time stamp.
    pub fn temps_c(&self) -> &[f64] {
        &self.temps_c
    }
}

/// Interpolation along a thermostat log for time stamps that never decrease (the
/// turntable log's), advancing a cursor instead of searching.
pub(crate) struct Cursor<'a> {
    log: &'a ThermostatLog,
    i: usize,
}

impl<'a> Cursor<'a> {
    pub(crate) fn new(log: &'a ThermostatLog) -> Self {
        Self { log, i: 0 }
    }

    /// Same as [`ThermostatLog::temp_at`] when called with non-decreasing times.
    #[inline]
    pub(crate) fn temp_at(&mut self, t_s: f64) -> Option<f64> {
        let times = &self.log.times_s;
        if self.i > 0 && times[self.i - 1] >= t_s {
            return self.log.temp_at(t_s);
        }
        while self.i < times.len() && times[self.i] < t_s {
            self.i += 1;
        }
        self.log.interpolate(self.i, t_s)
    }
}

/// Read a thermostat log from a file.
pub fn read_thermostat(
    path: &Path,
    settings: &ImportSettings,
) -> Result<ThermostatLog, ImportError> {
    read_thermostat_from(&LogSource::file(path), settings)
}

/// Read a thermostat log from a file or from bytes in memory, with the columns of
/// `settings.thermostat`, its time format, and `thermo_offset_s` added to every time.
/// Bad rows are refused (the first [`MAX_LISTED`] listed) or skipped with
/// `skip_bad_rows`; a last line without a line end is dropped with a warning.
pub fn read_thermostat_from(
    source: &LogSource,
    settings: &ImportSettings,
) -> Result<ThermostatLog, ImportError> {
    let mapping = &settings.thermostat;
    check_bad_rows_pct(settings.max_bad_rows_pct)?;
    let mut log = OpenLog::open(source, settings.header_rows)?;
    let constant = constant_columns(
        source,
        log.dialect.delimiter,
        log.data_line,
        log.headers.len(),
    );
    let facts = ColumnFacts::new(&log.headers, &mapping.unused, constant);
    let wants = [
        Want {
            role: Role::ThermoTime,
            explicit: mapping.time.as_deref(),
            required: true,
            unit: settings.thermo_time_unit.map(|u| u.unit()),
        },
        Want {
            role: Role::ThermoTemp,
            explicit: mapping.temp.as_deref(),
            required: true,
            unit: settings.thermo_temp_unit.map(|u| u.unit()),
        },
    ];
    let found = resolve(&log.headers, &wants, &facts, &log.header_at())?;
    let [Some(time), Some(temp)] = found[..] else {
        // `resolve` returns a column for every required role or an error.
        return Err(ImportError::MissingColumn {
            at: log.header_at(),
            role: Role::ThermoTemp,
            available: String::new(),
            note: String::new(),
        });
    };
    let decimal_comma = log.dialect.decimal_comma;
    let delimiter = log.dialect.delimiter;
    // (line, time cell, temperature, the temperature cell when it is bad)
    type RawRow = (u64, Vec<u8>, Result<f64, NumberError>, Vec<u8>);
    let mut rows: Vec<RawRow> = Vec::new();
    while log.next_row()? {
        let cell = log.records.field(time.index).to_vec();
        let temp_cell = log.records.field(temp.index);
        let temp_c =
            parse_cell(temp_cell, delimiter, decimal_comma).map(|x| temp.conversion.apply(x));
        let bad_cell = if temp_c.is_err() {
            temp_cell.to_vec()
        } else {
            Vec::new()
        };
        rows.push((log.records.line_no(), cell, temp_c, bad_cell));
    }
    let parser = TimeParser::new(
        &settings.time_format,
        rows.iter().take(100).map(|r| r.1.as_slice()),
        decimal_comma,
    );
    let (mut times_s, mut temps_c) = (
        Vec::with_capacity(rows.len()),
        Vec::with_capacity(rows.len()),
    );
    let mut previous: Option<(f64, u64)> = None;
    let (mut bad, mut skipped, mut skipped_lines) = (Vec::new(), 0u64, Vec::new());
    let mut first_bad: Option<BadCell> = None;
    let time_header = log.headers[time.index].raw.clone();
    let temp_header = log.headers[temp.index].raw.clone();
    for (line, cell, temp_c, temp_cell) in rows {
        let t = match parser.parse(&cell, decimal_comma, time.conversion) {
            Err(TimeError::Number(NumberError::Invalid))
                if quoted_decimal_comma(&cell, delimiter, decimal_comma) =>
            {
                parser.parse(&cell, true, time.conversion)
            }
            other => other,
        };
        let problem = match (&t, &temp_c) {
            (Err(TimeError::Number(NumberError::NotFinite)), _) => {
                Some((&time_header, "a finite number", &cell[..]))
            }
            (Err(_), _) => Some((&time_header, parser.expected(decimal_comma), &cell[..])),
            (_, Err(NumberError::NotFinite)) => {
                Some((&temp_header, "a finite number", &temp_cell[..]))
            }
            (_, Err(NumberError::Invalid)) if decimal_comma => Some((
                &temp_header,
                "a number with a decimal comma",
                &temp_cell[..],
            )),
            (_, Err(NumberError::Invalid)) => Some((&temp_header, "a number", &temp_cell[..])),
            _ => None,
        };
        if let Some((column, expected, found)) = problem {
            let found = String::from_utf8_lossy(found).into_owned();
            let at = Location::cell(&log.name, line, column.clone());
            if first_bad.is_none() {
                first_bad = Some(BadCell {
                    at: at.clone(),
                    expected,
                    found: found.clone(),
                });
            }
            skipped += 1;
            if skipped_lines.len() < MAX_LISTED {
                skipped_lines.push(line);
            }
            if !settings.skip_bad_rows {
                if bad.len() == MAX_LISTED {
                    return Err(ImportError::BadRows {
                        file: Location::file(&log.name),
                        cells: bad,
                        more: true,
                    });
                }
                bad.push(BadCell {
                    at,
                    expected,
                    found,
                });
            }
            continue;
        }
        let (Ok(t), Ok(temp_c)) = (t, temp_c) else {
            continue;
        };
        let t = t + settings.thermo_offset_s;
        if let Some((t0, line0)) = previous
            && t < t0
        {
            return Err(ImportError::TimeBackwards {
                at: Location::cell(&log.name, line, time_header),
                found_s: t,
                previous_s: t0,
                previous_line: line0,
            });
        }
        previous = Some((t, line));
        times_s.push(t);
        temps_c.push(temp_c);
    }
    if !bad.is_empty() {
        return Err(ImportError::BadRows {
            file: Location::file(&log.name),
            cells: bad,
            more: false,
        });
    }
    if times_s.is_empty() {
        return Err(log.header_only());
    }
    check_skipped_share(
        &log.name,
        times_s.len() as u64,
        skipped,
        settings.max_bad_rows_pct,
        first_bad.as_ref(),
    )?;
    let mut warnings = Vec::new();
    if let Some(line) = log.dropped_line {
        warnings.push(ImportWarning::IncompleteLastLine {
            file: log.name.clone(),
            line,
        });
    }
    if skipped > 0 {
        warnings.push(ImportWarning::SkippedRows {
            file: log.name.clone(),
            count: skipped,
            lines: skipped_lines.clone(),
        });
    }
    let interval_s = median_step(&times_s);
    Ok(ThermostatLog {
        file: log.name.clone(),
        dialect: log.dialect,
        time_column: time_header,
        temp_column: temp_header,
        time_kind: parser.kind(),
        skipped_rows: skipped,
        skipped_lines,
        warnings,
        times_s,
        temps_c,
        interval_s,
    })
}

/// The median of the steps between consecutive times (0 with fewer than two).
fn median_step(times_s: &[f64]) -> f64 {
    let mut steps: Vec<f64> = times_s.windows(2).map(|w| w[1] - w[0]).collect();
    if steps.is_empty() {
        return 0.0;
    }
    let mid = steps.len() / 2;
    let (_, m, _) = steps.select_nth_unstable_by(mid, f64::total_cmp);
    *m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(text: &'static str) -> Result<ThermostatLog, ImportError> {
        read_thermostat_from(
            &LogSource::bytes("chamber.csv", text.as_bytes()),
            &ImportSettings::default(),
        )
    }

    #[test]
    fn ignores_the_set_point_and_interpolates_the_chamber_temperature() {
        let t =
            log("time [s],setpoint [°C],T_chamber [°C]\n0,20,18\n10,20,19\n20,20,19.5\n").unwrap();
        assert_eq!(t.temp_column, "T_chamber [°C]");
        assert_eq!(t.temp_at(0.0), Some(18.0));
        assert!((t.temp_at(2.5).unwrap() - 18.25).abs() < 1e-12);
        assert!((t.temp_at(15.0).unwrap() - 19.25).abs() < 1e-12);
        assert_eq!(t.temp_at(20.0), Some(19.5));
        // Within one sample interval (10 s) of either end the end value holds.
        assert_eq!(t.temp_at(29.9), Some(19.5));
        assert_eq!(t.temp_at(-9.9), Some(18.0));
        assert_eq!(t.temp_at(30.1), None);
        assert_eq!(t.temp_at(-10.1), None);
        assert_eq!(
            t.span(),
            Span {
                start_s: 0.0,
                end_s: 20.0
            }
        );
    }

    #[test]
    fn the_cursor_agrees_with_the_search_at_every_time() {
        let t = log("t;T\n0;1\n1;2\n1;5\n3;4\n").unwrap();
        let mut c = Cursor::new(&t);
        for k in -2..=40 {
            let ts = f64::from(k) * 0.1;
            assert_eq!(c.temp_at(ts), t.temp_at(ts), "t = {ts}");
        }
        assert_eq!(t.temp_at(1.0), Some(5.0));
    }

    #[test]
    fn recognises_other_lab_names_for_the_chamber_temperature() {
        // (header, column of the chamber temperature); time is the first column.
        let cases = [
            ("Zeit (s);Kammer Temp (°C)", 1),
            ("Time;chamber temp", 1),
            ("t;T", 1),
            ("time;temperature;set temp", 1),
            ("Zeit;Sollwert;Kammer", 2),
            ("time;SP;PV", 2),
        ];
        for (head, col) in cases {
            let n = head.split(';').count();
            let row = |t: u32, temp: u32| {
                let mut cells = vec!["7".to_owned(); n];
                cells[0] = t.to_string();
                cells[col] = temp.to_string();
                cells.join(";")
            };
            let text = format!("{head}\n{}\n{}\n", row(0, 20), row(1, 21));
            let source = LogSource::bytes("c.csv", text.into_bytes());
            let t = read_thermostat_from(&source, &ImportSettings::default()).unwrap();
            assert_eq!(t.temp_at(0.5), Some(20.5), "{head}");
        }
    }

    #[test]
    fn rejects_time_going_backwards_in_a_thermostat_log() {
        let err = log("time,T\n0,20\n5,20\n4,20\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "chamber.csv:4, column 'time': time goes backwards: 4 s after 5 s on line 3; \
             expected time stamps that never decrease"
        );
    }
}
