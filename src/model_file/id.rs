//! The model id: the first 8 bytes of the SHA-256 of every number the evaluator uses,
//! so that two model files with the same id compensate every reading identically,
//! and any change to the evaluation gives another id. A certificate cites it.
//!
//! The bytes hashed, in this order, each number as its IEEE 754 binary64 bits in
//! little-endian order and each count as a little-endian u64:
//! 1. the target (`0` error, `1` rate) and the input mode (`0` raw, `1` scaled), one
//!    byte each;
//! 2. for u then T: offset, half_range, min, max;
//! 3. the nominal K0 then u0;
//! 4. the network's neuron count, b, each centre (x then y) in order, each weight in
//!    order, the output bias;
//! 5. the trend: `0` for none, or `1`, its degree, its u range, its T range, its
//!    coefficient count and every coefficient in order.

use sha2::{Digest, Sha256};

use super::{CalibrationModel, Target};
use crate::rbf::InputMode;

/// The model id of `model` (see the module docs).
pub fn model_id(model: &CalibrationModel) -> [u8; 8] {
    let mut h = Sha256::new();
    let num = |h: &mut Sha256, x: f64| h.update(x.to_le_bytes());
    h.update([
        match model.target() {
            Target::Error => 0,
            Target::Rate => 1,
        },
        match model.inputs().mode {
            InputMode::Raw => 0,
            InputMode::Scaled => 1,
        },
    ]);
    for v in &model.inputs().variables {
        for x in [v.offset, v.half_range, v.min, v.max] {
            num(&mut h, x);
        }
    }
    num(&mut h, model.nominal().k0_v_per_dps);
    num(&mut h, model.nominal().u0_v);
    let n = model.network();
    h.update((n.neurons as u64).to_le_bytes());
    num(&mut h, n.b);
    for c in &n.centres {
        num(&mut h, c[0]);
        num(&mut h, c[1]);
    }
    for &w in &n.weights {
        num(&mut h, w);
    }
    num(&mut h, n.output_bias);
    match model.trend() {
        None => h.update([0]),
        Some(p) => {
            h.update([1]);
            h.update((p.degree() as u64).to_le_bytes());
            for x in p.u_range_v().into_iter().chain(p.t_range_c()) {
                num(&mut h, x);
            }
            h.update((p.coefficients().len() as u64).to_le_bytes());
            for &c in p.coefficients() {
                num(&mut h, c);
            }
        }
    }
    let digest = h.finalize();
    let mut id = [0u8; 8];
    id.copy_from_slice(&digest[..8]);
    id
}

/// The model id as 16 lowercase hexadecimal digits.
pub fn model_id_hex(model: &CalibrationModel) -> String {
    model_id(model).iter().map(|b| format!("{b:02x}")).collect()
}
