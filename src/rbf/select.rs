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
//! the product reads only its lower triangle, packed without the entries too small to
//! matter ([`Packed`]: memory bandwidth, not arithmetic, limits this once `A` is out
//! of cache). The `z` of every step is kept: they are the first Gram–Schmidt
//! coefficients of a candidate once it is chosen ([`Basis::add`]).
//!
//! The running `‖g_j'‖²` is a difference of large numbers. That is harmless while it
//! stays large, but with wide spreads (a smooth, ill-conditioned kernel) most columns
//! soon lie nearly in the span of the chosen ones, and the difference would be
//! rounding noise. So each candidate carries an estimate of the rounding error of its
//! running norm: the root-sum-square of the products' errors, which scale with the
//! column they are taken from, and of the subtractions'. A score is *trusted* while
//! that estimate is within [`REFRESH_REL_ERROR`] of the norm.
//!
//! A candidate whose score is not trusted is refreshed when, and only when, it could
//! be the next pick: when its most optimistic score (the norm lowered by three times
//! its estimated error) reaches the best trusted score ([`Candidates::pick`]). Then its
//! orthogonalised column `g_j'` is formed explicitly (`c − Σ z_jm q_m` over the basis
//! vectors added since it was last formed) and its norm and numerator recomputed from
//! it. The products go on from the kernel row: their errors, `ε·‖g_j‖` each, are
//! small next to the recomputed norm for a long while, and the row's product comes
//! with the one pass over `A` that every step makes anyway. Only a candidate refreshed
//! a second time has its products taken with its column from then on, whose errors
//! scale with `‖g_j'‖` instead of `‖g_j‖`; the `z` stay `q_mᵀg_j` because `q_m` for
//! later `m` is orthogonal to what was removed. A column counts as dependent only
//! when its explicitly computed norm has fallen below the [`Rule`]'s threshold
//! (exact `newrb`: rounding level, [`DEPENDENT_REL_NORM2`]; regularised: [`RANK_TOL`]).
//!
//! The score, for both rules, is [`Rule::score`]: the one place to change it.
//!
//! Refreshing on demand picks the same centres as refreshing every candidate the
//! moment its score stops being trusted: a candidate left alone is one whose score,
//! however uncertain, is below a score known to eight digits.
//!
//! [`Basis::add`]: super::basis::Basis::add

use super::basis::{Basis, Column};
use super::kernel::{dot, kernel_matrix};
use super::min_norm::RANK_TOL;
use super::pages::PagedVec;
use super::product::{Packed, SKIPPED_ERROR};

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

/// A candidate's score is trusted (see the module docs) while the estimated rounding
/// error of its running `‖g_j'‖²` is below this fraction of it, so every score that
/// decides a pick is good to about eight digits.
pub const REFRESH_REL_ERROR: f64 = 1e-8;

/// From this refresh on, a candidate's products are taken with its column rather
/// than its kernel row (see the module docs).
const COLUMN_FROM_REFRESH: u32 = 2;

/// How many estimated errors an untrusted norm is lowered by for its most optimistic
/// score (the estimate is a root-sum-square, so this is a three-sigma bound).
const OPTIMISM: f64 = 3.0;

/// The selection rule: exact `newrb` or regularised orthogonal least squares. The
/// selection score and the dependence test are defined here and nowhere else.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rule {
    /// Ridge parameter λ ≥ 0 (0: exact `newrb`).
    pub lambda: f64,
    /// A column whose remaining squared norm is at most this fraction of its original
    /// is dependent: [`DEPENDENT_REL_NORM2`] for exact `newrb`, [`RANK_TOL`]² when
    /// regularised.
    pub dependent_rel_norm2: f64,
}

impl Rule {
    /// MATLAB's `newrb`: no ridge, dependence only at rounding level.
    pub fn exact() -> Self {
        Self {
            lambda: 0.0,
            dependent_rel_norm2: DEPENDENT_REL_NORM2,
        }
    }

    /// Regularised selection with ridge `lambda > 0` (Chen, Chng & Alkadhimi 1996)
    /// and fogcal's rank tolerance; `lambda = 0` gives [`Rule::exact`].
    pub fn with_regularization(lambda: f64) -> Self {
        if lambda == 0.0 {
            Self::exact()
        } else {
            Self {
                lambda,
                dependent_rel_norm2: RANK_TOL * RANK_TOL,
            }
        }
    }

    /// Whether this is exact `newrb` (dependent picks allowed, no rank stop).
    pub fn is_exact(&self) -> bool {
        self.lambda == 0.0
    }

    /// The selection score of a candidate with `num = g_j'ᵀd` and remaining squared
    /// norm `norm2 = ‖g_j'‖²`, for a target with `dd = dᵀd`:
    /// `(g_j'ᵀd)² / ((dᵀd)·(‖g_j'‖² + λ))`, MATLAB's error-reduction ratio for λ = 0
    /// and Chen, Chng & Alkadhimi's regularised one (their Eq. 17) otherwise. Not
    /// clamped: NaN and negative values are the caller's to treat.
    #[inline]
    pub fn score(&self, num: f64, dd: f64, norm2: f64) -> f64 {
        let denominator = if self.lambda == 0.0 {
            norm2
        } else {
            norm2 + self.lambda
        };
        num * num / (dd * denominator)
    }

    /// Whether a column with remaining squared norm `norm2`, of original `norm2_0`, is
    /// numerically in the span of the chosen columns. NaN-safe: anything but a clearly
    /// positive remainder is dependent.
    #[inline]
    pub fn dependent(&self, norm2: f64, norm2_0: f64) -> bool {
        norm2.partial_cmp(&(self.dependent_rel_norm2 * norm2_0))
            != Some(std::cmp::Ordering::Greater)
    }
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
    rule: Rule,
    /// The kernel matrix, row-major `Q×Q`, bitwise symmetric.
    a: PagedVec<f64>,
    /// Its lower triangle, packed for the per-step product.
    packed: Packed,
    /// Live candidates (not chosen, not dependent), ascending.
    live: Vec<usize>,
    /// Remaining candidates found dependent (score 0 for good: their remaining norm
    /// only shrinks), ascending.
    dependent: Vec<usize>,
    /// A refreshed candidate's orthogonalised column, as of its last refresh (empty:
    /// never refreshed).
    columns: Vec<Vec<f64>>,
    /// How many basis vectors that column is orthogonal to.
    from: Vec<usize>,
    /// How many times each candidate has been refreshed ([`COLUMN_FROM_REFRESH`]).
    refreshes: Vec<u32>,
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
    z_history: PagedVec<f64>,
    z: Vec<f64>,
    /// Untrusted candidates that could be the next pick: (optimistic score, index).
    doubtful: Vec<(f64, usize)>,
    /// `dᵀd`.
    dd: f64,
    /// Typical rounding error of one product, relative to the norms of its operands.
    dot_err: f64,
}

impl Candidates {
    /// All `Q` training inputs `x` as candidates, with shared bias `b` and target `d`,
    /// for a selection of at most `max_neurons` by `rule`.
    pub fn new(x: &[[f64; 2]], b: f64, d: &[f64], max_neurons: usize, rule: Rule) -> Self {
        let q = d.len();
        debug_assert_eq!(x.len(), q);
        let a = kernel_matrix(x, b);
        let packed = Packed::new(&a, x, b);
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
            rule,
            a,
            packed,
            live: (0..q).collect(),
            dependent: Vec::new(),
            columns: vec![Vec::new(); q],
            from: vec![0; q],
            refreshes: vec![0; q],
            column_norm: norm2.iter().map(|n| n.sqrt()).collect(),
            norm2_err2: norm2.iter().map(|n| (dot_err * n).powi(2)).collect(),
            norm2_0: norm2.clone(),
            num,
            norm2,
            z_history: PagedVec::with_capacity(max_neurons.saturating_mul(q)),
            z: vec![0.0; q],
            doubtful: Vec::new(),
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
        let history = &self.z_history[..];
        out.extend((0..k).map(|m| history[m * self.q + j]));
    }

    /// The original squared norm `‖g_j‖²`.
    pub fn norm2_0(&self, j: usize) -> f64 {
        self.norm2_0[j]
    }

    /// Whether candidate `j`'s products are taken with its refreshed column
    /// ([`COLUMN_FROM_REFRESH`]); if not, with its kernel row.
    fn uses_column(&self, j: usize) -> bool {
        self.refreshes[j] >= COLUMN_FROM_REFRESH
    }

    /// The score ([`Rule::score`]) of candidate `j`, NaN counted as 0.
    fn score(&self, j: usize) -> f64 {
        let s = self.rule.score(self.num[j], self.dd, self.norm2[j]);
        if s > 0.0 { s } else { 0.0 }
    }

    /// Whether candidate `j`'s running norm is known well enough for its score to
    /// decide a pick ([`REFRESH_REL_ERROR`]). NaN-safe: a doubtful estimate is not.
    fn trusted(&self, j: usize) -> bool {
        let tolerance = REFRESH_REL_ERROR * self.norm2[j];
        self.norm2_err2[j].partial_cmp(&(tolerance * tolerance.abs()))
            == Some(std::cmp::Ordering::Less)
    }

    /// The highest score candidate `j` could have given its running norm's estimated
    /// error ([`OPTIMISM`]); infinite when the norm could be 0 (or is NaN).
    fn optimistic_score(&self, j: usize) -> f64 {
        let low = self.norm2[j] - OPTIMISM * self.norm2_err2[j].sqrt();
        if low > 0.0 {
            self.rule.score(self.num[j], self.dd, low)
        } else if !self.rule.is_exact() && low.is_finite() {
            self.rule.score(self.num[j], self.dd, 0.0)
        } else {
            f64::INFINITY
        }
    }

    /// The next neuron: the highest score, ties to the lowest training index; when
    /// every score is 0 (or NaN, e.g. an all-zero target), the lowest remaining index,
    /// dependent candidates included. `None` when no candidate remains.
    ///
    /// Untrusted candidates that could reach the best trusted score are refreshed
    /// first, most promising first, until none of the rest could (see the module
    /// docs); those found dependent leave the live pool.
    pub fn pick(&mut self, basis: &Basis) -> Option<Pick> {
        let mut best: Option<(f64, usize)> = None;
        let mut doubtful = std::mem::take(&mut self.doubtful);
        doubtful.clear();
        for &j in &self.live {
            if self.trusted(j) {
                let s = self.score(j);
                if best.is_none_or(|(bs, _)| s > bs) {
                    best = Some((s, j));
                }
            } else {
                doubtful.push((self.optimistic_score(j), j));
            }
        }
        if !doubtful.is_empty() {
            let floor = best.map_or(f64::NEG_INFINITY, |(bs, _)| bs);
            doubtful.retain(|&(s, _)| s >= floor);
            doubtful.sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            let mut newly_dependent = Vec::new();
            for &(optimistic, j) in &doubtful {
                if best.is_some_and(|(bs, _)| optimistic < bs) {
                    break;
                }
                if !self.refresh(j, basis) {
                    newly_dependent.push(j);
                    continue;
                }
                let s = self.score(j);
                if best.is_none_or(|(bs, bj)| s > bs || (s == bs && j < bj)) {
                    best = Some((s, j));
                }
            }
            if !newly_dependent.is_empty() {
                newly_dependent.sort_unstable();
                self.live
                    .retain(|j| newly_dependent.binary_search(j).is_err());
                self.dependent.extend(newly_dependent);
                self.dependent.sort_unstable();
            }
        }
        self.doubtful = doubtful;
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
    /// candidate: `z = c_jᵀq_k` with `c_j` its kernel row (or, from its second refresh
    /// on, its column), `num −= z·β`, `norm2 −= z²`, and the running norm's error
    /// estimate grows by the product's and the subtraction's.
    pub fn project_out(&mut self, basis: &Basis) {
        let Some((q_k, beta)) = basis.last() else {
            return;
        };
        // Every row's product at half the reads of the live rows' own products; the
        // candidates refreshed twice then take theirs with their own columns.
        self.packed.product(q_k, &mut self.z);
        for &j in &self.live {
            if self.uses_column(j) {
                self.z[j] = dot(&self.columns[j], q_k);
            }
        }
        let eps = f64::EPSILON;
        for &j in &self.live {
            let z = self.z[j];
            self.num[j] -= z * beta;
            self.norm2[j] -= z * z;
            // A kernel row's product also lacks the skipped entries.
            let skipped = if self.uses_column(j) {
                0.0
            } else {
                SKIPPED_ERROR
            };
            let product = 2.0 * z.abs() * (self.dot_err * self.column_norm[j] + skipped);
            let subtraction = eps * self.norm2[j].abs();
            self.norm2_err2[j] += product * product + subtraction * subtraction;
        }
        self.z_history.extend_from_slice(&self.z);
    }

    /// Refresh candidate `j`: bring its column up to date, `c ← c − Σ z_jm q_m` over
    /// the basis vectors added since it was last formed, and recompute its norm and
    /// numerator from it. Returns whether it is still independent (if not, its column
    /// is dropped). From the [`COLUMN_FROM_REFRESH`]th refresh on, the products use the
    /// column. One pass is enough here: what it leaves along the basis is of the order
    /// of `ε·‖g_j‖`, far below the dependence threshold, and a second pass follows when
    /// the candidate is chosen ([`Basis::add`]).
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
        self.from[j] = k;
        if self.rule.dependent(norm2, self.norm2_0[j]) {
            return false;
        }
        self.refreshes[j] += 1;
        if self.uses_column(j) {
            self.column_norm[j] = norm2.sqrt();
        }
        // The estimate starts afresh from the recomputed norm's own rounding.
        self.norm2_err2[j] = (self.dot_err * norm2).powi(2);
        self.columns[j] = column;
        true
    }
}
