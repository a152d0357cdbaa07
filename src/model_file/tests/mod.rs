//! Model file tests: round trips, hand-worked predictions and corrupted files.

mod corrupt;
mod roundtrip;
mod trained;

use super::{CalibrationModel, InputFile, InputMode, Inputs, Network, Provenance, Target};
use crate::calib::Nominal;

/// `b = sqrt(−ln 0.5)/spread`, computed independently of the validator's `sqrt(ln 2)`.
pub(super) fn bias_from_spread(spread: f64) -> f64 {
    (-(0.5f64.ln())).sqrt() / spread
}

/// A small valid model: scaled inputs over u ∈ [−2.5, 2.5] V, T ∈ [−30, 50] °C, three
/// neurons, K0 = 7.5 mV/(deg/s), u0 = 10 mV.
pub(super) fn example_model(target: Target) -> CalibrationModel {
    let inputs = Inputs::new(
        InputMode::Scaled,
        [0.0, 10.0],
        [2.5, 40.0],
        [-2.5, -30.0],
        [2.5, 50.0],
    );
    let spread = 0.8;
    let network = Network {
        neurons: 3,
        b: bias_from_spread(spread),
        spread,
        centres: vec![[-0.5, 0.25], [0.75, -1.0], [0.0, 1.0]],
        weights: vec![1.25, -3.5, 0.0625],
        output_bias: 0.125,
    };
    let nominal = Nominal::new(7.5e-3, 0.01).unwrap();
    let files = vec![InputFile {
        role: "modelling".to_owned(),
        name: "modelling.csv".to_owned(),
        sha256: "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad".to_owned(),
    }];
    let mut provenance = Provenance::new(files, 5e-6, 135, 4e-6);
    provenance.statistics = serde_json::json!({"verification": {"after": {"rms_dps": 0.07}}});
    CalibrationModel::from_parts(target, inputs, network, None, nominal, provenance).unwrap()
}
