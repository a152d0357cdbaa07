//! The incremental trainer against the dense reference on random small problems.

use proptest::prelude::*;

use super::jittered_grid;
use super::reference::{reference_newrb, reference_rols};
use crate::progress::CancelToken;
use crate::rbf::kernel::bias_from_spread;
use crate::rbf::train::{newrb, rols};
use crate::rbf::{Input, InputMode, RbfParams, StopReason};

/// A jittered `nx × ny` grid of unit spacing (so no two inputs nearly coincide) and a
/// target mixing a smooth surface with random values.
fn problem() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<f64>)> {
    (2usize..6, 2usize..6).prop_flat_map(|(nx, ny)| {
        let n = nx * ny;
        (
            proptest::collection::vec((-0.25f64..0.25, -0.25f64..0.25), n),
            proptest::collection::vec(-1.0f64..1.0, n),
            -3.0f64..3.0,
        )
            .prop_map(move |(jitter, noise, slope)| {
                let x = jittered_grid(nx, &jitter);
                let t = x
                    .iter()
                    .zip(&noise)
                    .map(|(p, e)| (0.9 * p[0]).sin() * 4.0 + slope * p[1] + e)
                    .collect();
                (x, t)
            })
    })
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn picks_the_same_centres_and_weights_as_a_literal_dense_newrb(
        (x, t) in problem(),
        spread in 0.3f64..1.2,
        goal_frac in -6.0f64..-0.3,
        mn_frac in 0.0f64..1.0,
    ) {
        let q = x.len();
        let mn = 1 + ((q - 1) as f64 * mn_frac).round() as usize;
        let mean = t.iter().sum::<f64>() / q as f64;
        let mse0 = t.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / q as f64;
        let goal = mse0 * 10f64.powf(goal_frac);
        let reference = reference_newrb(&x, &t, goal, spread, mn);
        let run = newrb(&x, &t, bias_from_spread(spread), goal, mn, &mut |_| {}, &CancelToken::new())
            .unwrap();
        prop_assert_eq!(&run.picked, &reference.picked);
        prop_assert_eq!(run.mse_history.len(), reference.mse_history.len());
        for (a, r) in run.mse_history.iter().zip(&reference.mse_history) {
            prop_assert!((a - r).abs() <= 1e-9 * mse0, "MSE {} vs reference {}", a, r);
        }
        let scale = max_abs(&reference.weights).max(reference.bias.abs());
        for (a, r) in run.weights.iter().zip(&reference.weights) {
            prop_assert!((a - r).abs() <= 1e-9 * scale, "weight {} vs reference {}", a, r);
        }
        prop_assert!((run.bias - reference.bias).abs() <= 1e-9 * scale);
    }

    #[test]
    fn a_scaled_fit_predicts_like_the_reference_on_scaled_inputs(
        (x, t) in problem(),
        spread in 0.05f64..0.4,
        goal_frac in -6.0f64..-0.3,
    ) {
        // Stretch the grid into volt-and-degree units; scaling maps it back to [−1, 1].
        let inputs: Vec<Input> = x.iter().map(|p| Input::new(0.4 * p[0] - 1.0, 10.0 * p[1] - 30.0)).collect();
        let q = x.len();
        let mean = t.iter().sum::<f64>() / q as f64;
        let mse0 = t.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / q as f64;
        let goal = mse0 * 10f64.powf(goal_frac);
        let model = RbfParams::new().spread(spread).goal(goal).inputs(InputMode::Scaled).check().unwrap()
            .fit(&inputs, &t, |_| {}, &CancelToken::new()).unwrap();
        let scaled: Vec<[f64; 2]> = inputs.iter().map(|&p| model.scaling().apply(p)).collect();
        let reference = reference_newrb(&scaled, &t, goal, spread, q);
        prop_assert_eq!(&model.training().centre_indices, &reference.picked);
        let b = bias_from_spread(spread);
        for (p, s) in inputs.iter().zip(&scaled) {
            let r: f64 = reference.picked.iter().zip(&reference.weights)
                .map(|(&j, w)| {
                    let d2 = (s[0] - scaled[j][0]).powi(2) + (s[1] - scaled[j][1]).powi(2);
                    w * (-(b * d2.sqrt()).powi(2)).exp()
                })
                .sum::<f64>() + reference.bias;
            prop_assert!((model.predict_input(*p) - r).abs() <= 1e-9 * max_abs(&t));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    #[test]
    fn with_one_neuron_per_sample_both_give_the_same_minimum_norm_weights(
        (x, t) in problem(),
        spread in 0.3f64..1.0,
    ) {
        let q = x.len();
        let reference = reference_newrb(&x, &t, 0.0, spread, q);
        let run = newrb(&x, &t, bias_from_spread(spread), 0.0, q, &mut |_| {}, &CancelToken::new())
            .unwrap();
        prop_assert!(run.min_norm);
        prop_assert_eq!(&run.picked, &reference.picked);
        let scale = max_abs(&reference.weights).max(reference.bias.abs());
        for (a, r) in run.weights.iter().chain([run.bias].iter()).zip(reference.weights.iter().chain([reference.bias].iter())) {
            prop_assert!((a - r).abs() <= 1e-9 * scale, "{} vs reference {}", a, r);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn regularised_selection_picks_and_weighs_like_a_literal_dense_rols(
        (x, t) in problem(),
        spread in 0.3f64..1.2,
        goal_frac in -6.0f64..-0.3,
        mn_frac in 0.0f64..1.0,
        log_lambda in -6.0f64..0.0,
    ) {
        let q = x.len();
        let mn = 1 + ((q - 2) as f64 * mn_frac).round() as usize;
        let mean = t.iter().sum::<f64>() / q as f64;
        let mse0 = t.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / q as f64;
        let goal = mse0 * 10f64.powf(goal_frac);
        let lambda = 10f64.powf(log_lambda);
        let reference = reference_rols(&x, &t, goal, spread, mn, lambda);
        let run = rols(&x, &t, bias_from_spread(spread), lambda, goal, mn, &mut |_| {}, &CancelToken::new())
            .unwrap();
        prop_assert_eq!(&run.picked, &reference.picked);
        prop_assert_eq!(run.mse_history.len(), reference.mse_history.len());
        for (a, r) in run.mse_history.iter().zip(&reference.mse_history) {
            prop_assert!((a - r).abs() <= 1e-9 * mse0, "MSE {} vs reference {}", a, r);
        }
        let scale = max_abs(&reference.weights).max(reference.bias.abs());
        for (a, r) in run.weights.iter().zip(&reference.weights) {
            prop_assert!((a - r).abs() <= 1e-8 * scale, "weight {} vs reference {}", a, r);
        }
        prop_assert!((run.bias - reference.bias).abs() <= 1e-8 * scale);
        // The stop reason agrees with the network's own MSE.
        prop_assert_eq!(run.stop == StopReason::Goal, run.train_mse < goal && run.picked.len() >= 2);
    }
}
