//! The polynomial basis: input scaling to [−1, 1] and products of Chebyshev
//! polynomials ordered by total degree.

/// The affine map of one input onto [−1, 1] by its modelling range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct InputScale {
    /// Smallest modelling value.
    pub min: f64,
    /// Largest modelling value.
    pub max: f64,
}

impl InputScale {
    /// The range of `values` (at least one, all finite: checked by the caller).
    pub fn of(values: impl Iterator<Item = f64>) -> Self {
        let (min, max) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
        Self { min, max }
    }

    /// A stored `[min, max]` range.
    pub fn from_range([min, max]: [f64; 2]) -> Self {
        Self { min, max }
    }

    /// Whether the range is a single value.
    pub fn is_constant(&self) -> bool {
        self.max <= self.min
    }

    /// `x' = (2x − (max + min))/(max − min)`; 0 for a constant input.
    pub fn apply(&self, x: f64) -> f64 {
        if self.is_constant() {
            0.0
        } else {
            (2.0 * x - (self.max + self.min)) / (self.max - self.min)
        }
    }
}

/// The exponent pairs (i, j) of the basis `T_i(u')·T_j(T')`, `i + j ≤ degree`,
/// ordered by total degree, then by rising j.
pub(crate) fn terms(degree: usize) -> Vec<(usize, usize)> {
    (0..=degree)
        .flat_map(|total| (0..=total).map(move |j| (total - j, j)))
        .collect()
}

/// Chebyshev polynomials T_0(x) … T_n(x) by the recurrence
/// T_{k+1} = 2x·T_k − T_{k−1}.
fn chebyshev(x: f64, n: usize) -> Vec<f64> {
    let mut t = Vec::with_capacity(n + 1);
    t.push(1.0);
    if n >= 1 {
        t.push(x);
    }
    for k in 2..=n {
        t.push(2.0 * x * t[k - 1] - t[k - 2]);
    }
    t
}

/// [`chebyshev`] into a fixed array (no allocation), `n ≤ MAX_DEGREE`; entries past
/// `n` are 0.
pub(super) fn chebyshev_array(x: f64, n: usize) -> [f64; super::MAX_DEGREE + 1] {
    let mut t = [0.0; super::MAX_DEGREE + 1];
    t[0] = 1.0;
    if n >= 1 {
        t[1] = x;
    }
    for k in 2..=n.min(super::MAX_DEGREE) {
        t[k] = 2.0 * x * t[k - 1] - t[k - 2];
    }
    t
}

/// One row of the design matrix: every basis function at scaled inputs (u', T'), in
/// the order of [`terms`].
pub(super) fn row(degree: usize, u_scaled: f64, t_scaled: f64) -> Vec<f64> {
    let cu = chebyshev(u_scaled, degree);
    let ct = chebyshev(t_scaled, degree);
    terms(degree)
        .into_iter()
        .map(|(i, j)| cu[i] * ct[j])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn chebyshev_polynomials_match_their_closed_forms() {
        // T_k(cos θ) = cos(kθ).
        let theta = 0.7f64;
        for (k, v) in chebyshev(theta.cos(), 6).into_iter().enumerate() {
            assert_abs_diff_eq!(v, (k as f64 * theta).cos(), epsilon = 1e-14);
        }
    }

    #[test]
    fn terms_are_ordered_by_total_degree() {
        assert_eq!(
            terms(2),
            vec![(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)]
        );
        assert_eq!(terms(5).len(), super::super::term_count(5));
    }

    #[test]
    fn scaling_maps_the_range_onto_minus_one_to_one() {
        let s = InputScale::of([-30.0, 50.0, 10.0].into_iter());
        assert_eq!(
            (s.apply(-30.0), s.apply(50.0), s.apply(10.0)),
            (-1.0, 1.0, 0.0)
        );
        let c = InputScale::of([20.0, 20.0].into_iter());
        assert!(c.is_constant());
        assert_eq!(c.apply(35.0), 0.0);
    }
}
