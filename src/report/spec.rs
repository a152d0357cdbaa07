//! What the pipeline is asked to do, what it reports while it works, and how it fails.

use super::Setting;
use crate::calib::{Nominal, NominalError, SplitStrategy, StatsError};
use crate::model_file::{InputFile, ModelError, Target};
use crate::poly::PolyError;
use crate::progress::Progress;
use crate::rbf::tune::TuneError;
use crate::rbf::{FitError, InputMode, ParamError, TrainProgress};

/// Highest polynomial degree the baseline may choose.
pub const POLY_MAX_DEGREE: usize = 8;

/// What to fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitSpec {
    /// Spread, or `auto`.
    pub spread: Setting,
    /// MSE goal, (deg/s)², or `auto`.
    pub goal: Setting,
    /// Neuron limit (default: one per modelling point).
    pub max_neurons: Option<usize>,
    /// Input scaling.
    pub inputs: InputMode,
    /// What the saved network learns.
    pub target: Target,
    /// K0 and u0 from the data sheet; `None` fits them on the modelling points
    /// (|rate| ≤ 10 deg/s at the temperature nearest 20 °C).
    pub nominal: Option<Nominal>,
    /// Folds of every cross-validation (settings search, polynomial degree).
    pub folds: usize,
}

impl Default for FitSpec {
    /// The paper's settings (spread 0.96, goal 5e-6) with scaled inputs, error target,
    /// K0/u0 fitted, 5 folds.
    fn default() -> Self {
        Self {
            spread: Setting::Given(0.96),
            goal: Setting::Given(5e-6),
            max_neurons: None,
            inputs: InputMode::Scaled,
            target: Target::Error,
            nominal: None,
            folds: crate::rbf::tune::DEFAULT_FOLDS,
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
}

/// What the pipeline is doing, for a progress display.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FitStage {
    /// Fitting K0 and u0.
    Nominal,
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
