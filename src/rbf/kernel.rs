//! The radial basis function and the few dense-vector kernels the trainer runs on.
//!
//! A hidden neuron of MATLAB's `newrb` outputs `radbas(b·‖x − c‖) = exp(−(b·‖x − c‖)²)`
//! (`radbas(n) = exp(−n²)`), with one bias `b = sqrt(−ln 0.5)/spread` shared by all
//! neurons, so that a neuron outputs exactly 0.5 at distance `spread` from its centre.
//! fogcal evaluates it as `exp(−b²·‖x − c‖²)`, which is the same function without the
//! square root; the trainer, [`RbfModel::predict`](super::RbfModel::predict) and the
//! exported C code all use this one form, so a trained network reproduces its own
//! training outputs bit for bit.
//!
//! The loops here have a fixed summation order (eight interleaved partial sums, then a
//! fixed pairwise combination) so results are bitwise reproducible, and they are
//! written so that the compiler vectorises them.
//!
//! The kernels that the trainer spends its time in ([`dot`], [`dots`],
//! [`sub_combination`], and [`dots_and_axpy`] inside the per-step product) are also
//! compiled for AVX2 and for AVX-512, the copy for the running CPU chosen at run time
//! (`multiversion`; its AVX-512 copy asks for the Ice Lake / Zen 4 feature set, and
//! older AVX-512 CPUs take the AVX2 one). Every copy performs the same IEEE operations
//! in the same order (Rust never fuses a multiply and an add unless asked), so a fit
//! gives bitwise the same network on any x86-64 CPU; the wider registers only do more
//! of them at once. The copies' bodies are the `*_body` functions, which the tests
//! compare with the dispatched copies bit for bit.

use multiversion::multiversion;

use super::pages::PagedVec;

/// Compiles each wrapped function for AVX-512 (the Ice Lake / Zen 4 set) and AVX2 as
/// well as for baseline x86-64, the copy chosen at run time (see the module docs): the
/// kernels here, and the per-step product that inlines [`dots_and_axpy`].
macro_rules! per_cpu {
    ($($kernel:item)*) => {
        $(
            #[multiversion(targets("x86_64+avx2+avx512f+avx512vl+fma", "x86_64+avx2+fma"))]
            $kernel
        )*
    };
}
pub(super) use per_cpu;

/// `b = sqrt(−ln 0.5)/spread`: the shared neuron bias of MATLAB's `newrb`
/// (`spread` in the network's input units; output 0.5 at that distance).
pub fn bias_from_spread(spread: f64) -> f64 {
    (-(0.5f64.ln())).sqrt() / spread
}

/// One neuron's output `exp(−b²·d²)` for a squared distance `dist2` and `b2 = b²`.
#[inline]
pub fn radbas_sq(b2: f64, dist2: f64) -> f64 {
    (-(b2 * dist2)).exp()
}

/// Squared Euclidean distance between two network inputs.
#[inline]
pub fn dist2(x: [f64; 2], c: [f64; 2]) -> f64 {
    let d0 = x[0] - c[0];
    let d1 = x[1] - c[1];
    d0 * d0 + d1 * d1
}

/// The symmetric kernel matrix `A[i][j] = exp(−b²‖x_i − x_j‖²)`, row-major `Q×Q`
/// (in huge pages when large: the `pages` module).
///
/// Column `j` is candidate neuron `j`'s output over the training inputs; since the
/// candidates are the training inputs themselves the matrix is symmetric, and the
/// upper triangle is mirrored so that it is so bitwise.
pub fn kernel_matrix(x: &[[f64; 2]], b: f64) -> PagedVec<f64> {
    let q = x.len();
    let b2 = b * b;
    let mut a = PagedVec::zeroed(q * q);
    for (i, row) in a.chunks_exact_mut(q.max(1)).enumerate() {
        row[i] = 1.0;
        for (j, v) in row.iter_mut().enumerate().skip(i + 1) {
            *v = radbas_sq(b2, dist2(x[i], x[j]));
        }
    }
    // Mirror the upper triangle tile by tile, so both sides of a tile stay in cache.
    const MIRROR: usize = 64;
    for i0 in (0..q).step_by(MIRROR) {
        for j0 in (0..=i0).step_by(MIRROR) {
            for i in i0..(i0 + MIRROR).min(q) {
                for j in j0..(j0 + MIRROR).min(i) {
                    a[i * q + j] = a[j * q + i];
                }
            }
        }
    }
    a
}

per_cpu! {
    /// `Σ a_i·b_i` over the common length, in a fixed order (see the module docs).
    pub fn dot(a: &[f64], b: &[f64]) -> f64 {
        dot_body(a, b)
    }
}

#[inline(always)]
fn dot_body(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (ca, ra) = a[..n].as_chunks::<8>();
    let (cb, rb) = b[..n].as_chunks::<8>();
    let mut acc = [0.0f64; 8];
    for (x, y) in ca.iter().zip(cb) {
        for l in 0..8 {
            acc[l] += x[l] * y[l];
        }
    }
    let mut s = sum8(acc);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// How many vectors the blocked kernels ([`dots`], [`sub_combination`]) take at a
/// time: eight concurrent memory streams keep a core's memory bandwidth busy (about
/// 1.8× the throughput of one stream at a time once the kernel matrix is out of cache).
pub const BLOCK: usize = 8;

per_cpu! {
    /// `[r_k·v for each k]` for a block of rows, each at least as long as `v`: each is
    /// bitwise `dot(r_k, v)`, the block's rows read together.
    pub fn dots<const N: usize>(rows: [&[f64]; N], v: &[f64]) -> [f64; N] {
        dots_body(rows, v)
    }
}

#[inline(always)]
fn dots_body<const N: usize>(rows: [&[f64]; N], v: &[f64]) -> [f64; N] {
    let (vc, vr) = v.as_chunks::<8>();
    let m = vc.len();
    let rc: [&[[f64; 8]]; N] = rows.map(|r| &r.as_chunks::<8>().0[..m]);
    let mut acc = [[0.0f64; 8]; N];
    for (c, x) in vc.iter().enumerate() {
        for k in 0..N {
            let r = &rc[k][c];
            for l in 0..8 {
                acc[k][l] += r[l] * x[l];
            }
        }
    }
    let mut out = acc.map(sum8);
    for (i, x) in vr.iter().enumerate() {
        for k in 0..N {
            out[k] += rows[k][8 * m + i] * x;
        }
    }
    out
}

/// The fixed pairwise sum of eight partial sums that every kernel here ends with.
#[inline(always)]
fn sum8(acc: [f64; 8]) -> f64 {
    ((acc[0] + acc[4]) + (acc[2] + acc[6])) + ((acc[1] + acc[5]) + (acc[3] + acc[7]))
}

/// Width of a tile of [`dots_and_axpy`]: eight consecutive entries of one row.
pub const TILE: usize = 8;

/// For a block of `N` rows `r_k` of `y.len()` entries each, stored tiled: `[r_k·x]`,
/// each bitwise `dot(r_k, x)`, and `y ← y + Σ_k s_k·r_k` (the block's terms summed
/// first, in order), in one pass over the rows.
///
/// The storage is one contiguous stream, so a short block is read at full speed:
/// `tiles` holds, for each full [`TILE`] of columns in turn, the `N` rows' entries of
/// that tile one row after the other (`tiles[c·N + k]` is row `k`'s tile `c`), and
/// `tail` the rows' last `y.len() mod TILE` entries, row by row.
///
/// It has no CPU copies of its own: it is inlined into those of the product that
/// calls it (`Packed::product`, in the `product` module).
#[inline(always)]
pub fn dots_and_axpy<const N: usize>(
    tiles: &[[f64; TILE]],
    tail: &[f64],
    x: &[f64],
    s: [f64; N],
    y: &mut [f64],
) -> [f64; N] {
    let n = y.len();
    let (xc, xr) = x[..n].as_chunks::<TILE>();
    let (yc, yr) = y.as_chunks_mut::<TILE>();
    let rem = xr.len();
    debug_assert!(tiles.len() == xc.len() * N && tail.len() == rem * N);
    let mut acc = [[0.0f64; TILE]; N];
    for ((tile, xv), yv) in tiles.chunks_exact(N).zip(xc).zip(yc.iter_mut()) {
        let mut t = [0.0f64; TILE];
        for k in 0..N {
            let r = tile[k];
            for l in 0..TILE {
                acc[k][l] += r[l] * xv[l];
                t[l] += r[l] * s[k];
            }
        }
        for l in 0..TILE {
            yv[l] += t[l];
        }
    }
    let mut out = acc.map(sum8);
    for (i, (&xl, yl)) in xr.iter().zip(yr.iter_mut()).enumerate() {
        let mut t = 0.0;
        for k in 0..N {
            let r = tail[k * rem + i];
            out[k] += r * xl;
            t += r * s[k];
        }
        *yl += t;
    }
    out
}

per_cpu! {
    /// `y ← y − Σ_k c_k·x_k` for a block of vectors, each at least as long as `y`; the
    /// block's terms are summed first, in order, then subtracted.
    pub fn sub_combination<const N: usize>(y: &mut [f64], c: [f64; N], xs: [&[f64]; N]) {
        sub_combination_body(y, c, xs)
    }
}

#[inline(always)]
fn sub_combination_body<const N: usize>(y: &mut [f64], c: [f64; N], xs: [&[f64]; N]) {
    let n = y.len();
    let xs = xs.map(|x| &x[..n]);
    for (i, yi) in y.iter_mut().enumerate() {
        let mut s = 0.0;
        for k in 0..N {
            s += c[k] * xs[k][i];
        }
        *yi -= s;
    }
}

/// `y ← y − alpha·x` over the common length.
#[inline]
pub fn sub_scaled(y: &mut [f64], alpha: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi -= alpha * xi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_neuron_outputs_one_half_at_a_distance_of_one_spread() {
        for spread in [0.01, 0.96, 3.0, 250.0] {
            let b = bias_from_spread(spread);
            let out = radbas_sq(b * b, dist2([spread, 0.0], [0.0, 0.0]));
            assert_relative_eq!(out, 0.5, max_relative = 1e-14);
            // MATLAB's literal form radbas(dist·b) = exp(−(b·dist)²) agrees.
            let matlab = (-(b * spread).powi(2)).exp();
            assert_relative_eq!(out, matlab, max_relative = 1e-14);
        }
    }

    #[test]
    fn the_kernel_matrix_is_symmetric_with_a_unit_diagonal() {
        let x = [[0.0, 0.0], [1.0, 0.5], [-0.3, 2.0]];
        let a = kernel_matrix(&x, 0.7);
        for i in 0..3 {
            assert_eq!(a[i * 3 + i], 1.0);
            for j in 0..3 {
                assert_eq!(a[i * 3 + j].to_bits(), a[j * 3 + i].to_bits());
            }
        }
        let expected = (-(0.49f64) * (1.0 + 0.25)).exp();
        assert_relative_eq!(a[1], expected, max_relative = 1e-15);
    }

    #[test]
    fn the_blocked_kernels_agree_with_one_vector_at_a_time() {
        for n in [0, 1, 2, 7, 16, 33] {
            let v: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin()).collect();
            let rows: Vec<Vec<f64>> = (0..3)
                .map(|k| (0..n).map(|i| (i as f64 * 0.2 + k as f64).cos()).collect())
                .collect();
            let d = dots([&rows[0][..], &rows[1][..], &rows[2][..]], &v);
            let mut y = v.clone();
            sub_combination(
                &mut y,
                [0.5, -2.0, 3.0],
                [&rows[0][..], &rows[1][..], &rows[2][..]],
            );
            for k in 0..3 {
                assert_eq!(
                    d[k].to_bits(),
                    dot(&rows[k], &v).to_bits(),
                    "n {n}, row {k}"
                );
            }
            for i in 0..n {
                let e = v[i] - 0.5 * rows[0][i] + 2.0 * rows[1][i] - 3.0 * rows[2][i];
                assert_relative_eq!(y[i], e, epsilon = 1e-13);
            }
        }
    }

    /// Equal-length rows in the tiled storage of [`dots_and_axpy`].
    fn tiled<T: Copy, const N: usize>(rows: [&[T]; N]) -> (Vec<[T; TILE]>, Vec<T>) {
        let n = rows.first().map_or(0, |r| r.len());
        let full = n / TILE * TILE;
        let mut tiles = Vec::new();
        for c in (0..full).step_by(TILE) {
            for row in rows {
                tiles.push(std::array::from_fn(|l| row[c + l]));
            }
        }
        let tail = rows
            .iter()
            .flat_map(|row| row[full..].iter().copied())
            .collect();
        (tiles, tail)
    }

    /// `y`, which started as `y_i = i`, is bitwise `i + Σ_k rows[k][i]·s[k]` (the
    /// terms summed from zero, in row order).
    fn assert_update(y: &[f64], rows: &[Vec<f64>], s: [f64; 8], what: &str) {
        for (i, yi) in y.iter().enumerate() {
            let terms = (0..8).fold(0.0, |t, k| t + rows[k][i] * s[k]);
            assert_eq!(yi.to_bits(), (i as f64 + terms).to_bits(), "{what}, {i}");
        }
    }

    #[test]
    fn the_block_kernels_give_bitwise_the_one_row_results() {
        // Each of a block's products is exactly `dot` of its row; the update adds each
        // column's terms in row order, from zero.
        for n in [0, 1, 5, 8, 9, 16, 23, 64, 70] {
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin()).collect();
            let rows: Vec<Vec<f64>> = (0..8)
                .map(|k| {
                    (0..n)
                        .map(|i| ((i * 3 + k) as f64 * 0.7).cos() * 1e-3)
                        .collect()
                })
                .collect();
            let r: [&[f64]; 8] = std::array::from_fn(|k| &rows[k][..]);
            let s: [f64; 8] = std::array::from_fn(|k| 0.1 * k as f64 - 0.35);
            let each_dot = r.map(|row| dot(row, &x).to_bits());
            assert_eq!(dots(r, &x).map(f64::to_bits), each_dot, "dots, n {n}");
            let (tiles, tail) = tiled(r);
            let mut y: Vec<f64> = (0..n).map(|i| i as f64).collect();
            let d = dots_and_axpy(&tiles, &tail, &x, s, &mut y);
            assert_eq!(d.map(f64::to_bits), each_dot, "dots_and_axpy, n {n}");
            assert_update(&y, &rows, s, &format!("axpy, n {n}"));
            // A block of one row, as the triangle's last rows are.
            let (tiles, tail) = tiled([r[2]]);
            let mut y1 = vec![0.5; n];
            let [d1] = dots_and_axpy(&tiles, &tail, &x, [s[2]], &mut y1);
            assert_eq!(d1.to_bits(), each_dot[2], "one row, n {n}");
            for (i, yi) in y1.iter().enumerate() {
                assert_eq!(yi.to_bits(), (0.5 + (0.0 + rows[2][i] * s[2])).to_bits());
            }
        }
    }

    #[test]
    fn the_dispatched_kernels_are_bitwise_their_baseline_bodies() {
        // On a CPU with AVX2 or AVX-512 the dispatched copies run wider instructions;
        // they must still round exactly as the baseline x86-64 code does.
        let value = |i: usize, k: usize| {
            ((i * 7 + k * 13) as f64 * 0.37).sin() * 1e3f64.powf((i % 5) as f64 - 2.0)
        };
        for n in [0, 1, 2, 3, 7, 8, 9, 15, 16, 17, 31, 64, 101] {
            let v: Vec<f64> = (0..n).map(|i| value(i, 0)).collect();
            let rows: Vec<Vec<f64>> = (1..=8)
                .map(|k| (0..n).map(|i| value(i, k)).collect())
                .collect();
            let r: [&[f64]; 8] = std::array::from_fn(|k| &rows[k][..]);
            let s: [f64; 8] = std::array::from_fn(|k| value(k, 9));
            assert_eq!(
                dot(&v, &rows[0]).to_bits(),
                dot_body(&v, &rows[0]).to_bits(),
                "dot, n {n}"
            );
            let bits = |a: [f64; 8]| a.map(f64::to_bits);
            let slice_bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(dots(r, &v)), bits(dots_body(r, &v)), "dots, n {n}");
            let (mut y, mut y_body) = (v.clone(), v.clone());
            sub_combination(&mut y, s, r);
            sub_combination_body(&mut y_body, s, r);
            assert_eq!(
                slice_bits(&y),
                slice_bits(&y_body),
                "sub_combination, n {n}"
            );
        }
    }

    #[test]
    fn dot_agrees_with_a_plain_sum_for_every_remainder_length() {
        for n in 0..27 {
            let a: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.11).cos()).collect();
            let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert_relative_eq!(dot(&a, &b), plain, epsilon = 1e-13);
        }
    }
}
