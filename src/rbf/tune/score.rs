//! Scoring one (spread, λ) pair of the search by k-fold cross-validation: the folds,
//! their trends, and the cells of every goal.

use super::{Samples, TuneCell, TuneError};
use crate::progress::CancelToken;
use crate::rbf::model::RbfModel;
use crate::rbf::params::CheckedParams;
use crate::rbf::scaling::Input;
use crate::rbf::train;
use crate::trend::Trend;

fn rms_of(sum_sq: f64, n: usize) -> f64 {
    (sum_sq / n.max(1) as f64).sqrt()
}

/// One fold of the cross-validation: its training samples, the indices of the
/// modelling samples it holds out, and the trend fitted to its training samples (each
/// fold fits its own once, for every setting).
pub(super) struct Fold {
    pub(super) x: Vec<Input>,
    pub(super) y: Vec<f64>,
    pub(super) held: Vec<usize>,
    pub(super) trend: Option<Trend>,
}

/// The scores of one (spread, λ) pair for each goal, and the networks trained on the
/// whole modelling set (kept for the float32 check the choice may ask for).
pub(super) struct PairScores {
    pub(super) cells: Vec<TuneCell>,
    pub(super) models: Vec<RbfModel>,
}

/// Train and score one (spread, λ) pair for every goal.
#[allow(clippy::too_many_arguments)]
pub(super) fn score_pair(
    p: &CheckedParams,
    goals: &[f64],
    folds_data: &[Fold],
    full_trend: Option<&Trend>,
    modelling: Samples<'_>,
    verification: Option<Samples<'_>>,
    progress: &mut dyn FnMut(),
    cancel: &CancelToken,
) -> Result<PairScores, TuneError> {
    let k = folds_data.len();
    let mut sse = vec![0.0; goals.len()];
    let mut fold_rms = vec![Vec::with_capacity(k); goals.len()];
    for Fold { x, y, held, trend } in folds_data {
        let models = train::fit_goals_on(p, trend.clone(), goals, x, y, &mut |_| {}, cancel)?;
        for (g, m) in models.iter().enumerate() {
            let s: f64 = held
                .iter()
                .map(|&i| (modelling.targets[i] - m.predict_input(modelling.inputs[i])).powi(2))
                .sum();
            sse[g] += s;
            fold_rms[g].push(rms_of(s, held.len()));
        }
        progress();
    }
    let full = train::fit_goals_on(
        p,
        full_trend.cloned(),
        goals,
        modelling.inputs,
        modelling.targets,
        &mut |_| {},
        cancel,
    )?;
    progress();
    let q: usize = folds_data.iter().map(|f| f.held.len()).sum();
    let cells = full
        .iter()
        .enumerate()
        .map(|(g, m)| {
            let verification_rms = verification.map(|v| {
                let s: f64 = v
                    .inputs
                    .iter()
                    .zip(v.targets)
                    .map(|(p, t)| (t - m.predict_input(*p)).powi(2))
                    .sum();
                rms_of(s, v.inputs.len())
            });
            TuneCell {
                spread: p.spread(),
                goal: goals[g],
                regularization: p.regularization(),
                cv_rms: rms_of(sse[g], q),
                cv_se: standard_error(&fold_rms[g]),
                neurons: m.neurons(),
                train_mse: m.training().train_mse,
                weight_norm: m.weights().iter().map(|w| w * w).sum::<f64>().sqrt(),
                verification_rms,
                f32_deviation: None,
            }
        })
        .collect();
    Ok(PairScores {
        cells,
        models: full,
    })
}

/// `sd(x)/√n` with the `n − 1` denominator (0 for fewer than two values).
pub(super) fn standard_error(x: &[f64]) -> f64 {
    let n = x.len();
    if n < 2 {
        return 0.0;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    (var / n as f64).sqrt()
}

/// Folds whose held-out samples all lie inside the box (in u and T) of their training
/// inputs: a held-out sample outside it joins the training set instead.
pub(super) fn interpolation_folds(
    folds: Vec<(Vec<Input>, Vec<f64>, Vec<usize>)>,
    modelling: Samples<'_>,
) -> Vec<(Vec<Input>, Vec<f64>, Vec<usize>)> {
    folds
        .into_iter()
        .map(|(mut x, mut y, held)| {
            let lo_hi = |f: fn(&Input) -> f64| {
                x.iter()
                    .map(f)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v), hi.max(v))
                    })
            };
            let (u_lo, u_hi) = lo_hi(|p| p.voltage_v);
            let (t_lo, t_hi) = lo_hi(|p| p.temperature_c);
            let mut kept = Vec::with_capacity(held.len());
            for i in held {
                let p = modelling.inputs[i];
                if (u_lo..=u_hi).contains(&p.voltage_v) && (t_lo..=t_hi).contains(&p.temperature_c)
                {
                    kept.push(i);
                } else {
                    x.push(p);
                    y.push(modelling.targets[i]);
                }
            }
            (x, y, kept)
        })
        .collect()
}
