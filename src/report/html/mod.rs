//! The printable calibration report: one self-contained HTML file (inline CSS and
//! SVG figures, no scripts, no external references) that prints to A4 or Letter with
//! page numbers, and that a lab can sign and file with the gyro.
//!
//! It is rendered from what `fogcal fit` and the workbench already have
//! ([`ReportInputs`]: the fit's report, model and network, the points of both sets,
//! the nominal calibration) plus what only the lab knows ([`GyroInfo`], [`LabInfo`],
//! [`AcceptanceLimits`], the date). Everything derived (Δω, residuals, scale-factor
//! figures, the verdict) is computed here by the library's own code
//! ([`crate::calib`], [`crate::figure`]), never re-implemented.
//!
//! Contents, in order: identification (gyro, lab, operator, date, fogcal version, a
//! report identifier); the verdict and its decision rule when limits are set
//! (ISO/IEC 17025:2017 §7.8.6); input files with SHA-256; data summary; K0, u0;
//! scale-factor figures (IEEE Std 952); the paper's before/after table for both sets;
//! the comparison models when computed; model settings, tuning and training curves,
//! numerical health when given; the figures (Figs. 8–12, the Δω map); signatures.

mod health;
mod meta;
mod model;
mod page;
mod sections;
mod tables;
mod uncertainty;

pub use health::{HealthItem, HealthStatus, NumericalHealth};
pub use meta::{
    AcceptanceLimits, Bound, Check, DECISION_RULE, GyroInfo, LabInfo, LimitError, Verdict,
};
pub use page::report_id;

use serde::{Deserialize, Serialize};

use super::{FitOutcome, Report};
use crate::calib::{Nominal, StatsError};
use crate::model_file::CalibrationModel;
use crate::points::CalibrationPoint;
use crate::poly::PolyModel;
use crate::rbf::RbfModel;

/// The lab's part of a report, as a job file holds it (`[report]` with `gyro`, `lab`
/// and `limits` tables).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ReportMeta {
    /// The gyro.
    pub gyro: GyroInfo,
    /// Operator and lab.
    pub lab: LabInfo,
    /// Acceptance limits.
    pub limits: AcceptanceLimits,
}

/// Everything a report is rendered from. Nothing here is computed by the caller
/// beyond the fit itself.
#[derive(Clone, Copy, Debug)]
pub struct ReportInputs<'a> {
    /// The gyro.
    pub gyro: &'a GyroInfo,
    /// Operator and lab.
    pub lab: &'a LabInfo,
    /// Acceptance limits (none set: no verdict).
    pub limits: &'a AcceptanceLimits,
    /// The date printed as the date of calibration and issue, as the caller writes it
    /// (e.g. `2026-12-17`); given, not read from the clock, so reports are reproducible.
    pub date: &'a str,
    /// The fit's report: statistics, comparison, tuning, provenance.
    pub report: &'a Report,
    /// The saved model (what the firmware runs).
    pub model: &'a CalibrationModel,
    /// Its trained network, with the training record.
    pub network: &'a RbfModel,
    /// The other target's model, when the comparison was computed.
    pub other: Option<&'a CalibrationModel>,
    /// The polynomial baseline on Δω, when the comparison was computed.
    pub baseline: Option<&'a PolyModel>,
    /// The modelling points.
    pub modelling: &'a [CalibrationPoint],
    /// The verification points.
    pub verification: &'a [CalibrationPoint],
    /// K0 and u0 the model corrects.
    pub nominal: Nominal,
    /// The numerical-health section, when computed.
    pub health: Option<&'a NumericalHealth>,
}

impl<'a> ReportInputs<'a> {
    /// The inputs of a fit's outcome: its report, model, network, the other target's
    /// model and the baseline, and the nominal calibration of its model; no health
    /// section (set [`health`](Self::health) to add one).
    pub fn of_outcome(
        outcome: &'a FitOutcome,
        meta: &'a ReportMeta,
        date: &'a str,
        modelling: &'a [CalibrationPoint],
        verification: &'a [CalibrationPoint],
    ) -> Self {
        Self {
            gyro: &meta.gyro,
            lab: &meta.lab,
            limits: &meta.limits,
            date,
            report: &outcome.report,
            model: &outcome.model,
            network: &outcome.network,
            other: outcome.other.as_ref(),
            baseline: outcome.baseline.as_ref(),
            modelling,
            verification,
            nominal: *outcome.model.nominal(),
            health: None,
        }
    }
}

/// Why no report could be rendered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HtmlError {
    /// An acceptance limit is unusable.
    #[error(transparent)]
    Limit(#[from] LimitError),
    /// A set has no points.
    #[error("the {0} set has no points; the report needs both sets")]
    EmptySet(&'static str),
    /// A reduction cannot be computed (a before-figure is zero).
    #[error("{0}")]
    Stats(#[from] StatsError),
}

/// Render the report as one self-contained HTML document.
pub fn render_html(inputs: &ReportInputs<'_>) -> Result<String, HtmlError> {
    if inputs.modelling.is_empty() {
        return Err(HtmlError::EmptySet("modelling"));
    }
    if inputs.verification.is_empty() {
        return Err(HtmlError::EmptySet("verification"));
    }
    let verdict = inputs.limits.evaluate(inputs.report)?;
    let derived = sections::Derived::of(inputs)?;
    Ok(page::document(inputs, &derived, verdict.as_ref()))
}
