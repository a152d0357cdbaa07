//! The measurement uncertainty of the compensated rate ω̂ (JCGM 100:2008, the GUM):
//! a budget stage after the results, with a row per component, its type (A or B), the
//! input's standard uncertainty, its sensitivity coefficient, its contribution and its
//! degrees of freedom; the combined standard uncertainty u_c, the effective degrees of
//! freedom (Welch–Satterthwaite, GUM G.4.1) and the expanded uncertainty `U = k·u_c`
//! with k from Student's t for the coverage probability (GUM G.3, [`coverage_factor`]).
//!
//! The model `ω̂ = f(u, T)` is fixed once trained. A compensated reading's error is
//! - the error `f` makes at that (u, T) — its estimation error from the finite modelling
//!   set and its interpolation error — plus the plateau's repeatability and the noise of
//!   the reading: the **verification scatter** shows all of these, since the
//!   verification points are independent of the modelling set (type A, per
//!   temperature set point and rate band, so U varies over (u, T)). The scatter is the
//!   residual RMS about zero (bias included), with its averaged voltage noise taken out
//!   and put back as the **voltage noise of the averaging** for the N samples the
//!   result applies to; the model's estimation error is counted in the scatter only;
//! - the **firmware approximation** (type B): the float32 evaluation's largest
//!   deviation over the modelling range, rectangular;
//! - the errors the scatter cannot show, because the modelling and verification runs
//!   share the instruments and the model learns their errors (type B, from the lab's
//!   specifications, rectangular): the **reference rate** (a relative and an absolute
//!   part), and the **temperature sensor** and the **voltage measurement**, each at
//!   calibration and, independently, in use, times |∂ω̂/∂T| and |∂ω̂/∂u| from the model.
//!
//! An input the lab has not stated is listed as "not stated" with no value; nothing is
//! assumed for it.

mod budget;
pub mod conformity;
pub mod coverage;
mod settings;
mod stage;
mod student;

pub use budget::{
    Budget, BudgetRow, EvaluationType, SETPOINT_GAP_C, ScatterCell, UncertaintyModel,
    sensitivities, welch_satterthwaite,
};
pub use settings::{Averaging, DEFAULT_COVERAGE_PROBABILITY, SettingError, UncertaintySettings};
pub use stage::{StageError, add_budget, firmware_bound};
pub use student::coverage_factor;

use serde::{Deserialize, Serialize};

use crate::model_file::{CalibrationModel, range_grid};

/// Grid points per input over which the largest U is searched.
pub const SEARCH_GRID: usize = 41;

/// The averaging the stated U applies to, as the report records it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AveragingReport {
    /// `plateau` or `single`.
    pub mode: Averaging,
    /// N.
    pub samples: u64,
}

/// The report's `uncertainty` section: the budget at the reading of the largest U
/// over the calibrated range.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UncertaintyReport {
    /// k.
    pub coverage_factor: f64,
    /// p.
    pub coverage_probability: f64,
    /// The largest U over the calibrated (u, T) range at the stated averaging, deg/s.
    pub expanded_dps: f64,
    /// u_c there, deg/s.
    pub combined_dps: f64,
    /// ν_eff there (`None`: infinite).
    pub effective_dof: Option<f64>,
    /// The averaging U applies to.
    pub averaging: AveragingReport,
    /// Where the largest U is: u (V), T (°C), ω̂ (deg/s).
    pub at: ReadingReport,
    /// The budget's rows there.
    pub budget: Vec<BudgetRow>,
    /// The type-B inputs the lab has not stated (their rows carry no value).
    pub not_stated: Vec<String>,
}

/// A reading.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReadingReport {
    /// u, V.
    pub voltage_v: f64,
    /// T, °C.
    pub temperature_c: f64,
    /// ω̂, deg/s.
    pub rate_est_dps: f64,
}

impl UncertaintyModel {
    /// The budget of the largest U over a [`SEARCH_GRID`]² grid of the modelling range
    /// at the stated averaging; `None` when no grid point has verification points in
    /// its rate band.
    pub fn largest(&self, model: &CalibrationModel) -> Option<Budget> {
        range_grid(model, SEARCH_GRID)
            .filter_map(|(u, t)| self.at(model, u, t, self.averaging_samples))
            .max_by(|a, b| a.expanded_dps.total_cmp(&b.expanded_dps))
    }

    /// The report's section for `model`.
    pub fn report(&self, model: &CalibrationModel) -> Option<UncertaintyReport> {
        let b = self.largest(model)?;
        let s = &self.settings;
        let not_stated = [
            ("reference_rate_relative", s.reference_rate_relative),
            ("reference_rate_dps", s.reference_rate_dps),
            ("temperature_c", s.temperature_c),
            ("voltage_v", s.voltage_v),
        ]
        .into_iter()
        .filter(|(_, v)| v.is_none())
        .map(|(k, _)| k.to_owned())
        .collect();
        Some(UncertaintyReport {
            coverage_factor: b.coverage_factor,
            coverage_probability: b.coverage_probability,
            expanded_dps: b.expanded_dps,
            combined_dps: b.combined_dps,
            effective_dof: b.effective_dof,
            averaging: AveragingReport {
                mode: s.averaging,
                samples: self.averaging_samples,
            },
            at: ReadingReport {
                voltage_v: b.voltage_v,
                temperature_c: b.temperature_c,
                rate_est_dps: b.rate_est_dps,
            },
            budget: b.rows,
            not_stated,
        })
    }
}

#[cfg(test)]
mod tests;
