//! Which cell of a search is chosen: the one-standard-error rule.

use super::{F32_CHECK_GRID, Samples, TuneCell, TuneError};
use crate::progress::CancelToken;
use crate::rbf::params::RbfParams;
use crate::rbf::single::{F32_SAFE_DPS, f32_max_deviation};

/// At most this many of the simplest settings are trained again for the float32 check.
const F32_CHECK_CANDIDATES: usize = 16;

/// The index of the smallest CV RMS; ties to the earlier cell (smaller spread, then
/// smaller λ, then larger goal).
pub(super) fn min_cv(cells: &[TuneCell]) -> usize {
    let mut best = 0;
    for (i, c) in cells.iter().enumerate() {
        if c.cv_rms < cells[best].cv_rms {
            best = i;
        }
    }
    best
}

/// The chosen cell (see the module docs of [`tune`](super)) and whether its network
/// is float32-safe.
pub(super) fn one_standard_error(
    cells: &[TuneCell],
    base: RbfParams,
    modelling: Samples<'_>,
    cancel: &CancelToken,
) -> Result<(usize, bool), TuneError> {
    let min = &cells[min_cv(cells)];
    let limit = min.cv_rms + min.cv_se;
    let mut within: Vec<usize> = (0..cells.len())
        .filter(|&i| cells[i].cv_rms <= limit)
        .collect();
    within.sort_by(|&a, &b| {
        let (ca, cb) = (&cells[a], &cells[b]);
        ca.neurons
            .cmp(&cb.neurons)
            .then(ca.weight_norm.total_cmp(&cb.weight_norm))
            .then(ca.cv_rms.total_cmp(&cb.cv_rms))
            .then(a.cmp(&b))
    });
    for &i in within.iter().take(F32_CHECK_CANDIDATES) {
        let p = cells[i]
            .params(base)
            .check()
            .map_err(|e| TuneError::Grid(e.to_string()))?;
        let model = p.fit(modelling.inputs, modelling.targets, |_| {}, cancel)?;
        if f32_max_deviation(&model, F32_CHECK_GRID) <= F32_SAFE_DPS {
            return Ok((i, true));
        }
    }
    // `within` holds at least the smallest CV RMS itself.
    Ok((within.first().copied().unwrap_or(0), false))
}
