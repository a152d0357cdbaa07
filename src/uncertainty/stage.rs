//! The budget as a stage after the results: made from the fitted model and the
//! verification points, stored with the model and summarised in the report.

use super::{UncertaintyModel, UncertaintySettings};
use crate::model_file::export_c::Precision;
use crate::model_file::{FirmwareSettings, ModelError};
use crate::points::CalibrationPoint;
use crate::report::FitOutcome;

/// Why the budget could not be made.
#[derive(Debug, thiserror::Error)]
pub enum StageError {
    /// A setting is out of range.
    #[error(transparent)]
    Setting(#[from] super::SettingError),
    /// The budget's data broke a rule of the model file.
    #[error("uncertainty budget: {0}")]
    Model(#[from] ModelError),
}

/// The firmware evaluation the gyro runs and the bound of its deviation from ω̂, deg/s:
/// the float32 C source's measured largest deviation over the modelling range (the
/// model's health), or none for the double-precision source.
pub fn firmware_bound(outcome: &FitOutcome, firmware: &FirmwareSettings) -> (f64, &'static str) {
    match firmware.precision {
        Precision::F32 => (
            outcome.model.health_or_measure().f32_max_deviation_dps,
            "float32 C source",
        ),
        Precision::F64 => (0.0, "double-precision C source"),
    }
}

/// Make the budget of `outcome`'s model from the `verification` points, store it in
/// the model and put its summary under the report's `uncertainty` key.
pub fn add_budget(
    outcome: &mut FitOutcome,
    settings: &UncertaintySettings,
    firmware: &FirmwareSettings,
    verification: &[CalibrationPoint],
) -> Result<(), StageError> {
    settings.check()?;
    let (bound, label) = firmware_bound(outcome, firmware);
    let data = UncertaintyModel::new(&outcome.model, verification, settings, bound, label);
    outcome.report.uncertainty = data.report(&outcome.model);
    outcome.model = outcome.model.clone().with_uncertainty(data)?;
    Ok(())
}
