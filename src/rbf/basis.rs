//! The orthonormal basis of the chosen kernel columns, the least-squares residual with
//! an output bias, and the weights by back-substitution.
//!
//! Chosen columns `G = [g_c1 … g_ck]` are factored `G = Q·R` by re-orthogonalised
//! Gram–Schmidt (two projection passes per new column, which keeps `Q` orthonormal to
//! working precision). The output bias adds the all-ones column; its
//! part orthogonal to `Q` is `e = 1 − Q·γ` and `[G, 1] = [Q, e/‖e‖]·[[R, γ], [0, ‖e‖]]`
//! is a QR factorisation of the full design matrix. The target splits the same way:
//! `t = Q·β + r` with the residual `r ⟂ Q`. The least-squares residual with bias is
//! `f = r − e·(eᵀr/eᵀe)`, so `MSE = ‖f‖²/Q` costs O(Q) per neuron, and the weights
//! follow from the triangular factor by back-substitution. `β` and `γ` are taken from
//! the running `r` and `e` (modified Gram–Schmidt), so `t = Qβ + r` and `1 = Qγ + e`
//! hold to rounding.
//!
//! With a ridge λ > 0 (regularised OLS, Chen, Chng & Alkadhimi 1996) the coefficient
//! of the orthogonalised column `w_k = R_kk·q_k` is `g_k = w_kᵀt/(w_kᵀw_k + λ)`, so along
//! `q_k` the fit keeps `c_k = β_k·R_kk²/(R_kk² + λ)` instead of `β_k`; the bias column,
//! orthogonalised last, is not penalised. The MSE gains `Σ_k (β_k − c_k)²/Q`, and the
//! weights solve the same triangular system with `c` for `β`. With λ = 0 every
//! operation is the unregularised one.

use super::kernel::{BLOCK, dot, dots, sub_combination, sub_scaled};
use super::pages::PagedVec;
use super::select::Rule;

/// A candidate column as the selection holds it: `values` is the kernel column `g`
/// with its components along the first `from` basis vectors already removed (`from = 0`
/// for the kernel column itself).
#[derive(Clone, Copy, Debug)]
pub struct Column<'a> {
    /// The column's entries.
    pub values: &'a [f64],
    /// How many basis vectors it is already orthogonal to.
    pub from: usize,
}

/// Incremental QR of `[chosen kernel columns, 1]` and the target's residual.
pub struct Basis {
    q: usize,
    rule: Rule,
    /// `c_k`, the kept part of `β_k` with a ridge (empty for exact `newrb`, which keeps `β`).
    kept: Vec<f64>,
    /// `Σ_k (β_k − c_k)²`.
    shrink_sse: f64,
    /// Orthonormal vectors `q_1…q_k`, `k × q`.
    vecs: PagedVec<f64>,
    /// `R` packed by columns: column `l` holds `R[0..=l][l]` from offset `l(l+1)/2`.
    r: Vec<f64>,
    /// `β_m = q_mᵀt`.
    beta: Vec<f64>,
    /// `γ_m = q_mᵀ1`.
    gamma: Vec<f64>,
    /// `r = t − Q·β`.
    resid: Vec<f64>,
    /// `e = 1 − Q·γ`.
    ones_resid: Vec<f64>,
    work: Vec<f64>,
    coef_sum: Vec<f64>,
}

impl Basis {
    /// The empty basis for target `t`, with room for `max_vectors` vectors, under
    /// selection rule `rule` (its ridge and dependence test).
    pub fn new(t: &[f64], max_vectors: usize, rule: Rule) -> Self {
        let q = t.len();
        Self {
            q,
            rule,
            kept: Vec::new(),
            shrink_sse: 0.0,
            vecs: PagedVec::with_capacity(max_vectors.saturating_mul(q)),
            r: Vec::new(),
            beta: Vec::new(),
            gamma: Vec::new(),
            resid: t.to_vec(),
            ones_resid: vec![1.0; q],
            work: Vec::with_capacity(q),
            coef_sum: Vec::new(),
        }
    }

    /// Number of basis vectors.
    pub fn len(&self) -> usize {
        self.beta.len()
    }

    /// Add a candidate column, given its Gram–Schmidt coefficients `h_m = q_mᵀg` so far
    /// (the selection has computed them already) and its original squared norm
    /// `norm2_0`. Returns whether it added a direction: `false` when the column is
    /// numerically in the span already (see [`Rule::dependent`]), leaving the
    /// basis unchanged; the new unit vector and `β_k` are then [`Basis::last`].
    ///
    /// The column is first reduced by `Σ h_m q_m` over the basis vectors it is not yet
    /// orthogonal to, then re-orthogonalised against the whole basis once more
    /// ([`Basis::reorthogonalise`]), whose coefficients are added to `R`'s column.
    pub fn add(&mut self, column: Column<'_>, h: &[f64], norm2_0: f64) -> bool {
        debug_assert_eq!(h.len(), self.len());
        let mut work = std::mem::take(&mut self.work);
        work.clear();
        work.extend_from_slice(column.values);
        self.subtract(&mut work, h, column.from);
        let mut coef = std::mem::take(&mut self.coef_sum);
        coef.clear();
        coef.extend_from_slice(h);
        self.reorthogonalise(&mut work, &mut coef);
        let norm2 = dot(&work, &work);
        let added = !self.rule.dependent(norm2, norm2_0);
        if added {
            let rkk = norm2.sqrt();
            self.r.extend_from_slice(&coef);
            self.r.push(rkk);
            let start = self.vecs.len();
            work.iter_mut().for_each(|w| *w /= rkk);
            self.vecs.extend_from_slice(&work);
            let v = &self.vecs[start..];
            let beta = dot(v, &self.resid);
            sub_scaled(&mut self.resid, beta, v);
            let gamma = dot(v, &self.ones_resid);
            sub_scaled(&mut self.ones_resid, gamma, v);
            self.beta.push(beta);
            self.gamma.push(gamma);
            if !self.rule.is_exact() {
                let kept = beta * (norm2 / (norm2 + self.rule.lambda));
                self.shrink_sse += (beta - kept) * (beta - kept);
                self.kept.push(kept);
            }
        }
        self.work = work;
        self.coef_sum = coef;
        added
    }

    /// The newest unit vector `q_k` and `β_k = q_kᵀt`.
    pub fn last(&self) -> Option<(&[f64], f64)> {
        let k = self.len();
        let beta = *self.beta.last()?;
        Some((self.vector(k - 1), beta))
    }

    /// Unit vector `q_m`.
    pub fn vector(&self, m: usize) -> &[f64] {
        &self.vecs[m * self.q..(m + 1) * self.q]
    }

    /// The target's residual `r = t − Q·β`, orthogonal to the basis.
    pub fn residual(&self) -> &[f64] {
        &self.resid
    }

    /// `y ← y − Σ_m h_m q_m` for `m` in `from..h.len()`, in blocks of eight (classical
    /// within a block, sequential between blocks, so one read of those vectors).
    pub fn subtract(&self, y: &mut [f64], h: &[f64], from: usize) {
        debug_assert!(from <= h.len());
        let full = from + (h.len() - from) / BLOCK * BLOCK;
        for m0 in (from..full).step_by(BLOCK) {
            let c: [f64; BLOCK] = std::array::from_fn(|l| h[m0 + l]);
            sub_combination(y, c, std::array::from_fn(|l| self.vector(m0 + l)));
        }
        for (m, &hm) in h.iter().enumerate().skip(full) {
            sub_scaled(y, hm, self.vector(m));
        }
    }

    /// One more projection pass: `c_m = q_mᵀy`, `y ← y − c_m q_m` for every basis vector
    /// (blocks of eight as in [`Basis::subtract`]), adding `c_m` to `coef[m]`.
    ///
    /// It runs from the newest vectors back to the first: the pass before went
    /// forward, so the newest are the ones still in cache.
    pub fn reorthogonalise(&self, y: &mut [f64], coef: &mut [f64]) {
        let k = self.len();
        debug_assert!(coef.len() >= k);
        let full = k / BLOCK * BLOCK;
        for (m, sum) in coef.iter_mut().enumerate().take(k).skip(full).rev() {
            let c = dot(self.vector(m), y);
            sub_scaled(y, c, self.vector(m));
            *sum += c;
        }
        for m0 in (0..full).step_by(BLOCK).rev() {
            let xs: [&[f64]; BLOCK] = std::array::from_fn(|l| self.vector(m0 + l));
            let c = dots(xs, y);
            sub_combination(y, c, xs);
            for (sum, cl) in coef[m0..m0 + BLOCK].iter_mut().zip(c) {
                *sum += cl;
            }
        }
    }

    /// Whether the bias column is numerically independent of the chosen columns
    /// (its remainder `e` passes the same test as a candidate's, against `‖1‖² = Q`).
    pub fn bias_independent(&self) -> bool {
        !self
            .rule
            .dependent(dot(&self.ones_resid, &self.ones_resid), self.q as f64)
    }

    /// Mean squared training error of the least-squares fit with bias over the chosen
    /// columns: `‖r − e·(eᵀr/eᵀe)‖²/Q` (without the bias term when the bias is
    /// dependent), plus `Σ_k (β_k − c_k)²/Q` with a ridge.
    pub fn mse(&self) -> f64 {
        let s = if self.bias_independent() {
            dot(&self.ones_resid, &self.resid) / dot(&self.ones_resid, &self.ones_resid)
        } else {
            0.0
        };
        let mut acc = [0.0; 4];
        let fr = self.resid.chunks_exact(4);
        let fe = self.ones_resid.chunks_exact(4);
        let (rr, re) = (fr.remainder(), fe.remainder());
        for (r, e) in fr.zip(fe) {
            for l in 0..4 {
                let f = r[l] - s * e[l];
                acc[l] += f * f;
            }
        }
        let mut sum = (acc[0] + acc[2]) + (acc[1] + acc[3]);
        for (r, e) in rr.iter().zip(re) {
            let f = r - s * e;
            sum += f * f;
        }
        if self.rule.is_exact() {
            sum / self.q as f64
        } else {
            (sum + self.shrink_sse) / self.q as f64
        }
    }

    /// Weights of the chosen columns (in the order added) and the output bias, by
    /// back-substitution on `[[R, γ], [0, ‖e‖]]·[w; b2] = [c; eᵀr/‖e‖]` (`c = β` without
    /// a ridge). `None` when the bias column is dependent: exact `newrb` then solves by
    /// minimum norm; with a ridge, use [`solve_without_bias`](Self::solve_without_bias).
    pub fn solve(&self) -> Option<(Vec<f64>, f64)> {
        if !self.bias_independent() {
            return None;
        }
        let bias = dot(&self.ones_resid, &self.resid) / dot(&self.ones_resid, &self.ones_resid);
        Some((self.back_substitute(bias), bias))
    }

    /// With a ridge, the weights when the bias column is dependent on the chosen
    /// columns: the fit with bias is the fit without it, so `b2 = 0` and `R·w = c`.
    pub fn solve_without_bias(&self) -> (Vec<f64>, f64) {
        (self.back_substitute(0.0), 0.0)
    }

    fn back_substitute(&self, bias: f64) -> Vec<f64> {
        let k = self.len();
        let kept = if self.rule.is_exact() {
            &self.beta
        } else {
            &self.kept
        };
        let mut w = vec![0.0; k];
        for m in (0..k).rev() {
            let mut s = kept[m] - self.gamma[m] * bias;
            for (l, wl) in w.iter().enumerate().skip(m + 1) {
                s -= self.r[l * (l + 1) / 2 + m] * wl;
            }
            w[m] = s / self.r[m * (m + 1) / 2 + m];
        }
        w
    }
}
