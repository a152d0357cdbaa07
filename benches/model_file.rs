//! Time to load and check a model file (single thread); the estimate throughput of a
//! loaded model is the `apply` group of `benches/rbf.rs`.
//!
//! Model: 333 neurons (as `fit` makes from 1,000 points at a third), centres and
//! weights drawn with a fixed seed over scaled inputs u ∈ [−1.2, 1.2] V,
//! T ∈ [−30, 50] °C.

// A benchmark stops at the first broken setup step; that is what `expect` does here.
#![allow(clippy::expect_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fogcal::calib::Nominal;
use fogcal::fsio::Overwrite;
use fogcal::model_file::{CalibrationModel, InputMode, Inputs, Network, Provenance, Target};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const NEURONS: usize = 333;

fn model() -> CalibrationModel {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let spread = 0.1;
    let network = Network {
        neurons: NEURONS,
        b: (-(0.5f64.ln())).sqrt() / spread,
        spread,
        centres: (0..NEURONS)
            .map(|_| [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)])
            .collect(),
        weights: (0..NEURONS)
            .map(|_| rng.random_range(-20.0..20.0))
            .collect(),
        output_bias: 0.1,
    };
    let inputs = Inputs::new(
        InputMode::Scaled,
        [0.0, 10.0],
        [1.2, 40.0],
        [-1.2, -30.0],
        [1.2, 50.0],
    );
    let nominal = Nominal::new(1.9e-3, 0.05).expect("valid nominal calibration");
    let provenance = Provenance::new(Vec::new(), 1e-4, 1_000, 5e-5);
    CalibrationModel::from_parts(Target::Error, inputs, network, None, nominal, provenance)
        .expect("valid benchmark model")
}

fn bench_load(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("model.json");
    model()
        .save(&path, Overwrite::Refuse)
        .expect("benchmark model saves");
    c.bench_function(&format!("model_file/load_{NEURONS}_neurons"), |b| {
        b.iter(|| CalibrationModel::load(black_box(&path)).expect("model loads"))
    });
}

criterion_group!(benches, bench_load);
criterion_main!(benches);
