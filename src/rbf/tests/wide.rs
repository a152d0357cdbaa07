//! The rule at wide spreads, where the kernel matrix is badly conditioned and most
//! candidates soon lie nearly in the span of the chosen ones.
//!
//! The oracle here recomputes every step from scratch: a Householder QR of the chosen
//! kernel columns (nalgebra), every remaining column projected out twice, its score
//! from that projection, and the least-squares MSE with bias from a QR of
//! `[chosen columns, 1]`. None of it shares code with the incremental trainer.

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

use super::jittered_grid;
use crate::progress::CancelToken;
use crate::rbf::kernel::{bias_from_spread, kernel_matrix};
use crate::rbf::train::newrb;
use crate::rbf::{Input, RbfParams, StopReason};

/// An orthonormal basis of the columns of `m` (Householder QR, thin `Q`).
fn orthonormal_basis(m: &DMatrix<f64>) -> DMatrix<f64> {
    m.clone().qr().q()
}

/// `g` with its components along the orthonormal columns of `q` removed, twice.
fn project_out(q: &DMatrix<f64>, g: &DVector<f64>) -> DVector<f64> {
    let once = g - q * (q.transpose() * g);
    &once - q * (q.transpose() * &once)
}

/// Least-squares MSE of `t` on the columns of `m` plus a bias column.
fn lstsq_mse(m: &DMatrix<f64>, t: &DVector<f64>) -> f64 {
    let q = m.nrows();
    let with_bias = m.clone().insert_column(m.ncols(), 1.0);
    let basis = orthonormal_basis(&with_bias);
    project_out(&basis, t).norm_squared() / q as f64
}

/// Kernel column `j` of `a` (row-major `Q×Q`).
fn column(a: &[f64], q: usize, j: usize) -> DVector<f64> {
    DVector::from_column_slice(&a[j * q..(j + 1) * q])
}

/// A jittered `nx × ny` grid of unit spacing and a smooth target with some noise.
fn problem() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    (3usize..8, 3usize..7).prop_flat_map(|(nx, ny)| {
        let n = nx * ny;
        (
            proptest::collection::vec((-0.2f64..0.2, -0.2f64..0.2), n),
            proptest::collection::vec(-0.05f64..0.05, n),
        )
            .prop_map(move |(jitter, noise)| {
                let x = jittered_grid(nx, &jitter);
                let t = x
                    .iter()
                    .zip(&noise)
                    .map(|(p, e)| (0.6 * p[0]).powi(3) + (0.4 * p[1]).sin() + e)
                    .collect();
                (x, t)
            })
    })
}

/// Relative remaining norm below which the oracle's own projection is too uncertain
/// to rank candidates by (its rounding error is about 1e-16 of the column).
const WELL_DETERMINED: f64 = 1e-9;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Every pick has the best score the oracle finds among the well-determined
    /// candidates, and every MSE of the history is the oracle's least-squares MSE.
    #[test]
    fn every_pick_maximises_the_freshly_computed_score_at_wide_spreads(
        (x, t) in problem(),
        spread in 1.5f64..12.0,
    ) {
        let q = x.len();
        let b = bias_from_spread(spread);
        let run = newrb(&x, &t, b, 0.0, q, &mut |_| {}, &CancelToken::new()).unwrap();
        let a = kernel_matrix(&x, b);
        let d = DVector::from_column_slice(&t);
        let dd = d.norm_squared();
        let mse0 = run.mse_history[0];
        for k in 0..q {
            let chosen = &run.picked[..k];
            let g_chosen = (k > 0).then(|| {
                DMatrix::from_columns(&chosen.iter().map(|&j| column(&a, q, j)).collect::<Vec<_>>())
            });
            let basis = g_chosen.as_ref().map(orthonormal_basis);
            let remaining = |j: usize| {
                let g = column(&a, q, j);
                let g1 = match &basis {
                    Some(qb) => project_out(qb, &g),
                    None => g.clone(),
                };
                let rel = g1.norm() / g.norm();
                let score = g1.dot(&d).powi(2) / (dd * g1.norm_squared());
                (rel, score)
            };
            let pick = run.picked[k];
            let (pick_rel, pick_score) = remaining(pick);
            if pick_rel < WELL_DETERMINED {
                // From here on every direction is at rounding level for the oracle too.
                break;
            }
            let best = (0..q)
                .filter(|j| !chosen.contains(j))
                .map(remaining)
                .filter(|&(rel, _)| rel >= WELL_DETERMINED)
                .map(|(_, s)| s)
                .fold(0.0, f64::max);
            prop_assert!(
                pick_score >= best * (1.0 - 1e-5),
                "neuron {}: picked {} with score {} but the best is {}",
                k + 1, pick, pick_score, best
            );
            if let Some(g_chosen) = &g_chosen {
                let mse = lstsq_mse(g_chosen, &d);
                prop_assert!(
                    (run.mse_history[k] - mse).abs() <= 1e-8 * mse0,
                    "MSE with {} neurons: {} against the oracle's {}", k, run.mse_history[k], mse
                );
            }
        }
    }
}

/// A session like the paper's: 15 rates × 9 temperatures, an error that grows with
/// the cube of the rate and drifts with temperature, at the wide spread that
/// cross-validation prefers for it. The MSE keeps falling as neurons are added until
/// it is below the goal, long before every sample is a neuron.
#[test]
fn a_wide_spread_reaches_a_small_goal_with_a_few_neurons() {
    let mut inputs = Vec::new();
    let mut t = Vec::new();
    for ti in 0..9 {
        let temp = -30.0 + 10.0 * ti as f64;
        for ri in 0..15 {
            let rate = -300.0 + 600.0 * ri as f64 / 14.0;
            let u = 8.4e-3 * rate + 1e-5 * temp;
            inputs.push(Input::new(u, temp));
            let x = rate / 300.0;
            t.push(20.0 * x.powi(3) * (1.0 + 0.003 * temp) + 0.5 * (temp / 20.0).sin());
        }
    }
    let goal = 1e-3;
    let model = RbfParams::new()
        .spread(3.0)
        .goal(goal)
        .check()
        .unwrap()
        .fit(&inputs, &t, |_| {}, &CancelToken::new())
        .unwrap();
    let training = model.training();
    assert_eq!(training.stop, StopReason::Goal);
    assert!(!training.min_norm);
    assert!(
        training.centre_indices.len() < 45,
        "{} neurons",
        training.centre_indices.len()
    );
    assert!(training.train_mse < goal);
    for (k, pair) in training.mse_history.windows(2).enumerate() {
        assert!(
            pair[1] < pair[0],
            "the MSE did not fall from {} to {} neurons: {:?}",
            k,
            k + 1,
            pair
        );
    }
}
