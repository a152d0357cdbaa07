//! A trained network: `y(u, T) = p(u, T) + Σ_j w_j·exp(−b²‖x − c_j‖²) + b2`, `x` the
//! scaled input and `p` the optional polynomial trend (0 without one).

use serde::{Deserialize, Serialize};

use super::kernel::{dist2, radbas_sq};
use super::scaling::{Input, InputScaling};
use super::train::StopReason;
use crate::trend::Trend;

/// How a network was trained (kept with the model and in its file).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainingRecord {
    /// The spread, network input units.
    pub spread: f64,
    /// The MSE goal, target units squared.
    pub goal: f64,
    /// The neuron limit that applied, `min(MN, Q)`.
    pub max_neurons: usize,
    /// Number of training samples `Q`.
    pub samples: usize,
    /// Training-sample indices of the centres, in the order `newrb` chose them.
    pub centre_indices: Vec<usize>,
    /// `mse_history[k]`: training MSE with `k` neurons during selection (`[0]` is the
    /// MSE about the target mean, MATLAB's `tr.perf(1)`).
    pub mse_history: Vec<f64>,
    /// Mean squared error of the final network over the training set, evaluated
    /// from its predictions; target units squared.
    pub train_mse: f64,
    /// Why training stopped.
    pub stop: StopReason,
    /// Whether the weights are the minimum-norm least-squares solution of a
    /// rank-deficient design (see [`min_norm`](super::min_norm)).
    pub min_norm: bool,
    /// The ridge parameter λ (0: exact `newrb`; see
    /// [`RbfParams::regularization`](super::RbfParams::regularization)).
    #[serde(default)]
    pub regularization: f64,
    /// Exact `newrb` only: chosen neurons that were numerically dependent on those
    /// before them (MATLAB's behaviour; they add no direction and force minimum-norm
    /// weights).
    #[serde(default)]
    pub dependent_picks: usize,
}

impl TrainingRecord {
    /// A warning for people when exact `newrb` made dependent picks, else `None`.
    pub fn dependent_picks_warning(&self) -> Option<String> {
        (self.dependent_picks > 0).then(|| {
            format!(
                "exact newrb added {} neuron(s) numerically dependent on those before \
                 (MATLAB's behaviour); the weights are a minimum-norm solution. \
                 A regularisation λ > 0 (--regularization) stops before such neurons",
                self.dependent_picks
            )
        })
    }
}

/// An immutable trained RBF network of two inputs (u, T) and one output.
#[derive(Clone, Debug, PartialEq)]
pub struct RbfModel {
    scaling: InputScaling,
    b: f64,
    b2: f64,
    centres: Vec<[f64; 2]>,
    weights: Vec<f64>,
    bias: f64,
    trend: Option<Trend>,
    training: TrainingRecord,
}

impl RbfModel {
    /// Assemble a model from parts whose lengths agree (the trainer and the model
    /// file loader check that).
    pub(crate) fn new(
        scaling: InputScaling,
        b: f64,
        centres: Vec<[f64; 2]>,
        weights: Vec<f64>,
        bias: f64,
        trend: Option<Trend>,
        training: TrainingRecord,
    ) -> Self {
        debug_assert_eq!(centres.len(), weights.len());
        Self {
            scaling,
            b,
            b2: b * b,
            centres,
            weights,
            bias,
            trend,
            training,
        }
    }

    /// The model's output for gyro voltage `voltage_v` (V) and temperature
    /// `temperature_c` (°C), in target units (deg/s): the trend, if any, plus the
    /// network.
    pub fn predict(&self, voltage_v: f64, temperature_c: f64) -> f64 {
        self.predict_input(Input::new(voltage_v, temperature_c))
    }

    /// [`predict`](Self::predict) for an [`Input`].
    pub fn predict_input(&self, input: Input) -> f64 {
        let network = self.predict_network(self.scaling.apply(input));
        match &self.trend {
            Some(p) => p.predict(input.voltage_v, input.temperature_c) + network,
            None => network,
        }
    }

    /// The trend under the network, if it was trained with one.
    pub fn trend(&self) -> Option<&Trend> {
        self.trend.as_ref()
    }

    /// The network's output alone (without the trend) at network coordinates `x`
    /// (after scaling).
    pub fn predict_network(&self, x: [f64; 2]) -> f64 {
        network_output(self.b2, &self.centres, &self.weights, self.bias, x)
    }

    /// The input scaling.
    pub fn scaling(&self) -> &InputScaling {
        &self.scaling
    }

    /// The shared neuron bias `b = sqrt(−ln 0.5)/spread`, per network input unit.
    pub fn b(&self) -> f64 {
        self.b
    }

    /// Neuron centres in network coordinates, in the order chosen.
    pub fn centres(&self) -> &[[f64; 2]] {
        &self.centres
    }

    /// Output weights `w_j`, one per centre.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Output bias `b2`, target units.
    pub fn output_bias(&self) -> f64 {
        self.bias
    }

    /// Number of hidden neurons.
    pub fn neurons(&self) -> usize {
        self.centres.len()
    }

    /// How the network was trained.
    pub fn training(&self) -> &TrainingRecord {
        &self.training
    }
}

/// `Σ_j w_j·exp(−b²‖x − c_j‖²) + b2`, summed in centre order then the bias added (the
/// order the exported C code uses too).
pub(crate) fn network_output(
    b2: f64,
    centres: &[[f64; 2]],
    weights: &[f64],
    bias: f64,
    x: [f64; 2],
) -> f64 {
    let mut acc = 0.0;
    for (&c, &w) in centres.iter().zip(weights) {
        acc += w * radbas_sq(b2, dist2(x, c));
    }
    acc + bias
}
