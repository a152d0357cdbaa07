//! What the pipeline is asked to do, what it reports while it works, and how it fails.

use serde::{Deserialize, Serialize};

use super::{Setting, TrendSetting};
use crate::calib::{NominalError, SplitStrategy, StatsError};
use crate::model_file::{InputFile, ModelError, Target, TemperatureInput};
use crate::poly::PolyError;
use crate::progress::Progress;
use crate::rbf::tune::TuneError;
use crate::rbf::{FitError, InputMode, ParamError, TrainProgress};

/// Highest polynomial degree the baseline may choose.
pub const POLY_MAX_DEGREE: usize = 10;

/// The paper's spread (section 4.4).
pub const PAPER_SPREAD: f64 = 0.96;
/// The paper's MSE goal, (deg/s)² (section 4.4).
pub const PAPER_GOAL: f64 = 5e-6;

/// The model stage's settings: what to train and how. The one settings type of the
/// stage: `fogcal fit`'s flags, the workbench's Model step and the job file's `[model]`
/// table all read and write these fields.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ModelSettings {
    /// Spread, network input units, or `auto` (cross-validation on the modelling set).
    pub spread: Setting,
    /// MSE goal, (deg/s)², or `auto`.
    pub goal: Setting,
    /// The ridge parameter λ ≥ 0 of regularised orthogonal least squares (Chen, Chng
    /// & Alkadhimi 1996), or `auto`: searched by cross-validation with the spread or
    /// goal when either is `auto`; with both given, the default grid's smallest ridge
    /// ([`RIDGE_FLOOR`](crate::rbf::tune::RIDGE_FLOOR)), which keeps training well
    /// posed (no numerically dependent neuron). `0` is MATLAB's exact `newrb`, the
    /// paper's method.
    pub regularization: Setting,
    /// The polynomial trend under the network ([`RbfParams::trend`](crate::rbf::RbfParams::trend)):
    /// `auto` (by cross-validation; none for exact `newrb`), `none`, or a degree.
    pub trend: TrendSetting,
    /// Neuron limit (`None`: one per modelling point).
    pub max_neurons: Option<usize>,
    /// Input scaling.
    pub inputs: InputMode,
    /// What the saved network learns.
    pub target: Target,
    /// Folds of every cross-validation (settings search, polynomial degree).
    pub folds: usize,
    /// Also train the other target's network and the polynomial baseline, and report
    /// them under the report's `comparison` key.
    pub compare: bool,
}

impl Default for ModelSettings {
    /// The paper's settings (spread 0.96, goal 5e-6) with the ridge parameter searched,
    /// scaled inputs, the error target, 5 folds, no comparison models.
    fn default() -> Self {
        Self {
            spread: Setting::Given(PAPER_SPREAD),
            goal: Setting::Given(PAPER_GOAL),
            regularization: Setting::Auto,
            trend: TrendSetting::Auto,
            max_neurons: None,
            inputs: InputMode::Scaled,
            target: Target::Error,
            folds: crate::rbf::tune::DEFAULT_FOLDS,
            compare: false,
        }
    }
}

/// Where the K0/u0 a fit corrects came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NominalSource {
    /// The data sheet's values, given by the user.
    Given,
    /// Fitted on the modelling run (paper Eq. 2).
    Fitted,
}

impl NominalSource {
    /// `given` or `fitted`, as the report records it.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Given => "given",
            Self::Fitted => "fitted",
        }
    }
}

/// Where the points came from, for provenance.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sources {
    /// The points files, with their roles (`modelling`, `verification`) and SHA-256.
    pub input_files: Vec<InputFile>,
    /// How the points were split, when known.
    pub split: Option<SplitStrategy>,
    /// The temperature the modelling points carry (source and column), when known.
    pub temperature: Option<TemperatureInput>,
}

/// What the pipeline is doing, for a progress display.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FitStage {
    /// Searching spread and goal for a target: trainings done of the total.
    Tuning(Target, Progress),
    /// Training the network for a target.
    Training(Target, TrainProgress),
    /// Choosing and fitting the polynomial baseline.
    Baseline,
}

/// Why the pipeline stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportError {
    /// A set has no points.
    #[error("the {0} set has no points")]
    EmptySet(&'static str),
    /// K0/u0 could not be fitted.
    #[error("nominal calibration: {0}")]
    Nominal(#[from] NominalError),
    /// A training setting is out of range.
    #[error("{0}")]
    Params(#[from] ParamError),
    /// The settings search failed.
    #[error("tuning the {target} model: {source}")]
    Tune {
        /// The target being tuned (`error` or `rate`).
        target: &'static str,
        /// The failure.
        source: TuneError,
    },
    /// A training failed.
    #[error("training the {target} model: {source}")]
    Fit {
        /// The target being trained.
        target: &'static str,
        /// The failure.
        source: FitError,
    },
    /// The polynomial baseline failed.
    #[error("polynomial baseline: {0}")]
    Poly(#[from] PolyError),
    /// The trained network does not make a valid model file.
    #[error("model file: {0}")]
    Model(#[from] ModelError),
    /// Statistics could not be computed.
    #[error("statistics: {0}")]
    Stats(#[from] StatsError),
}
