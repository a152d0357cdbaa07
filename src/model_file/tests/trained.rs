//! A network trained by `newrb` survives the model file bit for bit.

use crate::calib::Nominal;
use crate::fsio::Overwrite;
use crate::model_file::{CalibrationModel, InputFile, InputMode, Provenance, Target};
use crate::progress::CancelToken;
use crate::rbf::{Input, RbfModel, RbfParams};

/// 45 points over u ∈ [−2, 2] V, T ∈ [−20, 40] °C with Δω = 0.5·u³ + 0.01·u·T deg/s.
fn train(mode: InputMode) -> RbfModel {
    let mut inputs = Vec::new();
    for i in 0..9 {
        for k in 0..5 {
            inputs.push(Input::new(
                -2.0 + 0.5 * f64::from(i),
                -20.0 + 15.0 * f64::from(k),
            ));
        }
    }
    let targets: Vec<f64> = inputs
        .iter()
        .map(|p| 0.5 * p.voltage_v.powi(3) + 0.01 * p.voltage_v * p.temperature_c)
        .collect();
    let spread = match mode {
        InputMode::Scaled => 0.6,
        InputMode::Raw => 20.0,
    };
    RbfParams::new()
        .spread(spread)
        .goal(1e-4)
        .inputs(mode)
        .check()
        .unwrap()
        .fit(&inputs, &targets, |_| {}, &CancelToken::new())
        .unwrap()
}

#[test]
fn a_trained_network_saved_and_loaded_predicts_what_the_trainer_predicts() {
    let dir = tempfile::tempdir().unwrap();
    let source = dir.path().join("modelling.csv");
    std::fs::write(&source, "made by a test\n").unwrap();
    for mode in [InputMode::Scaled, InputMode::Raw] {
        let fit = train(mode);
        assert!(fit.neurons() >= 2, "training should need several neurons");
        let files = vec![InputFile::hash("modelling", &source).unwrap()];
        let provenance = Provenance::of_fit(files, fit.training());
        let nominal = Nominal::new(7.5e-3, 0.01).unwrap();
        let model = CalibrationModel::from_fit(Target::Error, &fit, nominal, provenance).unwrap();
        let path = dir.path().join(format!("model-{}.json", mode.as_str()));
        model.save(&path, Overwrite::Refuse).unwrap();
        let back = CalibrationModel::load(&path).unwrap();

        assert_eq!(back.network().neurons, fit.neurons());
        assert_eq!(back.provenance().samples, 45);
        assert_eq!(back.provenance().train_mse, fit.training().train_mse);
        // Inside, on the edge of and outside the modelling range.
        for i in 0..=12 {
            for k in 0..=8 {
                let u = -2.4 + 0.4 * f64::from(i);
                let t = -26.0 + 9.0 * f64::from(k);
                let y = fit.predict(u, t);
                assert_eq!(
                    back.delta_omega_est_dps(u, t).to_bits(),
                    y.to_bits(),
                    "u {u} T {t}"
                );
                let rate = nominal.omega_c_dps(u) + y;
                assert_eq!(back.rate_est_dps(u, t).to_bits(), rate.to_bits());
                let outside = fit.scaling().is_extrapolation(Input::new(u, t));
                assert_eq!(back.is_extrapolation(u, t), outside);
            }
        }
    }
}
