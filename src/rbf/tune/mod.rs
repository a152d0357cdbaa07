//! Choosing spread, goal and regularisation by k-fold cross-validation on the
//! modelling set.
//!
//! Every (spread, λ, goal) of a grid is scored by the RMS of the held-out residuals of
//! a `k`-fold cross-validation on the modelling set only ([`FoldGrouping`] says which
//! sample goes into which fold). The verification set never influences the choice;
//! its RMS error is computed for display only. One training per spread, λ and fold
//! serves all goals ([`CheckedParams::fit_goals`]).
//!
//! The grids ([`grid`]) widen when the best CV RMS of the competing settings (see
//! below) sits at an edge of a default grid, up to documented limits;
//! [`TuneResult::widening`] says what happened.
//!
//! Held-out samples outside the box of their fold's training inputs are trained on
//! instead of scored (unless [`TuneParams::score_extrapolation`]): verification points
//! inside the modelling range test interpolation, and so does the CV score then.
//!
//! The chosen setting is deployable first, then simple:
//! - Only settings whose network (trained on the whole modelling set) is float32-safe
//!   compete, when any is: [`F32_SCREEN_DPS`] on a [`F32_CHECK_GRID`]² grid over the
//!   modelling range. Firmware evaluates the model in single precision, and a network
//!   accurate only in double precision is not a deliverable, however small its CV RMS.
//!   When no setting is safe, all compete and [`TuneResult::f32_safe`] is `false`.
//! - Among those, the one-standard-error rule: of the settings whose CV RMS is within
//!   one standard error of the smallest (the standard error of the per-fold RMS values
//!   of that best setting), the simplest, that is the fewest neurons, then the
//!   smallest weight norm `‖w‖₂`, then the smaller CV RMS.

mod choose;
pub mod folds;
pub mod grid;
mod result;
mod score;
pub mod trends;

#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

use super::error::FitError;
use super::params::RbfParams;
use super::scaling::{Input, InputMode};
use super::single::f32_max_deviation;
use super::train;
use crate::progress::{CancelToken, Progress};
use score::{Fold, PairScores, score_pair};

pub use folds::FoldGrouping;
pub use grid::{
    DEFAULT_SPREADS, Edge, RIDGE_FLOOR, Widening, default_goals, default_regularizations,
    default_spreads,
};
pub use result::TuneResult;
pub use trends::TrendCell;

/// Default number of folds.
pub const DEFAULT_FOLDS: usize = 5;

/// Cells whose CV RMS is within this fraction of the best's standard error are tied
/// with it when the grids' edges are judged: a difference that small is no evidence
/// of an optimum beyond the grid. On the bundled session the best was a two-neuron
/// cell at the largest λ, 0.3 % (a twentieth of a standard error) better than the
/// same network at the next λ. Widening the spread and λ grids for it made the
/// 100-job batch benchmark take 44.3 s (86.6 s of CPU) instead of 20.9 s (40.1 s),
/// for the same models.
pub const EDGE_TIE_SE: f64 = 0.1;

/// Points per input of the grid the float32 check of the chosen network uses.
pub const F32_CHECK_GRID: usize = 16;

/// The largest float32 deviation a setting may show on the search's
/// [`F32_CHECK_GRID`]² grid to compete: half of [`F32_SAFE_DPS`], a margin for the
/// coarser grid (the model file's health is measured on a 48² grid) and for the
/// nominal part of the compensated rate, which the network's check leaves out.
pub const F32_SCREEN_DPS: f64 = 0.5 * F32_SAFE_DPS;

pub use super::single::F32_SAFE_DPS;

/// Settings of a search; unset grids get the defaults (see [`grid`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TuneParams {
    /// Spreads to try, network input units (`None`: the default grid).
    pub spreads: Option<Vec<f64>>,
    /// Goals to try, target units squared (`None`: the default grid).
    pub goals: Option<Vec<f64>>,
    /// Ridge parameters λ to try (`None`: the default grid, "auto"; `Some(vec![0.0])`:
    /// exact `newrb`).
    #[serde(default)]
    pub regularizations: Option<Vec<f64>>,
    /// Number of folds, at least 2 (`None`: [`DEFAULT_FOLDS`]).
    pub folds: Option<usize>,
    /// Neuron limit of every fit (`None`: one per sample).
    pub max_neurons: Option<usize>,
    /// Input scaling of every fit.
    pub inputs: InputMode,
    /// How samples are grouped into folds.
    #[serde(default)]
    pub grouping: FoldGrouping,
    /// Also score held-out samples outside the box of their fold's training inputs
    /// (default `false`: a held-out sample outside that box is trained on instead, so
    /// that cross-validation scores interpolation, as verification inside the
    /// modelling range does).
    #[serde(default)]
    pub score_extrapolation: bool,
    /// The trend under every network ([`RbfParams::trend`]);
    /// each fold fits its own trend on its training samples.
    #[serde(default)]
    pub trend: Option<crate::trend::TrendSpec>,
    /// Trends to score alone by the same folds (every family and degree of `auto`).
    /// When given, the networks are trained on the best float32-safe one of them
    /// (instead of [`trend`](Self::trend)), and a network choice whose CV RMS exceeds
    /// that trend alone's by more than the trend's standard error gives way to the
    /// trend alone ([`TuneResult::trend_alone`]).
    #[serde(default)]
    pub trend_candidates: Vec<crate::trend::TrendSpec>,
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
    /// Grouped folds need at least as many groups as folds.
    #[error(
        "{folds}-fold cross-validation grouped by {grouping}: the modelling set has fewer \
         than {folds} distinct {grouping} levels; use fewer folds or interleaved folds"
    )]
    Groups {
        /// Folds requested.
        folds: usize,
        /// The grouping.
        grouping: &'static str,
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
    /// Ridge parameter λ (0: exact `newrb`).
    #[serde(default)]
    pub regularization: f64,
    /// RMS of the held-out residuals over all folds, target units.
    pub cv_rms: f64,
    /// Standard error of the per-fold RMS values, target units.
    #[serde(default)]
    pub cv_se: f64,
    /// Neurons of the network trained on the whole modelling set.
    pub neurons: usize,
    /// Training MSE of that network, target units squared.
    pub train_mse: f64,
    /// `‖w‖₂` of that network's weights, target units.
    #[serde(default)]
    pub weight_norm: f64,
    /// RMS residual of that network on the verification set (display only), if given.
    pub verification_rms: Option<f64>,
    /// Largest `|output_f32 − output_f64|` of that network over the modelling range,
    /// target units ([`f32_max_deviation`] on a [`F32_CHECK_GRID`]² grid); `None`
    /// where the choice did not depend on it, so it was not measured.
    #[serde(default)]
    pub f32_deviation: Option<f64>,
}

impl TuneCell {
    /// The settings of this cell for training (on top of `base`'s input mode and
    /// neuron limit).
    pub fn params(&self, base: RbfParams) -> RbfParams {
        base.spread(self.spread)
            .goal(self.goal)
            .regularization(self.regularization)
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

/// Search the grid (see the module docs). `progress` counts trainings done of the
/// total known so far (widening adds to it); `cancel` is checked between and inside
/// trainings.
pub fn tune(
    params: &TuneParams,
    modelling: Samples<'_>,
    verification: Option<Samples<'_>>,
    progress: &mut dyn FnMut(Progress),
    cancel: &CancelToken,
) -> Result<TuneResult, TuneError> {
    let q = modelling.inputs.len();
    let k = params.folds.unwrap_or(DEFAULT_FOLDS);
    if k < 2 || k > q {
        return Err(TuneError::Folds {
            folds: k,
            samples: q,
        });
    }
    let axis = |given: &Option<Vec<f64>>, default: &dyn Fn() -> Vec<f64>, goals: bool| match given {
        Some(v) => grid::Axis::given(v.clone()),
        None if goals => grid::Axis::default_goals(default()),
        None => grid::Axis::default(default()),
    };
    let mut spreads = axis(
        &params.spreads,
        &|| default_spreads(modelling.inputs, params.inputs),
        false,
    );
    let folds_data = folds::build(params, modelling, k)?;
    let trends = trends::score(&params.trend_candidates, &folds_data, modelling)?;
    let trend = match trends::best(&trends).map(|i| trends[i].trend) {
        Some(t) => Some(t),
        None => params.trend,
    };
    // With a trend, the networks model (and the goals measure) what it leaves.
    let full_trend = trend
        .map(|d| train::fit_trend(d, modelling.inputs, modelling.targets))
        .transpose()?;
    let left: Vec<f64> = match &full_trend {
        Some(trend) => modelling
            .inputs
            .iter()
            .zip(modelling.targets)
            .map(|(x, t)| t - trend.predict(x.voltage_v, x.temperature_c))
            .collect(),
        None => modelling.targets.to_vec(),
    };
    let mut goals = axis(&params.goals, &|| default_goals(&left), true);
    let mut lambdas = axis(&params.regularizations, &default_regularizations, false);
    if spreads.values.is_empty() || goals.values.is_empty() || lambdas.values.is_empty() {
        return Err(TuneError::Grid(
            "no spreads, goals or regularizations to try".into(),
        ));
    }
    let folds_data: Vec<Fold> = folds_data
        .into_iter()
        .map(|(x, y, held)| {
            let trend = trend.map(|d| train::fit_trend(d, &x, &y)).transpose()?;
            Ok(Fold { x, y, held, trend })
        })
        .collect::<Result<_, FitError>>()?;
    let base = {
        let p = RbfParams::new().inputs(params.inputs).trend(trend);
        match params.max_neurons {
            Some(n) => p.max_neurons(n),
            None => p,
        }
    };
    // Scores by (spread, λ), for the current goal grid.
    let mut scored: Vec<((f64, f64), PairScores)> = Vec::new();
    let mut done = 0u64;
    loop {
        let goal_values: Vec<f64> = goals.values.iter().rev().copied().collect();
        // Each (spread, λ) pair is trained for the goals it lacks: all of them when it
        // is new, the added ones after the goal grid widened. A fit is bitwise the
        // same whichever goals it trains with (`fit_goals`), so only the added goals'
        // (smaller) trainings run again.
        let work: Vec<((f64, f64), Vec<f64>)> = spreads
            .values
            .iter()
            .flat_map(|&s| lambdas.values.iter().map(move |&l| (s, l)))
            .filter_map(|key| {
                let have = scored.iter().find(|(k2, _)| *k2 == key).map(|(_, s)| s);
                let missing: Vec<f64> = goal_values
                    .iter()
                    .copied()
                    .filter(|g| !have.is_some_and(|s| s.cells.iter().any(|c| c.goal == *g)))
                    .collect();
                (!missing.is_empty()).then_some((key, missing))
            })
            .collect();
        let total = done + (work.len() * (k + 1)) as u64;
        for ((s, l), missing) in work {
            let p = base
                .spread(s)
                .regularization(l)
                .check()
                .map_err(|e| TuneError::Grid(e.to_string()))?;
            let scores = score_pair(
                &p,
                &missing,
                &folds_data,
                full_trend.as_ref(),
                modelling,
                verification,
                &mut || {
                    done += 1;
                    progress(Progress {
                        done,
                        total: Some(total),
                    });
                },
                cancel,
            )?;
            match scored.iter_mut().find(|(k2, _)| *k2 == (s, l)) {
                Some((_, have)) => {
                    have.cells.extend(scores.cells);
                    have.models.extend(scores.models);
                }
                None => scored.push(((s, l), scores)),
            }
        }
        let order = ordered_cells(&scored);
        let mut cells: Vec<TuneCell> = order.iter().map(|&(p, g)| scored[p].1.cells[g]).collect();
        let min = choose::min_cv(&cells);
        let choice = choose::choose(&mut cells, |i| {
            let (p, g) = order[i];
            f32_max_deviation(&scored[p].1.models[g], F32_CHECK_GRID)
        });
        // What was measured is kept for the next round.
        for (c, &(p, g)) in cells.iter().zip(&order) {
            scored[p].1.cells[g].f32_deviation = c.f32_deviation;
        }
        // The grids widen around the best of the cells that compete, or a cell tied
        // with it inside every grid.
        let best_index = choose::edge_cell(&cells, choice, |c| {
            spreads.is_end(c.spread) || lambdas.is_end(c.regularization) || goals.is_end(c.goal)
        });
        let best = cells[best_index];
        let widened = spreads.widen_at(best.spread)
            | lambdas.widen_at(best.regularization)
            | goals.widen_at(best.goal);
        if !widened {
            let trend_alone = trends::best(&trends).filter(|&i| {
                let t = &trends[i];
                t.cv_rms
                    .is_some_and(|r| cells[choice.chosen].cv_rms > r + t.cv_se)
            });
            return Ok(TuneResult {
                trend,
                trends,
                trend_alone,
                folds: k,
                grouping: params.grouping,
                widening: Widening {
                    spread: spreads.edge(best.spread),
                    goal: goals.edge(best.goal),
                    regularization: lambdas.edge(best.regularization),
                },
                spreads: spreads.values,
                goals: goal_values,
                regularizations: lambdas.values,
                best: choice.chosen,
                min_cv: min,
                edge_cell: best_index,
                f32_safe: choice.f32_safe,
                cells,
            });
        }
    }
}

/// Where every scored cell is (pair index, goal index), ordered by spread, then λ,
/// then goal descending.
fn ordered_cells(scored: &[((f64, f64), PairScores)]) -> Vec<(usize, usize)> {
    let mut order: Vec<(usize, usize)> = scored
        .iter()
        .enumerate()
        .flat_map(|(p, (_, s))| (0..s.cells.len()).map(move |g| (p, g)))
        .collect();
    order.sort_by(|&(pa, ga), &(pb, gb)| {
        let (a, b) = (&scored[pa].1.cells[ga], &scored[pb].1.cells[gb]);
        a.spread
            .total_cmp(&b.spread)
            .then(a.regularization.total_cmp(&b.regularization))
            .then(b.goal.total_cmp(&a.goal))
    });
    order
}
