//! Save → load gives the same model and bit-identical predictions; predictions agree
//! with hand-worked values.

use approx::assert_relative_eq;
use proptest::prelude::*;

use super::{bias_from_spread, example_model};
use crate::calib::Nominal;
use crate::fsio::Overwrite;
use crate::model_file::{
    CalibrationModel, InputMode, Inputs, ModelError, Network, Provenance, Target,
};

/// Any finite `f64`, every bit pattern class (normal, subnormal, ±0) included.
fn finite() -> impl Strategy<Value = f64> {
    prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO
}

prop_compose! {
    fn small_model()(
        target in prop_oneof![Just(Target::Error), Just(Target::Rate)],
        scaled in any::<bool>(),
        offset in prop::array::uniform2(-100.0..100.0f64),
        half_range in prop::array::uniform2(1e-3..100.0f64),
        lo in prop::array::uniform2(-100.0..0.0f64),
        width in prop::array::uniform2(0.0..200.0f64),
        spread in 1e-3..1e3f64,
        neurons in prop::collection::vec((prop::array::uniform2(-3.0..3.0f64), finite()), 1..12),
        output_bias in finite(),
        k0 in prop_oneof![1e-4..1e-1f64, -1e-1..-1e-4f64],
        u0 in -1.0..1.0f64,
        trend in prop::option::of((0usize..5, -50.0..50.0f64)),
    ) -> CalibrationModel {
        let (mode, offset, half_range) = if scaled {
            (InputMode::Scaled, offset, half_range)
        } else {
            (InputMode::Raw, [0.0; 2], [1.0; 2])
        };
        let max = [lo[0] + width[0], lo[1] + width[1]];
        let inputs = Inputs::new(mode, offset, half_range, lo, max);
        let network = Network {
            neurons: neurons.len(),
            b: bias_from_spread(spread),
            spread,
            centres: neurons.iter().map(|n| n.0).collect(),
            weights: neurons.iter().map(|n| n.1).collect(),
            output_bias,
        };
        let provenance = Provenance::new(Vec::new(), 1e-6, neurons.len(), 0.5e-6);
        let nominal = Nominal::new(k0, u0).unwrap();
        // A trend of the given degree, fitted to a curved surface over the range.
        let trend = trend.map(|(degree, scale)| {
            let xy: Vec<[f64; 2]> = (0..49)
                .map(|i| {
                    let f = |k: usize, j: usize| lo[k] + width[k] * j as f64 / 6.0;
                    [f(0, i % 7), f(1, i / 7)]
                })
                .collect();
            let y: Vec<f64> = xy.iter().map(|p| scale * (0.1 * p[0]).sin() + 1e-3 * p[1] * p[1]).collect();
            crate::trend::Trend::Polynomial(crate::poly::PolyParams::new(degree).fit(&xy, &y).unwrap())
        });
        CalibrationModel::from_parts(target, inputs, network, trend, nominal, provenance).unwrap()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_saved_and_reloaded_model_predicts_bit_for_bit_what_it_did(
        model in small_model(),
        points in prop::collection::vec((-150.0..150.0f64, -150.0..150.0f64), 1..20),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("model.json");
        model.save(&path, Overwrite::Refuse).unwrap();
        let back = CalibrationModel::load(&path).unwrap();
        prop_assert_eq!(&back, &model);
        let bits = |m: &CalibrationModel| {
            m.network.weights.iter().chain([&m.network.b, &m.network.output_bias])
                .map(|x| x.to_bits()).collect::<Vec<_>>()
        };
        prop_assert_eq!(bits(&back), bits(&model));
        for (u, t) in points {
            prop_assert_eq!(back.rate_est_dps(u, t).to_bits(), model.rate_est_dps(u, t).to_bits());
            prop_assert_eq!(
                back.delta_omega_est_dps(u, t).to_bits(),
                model.delta_omega_est_dps(u, t).to_bits()
            );
            prop_assert_eq!(back.is_extrapolation(u, t), model.is_extrapolation(u, t));
            let e = back.estimate(u, t);
            prop_assert_eq!(e.omega_c_dps.to_bits(), model.omega_c_dps(u).to_bits());
            prop_assert_eq!(e.rate_est_dps.to_bits(), model.rate_est_dps(u, t).to_bits());
            prop_assert_eq!(
                e.delta_omega_est_dps.to_bits(),
                model.delta_omega_est_dps(u, t).to_bits()
            );
        }
    }
}

/// One neuron at the origin of raw inputs, w = 2, b2 = 0.5, spread 1; K0 = 0.01 V per
/// deg/s, u0 = 0.
fn one_neuron(target: Target) -> CalibrationModel {
    let inputs = Inputs::new(
        InputMode::Raw,
        [0.0; 2],
        [1.0; 2],
        [-2.0, -10.0],
        [2.0, 10.0],
    );
    let network = Network {
        neurons: 1,
        b: bias_from_spread(1.0),
        spread: 1.0,
        centres: vec![[0.0, 0.0]],
        weights: vec![2.0],
        output_bias: 0.5,
    };
    let nominal = Nominal::new(0.01, 0.0).unwrap();
    let provenance = Provenance::new(Vec::new(), 0.0, 1, 0.0);
    CalibrationModel::from_parts(target, inputs, network, None, nominal, provenance).unwrap()
}

#[test]
fn a_neuron_one_spread_away_contributes_half_its_weight() {
    // At (u, T) = (1 V, 0 °C) the distance to the centre is 1 = spread: output
    // 2·0.5 + 0.5 = 1.5 deg/s; ω_c = 1/0.01 = 100 deg/s.
    let error = one_neuron(Target::Error);
    assert_relative_eq!(error.omega_c_dps(1.0), 100.0, max_relative = 1e-15);
    assert_relative_eq!(
        error.delta_omega_est_dps(1.0, 0.0),
        1.5,
        max_relative = 1e-15
    );
    assert_relative_eq!(error.rate_est_dps(1.0, 0.0), 101.5, max_relative = 1e-15);
    // At the centre the neuron outputs 1: 2 + 0.5.
    assert_relative_eq!(
        error.delta_omega_est_dps(0.0, 0.0),
        2.5,
        max_relative = 1e-15
    );

    let rate = one_neuron(Target::Rate);
    assert_relative_eq!(rate.rate_est_dps(1.0, 0.0), 1.5, max_relative = 1e-15);
    assert_relative_eq!(
        rate.delta_omega_est_dps(1.0, 0.0),
        1.5 - 100.0,
        max_relative = 1e-15
    );
}

#[test]
fn scaled_inputs_are_centred_and_divided_before_the_network() {
    // Centre 2 (x = [0.75, -1]) sits at u = 0.75·2.5 = 1.875 V, T = 10 − 40 = −30 °C.
    let m = example_model(Target::Error);
    let n = m.network();
    let b2 = n.b * n.b;
    let x = [0.75, -1.0];
    let mut expected = n.output_bias;
    for (c, w) in n.centres.iter().zip(&n.weights) {
        let d2 = (x[0] - c[0]).powi(2) + (x[1] - c[1]).powi(2);
        expected += w * (-b2 * d2).exp();
    }
    assert_relative_eq!(
        m.delta_omega_est_dps(1.875, -30.0),
        expected,
        max_relative = 1e-14
    );
}

#[test]
fn flags_points_outside_the_modelling_range_of_u_or_t() {
    let m = example_model(Target::Error);
    assert!(!m.is_extrapolation(0.0, 20.0));
    assert!(!m.is_extrapolation(2.5, -30.0), "the range is closed");
    assert!(m.is_extrapolation(2.6, 20.0));
    assert!(m.is_extrapolation(0.0, 50.1));
    assert!(m.is_extrapolation(f64::NAN, 20.0));
}

#[test]
fn building_a_model_with_a_nan_weight_names_the_weight() {
    let m = example_model(Target::Error);
    let mut network = m.network().clone();
    network.weights[2] = f64::NAN;
    let err = CalibrationModel::from_parts(
        m.target(),
        m.inputs().clone(),
        network,
        None,
        *m.nominal(),
        m.provenance().clone(),
    )
    .unwrap_err();
    assert!(
        matches!(&err, ModelError::NonFinite { field, .. } if field == "network.weights[2]"),
        "{err}"
    );
}

#[test]
fn saving_refuses_to_replace_an_existing_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("model.json");
    std::fs::write(&path, "keep me").unwrap();
    let m = example_model(Target::Error);
    let err = m.save(&path, Overwrite::Refuse).unwrap_err();
    assert!(err.to_string().contains("--force"), "{err}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "keep me");
    m.save(&path, Overwrite::Allow).unwrap();
    assert_eq!(CalibrationModel::load(&path).unwrap(), m);
}
