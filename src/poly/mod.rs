//! The classical baseline: a bivariate polynomial least-squares model y = p(u, T).
//!
//! The polynomial has total degree d in the gyro output u (V) and the temperature T
//! (°C). For conditioning, each input is first mapped to [−1, 1] by the modelling
//! set's range, `x' = (2x − (max + min))/(max − min)`, and the basis is the products
//! `T_i(u')·T_j(T')` of Chebyshev polynomials with `i + j ≤ d`
//! ((d + 1)(d + 2)/2 terms); it spans the same polynomials as the monomials `uⁱTʲ`.
//! The coefficients are the least-squares solution by the crate's one solver
//! ([`lstsq`](crate::rbf::min_norm::lstsq), a complete orthogonal decomposition); a
//! rank-deficient system gets the minimum-norm solution at the shared rank tolerance
//! [`RANK_TOL`](crate::rbf::min_norm::RANK_TOL), and the model records its rank.
//!
//! Usage: `PolyParams::new(3).check()? .fit(&inputs, &targets)?` → an immutable
//! [`PolyModel`] with [`PolyModel::predict`]; [`choose_degree`] picks d by k-fold
//! cross-validation.

mod basis;
mod degree;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::rbf::min_norm::{RANK_TOL, lstsq};
pub(crate) use basis::terms as basis_terms;
use basis::{InputScale, terms};
pub use degree::{DegreeChoice, choose_degree};

/// Highest total degree accepted: beyond it the model is an interpolant, not a
/// baseline, and the basis has more than 90 terms.
pub const MAX_DEGREE: usize = 12;

/// The RMS of `targets − predict(u, T)` over `inputs`: a fitted trend's training RMS,
/// in the targets' unit.
pub(crate) fn train_rms(
    inputs: &[[f64; 2]],
    targets: &[f64],
    predict: impl Fn(f64, f64) -> f64,
) -> f64 {
    let sse: f64 = inputs
        .iter()
        .zip(targets)
        .map(|(x, y)| (y - predict(x[0], x[1])).powi(2))
        .sum();
    (sse / inputs.len() as f64).sqrt()
}

/// Number of terms of a total-degree-`d` bivariate polynomial: (d + 1)(d + 2)/2.
pub fn term_count(degree: usize) -> usize {
    (degree + 1) * (degree + 2) / 2
}

/// Why a polynomial model could not be fitted or loaded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolyError {
    /// The degree is out of range.
    #[error("polynomial degree {degree}: expected 0 to {MAX_DEGREE}")]
    BadDegree {
        /// The requested degree.
        degree: usize,
    },
    /// Inputs and targets have different lengths.
    #[error("{inputs} input pairs (u, T) but {targets} targets: expected one target per input")]
    LengthMismatch {
        /// Number of inputs.
        inputs: usize,
        /// Number of targets.
        targets: usize,
    },
    /// An input or target is NaN or infinite.
    #[error("sample #{index}: {field} = {value}, expected a finite number")]
    NonFinite {
        /// Sample index, from 0.
        index: usize,
        /// `u_v`, `temp_c` or `target`.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// Fewer samples than polynomial terms.
    #[error(
        "a degree-{degree} polynomial has {terms} terms but there are only {samples} \
         samples; lower the degree"
    )]
    TooFewSamples {
        /// The degree.
        degree: usize,
        /// Terms to determine.
        terms: usize,
        /// Samples available.
        samples: usize,
    },
    /// A cross-validation setting is out of range.
    #[error(
        "cross-validation with {folds} folds on {samples} samples: expected 2 to {samples} folds"
    )]
    BadFolds {
        /// Folds requested.
        folds: usize,
        /// Samples available.
        samples: usize,
    },
    /// A stored model is inconsistent.
    #[error("invalid polynomial model: {0}")]
    Invalid(String),
}

/// Settings of a polynomial fit: a builder checked once by [`check`](Self::check).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolyParams {
    degree: usize,
}

impl PolyParams {
    /// A fit of total degree `degree` (0 to [`MAX_DEGREE`]).
    pub fn new(degree: usize) -> Self {
        Self { degree }
    }

    /// Check the degree.
    pub fn check(self) -> Result<ValidPolyParams, PolyError> {
        if self.degree > MAX_DEGREE {
            return Err(PolyError::BadDegree {
                degree: self.degree,
            });
        }
        Ok(ValidPolyParams {
            degree: self.degree,
        })
    }

    /// [`check`](Self::check) then [`ValidPolyParams::fit`].
    pub fn fit(self, inputs: &[[f64; 2]], targets: &[f64]) -> Result<PolyModel, PolyError> {
        self.check()?.fit(inputs, targets)
    }
}

/// Checked [`PolyParams`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidPolyParams {
    degree: usize,
}

impl ValidPolyParams {
    /// The total degree.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Fit the polynomial to `inputs` = `[u_v, temp_c]` pairs and `targets` (any unit:
    /// Δω or ω in deg/s). The scaling ranges are the inputs' own. An input that is
    /// constant over the samples (one temperature only) drops the terms that vary
    /// with it, so the model does not depend on it.
    pub fn fit(&self, inputs: &[[f64; 2]], targets: &[f64]) -> Result<PolyModel, PolyError> {
        check_samples(inputs, targets)?;
        let u_scale = InputScale::of(inputs.iter().map(|x| x[0]));
        let t_scale = InputScale::of(inputs.iter().map(|x| x[1]));
        let all_terms = terms(self.degree);
        // A constant input maps to 0; its non-constant Chebyshev terms would only
        // duplicate the constant term.
        let active: Vec<usize> = (0..all_terms.len())
            .filter(|&k| {
                let (i, j) = all_terms[k];
                (i == 0 || !u_scale.is_constant()) && (j == 0 || !t_scale.is_constant())
            })
            .collect();
        let (n, m) = (inputs.len(), active.len());
        if n < m {
            return Err(PolyError::TooFewSamples {
                degree: self.degree,
                terms: m,
                samples: n,
            });
        }
        let rows: Vec<Vec<f64>> = inputs
            .iter()
            .map(|x| basis::row(self.degree, u_scale.apply(x[0]), t_scale.apply(x[1])))
            .collect();
        let a = DMatrix::from_fn(n, m, |r, c| rows[r][active[c]]);
        let solution = lstsq(a, targets, RANK_TOL);
        let (x, rank) = (solution.x, solution.rank);
        let mut coefficients = vec![0.0; all_terms.len()];
        for (c, &k) in active.iter().enumerate() {
            coefficients[k] = x[c];
        }
        let mut model = PolyModel {
            degree: self.degree,
            u_range_v: [u_scale.min, u_scale.max],
            t_range_c: [t_scale.min, t_scale.max],
            coefficients,
            rank,
            train_rms: 0.0,
        };
        model.train_rms = train_rms(inputs, targets, |u, t| model.predict(u, t));
        Ok(model)
    }
}

/// Lengths equal, at least one sample, everything finite.
pub(crate) fn check_samples(inputs: &[[f64; 2]], targets: &[f64]) -> Result<(), PolyError> {
    if inputs.len() != targets.len() {
        return Err(PolyError::LengthMismatch {
            inputs: inputs.len(),
            targets: targets.len(),
        });
    }
    for (index, (x, &y)) in inputs.iter().zip(targets).enumerate() {
        for (field, value) in [("u_v", x[0]), ("temp_c", x[1]), ("target", y)] {
            if !value.is_finite() {
                return Err(PolyError::NonFinite {
                    index,
                    field,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// A fitted bivariate polynomial y = Σ c_ij·T_i(u')·T_j(T'), i + j ≤ degree.
///
/// Serialised with its degree, scaling ranges, coefficients (ordered by total degree
/// i + j, then by rising j), rank and training RMS; loading validates them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PolyModelFields")]
pub struct PolyModel {
    degree: usize,
    u_range_v: [f64; 2],
    t_range_c: [f64; 2],
    coefficients: Vec<f64>,
    rank: usize,
    train_rms: f64,
}

/// The serialised fields of a [`PolyModel`], before validation.
#[derive(Deserialize)]
struct PolyModelFields {
    degree: usize,
    u_range_v: [f64; 2],
    t_range_c: [f64; 2],
    coefficients: Vec<f64>,
    rank: usize,
    train_rms: f64,
}

impl TryFrom<PolyModelFields> for PolyModel {
    type Error = PolyError;

    fn try_from(f: PolyModelFields) -> Result<Self, PolyError> {
        let invalid = |s: String| Err(PolyError::Invalid(s));
        if f.degree > MAX_DEGREE {
            return invalid(format!("degree {} exceeds {MAX_DEGREE}", f.degree));
        }
        let n = term_count(f.degree);
        if f.coefficients.len() != n {
            return invalid(format!(
                "{} coefficients for degree {}, expected {n}",
                f.coefficients.len(),
                f.degree
            ));
        }
        if let Some(i) = f.coefficients.iter().position(|c| !c.is_finite()) {
            return invalid(format!("coefficient #{i} is not a finite number"));
        }
        for (name, [lo, hi]) in [("u_range_v", f.u_range_v), ("t_range_c", f.t_range_c)] {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return invalid(format!("{name} = [{lo}, {hi}] is not a finite range"));
            }
        }
        if f.rank > n || !(f.train_rms.is_finite() && f.train_rms >= 0.0) {
            return invalid(format!(
                "rank {} or train_rms {} out of range",
                f.rank, f.train_rms
            ));
        }
        Ok(Self {
            degree: f.degree,
            u_range_v: f.u_range_v,
            t_range_c: f.t_range_c,
            coefficients: f.coefficients,
            rank: f.rank,
            train_rms: f.train_rms,
        })
    }
}

impl PolyModel {
    /// The prediction p(u, T) for an output voltage `u_v` (V) and temperature
    /// `temp_c` (°C), in the targets' unit. Outside the modelling ranges it
    /// extrapolates (see [`in_range`](Self::in_range)).
    ///
    /// The sum runs over the terms in the order of the coefficients, from 0, each
    /// term `(T_i(u')·T_j(T'))·c_ij`: the operations, in the order, of
    /// [`predict_f32`](Self::predict_f32) and of the exported C code. It allocates
    /// nothing (the trainer evaluates a trend at every sample of every fold).
    pub fn predict(&self, u_v: f64, temp_c: f64) -> f64 {
        let us = InputScale::from_range(self.u_range_v);
        let ts = InputScale::from_range(self.t_range_c);
        let cu = basis::chebyshev_array(us.apply(u_v), self.degree);
        let ct = basis::chebyshev_array(ts.apply(temp_c), self.degree);
        let mut acc = 0.0;
        let mut c = self.coefficients.iter();
        for total in 0..=self.degree {
            for j in 0..=total {
                acc += cu[total - j] * ct[j] * c.next().copied().unwrap_or(0.0);
            }
        }
        acc
    }

    /// Whether (u, T) lies within the modelling ranges of both inputs.
    pub fn in_range(&self, u_v: f64, temp_c: f64) -> bool {
        let within = |x: f64, [lo, hi]: [f64; 2]| lo <= x && x <= hi;
        within(u_v, self.u_range_v) && within(temp_c, self.t_range_c)
    }

    /// Total degree d.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Modelling range of u, `[min, max]`, V.
    pub fn u_range_v(&self) -> [f64; 2] {
        self.u_range_v
    }

    /// Modelling range of T, `[min, max]`, °C.
    pub fn t_range_c(&self) -> [f64; 2] {
        self.t_range_c
    }

    /// The Chebyshev coefficients c_ij, ordered by i + j then j.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// Numerical rank of the least-squares system (below the term count when the
    /// samples could not determine every coefficient).
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// Root mean square of the training residuals, in the targets' unit.
    pub fn train_rms(&self) -> f64 {
        self.train_rms
    }

    /// [`predict`](Self::predict) in single precision, as float-only firmware (and the
    /// `--precision f32` C export) evaluates it: every constant rounded to `f32`
    /// (the range sums and widths computed in `f64` first), the same operations in
    /// the same order.
    pub fn predict_f32(&self, u_v: f32, temp_c: f32) -> f32 {
        let scale = |x: f32, [lo, hi]: [f64; 2]| {
            if hi <= lo {
                0.0
            } else {
                (2.0 * x - (hi + lo) as f32) / (hi - lo) as f32
            }
        };
        let chebyshev = |x: f32| {
            let mut t = [0.0f32; MAX_DEGREE + 1];
            t[0] = 1.0;
            if self.degree >= 1 {
                t[1] = x;
            }
            for k in 2..=self.degree {
                t[k] = 2.0 * x * t[k - 1] - t[k - 2];
            }
            t
        };
        let cu = chebyshev(scale(u_v, self.u_range_v));
        let ct = chebyshev(scale(temp_c, self.t_range_c));
        let mut acc = 0.0f32;
        let mut c = self.coefficients.iter();
        for total in 0..=self.degree {
            for j in 0..=total {
                acc += cu[total - j] * ct[j] * c.next().map_or(0.0, |&c| c as f32);
            }
        }
        acc
    }
}

#[cfg(test)]
mod tests;
