//! MATLAB's `newrb` training rule, computed incrementally.
//!
//! The rule (`newrb(P, T, goal, spread, MN)` and its `designrb`, as documented):
//! 1. Every training input is a candidate centre; candidate `j`'s column is
//!    `g_j = [a_j(x_1) … a_j(x_Q)]ᵀ` with `a_j(x) = exp(−(b·‖x − x_j‖)²)` and
//!    `b = sqrt(−ln 0.5)/spread` ([`kernel`](super::kernel)).
//! 2. Each step orthogonalises the remaining candidates against the chosen columns
//!    and adds the one with the largest score `(g_j'ᵀd)²/((dᵀd)(g_j'ᵀg_j'))`, `d` the raw
//!    target; NaN scores count as 0 and ties go to the lowest index
//!    (the `select` module).
//! 3. After each neuron, the weights `w` and output bias `b2` are the least-squares
//!    solution over all training samples; from the second neuron on, training stops
//!    as soon as the mean squared error is strictly below `goal`, or at `MN` neurons
//!    (at most `Q`).
//!
//! How it is computed: the kernel matrix is built once (`Q×Q`, with a packed copy of
//! its lower triangle that leaves out entries too small to matter, the `product`
//! module; the only large allocations); a step costs one product `A·q_k` (a read of
//! that packed triangle) plus O(Q·k) to orthogonalise the chosen column (the `basis`
//! module), and the MSE with bias
//! is updated in O(Q), so nothing is re-solved from scratch. The final weights come
//! from the triangular factor by back-substitution, or, when the design is rank
//! deficient (a dependent pick, or `Q` neurons and a bias for `Q` samples), as the
//! minimum-norm least-squares solution ([`min_norm`](super::min_norm)). Everything
//! runs on one thread in a fixed order, so equal inputs give bitwise equal weights.

use serde::{Deserialize, Serialize};

use super::basis::Basis;
use super::error::FitError;
use super::kernel::bias_from_spread;
use super::min_norm::min_norm_weights;
use super::model::{RbfModel, TrainingRecord};
use super::params::{CheckedParams, MAX_SAMPLES, TrainProgress};
use super::scaling::{Input, InputScaling};
use super::select::{Candidates, Rule};
use crate::progress::CancelToken;
use crate::trend::{Trend, TrendSpec};

/// Why training stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The training MSE fell strictly below the goal.
    Goal,
    /// The neuron limit `min(MN, Q)` was reached first.
    MaxNeurons,
    /// Regularised training only: every remaining candidate is numerically dependent
    /// on the chosen neurons ([`RANK_TOL`](super::RANK_TOL)), so no further neuron was added.
    Rank,
}

impl StopReason {
    /// A phrase for people: why training stopped.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Goal => "the MSE fell below the goal",
            Self::MaxNeurons => "the neuron limit was reached",
            Self::Rank => {
                "every remaining candidate was numerically dependent on the chosen neurons"
            }
        }
    }
}

/// The outcome of the selection loop, before it becomes a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Training indices of the chosen centres, in the order chosen.
    pub picked: Vec<usize>,
    /// Weights of the neurons, in the order chosen.
    pub weights: Vec<f64>,
    /// Output bias `b2`.
    pub bias: f64,
    /// `mse_history[k]`: training MSE with `k` neurons (`[0]` is the MSE of the mean).
    pub mse_history: Vec<f64>,
    /// Mean squared error of the final weights over the training set.
    pub train_mse: f64,
    /// Why the loop ended.
    pub stop: StopReason,
    /// Whether the weights are the minimum-norm solution of a rank-deficient design.
    pub min_norm: bool,
    /// Exact `newrb` only: how many chosen neurons were numerically dependent on those
    /// before them (MATLAB adds them; they add no direction).
    pub dependent_picks: usize,
}

/// Run `newrb` on network inputs `x` (already scaled) and targets `t`, with shared
/// bias `b`, MSE `goal` and at most `mn` neurons (`1 ≤ mn ≤ Q`).
pub fn newrb(
    x: &[[f64; 2]],
    t: &[f64],
    b: f64,
    goal: f64,
    mn: usize,
    progress: &mut dyn FnMut(TrainProgress),
    cancel: &CancelToken,
) -> Result<Run, FitError> {
    let mut runs = newrb_path(x, t, b, &[goal], mn, Rule::exact(), progress, cancel)?;
    // One goal in, one run out.
    runs.pop().ok_or(FitError::NoSamples)
}

/// Regularised OLS (ridge `lambda > 0`, see [`Rule`]) on network inputs `x`, as
/// [`newrb`] otherwise.
#[allow(clippy::too_many_arguments)]
pub fn rols(
    x: &[[f64; 2]],
    t: &[f64],
    b: f64,
    lambda: f64,
    goal: f64,
    mn: usize,
    progress: &mut dyn FnMut(TrainProgress),
    cancel: &CancelToken,
) -> Result<Run, FitError> {
    let rule = Rule::with_regularization(lambda);
    let mut runs = newrb_path(x, t, b, &[goal], mn, rule, progress, cancel)?;
    runs.pop().ok_or(FitError::NoSamples)
}

/// [`newrb`] (or, with a ridge in `rule`, regularised OLS) for several goals at once:
/// `runs[i]` is bitwise the run that `goals[i]` alone gives. The centres chosen do not
/// depend on the goal, only where training stops, so one selection serves every goal:
/// each goal's weights are taken at the first neuron count (from two on) whose MSE is
/// below it, and the selection goes on until every goal is met or `mn` is reached.
/// This is what makes tuning cheap.
///
/// Exact `newrb` ([`Rule::exact`]) stops on the running MSE, as MATLAB does, and adds
/// dependent picks. Regularised selection stops on the final network's MSE (so a run
/// that reports [`StopReason::Goal`] has `train_mse < goal`) and never adds a
/// dependent neuron: it stops with [`StopReason::Rank`] instead.
#[allow(clippy::too_many_arguments)]
pub fn newrb_path(
    x: &[[f64; 2]],
    t: &[f64],
    b: f64,
    goals: &[f64],
    mn: usize,
    rule: Rule,
    progress: &mut dyn FnMut(TrainProgress),
    cancel: &CancelToken,
) -> Result<Vec<Run>, FitError> {
    let q = t.len();
    let mean = t.iter().sum::<f64>() / q as f64;
    let mut mse_history = vec![t.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / q as f64];
    let mut candidates = Candidates::new(x, b, t, mn, rule);
    let mut basis = Basis::new(t, mn, rule);
    let mut picked = Vec::with_capacity(mn);
    let mut dependent_picks = 0;
    let mut h = Vec::new();
    let mut runs: Vec<Option<Run>> = vec![None; goals.len()];
    let mut end = StopReason::MaxNeurons;
    while picked.len() < mn && runs.iter().any(Option::is_none) {
        if cancel.is_cancelled() {
            return Err(FitError::Cancelled {
                neurons: picked.len(),
            });
        }
        // `mn ≤ Q` and each step removes one of the Q candidates, so one remains.
        let Some(pick) = candidates.pick(&basis) else {
            break;
        };
        if pick.dependent && !rule.is_exact() {
            end = StopReason::Rank;
            break;
        }
        let added = !pick.dependent && {
            candidates.coefficients(pick.index, basis.len(), &mut h);
            let column = candidates.column(pick.index);
            basis.add(column, &h, candidates.norm2_0(pick.index))
        };
        if !added && !rule.is_exact() {
            end = StopReason::Rank;
            break;
        }
        picked.push(pick.index);
        candidates.take(pick);
        if added {
            candidates.project_out(&basis);
        } else {
            dependent_picks += 1;
        }
        let mse = basis.mse();
        mse_history.push(mse);
        progress(TrainProgress {
            neurons: picked.len(),
            max_neurons: mn,
            mse,
        });
        if picked.len() >= 2 {
            let mut current: Option<Run> = None;
            for (run, &goal) in runs.iter_mut().zip(goals) {
                if run.is_none() && mse < goal {
                    let snap = current.get_or_insert_with(|| {
                        snapshot(
                            &candidates,
                            &basis,
                            rule,
                            dependent_picks,
                            &picked,
                            &mse_history,
                            t,
                            StopReason::Goal,
                        )
                    });
                    // Regularised: the goal counts as met only by the network itself.
                    if rule.is_exact() || snap.train_mse < goal {
                        *run = Some(snap.clone());
                    }
                }
            }
        }
    }
    let mut out = Vec::with_capacity(goals.len());
    let mut last: Option<Run> = None;
    for (run, &goal) in runs.into_iter().zip(goals) {
        let run = match run {
            Some(run) => run,
            None => {
                let mut run = last
                    .get_or_insert_with(|| {
                        snapshot(
                            &candidates,
                            &basis,
                            rule,
                            dependent_picks,
                            &picked,
                            &mse_history,
                            t,
                            end,
                        )
                    })
                    .clone();
                // Regularised: the stop reason agrees with the network's MSE.
                if !rule.is_exact() && run.train_mse < goal && picked.len() >= 2 {
                    run.stop = StopReason::Goal;
                }
                run
            }
        };
        out.push(run);
    }
    Ok(out)
}

/// The network as it stands: weights by back-substitution, or minimum norm when the
/// design is rank deficient, and its training MSE.
#[allow(clippy::too_many_arguments)]
fn snapshot(
    candidates: &Candidates,
    basis: &Basis,
    rule: Rule,
    dependent_picks: usize,
    picked: &[usize],
    mse_history: &[f64],
    t: &[f64],
    stop: StopReason,
) -> Run {
    let q = t.len();
    let solved = if dependent_picks > 0 {
        None
    } else {
        basis.solve()
    };
    let rows: Vec<&[f64]> = picked.iter().map(|&c| candidates.row(c)).collect();
    let (weights, bias, min_norm) = match solved {
        Some((w, b2)) => (w, b2, false),
        None if !rule.is_exact() => {
            let (w, b2) = basis.solve_without_bias();
            (w, b2, false)
        }
        None => {
            let (w, b2) = min_norm_weights(&rows, t);
            (w, b2, true)
        }
    };
    // The network's outputs at the training inputs: kernel rows are bitwise the values
    // `predict` computes, summed in the same order (centres in turn, then the bias).
    let mut out = vec![0.0; q];
    for (row, &w) in rows.iter().zip(&weights) {
        for (o, a) in out.iter_mut().zip(row.iter()) {
            *o += w * a;
        }
    }
    let train_mse = out
        .iter()
        .zip(t)
        .map(|(o, ti)| {
            let e = ti - (o + bias);
            e * e
        })
        .sum::<f64>()
        / q as f64;
    Run {
        picked: picked.to_vec(),
        weights,
        bias,
        mse_history: mse_history.to_vec(),
        train_mse,
        stop,
        min_norm,
        dependent_picks,
    }
}

/// Check the data, fit the trend the settings ask for, scale the inputs, train and
/// assemble one model per goal (behind [`CheckedParams::fit`] and
/// [`CheckedParams::fit_goals`]).
pub(super) fn fit_goals(
    params: &CheckedParams,
    goals: &[f64],
    inputs: &[Input],
    targets: &[f64],
    progress: &mut dyn FnMut(TrainProgress),
    cancel: &CancelToken,
) -> Result<Vec<RbfModel>, FitError> {
    check_samples(goals, inputs, targets)?;
    let trend = params
        .trend()
        .map(|spec| fit_trend(spec, inputs, targets))
        .transpose()?;
    fit_goals_on(params, trend, goals, inputs, targets, progress, cancel)
}

/// The checks every training runs first: finite, non-negative goals; one target per
/// input; 1 to [`MAX_SAMPLES`] samples; finite numbers.
fn check_samples(goals: &[f64], inputs: &[Input], targets: &[f64]) -> Result<(), FitError> {
    if let Some(&goal) = goals.iter().find(|g| !(g.is_finite() && **g >= 0.0)) {
        return Err(FitError::InvalidGoal { goal });
    }
    if inputs.len() != targets.len() {
        return Err(FitError::LengthMismatch {
            inputs: inputs.len(),
            targets: targets.len(),
        });
    }
    if inputs.is_empty() {
        return Err(FitError::NoSamples);
    }
    if inputs.len() > MAX_SAMPLES {
        return Err(FitError::TooManySamples {
            samples: inputs.len(),
            max: MAX_SAMPLES,
        });
    }
    for (index, (p, &t)) in inputs.iter().zip(targets).enumerate() {
        for (field, value) in [
            ("voltage_v", p.voltage_v),
            ("temperature_c", p.temperature_c),
            ("target", t),
        ] {
            if !value.is_finite() {
                return Err(FitError::NonFinite {
                    index,
                    field,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// The trend `spec` fitted to `inputs` → `targets`.
pub(crate) fn fit_trend(
    spec: TrendSpec,
    inputs: &[Input],
    targets: &[f64],
) -> Result<Trend, FitError> {
    let xy: Vec<[f64; 2]> = inputs
        .iter()
        .map(|p| [p.voltage_v, p.temperature_c])
        .collect();
    Ok(spec.fit(&xy, targets)?)
}

/// [`fit_goals`] on a trend already fitted to these samples (the settings' trend
/// degree is not used): the search fits each fold's trend once for all its settings.
pub(crate) fn fit_goals_on(
    params: &CheckedParams,
    trend: Option<Trend>,
    goals: &[f64],
    inputs: &[Input],
    targets: &[f64],
    progress: &mut dyn FnMut(TrainProgress),
    cancel: &CancelToken,
) -> Result<Vec<RbfModel>, FitError> {
    check_samples(goals, inputs, targets)?;
    // The network learns what the trend leaves.
    let residuals: Vec<f64>;
    let targets = match &trend {
        Some(p) => {
            residuals = inputs
                .iter()
                .zip(targets)
                .map(|(x, t)| t - p.predict(x.voltage_v, x.temperature_c))
                .collect();
            &residuals
        }
        None => targets,
    };
    let scaling = InputScaling::fit(params.input_mode(), inputs);
    let x: Vec<[f64; 2]> = inputs.iter().map(|&p| scaling.apply(p)).collect();
    if let Some(index) = x
        .iter()
        .position(|v| !(v[0].is_finite() && v[1].is_finite()))
    {
        return Err(FitError::ScaledNonFinite { index });
    }
    let q = inputs.len();
    let mn = params.max_neurons().unwrap_or(q).min(q);
    let b = bias_from_spread(params.spread());
    let lambda = params.regularization();
    let rule = Rule::with_regularization(lambda);
    let runs = newrb_path(&x, targets, b, goals, mn, rule, progress, cancel)?;
    Ok(runs
        .into_iter()
        .zip(goals)
        .map(|(run, &goal)| {
            let centres: Vec<[f64; 2]> = run.picked.iter().map(|&i| x[i]).collect();
            let training = TrainingRecord {
                spread: params.spread(),
                goal,
                max_neurons: mn,
                samples: q,
                centre_indices: run.picked,
                mse_history: run.mse_history,
                train_mse: run.train_mse,
                stop: run.stop,
                min_norm: run.min_norm,
                regularization: lambda,
                dependent_picks: run.dependent_picks,
            };
            RbfModel::new(
                scaling,
                b,
                centres,
                run.weights,
                run.bias,
                trend.clone(),
                training,
            )
        })
        .collect())
}
