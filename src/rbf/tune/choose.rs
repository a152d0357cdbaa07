//! Which cell of a search is chosen: float32-safe first, then the one-standard-error
//! rule (see the module docs of [`tune`](super)).

use super::{EDGE_TIE_SE, F32_SCREEN_DPS, TuneCell};

/// The index of the smallest CV RMS; ties to the earlier cell (smaller spread, then
/// smaller λ, then larger goal).
pub(super) fn min_cv(cells: &[TuneCell]) -> usize {
    by_cv(cells).first().copied().unwrap_or(0)
}

/// Whether a network off by `deviation` deg/s in float32 on the search's grid may
/// compete (see [`F32_SCREEN_DPS`]).
pub(super) fn screens(deviation: f64) -> bool {
    deviation <= F32_SCREEN_DPS
}

/// Cell indices by ascending CV RMS, ties in cell order.
fn by_cv(cells: &[TuneCell]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..cells.len()).collect();
    order.sort_by(|&a, &b| cells[a].cv_rms.total_cmp(&cells[b].cv_rms).then(a.cmp(&b)));
    order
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

/// Choose among `cells` (at least one). A cell's float32 deviation is measured by
/// `measure(index)` when the choice depends on it and it is not known yet, and stored
/// in the cell: in CV order up to the first safe cell, then the cells within one
/// standard error of it, tens of networks instead of every one of the grid.
pub(super) fn choose(cells: &mut [TuneCell], mut measure: impl FnMut(usize) -> f64) -> Choice {
    let mut safe = |cells: &mut [TuneCell], i: usize| {
        let d = *cells[i].f32_deviation.get_or_insert_with(|| measure(i));
        screens(d)
    };
    let order = by_cv(cells);
    let best_safe = order.iter().copied().find(|&i| safe(cells, i));
    let f32_safe = best_safe.is_some();
    let best = best_safe.unwrap_or_else(|| order.first().copied().unwrap_or(0));
    let limit = cells[best].cv_rms + cells[best].cv_se;
    let within: Vec<usize> = order
        .iter()
        .copied()
        .filter(|&i| cells[i].cv_rms <= limit)
        .collect();
    let pool: Vec<usize> = within
        .into_iter()
        .filter(|&i| !f32_safe || safe(cells, i))
        .collect();
    let chosen = pool
        .into_iter()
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

/// The cell the grids' edges are judged by: the best competing cell of `choice`, or,
/// when that is at an end of a grid (`at_end`), the first competing cell tied with it
/// (CV RMS within [`EDGE_TIE_SE`] of its standard error; the same network at another
/// goal is one) that is at no end.
pub(super) fn edge_cell(
    cells: &[TuneCell],
    choice: Choice,
    at_end: impl Fn(&TuneCell) -> bool,
) -> usize {
    let best = &cells[choice.best_competing];
    if !at_end(best) {
        return choice.best_competing;
    }
    let tie = best.cv_rms + EDGE_TIE_SE * best.cv_se;
    let competes = |c: &TuneCell| !choice.f32_safe || c.f32_deviation.is_some_and(screens);
    cells
        .iter()
        .position(|c| c.cv_rms <= tie && competes(c) && !at_end(c))
        .unwrap_or(choice.best_competing)
}
