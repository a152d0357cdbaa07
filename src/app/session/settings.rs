//! The processing settings of a session, as the user set them (plateau detection uses
//! the library's `PlateauOptions` directly): the
//! nominal calibration, the split, the RBF training. Serialisable for the session file; each converts
//! to the library's checked parameters.

use serde::{Deserialize, Serialize};

use crate::calib::{Nominal, NominalError, SplitStrategy};
use crate::model_file::Target;
use crate::rbf::{InputMode, RbfParams};

/// Where K0 and u0 come from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum NominalChoice {
    /// Fitted on the modelling run at ±10 deg/s near 20 °C (the paper's convention).
    Fitted,
    /// The data sheet's values.
    DataSheet {
        /// K0, V per deg/s.
        k0_v_per_dps: f64,
        /// u0, V.
        u0_v: f64,
    },
}

impl NominalChoice {
    /// The data-sheet calibration, checked.
    pub fn data_sheet(&self) -> Option<Result<Nominal, NominalError>> {
        match *self {
            Self::Fitted => None,
            Self::DataSheet { k0_v_per_dps, u0_v } => Some(Nominal::new(k0_v_per_dps, u0_v)),
        }
    }
}

/// How points are split, and which points are split.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SplitSettings {
    /// The library's strategy.
    pub strategy: SplitStrategy,
    /// With a strategy other than separate runs: also put the verification run's points
    /// into the pool that is split (else only the modelling run's points are).
    pub pool_both_runs: bool,
}

impl Default for SplitSettings {
    /// The paper's scheme: the separately acquired verification run verifies.
    fn default() -> Self {
        Self {
            strategy: SplitStrategy::SeparateRuns,
            pool_both_runs: false,
        }
    }
}

/// Both targets, the paper's first.
pub const TARGETS: [Target; 2] = [Target::Error, Target::Rate];

/// Label of a target in the UI.
pub fn target_label(t: Target) -> &'static str {
    match t {
        Target::Error => "error Δω (paper)",
        Target::Rate => "rate ω (direct)",
    }
}

/// The RBF training settings of the Model step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ModelSettings {
    /// Spread, network input units (see `RbfParams::spread`).
    pub spread: f64,
    /// MSE goal, (deg/s)².
    pub goal: f64,
    /// Neuron limit (`None`: the number of modelling points).
    pub max_neurons: Option<usize>,
    /// Raw or scaled inputs.
    pub inputs: InputMode,
    /// What the network learns.
    pub target: Target,
}

/// The paper's settings (section 4.4): spread 0.96, goal 5e-6.
pub const PAPER_SPREAD: f64 = 0.96;
/// The paper's MSE goal, (deg/s)².
pub const PAPER_GOAL: f64 = 5e-6;

impl Default for ModelSettings {
    /// The paper's spread and goal on scaled inputs, error target.
    fn default() -> Self {
        Self {
            spread: PAPER_SPREAD,
            goal: PAPER_GOAL,
            max_neurons: None,
            inputs: InputMode::Scaled,
            target: Target::Error,
        }
    }
}

impl ModelSettings {
    /// The library's unchecked parameters.
    pub fn params(&self) -> RbfParams {
        let p = RbfParams::new()
            .spread(self.spread)
            .goal(self.goal)
            .inputs(self.inputs);
        match self.max_neurons {
            Some(n) => p.max_neurons(n),
            None => p,
        }
    }
}
