//! A literal, dense transcription of MATLAB's `newrb`/`designrb`, for comparison only.
//!
//! It keeps the full matrix `P` of candidate columns, orthogonalises every remaining
//! column against the last chosen one at each step (`P = P − wj·(wjᵀP)/(wjᵀwj)`),
//! recomputes all scores from the columns, and re-solves the full least-squares problem
//! `t = [w b2]·[a1; 1]` after every neuron. Besides MATLAB's rule it applies fogcal's
//! documented dependency rule (a column whose squared norm fell to
//! `DEPENDENT_REL_NORM2` of its original counts as score 0 and is not projected
//! out) and, with as many neurons as samples, the minimum-norm weights.

use nalgebra::{DMatrix, DVector};

use crate::rbf::DEPENDENT_REL_NORM2;

/// What the reference produced.
pub struct RefRun {
    pub picked: Vec<usize>,
    pub weights: Vec<f64>,
    pub bias: f64,
    pub mse_history: Vec<f64>,
}

/// MATLAB's `radbas(dist(w, p)·b)` for one pair of inputs.
fn radbas_dist(b: f64, a: [f64; 2], c: [f64; 2]) -> f64 {
    let dist = ((a[0] - c[0]).powi(2) + (a[1] - c[1]).powi(2)).sqrt();
    (-(dist * b).powi(2)).exp()
}

/// MATLAB's `solvelin2` (`x = t/[a1; ones]`): Householder QR least squares while
/// there are more samples than unknowns, and the minimum-norm solution
/// `x = Mᵀ(MMᵀ)⁻¹t` (Cholesky) once there are not (`Q` neurons and a bias).
fn solve(x: &[[f64; 2]], t: &[f64], centres: &[[f64; 2]], b: f64) -> (Vec<f64>, f64, f64) {
    let (q, k) = (x.len(), centres.len());
    let m = DMatrix::from_fn(q, k + 1, |i, j| {
        if j < k {
            radbas_dist(b, x[i], centres[j])
        } else {
            1.0
        }
    });
    let td = DVector::from_column_slice(t);
    let sol = if k < q {
        let qr = m.clone().qr();
        qr.r()
            .solve_upper_triangular(&(qr.q().transpose() * &td))
            .unwrap()
    } else {
        let gram = &m * m.transpose();
        m.transpose() * gram.cholesky().unwrap().solve(&td)
    };
    let fitted = &m * &sol;
    let mse = t
        .iter()
        .zip(fitted.iter())
        .map(|(ti, fi)| (ti - fi).powi(2))
        .sum::<f64>()
        / q as f64;
    (sol.rows(0, k).iter().copied().collect(), sol[k], mse)
}

/// `newrb(p, t, goal, spread, mn)` on network inputs `x`.
pub fn reference_newrb(x: &[[f64; 2]], t: &[f64], goal: f64, spread: f64, mn: usize) -> RefRun {
    let q = x.len();
    let b = (-(0.5f64).ln()).sqrt() / spread;
    let mut p = DMatrix::from_fn(q, q, |i, j| radbas_dist(b, x[i], x[j]));
    let mut pp0: Vec<f64> = (0..q).map(|j| p.column(j).norm_squared()).collect();
    let d = DVector::from_column_slice(t);
    let dd = d.dot(&d);
    let mut left: Vec<usize> = (0..q).collect();
    let mut last_w: Option<DVector<f64>> = None;
    let mean = t.iter().sum::<f64>() / q as f64;
    let mut run = RefRun {
        picked: Vec::new(),
        weights: Vec::new(),
        bias: 0.0,
        mse_history: vec![t.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / q as f64],
    };
    for k in 1..=mn.min(q) {
        if let Some(wj) = &last_w {
            let a = (wj.transpose() * &p) / wj.dot(wj);
            p -= wj * a;
        }
        // e = ((P'·d)'.^2) ./ (dd·PP'), NaN → 0, first maximum.
        let mut pick = 0;
        let mut best = f64::NEG_INFINITY;
        for (j, &pp0_j) in pp0.iter().enumerate() {
            let pp = p.column(j).norm_squared();
            let mut e = p.column(j).dot(&d).powi(2) / (dd * pp);
            if e.is_nan() || pp <= DEPENDENT_REL_NORM2 * pp0_j {
                e = 0.0;
            }
            if e > best {
                best = e;
                pick = j;
            }
        }
        let col = p.column(pick).clone_owned();
        let independent = col.norm_squared() > DEPENDENT_REL_NORM2 * pp0[pick];
        last_w = independent.then_some(col);
        p = p.remove_column(pick);
        pp0.remove(pick);
        run.picked.push(left.remove(pick));
        let centres: Vec<[f64; 2]> = run.picked.iter().map(|&i| x[i]).collect();
        let (w, b2, mse) = solve(x, t, &centres, b);
        run.weights = w;
        run.bias = b2;
        run.mse_history.push(mse);
        if k >= 2 && mse < goal {
            break;
        }
    }
    run
}

/// Regularised orthogonal least squares (Chen, Chng & Alkadhimi, Int. J. Control 64,
/// 1996), transcribed literally on dense matrices, with fogcal's bias and rank rules.
///
/// Candidates are the kernel columns `p_j`. Each step orthogonalises the remaining
/// columns against the last chosen `w` (classical Gram–Schmidt on the full matrix),
/// and scores each by the regularised error reduction ratio
/// `[rerr]_j = (w_jᵀd)² / ((w_jᵀw_j + λ)·dᵀd)`; a column whose remaining norm is at
/// most `RANK_TOL` of its original is dependent and never chosen; when only such
/// columns remain, selection stops. The orthogonal weights are
/// `g_k = w_kᵀd/(w_kᵀw_k + λ)`; the bias column `1`, orthogonalised against the chosen
/// `w`, is not penalised. The network's outputs at the training inputs are
/// `f = Σ_k g_k·w_k + e·(eᵀd/eᵀe)`, and the weights and bias are the exact solution of
/// `[P_chosen, 1]·[θ; b2] = f`, found by dense QR. The MSE is that of `f`; training
/// stops at the first count from two on whose MSE is below the goal. Needs `mn < Q`.
pub fn reference_rols(
    x: &[[f64; 2]],
    t: &[f64],
    goal: f64,
    spread: f64,
    mn: usize,
    lambda: f64,
) -> RefRun {
    use crate::rbf::min_norm::RANK_TOL;
    let q = x.len();
    let b = (-(0.5f64).ln()).sqrt() / spread;
    let p0 = DMatrix::from_fn(q, q, |i, j| radbas_dist(b, x[i], x[j]));
    let mut p = p0.clone();
    let pp0: Vec<f64> = (0..q).map(|j| p.column(j).norm_squared()).collect();
    let d = DVector::from_column_slice(t);
    let dd = d.dot(&d);
    let mut left: Vec<usize> = (0..q).collect();
    let mut chosen_w: Vec<DVector<f64>> = Vec::new();
    let mean = t.iter().sum::<f64>() / q as f64;
    let mut run = RefRun {
        picked: Vec::new(),
        weights: Vec::new(),
        bias: 0.0,
        mse_history: vec![t.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / q as f64],
    };
    let mut left_pp0: Vec<f64> = pp0.clone();
    for k in 1..=mn.min(q) {
        if let Some(wj) = chosen_w.last() {
            let a = (wj.transpose() * &p) / wj.dot(wj);
            p -= wj * a;
        }
        let mut pick = None;
        let mut best = f64::NEG_INFINITY;
        for (j, &pp0_j) in left_pp0.iter().enumerate() {
            let pp = p.column(j).norm_squared();
            if pp <= RANK_TOL * RANK_TOL * pp0_j {
                continue;
            }
            let mut e = p.column(j).dot(&d).powi(2) / ((pp + lambda) * dd);
            if e.is_nan() {
                e = 0.0;
            }
            if e > best {
                best = e;
                pick = Some(j);
            }
        }
        let Some(pick) = pick else { break };
        chosen_w.push(p.column(pick).clone_owned());
        p = p.remove_column(pick);
        left_pp0.remove(pick);
        run.picked.push(left.remove(pick));
        // f = Σ g_k w_k + e·(eᵀd/eᵀe), e = 1 orthogonalised against the chosen w.
        let mut f = DVector::zeros(q);
        let mut e = DVector::from_element(q, 1.0);
        for w in &chosen_w {
            let ww = w.dot(w);
            f += w * (w.dot(&d) / (ww + lambda));
            e -= w * (w.dot(&e) / ww);
        }
        let ee = e.dot(&e);
        if ee > RANK_TOL * RANK_TOL * q as f64 {
            f += &e * (e.dot(&d) / ee);
        }
        let centres: Vec<usize> = run.picked.clone();
        let m = DMatrix::from_fn(
            q,
            k + 1,
            |i, j| if j < k { p0[(i, centres[j])] } else { 1.0 },
        );
        // f lies in the span of [P_chosen, 1] (k + 1 < Q columns here): QR solves it.
        let qr = m.qr();
        let sol = qr
            .r()
            .solve_upper_triangular(&(qr.q().transpose() * &f))
            .unwrap();
        run.weights = sol.rows(0, k).iter().copied().collect();
        run.bias = sol[k];
        let mse = (&d - &f).norm_squared() / q as f64;
        run.mse_history.push(mse);
        if k >= 2 && mse < goal {
            break;
        }
    }
    run
}
