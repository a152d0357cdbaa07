//! The crate's least-squares solver: the minimum-norm solution of any system, and
//! the one rank tolerance ([`RANK_TOL`]) that fogcal's regularised training and the
//! polynomial baseline share.
//!
//! When the chosen kernel columns and the bias column are not independent (always the
//! case with as many neurons as samples: `Q` equations, `Q + 1` unknowns), the
//! least-squares weights are not unique. fogcal then returns the one of least
//! Euclidean norm `‖[w; b2]‖`, the pseudo-inverse solution, computed by a complete
//! orthogonal decomposition (LAPACK `xGELSY`'s method): Householder QR with
//! column-norm pivoting `A·P = Q·[R11 R12; 0 R22]`, numerical rank `r` = the number of
//! diagonal entries `|R_ii| > τ·|R_00|` (`|R_00|`, the largest column norm, standing in
//! for `σ_max`; `τ` is [`RANK_TOL`], or for exact `newrb` MATLAB `pinv`'s
//! `max(m, n)·ε`, [`pinv_tol`]), then an LQ step on
//! `[R11 R12]` to find the shortest solution. (MATLAB's `newrb` solves with
//! `mrdivide`, which returns a basic solution with at most `r` non-zeros instead; its
//! residual is the same. nalgebra's SVD is not used: on some well-conditioned
//! matrices it returns factors that reproduce the matrix only to ~1e-5.)
//!
//! Column norms are recomputed, not downdated, at every pivot step, which keeps the
//! pivoting exact at O(m·n) per step, the same order as the elimination itself.

use nalgebra::DMatrix;

/// The rank tolerance, relative: a column whose part orthogonal to the columns before
/// it is at most `RANK_TOL` times its own norm (in the solver: times the largest
/// column norm) is numerically dependent on them.
///
/// Regularised RBF training never adds such a neuron (it stops with
/// [`StopReason::Rank`](super::StopReason::Rank)), its bias column passes the same test,
/// and the polynomial baseline counts its rank with it. At `1e-8 ≈ √ε` a coefficient
/// along the weakest accepted direction is still determined to about `ε/τ ≈ 2e-8`
/// relative; anything weaker would amplify rounding and measurement noise into
/// weights that only cancel each other.
pub const RANK_TOL: f64 = 1e-8;

/// MATLAB `pinv`'s relative tolerance for an `m×n` matrix: `max(m, n)·ε`. Exact `newrb`
/// (regularisation 0) uses it for its minimum-norm weights.
pub fn pinv_tol(m: usize, n: usize) -> f64 {
    m.max(n) as f64 * f64::EPSILON
}

/// A least-squares solution and the numerical rank it was found with.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// The minimum-norm least-squares solution.
    pub x: Vec<f64>,
    /// Numerical rank of the matrix at the tolerance used.
    pub rank: usize,
}

/// Minimum-norm `[w; b2]` minimising `‖t − Σ_j w_j·g_j − b2‖`, `g_j` the kernel
/// columns of the neurons (their outputs at the training inputs), at MATLAB `pinv`'s
/// tolerance ([`pinv_tol`]).
pub fn min_norm_weights(columns: &[&[f64]], t: &[f64]) -> (Vec<f64>, f64) {
    let (q, k) = (t.len(), columns.len());
    let design = DMatrix::from_fn(q, k + 1, |i, j| if j < k { columns[j][i] } else { 1.0 });
    let mut sol = min_norm_lstsq(design, t);
    let bias = sol.pop().unwrap_or(0.0);
    (sol, bias)
}

/// The minimum-norm least-squares solution of `a·x ≈ rhs` at MATLAB `pinv`'s tolerance
/// ([`pinv_tol`]; see the module docs for the method).
pub fn min_norm_lstsq(a: DMatrix<f64>, rhs: &[f64]) -> Vec<f64> {
    let (m, n) = a.shape();
    lstsq(a, rhs, pinv_tol(m, n)).x
}

/// The minimum-norm least-squares solution of `a·x ≈ rhs` (`a` is `m×n`, any shape
/// and rank) with relative rank tolerance `rel_tol` (usually [`RANK_TOL`]), and the
/// rank found. `rhs` must have `m` entries.
pub fn lstsq(a: DMatrix<f64>, rhs: &[f64], rel_tol: f64) -> Solution {
    let (m, n) = a.shape();
    // Column-major: column j is a[j*m..(j+1)*m].
    let mut a: Vec<f64> = a.as_slice().to_vec();
    let mut c = rhs.to_vec();
    let mut perm: Vec<usize> = (0..n).collect();
    let mut rank = 0;
    let mut tol = 0.0;
    for i in 0..m.min(n) {
        // Pivot: the column with the largest remaining norm, ties to the lowest.
        let mut best = (i, -1.0);
        for j in i..n {
            let s: f64 = a[j * m + i..(j + 1) * m].iter().map(|v| v * v).sum();
            if s > best.1 {
                best = (j, s);
            }
        }
        let norm = best.1.sqrt();
        if i == 0 {
            tol = rel_tol * norm;
        }
        if norm.partial_cmp(&tol) != Some(std::cmp::Ordering::Greater) {
            break;
        }
        if best.0 != i {
            for row in 0..m {
                a.swap(i * m + row, best.0 * m + row);
            }
            perm.swap(i, best.0);
        }
        let mut v = a[i * m + i..(i + 1) * m].to_vec();
        let alpha = reflect(&mut v);
        for j in i + 1..n {
            apply(&v, &mut a[j * m + i..(j + 1) * m]);
        }
        apply(&v, &mut c[i..]);
        a[i * m + i] = alpha;
        rank = i + 1;
    }
    // R[i][j] (i ≤ j, i < rank) is a[j*m + i].
    let r_at = |i: usize, j: usize| a[j * m + i];
    let r = rank;
    let mut y = vec![0.0; n];
    if r == n {
        for i in (0..r).rev() {
            let s: f64 = c[i] - (i + 1..n).map(|j| r_at(i, j) * y[j]).sum::<f64>();
            y[i] = s / r_at(i, i);
        }
    } else if r > 0 {
        // [R11 R12] = Lᵀ·Zᵀ by QR of its transpose W (n×r): W = Z·[L; 0]. W is stored
        // column-major too: column j (row j of R) is w[j*n..(j+1)*n].
        let mut w = vec![0.0; n * r];
        for j in 0..r {
            for i in j..n {
                w[j * n + i] = r_at(j, i);
            }
        }
        let mut reflectors = Vec::with_capacity(r);
        for j in 0..r {
            let mut v = w[j * n + j..(j + 1) * n].to_vec();
            let alpha = reflect(&mut v);
            for l in j + 1..r {
                apply(&v, &mut w[l * n + j..(l + 1) * n]);
            }
            w[j * n + j] = alpha;
            reflectors.push(v);
        }
        // L[l][i] (l ≤ i) is w[i*n + l]. Lᵀ·u = c (forward substitution), y = Z·[u; 0].
        let mut u = vec![0.0; r];
        for i in 0..r {
            let s: f64 = c[i] - (0..i).map(|l| w[i * n + l] * u[l]).sum::<f64>();
            u[i] = s / w[i * n + i];
        }
        y[..r].copy_from_slice(&u);
        for (j, v) in reflectors.iter().enumerate().rev() {
            apply(v, &mut y[j..]);
        }
    }
    let mut x = vec![0.0; n];
    for (k, &p) in perm.iter().enumerate() {
        x[p] = y[k];
    }
    Solution { x, rank }
}

/// Turn `v` (a column below the diagonal) into a unit Householder vector `u` with
/// `(I − 2uuᵀ)·v = alpha·e_1`, and return `alpha`. A zero column gives `u = 0`
/// (the identity).
fn reflect(v: &mut [f64]) -> f64 {
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm == 0.0 {
        return 0.0;
    }
    let alpha = if v[0] > 0.0 { -norm } else { norm };
    v[0] -= alpha;
    let vn = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    for x in v.iter_mut() {
        *x /= vn;
    }
    alpha
}

/// `y ← (I − 2uuᵀ)·y`.
fn apply(u: &[f64], y: &mut [f64]) {
    let s: f64 = 2.0 * u.iter().zip(y.iter()).map(|(a, b)| a * b).sum::<f64>();
    for (yi, ui) in y.iter_mut().zip(u) {
        *yi -= s * ui;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn solves_a_full_rank_overdetermined_system_like_the_normal_equations() {
        let a = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 1.0, 1.0, 1.0, 2.0, 1.0, 3.0]);
        let t = [1.0, 3.0, 4.0, 8.0];
        let x = min_norm_lstsq(a, &t);
        // Normal equations by hand: [[4, 6], [6, 14]]·x = [16, 35] → x = [0.7, 2.2].
        assert_relative_eq!(x[0], 0.7, max_relative = 1e-13);
        assert_relative_eq!(x[1], 2.2, max_relative = 1e-13);
    }

    #[test]
    fn splits_the_weight_of_a_repeated_column_evenly() {
        // Columns 0 and 1 are equal: any x0 + x1 = 2 fits; the shortest is x0 = x1 = 1.
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 1.0, 0.0, 2.0, 2.0, 1.0, 0.0, 0.0, 1.0]);
        let x = min_norm_lstsq(a, &[2.0, 4.0 + 3.0, 3.0]);
        assert_relative_eq!(x[0], 1.0, max_relative = 1e-12);
        assert_relative_eq!(x[1], 1.0, max_relative = 1e-12);
        assert_relative_eq!(x[2], 3.0, max_relative = 1e-12);
    }

    #[test]
    fn an_underdetermined_system_gets_the_pseudo_inverse_solution() {
        // One equation x0 + 2·x1 + 2·x2 = 9: the shortest solution is aᵀ·9/‖a‖² = [1, 2, 2].
        let a = DMatrix::from_row_slice(1, 3, &[1.0, 2.0, 2.0]);
        let x = min_norm_lstsq(a, &[9.0]);
        for (xi, e) in x.iter().zip([1.0, 2.0, 2.0]) {
            assert_relative_eq!(*xi, e, max_relative = 1e-12);
        }
    }

    #[test]
    fn a_zero_matrix_gives_the_zero_solution() {
        assert_eq!(
            min_norm_lstsq(DMatrix::zeros(2, 2), &[1.0, 2.0]),
            vec![0.0, 0.0]
        );
    }
}
