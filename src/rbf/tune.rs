//! Choosing spread and goal by k-fold cross-validation on the modelling set.
//!
//! Every (spread, goal) of a grid is scored by the RMS of the held-out residuals of a
//! `k`-fold cross-validation on the modelling set only: sample `i` is in fold `i % k`
//! (deterministic and interleaved, so each fold spans the rates and temperatures of a
//! session stored in sweep order). The verification set never influences the choice;
//! its RMS error is computed for display only. The best setting has the smallest CV
//! RMS; ties go to the earlier grid entry (smaller spread, then larger goal, i.e. the
//! smoother network). One training per spread and fold serves all goals
//! ([`CheckedParams::fit_goals`]).
//!
//! Default grid: 16 spreads spaced logarithmically from 2 % to 200 % of the diagonal
//! of the modelling inputs' box in network coordinates (so the same fractions in raw
//! and scaled mode), and 7 goals `var(t)·10⁻ᵏ`, k = 2…8, `var(t)` the variance of the
//! targets.

use serde::{Deserialize, Serialize};

use super::error::FitError;
use super::params::{CheckedParams, RbfParams};
use super::scaling::{Input, InputMode, InputScaling};
use crate::progress::{CancelToken, Progress};

/// Spreads in the default grid.
pub const DEFAULT_SPREADS: usize = 16;
/// Default number of folds.
pub const DEFAULT_FOLDS: usize = 5;

/// Settings of a search; unset grids get the defaults (see the module docs).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TuneParams {
    /// Spreads to try, network input units (`None`: the default grid).
    pub spreads: Option<Vec<f64>>,
    /// Goals to try, target units squared (`None`: the default grid).
    pub goals: Option<Vec<f64>>,
    /// Number of folds, at least 2 (`None`: [`DEFAULT_FOLDS`]).
    pub folds: Option<usize>,
    /// Neuron limit of every fit (`None`: one per sample).
    pub max_neurons: Option<usize>,
    /// Input scaling of every fit.
    pub inputs: InputMode,
}

/// Why a search could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneError {
    /// The fold count does not fit the data.
    #[error("{folds}-fold cross-validation on {samples} samples: expected 2 to {samples} folds")]
    Folds {
        /// Folds requested.
        folds: usize,
        /// Modelling samples.
        samples: usize,
    },
    /// A grid is empty or holds an invalid value.
    #[error("tuning grid: {0}")]
    Grid(String),
    /// A training failed (bad data, or cancelled).
    #[error(transparent)]
    Fit(#[from] FitError),
}

/// One setting of the grid and how it scored.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TuneCell {
    /// Spread, network input units.
    pub spread: f64,
    /// Goal, target units squared.
    pub goal: f64,
    /// RMS of the held-out residuals over all folds, target units.
    pub cv_rms: f64,
    /// Neurons of the network trained on the whole modelling set.
    pub neurons: usize,
    /// Training MSE of that network, target units squared.
    pub train_mse: f64,
    /// RMS residual of that network on the verification set (display only), if given.
    pub verification_rms: Option<f64>,
}

/// The outcome of a search: every cell, spread-major (the curves versus spread for
/// each goal), and the best.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TuneResult {
    /// Folds used.
    pub folds: usize,
    /// Spreads tried, ascending.
    pub spreads: Vec<f64>,
    /// Goals tried, descending.
    pub goals: Vec<f64>,
    /// `cells[s·goals.len() + g]` for spread `s`, goal `g`.
    pub cells: Vec<TuneCell>,
    /// Index of the best cell.
    pub best: usize,
}

impl TuneResult {
    /// The chosen setting.
    pub fn best_cell(&self) -> &TuneCell {
        &self.cells[self.best]
    }

    /// The cells of goal index `g` in order of spread: one curve.
    pub fn curve(&self, g: usize) -> impl Iterator<Item = &TuneCell> {
        self.cells.iter().skip(g).step_by(self.goals.len().max(1))
    }
}

/// A training set (or test set): inputs and targets.
#[derive(Clone, Copy, Debug)]
pub struct Samples<'a> {
    /// Inputs (u, T).
    pub inputs: &'a [Input],
    /// Targets, one per input.
    pub targets: &'a [f64],
}

/// The default spread grid for `inputs` in `mode` (see the module docs).
pub fn default_spreads(inputs: &[Input], mode: InputMode) -> Vec<f64> {
    let s = InputScaling::fit(mode, inputs);
    let lo = s.apply(Input::new(s.min[0], s.min[1]));
    let hi = s.apply(Input::new(s.max[0], s.max[1]));
    let diag = ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2)).sqrt();
    let diag = if diag > 0.0 { diag } else { 1.0 };
    let n = DEFAULT_SPREADS;
    (0..n)
        .map(|i| diag * 0.02 * 100f64.powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// The default goal grid for `targets`: `var(t)·10⁻ᵏ`, k = 2…8.
pub fn default_goals(targets: &[f64]) -> Vec<f64> {
    let n = targets.len().max(1) as f64;
    let mean = targets.iter().sum::<f64>() / n;
    let var = targets.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / n;
    let var = if var > 0.0 { var } else { 1.0 };
    (2..=8).map(|k| var * 10f64.powi(-k)).collect()
}

fn rms_of(sum_sq: f64, n: usize) -> f64 {
    (sum_sq / n.max(1) as f64).sqrt()
}

/// Search the grid (see the module docs). `progress` counts trainings done of the
/// total; `cancel` is checked between and inside trainings.
pub fn tune(
    params: &TuneParams,
    modelling: Samples<'_>,
    verification: Option<Samples<'_>>,
    progress: &mut dyn FnMut(Progress),
    cancel: &CancelToken,
) -> Result<TuneResult, TuneError> {
    let q = modelling.inputs.len();
    let folds = params.folds.unwrap_or(DEFAULT_FOLDS);
    if folds < 2 || folds > q {
        return Err(TuneError::Folds { folds, samples: q });
    }
    let mut spreads = params
        .spreads
        .clone()
        .unwrap_or_else(|| default_spreads(modelling.inputs, params.inputs));
    let mut goals = params
        .goals
        .clone()
        .unwrap_or_else(|| default_goals(modelling.targets));
    spreads.sort_by(f64::total_cmp);
    goals.sort_by(|a, b| b.total_cmp(a));
    if spreads.is_empty() || goals.is_empty() {
        return Err(TuneError::Grid("no spreads or no goals to try".into()));
    }
    let checked: Vec<CheckedParams> = spreads
        .iter()
        .map(|&s| {
            let mut p = RbfParams::new().spread(s).inputs(params.inputs);
            if let Some(n) = params.max_neurons {
                p = p.max_neurons(n);
            }
            p.check().map_err(|e| TuneError::Grid(e.to_string()))
        })
        .collect::<Result<_, _>>()?;
    let folds_data: Vec<(Vec<Input>, Vec<f64>, Vec<usize>)> = (0..folds)
        .map(|f| {
            let (mut x, mut y, mut held) = (Vec::new(), Vec::new(), Vec::new());
            for (i, (p, &t)) in modelling.inputs.iter().zip(modelling.targets).enumerate() {
                if i % folds == f {
                    held.push(i);
                } else {
                    x.push(*p);
                    y.push(t);
                }
            }
            (x, y, held)
        })
        .collect();
    let total = (spreads.len() * (folds + 1)) as u64;
    let mut done = 0u64;
    let mut cells = Vec::with_capacity(spreads.len() * goals.len());
    for (&spread, p) in spreads.iter().zip(&checked) {
        let mut sse = vec![0.0; goals.len()];
        for (x, y, held) in &folds_data {
            let models = p.fit_goals(&goals, x, y, |_| {}, cancel)?;
            for (g, m) in models.iter().enumerate() {
                sse[g] += held
                    .iter()
                    .map(|&i| (modelling.targets[i] - m.predict_input(modelling.inputs[i])).powi(2))
                    .sum::<f64>();
            }
            done += 1;
            progress(Progress {
                done,
                total: Some(total),
            });
        }
        let full = p.fit_goals(&goals, modelling.inputs, modelling.targets, |_| {}, cancel)?;
        done += 1;
        progress(Progress {
            done,
            total: Some(total),
        });
        for (g, m) in full.iter().enumerate() {
            let verification_rms = verification.map(|v| {
                let s: f64 = v
                    .inputs
                    .iter()
                    .zip(v.targets)
                    .map(|(p, t)| (t - m.predict_input(*p)).powi(2))
                    .sum();
                rms_of(s, v.inputs.len())
            });
            cells.push(TuneCell {
                spread,
                goal: goals[g],
                cv_rms: rms_of(sse[g], q),
                neurons: m.neurons(),
                train_mse: m.training().train_mse,
                verification_rms,
            });
        }
    }
    let mut best = 0;
    for (i, c) in cells.iter().enumerate() {
        if c.cv_rms < cells[best].cv_rms {
            best = i;
        }
    }
    Ok(TuneResult {
        folds,
        spreads,
        goals,
        cells,
        best,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data() -> (Vec<Input>, Vec<f64>) {
        let inputs: Vec<Input> = (0..60)
            .map(|i| Input::new(-1.0 + (i % 12) as f64 / 5.5, -20.0 + 10.0 * (i / 12) as f64))
            .collect();
        // A smooth surface plus a deterministic ±0.05 "noise" pattern.
        let t = inputs
            .iter()
            .enumerate()
            .map(|(i, p)| {
                5.0 * (1.3 * p.voltage_v).sin()
                    + 0.02 * p.temperature_c
                    + if i % 2 == 0 { 0.05 } else { -0.05 }
            })
            .collect();
        (inputs, t)
    }

    #[test]
    fn the_best_cell_has_the_smallest_cross_validated_error_of_the_grid() {
        let (x, t) = data();
        let r = tune(
            &TuneParams::default(),
            Samples {
                inputs: &x,
                targets: &t,
            },
            None,
            &mut |_| {},
            &CancelToken::new(),
        )
        .unwrap();
        assert_eq!(r.cells.len(), DEFAULT_SPREADS * 7);
        let min = r
            .cells
            .iter()
            .map(|c| c.cv_rms)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(r.best_cell().cv_rms, min);
        // Held-out error can't beat the noise floor by much, nor be worse than the spread of t.
        assert!(min > 0.02 && min < 1.0, "{min}");
    }

    #[test]
    fn a_cell_scores_exactly_the_folds_it_describes() {
        let (x, t) = data();
        let params = TuneParams {
            spreads: Some(vec![0.7]),
            goals: Some(vec![1e-2]),
            folds: Some(3),
            ..TuneParams::default()
        };
        let r = tune(
            &params,
            Samples {
                inputs: &x,
                targets: &t,
            },
            Some(Samples {
                inputs: &x,
                targets: &t,
            }),
            &mut |_| {},
            &CancelToken::new(),
        )
        .unwrap();
        let fit = RbfParams::new().spread(0.7).goal(1e-2).check().unwrap();
        let mut sse = 0.0;
        for f in 0..3 {
            let keep: Vec<usize> = (0..x.len()).filter(|i| i % 3 != f).collect();
            let xs: Vec<Input> = keep.iter().map(|&i| x[i]).collect();
            let ts: Vec<f64> = keep.iter().map(|&i| t[i]).collect();
            let m = fit.fit(&xs, &ts, |_| {}, &CancelToken::new()).unwrap();
            sse += (f..x.len())
                .step_by(3)
                .map(|i| (t[i] - m.predict_input(x[i])).powi(2))
                .sum::<f64>();
        }
        let cell = r.best_cell();
        approx::assert_relative_eq!(
            cell.cv_rms,
            (sse / x.len() as f64).sqrt(),
            max_relative = 1e-12
        );
        let whole = fit.fit(&x, &t, |_| {}, &CancelToken::new()).unwrap();
        assert_eq!(cell.neurons, whole.neurons());
        approx::assert_relative_eq!(
            cell.verification_rms.unwrap(),
            whole.training().train_mse.sqrt(),
            max_relative = 1e-9
        );
    }

    #[test]
    fn rejects_impossible_fold_counts() {
        let (x, t) = data();
        let s = Samples {
            inputs: &x[..4],
            targets: &t[..4],
        };
        let params = TuneParams {
            folds: Some(5),
            ..TuneParams::default()
        };
        let err = tune(&params, s, None, &mut |_| {}, &CancelToken::new()).unwrap_err();
        assert_eq!(
            err,
            TuneError::Folds {
                folds: 5,
                samples: 4
            }
        );
    }
}
