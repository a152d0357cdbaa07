//! Applying a calibration model to recorded data: every row of a points file or of a
//! raw turntable log gets the model's ω_c, Δω̂, ω̂ and the residual ω − ω̂.
//!
//! A points file is copied row for row (cells as they are) with the five columns
//! [`ADDED`] appended. A turntable log (any dialect the importer reads) is streamed
//! row for row, in constant memory, into [`LOG_COLUMNS`] in base units followed by
//! the same five columns (its measured rate is the true rate); numbers are written in
//! their shortest round-trip form.
//!
//! The temperature the model learned on (its provenance's
//! [`TemperatureInput`](crate::model_file::TemperatureInput)) decides which
//! temperature a log is read with ([`temperature_plan`]); a log that cannot provide
//! it is an error before anything is written.
//!
//! Rows outside the modelling range are counted. A raw log's readings scatter around
//! each plateau's mean, and the range is made of plateau means, so the rows of the
//! outermost plateaus fall partly outside it by their noise alone: only rows beyond
//! the range by more than [`RANGE_MARGIN_FRACTION`] of its span count
//! ([`RangeCounts`]), and their `expanded_uncertainty_dps` is left empty: U is not
//! backed by calibration data there. U is that of a plateau mean of the row's sample
//! count for a points row, and of a single reading for a log row.

use std::io::{self, Write};
use std::path::Path;

use crate::import::{
    ImportError, ImportSettings, LogSource, TempSource, TempUsed, ThermostatLog, TurntableMapping,
    stream_turntable,
};
use crate::model_file::{CalibrationModel, Estimate, TemperatureInput, TemperatureKind};
use crate::points::table::{PointsFileError, read_points_file};
use crate::progress::CancelToken;

/// The columns `apply` adds.
pub const ADDED: [&str; 5] = [
    "omega_c_dps",
    "delta_omega_est_dps",
    "rate_est_dps",
    "residual_dps",
    "expanded_uncertainty_dps",
];

/// The base-unit columns a turntable log is written with, before [`ADDED`].
pub const LOG_COLUMNS: [&str; 5] = ["time_s", "command_dps", "rate_dps", "voltage_v", "temp_c"];

/// A row counts as outside the modelling range when u or T is beyond it by more than
/// this fraction of the range's span (the scatter of raw readings around the
/// outermost plateaus' means stays within it).
pub const RANGE_MARGIN_FRACTION: f64 = 0.02;

/// What `apply` compensates with: a model file, or a calibration record
/// ([`crate::firmware::RecordModel`]) evaluated in float32 as firmware does.
pub trait Compensator {
    /// ω_c, Δω̂ and ω̂ at (u in V, T in °C), deg/s.
    fn estimate(&self, voltage_v: f64, temperature_c: f64) -> Estimate;
    /// The modelling range `[u_min, u_max, T_min, T_max]`, V and °C.
    fn modelling_range(&self) -> [f64; 4];
    /// The temperature the model learned on, when recorded (an empty column: the
    /// importer's usual column of that source).
    fn temperature(&self) -> Option<TemperatureInput>;
    /// The expanded uncertainty U at (u, T) for a result averaged over `samples`
    /// readings, deg/s; `None` when the model carries no uncertainty budget (a
    /// calibration record carries none).
    fn expanded_uncertainty_dps(
        &self,
        _voltage_v: f64,
        _temperature_c: f64,
        _samples: u64,
    ) -> Option<f64> {
        None
    }
}

impl Compensator for CalibrationModel {
    fn estimate(&self, voltage_v: f64, temperature_c: f64) -> Estimate {
        CalibrationModel::estimate(self, voltage_v, temperature_c)
    }

    fn modelling_range(&self) -> [f64; 4] {
        let [u, t] = &self.inputs().variables;
        [u.min, u.max, t.min, t.max]
    }

    fn temperature(&self) -> Option<TemperatureInput> {
        self.provenance().temperature.clone()
    }

    fn expanded_uncertainty_dps(
        &self,
        voltage_v: f64,
        temperature_c: f64,
        samples: u64,
    ) -> Option<f64> {
        CalibrationModel::expanded_uncertainty_dps(self, voltage_v, temperature_c, samples)
    }
}

/// Why data could not be compensated.
#[derive(Debug, thiserror::Error)]
pub enum ApplyError {
    /// The turntable or thermostat log could not be read.
    #[error(transparent)]
    Import(#[from] ImportError),
    /// The points file could not be read.
    #[error(transparent)]
    Points(#[from] PointsFileError),
    /// The points file could not be copied.
    #[error("{file}: {source}")]
    Csv {
        /// The points file.
        file: String,
        /// The CSV error.
        source: csv::Error,
    },
    /// Writing the output failed.
    #[error("writing the compensated rows: {0}")]
    Write(#[from] io::Error),
    /// The model learned on the chamber temperature, and no thermostat log was given.
    #[error(
        "the model learned on the chamber temperature (thermostat column '{column}'), \
         so the log needs its thermostat log: add --thermostat F"
    )]
    NeedsThermostat {
        /// The thermostat column the model learned on.
        column: String,
    },
    /// The model learned on the gyro's own sensor and the log has no column that
    /// role detection takes for it.
    #[error(
        "{at}: the model learned on the gyro temperature ('{column}'), but no column of \
         this log is the gyro temperature (the columns are {available}); name it with \
         --temp-col"
    )]
    NoGyroColumn {
        /// The log's header line.
        at: crate::location::Location,
        /// The column the model learned on.
        column: String,
        /// The log's headers, quoted and comma-separated.
        available: String,
    },
    /// The log was read with another temperature than the model learned on.
    #[error(
        "the model learned on the {expected} temperature ('{expected_column}') but the log \
         gave the {found} temperature ('{found_column}'); {remedy}"
    )]
    TemperatureMismatch {
        /// `gyro` or `chamber`: what the model learned on.
        expected: &'static str,
        /// Its column.
        expected_column: String,
        /// What the log provided.
        found: &'static str,
        /// Its column.
        found_column: String,
        /// Which flag fixes it.
        remedy: &'static str,
    },
}

/// Rows compensated and how many lie outside the modelling range.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RangeCounts {
    /// Rows written.
    pub rows: u64,
    /// Rows outside the modelling range at all.
    pub outside: u64,
    /// Rows outside it by more than [`RANGE_MARGIN_FRACTION`] of its span (raw log
    /// rows), or outside it at all (points rows, which are plateau means).
    pub beyond_margin: u64,
}

impl RangeCounts {
    /// A warning for people when rows lie beyond the margin, saying what to do; `None`
    /// when none do.
    pub fn warning(&self, model: &dyn Compensator) -> Option<String> {
        if self.beyond_margin == 0 {
            return None;
        }
        let [u_min, u_max, t_min, t_max] = model.modelling_range();
        Some(format!(
            "{} of {} rows lie outside the modelling range (u {} … {} V, T {} … {} °C; \
             points rows at all, raw readings by more than {:.0} % of its span); the model \
             extrapolates there and \
             its rates are not backed by calibration data. Calibrate over the rates and \
             temperatures the data covers, or leave those rows out",
            self.beyond_margin,
            self.rows,
            u_min,
            u_max,
            t_min,
            t_max,
            RANGE_MARGIN_FRACTION * 100.0
        ))
    }
}

/// `[u_min, u_max, T_min, T_max]` widened on each side by [`RANGE_MARGIN_FRACTION`]
/// of its span: the in-range box of `apply` and of every firmware format.
pub fn widened([u_min, u_max, t_min, t_max]: [f64; 4]) -> [f64; 4] {
    let mu = RANGE_MARGIN_FRACTION * (u_max - u_min);
    let mt = RANGE_MARGIN_FRACTION * (t_max - t_min);
    [u_min - mu, u_max + mu, t_min - mt, t_max + mt]
}

/// The modelling range and it widened by the margin, `[u_lo, u_hi, t_lo, t_hi]`.
struct Range {
    inner: [f64; 4],
    outer: [f64; 4],
}

impl Range {
    fn of(model: &dyn Compensator) -> Self {
        let inner = model.modelling_range();
        Self {
            inner,
            outer: widened(inner),
        }
    }

    /// Count a reading: a raw one (`noisy`) is judged with the margin, a plateau mean
    /// (a points row) without. Whether it is within the range so judged.
    fn count(&self, counts: &mut RangeCounts, u: f64, t: f64, noisy: bool) -> bool {
        let inside = |r: &[f64; 4]| (r[0]..=r[1]).contains(&u) && (r[2]..=r[3]).contains(&t);
        counts.rows += 1;
        if !inside(&self.inner) {
            counts.outside += 1;
            if !noisy || !inside(&self.outer) {
                counts.beyond_margin += 1;
                return false;
            }
        }
        true
    }
}

/// The `expanded_uncertainty_dps` cell: U of `model` at the reading averaged over
/// `samples` samples; empty without a budget, outside the range, or where the
/// verification set has no point in the reading's rate band.
fn push_uncertainty(
    line: &mut String,
    model: &dyn Compensator,
    u: f64,
    t: f64,
    samples: u64,
    inside: bool,
) {
    if inside && let Some(x) = model.expanded_uncertainty_dps(u, t, samples) {
        push_number(line, x);
    }
}

/// How a log's temperature must be read for `model`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TemperaturePlan {
    /// The model does not say (an older file): the importer's usual choice.
    AsFound,
    /// The turntable log's own column (the gyro's sensor), by header.
    Gyro(String),
    /// The thermostat log's chamber temperature, by header.
    Chamber(String),
}

/// The temperature `model` learned on, as a plan for reading a log; a chamber model
/// without a thermostat log is an error. A log is matched by the source and role of
/// its temperature column, as `points` finds it, never by the header the model
/// learned from (another logger names the same sensor differently); `mapping` is
/// left as the user gave it.
pub fn temperature_plan(
    model: &dyn Compensator,
    _mapping: &mut TurntableMapping,
    has_thermostat: bool,
) -> Result<TemperaturePlan, ApplyError> {
    let Some(t) = model.temperature() else {
        return Ok(TemperaturePlan::AsFound);
    };
    Ok(match t.source {
        TemperatureKind::Gyro => TemperaturePlan::Gyro(t.column.clone()),
        TemperatureKind::Chamber => {
            if !has_thermostat {
                return Err(ApplyError::NeedsThermostat {
                    column: t.column.clone(),
                });
            }
            TemperaturePlan::Chamber(t.column.clone())
        }
    })
}

/// Whether the temperature an import used is the one `plan` asks for.
fn check_temperature(plan: &TemperaturePlan, used: &TempUsed) -> Result<(), ApplyError> {
    let (found, found_column) = (used.source().as_str(), used.column().to_owned());
    match plan {
        TemperaturePlan::AsFound => Ok(()),
        TemperaturePlan::Gyro(c) if found == "gyro" => {
            let _ = c;
            Ok(())
        }
        TemperaturePlan::Chamber(_) if found == "chamber" => Ok(()),
        TemperaturePlan::Gyro(c) => Err(ApplyError::TemperatureMismatch {
            expected: "gyro",
            expected_column: c.clone(),
            found,
            found_column,
            remedy: "name the log's gyro temperature column with --temp-col",
        }),
        TemperaturePlan::Chamber(c) => Err(ApplyError::TemperatureMismatch {
            expected: "chamber",
            expected_column: c.clone(),
            found,
            found_column,
            remedy: "give the thermostat log with --thermostat and read the chamber \
                     temperature from it",
        }),
    }
}

/// Appends `x` in its shortest round-trip form (`34200.0`, `-0.0084`, `1e-7`; `NaN`
/// and `inf` as such), which every CSV reader parses back to the same `f64`.
///
/// zmij's Schubfach conversion rather than `{}`: on a 2 M-row log, `fogcal apply`
/// spent 47 % of its time in the standard library's float formatting; with zmij the
/// 10 M-row log goes through the bundled session's auto-tuned model in 4.75 s instead
/// of 9.97 s (1.0 → 2.1 M rows/s, release build, 19 MB max RSS either way).
fn push_number(line: &mut String, x: f64) {
    line.push_str(zmij::Buffer::new().format(x));
}

/// Stream the turntable log `source` through `model` into `out` as CSV
/// ([`LOG_COLUMNS`] then [`ADDED`]); see the module docs. Memory does not grow with
/// the log. On error the output is incomplete and must be discarded.
pub fn apply_log(
    model: &dyn Compensator,
    source: &LogSource,
    settings: &ImportSettings,
    thermostat: Option<&ThermostatLog>,
    out: &mut dyn Write,
    cancel: &CancelToken,
) -> Result<RangeCounts, ApplyError> {
    let mut settings = settings.clone();
    let plan = temperature_plan(model, &mut settings.turntable, thermostat.is_some())?;
    // The log is read with the temperature source the model learned on.
    settings.temp_source = match plan {
        TemperaturePlan::AsFound => settings.temp_source,
        TemperaturePlan::Gyro(_) => TempSource::Gyro,
        TemperaturePlan::Chamber(_) => TempSource::Chamber,
    };
    let mut out = io::BufWriter::with_capacity(1 << 16, out);
    let mut header = LOG_COLUMNS.join(",");
    for c in ADDED {
        header.push(',');
        header.push_str(c);
    }
    header.push('\n');
    out.write_all(header.as_bytes())?;
    let range = Range::of(model);
    let mut counts = RangeCounts::default();
    let mut line = String::with_capacity(256);
    let mut write_error: Option<io::Error> = None;
    let summary = stream_turntable(
        source,
        &settings,
        thermostat,
        &mut |_| {},
        cancel,
        &mut |s| {
            if write_error.is_some() {
                return;
            }
            let inside = range.count(&mut counts, s.voltage_v, s.temp_c, true);
            let e = model.estimate(s.voltage_v, s.temp_c);
            line.clear();
            push_number(&mut line, s.time_s);
            line.push(',');
            if let Some(c) = s.command_dps {
                push_number(&mut line, c);
            }
            for x in [
                s.rate_dps,
                s.voltage_v,
                s.temp_c,
                e.omega_c_dps,
                e.delta_omega_est_dps,
                e.rate_est_dps,
                s.rate_dps - e.rate_est_dps,
            ] {
                line.push(',');
                push_number(&mut line, x);
            }
            line.push(',');
            // A raw log's row is a single reading.
            push_uncertainty(&mut line, model, s.voltage_v, s.temp_c, 1, inside);
            line.push('\n');
            if let Err(err) = out.write_all(line.as_bytes()) {
                write_error = Some(err);
            }
        },
    )
    .map_err(|e| match (e, &plan) {
        // `--temp-source gyro` came from the model, not from the user.
        (ImportError::NoGyroTemperature { at, available }, TemperaturePlan::Gyro(column)) => {
            ApplyError::NoGyroColumn {
                at,
                column: column.clone(),
                available,
            }
        }
        (e, _) => ApplyError::Import(e),
    })?;
    if let Some(e) = write_error {
        return Err(e.into());
    }
    check_temperature(&plan, &summary.temperature)?;
    out.flush()?;
    Ok(counts)
}

/// Copy the points file `input` through `model` into `out` (cells as they are, then
/// [`ADDED`]).
pub fn apply_points(
    model: &dyn Compensator,
    input: &Path,
    out: &mut dyn Write,
) -> Result<RangeCounts, ApplyError> {
    let csv_err = |source| ApplyError::Csv {
        file: input.display().to_string(),
        source,
    };
    // Validated values for the computation; the raw cells for the copy.
    let points = read_points_file(input)?;
    let mut raw = csv::ReaderBuilder::new()
        .has_headers(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(input)
        .map_err(csv_err)?;
    let header = raw.headers().map_err(csv_err)?.clone();
    let rows: Vec<csv::StringRecord> = raw
        .records()
        .filter(|r| r.as_ref().map_or(true, |r| r.iter().any(|c| !c.is_empty())))
        .collect::<Result<_, _>>()
        .map_err(csv_err)?;
    if rows.len() != points.len() {
        return Err(ApplyError::Write(io::Error::other(format!(
            "{}: {} rows read as points but {} as CSV records",
            input.display(),
            points.len(),
            rows.len()
        ))));
    }
    let range = Range::of(model);
    let mut counts = RangeCounts::default();
    let mut csv = csv::Writer::from_writer(out);
    csv.write_record(header.iter().chain(ADDED))
        .map_err(csv_err)?;
    for (rec, p) in rows.iter().zip(&points) {
        let inside = range.count(&mut counts, p.voltage_v, p.temperature_c, false);
        let e = model.estimate(p.voltage_v, p.temperature_c);
        let mut extra = [
            e.omega_c_dps,
            e.delta_omega_est_dps,
            e.rate_est_dps,
            p.rate_dps - e.rate_est_dps,
        ]
        .map(|x| {
            let mut s = String::new();
            push_number(&mut s, x);
            s
        })
        .to_vec();
        // A points row is a plateau mean of its own sample count.
        let mut cell = String::new();
        push_uncertainty(
            &mut cell,
            model,
            p.voltage_v,
            p.temperature_c,
            p.samples,
            inside,
        );
        extra.push(cell);
        csv.write_record(rec.iter().chain(extra.iter().map(String::as_str)))
            .map_err(csv_err)?;
    }
    csv.flush()?;
    Ok(counts)
}
