//! Model files: a trained calibration model as JSON, for `fogcal apply`, the
//! workbench and firmware export.
//!
//! A model file is one JSON object:
//!
//! | field | meaning |
//! | --- | --- |
//! | `format` | `"fogcal-model"` |
//! | `schema_version` | `1` |
//! | `target` | `"error"`: the network learnt Δω and `ω̂ = ω_c + Δω̂`; `"rate"`: it learnt ω |
//! | `inputs.mode` | `"raw"` (no scaling, as MATLAB) or `"scaled"` (each input onto [−1, 1]) |
//! | `inputs.variables` | `[u, T]`: `name` (`u`, `T`), `unit` (`V`, `°C`), `offset`, `half_range`, modelling range `min`, `max` |
//! | `network.neurons` | number of hidden neurons N (at most [`MAX_NEURONS`]) |
//! | `network.b`, `network.spread` | shared neuron bias `b = sqrt(ln 2)/spread` and the spread, network input units |
//! | `network.centres` | N centres `[x_u, x_T]` in network coordinates |
//! | `network.weights`, `network.output_bias` | N output weights and the output bias, deg/s |
//! | `nominal` | `k0_v_per_dps`, `u0_v`: ω_c = (u − u0)/K0 (paper Eq. 2) |
//! | `provenance` | `input_files` (`role`, `name`, `sha256`), `split`, `goal`, `max_neurons`, `samples`, `train_mse`, `statistics`, `fogcal_version`, `created`, optional `temperature` (`source`: `gyro` or `chamber`, `column`) |
//! | `health` (optional) | [`Health`]: `weight_abs_sum`, `weight_abs_max`, `condition`, `f32_max_deviation_dps`, `grid` |
//!
//! The network output at (u, T) is `y = Σ_j w_j·exp(−b²‖x − c_j‖²) + b2` with
//! network coordinates `x = [(u − offset_u)/half_range_u, (T − offset_T)/half_range_T]`.
//!
//! [`CalibrationModel::save`] writes atomically and never replaces a file unless
//! allowed; every number is written in its shortest round-trip form, so a loaded model
//! predicts bit for bit what the saved one did. [`CalibrationModel::load`] checks
//! everything before it trusts the file: its size, the format name and version, the
//! claimed neuron count, every number finite, array lengths consistent, `b > 0`,
//! K0 ≠ 0; a failure names the file and the field's path (`network.weights[17]`).
//!
//! [`export_c`] writes the model as C99 source for firmware, in double or single
//! precision; [`export_lut`] writes it as a bilinear lookup table in C99 `float`.

mod bounded;
pub mod export_c;
pub(crate) mod export_c_trend;
pub mod export_lut;
mod file;
mod health;
mod model;
mod provenance;
mod validate;

#[cfg(test)]
mod tests;

pub use crate::rbf::InputMode;

use export_c::Precision;
use export_lut::LutParams;

/// How a model is written for firmware: the precision of the C source and the
/// lookup table's settings. `fogcal export`'s flags, the job file's
/// `[settings.firmware]` and the workbench's Export step all read these fields.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FirmwareSettings {
    /// Floating-point type of the C source (`--precision`).
    pub precision: Precision,
    /// The lookup table (`--format lut`).
    pub lut: LutParams,
    /// What firmware evaluations outside the range return (`--out-of-range`; written
    /// into the model file as `out_of_range` and into every record).
    pub out_of_range: crate::firmware::OutOfRange,
    /// Prefix of the C source's symbols and file names (`--name`; absent: `fogcal`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c_prefix: Option<String>,
}
pub use file::{LoadError, SaveError};
pub use health::{F32_SAFE_DPS, F32Model, HEALTH_GRID, Health, range_grid};
pub use model::{CalibrationModel, Estimate, InputVariable, Inputs, Network, Target};
pub use provenance::{InputFile, Provenance, TemperatureInput, TemperatureKind, utc_rfc3339};
pub use validate::ModelError;

/// The `format` of every fogcal model file.
pub const FORMAT_NAME: &str = "fogcal-model";

/// The `schema_version` this fogcal writes and reads.
pub const SCHEMA_VERSION: u32 = 1;

/// Largest network a model file may hold, neurons. Training uses at most one neuron
/// per sample and at most [`crate::rbf::MAX_SAMPLES`] samples; the cap leaves room
/// and keeps a corrupted file from demanding gigabytes.
pub const MAX_NEURONS: usize = 100_000;

/// Largest input file list in a model's provenance.
pub const MAX_INPUT_FILES: usize = 1_000;

/// Largest model file read, bytes (32 MiB; a network of [`MAX_NEURONS`] neurons
/// takes about 10 MB).
pub const MAX_FILE_BYTES: u64 = 32 << 20;
