//! The candidate pool of `newrb`'s greedy orthogonal-least-squares selection.
//!
//! Candidate `j` is the kernel column `g_j = A[·][j]` of training input `j`. MATLAB
//! orthogonalises every remaining column against each chosen one and scores it
//! `(g_j'ᵀd)² / ((dᵀd)(g_j'ᵀg_j'))`, `g_j'` the orthogonalised column and `d` the raw
//! target. Here the orthogonalised columns are never formed: with an orthonormal basis
//! `q_1…q_k` of the chosen columns, `g_j'ᵀd = g_jᵀd − Σ_m z_jm β_m` and
//! `‖g_j'‖² = ‖g_j‖² − Σ_m z_jm²`, where `z_jm = q_mᵀg_j` and `β_m = q_mᵀd` (taken
//! from the running residual). So each step costs one product `z = A·q_k`.
//!
//! `A` is symmetric (the centres are the training inputs), so a row is a column: the
//! product reads the live candidates' rows, eight at a time (memory bandwidth, not
//! arithmetic, limits this once `A` is out of cache). The `z` of every step is kept:
//! they are the first Gram–Schmidt coefficients of a candidate once it is chosen
//! ([`Basis::add`]).
//!
//! [`Basis::add`]: super::basis::Basis::add

use super::kernel::{BLOCK, dot, dots};

/// A candidate whose remaining squared norm `‖g_j'‖²` has fallen to this fraction of
/// its original `‖g_j‖²` or below is numerically in the span of the chosen columns:
/// its score counts as 0, like MATLAB's `0/0 = NaN` case.
///
/// The running norms lose about `k·ε·‖g_j‖²` to cancellation after `k` neurons
/// (≈ 1e-13 relative at a thousand neurons), so at 1e-10 the remaining norm is still
/// known to a few per cent and the score to about 1e-11; below it the score would be
/// rounding noise.
pub const DEPENDENT_REL_NORM2: f64 = 1e-10;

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
    /// Running `g_j'ᵀd`, by training index.
    num: Vec<f64>,
    /// Running `‖g_j'‖²`, by training index.
    norm2: Vec<f64>,
    /// Original `‖g_j‖²`, by training index.
    norm2_0: Vec<f64>,
    /// `z` of step `m` at `[m·Q + j]` (valid for `j` live at step `m`).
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
            dependent: Vec::new(),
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

    /// Remove the picked candidate from the pool.
    pub fn take(&mut self, pick: Pick) {
        let list = if pick.dependent {
            &mut self.dependent
        } else {
            &mut self.live
        };
        if let Ok(p) = list.binary_search(&pick.index) {
            list.remove(p);
        }
    }

    /// Project the new basis vector `q_k` out of every live candidate: `z = A·q_k`,
    /// `num −= z·β`, `norm2 −= z²`, with `β = q_kᵀd`. Candidates that become
    /// dependent (see [`DEPENDENT_REL_NORM2`]) leave the live pool.
    pub fn project_out(&mut self, q_k: &[f64], beta: f64) {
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
        self.z_history.extend_from_slice(&self.z);
        let (norm2, norm2_0) = (&self.norm2, &self.norm2_0);
        let mut newly_dependent = Vec::new();
        self.live.retain(|&j| {
            let live = norm2[j] > DEPENDENT_REL_NORM2 * norm2_0[j];
            if !live {
                newly_dependent.push(j);
            }
            live
        });
        if !newly_dependent.is_empty() {
            self.dependent.extend(newly_dependent);
            self.dependent.sort_unstable();
        }
    }
}
