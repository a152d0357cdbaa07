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

/// The symmetric kernel matrix `A[i][j] = exp(−b²‖x_i − x_j‖²)`, row-major `Q×Q`.
///
/// Column `j` is candidate neuron `j`'s output over the training inputs; since the
/// candidates are the training inputs themselves the matrix is symmetric, and the
/// upper triangle is mirrored so that it is so bitwise.
pub fn kernel_matrix(x: &[[f64; 2]], b: f64) -> Vec<f64> {
    let q = x.len();
    let b2 = b * b;
    let mut a = vec![0.0; q * q];
    for i in 0..q {
        a[i * q + i] = 1.0;
        for j in i + 1..q {
            let v = radbas_sq(b2, dist2(x[i], x[j]));
            a[i * q + j] = v;
            a[j * q + i] = v;
        }
    }
    a
}

/// `Σ a_i·b_i` over the common length, in a fixed order (see the module docs).
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (ca, ra) = a[..n].as_chunks::<8>();
    let (cb, rb) = b[..n].as_chunks::<8>();
    let mut acc = [0.0f64; 8];
    for (x, y) in ca.iter().zip(cb) {
        for l in 0..8 {
            acc[l] += x[l] * y[l];
        }
    }
    let mut s = ((acc[0] + acc[4]) + (acc[2] + acc[6])) + ((acc[1] + acc[5]) + (acc[3] + acc[7]));
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// How many vectors the blocked kernels ([`dots`], [`sub_combination`]) take at a
/// time: eight concurrent memory streams keep a core's memory bandwidth busy (about
/// 1.8× the throughput of one stream at a time once the kernel matrix is out of cache).
pub const BLOCK: usize = 8;

/// `[r_k·v for each k]` for a block of rows, each at least as long as `v`, with two
/// partial sums per row in a fixed order.
// Kept out of line: inlined into its callers the compiler has been seen to emit it
// unvectorised.
#[inline(never)]
pub fn dots<const N: usize>(rows: [&[f64]; N], v: &[f64]) -> [f64; N] {
    let (vc, vr) = v.as_chunks::<2>();
    let m = vc.len();
    let rc: [&[[f64; 2]]; N] = rows.map(|r| &r.as_chunks::<2>().0[..m]);
    let mut acc = [[0.0f64; 2]; N];
    for (c, x) in vc.iter().enumerate() {
        for k in 0..N {
            let r = rc[k][c];
            acc[k][0] += r[0] * x[0];
            acc[k][1] += r[1] * x[1];
        }
    }
    let mut out = [0.0; N];
    for k in 0..N {
        out[k] = acc[k][0] + acc[k][1];
        if let Some(&x) = vr.first() {
            out[k] += rows[k][2 * m] * x;
        }
    }
    out
}

/// For a block of rows `r_k` (each at least as long as `y`): `[r_k·x]`, two partial
/// sums per row as in [`dots`], and `y ← y + Σ_k s_k·r_k` (the block's terms summed
/// first, in order), in one pass over the rows.
#[inline(never)]
pub fn dots_and_axpy<const N: usize>(
    rows: [&[f64]; N],
    x: &[f64],
    s: [f64; N],
    y: &mut [f64],
) -> [f64; N] {
    let n = y.len();
    let (xc, xr) = x[..n].as_chunks::<2>();
    let m = xc.len();
    let (yc, yr) = y.as_chunks_mut::<2>();
    let rc: [&[[f64; 2]]; N] = rows.map(|r| &r[..n].as_chunks::<2>().0[..m]);
    let mut acc = [[0.0f64; 2]; N];
    for (c, (xv, yv)) in xc.iter().zip(yc.iter_mut()).enumerate() {
        let mut t = [0.0f64; 2];
        for k in 0..N {
            let r = rc[k][c];
            acc[k][0] += r[0] * xv[0];
            acc[k][1] += r[1] * xv[1];
            t[0] += r[0] * s[k];
            t[1] += r[1] * s[k];
        }
        yv[0] += t[0];
        yv[1] += t[1];
    }
    let mut out = [0.0; N];
    for k in 0..N {
        out[k] = acc[k][0] + acc[k][1];
    }
    if let (Some(&xl), Some(yl)) = (xr.first(), yr.first_mut()) {
        let mut t = 0.0;
        for k in 0..N {
            let r = rows[k][2 * m];
            out[k] += r * xl;
            t += r * s[k];
        }
        *yl += t;
    }
    out
}

/// `y ← y − Σ_k c_k·x_k` for a block of vectors, each at least as long as `y`; the
/// block's terms are summed first, in order, then subtracted.
#[inline(never)]
pub fn sub_combination<const N: usize>(y: &mut [f64], c: [f64; N], xs: [&[f64]; N]) {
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
                assert_relative_eq!(d[k], dot(&rows[k], &v), epsilon = 1e-13);
            }
            for i in 0..n {
                let e = v[i] - 0.5 * rows[0][i] + 2.0 * rows[1][i] - 3.0 * rows[2][i];
                assert_relative_eq!(y[i], e, epsilon = 1e-13);
            }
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
