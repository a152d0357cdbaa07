//! The files a calibration produces, one format each, written the same way by
//! `fogcal fit`, `fogcal run` and the workbench: the points tables, the model file,
//! the JSON report, the C source and the per-point residuals.

use std::io;
use std::path::{Path, PathBuf};

use crate::fsio::{Overwrite, WriteError, ensure_writable, write_atomic, write_atomic_with};
use crate::model_file::CalibrationModel;
use crate::points::CalibrationPoint;
use crate::points::table::{COLUMNS, write_points};
use crate::report::html::{HtmlError, NumericalHealth, ReportInputs, ReportMeta, render_html};
use crate::report::{FitOutcome, Report};

/// The columns appended to the points table's in a residual table, as `fogcal apply`
/// appends them: the nominal rate ω_c, the model's Δω̂ and ω̂, and ω − ω̂; deg/s.
pub const ESTIMATE_COLUMNS: [&str; 4] = [
    "omega_c_dps",
    "delta_omega_est_dps",
    "rate_est_dps",
    "residual_dps",
];

/// The column after [`ESTIMATE_COLUMNS`]: the expanded uncertainty U of ω̂ at the
/// point's reading and sample count, deg/s, empty outside the calibrated range (as
/// `fogcal apply` writes it).
pub const UNCERTAINTY_COLUMN: &str = "expanded_uncertainty_dps";

/// The four estimate cells of a reading `(voltage_v, temp_c)` with true rate
/// `rate_dps`, in the order of [`ESTIMATE_COLUMNS`].
pub fn estimate_cells(
    model: &CalibrationModel,
    voltage_v: f64,
    temp_c: f64,
    rate_dps: f64,
) -> [f64; 4] {
    let e = model.estimate(voltage_v, temp_c);
    [
        e.omega_c_dps,
        e.delta_omega_est_dps,
        e.rate_est_dps,
        rate_dps - e.rate_est_dps,
    ]
}

/// Write the report as pretty JSON (the keys of `fogcal fit --report`).
pub fn write_report_json(
    path: &Path,
    report: &Report,
    overwrite: Overwrite,
) -> Result<(), WriteError> {
    // Serialising plain data with finite and non-finite floats into a Vec cannot fail
    // except on a map with non-string keys, which the report does not have.
    let mut bytes = serde_json::to_vec_pretty(report).map_err(|e| WriteError::Io {
        path: path.to_path_buf(),
        source: io::Error::other(e),
    })?;
    bytes.push(b'\n');
    write_atomic(path, &bytes, overwrite)
}

/// Write a points table with `comments` as its `#` header lines.
pub fn write_points_file(
    path: &Path,
    points: &[CalibrationPoint],
    comments: &[String],
    overwrite: Overwrite,
) -> Result<(), WriteError> {
    write_atomic_with(path, overwrite, |w| write_points(w, points, comments))
}

/// Write `points` (each with its set) as a points table with the
/// [`ESTIMATE_COLUMNS`] and [`UNCERTAINTY_COLUMN`] of `model` appended: the same
/// table as `fogcal apply` writes for a points file.
pub fn write_residuals(
    path: &Path,
    model: &CalibrationModel,
    points: &[CalibrationPoint],
    overwrite: Overwrite,
) -> Result<(), WriteError> {
    write_atomic_with(path, overwrite, |w| {
        let mut table = Vec::new();
        write_points(&mut table, points, &[])?;
        let mut lines = table
            .split(|b| *b == b'\n')
            .map(|l| l.strip_suffix(b"\r").unwrap_or(l));
        // The header is the points table's columns.
        lines.next();
        writeln!(
            w,
            "{},{},{UNCERTAINTY_COLUMN}",
            COLUMNS.join(","),
            ESTIMATE_COLUMNS.join(",")
        )?;
        for (p, line) in points.iter().zip(lines) {
            w.write_all(line)?;
            let cells = estimate_cells(model, p.voltage_v, p.temperature_c, p.rate_dps);
            for c in cells {
                write!(w, ",{c}")?;
            }
            write!(w, ",")?;
            if !model.is_extrapolation(p.voltage_v, p.temperature_c)
                && let Some(u) =
                    model.expanded_uncertainty_dps(p.voltage_v, p.temperature_c, p.samples)
            {
                write!(w, "{u}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}

/// The paths a set of outputs would write, checked before any work: every one must be
/// writable under `overwrite`, and no two may be the same file.
pub fn check_outputs(paths: &[PathBuf], overwrite: Overwrite) -> Result<(), WriteError> {
    for (i, p) in paths.iter().enumerate() {
        if paths[..i].contains(p) {
            return Err(WriteError::Io {
                path: p.clone(),
                source: io::Error::other("named twice as an output"),
            });
        }
        ensure_writable(p, overwrite)?;
    }
    Ok(())
}

/// Why the printable report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum HtmlWriteError {
    /// It could not be rendered.
    #[error("calibration report: {0}")]
    Render(#[from] HtmlError),
    /// It could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Write the printable calibration report of `outcome` (one self-contained HTML
/// file), dated with the model's creation day, with the model's numerical health.
pub fn write_report_html(
    path: &Path,
    meta: &ReportMeta,
    outcome: &FitOutcome,
    modelling: &[CalibrationPoint],
    verification: &[CalibrationPoint],
    overwrite: Overwrite,
) -> Result<(), HtmlWriteError> {
    let created = &outcome.model.provenance().created;
    let date = created.get(..10).unwrap_or(created);
    let health = outcome.model.health().map(NumericalHealth::of_health);
    let mut inputs = ReportInputs::of_outcome(outcome, meta, date, modelling, verification);
    inputs.health = health.as_ref();
    let html = render_html(&inputs)?;
    Ok(write_atomic(path, html.as_bytes(), overwrite)?)
}
