//! The RBF error model: MATLAB `newrb` training, prediction, tuning and baselines.
//!
//! - [`RbfParams`] → [`CheckedParams`] → [`RbfModel`]: settings checked once, then
//!   [`CheckedParams::fit`] trains a network with the `newrb` rule ([`train`]);
//! - [`kernel`]: the radial basis function `exp(−(b·dist)²)`, `b = sqrt(−ln 0.5)/spread`;
//! - [`scaling`]: raw or [−1, 1]-scaled inputs (u, T);
//! - [`tune`]: spread, goal and regularisation by cross-validation on the modelling set;
//! - [`single`]: the network in single precision, as float-only firmware runs it.

mod basis;
mod error;
pub mod kernel;
pub mod min_norm;
mod model;
mod pages;
mod params;
mod product;
pub mod scaling;
mod select;
pub mod single;
pub mod train;
pub mod tune;

#[cfg(test)]
mod tests;

pub use error::{FitError, ParamError};
pub use min_norm::RANK_TOL;
pub use model::{RbfModel, TrainingRecord};
pub use params::{CheckedParams, MAX_SAMPLES, RbfParams, TrainProgress};
pub use scaling::{Input, InputMode, InputScaling};
pub use select::DEPENDENT_REL_NORM2;
pub use single::{F32_SAFE_DPS, F32Network};
pub use train::StopReason;
