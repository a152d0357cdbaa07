//! Training settings: a builder checked once, then used to fit.
//!
//! ```
//! use fogcal::progress::CancelToken;
//! use fogcal::rbf::{Input, InputMode, RbfParams};
//!
//! let inputs: Vec<Input> = (0..20).map(|i| Input::new(i as f64 * 0.1, 20.0)).collect();
//! let targets: Vec<f64> = inputs.iter().map(|p| p.voltage_v.sin()).collect();
//! let model = RbfParams::new()
//!     .spread(0.5)
//!     .goal(1e-6)
//!     .inputs(InputMode::Scaled)
//!     .check()?
//!     .fit(&inputs, &targets, |_| {}, &CancelToken::new())?;
//! assert!(model.training().train_mse < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use serde::{Deserialize, Serialize};

use super::error::{FitError, ParamError};
use super::model::RbfModel;
use super::scaling::{Input, InputMode};
use super::train;
use crate::progress::{CancelToken, Progress};

/// Largest training set accepted: the kernel matrix holds `Q²` doubles (800 MB here).
pub const MAX_SAMPLES: usize = 10_000;

/// Settings of MATLAB's `newrb(P, T, goal, spread, MN)` plus fogcal's input scaling
/// and the ridge parameter of regularised selection.
///
/// Defaults are MATLAB's: `spread = 1`, `goal = 0`, `MN = Q` (the number of samples),
/// regularisation 0 (exact `newrb`), and fogcal's [`InputMode::Scaled`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RbfParams {
    spread: f64,
    goal: f64,
    max_neurons: Option<usize>,
    inputs: InputMode,
    #[serde(default)]
    regularization: f64,
    #[serde(default)]
    trend: Option<crate::trend::TrendSpec>,
}

impl Default for RbfParams {
    fn default() -> Self {
        Self {
            spread: 1.0,
            goal: 0.0,
            max_neurons: None,
            inputs: InputMode::Scaled,
            regularization: 0.0,
            trend: None,
        }
    }
}

impl RbfParams {
    /// MATLAB's defaults (see the type's docs).
    pub fn new() -> Self {
        Self::default()
    }

    /// Distance at which a neuron's output falls to 0.5, in network input units
    /// (volts and °C in [`InputMode::Raw`], fractions of the half-range in
    /// [`InputMode::Scaled`]). The paper uses 0.96.
    pub fn spread(mut self, spread: f64) -> Self {
        self.spread = spread;
        self
    }

    /// Mean squared error goal over the training set, in target units squared
    /// ((deg/s)²); training stops at the first neuron count (from two on) whose MSE is
    /// strictly below it. The paper uses 5e-6.
    pub fn goal(mut self, goal: f64) -> Self {
        self.goal = goal;
        self
    }

    /// Most neurons to add (MATLAB's `MN`). A value above the number of samples means
    /// "up to one per sample", as in MATLAB.
    pub fn max_neurons(mut self, n: usize) -> Self {
        self.max_neurons = Some(n);
        self
    }

    /// How inputs are scaled before training (default [`InputMode::Scaled`]).
    pub fn inputs(mut self, mode: InputMode) -> Self {
        self.inputs = mode;
        self
    }

    /// The ridge parameter `λ ≥ 0` of regularised orthogonal least squares (Chen, Chng
    /// & Alkadhimi 1996), dimensionless: it is added to the squared norm of each
    /// candidate's orthogonalised kernel column (a sum of squared neuron outputs over
    /// the training inputs) in the selection score and in the weights (see
    /// [`train`](super::train)).
    ///
    /// `0` (the default) is exact MATLAB `newrb`, the paper's method, dependent picks
    /// included. Any `λ > 0` is fogcal's well-posed training: ridge in the score and
    /// the weights, no neuron numerically dependent on those chosen
    /// ([`StopReason::Rank`](super::StopReason::Rank)), and a goal stop only when the
    /// final network's MSE is below the goal.
    pub fn regularization(mut self, lambda: f64) -> Self {
        self.regularization = lambda;
        self
    }

    /// A trend under the network (`None`, the default: none, as in `newrb`):
    /// [`TrendSpec::Polynomial`](crate::trend::TrendSpec::Polynomial) of a total
    /// degree, or the inverse sensor equation
    /// [`TrendSpec::Physical`](crate::trend::TrendSpec::Physical). Training first fits
    /// the trend (the polynomial by least squares, [`PolyParams`](crate::poly::PolyParams);
    /// the physical one by Levenberg–Marquardt), then selects the network's neurons
    /// on its residuals; the model's output is the sum of both, and the goal is the
    /// MSE of that sum.
    ///
    /// A Gaussian network that must build a smooth, polynomial-like surface (the
    /// arcsine of the open-loop output) out of wide neurons needs huge weights of
    /// opposite sign, which single precision cannot add up; with the trend taking that
    /// part, the neurons only model what the polynomial misses, with small weights.
    pub fn trend(mut self, trend: Option<crate::trend::TrendSpec>) -> Self {
        self.trend = trend;
        self
    }

    /// Check every setting once; the result can train any number of networks.
    pub fn check(self) -> Result<CheckedParams, ParamError> {
        if !(self.spread.is_finite() && self.spread > 0.0) {
            return Err(ParamError::Spread(self.spread));
        }
        if !(self.goal.is_finite() && self.goal >= 0.0) {
            return Err(ParamError::Goal(self.goal));
        }
        if self.max_neurons == Some(0) {
            return Err(ParamError::MaxNeurons);
        }
        if !(self.regularization.is_finite() && self.regularization >= 0.0) {
            return Err(ParamError::Regularization(self.regularization));
        }
        if let Some(t) = self.trend.filter(|t| !t.is_valid()) {
            return Err(ParamError::Trend(t.degree(), t.family()));
        }
        Ok(CheckedParams(self))
    }
}

/// Settings that passed [`RbfParams::check`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckedParams(RbfParams);

/// Where training stands, reported after every added neuron.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrainProgress {
    /// Neurons in the network so far.
    pub neurons: usize,
    /// The most neurons this run may add (`min(MN, Q)`).
    pub max_neurons: usize,
    /// Mean squared training error with these neurons, target units squared.
    pub mse: f64,
}

impl TrainProgress {
    /// As generic [`Progress`] (neurons of the maximum), for a progress bar.
    pub fn progress(&self) -> Progress {
        Progress {
            done: self.neurons as u64,
            total: Some(self.max_neurons as u64),
        }
    }
}

impl CheckedParams {
    /// The spread, network input units.
    pub fn spread(&self) -> f64 {
        self.0.spread
    }

    /// The MSE goal, target units squared.
    pub fn goal(&self) -> f64 {
        self.0.goal
    }

    /// The neuron limit, if one was set (otherwise the number of samples).
    pub fn max_neurons(&self) -> Option<usize> {
        self.0.max_neurons
    }

    /// The input scaling mode.
    pub fn input_mode(&self) -> InputMode {
        self.0.inputs
    }

    /// The ridge parameter λ (0: exact `newrb`).
    pub fn regularization(&self) -> f64 {
        self.0.regularization
    }

    /// The trend under the network, if any.
    pub fn trend(&self) -> Option<crate::trend::TrendSpec> {
        self.0.trend
    }

    /// The settings as they were given.
    pub fn params(&self) -> RbfParams {
        self.0
    }

    /// Train a network on `inputs` → `targets` with MATLAB's `newrb` rule (see
    /// [`train`](super::train) for the rule and how it is computed).
    ///
    /// `progress` is called after every added neuron; `cancel` is checked as often,
    /// and a set token ends training with [`FitError::Cancelled`]. The same inputs and
    /// settings give a bitwise identical model.
    pub fn fit(
        &self,
        inputs: &[Input],
        targets: &[f64],
        mut progress: impl FnMut(TrainProgress),
        cancel: &CancelToken,
    ) -> Result<RbfModel, FitError> {
        let mut models =
            train::fit_goals(self, &[self.0.goal], inputs, targets, &mut progress, cancel)?;
        // One goal in, one model out.
        models.pop().ok_or(FitError::NoSamples)
    }

    /// One model per goal in `goals` (this settings' own goal is not used), from a
    /// single selection: `fit_goals(goals)[i]` is bitwise what [`fit`](Self::fit)
    /// gives with goal `goals[i]`, at the cost of one training to the smallest goal.
    /// Used by tuning.
    pub fn fit_goals(
        &self,
        goals: &[f64],
        inputs: &[Input],
        targets: &[f64],
        mut progress: impl FnMut(TrainProgress),
        cancel: &CancelToken,
    ) -> Result<Vec<RbfModel>, FitError> {
        train::fit_goals(self, goals, inputs, targets, &mut progress, cancel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_a_non_positive_spread_a_negative_goal_and_zero_neurons() {
        assert_eq!(
            RbfParams::new().spread(0.0).check(),
            Err(ParamError::Spread(0.0))
        );
        assert!(RbfParams::new().spread(f64::NAN).check().is_err());
        assert_eq!(
            RbfParams::new().goal(-1e-9).check(),
            Err(ParamError::Goal(-1e-9))
        );
        assert!(RbfParams::new().goal(f64::INFINITY).check().is_err());
        assert_eq!(
            RbfParams::new().max_neurons(0).check(),
            Err(ParamError::MaxNeurons)
        );
        assert_eq!(
            RbfParams::new().regularization(-1e-3).check(),
            Err(ParamError::Regularization(-1e-3))
        );
        assert!(RbfParams::new().regularization(f64::NAN).check().is_err());
    }

    #[test]
    fn defaults_are_matlabs_with_scaled_inputs() {
        let p = RbfParams::new().check().unwrap();
        assert_eq!(p.spread(), 1.0);
        assert_eq!(p.goal(), 0.0);
        assert_eq!(p.max_neurons(), None);
        assert_eq!(p.input_mode(), InputMode::Scaled);
        assert_eq!(p.regularization(), 0.0);
    }
}
