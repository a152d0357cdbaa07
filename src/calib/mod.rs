//! Nominal calibration (K0, u0), the angular-rate error Δω, error statistics,
//! scale-factor figures and modelling/verification splits.
//!
//! - [`temperature`]: points grouped by chamber temperature ("per temperature");
//! - [`nominal`]: the factory's linear calibration, ω_c (paper Eq. 2) and Δω (Eq. 3);
//! - [`stats`]: max, min, RMS, mean, std of an error, and % reduction (section 4.6);
//! - [`scale_factor`]: IEEE 952 scale factor, bias, nonlinearity, asymmetry and
//!   temperature coefficients;
//! - [`split`]: modelling/verification splits, deterministic and recorded.

mod line;
pub mod nominal;
pub mod scale_factor;
pub mod split;
pub mod stats;
pub mod temperature;

pub use nominal::{
    DEFAULT_RATE_TOL_DPS, Nominal, NominalError, NominalFit, NominalFitParams,
    ValidNominalFitParams, falling_output_note,
};
pub use scale_factor::{
    ScaleFactorAtTemp, ScaleFactorError, ScaleFactorReport, TemperatureCoefficients,
    scale_factor_report,
};
pub use split::{Split, SplitError, SplitStrategy, apply as apply_split, join_runs};
pub use stats::{ErrorStats, Reduction, StatsError, TemperatureStats, stats_per_temperature};
pub use temperature::{DEFAULT_GROUP_TOL_C, TemperatureGroup, group_by_temperature, nearest_group};
