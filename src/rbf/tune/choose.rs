//! Which cell of a search is chosen: float32-safe first, then the one-standard-error
//! rule (see the module docs of [`tune`](super)).

use super::{F32_SCREEN_DPS, TuneCell};

/// The index of the smallest CV RMS; ties to the earlier cell (smaller spread, then
/// smaller λ, then larger goal).
pub(super) fn min_cv(cells: &[TuneCell]) -> usize {
    min_cv_of(cells, 0..cells.len()).unwrap_or(0)
}

fn min_cv_of(cells: &[TuneCell], pool: impl Iterator<Item = usize>) -> Option<usize> {
    pool.reduce(|best, i| {
        if cells[i].cv_rms < cells[best].cv_rms {
            i
        } else {
            best
        }
    })
}

/// The outcome of the choice over a search's cells.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Choice {
    /// The chosen cell.
    pub chosen: usize,
    /// The smallest CV RMS among the competing cells (the float32-safe ones, if any).
    pub best_competing: usize,
    /// Whether any cell, and so the chosen one, is float32-safe.
    pub f32_safe: bool,
}

/// Choose among `cells` (at least one).
pub(super) fn choose(cells: &[TuneCell]) -> Choice {
    let safe: Vec<usize> = (0..cells.len())
        .filter(|&i| cells[i].f32_deviation <= F32_SCREEN_DPS)
        .collect();
    let f32_safe = !safe.is_empty();
    let pool: Vec<usize> = if f32_safe {
        safe
    } else {
        (0..cells.len()).collect()
    };
    let best = min_cv_of(cells, pool.iter().copied()).unwrap_or(0);
    let limit = cells[best].cv_rms + cells[best].cv_se;
    let chosen = pool
        .into_iter()
        .filter(|&i| cells[i].cv_rms <= limit)
        .min_by(|&a, &b| {
            let (ca, cb) = (&cells[a], &cells[b]);
            ca.neurons
                .cmp(&cb.neurons)
                .then(ca.weight_norm.total_cmp(&cb.weight_norm))
                .then(ca.cv_rms.total_cmp(&cb.cv_rms))
                .then(a.cmp(&b))
        })
        .unwrap_or(best);
    Choice {
        chosen,
        best_competing: best,
        f32_safe,
    }
}
