//! The fit-and-evaluate pipeline behind `fogcal fit` and the workbench's model step:
//! nominal calibration, settings search, training, before/after statistics on the
//! modelling and verification sets, and the paper's comparison (section 4.6) of the
//! error-target network, the rate-target network and a polynomial baseline on the
//! same split.
//!
//! [`fit_and_report`] returns the trained
//! [`CalibrationModel`](crate::model_file::CalibrationModel) and a serialisable
//! [`Report`]; [`render_table`] prints the paper's table.

pub mod html;
mod pipeline;
mod spec;
mod table;
pub mod trend_plan;

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

pub use pipeline::{FitOutcome, fit_and_report, training_samples, tune_params};
pub use spec::{
    FitStage, ModelSettings, NominalSource, PAPER_GOAL, PAPER_SPREAD, POLY_MAX_DEGREE, ReportError,
    Sources,
};
pub use table::render_table;

use crate::calib::{ErrorStats, Nominal, Reduction, SplitStrategy};
use crate::model_file::{InputFile, Target};
use crate::points::CalibrationPoint;
use crate::rbf::tune::TuneResult;
use crate::rbf::{InputMode, StopReason};

/// The value a network of `target` learns at a calibration point: Δω = ω − ω_c for
/// the `error` target (paper Eq. 3), ω for the `rate` target; deg/s.
pub fn target_value_dps(target: Target, nominal: &Nominal, point: &CalibrationPoint) -> f64 {
    match target {
        Target::Error => nominal.delta_omega_dps(point),
        Target::Rate => point.rate_dps,
    }
}

/// A training setting that is either given or searched for. Stored as a number or
/// the string `"auto"` (job files, session files).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Setting {
    /// This value.
    Given(f64),
    /// Chosen by cross-validation on the modelling set ([`tune`](crate::rbf::tune)).
    Auto,
}

impl Serialize for Setting {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Given(x) => s.serialize_f64(*x),
            Self::Auto => s.serialize_str("auto"),
        }
    }
}

impl<'de> Deserialize<'de> for Setting {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(f64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Number(x) if x.is_finite() => Ok(Self::Given(x)),
            Raw::Number(x) => Err(serde::de::Error::custom(format!(
                "{x}: expected a finite number or \"auto\""
            ))),
            Raw::Text(t) => t.parse().map_err(serde::de::Error::custom),
        }
    }
}

impl Setting {
    /// `given` or `auto`, as recorded in reports and model files.
    pub fn source(self) -> &'static str {
        match self {
            Self::Given(_) => "given",
            Self::Auto => "auto",
        }
    }
}

impl FromStr for Setting {
    type Err = String;

    /// `auto`, or a finite number.
    fn from_str(s: &str) -> Result<Self, String> {
        if s.trim().eq_ignore_ascii_case("auto") {
            return Ok(Self::Auto);
        }
        match s.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Self::Given(x)),
            _ => Err(format!("'{s}': expected a number or 'auto'")),
        }
    }
}

impl fmt::Display for Setting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Given(x) => write!(f, "{x}"),
            Self::Auto => write!(f, "auto"),
        }
    }
}

/// The polynomial trend under the network: a degree, none, or `auto`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TrendSetting {
    /// The degree chosen by cross-validation on the modelling set, as the polynomial
    /// baseline's ([`choose_degree`](crate::poly::choose_degree), up to
    /// [`POLY_MAX_DEGREE`]); none with `regularization = 0`, exact `newrb`.
    #[default]
    Auto,
    /// No trend: the network alone, as in the paper.
    None,
    /// A polynomial of this total degree.
    Degree(usize),
    /// The inverse sensor equation (paper Eq. 1) with u0, kd, kg of this degree in T
    /// (`physical[:D]`, D from 0 to [`MAX_PHYSICAL_DEGREE`](crate::trend::MAX_PHYSICAL_DEGREE),
    /// default [`PHYSICAL_DEFAULT_DEGREE`]).
    Physical(usize),
}

/// The degree of `--trend physical` without `:D`: u0, kd, kg quadratic in T.
pub const PHYSICAL_DEFAULT_DEGREE: usize = 2;

impl Serialize for TrendSetting {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Degree(d) => s.serialize_u64(*d as u64),
            other => s.serialize_str(&other.to_string()),
        }
    }
}

impl<'de> Deserialize<'de> for TrendSetting {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(u64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Number(n) => n.to_string().parse().map_err(serde::de::Error::custom),
            Raw::Text(t) => t.parse().map_err(serde::de::Error::custom),
        }
    }
}

impl FromStr for TrendSetting {
    type Err = String;

    /// `auto`, `none`, a degree from 0 to [`POLY_MAX_DEGREE`], or `physical[:D]`.
    fn from_str(s: &str) -> Result<Self, String> {
        let t = s.trim();
        let max = crate::trend::MAX_PHYSICAL_DEGREE;
        if t.eq_ignore_ascii_case("physical") {
            return Ok(Self::Physical(PHYSICAL_DEFAULT_DEGREE));
        }
        if let Some(d) = t.strip_prefix("physical:") {
            return match d.trim().parse::<usize>() {
                Ok(d) if d <= max => Ok(Self::Physical(d)),
                _ => Err(format!(
                    "'{s}': expected 'physical' or 'physical:D' with D from 0 to {max}"
                )),
            };
        }
        if t.eq_ignore_ascii_case("auto") {
            return Ok(Self::Auto);
        }
        if t.eq_ignore_ascii_case("none") {
            return Ok(Self::None);
        }
        match t.parse::<usize>() {
            Ok(d) if d <= POLY_MAX_DEGREE => Ok(Self::Degree(d)),
            _ => Err(format!(
                "'{s}': expected 'auto', 'none', a degree from 0 to {POLY_MAX_DEGREE} or \
                 'physical[:D]'"
            )),
        }
    }
}

impl fmt::Display for TrendSetting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Auto => write!(f, "auto"),
            Self::None => write!(f, "none"),
            Self::Degree(d) => write!(f, "{d}"),
            Self::Physical(d) => write!(f, "physical:{d}"),
        }
    }
}

impl TrendSetting {
    /// `given` or `auto`, as recorded in reports.
    pub fn source(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::None | Self::Degree(_) | Self::Physical(_) => "given",
        }
    }
}

/// The trained model, as the report's `model` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelSummary {
    /// What the network outputs.
    pub target: Target,
    /// Input scaling.
    pub inputs: InputMode,
    /// Spread, network input units.
    pub spread: f64,
    /// MSE goal, (deg/s)².
    pub goal: f64,
    /// The ridge parameter λ of regularised selection (0: exact `newrb`).
    #[serde(default)]
    pub regularization: f64,
    /// `given` or `auto`.
    #[serde(default)]
    pub regularization_source: String,
    /// Total degree of the polynomial trend under the network (`None`: no trend).
    #[serde(default)]
    pub trend_degree: Option<usize>,
    /// The trend's family, `polynomial` or `physical` (absent without a trend).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trend_family: Option<String>,
    /// `given` or `auto`.
    #[serde(default)]
    pub trend_source: String,
    /// Hidden neurons.
    pub neurons: usize,
    /// Training MSE, (deg/s)².
    pub train_mse: f64,
    /// Neuron limit that applied.
    pub max_neurons: usize,
    /// Why training stopped.
    pub stop: StopReason,
    /// Whether the weights are a minimum-norm solution.
    pub min_norm: bool,
    /// `given` or `auto`.
    pub spread_source: String,
    /// `given` or `auto`.
    pub goal_source: String,
    /// The saved model's numerical health: weight magnitudes, condition estimate and
    /// the float32 evaluation's largest deviation over the modelling range.
    pub health: Option<crate::model_file::Health>,
}

/// The nominal calibration, as the report's `nominal` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NominalSummary {
    /// K0, V per deg/s.
    pub k0_v_per_dps: f64,
    /// u0, V.
    pub u0_v: f64,
    /// `given` or `fitted`.
    pub source: String,
}

/// One set's figures, before and after compensation (deg/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetReport {
    /// Points in the set.
    pub points: usize,
    /// Δω = ω − ω_c of the nominal calibration.
    pub before: ErrorStats,
    /// ω − ω̂ after compensation.
    pub after: ErrorStats,
}

/// Which model a comparison row describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// RBF network learning Δω (the paper's method).
    RbfError,
    /// RBF network learning ω directly (the paper's ref. \[3\]).
    RbfRate,
    /// Bivariate polynomial least squares on Δω, degree by cross-validation.
    Polynomial,
}

impl Method {
    /// A label for tables.
    pub fn label(self) -> &'static str {
        match self {
            Self::RbfError => "RBF, error target",
            Self::RbfRate => "RBF, rate target",
            Self::Polynomial => "polynomial",
        }
    }
}

/// One row of the comparison: a model trained on the same modelling set and tested on
/// the same verification set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodReport {
    /// The model.
    pub method: Method,
    /// Spread (RBF).
    pub spread: Option<f64>,
    /// Goal (RBF).
    pub goal: Option<f64>,
    /// Neurons (RBF).
    pub neurons: Option<usize>,
    /// Total degree (polynomial).
    pub degree: Option<usize>,
    /// Cross-validated RMS on the modelling set, deg/s, when it was searched.
    pub cv_rms_dps: Option<f64>,
    /// Residual statistics on the modelling set.
    pub modelling_after: ErrorStats,
    /// Residual statistics on the verification set.
    pub verification_after: ErrorStats,
    /// Verification reductions relative to the nominal calibration, %.
    pub reduction_pct: Reduction,
}

/// A settings search, for the report's `tuning` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TuningReport {
    /// The target it was run for.
    pub target: Target,
    /// Its grid, scores and choice.
    pub result: TuneResult,
}

/// Inputs of the fit, for the report's `provenance` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReportProvenance {
    /// The points files, with roles and SHA-256.
    pub input_files: Vec<InputFile>,
    /// The split, when known.
    pub split: Option<SplitStrategy>,
    /// The temperature the model learned on (source and column), when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature: Option<crate::model_file::TemperatureInput>,
    /// fogcal's version.
    pub fogcal_version: String,
}

/// Everything `fogcal fit --report` writes. Keys are part of fogcal's interface.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The saved model.
    pub model: ModelSummary,
    /// K0 and u0.
    pub nominal: NominalSummary,
    /// Modelling set, before and after.
    pub modelling: SetReport,
    /// Verification set, before and after.
    pub verification: SetReport,
    /// Verification reductions of the saved model, % (the paper's 97.0 / 97.1 / 96.5).
    pub reduction_pct: Reduction,
    /// Error-target RBF, rate-target RBF and polynomial on the same split; empty unless
    /// the comparison was asked for ([`ModelSettings::compare`], `fogcal fit --compare`).
    pub comparison: Vec<MethodReport>,
    /// The searches run for `auto` settings.
    pub tuning: Vec<TuningReport>,
    /// Verification points at temperatures outside the modelling set's, where the
    /// model extrapolates in T (absent when there are none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extrapolation: Option<Extrapolation>,
    /// Inputs.
    pub provenance: ReportProvenance,
    /// The uncertainty budget at the reading of the largest U (absent until the
    /// budget stage has run, [`crate::uncertainty::add_budget`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<crate::uncertainty::UncertaintyReport>,
    /// The statement of conformity, when acceptance limits are set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conformity: Option<crate::uncertainty::conformity::Conformity>,
}

/// Verification points at temperatures the model was not trained on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Extrapolation {
    /// Verification points below or above the modelling temperatures.
    pub points: usize,
    /// Verification points in all.
    pub of: usize,
    /// The modelling set's temperatures, `[min, max]`, °C.
    pub modelling_t_range_c: [f64; 2],
    /// The verification set's temperatures, `[min, max]`, °C.
    pub verification_t_range_c: [f64; 2],
}

impl Extrapolation {
    /// The points of `verification` outside the temperatures of `modelling`; `None`
    /// when every one is inside (or a set is empty).
    pub fn of(
        modelling: &[crate::points::CalibrationPoint],
        verification: &[crate::points::CalibrationPoint],
    ) -> Option<Self> {
        let range = |p: &[crate::points::CalibrationPoint]| {
            p.iter()
                .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], q| {
                    [lo.min(q.temperature_c), hi.max(q.temperature_c)]
                })
        };
        let m = range(modelling);
        let v = range(verification);
        let points = verification
            .iter()
            .filter(|p| !(m[0]..=m[1]).contains(&p.temperature_c))
            .count();
        (points > 0 && !modelling.is_empty()).then_some(Self {
            points,
            of: verification.len(),
            modelling_t_range_c: m,
            verification_t_range_c: v,
        })
    }

    /// The sentence for people.
    pub fn warning(&self) -> String {
        format!(
            "{} of {} verification points lie at temperatures the model was not trained on \
             ({:.1} … {:.1} °C against the modelling set's {:.1} … {:.1} °C): there it \
             extrapolates in T, and their errors measure extrapolation, not calibration",
            self.points,
            self.of,
            self.verification_t_range_c[0],
            self.verification_t_range_c[1],
            self.modelling_t_range_c[0],
            self.modelling_t_range_c[1]
        )
    }
}
