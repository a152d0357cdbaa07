//! Calibration points: one per rate plateau of a turntable log.
//!
//! [`CalibrationPoint`] is the unit every later step works on (nominal calibration,
//! Δω, splits, model training). [`table`] reads and writes the points CSV that
//! `fogcal points` produces and `fogcal fit` consumes.

mod point;
pub mod table;

pub use point::{CalibrationPoint, SetRole};
