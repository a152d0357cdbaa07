//! The default grids of the search and how far it may widen them.
//!
//! - Spreads: [`DEFAULT_SPREADS`] values spaced logarithmically from 2 % to 200 % of
//!   the diagonal of the modelling inputs' box in network coordinates (the same
//!   fractions in raw and scaled mode); widened down to 0.2 % and up to 2,000 %.
//! - Goals: `var(t)·{1, ½, ¼}` and `var(t)·10⁻ᵏ`, k = 1…8, `var(t)` the variance of
//!   the targets (of what the trend leaves, with one); widened down to
//!   `var(t)·10⁻¹²`. The top, `var(t)`, is the network's smallest (two neurons that
//!   add next to nothing): with a trend, that cell is the trend alone, which the
//!   one-standard-error rule then weighs against every network on it. A larger goal
//!   gives the same model, so the grid never widens upwards, and a best setting there
//!   is not at a limit. The halving steps under it are where a network on a trend
//!   models the last of what the trend leaves; on the seed-1 `alt` gyro they took
//!   the verification RMS of the choice from 0.0206 to 0.0196 deg/s (the polynomial's),
//!   on `rough` from 0.0268 to 0.0261.
//! - Regularisation λ: `10⁻¹⁰, 10⁻⁸, …, 10⁰`; widened down to `10⁻¹⁴` and up to
//!   `10²`. λ = 0 (exact `newrb`) is never in the default grid.
//!
//! When the best cross-validated setting sits at the edge of a default grid, the grid
//! grows there by [`WIDEN_STEPS`] of its own spacing, up to the limit, and the search
//! goes on (see [`Widening`]).

use serde::{Deserialize, Serialize};

use crate::rbf::scaling::{Input, InputMode, InputScaling};

/// Spreads in the default grid. Ten (a factor of 1.67 apart) rather than sixteen:
/// on the bundled session and the `default`, `alt` and `rough` simulated gyros the
/// verification RMS of the choice was equal or better (alt 0.0233 → 0.0206, rough
/// 0.0278 → 0.0268 deg/s), and 100 auto-tuned jobs took 62.8 s of CPU instead of 95.6 s.
pub const DEFAULT_SPREADS: usize = 10;

/// Grid points added at an edge per widening.
pub const WIDEN_STEPS: usize = 2;

/// The default grids reach this factor short of their limits.
pub const WIDEN_LIMIT_FACTOR: f64 = 10.0;

/// The default spread grid for `inputs` in `mode` (see the module docs).
pub fn default_spreads(inputs: &[Input], mode: InputMode) -> Vec<f64> {
    let diag = box_diagonal(inputs, mode);
    let n = DEFAULT_SPREADS;
    (0..n)
        .map(|i| diag * 0.02 * 100f64.powf(i as f64 / (n - 1) as f64))
        .collect()
}

fn box_diagonal(inputs: &[Input], mode: InputMode) -> f64 {
    let s = InputScaling::fit(mode, inputs);
    let lo = s.apply(Input::new(s.min[0], s.min[1]));
    let hi = s.apply(Input::new(s.max[0], s.max[1]));
    let diag = ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2)).sqrt();
    if diag > 0.0 { diag } else { 1.0 }
}

/// The default goal grid for `targets`: `var(t)·{1, ½, ¼}` and `var(t)·10⁻ᵏ`,
/// k = 1…8, descending.
pub fn default_goals(targets: &[f64]) -> Vec<f64> {
    let var = variance(targets);
    [1.0, 0.5, 0.25]
        .into_iter()
        .chain((1..=8).map(|k| 10f64.powi(-k)))
        .map(|f| var * f)
        .collect()
}

fn variance(targets: &[f64]) -> f64 {
    let n = targets.len().max(1) as f64;
    let mean = targets.iter().sum::<f64>() / n;
    let var = targets.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / n;
    if var > 0.0 { var } else { 1.0 }
}

/// The smallest ridge of the default grid, `10⁻¹⁰`: also the λ of a well-posed fit
/// whose spread and goal are given and whose λ is `auto` (no search runs then).
pub const RIDGE_FLOOR: f64 = 1e-10;

/// The default regularisation grid: `10⁻¹⁰, 10⁻⁸, …, 10⁰` ([`RIDGE_FLOOR`] up).
pub fn default_regularizations() -> Vec<f64> {
    (0..=5).map(|k| RIDGE_FLOOR * 10f64.powi(2 * k)).collect()
}

/// What the search did at the edges of one parameter's grid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "outcome")]
pub enum Edge {
    /// The grid was given; it was searched as it is.
    #[default]
    Given,
    /// The best setting is inside the default grid.
    Inside,
    /// The best setting was at an edge; the grid grew by `steps` points until it was
    /// inside.
    Widened {
        /// Points added.
        steps: usize,
    },
    /// The best setting is at the grid's documented limit (see the module docs): the
    /// optimum may lie beyond it.
    AtLimit {
        /// Points added before the limit was reached.
        steps: usize,
    },
}

/// What the search did at the edges of each parameter's grid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Widening {
    /// The spread grid.
    pub spread: Edge,
    /// The goal grid.
    pub goal: Edge,
    /// The regularisation grid.
    pub regularization: Edge,
}

impl Widening {
    /// A sentence for people when a best setting is at a limit, else `None`.
    pub fn warning(&self) -> Option<String> {
        let at_limit: Vec<&str> = [
            ("spread", self.spread),
            ("goal", self.goal),
            ("regularization", self.regularization),
        ]
        .iter()
        .filter(|(_, e)| matches!(e, Edge::AtLimit { .. }))
        .map(|(n, _)| *n)
        .collect();
        (!at_limit.is_empty()).then(|| {
            format!(
                "the best {} is at the limit of the search; the optimum may lie beyond it \
                 (give a grid that reaches further)",
                at_limit.join(" and ")
            )
        })
    }
}

/// One axis of the search: its values (ascending), whether it may widen, its limits
/// and how many points were added.
#[derive(Clone, Debug)]
pub(super) struct Axis {
    pub values: Vec<f64>,
    widen: bool,
    limit: [f64; 2],
    added: usize,
    /// Values beyond the top give the same model: the top is no limit to report.
    closed_top: bool,
}

impl Axis {
    /// A given grid (never widened).
    pub fn given(mut values: Vec<f64>) -> Self {
        values.sort_by(f64::total_cmp);
        values.dedup();
        Self {
            values,
            widen: false,
            limit: [f64::NAN; 2],
            added: 0,
            closed_top: false,
        }
    }

    /// A default grid that may widen to [`WIDEN_LIMIT_FACTOR`] beyond its ends.
    pub fn default(mut values: Vec<f64>) -> Self {
        values.sort_by(f64::total_cmp);
        values.dedup();
        let (lo, hi) = (values[0], values[values.len() - 1]);
        Self {
            values,
            widen: true,
            limit: [lo / WIDEN_LIMIT_FACTOR, hi * WIDEN_LIMIT_FACTOR],
            added: 0,
            closed_top: false,
        }
    }

    /// A default goal grid, which may widen by 10⁴ downwards and never upwards (its
    /// top is the network's smallest, see the module docs).
    pub fn default_goals(values: Vec<f64>) -> Self {
        let mut a = Self::default(values);
        a.limit[0] /= 1e3;
        a.limit[1] = a.values[a.values.len() - 1];
        a.closed_top = true;
        a
    }

    fn ratio(&self) -> f64 {
        match self.values.as_slice() {
            [a, b, ..] if *a > 0.0 && b > a => b / a,
            _ => 10.0,
        }
    }

    /// If `best` is at an end of a widening grid short of its limit, add
    /// [`WIDEN_STEPS`] points beyond it (not past the limit) and return `true`.
    pub fn widen_at(&mut self, best: f64) -> bool {
        if !self.widen || self.values.len() < 2 {
            return false;
        }
        let r = self.ratio();
        let (first, last) = (self.values[0], self.values[self.values.len() - 1]);
        let mut new = Vec::new();
        if best == first && first > self.limit[0] * (1.0 + 1e-9) {
            new.extend((1..=WIDEN_STEPS).map(|k| (first / r.powi(k as i32)).max(self.limit[0])));
        } else if best == last && last < self.limit[1] * (1.0 - 1e-9) {
            new.extend((1..=WIDEN_STEPS).map(|k| (last * r.powi(k as i32)).min(self.limit[1])));
        }
        let before = self.values.len();
        // A value within rounding of one already in the grid (the defaults are powers,
        // the widened values products) is not a new point.
        let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
        for v in new {
            if !self.values.iter().any(|&w| near(v, w)) {
                self.values.push(v);
            }
        }
        self.values.sort_by(f64::total_cmp);
        self.added += self.values.len() - before;
        self.values.len() > before
    }

    /// Whether `v` is the first or last value of a grid of at least two (a closed top
    /// excepted: see [`Axis::default_goals`]).
    pub fn is_end(&self, v: f64) -> bool {
        let n = self.values.len();
        n >= 2 && (v == self.values[0] || (v == self.values[n - 1] && !self.closed_top))
    }

    /// The outcome at the end of the search, `best` the best setting's value.
    pub fn edge(&self, best: f64) -> Edge {
        if !self.widen {
            return Edge::Given;
        }
        if self.is_end(best) {
            Edge::AtLimit { steps: self.added }
        } else if self.added > 0 {
            Edge::Widened { steps: self.added }
        } else {
            Edge::Inside
        }
    }
}
