//! The candidate pool of `newrb`'s greedy orthogonal-least-squares selection.
//!
//! Candidate `j` is the kernel column `g_j = A[·][j]` of training input `j`. MATLAB
//! orthogonalises every remaining column against each chosen one and scores it
//! `(g_j'ᵀd)² / ((dᵀd)(g_j'ᵀg_j'))`, `g_j'` the orthogonalised column and `d` the raw
//! target. Here the orthogonalised columns are, at first, never formed: with an
//! orthonormal basis `q_1…q_k` of the chosen columns, `g_j'ᵀd = g_jᵀd − Σ_m z_jm β_m`
//! and `‖g_j'‖² = ‖g_j‖² − Σ_m z_jm²`, where `z_jm = q_mᵀg_j` and `β_m = q_mᵀd` (taken
//! from the running residual). So each step costs one product `z = A·q_k`.
//!
//! `A` is symmetric (the centres are the training inputs), so a row is a column, and
//! the product reads only its lower triangle, eight rows at a time
//! ([`symmetric_product`]: memory bandwidth, not arithmetic, limits this once `A` is
//! out of cache). The `z` of every step is kept: they are the first Gram–Schmidt
//! coefficients of a candidate once it is chosen ([`Basis::add`]).
//!
//! The running `‖g_j'‖²` is a difference of large numbers. That is harmless while it
//! stays large, but with wide spreads (a smooth, ill-conditioned kernel) most columns
//! soon lie nearly in the span of the chosen ones, and the difference would be
//! rounding noise. So each candidate carries an estimate of the rounding error of its
//! running norm: the root-sum-square of the products' errors, which scale with the
//! column they are taken from, and of the subtractions'. When the estimate exceeds
//! [`REFRESH_REL_ERROR`] of the norm, the candidate is refreshed: its orthogonalised
//! column `g_j'` is formed explicitly (`c − Σ z_jm q_m` over the basis vectors added
//! since it was last formed) and its norm and numerator recomputed from it. From then
//! on its products are taken with that column, whose errors scale with `‖g_j'‖`
//! instead of `‖g_j‖`; the `z` stay `q_mᵀg_j` because `q_m` for later `m` is
//! orthogonal to what was removed. A column counts as dependent only when its
//! explicitly computed norm has fallen to rounding level ([`DEPENDENT_REL_NORM2`]).
//!
//! [`Basis::add`]: super::basis::Basis::add

use super::basis::{Basis, Column};
use super::kernel::{dot, symmetric_product};

/// A candidate whose remaining squared norm `‖g_j'‖²` (computed explicitly) is at most
/// this fraction of its original `‖g_j‖²` is numerically in the span of the chosen
/// columns: its score counts as 0, like MATLAB's `0/0 = NaN` case, and choosing it
/// adds a neuron but no new direction.
///
/// In norm the fraction is 1e-12: a few thousand rounding errors (ε = 2.2e-16) of
/// the column's own entries, which is what two Gram–Schmidt passes leave of a column
/// that is exactly in the span (a repeated training input, say). Anything larger is a
/// genuine, if small, new direction, as it is to MATLAB.
pub const DEPENDENT_REL_NORM2: f64 = 1e-24;

/// A candidate is refreshed (see the module docs) when the estimated rounding error of
/// its running `‖g_j'‖²` exceeds this fraction of it, so every score is good to about
/// eight digits.
pub const REFRESH_REL_ERROR: f64 = 1e-8;

/// Whether a column with remaining squared norm `norm2`, of original `norm2_0`, is
/// numerically in the span of the chosen columns ([`DEPENDENT_REL_NORM2`]). NaN-safe:
/// anything but a clearly positive remainder is dependent.
pub fn numerically_dependent(norm2: f64, norm2_0: f64) -> bool {
    norm2.partial_cmp(&(DEPENDENT_REL_NORM2 * norm2_0)) != Some(std::cmp::Ordering::Greater)
}

/// The candidate chosen by one selection step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pick {
    /// The candidate's training-sample index.
    pub index: usize,
    /// Whether it is numerically dependent on the chosen columns (then it adds a
    /// neuron but no new direction).
    pub dependent: bool,
}

/// The kernel matrix, the not-yet-chosen candidates and their running scores.
pub struct Candidates {
    q: usize,
    /// The kernel matrix, row-major `Q×Q`, bitwise symmetric.
    a: Vec<f64>,
    /// Live candidates (not chosen, not dependent), ascending.
    live: Vec<usize>,
    /// Remaining candidates found dependent (score 0 for good: their remaining norm
    /// only shrinks), ascending.
    dependent: Vec<usize>,
    /// A refreshed candidate's orthogonalised column, as of its last refresh (empty:
    /// never refreshed, the kernel row serves).
    columns: Vec<Vec<f64>>,
    /// How many basis vectors that column is orthogonal to.
    from: Vec<usize>,
    /// `‖·‖` of the column the products are taken with.
    column_norm: Vec<f64>,
    /// Running `g_j'ᵀd`, by training index.
    num: Vec<f64>,
    /// Running `‖g_j'‖²`, by training index.
    norm2: Vec<f64>,
    /// Estimated squared rounding error of `norm2`.
    norm2_err2: Vec<f64>,
    /// Original `‖g_j‖²`, by training index.
    norm2_0: Vec<f64>,
    /// `z` of step `m` at `[m·Q + j]`: `q_mᵀg_j` (valid for `j` live at step `m`).
    z_history: Vec<f64>,
    z: Vec<f64>,
    /// `dᵀd`.
    dd: f64,
    /// Typical rounding error of one product, relative to the norms of its operands.
    dot_err: f64,
}

impl Candidates {
    /// All `Q` training inputs as candidates, from the `Q×Q` kernel matrix `a` and the
    /// target `d`.
    pub fn new(a: Vec<f64>, d: &[f64]) -> Self {
        let q = d.len();
        debug_assert_eq!(a.len(), q * q);
        let mut num = Vec::with_capacity(q);
        let mut norm2 = Vec::with_capacity(q);
        for row in a.chunks_exact(q.max(1)) {
            num.push(dot(row, d));
            norm2.push(dot(row, row));
        }
        // The rounding errors of a sum of products partly cancel: relative to the
        // product of the norms they come to about ε; twice that is the estimate.
        let dot_err = 2.0 * f64::EPSILON;
        Self {
            q,
            a,
            live: (0..q).collect(),
            dependent: Vec::new(),
            columns: vec![Vec::new(); q],
            from: vec![0; q],
            column_norm: norm2.iter().map(|n| n.sqrt()).collect(),
            norm2_err2: norm2.iter().map(|n| (dot_err * n).powi(2)).collect(),
            norm2_0: norm2.clone(),
            num,
            norm2,
            z_history: Vec::new(),
            z: vec![0.0; q],
            dd: dot(d, d),
            dot_err,
        }
    }

    /// Kernel row (= column) `j`: candidate `j`'s output at every training input.
    pub fn row(&self, j: usize) -> &[f64] {
        &self.a[j * self.q..(j + 1) * self.q]
    }

    /// The column candidate `j`'s products are taken with (see [`Column`]): what
    /// [`Basis::add`] starts from when it is chosen.
    pub fn column(&self, j: usize) -> Column<'_> {
        if self.columns[j].is_empty() {
            Column {
                values: self.row(j),
                from: 0,
            }
        } else {
            Column {
                values: &self.columns[j],
                from: self.from[j],
            }
        }
    }

    /// `q_mᵀg_j` for `m = 0..k`, from the stored products (`j` was live throughout).
    pub fn coefficients(&self, j: usize, k: usize, out: &mut Vec<f64>) {
        out.clear();
        out.extend((0..k).map(|m| self.z_history[m * self.q + j]));
    }

    /// The original squared norm `‖g_j‖²`.
    pub fn norm2_0(&self, j: usize) -> f64 {
        self.norm2_0[j]
    }

    /// The score `(g_j'ᵀd)² / ((dᵀd)(‖g_j'‖²))` of candidate `j`, NaN counted as 0.
    fn score(&self, j: usize) -> f64 {
        let s = self.num[j] * self.num[j] / (self.dd * self.norm2[j]);
        if s > 0.0 { s } else { 0.0 }
    }

    /// The next neuron: the highest score, ties to the lowest training index; when
    /// every score is 0 (or NaN, e.g. an all-zero target), the lowest remaining index,
    /// dependent candidates included. `None` when no candidate remains.
    pub fn pick(&self) -> Option<Pick> {
        let mut best: Option<(f64, usize)> = None;
        for &j in &self.live {
            let s = self.score(j);
            if best.is_none_or(|(bs, _)| s > bs) {
                best = Some((s, j));
            }
        }
        let lowest_dependent = self.dependent.first().copied();
        match (best, lowest_dependent) {
            (Some((s, i)), Some(j)) if s == 0.0 && j < i => Some(Pick {
                index: j,
                dependent: true,
            }),
            (Some((_, i)), _) => Some(Pick {
                index: i,
                dependent: false,
            }),
            (None, Some(j)) => Some(Pick {
                index: j,
                dependent: true,
            }),
            (None, None) => None,
        }
    }

    /// Remove the picked candidate from the pool, and free its refreshed column.
    pub fn take(&mut self, pick: Pick) {
        let list = if pick.dependent {
            &mut self.dependent
        } else {
            &mut self.live
        };
        if let Ok(p) = list.binary_search(&pick.index) {
            list.remove(p);
        }
        self.columns[pick.index] = Vec::new();
    }

    /// Project the basis' newest vector `q_k` (with `β_k = q_kᵀd`) out of every live
    /// candidate: `z = c_jᵀq_k` with `c_j` its kernel row or refreshed column,
    /// `num −= z·β`, `norm2 −= z²`. Candidates whose running norm has become too
    /// uncertain are refreshed; those found dependent leave the live pool.
    pub fn project_out(&mut self, basis: &Basis) {
        let Some((q_k, beta)) = basis.last() else {
            return;
        };
        // Every row's product at half the reads of the live rows' own products; the
        // refreshed candidates then take theirs with their own columns.
        symmetric_product(&self.a, q_k, &mut self.z);
        for &j in &self.live {
            if !self.columns[j].is_empty() {
                self.z[j] = dot(&self.columns[j], q_k);
            }
        }
        let eps = f64::EPSILON;
        let mut stale = Vec::new();
        for &j in &self.live {
            let z = self.z[j];
            self.num[j] -= z * beta;
            self.norm2[j] -= z * z;
            let product = 2.0 * z.abs() * self.dot_err * self.column_norm[j];
            let subtraction = eps * self.norm2[j].abs();
            self.norm2_err2[j] += product * product + subtraction * subtraction;
            // NaN-safe: an error estimate not clearly within the tolerance refreshes.
            let tolerance = REFRESH_REL_ERROR * self.norm2[j];
            let trusted = self.norm2_err2[j].partial_cmp(&(tolerance * tolerance.abs()));
            if trusted != Some(std::cmp::Ordering::Less) {
                stale.push(j);
            }
        }
        self.z_history.extend_from_slice(&self.z);
        let mut newly_dependent = Vec::new();
        for j in stale {
            if !self.refresh(j, basis) {
                newly_dependent.push(j);
            }
        }
        if !newly_dependent.is_empty() {
            self.live
                .retain(|j| newly_dependent.binary_search(j).is_err());
            self.dependent.extend(newly_dependent);
            self.dependent.sort_unstable();
        }
    }

    /// Refresh candidate `j`: bring its column up to date, `c ← c − Σ z_jm q_m` over
    /// the basis vectors added since it was last formed, and recompute its norm and
    /// numerator from it. Returns whether it is still independent (if not, its column
    /// is dropped). One pass is enough here: what it leaves along the basis is of the
    /// order of `ε·‖g_j‖`, far below the dependence threshold, and a second pass
    /// follows when the candidate is chosen ([`Basis::add`]).
    fn refresh(&mut self, j: usize, basis: &Basis) -> bool {
        let k = basis.len();
        let mut h = Vec::with_capacity(k);
        self.coefficients(j, k, &mut h);
        let from = self.from[j];
        let mut column = std::mem::take(&mut self.columns[j]);
        if column.is_empty() {
            column.extend_from_slice(self.row(j));
        }
        basis.subtract(&mut column, &h, from);
        let norm2 = dot(&column, &column);
        self.norm2[j] = norm2;
        // g_j' ⟂ Q, so g_j'ᵀd = g_j'ᵀr with r the target's residual.
        self.num[j] = dot(&column, basis.residual());
        self.column_norm[j] = norm2.sqrt();
        self.norm2_err2[j] = (self.dot_err * norm2).powi(2);
        self.from[j] = k;
        if numerically_dependent(norm2, self.norm2_0[j]) {
            return false;
        }
        self.columns[j] = column;
        true
    }
}
