//! The selection's one large product per step, `z = A·q`, with the kernel matrix
//! stored for it: lower triangle only, training inputs in a spatial order, and the
//! negligible entries left out.
//!
//! A Gaussian kernel entry falls below any fixed level a few spreads away from the
//! centre, so at the spreads where selections run to hundreds of neurons most of `A`
//! is numerically zero. Entries below `τ = ε/(2·√Q)` ([`threshold`]) are skipped:
//! whatever they are, the skipped part of any product `g_jᵀq` with a unit `q` is at
//! most `τ·Σ|q_i| ≤ τ·√Q = ε/2` ([`SKIPPED_ERROR`], by Cauchy–Schwarz), a quarter of the rounding
//! error the selection already allows a product of a kernel row (`2ε·‖g_j‖`,
//! `‖g_j‖ ≥ 1`). When the triangle is large ([`NARROW_FROM_ENTRIES`]), the kept
//! entries of at most `2²⁴·τ` are stored in single precision ([`SINGLE_RANGE`]):
//! rounding one to `f32` moves it by at most `τ` too, and it halves their bytes. Each entry of the triangle is stored once and serves both of its
//! mirror images, so this is the product with one symmetric matrix within `τ` of `A`
//! entrywise, and the bound above holds as it is.
//!
//! For the kept entries to be contiguous the inputs are ordered in strips: by strip
//! of the first coordinate (width a sixth of the distance beyond which entries are
//! skipped), then by the second coordinate. Rows go in blocks of [`ROWS`]; for each
//! block the columns left of it where any of its rows has an entry of at least `τ`
//! form a few long runs (one per nearby strip), and the block's rows are packed run
//! by run. Within a run they are tiled ([`dots_and_axpy`]): eight columns of the first
//! row, the same eight of the second, and so on, so a run is one contiguous stream
//! rather than eight short ones, and a product streams one compact array at the
//! memory's full speed. A run's stretches whose every column may be single precision
//! (its two ends, mostly) are runs of their own in the single-precision array. At
//! wide spreads nothing is skipped or narrowed and this is the plain lower-triangle
//! product in another order.
//!
//! The bytes matter more than their count suggests: the product shares the cache
//! with the basis vectors that each step reads twice, and at 3,000 points neither
//! fits next to the other. Narrowing the small entries takes the triangle of the
//! 3,000-point benchmark from 13.6 to 11.5 MB.
//!
//! The order of every operation is fixed by the inputs alone, so products, and so
//! fits, are bitwise reproducible.

use super::kernel::{TILE, dots_and_axpy, per_cpu};
use super::pages::PagedVec;
use multiversion::multiversion;

/// Rows per block.
pub const ROWS: usize = 8;

/// The most the skipped entries change a product with a unit vector: `ε/2`.
pub const SKIPPED_ERROR: f64 = f64::EPSILON / 2.0;

/// The level below which the entries of a `Q×Q` kernel matrix are skipped,
/// `τ = ε/(2·√Q)`, so that `τ·√Q` is [`SKIPPED_ERROR`].
pub fn threshold(q: usize) -> f64 {
    SKIPPED_ERROR / (q.max(1) as f64).sqrt()
}

/// Entries of at most `τ` times this, `2²⁴`, are stored in single precision: rounding
/// one to `f32` (relative error at most `2⁻²⁴`) moves it by at most `τ`, no more than
/// skipping an entry below `τ` does.
pub const SINGLE_RANGE: f64 = 16_777_216.0;

/// Entries are narrowed only when the lower triangle has more than this many (8 MiB
/// of `f64`, from 1,449 training points on). A smaller triangle shares the cache with
/// the basis without crowding it out; the product is then not limited by its bytes,
/// and the extra runs cost more than the narrowing saves. At spread 0.1, narrowed fits
/// of 135 and 1,000 points took about 12 % and 3–13 % longer; of 3,000 points, 2–27 %
/// less (the benchmarks, measured in alternation with the unnarrowed build).
pub const NARROW_FROM_ENTRIES: usize = 1 << 20;

/// A stretch of a run whose every column is within [`SINGLE_RANGE`] is stored in single
/// precision only when it is at least this many columns long, so runs are not cut
/// into slivers.
const SINGLE_MIN: usize = TILE;

/// Gaps of at most this many skippable columns inside a run are kept, so runs stay
/// long.
const BRIDGE: usize = 8;

/// Strips per skip distance (see the module docs).
const STRIPS_PER_REACH: f64 = 6.0;

/// A run of kept columns of one block: `len` columns from `col` (in the packed
/// order), the block's rows stored tiled from `offset` in [`Packed`]'s `values`, or
/// in its `singles` when `single`.
#[derive(Clone, Copy, Debug)]
struct Run {
    col: usize,
    len: usize,
    offset: usize,
    single: bool,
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
    /// The double-precision runs and the diagonal squares.
    values: PagedVec<f64>,
    /// The single-precision runs.
    singles: PagedVec<f32>,
    /// `q` and `z` in the packed order.
    v: Vec<f64>,
    z: Vec<f64>,
}

impl Packed {
    /// Pack the symmetric `Q×Q` kernel matrix `a` (row-major) of inputs `x` with
    /// shared bias `b`.
    pub fn new(a: &[f64], x: &[[f64; 2]], b: f64) -> Self {
        let q = x.len();
        Self::with_narrowing(a, x, b, q * (q + 1) / 2 > NARROW_FROM_ENTRIES)
    }

    /// [`Packed::new`], with the small entries stored in single precision or not.
    fn with_narrowing(a: &[f64], x: &[[f64; 2]], b: f64, narrow: bool) -> Self {
        let q = x.len();
        debug_assert_eq!(a.len(), q * q);
        let threshold = threshold(q);
        // Not narrowed: no entry is below a negative level.
        let single_level = if narrow {
            threshold * SINGLE_RANGE
        } else {
            -1.0
        };
        let order = strip_order(x, b, threshold);
        let mut blocks = Vec::new();
        let mut runs = Vec::new();
        // Room for every entry a block could keep (reserved, not touched), so the
        // packing never copies what it has packed.
        let full: usize = block_rows(q)
            .map(|(start, rows)| rows * (start + rows))
            .sum();
        let mut values = PagedVec::with_capacity(full);
        let mut singles = PagedVec::with_capacity(if narrow { full } else { 0 });
        let mut needed = Vec::with_capacity(q);
        let mut small = Vec::with_capacity(q);
        for (start, rows) in block_rows(q) {
            // The block's rows of `A`, by training index.
            let row: Vec<&[f64]> = order[start..start + rows]
                .iter()
                .map(|&i| &a[i * q..(i + 1) * q])
                .collect();
            needed.clear();
            needed.extend(
                order[..start]
                    .iter()
                    .map(|&c| row.iter().any(|r| r[c] >= threshold)),
            );
            let first = runs.len();
            for (col, len) in kept_runs(&needed) {
                small.clear();
                small.extend(
                    order[col..col + len]
                        .iter()
                        .map(|&c| row.iter().all(|r| r[c] <= single_level)),
                );
                for (start, len, single) in precision_runs(&small) {
                    let col = col + start;
                    let cols = &order[col..col + len];
                    let offset = if single {
                        pack_tiled(&mut singles, cols, &row, |a| a as f32)
                    } else {
                        pack_tiled(&mut values, cols, &row, |a| a)
                    };
                    runs.push(Run {
                        col,
                        len,
                        offset,
                        single,
                    });
                }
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
            singles,
            v: vec![0.0; q],
            z: vec![0.0; q],
        }
    }

    /// Fraction of the lower triangle left of the diagonal blocks that is stored.
    #[cfg(test)]
    pub fn density(&self) -> f64 {
        let diagonal: usize = self.blocks.iter().map(|b| b.rows * b.rows).sum();
        let left: usize = self.blocks.iter().map(|b| b.start * b.rows).sum();
        if left == 0 {
            return 1.0;
        }
        (self.values.len() + self.singles.len() - diagonal) as f64 / left as f64
    }

    /// Fraction of the stored entries left of the diagonal blocks that are single
    /// precision.
    #[cfg(test)]
    pub fn single_fraction(&self) -> f64 {
        let diagonal: usize = self.blocks.iter().map(|b| b.rows * b.rows).sum();
        let stored = self.values.len() + self.singles.len() - diagonal;
        if stored == 0 {
            return 0.0;
        }
        self.singles.len() as f64 / stored as f64
    }

    /// `z = Ã·v` by training index, `Ã` the kept part of `A` (see the module docs).
    pub fn product(&mut self, v: &[f64], z: &mut [f64]) {
        let q = self.order.len();
        debug_assert!(v.len() == q && z.len() >= q);
        for (p, &i) in self.v.iter_mut().zip(&self.order) {
            *p = v[i];
        }
        let stored = Stored {
            values: &self.values,
            singles: &self.singles,
        };
        blocks_product(&self.blocks, &self.runs, stored, &self.v, &mut self.z);
        for (&p, &i) in self.z.iter().zip(&self.order) {
            z[i] = p;
        }
    }
}

/// The stored entries, for the per-CPU product.
#[derive(Clone, Copy)]
struct Stored<'a> {
    values: &'a [f64],
    singles: &'a [f32],
}

per_cpu! {
    /// The product over the blocks, in the packed order: `z = Ã·v`, for
    /// [`Packed::product`]; compiled for each CPU as a whole, so that a run costs no
    /// dispatch of its own.
    fn blocks_product(blocks: &[Block], runs: &[Run], stored: Stored<'_>, v: &[f64], z: &mut [f64]) {
        blocks_product_body(blocks, runs, stored, v, z)
    }
}

#[inline(always)]
fn blocks_product_body(
    blocks: &[Block],
    runs: &[Run],
    stored: Stored<'_>,
    v: &[f64],
    z: &mut [f64],
) {
    for block in blocks {
        let (i0, n) = (block.start, block.rows);
        let mut acc = [0.0; ROWS];
        for run in &runs[block.first..block.last] {
            let cols = run.col..run.col + run.len;
            let d = if run.single {
                run_product(
                    &stored.singles[run.offset..],
                    n,
                    &v[i0..i0 + n],
                    &v[cols.clone()],
                    &mut z[cols],
                )
            } else {
                run_product(
                    &stored.values[run.offset..],
                    n,
                    &v[i0..i0 + n],
                    &v[cols.clone()],
                    &mut z[cols],
                )
            };
            for (a, d) in acc.iter_mut().zip(d) {
                *a += d;
            }
        }
        let diag = &stored.values[block.diagonal..block.diagonal + n * n];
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
fn run_product<T: Copy + Into<f64>>(
    stored: &[T],
    n: usize,
    s: &[f64],
    x: &[f64],
    y: &mut [f64],
) -> [f64; ROWS] {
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

/// Append the entries of `rows` at columns `cols` tiled for [`dots_and_axpy`] (each
/// full tile of columns, row after row, then the rows' last columns, row after row),
/// converted by `convert`; returns where they start.
fn pack_tiled<T: bytemuck::Pod>(
    out: &mut PagedVec<T>,
    cols: &[usize],
    rows: &[&[f64]],
    convert: impl Fn(f64) -> T,
) -> usize {
    let offset = out.len();
    let (tiles, tail) = cols.as_chunks::<TILE>();
    for tile in tiles {
        for r in rows {
            out.extend(tile.iter().map(|&c| convert(r[c])));
        }
    }
    for r in rows {
        out.extend(tail.iter().map(|&c| convert(r[c])));
    }
    offset
}

/// A run's columns split by precision, `(start, len, single)` in order: stretches of
/// at least [`SINGLE_MIN`] columns that may be single precision (`small`) are, the
/// rest is double precision.
fn precision_runs(small: &[bool]) -> Vec<(usize, usize, bool)> {
    let mut out: Vec<(usize, usize, bool)> = Vec::new();
    let mut push = |start: usize, len: usize, single: bool| match out.last_mut() {
        Some((_, l, s)) if *s == single => *l += len,
        _ if len > 0 => out.push((start, len, single)),
        _ => {}
    };
    let mut c = 0;
    while c < small.len() {
        let end = small[c..]
            .iter()
            .position(|&s| s != small[c])
            .map_or(small.len(), |p| c + p);
        push(c, end - c, small[c] && end - c >= SINGLE_MIN);
        c = end;
    }
    out
}

/// The blocks of a `q`-row triangle, `(first row, rows)`: [`ROWS`] rows each, then
/// single rows for the remainder.
fn block_rows(q: usize) -> impl Iterator<Item = (usize, usize)> {
    let full = q / ROWS * ROWS;
    (0..full)
        .step_by(ROWS)
        .map(|start| (start, ROWS))
        .chain((full..q).map(|start| (start, 1)))
}

/// Training indices in strip order: strips of the first coordinate a sixth of the
/// distance at which an entry falls below `threshold` wide, then the second
/// coordinate, then the index (so the order is total and fixed by the inputs).
fn strip_order(x: &[[f64; 2]], b: f64, threshold: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    let lo = x.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let hi = x.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
    // exp(−b²r²) = threshold at r = sqrt(−ln threshold)/b.
    let reach = (-threshold.ln()).sqrt() / b;
    let width = reach / STRIPS_PER_REACH;
    let strips = (hi - lo) / width;
    // One strip when the inputs fit in one, or the width is not usable.
    let strip = |p: &[f64; 2]| -> u64 {
        if strips.is_finite() && strips >= 1.0 && strips < x.len() as f64 {
            ((p[0] - lo) / width) as u64
        } else {
            0
        }
    };
    order.sort_by(|&i, &j| {
        strip(&x[i])
            .cmp(&strip(&x[j]))
            .then(x[i][1].total_cmp(&x[j][1]))
            .then(i.cmp(&j))
    });
    order
}

/// Runs `(start, len)` of `true` in `needed`, gaps of at most [`BRIDGE`] bridged.
fn kept_runs(needed: &[bool]) -> Vec<(usize, usize)> {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (c, _) in needed.iter().enumerate().filter(|(_, n)| **n) {
        match runs.last_mut() {
            Some((s, len)) if c - (*s + *len) <= BRIDGE => *len = c + 1 - *s,
            _ => runs.push((c, 1)),
        }
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::kernel::{bias_from_spread, kernel_matrix};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn points(n: usize, seed: u64) -> Vec<[f64; 2]> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)])
            .collect()
    }

    /// The full product, every entry, summed plainly.
    fn full_product(a: &[f64], v: &[f64]) -> Vec<f64> {
        let q = v.len();
        (0..q)
            .map(|i| (0..q).map(|c| a[i * q + c] * v[c]).sum())
            .collect()
    }

    #[test]
    fn the_packed_product_is_the_full_product_within_the_skip_bound() {
        // Narrow spreads skip most of A, wide ones nothing; sizes cover tail rows.
        for (n, spread) in [
            (0, 0.1),
            (1, 0.1),
            (7, 0.5),
            (9, 0.05),
            (300, 0.1),
            (301, 3.0),
        ] {
            let x = points(n, n as u64);
            let b = bias_from_spread(spread);
            let a = kernel_matrix(&x, b);
            for narrow in [false, true] {
                let mut packed = Packed::with_narrowing(&a, &x, b, narrow);
                let mut rng = ChaCha8Rng::seed_from_u64(99);
                let mut v: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
                let norm = v
                    .iter()
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt()
                    .max(f64::MIN_POSITIVE);
                v.iter_mut().for_each(|x| *x /= norm);
                let mut z = vec![f64::NAN; n];
                packed.product(&v, &mut z);
                let full = full_product(&a, &v);
                for i in 0..n {
                    let row_norm = (0..n).map(|c| a[i * n + c].powi(2)).sum::<f64>().sqrt();
                    // Rounding of the two sums plus the skipped part (at most ε/2).
                    let tolerance = 4.0 * n as f64 * f64::EPSILON * row_norm + SKIPPED_ERROR;
                    assert!(
                        (z[i] - full[i]).abs() <= tolerance,
                        "n {n}, spread {spread}, narrow {narrow}, row {i}: {} against {}",
                        z[i],
                        full[i]
                    );
                }
            }
        }
    }

    #[test]
    fn the_dispatched_product_is_bitwise_its_baseline_body() {
        // On a CPU with AVX2 or AVX-512 the product runs wider instructions; it must
        // still round exactly as the baseline x86-64 code does. Narrow and wide
        // spreads give short and long runs; 203 rows end in single-row blocks.
        // Narrowed at spread 0.1, the product also reads single-precision runs.
        for (n, spread, narrow) in [
            (203, 0.1, false),
            (203, 2.0, false),
            (64, 0.3, false),
            (203, 0.1, true),
        ] {
            let x = points(n, 11);
            let b = bias_from_spread(spread);
            let packed = Packed::with_narrowing(&kernel_matrix(&x, b), &x, b, narrow);
            assert_eq!(packed.singles.is_empty(), !narrow);
            let mut rng = ChaCha8Rng::seed_from_u64(5);
            let v: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
            let (mut z, mut z_body) = (vec![0.0; n], vec![0.0; n]);
            let p = &packed;
            let stored = Stored {
                values: &p.values,
                singles: &p.singles,
            };
            blocks_product(&p.blocks, &p.runs, stored, &v, &mut z);
            blocks_product_body(&p.blocks, &p.runs, stored, &v, &mut z_body);
            let bits = |z: &[f64]| z.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&z), bits(&z_body), "n {n}, spread {spread}");
        }
    }

    #[test]
    fn narrow_spreads_store_a_fraction_of_the_triangle_and_wide_ones_all_of_it() {
        let x = points(2_000, 5);
        let narrow = bias_from_spread(0.1);
        let packed = Packed::new(&kernel_matrix(&x, narrow), &x, narrow);
        // Entries above τ lie within about 0.77 of a point in a 2×2 square: about a
        // third of the pairs, and the runs add their margins.
        assert!(packed.density() < 0.6, "density {}", packed.density());
        // Entries down to τ·2²⁴ (3.4e-11 here) lie beyond about 0.59 of a point, so
        // a good part of what is kept is single precision.
        assert!(
            packed.single_fraction() > 0.25,
            "single precision {}",
            packed.single_fraction()
        );
        let wide = bias_from_spread(3.0);
        let packed = Packed::new(&kernel_matrix(&x, wide), &x, wide);
        assert_eq!(packed.density(), 1.0);
        assert_eq!(packed.single_fraction(), 0.0);
        // A triangle that fits in cache next to the basis is all double precision.
        let few = points(1_000, 5);
        let packed = Packed::new(&kernel_matrix(&few, narrow), &few, narrow);
        assert!(packed.density() < 0.8, "density {}", packed.density());
        assert_eq!(packed.single_fraction(), 0.0);
    }

    #[test]
    fn stored_entries_are_exact_or_single_precision_within_the_threshold() {
        let x = points(600, 8);
        let b = bias_from_spread(0.1);
        let a = kernel_matrix(&x, b);
        let packed = Packed::with_narrowing(&a, &x, b, true);
        let (q, tau) = (x.len(), threshold(x.len()));
        let mut singles = 0;
        for block in &packed.blocks {
            let n = block.rows;
            for run in &packed.runs[block.first..block.last] {
                let full = run.len / TILE * TILE;
                let rem = run.len - full;
                for k in 0..n {
                    for c in 0..run.len {
                        // Where `pack_tiled` put row k's column c.
                        let at = if c < full {
                            run.offset + ((c / TILE) * n + k) * TILE + c % TILE
                        } else {
                            run.offset + n * full + k * rem + (c - full)
                        };
                        let (i, j) = (packed.order[block.start + k], packed.order[run.col + c]);
                        let exact = a[i * q + j];
                        if run.single {
                            singles += 1;
                            let stored = f64::from(packed.singles[at]);
                            assert!(exact <= tau * SINGLE_RANGE, "({i}, {j}) = {exact}");
                            assert!(
                                (stored - exact).abs() <= tau,
                                "({i}, {j}): {stored} for {exact}"
                            );
                        } else {
                            assert_eq!(packed.values[at].to_bits(), exact.to_bits(), "({i}, {j})");
                        }
                    }
                }
            }
        }
        assert_eq!(singles, packed.singles.len());
        assert!(singles > 0);
    }

    #[test]
    fn only_long_stretches_of_small_columns_become_single_precision() {
        let pattern = |spec: &[(bool, usize)]| -> Vec<bool> {
            spec.iter()
                .flat_map(|&(s, n)| std::iter::repeat_n(s, n))
                .collect()
        };
        let small = pattern(&[(true, 20), (false, 3), (true, 5), (false, 2), (true, 16)]);
        assert_eq!(
            precision_runs(&small),
            vec![(0, 20, true), (20, 10, false), (30, 16, true)]
        );
        let short = pattern(&[(false, 4), (true, SINGLE_MIN - 1), (false, 1)]);
        assert_eq!(precision_runs(&short), vec![(0, SINGLE_MIN + 4, false)]);
        assert_eq!(precision_runs(&[]), vec![]);
    }

    #[test]
    fn every_entry_left_out_is_below_the_threshold() {
        let x = points(500, 3);
        let b = bias_from_spread(0.08);
        let a = kernel_matrix(&x, b);
        let packed = Packed::new(&a, &x, b);
        // Recover the stored entries' positions and check all others.
        let q = x.len();
        let mut stored = vec![false; q * q];
        for block in &packed.blocks {
            for run in &packed.runs[block.first..block.last] {
                for l in 0..block.rows {
                    for c in run.col..run.col + run.len {
                        let (i, j) = (packed.order[block.start + l], packed.order[c]);
                        stored[i * q + j] = true;
                        stored[j * q + i] = true;
                    }
                }
            }
            for l in 0..block.rows {
                for c in 0..block.rows {
                    let (i, j) = (packed.order[block.start + l], packed.order[block.start + c]);
                    stored[i * q + j] = true;
                }
            }
        }
        let mut skipped = 0;
        for i in 0..q {
            for j in 0..q {
                if !stored[i * q + j] {
                    skipped += 1;
                    assert!(a[i * q + j] < threshold(q), "({i}, {j}) = {}", a[i * q + j]);
                }
            }
        }
        assert!(skipped > q * q / 4, "only {skipped} entries skipped");
    }
}
