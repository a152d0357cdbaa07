//! The statement of conformity (ISO/IEC 17025:2017 §7.8.6) of the compensated error
//! against a limit `|ω − ω̂| ≤ L` at every verification point, under the decision rule
//! the job chooses (ILAC-G8:09/2019):
//! - **simple acceptance** (§4.2.1): a point passes when `|ω − ω̂| ≤ L`;
//! - **guarded acceptance** with guard band `w = U` (§4.2.2): a point passes when
//!   `|ω − ω̂| ≤ L − U`, is **conditional** when it passes only without the guard band
//!   (`L − U < |ω − ω̂| ≤ L`), and fails beyond L.
//!
//! The gyro fails when any point fails, is conditional when none fails and any is
//! conditional, and passes otherwise.

use serde::{Deserialize, Serialize};

use crate::model_file::CalibrationModel;
use crate::points::CalibrationPoint;
use crate::report::Report;
use crate::report::html::{AcceptanceLimits, LimitError};

/// The decision rule.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DecisionRule {
    /// ILAC-G8 simple acceptance: no guard band.
    #[default]
    Simple,
    /// ILAC-G8 guarded acceptance with w = U.
    Guarded,
}

impl DecisionRule {
    /// The rule as the certificate states it.
    pub fn statement(self) -> &'static str {
        match self {
            Self::Simple => {
                "Simple acceptance (ILAC-G8:09/2019, 4.2.1): a verification point conforms \
                 when its error |ω − ω̂| lies within the limit; the uncertainty is not \
                 subtracted, so a result close to the limit carries a risk of false \
                 acceptance of up to 50 %."
            }
            Self::Guarded => {
                "Guarded acceptance (ILAC-G8:09/2019, 4.2.2) with guard band w = U: a \
                 verification point passes when |ω − ω̂| ≤ L − U at that point, is \
                 conditional when it lies within L only without the guard band, and fails \
                 beyond L; the risk of false acceptance is below 2.5 %."
            }
        }
    }
}

/// A point's or the gyro's result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// Conforms.
    Pass,
    /// Passes only without the guard band.
    Conditional,
    /// Does not conform.
    Fail,
}

impl Outcome {
    /// `PASS`, `CONDITIONAL` or `FAIL`.
    pub fn word(self) -> &'static str {
        match self {
            Self::Pass => "PASS",
            Self::Conditional => "CONDITIONAL",
            Self::Fail => "FAIL",
        }
    }
}

/// The report's `conformity` key.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Conformity {
    /// `simple` or `guarded`.
    pub rule: DecisionRule,
    /// The rule in words.
    pub statement: String,
    /// L (`verification_max_abs_dps`), deg/s; `None` when only other limits are set.
    pub limit_dps: Option<f64>,
    /// The gyro's result.
    pub verdict: Outcome,
    /// Points that pass.
    pub pass: usize,
    /// Points that pass only without the guard band.
    pub conditional: usize,
    /// Points that fail.
    pub fail: usize,
    /// The other limits set (RMS, reduction): statistics of the whole set, judged by
    /// simple acceptance whatever the rule (they are not single measurements with a U).
    pub checks: Vec<CheckResult>,
    /// The point with the least margin `L − |ω − ω̂| − w`: its error, its U and its
    /// outcome.
    pub worst: Option<PointResult>,
}

/// A limit on a statistic of the verification set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckResult {
    /// The limit's key in `[acceptance]`.
    pub field: String,
    /// The measured value.
    pub measured: f64,
    /// The limit.
    pub limit: f64,
    /// Whether it conforms.
    pub pass: bool,
}

/// The statement of conformity for `limits` (`None` when none is set): the
/// point-wise judgement against `verification_max_abs_dps` under the job's rule, and
/// the other limits by simple acceptance; the verdict is the worst of them.
pub fn conformity(
    model: &CalibrationModel,
    verification: &[CalibrationPoint],
    limits: &AcceptanceLimits,
    report: &Report,
) -> Result<Option<Conformity>, LimitError> {
    let Some(verdict) = limits.evaluate(report)? else {
        return Ok(None);
    };
    let mut c = match limits.verification_max_abs_dps {
        Some(l) => judge(model, verification, l, limits.decision_rule),
        None => Conformity::passing(limits.decision_rule, None),
    };
    for check in verdict
        .checks
        .iter()
        .filter(|k| k.field != "verification_max_abs_dps")
    {
        if !check.pass {
            c.verdict = Outcome::Fail;
        }
        c.checks.push(CheckResult {
            field: check.field.to_owned(),
            measured: check.measured,
            limit: check.limit,
            pass: check.pass,
        });
    }
    Ok(Some(c))
}

impl Conformity {
    /// A statement under `rule` with nothing judged yet: pass, no point counted.
    fn passing(rule: DecisionRule, limit_dps: Option<f64>) -> Self {
        Self {
            rule,
            statement: rule.statement().to_owned(),
            limit_dps,
            verdict: Outcome::Pass,
            pass: 0,
            conditional: 0,
            fail: 0,
            checks: Vec::new(),
            worst: None,
        }
    }
}

/// One verification point judged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    /// Reference rate, deg/s.
    pub rate_dps: f64,
    /// Temperature, °C.
    pub temperature_c: f64,
    /// ω − ω̂, deg/s.
    pub error_dps: f64,
    /// U at the point (its sample count), deg/s; `None` without a budget there.
    pub expanded_uncertainty_dps: Option<f64>,
    /// Its outcome.
    pub outcome: Outcome,
}

/// Judge every verification point of `model` against `|ω − ω̂| ≤ limit_dps` under
/// `rule`. Under guarded acceptance a point without U (no budget in its rate band)
/// cannot have the guard applied and is conditional when within L.
pub fn judge(
    model: &CalibrationModel,
    verification: &[CalibrationPoint],
    limit_dps: f64,
    rule: DecisionRule,
) -> Conformity {
    let mut c = Conformity::passing(rule, Some(limit_dps));
    let mut worst_margin = f64::INFINITY;
    for p in verification {
        let error_dps = p.rate_dps - model.rate_est_dps(p.voltage_v, p.temperature_c);
        let u = model.expanded_uncertainty_dps(p.voltage_v, p.temperature_c, p.samples);
        let e = error_dps.abs();
        let guard = match rule {
            DecisionRule::Simple => Some(0.0),
            DecisionRule::Guarded => u,
        };
        let outcome = match guard {
            _ if e > limit_dps => Outcome::Fail,
            Some(w) if e <= limit_dps - w => Outcome::Pass,
            _ => Outcome::Conditional,
        };
        match outcome {
            Outcome::Pass => c.pass += 1,
            Outcome::Conditional => c.conditional += 1,
            Outcome::Fail => c.fail += 1,
        }
        c.verdict = c.verdict.max(outcome);
        let margin = limit_dps - e - guard.unwrap_or(0.0);
        if margin < worst_margin {
            worst_margin = margin;
            c.worst = Some(PointResult {
                rate_dps: p.rate_dps,
                temperature_c: p.temperature_c,
                error_dps,
                expanded_uncertainty_dps: u,
                outcome,
            });
        }
    }
    c
}
