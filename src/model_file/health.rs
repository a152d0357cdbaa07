//! Numerical health of a model: how large its weights are, how much its output
//! relies on cancellation, and how far single-precision evaluation strays from the
//! double-precision model over the modelling range.
//!
//! Firmware on Cortex-M4F class processors has hardware `float` only; `double` is
//! emulated in software. A network whose neurons' contributions are huge and cancel
//! each other (weights of 1e9 summing to a correction of 0.1 deg/s) loses everything
//! in `float`. [`Health::of`] measures that directly: it evaluates the model in
//! `f32` exactly as the `--precision f32` C export does ([`F32Model`]) on a
//! [`HEALTH_GRID`]² grid over the modelling range and reports the largest deviation
//! from the `f64` model at the same (float-representable) inputs.

use serde::{Deserialize, Serialize};

use super::model::{CalibrationModel, Target};
pub use crate::rbf::F32_SAFE_DPS;
use crate::rbf::{F32Network, single};

/// Points per input of the grid [`Health::of`] measures on (u × T).
pub const HEALTH_GRID: usize = 48;

/// Numerical health figures of a model (stored in the model file as `health`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Health {
    /// `Σ_j |w_j|`, deg/s.
    pub weight_abs_sum: f64,
    /// `max_j |w_j|`, deg/s.
    pub weight_abs_max: f64,
    /// Condition estimate of the network's sum over the modelling range:
    /// `max_x Σ_j |w_j·φ_j(x)| / max_x |Σ_j w_j·φ_j(x)|`, the factor by which the
    /// neurons' contributions exceed the correction they add up to (1 when nothing
    /// cancels). Rounding in any precision is amplified by about this much.
    pub condition: f64,
    /// Largest `|ω̂_f32 − ω̂_f64|` over the grid, deg/s: the compensated rate
    /// evaluated in single precision (as the `--precision f32` C export does) against
    /// double precision, at the same inputs.
    pub f32_max_deviation_dps: f64,
    /// Grid points per input the figures were measured on.
    pub grid: usize,
}

impl Health {
    /// Measure `model`'s health (see the module docs); O(neurons × grid²).
    pub fn of(model: &CalibrationModel) -> Self {
        let w = &model.network().weights;
        let weight_abs_sum = w.iter().map(|x| x.abs()).sum();
        let weight_abs_max = w.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let f32_model = F32Model::new(model);
        let n = model.network();
        let b2 = n.b * n.b;
        let mut abs_terms_max = 0.0f64;
        let mut sum_max = 0.0f64;
        let mut deviation = 0.0f64;
        for (u, t) in range_grid(model, HEALTH_GRID) {
            let x = model.inputs().to_network(u, t);
            let (mut abs_sum, mut sum) = (0.0, 0.0);
            for (c, &wj) in n.centres.iter().zip(w) {
                let d0 = x[0] - c[0];
                let d1 = x[1] - c[1];
                let term = wj * (-(b2 * (d0 * d0 + d1 * d1))).exp();
                abs_sum += term.abs();
                sum += term;
            }
            abs_terms_max = abs_terms_max.max(abs_sum);
            sum_max = sum_max.max(sum.abs());
            let exact = model.rate_est_dps(u, t);
            let single = f64::from(f32_model.rate_dps(u as f32, t as f32));
            let d = (single - exact).abs();
            // A NaN deviation is the worst one.
            deviation = if d.is_nan() {
                f64::MAX
            } else {
                deviation.max(d)
            };
        }
        let condition = if sum_max > 0.0 {
            abs_terms_max / sum_max
        } else {
            1.0
        };
        // Stored as JSON numbers: non-finite figures become the largest double.
        let finite = |x: f64| if x.is_finite() { x } else { f64::MAX };
        Self {
            weight_abs_sum: finite(weight_abs_sum),
            weight_abs_max: finite(weight_abs_max),
            condition: finite(condition),
            f32_max_deviation_dps: finite(deviation),
            grid: HEALTH_GRID,
        }
    }

    /// Whether single precision stays within [`F32_SAFE_DPS`] of double precision.
    pub fn is_f32_safe(&self) -> bool {
        self.f32_max_deviation_dps <= F32_SAFE_DPS
    }

    /// A warning for people when the model is not float32-safe, naming the cause and
    /// the remedy; `None` when it is.
    pub fn warning(&self) -> Option<String> {
        if self.is_f32_safe() {
            return None;
        }
        Some(format!(
            "not float32-safe: in single precision the model is off by up to {:.3e} deg/s \
             (limit {F32_SAFE_DPS:e}), because its neurons' contributions (sum |w| = \
             {:.3e} deg/s) cancel each other by a factor of {:.3e}. Retrain with a \
             polynomial trend (--trend auto), --regularization auto (or a larger λ) or a \
             smaller spread, or export with --precision f64 or --format lut",
            self.f32_max_deviation_dps, self.weight_abs_sum, self.condition
        ))
    }
}

/// `n × n` points spanning the modelling range of (u, T), each rounded to the nearest
/// `f32` so that both precisions see the same inputs; u varies fastest.
pub fn range_grid(model: &CalibrationModel, n: usize) -> impl Iterator<Item = (f64, f64)> {
    let [u, t] = &model.inputs().variables;
    single::range_grid([u.min, t.min], [u.max, t.max], n)
}

/// The calibration model in single precision: the network as [`F32Network`] and the
/// nominal rate `(u − u0)/K0` in `f32`, in the order of the `--precision f32` C export
/// ([`export_c`](super::export_c)).
#[derive(Clone, Debug)]
pub struct F32Model {
    target: Target,
    k0: f32,
    u0: f32,
    network: F32Network,
}

impl F32Model {
    /// The single-precision version of `model`.
    pub fn new(model: &CalibrationModel) -> Self {
        let [u, t] = &model.inputs().variables;
        let n = model.network();
        Self {
            target: model.target(),
            k0: model.nominal().k0_v_per_dps as f32,
            u0: model.nominal().u0_v as f32,
            network: F32Network::new(
                [u.offset, t.offset],
                [u.half_range, t.half_range],
                n.b,
                &n.centres,
                &n.weights,
                n.output_bias,
                model.trend(),
            ),
        }
    }

    /// The network output at (u in V, T in °C), deg/s.
    pub fn network(&self, u_v: f32, t_c: f32) -> f32 {
        self.network.output(u_v, t_c)
    }

    /// Nominal rate `(u − u0)/K0`, deg/s.
    pub fn omega_c_dps(&self, u_v: f32) -> f32 {
        (u_v - self.u0) / self.k0
    }

    /// The compensated rate ω̂ at (u in V, T in °C), deg/s.
    pub fn rate_dps(&self, u_v: f32, t_c: f32) -> f32 {
        match self.target {
            Target::Error => self.omega_c_dps(u_v) + self.network(u_v, t_c),
            Target::Rate => self.network(u_v, t_c),
        }
    }
}
