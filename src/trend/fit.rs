//! The Levenberg–Marquardt fit of the physical trend (see [`super::physical`]).

use nalgebra::{DMatrix, DVector};

use super::physical::{MAX_PHYSICAL_DEGREE, dot};

/// Levenberg–Marquardt iterations at most.
const MAX_ITERATIONS: usize = 200;

/// The least-squares problem: readings, rates and the temperature basis; the
/// parameters are `[u0 coefficients, kd coefficients, kg coefficients]`, `active`
/// each.
pub(super) struct Problem<'a> {
    pub u: &'a [f64],
    pub rates: &'a [f64],
    pub basis: &'a [[f64; MAX_PHYSICAL_DEGREE + 1]],
    pub active: usize,
}

impl Problem<'_> {
    fn at(&self, p: &DVector<f64>, i: usize) -> [f64; 3] {
        let b = &self.basis[i][..self.active];
        let a = self.active;
        let s = p.as_slice();
        [dot(b, &s[..a]), dot(b, &s[a..2 * a]), dot(b, &s[2 * a..])]
    }

    /// Weighted residuals `(u − u0 − kd·sin(kg·ω))/(kd·kg·cos(kg·ω))` (deg/s to first
    /// order) and, with `jacobian`, their derivatives with the weights held fixed.
    fn residuals(&self, p: &DVector<f64>, jacobian: bool) -> (DVector<f64>, Option<DMatrix<f64>>) {
        let n = self.u.len();
        let a = self.active;
        let mut r = DVector::zeros(n);
        let mut j = jacobian.then(|| DMatrix::zeros(n, 3 * a));
        for i in 0..n {
            let [u0, kd, kg] = self.at(p, i);
            let w = self.rates[i];
            let (s, c) = (kg * w).sin_cos();
            // The local slope, bounded away from 0 where kg·ω nears π/2.
            let slope = (kd * kg * c.max(0.05)).abs().max(f64::MIN_POSITIVE);
            r[i] = (self.u[i] - u0 - kd * s) / slope;
            if let Some(j) = j.as_mut() {
                for k in 0..a {
                    let bk = self.basis[i][k];
                    j[(i, k)] = -bk / slope;
                    j[(i, a + k)] = -bk * s / slope;
                    j[(i, 2 * a + k)] = -bk * kd * w * c / slope;
                }
            }
        }
        (r, j)
    }

    fn cost(&self, p: &DVector<f64>) -> f64 {
        let c = self.residuals(p, false).0.norm_squared();
        if c.is_finite() { c } else { f64::INFINITY }
    }

    /// kg constant from a grid of nonlinearities, u0(T), kd(T) by linear least squares.
    pub fn start(&self) -> DVector<f64> {
        let a = self.active;
        let n = self.u.len();
        let w_max = self
            .rates
            .iter()
            .fold(0.0f64, |m, w| m.max(w.abs()))
            .max(1e-9);
        let mut best: Option<(f64, DVector<f64>)> = None;
        for step in 1..=30 {
            let kg = 0.05 * step as f64 / w_max;
            let design = DMatrix::from_fn(n, 2 * a, |i, c| {
                let b = self.basis[i][c % a];
                if c < a {
                    b
                } else {
                    b * (kg * self.rates[i]).sin()
                }
            });
            let x = crate::rbf::min_norm::lstsq(design, self.u, crate::rbf::min_norm::RANK_TOL).x;
            let mut p = DVector::zeros(3 * a);
            for c in 0..2 * a {
                p[c] = x[c];
            }
            p[2 * a] = kg;
            let cost = self.cost(&p);
            if best.as_ref().is_none_or(|(b, _)| cost < *b) {
                best = Some((cost, p));
            }
        }
        best.map_or_else(|| DVector::zeros(3 * a), |(_, p)| p)
    }

    /// Levenberg–Marquardt from `p`: `(JᵀJ + μ·diag(JᵀJ))·δ = −Jᵀr`, μ divided by 3
    /// after a step that lowers the cost, multiplied by 4 otherwise; stops when a step
    /// changes the cost by less than 1e-12 of it, or after [`MAX_ITERATIONS`].
    pub fn levenberg_marquardt(&self, mut p: DVector<f64>) -> DVector<f64> {
        let mut mu = 1e-3;
        let mut cost = self.cost(&p);
        for _ in 0..MAX_ITERATIONS {
            let (r, j) = self.residuals(&p, true);
            let Some(j) = j else { break };
            let jtj = j.transpose() * &j;
            let g = j.transpose() * r;
            let mut improved = false;
            for _ in 0..30 {
                let mut a = jtj.clone();
                for k in 0..a.nrows() {
                    a[(k, k)] += mu * jtj[(k, k)].max(1e-30);
                }
                let Some(chol) = a.cholesky() else {
                    mu *= 4.0;
                    continue;
                };
                let next = &p - chol.solve(&g);
                let c = self.cost(&next);
                if c < cost {
                    let gain = cost - c;
                    p = next;
                    cost = c;
                    mu = (mu / 3.0).max(1e-12);
                    improved = gain > 1e-12 * cost;
                    break;
                }
                mu *= 4.0;
            }
            if !improved {
                break;
            }
        }
        p
    }
}
