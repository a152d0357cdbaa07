//! The processing settings of a session, as the user set them: plateau detection, the
//! nominal calibration, the split. Serialisable for the session file; each converts
//! to the library's checked parameters.

use serde::{Deserialize, Serialize};

use crate::calib::{Nominal, NominalError, SplitStrategy};
use crate::points::{PlateauOptions, PlateauOptionsError, PlateauParams};

/// Plateau-detection settings (see [`PlateauOptions`] for their meaning).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlateauSettings {
    /// Time dropped at the start of each plateau, s.
    pub settle_s: f64,
    /// Shortest averaged part that makes a point, s.
    pub min_dwell_s: f64,
    /// Rate tolerance around the commanded rate, deg/s.
    pub rate_tol_dps: f64,
    /// Largest temperature span of a plateau still flagged stable, °C.
    pub temp_tol_c: f64,
    /// Longest pause between samples inside one plateau, s.
    pub max_gap_s: f64,
}

impl Default for PlateauSettings {
    /// The library's defaults.
    fn default() -> Self {
        let p = PlateauParams::default();
        Self {
            settle_s: p.settle_s(),
            min_dwell_s: p.min_dwell_s(),
            rate_tol_dps: p.rate_tol_dps(),
            temp_tol_c: p.temp_tol_c(),
            max_gap_s: p.max_gap_s(),
        }
    }
}

impl PlateauSettings {
    /// The library's checked parameters.
    pub fn params(&self) -> Result<PlateauParams, PlateauOptionsError> {
        PlateauOptions::new()
            .settle_s(self.settle_s)
            .min_dwell_s(self.min_dwell_s)
            .rate_tol_dps(self.rate_tol_dps)
            .temp_tol_c(self.temp_tol_c)
            .max_gap_s(self.max_gap_s)
            .check()
    }
}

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
