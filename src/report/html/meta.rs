//! What the report says about the gyro, the lab and the acceptance limits, and the
//! pass/fail verdict against those limits. These types are read from job files and
//! flags (TOML/JSON; unknown keys are refused, missing ones are empty).

use serde::{Deserialize, Serialize};

use crate::report::Report;

/// The gyro calibrated.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GyroInfo {
    /// Serial number.
    pub serial: String,
    /// The gyro's type or model designation (key `type`).
    #[serde(rename = "type")]
    pub kind: String,
    /// Free text printed under the identification, e.g. the customer or the order.
    pub notes: String,
}

/// Who calibrated it, and where.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LabInfo {
    /// The person who ran the calibration.
    pub operator: String,
    /// The laboratory (name, and address if wanted).
    pub lab: String,
}

/// Acceptance limits on the compensated gyro, judged on the verification set (points
/// the model was not trained on). A limit left out is not checked; with none set the
/// report gives results without a verdict.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AcceptanceLimits {
    /// Largest allowed RMS of the residual ω − ω̂, deg/s.
    pub verification_rms_dps: Option<f64>,
    /// Largest allowed |ω − ω̂| at any verification point, deg/s.
    pub verification_max_abs_dps: Option<f64>,
    /// Smallest allowed reduction of the RMS error by the compensation, %.
    pub verification_min_rms_reduction_pct: Option<f64>,
    /// How `verification_max_abs_dps` is judged at each point: `simple` acceptance, or
    /// `guarded` acceptance with guard band w = U (ILAC-G8; see
    /// [`crate::uncertainty::conformity`]).
    pub decision_rule: crate::uncertainty::conformity::DecisionRule,
}

/// A limit that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("acceptance limit {field} = {value}: expected {expected}")]
pub struct LimitError {
    /// The limit's key.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What it must be.
    pub expected: &'static str,
}

/// Which way a limit bounds its quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// The measured value must not exceed the limit.
    AtMost,
    /// The measured value must not fall below the limit.
    AtLeast,
}

/// One limit checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// The limit's key, as in the job file.
    pub field: &'static str,
    /// What is measured, in words.
    pub quantity: &'static str,
    /// Unit of value and limit.
    pub unit: &'static str,
    /// The measured value.
    pub measured: f64,
    /// The limit.
    pub limit: f64,
    /// Which way it bounds.
    pub bound: Bound,
    /// Whether the measured value meets it.
    pub pass: bool,
}

/// The verdict: every limit set, checked; the gyro passes when all pass.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// The checks, in the order of [`AcceptanceLimits`]' fields.
    pub checks: Vec<Check>,
    /// All checks pass.
    pub pass: bool,
}

/// The decision rule, as the report states it (ISO/IEC 17025:2017 §7.8.6; "simple
/// acceptance" in the sense of ILAC-G8:09/2019 §4.2.1).
pub const DECISION_RULE: &str = "Simple acceptance (ILAC-G8:09/2019, 4.2.1): a quantity \
conforms when its measured value lies within its limit (≤ a maximum, ≥ a minimum), with no \
guard band; the measurement uncertainty is not subtracted from the limit. The gyro passes \
when every limit set conforms. The quantities are computed on the verification set, whose \
points were not used to train the model. With simple acceptance, a result close to a limit \
carries a risk of false acceptance of up to 50 %.";

impl AcceptanceLimits {
    /// Whether any limit is set.
    pub fn any(&self) -> bool {
        self.verification_rms_dps.is_some()
            || self.verification_max_abs_dps.is_some()
            || self.verification_min_rms_reduction_pct.is_some()
    }

    /// Every limit set must be finite; the error limits must be positive.
    pub fn check(&self) -> Result<(), LimitError> {
        for (field, v) in [
            ("verification_rms_dps", self.verification_rms_dps),
            ("verification_max_abs_dps", self.verification_max_abs_dps),
        ] {
            if let Some(value) = v
                && !(value.is_finite() && value > 0.0)
            {
                return Err(LimitError {
                    field,
                    value,
                    expected: "a positive number of deg/s",
                });
            }
        }
        if let Some(value) = self.verification_min_rms_reduction_pct
            && !(value.is_finite() && value <= 100.0)
        {
            return Err(LimitError {
                field: "verification_min_rms_reduction_pct",
                value,
                expected: "a percentage of at most 100",
            });
        }
        Ok(())
    }

    /// The verdict on `report`'s verification figures, `None` when no limit is set.
    pub fn evaluate(&self, report: &Report) -> Result<Option<Verdict>, LimitError> {
        self.check()?;
        if !self.any() {
            return Ok(None);
        }
        let after = &report.verification.after;
        let max_abs = after.max_dps.abs().max(after.min_dps.abs());
        let mut checks = Vec::new();
        let mut add = |field, quantity, unit, measured: f64, limit: Option<f64>, bound| {
            if let Some(limit) = limit {
                let pass = match bound {
                    Bound::AtMost => measured <= limit,
                    Bound::AtLeast => measured >= limit,
                };
                checks.push(Check {
                    field,
                    quantity,
                    unit,
                    measured,
                    limit,
                    bound,
                    pass,
                });
            }
        };
        add(
            "verification_rms_dps",
            "RMS of the residual ω − ω_est",
            "deg/s",
            after.rms_dps,
            self.verification_rms_dps,
            Bound::AtMost,
        );
        add(
            "verification_max_abs_dps",
            "largest |ω − ω_est|",
            "deg/s",
            max_abs,
            self.verification_max_abs_dps,
            Bound::AtMost,
        );
        add(
            "verification_min_rms_reduction_pct",
            "reduction of the RMS error",
            "%",
            report.reduction_pct.rms_pct,
            self.verification_min_rms_reduction_pct,
            Bound::AtLeast,
        );
        let pass = checks.iter().all(|c| c.pass);
        Ok(Some(Verdict { checks, pass }))
    }
}
