//! The settings of a calibration job, one type per stage, each with its defaults in
//! one place: plateau detection ([`PlateauOptions`]), the nominal calibration
//! ([`NominalSettings`]), the split ([`SplitSettings`]) and the model
//! ([`ModelSettings`]), and how the model is written for firmware
//! ([`FirmwareSettings`]). The CLI's flags map onto these fields, the workbench edits
//! them, and the job file stores them.

use serde::{Deserialize, Serialize};

use crate::calib::{Nominal, NominalError, SplitStrategy};
use crate::points::PlateauOptions;

pub use crate::model_file::FirmwareSettings;
pub use crate::report::ModelSettings;
pub use crate::uncertainty::UncertaintySettings;

/// Where K0 and u0 come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "source", rename_all = "snake_case", deny_unknown_fields)]
pub enum NominalSettings {
    /// Fitted by least squares on the modelling run at |rate| ≤ 10 deg/s at the
    /// temperature nearest 20 °C (the paper's convention, Eq. 2).
    #[default]
    Fitted,
    /// The data sheet's values.
    DataSheet {
        /// K0, V per deg/s.
        k0_v_per_dps: f64,
        /// u0, V.
        u0_v: f64,
    },
}

impl NominalSettings {
    /// The data-sheet calibration, checked; `None` when K0/u0 are to be fitted.
    pub fn data_sheet(&self) -> Option<Result<Nominal, NominalError>> {
        match *self {
            Self::Fitted => None,
            Self::DataSheet { k0_v_per_dps, u0_v } => Some(Nominal::new(k0_v_per_dps, u0_v)),
        }
    }
}

/// How points are split, and which points are split.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SplitSettings {
    /// The strategy (default: the paper's separately acquired verification run).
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

/// Every stage's settings of one calibration job.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    /// Plateau detection (the points stage).
    pub plateau: PlateauOptions,
    /// K0/u0 (the nominal stage).
    pub nominal: NominalSettings,
    /// The split stage.
    pub split: SplitSettings,
    /// The model stage.
    pub model: ModelSettings,
    /// How the model is written for firmware (no stage depends on it; the uncertainty
    /// budget's firmware row takes the precision in force when the model stage runs).
    pub firmware: FirmwareSettings,
    /// The uncertainty budget (the stage after the model).
    pub uncertainty: UncertaintySettings,
}
