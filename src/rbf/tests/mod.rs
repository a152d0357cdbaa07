//! Tests of the training rule: an independent dense reference written after MATLAB's
//! `newrb.m`, hand-worked cases, and determinism.

mod agreement;
mod reference;
mod rule;
mod wide;

/// A `nx × ny` grid of unit spacing, point `i` at `(i % nx, i / nx)` moved by
/// `jitter[i]` (so no two inputs nearly coincide while the jitter stays below ½).
fn jittered_grid(nx: usize, jitter: &[(f64, f64)]) -> Vec<[f64; 2]> {
    jitter
        .iter()
        .enumerate()
        .map(|(i, (dx, dy))| [(i % nx) as f64 + dx, (i / nx) as f64 + dy])
        .collect()
}
