//! The network in single precision, as firmware on a float-only FPU evaluates it.
//!
//! Every constant is rounded to `f32` and every operation is done in `f32`, in the
//! order of the double-precision model and of the `--precision f32` C export:
//! `x = (input − offset)/half_range`, `b² = b·b`, `Σ_j w_j·exp(−(b²·‖x − c_j‖²))` in
//! centre order, then the output bias, and the polynomial trend (if any,
//! [`Trend::predict_f32`]) plus that.

use super::model::RbfModel;
use crate::trend::Trend;

/// Largest deviation of the `f32` evaluation from the `f64` one over the modelling
/// range, deg/s, for a model to count as float32-safe.
pub const F32_SAFE_DPS: f64 = 1e-3;

/// An RBF network of two inputs with every constant in `f32`.
#[derive(Clone, Debug, PartialEq)]
pub struct F32Network {
    offset: [f32; 2],
    half_range: [f32; 2],
    b2: f32,
    output_bias: f32,
    centres: Vec<[f32; 2]>,
    weights: Vec<f32>,
    trend: Option<Trend>,
}

impl F32Network {
    /// The network with scaling `offset`, `half_range` ([u, T]), shared neuron bias
    /// `b`, centres, weights, output bias and polynomial trend, each rounded to `f32`.
    pub fn new(
        offset: [f64; 2],
        half_range: [f64; 2],
        b: f64,
        centres: &[[f64; 2]],
        weights: &[f64],
        output_bias: f64,
        trend: Option<&Trend>,
    ) -> Self {
        let b = b as f32;
        Self {
            offset: [offset[0] as f32, offset[1] as f32],
            half_range: [half_range[0] as f32, half_range[1] as f32],
            b2: b * b,
            output_bias: output_bias as f32,
            centres: centres.iter().map(|c| [c[0] as f32, c[1] as f32]).collect(),
            weights: weights.iter().map(|&w| w as f32).collect(),
            trend: trend.cloned(),
        }
    }

    /// A trained model in single precision.
    pub fn of(model: &RbfModel) -> Self {
        let s = model.scaling();
        Self::new(
            s.offset,
            s.half_range,
            model.b(),
            model.centres(),
            model.weights(),
            model.output_bias(),
            model.trend(),
        )
    }

    /// The output at (u in V, T in °C), target units.
    pub fn output(&self, u_v: f32, t_c: f32) -> f32 {
        let x0 = (u_v - self.offset[0]) / self.half_range[0];
        let x1 = (t_c - self.offset[1]) / self.half_range[1];
        let mut acc = 0.0f32;
        for (c, &w) in self.centres.iter().zip(&self.weights) {
            let d0 = x0 - c[0];
            let d1 = x1 - c[1];
            acc += w * (-(self.b2 * (d0 * d0 + d1 * d1))).exp();
        }
        let network = acc + self.output_bias;
        match &self.trend {
            Some(p) => p.predict_f32(u_v, t_c) + network,
            None => network,
        }
    }
}

/// `n × n` points spanning `[min, max]` of (u, T), each rounded to the nearest `f32`
/// so that both precisions see the same inputs; u varies fastest.
pub fn range_grid(min: [f64; 2], max: [f64; 2], n: usize) -> impl Iterator<Item = (f64, f64)> {
    let at = move |k: usize, i: usize| {
        let v = if n <= 1 {
            min[k]
        } else {
            min[k] + (max[k] - min[k]) * i as f64 / (n - 1) as f64
        };
        f64::from(v as f32)
    };
    (0..n).flat_map(move |j| (0..n).map(move |i| (at(0, i), at(1, j))))
}

/// Largest `|output_f32 − output_f64|` of `model` on an `n × n` grid over its
/// modelling range, target units (NaN counts as `f64::MAX`).
pub fn f32_max_deviation(model: &RbfModel, n: usize) -> f64 {
    let single = F32Network::of(model);
    let s = model.scaling();
    range_grid(s.min, s.max, n).fold(0.0f64, |m, (u, t)| {
        let d = (f64::from(single.output(u as f32, t as f32)) - model.predict(u, t)).abs();
        if d.is_nan() { f64::MAX } else { m.max(d) }
    })
}
