//! Calibration points: one per rate plateau of a turntable log.
//!
//! [`CalibrationPoint`] is the unit every later step works on (nominal calibration,
//! Δω, splits, model training). [`table`] reads and writes the points CSV that
//! `fogcal points` produces and `fogcal fit` consumes. [`PlateauDetector`] finds the
//! plateaus in a stream of turntable samples; [`extract_points`] runs import and
//! detection together.

mod accumulator;
mod extract;
mod plateau;
mod plausibility;
mod point;
pub mod table;

pub use extract::{
    ExtractError, ExtractInput, ExtractSummary, Extraction, NoPlateaus, ThermostatSummary,
    extract_points, no_plateaus,
};
pub use plateau::{PlateauDetector, PlateauOptions, PlateauOptionsError, PlateauParams};
pub use plausibility::{
    FahrenheitAsCelsius, FahrenheitLog, MAX_GYRO_CHAMBER_K, check_gyro_against_chamber,
};
pub use point::{CalibrationPoint, SetRole};
