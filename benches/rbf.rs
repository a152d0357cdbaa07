//! Training and prediction speed of the `newrb` trainer (single thread).
//!
//! Data: a synthetic angular-rate error `Δω(u, T)` shaped like the paper's (about
//! ±20 deg/s, growing with |u| and drifting with T) plus 0.02 deg/s of noise, on
//! random (u, T) in [−1.2, 1.2] V × [−30, 50] °C, fixed seed.

// A benchmark stops at the first broken setup step; that is what `expect` does here.
#![allow(clippy::expect_used)]

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use fogcal::calib::Nominal;
use fogcal::model_file::{CalibrationModel, Provenance, Target};
use fogcal::progress::CancelToken;
use fogcal::rbf::{Input, RbfModel, RbfParams};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Spread of every benchmark fit (scaled inputs).
const SPREAD: f64 = 0.1;

/// MSE goals, (deg/s)², that make about a third of the points neurons at
/// [`SPREAD`]. Found once by bisection on the goal with this data and seed (the
/// `bisect_goal` function below, run with `FOGCAL_BENCH_BISECT=1`): 135 points →
/// 45 neurons, 1,000 → 333, 3,000 → 1,000.
const GOALS: [(usize, f64); 3] = [(135, 1.8791e-1), (1_000, 6.4269e-4), (3_000, 8.1836e-5)];

fn data(n: usize) -> (Vec<Input>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let inputs: Vec<Input> = (0..n)
        .map(|_| Input::new(rng.random_range(-1.2..1.2), rng.random_range(-30.0..50.0)))
        .collect();
    let targets = inputs
        .iter()
        .map(|p| {
            let (u, t) = (p.voltage_v, p.temperature_c);
            let smooth = 20.0 * (u / 1.2).powi(3) * (1.0 + 0.004 * t) + 0.8 * (t / 25.0).sin() * u;
            smooth + rng.random_range(-0.02..0.02)
        })
        .collect();
    (inputs, targets)
}

fn fit(inputs: &[Input], targets: &[f64], goal: f64) -> RbfModel {
    RbfParams::new()
        .spread(SPREAD)
        .goal(goal)
        .check()
        .expect("benchmark settings are valid")
        .fit(inputs, targets, |_| {}, &CancelToken::new())
        .expect("benchmark data are valid")
}

/// Find the goal giving `n/3` neurons (printed; used to set [`GOALS`]).
fn bisect_goal(n: usize) -> f64 {
    let (inputs, targets) = data(n);
    let (mut lo, mut hi) = (1e-8f64, 10.0f64);
    for _ in 0..24 {
        let mid = (lo * hi).sqrt();
        if fit(&inputs, &targets, mid).neurons() > n / 3 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let neurons = fit(&inputs, &targets, hi).neurons();
    println!("n = {n}: goal {hi:.4e} gives {neurons} neurons");
    hi
}

fn bench_fit(c: &mut Criterion) {
    if std::env::var_os("FOGCAL_BENCH_BISECT").is_some() {
        for (n, _) in GOALS {
            bisect_goal(n);
        }
    }
    let mut group = c.benchmark_group("fit");
    group.sample_size(10);
    for (n, goal) in GOALS {
        let (inputs, targets) = data(n);
        let neurons = fit(&inputs, &targets, goal).neurons();
        group.bench_with_input(
            BenchmarkId::new(format!("{neurons}_neurons"), n),
            &n,
            |b, _| b.iter(|| fit(black_box(&inputs), black_box(&targets), goal)),
        );
    }
    group.finish();
}

/// What `fogcal apply` does per row: ω_c, Δω̂ and ω̂ from a model file's model.
fn bench_apply(c: &mut Criterion) {
    let (n, goal) = GOALS[1];
    let (inputs, targets) = data(n);
    let fit = fit(&inputs, &targets, goal);
    let nominal = Nominal::new(8.4e-3, 1.2e-2).expect("a valid nominal calibration");
    let provenance = Provenance::of_fit(Vec::new(), fit.training());
    let model = CalibrationModel::from_fit(Target::Error, &fit, nominal, provenance)
        .expect("a trained network makes a valid model");
    let mut group = c.benchmark_group("apply");
    // One element = one neuron evaluation, so criterion reports neuron-evals/s.
    group.throughput(criterion::Throughput::Elements(
        (inputs.len() * fit.neurons()) as u64,
    ));
    group.bench_function(
        format!("{}_points_x_{}_neurons", inputs.len(), fit.neurons()),
        |b| {
            b.iter(|| {
                inputs
                    .iter()
                    .map(|p| {
                        model
                            .estimate(black_box(p.voltage_v), p.temperature_c)
                            .rate_est_dps
                    })
                    .sum::<f64>()
            })
        },
    );
    group.finish();
}

criterion_group!(benches, bench_fit, bench_apply);
criterion_main!(benches);
