//! The trend-alone cells of the search: every candidate trend (family and degree)
//! scored by the same folds as the networks, its float32 deviation measured, and the
//! choice of the trend the networks are trained on.

use serde::{Deserialize, Serialize};

use super::{F32_CHECK_GRID, Samples, TuneError, TuneParams, choose::screens};
use crate::rbf::single::range_grid;
use crate::rbf::train;
use crate::trend::{Trend, TrendSpec};

/// One candidate trend alone, scored by cross-validation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrendCell {
    /// The trend.
    pub trend: TrendSpec,
    /// RMS of the held-out residuals over all folds, target units; `None` where a
    /// fold could not fit it (fewer samples than coefficients).
    pub cv_rms: Option<f64>,
    /// Standard error of the per-fold RMS values, target units.
    pub cv_se: f64,
    /// Largest `|trend_f32 − trend_f64|` of the trend fitted on the whole modelling
    /// set over its range ([`F32_CHECK_GRID`]² points), target units.
    pub f32_deviation: f64,
}

impl TrendCell {
    /// Whether the trend alone may compete in float32 ([`super::F32_SCREEN_DPS`]).
    pub fn f32_safe(&self) -> bool {
        screens(self.f32_deviation)
    }
}

/// Score every trend of `candidates` alone on `folds` (training inputs, targets and
/// held-out indices into `modelling`).
pub(super) fn score(
    candidates: &[TrendSpec],
    folds: &[super::folds::RawFold],
    modelling: Samples<'_>,
) -> Result<Vec<TrendCell>, TuneError> {
    let (lo, hi) = modelling.inputs.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p.voltage_v), lo[1].min(p.temperature_c)],
                [hi[0].max(p.voltage_v), hi[1].max(p.temperature_c)],
            )
        },
    );
    let mut out = Vec::with_capacity(candidates.len());
    'candidates: for &spec in candidates {
        let mut sse = 0.0;
        let mut held_n = 0usize;
        let mut fold_rms = Vec::with_capacity(folds.len());
        for (x, y, held) in folds {
            let t = match train::fit_trend(spec, x, y) {
                Ok(t) => t,
                Err(crate::rbf::FitError::Trend(crate::poly::PolyError::TooFewSamples {
                    ..
                })) => {
                    out.push(TrendCell {
                        trend: spec,
                        cv_rms: None,
                        cv_se: 0.0,
                        f32_deviation: f64::MAX,
                    });
                    continue 'candidates;
                }
                Err(e) => return Err(e.into()),
            };
            let s: f64 = held
                .iter()
                .map(|&i| {
                    let p = modelling.inputs[i];
                    (modelling.targets[i] - t.predict(p.voltage_v, p.temperature_c)).powi(2)
                })
                .sum();
            sse += s;
            held_n += held.len();
            fold_rms.push((s / held.len().max(1) as f64).sqrt());
        }
        let full = train::fit_trend(spec, modelling.inputs, modelling.targets)?;
        out.push(TrendCell {
            trend: spec,
            cv_rms: Some((sse / held_n.max(1) as f64).sqrt()).filter(|v| v.is_finite()),
            cv_se: super::score::standard_error(&fold_rms),
            f32_deviation: f32_deviation(&full, lo, hi),
        });
    }
    Ok(out)
}

/// Largest `|trend_f32 − trend_f64|` on the check grid over `[lo, hi]` (NaN counts as
/// `f64::MAX`).
fn f32_deviation(t: &Trend, lo: [f64; 2], hi: [f64; 2]) -> f64 {
    range_grid(lo, hi, F32_CHECK_GRID).fold(0.0f64, |m, (u, c)| {
        let d = (f64::from(t.predict_f32(u as f32, c as f32)) - t.predict(u, c)).abs();
        if d.is_nan() { f64::MAX } else { m.max(d) }
    })
}

/// The index of the cell with the smallest CV RMS among the float32-safe ones (all,
/// if none is safe); ties to the earlier (simpler) candidate.
pub fn best(cells: &[TrendCell]) -> Option<usize> {
    let any_safe = cells.iter().any(|c| c.cv_rms.is_some() && c.f32_safe());
    cells
        .iter()
        .enumerate()
        .filter(|(_, c)| !any_safe || c.f32_safe())
        .filter_map(|(i, c)| c.cv_rms.map(|r| (i, r)))
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        .map(|(i, _)| i)
}

/// Score `params.trend_candidates` alone by the folds of a search with `params`.
pub fn score_all(params: &TuneParams, modelling: Samples<'_>) -> Result<Vec<TrendCell>, TuneError> {
    let q = modelling.inputs.len();
    let k = params.folds.unwrap_or(super::DEFAULT_FOLDS);
    if k < 2 || k > q {
        return Err(TuneError::Folds {
            folds: k,
            samples: q,
        });
    }
    let folds = super::folds::build(params, modelling, k)?;
    score(&params.trend_candidates, &folds, modelling)
}
