//! The in-order part of a turntable import: each chunk's rows checked and handed on
//! in file order (time never going backwards, plausible voltages, gaps inside a
//! commanded step, bad rows), and the checks that need the whole log.

use std::path::PathBuf;

use crate::location::Location;

use super::chunks::{self, Chunk, ChunkError, Row};
use super::dialect::Dialect;
use super::error::{
    BadCell, ImportError, MAX_LISTED, MAX_VOLTAGE_V, RateMismatch, Span, SpanMismatch, TimeKind,
};
use super::header::Header;
use super::header_rows::check_skipped_share;
use super::roles::Found;
use super::thermostat::{Cursor, ThermostatLog};
use super::turntable::{ImportSummary, TempUsed, TurntableColumns, TurntableSample};
use super::warning::ImportWarning;

/// A step between time stamps longer than this many of the shortest step is a gap in
/// logging.
const GAP_STEPS: f64 = 5.0;

/// The in-order part of a turntable import.
pub(super) struct Stream<'h> {
    pub(super) name: PathBuf,
    pub(super) headers: &'h [Header],
    pub(super) header_line: u64,
    pub(super) skip_bad_rows: bool,
    pub(super) max_bad_rows_pct: f64,
    /// The first bad cell, for the message when too many rows are bad.
    pub(super) first_bad: Option<BadCell>,
    pub(super) cursor: Option<Cursor<'h>>,
    /// Command, rate, voltage, gyro temperature.
    pub(super) columns: [Option<Found>; 4],
    pub(super) time: Found,
    /// Physical lines before the next chunk.
    pub(super) lines_before: u64,
    pub(super) rows: u64,
    pub(super) first: Option<f64>,
    pub(super) previous: Option<(f64, u64)>,
    pub(super) outside: Option<Location>,
    pub(super) bad: Vec<BadCell>,
    pub(super) bad_more: bool,
    pub(super) skipped: u64,
    pub(super) skipped_lines: Vec<u64>,
    pub(super) unterminated: Option<u64>,
    /// `Σ ω·ω_cmd` and `Σ ω_cmd²` over the ends of the command steps.
    pub(super) ratio: (f64, f64),
    /// The shortest positive step between time stamps so far, s.
    pub(super) min_step_s: f64,
    /// Gaps inside a commanded step: the first [`MAX_LISTED`], and how many.
    pub(super) gaps: Vec<ImportWarning>,
    pub(super) gap_count: u64,
    /// The current command step's value and the last measured rate in it.
    pub(super) step: Option<(f64, f64)>,
    /// Whether time, rate and voltage changed, and their first values.
    pub(super) varies: [bool; 3],
    pub(super) firsts: [f64; 3],
    pub(super) bytes: u64,
}

impl Stream<'_> {
    /// Check and pass on the rows of the next chunk.
    pub(super) fn consume(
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
    pub(super) fn with_bad_rows(&mut self, e: ImportError) -> ImportError {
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
    pub(super) fn finish(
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
