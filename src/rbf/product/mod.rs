//! The selection's one large product per step, `z = A·q`, with the kernel matrix
//! stored for it: lower triangle only, training inputs in a spatial order, and the
//! negligible entries left out.
//!
//! A Gaussian kernel entry falls below any fixed level a few spreads away from the
//! centre, so at the spreads where selections run to hundreds of neurons most of `A`
//! is numerically zero. Entries below `τ = ε/(2·√Q)` ([`threshold`]) are skipped:
//! whatever they are, the skipped part of any product `g_jᵀq` with a unit `q` is at
//! most `τ·Σ|q_i| ≤ τ·√Q = ε/2` ([`SKIPPED_ERROR`], by Cauchy–Schwarz), a quarter of
//! the rounding error the selection already allows a product of a kernel row
//! (`2ε·‖g_j‖`, `‖g_j‖ ≥ 1`). Each entry of the triangle is stored once and serves
//! both of its mirror images, so this is the product with one symmetric matrix within
//! `τ` of `A` entrywise, and the bound above holds as it is. Skipping pays: with every
//! entry kept (τ = 0), the 3,000-point benchmark fit took 2.62–2.77 s instead of
//! 1.86–1.88 s, the 1,000-point one 106–108 ms instead of 67–74 ms (criterion, two
//! rounds in alternation, 2026-12-17).
//!
//! For the kept entries to be contiguous the inputs are ordered in strips: by strip
//! of the first coordinate (width a sixth of the distance beyond which entries are
//! skipped), then by the second coordinate. Rows go in blocks of [`ROWS`], and the
//! columns left of a block in tiles of [`TILE`], counted from the first column. A tile
//! is kept when any of the block's entries in it is at least `τ`; the kept tiles form
//! a few long runs (one per nearby strip), and the block's rows are packed run by run.
//! Within a run they are tiled ([`dots_and_axpy`]): the eight columns of a tile in the
//! first row, the same eight in the second, and so on, so a run is one contiguous
//! stream rather than eight short ones, and a product streams one compact array at
//! the memory's full speed. Whole tiles cost some entries that columns would not keep, but a block of
//! [`ROWS`] rows then has no run with a remainder of columns, which the product would
//! take one column at a time. In criterion rounds in alternation with the column
//! layout, the 135-point fit was faster in 6 of 6 rounds, the 1,000-point fit in 9 of
//! 10 (median 32.7 → 30.3 ms) and the 3,000-point fit in 10 of 15 (median 897 →
//! 875 ms). At wide spreads nothing is skipped and this is the plain
//! lower-triangle product in another order.
//!
//! Storing the small kept entries in single precision (half their bytes) was tried
//! and removed: at 3,000 points it saved 3–4 % (1.93–1.95 s against 1.86–1.88 s,
//! within the spread of the rounds), and nothing below 1,448 points, where it did not
//! switch on.
//!
//! The order of every operation is fixed by the inputs alone, so products, and so
//! fits, are bitwise reproducible.

use super::kernel::{TILE, dots_and_axpy, per_cpu};
use super::pages::PagedVec;
use layout::{block_rows, kept_runs, pack_tiled, strip_order};
use multiversion::multiversion;

mod layout;

/// Rows per block.
pub const ROWS: usize = 8;

/// The most the skipped entries change a product with a unit vector: `ε/2`.
pub const SKIPPED_ERROR: f64 = f64::EPSILON / 2.0;

/// The level below which the entries of a `Q×Q` kernel matrix are skipped,
/// `τ = ε/(2·√Q)`, so that `τ·√Q` is [`SKIPPED_ERROR`].
pub fn threshold(q: usize) -> f64 {
    SKIPPED_ERROR / (q.max(1) as f64).sqrt()
}

/// A run of kept columns of one block: `len` columns from `col` (in the packed
/// order), the block's rows stored tiled from `offset` in [`Packed`]'s `values`.
#[derive(Clone, Copy, Debug)]
struct Run {
    col: usize,
    len: usize,
    offset: usize,
}

/// A block of rows `start..start + rows` and its runs `runs[first..last]`; its own
/// square of `A` is at `diagonal`, `rows × rows` row-major, of which the product reads
/// the lower triangle (diagonal included).
#[derive(Clone, Copy, Debug)]
struct Block {
    start: usize,
    rows: usize,
    first: usize,
    last: usize,
    diagonal: usize,
}

/// `A`'s lower triangle, packed for [`Packed::product`].
pub struct Packed {
    /// Packed position → training index.
    order: Vec<usize>,
    blocks: Vec<Block>,
    runs: Vec<Run>,
    /// The runs and the diagonal squares.
    values: PagedVec<f64>,
    /// `q` and `z` in the packed order.
    v: Vec<f64>,
    z: Vec<f64>,
}

impl Packed {
    /// Pack the symmetric `Q×Q` kernel matrix `a` (row-major) of inputs `x` with
    /// shared bias `b`.
    pub fn new(a: &[f64], x: &[[f64; 2]], b: f64) -> Self {
        let q = x.len();
        debug_assert_eq!(a.len(), q * q);
        let threshold = threshold(q);
        let order = strip_order(x, b, threshold);
        let mut blocks = Vec::new();
        let mut runs = Vec::new();
        // Room for every entry a block could keep (reserved, not touched), so the
        // packing never copies what it has packed.
        let full: usize = block_rows(q)
            .map(|(start, rows)| rows * (start + rows))
            .sum();
        let mut values = PagedVec::with_capacity(full);
        // Per tile of columns.
        let mut needed = Vec::with_capacity(q.div_ceil(TILE));
        for (start, rows) in block_rows(q) {
            // The block's rows of `A`, by training index.
            let row: Vec<&[f64]> = order[start..start + rows]
                .iter()
                .map(|&i| &a[i * q..(i + 1) * q])
                .collect();
            // Per tile of columns left of the block (the last one cut short at the
            // block), its largest entry says whether any of its entries is kept.
            needed.clear();
            for c0 in (0..start).step_by(TILE) {
                let cols = &order[c0..(c0 + TILE).min(start)];
                let largest = cols
                    .iter()
                    .flat_map(|&c| row.iter().map(move |r| r[c]))
                    .fold(0.0, f64::max);
                needed.push(largest >= threshold);
            }
            let first = runs.len();
            for (tile, tiles) in kept_runs(&needed) {
                let col = tile * TILE;
                let end = ((tile + tiles) * TILE).min(start);
                let offset = pack_tiled(&mut values, &order[col..end], &row);
                runs.push(Run {
                    col,
                    len: end - col,
                    offset,
                });
            }
            let diagonal = values.len();
            for r in &row {
                values.extend(order[start..start + rows].iter().map(|&c| r[c]));
            }
            blocks.push(Block {
                start,
                rows,
                first,
                last: runs.len(),
                diagonal,
            });
        }
        Self {
            order,
            blocks,
            runs,
            values,
            v: vec![0.0; q],
            z: vec![0.0; q],
        }
    }

    /// Entries stored left of the diagonal blocks.
    #[cfg(test)]
    fn stored_left(&self) -> usize {
        let diagonal: usize = self.blocks.iter().map(|b| b.rows * b.rows).sum();
        self.values.len() - diagonal
    }

    /// Fraction of the lower triangle left of the diagonal blocks that is stored.
    #[cfg(test)]
    pub fn density(&self) -> f64 {
        let left: usize = self.blocks.iter().map(|b| b.start * b.rows).sum();
        if left == 0 {
            return 1.0;
        }
        self.stored_left() as f64 / left as f64
    }

    /// `z = Ã·v` by training index, `Ã` the kept part of `A` (see the module docs).
    pub fn product(&mut self, v: &[f64], z: &mut [f64]) {
        let q = self.order.len();
        debug_assert!(v.len() == q && z.len() >= q);
        for (p, &i) in self.v.iter_mut().zip(&self.order) {
            *p = v[i];
        }
        blocks_product(&self.blocks, &self.runs, &self.values, &self.v, &mut self.z);
        for (&p, &i) in self.z.iter().zip(&self.order) {
            z[i] = p;
        }
    }
}

per_cpu! {
    /// The product over the blocks, in the packed order: `z = Ã·v`, for
    /// [`Packed::product`]; compiled for each CPU as a whole, so that a run costs no
    /// dispatch of its own.
    fn blocks_product(blocks: &[Block], runs: &[Run], values: &[f64], v: &[f64], z: &mut [f64]) {
        blocks_product_body(blocks, runs, values, v, z)
    }
}

#[inline(always)]
fn blocks_product_body(blocks: &[Block], runs: &[Run], values: &[f64], v: &[f64], z: &mut [f64]) {
    for block in blocks {
        let (i0, n) = (block.start, block.rows);
        let mut acc = [0.0; ROWS];
        for run in &runs[block.first..block.last] {
            let cols = run.col..run.col + run.len;
            let d = run_product(
                &values[run.offset..],
                n,
                &v[i0..i0 + n],
                &v[cols.clone()],
                &mut z[cols],
            );
            for (a, d) in acc.iter_mut().zip(d) {
                *a += d;
            }
        }
        let diag = &values[block.diagonal..block.diagonal + n * n];
        for l in 0..n {
            let i = i0 + l;
            for c in 0..l {
                let aic = diag[l * n + c];
                acc[l] += aic * v[i0 + c];
                acc[c] += aic * v[i];
            }
            acc[l] += diag[l * n + l] * v[i];
        }
        z[i0..i0 + n].copy_from_slice(&acc[..n]);
    }
}

/// One run of a block of `n` rows ([`ROWS`] or 1) stored tiled from the start of
/// `stored`: the rows' products with `x` (the first `n` of the result), and
/// `y ← y + Σ_k s_k·r_k`.
#[inline(always)]
fn run_product(stored: &[f64], n: usize, s: &[f64], x: &[f64], y: &mut [f64]) -> [f64; ROWS] {
    let len = x.len();
    let stored = &stored[..n * len];
    let (tiles, tail) = stored.split_at(n * (len / TILE * TILE));
    let (tiles, _) = tiles.as_chunks::<TILE>();
    if n == ROWS {
        let s: [f64; ROWS] = std::array::from_fn(|l| s[l]);
        dots_and_axpy(tiles, tail, x, s, y)
    } else {
        let [d] = dots_and_axpy(tiles, tail, x, [s[0]], y);
        let mut out = [0.0; ROWS];
        out[0] = d;
        out
    }
}

#[cfg(test)]
mod tests;
