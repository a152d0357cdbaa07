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
//! `A` is symmetric (the centres are the training inputs), so a row is a column: the
//! product reads the live candidates' rows, eight at a time (memory bandwidth, not
//! arithmetic, limits this once `A` is out of cache). The `z` of every step is kept:
//! they are the first Gram–Schmidt coefficients of a candidate once it is chosen
//! ([`Basis::add`]).
//!
//! The running `‖g_j'‖²` is a difference of large numbers: after `k` steps it carries
//! an error of about `k·ε·‖g_j‖²`. That is harmless while `‖g_j'‖²` stays large, but
//! with wide spreads (a smooth, ill-conditioned kernel) most columns soon lie nearly in
//! the span of the chosen ones, and the difference would be rounding noise. So once a
//! candidate's remaining norm² falls to [`EXPLICIT_REL_NORM2`] of its original, its
//! orthogonalised column `g_j'` is formed explicitly (two Gram–Schmidt passes) and from
//! then on kept orthogonal to each new `q_k` (modified Gram–Schmidt), as MATLAB keeps
//! all of them; its norm is then recomputed from the column, with an error relative
//! to `‖g_j'‖` rather than to `‖g_j‖`. A column counts as dependent only when that
//! explicit norm has fallen to rounding level ([`DEPENDENT_REL_NORM2`]).
//!
//! [`Basis::add`]: super::basis::Basis::add

use super::basis::Basis;
use super::kernel::{BLOCK, dot, dots, sub_scaled};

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

/// A candidate whose running `‖g_j'‖²` has fallen to this fraction of `‖g_j‖²` gets
/// its orthogonalised column formed explicitly (see the module docs). Above it the
/// running value is still good to about `k·ε/1e-6 ≈ 2e-7` relative after a thousand
/// neurons.
pub const EXPLICIT_REL_NORM2: f64 = 1e-6;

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
    /// Live candidates tracked through their kernel row (running norms), ascending.
    live: Vec<usize>,
    /// Live candidates whose orthogonalised column is held explicitly, ascending.
    explicit: Vec<usize>,
    /// Remaining candidates found dependent (score 0 for good: their remaining norm
    /// only shrinks), ascending.
    dependent: Vec<usize>,
    /// The orthogonalised column `g_j'` of each explicit candidate (empty otherwise).
    columns: Vec<Vec<f64>>,
    /// Running `g_j'ᵀd`, by training index.
    num: Vec<f64>,
    /// `‖g_j'‖²` (running, or explicit once the column is), by training index.
    norm2: Vec<f64>,
    /// Original `‖g_j‖²`, by training index.
    norm2_0: Vec<f64>,
    /// `z` of step `m` at `[m·Q + j]`: `q_mᵀg_j` (valid for `j` live at step `m`).
    z_history: Vec<f64>,
    z: Vec<f64>,
    /// `dᵀd`.
    dd: f64,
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
        Self {
            q,
            a,
            live: (0..q).collect(),
            explicit: Vec::new(),
            dependent: Vec::new(),
            columns: vec![Vec::new(); q],
            norm2_0: norm2.clone(),
            num,
            norm2,
            z_history: Vec::new(),
            z: vec![0.0; q],
            dd: dot(d, d),
        }
    }

    /// Kernel row (= column) `j`: candidate `j`'s output at every training input.
    pub fn row(&self, j: usize) -> &[f64] {
        &self.a[j * self.q..(j + 1) * self.q]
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
        for &j in self.live.iter().chain(&self.explicit) {
            let s = self.score(j);
            if best.is_none_or(|(bs, bj)| s > bs || (s == bs && j < bj)) {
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

    /// Remove the picked candidate from the pool; returns its orthogonalised column
    /// when it was held explicitly.
    pub fn take(&mut self, pick: Pick) -> Option<Vec<f64>> {
        let j = pick.index;
        for list in [&mut self.live, &mut self.explicit, &mut self.dependent] {
            if let Ok(p) = list.binary_search(&j) {
                list.remove(p);
            }
        }
        let column = std::mem::take(&mut self.columns[j]);
        (!column.is_empty()).then_some(column)
    }

    /// Project the basis' newest vector `q_k` (with `β_k = q_kᵀd`) out of every live
    /// candidate: `z = A·q_k`, `num −= z·β`, `norm2 −= z²` for the running ones;
    /// `z = q_kᵀg'`, `g' −= z·q_k`, `norm2 = ‖g'‖²` for the explicit ones. Running
    /// candidates that reach [`EXPLICIT_REL_NORM2`] become explicit, and explicit ones
    /// that reach [`DEPENDENT_REL_NORM2`] leave the live pool.
    pub fn project_out(&mut self, basis: &Basis) {
        let Some((q_k, beta)) = basis.last() else {
            return;
        };
        let q = self.q;
        let (blocks, rest) = self.live.as_chunks::<BLOCK>();
        for block in blocks {
            let z = dots(block.map(|j| &self.a[j * q..(j + 1) * q]), q_k);
            for (&j, zj) in block.iter().zip(z) {
                self.z[j] = zj;
            }
        }
        for &j in rest {
            self.z[j] = dot(&self.a[j * q..(j + 1) * q], q_k);
        }
        for &j in &self.live {
            let z = self.z[j];
            self.num[j] -= z * beta;
            self.norm2[j] -= z * z;
        }
        for &j in &self.explicit {
            let column = &mut self.columns[j];
            let z = dot(column, q_k);
            sub_scaled(column, z, q_k);
            self.z[j] = z;
            self.num[j] -= z * beta;
            self.norm2[j] = dot(column, column);
        }
        self.z_history.extend_from_slice(&self.z);

        let (norm2, norm2_0) = (&self.norm2, &self.norm2_0);
        let mut newly_explicit = Vec::new();
        self.live.retain(|&j| {
            let running = norm2[j] > EXPLICIT_REL_NORM2 * norm2_0[j];
            if !running {
                newly_explicit.push(j);
            }
            running
        });
        let mut newly_dependent = Vec::new();
        self.explicit.retain(|&j| {
            let live = !numerically_dependent(norm2[j], norm2_0[j]);
            if !live {
                newly_dependent.push(j);
            }
            live
        });
        for &j in &newly_dependent {
            self.columns[j] = Vec::new();
        }
        for j in newly_explicit {
            if self.make_explicit(j, basis) {
                self.explicit.push(j);
            } else {
                newly_dependent.push(j);
            }
        }
        self.explicit.sort_unstable();
        if !newly_dependent.is_empty() {
            self.dependent.extend(newly_dependent);
            self.dependent.sort_unstable();
        }
    }

    /// Form candidate `j`'s orthogonalised column `g_j' = g_j − Σ_m z_jm q_m` and
    /// re-orthogonalise it once more against the whole basis, folding the second
    /// pass's coefficients into `j`'s stored `z` (so they stay its Gram–Schmidt
    /// coefficients); then take its norm and numerator from the column. Returns
    /// whether it is still independent (if not, the column is dropped).
    fn make_explicit(&mut self, j: usize, basis: &Basis) -> bool {
        let (q, k) = (self.q, basis.len());
        let mut h = Vec::with_capacity(k);
        self.coefficients(j, k, &mut h);
        let mut column = self.row(j).to_vec();
        basis.subtract(&mut column, &h);
        let mut second = vec![0.0; k];
        basis.reorthogonalise(&mut column, &mut second);
        for (m, c) in second.into_iter().enumerate() {
            self.z_history[m * q + j] += c;
        }
        self.norm2[j] = dot(&column, &column);
        // g_j' ⟂ Q, so g_j'ᵀd = g_j'ᵀr with r the target's residual.
        self.num[j] = dot(&column, basis.residual());
        if numerically_dependent(self.norm2[j], self.norm2_0[j]) {
            return false;
        }
        self.columns[j] = column;
        true
    }
}
