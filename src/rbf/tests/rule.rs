//! The training rule on small hand-worked cases, its edge cases, and determinism.

use approx::assert_relative_eq;

use crate::progress::CancelToken;
use crate::rbf::{FitError, Input, InputMode, RbfModel, RbfParams, StopReason};

fn fit(inputs: &[Input], t: &[f64], params: RbfParams) -> RbfModel {
    params
        .check()
        .unwrap()
        .fit(inputs, t, |_| {}, &CancelToken::new())
        .unwrap()
}

fn on_a_line(us: &[f64]) -> Vec<Input> {
    us.iter().map(|&u| Input::new(u, 0.0)).collect()
}

/// Twelve distinct inputs on a 4 × 3 grid in volts and degrees, and a smooth target.
fn grid() -> (Vec<Input>, Vec<f64>) {
    let inputs: Vec<Input> = (0..12)
        .map(|i| Input::new(-1.5 + (i % 4) as f64, -20.0 + 20.0 * (i / 4) as f64))
        .collect();
    let t = inputs
        .iter()
        .map(|p| (p.voltage_v * 1.3).sin() * 10.0 + 0.05 * p.temperature_c)
        .collect();
    (inputs, t)
}

#[test]
fn the_first_pick_is_the_column_with_the_highest_score() {
    // Inputs 0, 1, 3 V with spread 1 V: kernel values 0.5 at 1 V, 0.5⁴ at 2 V, 0.5⁹ at
    // 3 V. With d = [1, 1, 0] columns 0 and 1 have the same gᵀd = 1.5, but column 1
    // also overlaps input 3 (0.0625), so ‖g_1‖² = 1.25390625 > ‖g_0‖² = 1.25 + 2⁻¹⁸:
    // scores 2.25/(2·1.2500038) = 0.90 against 2.25/(2·1.2539) = 0.897; input 0 wins.
    let inputs = on_a_line(&[0.0, 1.0, 3.0]);
    let t = [1.0, 1.0, 0.0];
    let a = [
        [1.0, 0.5, 0.5f64.powi(9)],
        [0.5, 1.0, 0.0625],
        [0.5f64.powi(9), 0.0625, 1.0],
    ];
    let score = |j: usize| {
        let gd: f64 = (0..3).map(|i| a[i][j] * t[i]).sum();
        let gg: f64 = (0..3).map(|i| a[i][j] * a[i][j]).sum();
        gd * gd / (2.0 * gg)
    };
    assert!(score(0) > score(1) && score(1) > score(2));
    let model = fit(
        &inputs,
        &t,
        RbfParams::new()
            .spread(1.0)
            .inputs(InputMode::Raw)
            .max_neurons(1),
    );
    assert_eq!(model.training().centre_indices, vec![0]);
}

#[test]
fn training_stops_at_the_first_mse_strictly_below_the_goal() {
    let (inputs, t) = grid();
    let base = RbfParams::new().spread(0.8);
    let full = fit(&inputs, &t, base.max_neurons(8));
    let h = &full.training().mse_history;
    assert!(
        h[3] < h[2] && h[4] < h[3],
        "MSE falls with each neuron: {h:?}"
    );

    // A goal between the MSE of 2 and of 3 neurons stops at 3.
    let model = fit(&inputs, &t, base.goal(0.5 * (h[2] + h[3])));
    assert_eq!(model.neurons(), 3);
    assert_eq!(model.training().stop, StopReason::Goal);
    assert_eq!(
        model.training().centre_indices[..],
        full.training().centre_indices[..3]
    );

    // A goal equal to the MSE of 3 neurons is not met by it (strict <): 4 neurons.
    let model = fit(&inputs, &t, base.goal(h[3]));
    assert_eq!(model.neurons(), 4);

    // The goal is only checked from the second neuron on.
    let model = fit(&inputs, &t, base.goal(10.0 * h[0]));
    assert_eq!(model.neurons(), 2);
    let model = fit(&inputs, &t, base.goal(10.0 * h[0]).max_neurons(1));
    assert_eq!(model.neurons(), 1);
    assert_eq!(model.training().stop, StopReason::MaxNeurons);
}

#[test]
fn with_goal_zero_and_one_neuron_per_sample_it_interpolates_distinct_points() {
    let (inputs, t) = grid();
    let model = fit(&inputs, &t, RbfParams::new().spread(0.6).goal(0.0));
    assert_eq!(model.neurons(), inputs.len());
    assert!(
        model.training().min_norm,
        "Q neurons + bias is Q + 1 unknowns for Q equations"
    );
    for (p, &ti) in inputs.iter().zip(&t) {
        assert!(
            (model.predict_input(*p) - ti).abs() < 1e-8,
            "{} vs {ti}",
            model.predict_input(*p)
        );
    }
}

#[test]
fn an_all_zero_target_gives_nan_scores_that_count_as_zero() {
    // dᵀd = 0 makes every score 0/0: each pick is the lowest remaining index.
    let inputs = on_a_line(&[0.0, 0.3, 0.9, 2.0, 2.2]);
    let model = fit(&inputs, &[0.0; 5], RbfParams::new().max_neurons(3));
    assert_eq!(model.training().centre_indices, vec![0, 1, 2]);
    assert!(model.weights().iter().all(|&w| w == 0.0));
    assert_eq!(model.predict(1.0, 0.0), 0.0);
}

#[test]
fn a_duplicated_input_is_dependent_and_chosen_only_when_nothing_else_scores() {
    let inputs = on_a_line(&[0.0, 1.0, 1.0, 2.5]);
    let t = [0.5, 2.0, 2.0, -1.0];
    let model = fit(
        &inputs,
        &t,
        RbfParams::new().spread(1.0).inputs(InputMode::Raw),
    );
    let picked = &model.training().centre_indices;
    assert_eq!(picked.len(), 4);
    // One of the twins goes first; the other has no remaining norm, so it comes last.
    assert!(picked[0] == 1 && picked[3] == 2, "{picked:?}");
    assert!(model.training().min_norm);
    assert!(model.weights().iter().all(|w| w.is_finite()));
    // Minimum norm splits the twins' weight evenly.
    assert_relative_eq!(model.weights()[0], model.weights()[3], max_relative = 1e-9);
    for (p, &ti) in inputs.iter().zip(&t) {
        assert!((model.predict_input(*p) - ti).abs() < 1e-8);
    }
}

#[test]
fn two_fits_of_the_same_data_are_bitwise_equal() {
    let (inputs, t) = grid();
    let params = RbfParams::new().spread(0.7).goal(1e-3);
    let (a, b) = (fit(&inputs, &t, params), fit(&inputs, &t, params));
    let bits = |m: &RbfModel| -> Vec<u64> {
        m.weights()
            .iter()
            .chain([m.output_bias()].iter())
            .chain(&m.training().mse_history)
            .map(|w| w.to_bits())
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a, b);
}

#[test]
fn reports_progress_after_every_neuron_and_honours_cancellation() {
    let (inputs, t) = grid();
    let params = RbfParams::new().spread(0.7).max_neurons(6).check().unwrap();
    let mut seen = Vec::new();
    let model = params
        .fit(
            &inputs,
            &t,
            |p| seen.push((p.neurons, p.mse)),
            &CancelToken::new(),
        )
        .unwrap();
    let expected: Vec<(usize, f64)> = model
        .training()
        .mse_history
        .iter()
        .enumerate()
        .skip(1)
        .map(|(k, &m)| (k, m))
        .collect();
    assert_eq!(seen, expected);

    let cancel = CancelToken::new();
    let err = params
        .fit(
            &inputs,
            &t,
            |p| {
                if p.neurons == 3 {
                    cancel.cancel()
                }
            },
            &cancel,
        )
        .unwrap_err();
    assert_eq!(err, FitError::Cancelled { neurons: 3 });
}

#[test]
fn rejects_mismatched_lengths_no_samples_and_non_finite_values() {
    let params = RbfParams::new().check().unwrap();
    let none = CancelToken::new();
    let inputs = on_a_line(&[0.0, 1.0]);
    assert_eq!(
        params.fit(&inputs, &[1.0], |_| {}, &none).unwrap_err(),
        FitError::LengthMismatch {
            inputs: 2,
            targets: 1
        }
    );
    assert_eq!(
        params.fit(&[], &[], |_| {}, &none).unwrap_err(),
        FitError::NoSamples
    );
    let err = params
        .fit(&inputs, &[1.0, f64::NAN], |_| {}, &none)
        .unwrap_err();
    assert!(
        matches!(
            err,
            FitError::NonFinite {
                index: 1,
                field: "target",
                ..
            }
        ),
        "{err}"
    );
    let bad = [Input::new(0.0, f64::INFINITY)];
    let err = params.fit(&bad, &[1.0], |_| {}, &none).unwrap_err();
    assert!(err.to_string().contains("temperature_c"), "{err}");
}

#[test]
fn a_single_sample_gives_the_minimum_norm_split_between_weight_and_bias() {
    // One equation w + b2 = 4: the least-norm solution is w = b2 = 2.
    let model = fit(&[Input::new(0.3, 25.0)], &[4.0], RbfParams::new());
    assert_eq!(model.neurons(), 1);
    assert_relative_eq!(model.weights()[0], 2.0, max_relative = 1e-12);
    assert_relative_eq!(model.output_bias(), 2.0, max_relative = 1e-12);
}

#[test]
fn the_recorded_training_mse_is_exactly_that_of_the_models_predictions() {
    let (inputs, t) = grid();
    let model = fit(&inputs, &t, RbfParams::new().spread(0.5).goal(1e-2));
    let sq: f64 = inputs
        .iter()
        .zip(&t)
        .map(|(p, ti)| (ti - model.predict_input(*p)).powi(2))
        .sum();
    assert_eq!(model.training().train_mse, sq / t.len() as f64);
    let last = *model.training().mse_history.last().unwrap();
    assert_relative_eq!(model.training().train_mse, last, max_relative = 1e-9);
}

#[test]
fn one_selection_for_several_goals_gives_each_goals_own_fit_bitwise() {
    let (inputs, t) = grid();
    let params = RbfParams::new().spread(0.6).check().unwrap();
    let goals = [1e-1, 1e-6, 5.0, 0.0, 1e-3];
    let path = params
        .fit_goals(&goals, &inputs, &t, |_| {}, &CancelToken::new())
        .unwrap();
    for (model, &goal) in path.iter().zip(&goals) {
        let alone = fit(&inputs, &t, RbfParams::new().spread(0.6).goal(goal));
        assert_eq!(model, &alone, "goal {goal}");
    }
    assert!(
        params
            .fit_goals(&[-1.0], &inputs, &t, |_| {}, &CancelToken::new())
            .is_err()
    );
}
