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

use super::kernel::{BLOCK, dot, dots, sub_combination, sub_scaled};
use super::select::DEPENDENT_REL_NORM2;

/// Incremental QR of `[chosen kernel columns, 1]` and the target's residual.
pub struct Basis {
    q: usize,
    /// Orthonormal vectors `q_1…q_k`, `k × q`.
    vecs: Vec<f64>,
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
    /// The empty basis for target `t`.
    pub fn new(t: &[f64]) -> Self {
        let q = t.len();
        Self {
            q,
            vecs: Vec::new(),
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

    /// Add kernel column `g` (original squared norm `norm2_0`), given its classical
    /// Gram–Schmidt coefficients `h_m = q_mᵀg` (the selection has computed them
    /// already). Returns the new unit vector `q_k` and `β_k = q_kᵀt`, or `None` when
    /// `g` is numerically in the span already (remaining
    /// `‖g'‖² ≤ DEPENDENT_REL_NORM2·norm2_0`), leaving the basis unchanged.
    ///
    /// The first pass subtracts `Σ h_m q_m`; the second re-orthogonalises the result
    /// against the basis in blocks of eight (classical within a block, sequential
    /// between blocks, so one read of the basis) and adds its coefficients to `R`'s
    /// column.
    pub fn add(&mut self, g: &[f64], h: &[f64], norm2_0: f64) -> Option<(&[f64], f64)> {
        let q = self.q;
        debug_assert_eq!(h.len(), self.len());
        self.work.clear();
        self.work.extend_from_slice(g);
        let k = self.len();
        let full = k / BLOCK * BLOCK;
        let vec = |m: usize| &self.vecs[m * q..(m + 1) * q];
        for m0 in (0..full).step_by(BLOCK) {
            let c: [f64; BLOCK] = std::array::from_fn(|l| h[m0 + l]);
            sub_combination(&mut self.work, c, std::array::from_fn(|l| vec(m0 + l)));
        }
        for (m, &hm) in h.iter().enumerate().skip(full) {
            sub_scaled(&mut self.work, hm, vec(m));
        }
        self.coef_sum.clear();
        self.coef_sum.extend_from_slice(h);
        for m0 in (0..full).step_by(BLOCK) {
            let xs: [&[f64]; BLOCK] = std::array::from_fn(|l| vec(m0 + l));
            let c = dots(xs, &self.work);
            sub_combination(&mut self.work, c, xs);
            for (sum, cl) in self.coef_sum[m0..m0 + BLOCK].iter_mut().zip(c) {
                *sum += cl;
            }
        }
        for m in full..k {
            let c = dot(vec(m), &self.work);
            sub_scaled(&mut self.work, c, vec(m));
            self.coef_sum[m] += c;
        }
        let norm2 = dot(&self.work, &self.work);
        // NaN-safe: anything but a clearly positive remainder is dependent.
        if norm2.partial_cmp(&(DEPENDENT_REL_NORM2 * norm2_0)) != Some(std::cmp::Ordering::Greater)
        {
            return None;
        }
        let rkk = norm2.sqrt();
        self.r.extend_from_slice(&self.coef_sum);
        self.r.push(rkk);
        let start = self.vecs.len();
        self.vecs.extend(self.work.iter().map(|w| w / rkk));
        let v = &self.vecs[start..];
        let beta = dot(v, &self.resid);
        sub_scaled(&mut self.resid, beta, v);
        let gamma = dot(v, &self.ones_resid);
        sub_scaled(&mut self.ones_resid, gamma, v);
        self.beta.push(beta);
        self.gamma.push(gamma);
        Some((v, beta))
    }

    /// Whether the bias column is numerically independent of the chosen columns
    /// (`‖e‖² > DEPENDENT_REL_NORM2·Q`).
    pub fn bias_independent(&self) -> bool {
        dot(&self.ones_resid, &self.ones_resid) > DEPENDENT_REL_NORM2 * self.q as f64
    }

    /// Mean squared training error of the least-squares fit with bias over the chosen
    /// columns: `‖r − e·(eᵀr/eᵀe)‖²/Q` (without the bias term when the bias is
    /// dependent).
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
        sum / self.q as f64
    }

    /// Weights of the chosen columns (in the order added) and the output bias, by
    /// back-substitution on `[[R, γ], [0, ‖e‖]]·[w; b2] = [β; eᵀr/‖e‖]`. `None` when
    /// the bias column is dependent (the caller then solves by SVD).
    pub fn solve(&self) -> Option<(Vec<f64>, f64)> {
        if !self.bias_independent() {
            return None;
        }
        let k = self.len();
        let bias = dot(&self.ones_resid, &self.resid) / dot(&self.ones_resid, &self.ones_resid);
        let mut w = vec![0.0; k];
        for m in (0..k).rev() {
            let mut s = self.beta[m] - self.gamma[m] * bias;
            for (l, wl) in w.iter().enumerate().skip(m + 1) {
                s -= self.r[l * (l + 1) / 2 + m] * wl;
            }
            w[m] = s / self.r[m * (m + 1) / 2 + m];
        }
        Some((w, bias))
    }
}
