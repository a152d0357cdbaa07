use sha2::{Digest, Sha256};

use super::example_model;
use crate::model_file::{CalibrationModel, Target, model_id, model_id_hex};

/// The id transcribed from the order the module documents, for the example model
/// (error target, scaled inputs, no trend).
fn documented_id(m: &CalibrationModel) -> [u8; 8] {
    let mut bytes: Vec<u8> = vec![0, 1];
    let n = m.network();
    let mut numbers = vec![
        0.0, 2.5, -2.5, 2.5, // u: offset, half_range, min, max
        10.0, 40.0, -30.0, 50.0, // T
        7.5e-3, 0.01, // K0, u0
    ];
    for x in numbers.drain(..) {
        bytes.extend(f64::to_le_bytes(x));
    }
    bytes.extend(3u64.to_le_bytes());
    bytes.extend(n.b.to_le_bytes());
    for x in [-0.5, 0.25, 0.75, -1.0, 0.0, 1.0, 1.25, -3.5, 0.0625, 0.125] {
        bytes.extend(f64::to_le_bytes(x));
    }
    bytes.push(0);
    let d = Sha256::digest(&bytes);
    d[..8].try_into().unwrap()
}

#[test]
fn the_model_id_hashes_the_evaluators_numbers_in_the_documented_order() {
    let m = example_model(Target::Error);
    assert_eq!(model_id(&m), documented_id(&m));
    assert_eq!(model_id_hex(&m).len(), 16);
}

#[test]
fn the_model_id_ignores_provenance_and_changes_with_any_weight_or_the_target() {
    let m = example_model(Target::Error);
    let mut p = m.provenance().clone();
    p.created = "2030-01-01T00:00:00Z".into();
    let other_record = CalibrationModel::from_parts(
        m.target(),
        m.inputs().clone(),
        m.network().clone(),
        None,
        *m.nominal(),
        p,
    )
    .unwrap();
    assert_eq!(model_id(&other_record), model_id(&m));
    let mut net = m.network().clone();
    net.weights[1] = f64::from_bits(net.weights[1].to_bits() + 1);
    let nudged = CalibrationModel::from_parts(
        m.target(),
        m.inputs().clone(),
        net,
        None,
        *m.nominal(),
        m.provenance().clone(),
    )
    .unwrap();
    assert_ne!(model_id(&nudged), model_id(&m));
    assert_ne!(model_id(&example_model(Target::Rate)), model_id(&m));
}
