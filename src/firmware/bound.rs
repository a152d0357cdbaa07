//! The float32 bound: how far the record's `f32` evaluation strays from the
//! double-precision model over the in-range box, measured, not estimated.
//!
//! The deviation `|ω̂_f32(u, T) − ω̂_f64(u, T)|` (at the same, float-representable
//! inputs) is measured on an n × n grid over the in-range box, with and without fused
//! multiply-add. n starts at [`GRID_START`] and is refined to 2n − 1 (the old grid is
//! part of the new one, so the maximum can only rise) until one refinement raises
//! the maximum by less than [`GRID_SETTLED`] of itself, or n reaches [`GRID_MAX`].
//! The stated bound is [`BOUND_MARGIN`] times the larger maximum, plus
//! `f32::EPSILON · max |ω̂|`, the rounding of the result itself.

use super::eval::rate_unchecked;
use super::record::EvalBlock;
use crate::model_file::CalibrationModel;
use crate::rbf::single::range_grid;

/// First grid, points per input.
pub const GRID_START: usize = 65;
/// Finest grid, points per input.
pub const GRID_MAX: usize = 1025;
/// A refinement that raises the maximum by less than this fraction ends the search.
pub const GRID_SETTLED: f64 = 0.02;
/// Factor between the measured maximum and the stated bound.
pub const BOUND_MARGIN: f64 = 2.0;

/// What the measurement found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct F32Bound {
    /// Stated bound, deg/s.
    pub bound_dps: f64,
    /// Largest deviation measured without FMA, deg/s.
    pub max_plain_dps: f64,
    /// Largest deviation measured with every `a·b + c` fused, deg/s.
    pub max_fma_dps: f64,
    /// Points per input of the last grid.
    pub grid: usize,
}

/// Largest deviation on an n × n grid over `range` (`[u_lo, u_hi, t_lo, t_hi]`), both
/// ways, and the largest |ω̂|; NaN counts as `f64::MAX`.
fn deviation(
    model: &CalibrationModel,
    e: &EvalBlock,
    range: [f64; 4],
    n: usize,
) -> (f64, f64, f64) {
    let (mut plain, mut fma, mut size) = (0.0f64, 0.0f64, 0.0f64);
    let worst = |m: f64, d: f64| if d.is_nan() { f64::MAX } else { m.max(d) };
    for (u, t) in range_grid([range[0], range[2]], [range[1], range[3]], n) {
        let exact = model.rate_est_dps(u, t);
        let (uf, tf) = (u as f32, t as f32);
        plain = worst(
            plain,
            (f64::from(rate_unchecked::<false>(e, uf, tf)) - exact).abs(),
        );
        fma = worst(
            fma,
            (f64::from(rate_unchecked::<true>(e, uf, tf)) - exact).abs(),
        );
        size = size.max(exact.abs());
    }
    (plain, fma, size)
}

/// Measure the bound of `e` (the record of `model`) over `range`.
pub fn measure(model: &CalibrationModel, e: &EvalBlock, range: [f64; 4]) -> F32Bound {
    let mut n = GRID_START;
    let (mut plain, mut fma, mut size) = deviation(model, e, range, n);
    while n < GRID_MAX {
        let finer = 2 * n - 1;
        let (p, f, s) = deviation(model, e, range, finer);
        let before = plain.max(fma);
        let after = p.max(f);
        (plain, fma, size, n) = (p, f, s, finer);
        if after <= before * (1.0 + GRID_SETTLED) {
            break;
        }
    }
    F32Bound {
        bound_dps: BOUND_MARGIN * plain.max(fma) + f64::from(f32::EPSILON) * size,
        max_plain_dps: plain,
        max_fma_dps: fma,
        grid: n,
    }
}
