//! Straight-line least squares, shared by the nominal calibration, the scale-factor
//! figures and the temperature coefficients.

/// A least-squares line `y = intercept + slope·x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Line {
    /// dy/dx.
    pub slope: f64,
    /// y at x = 0.
    pub intercept: f64,
    /// Root mean square of the residuals y − (intercept + slope·x).
    pub rms_residual: f64,
    /// Largest |residual|.
    pub max_abs_residual: f64,
}

/// Fit `y = a + b·x` by least squares through the `(x, y)` pairs, on centred sums for
/// conditioning. With fewer than two distinct x the slope is NaN (callers check the
/// number of distinct x first).
pub(crate) fn fit_line(xy: impl Iterator<Item = (f64, f64)> + Clone) -> Line {
    let n = xy.clone().count() as f64;
    let (sx, sy) = xy.clone().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (sxx, sxy) = xy.clone().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (x - mx), b + (x - mx) * (y - my))
    });
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let (sse, max_abs) = xy.fold((0.0, 0.0f64), |(s, m), (x, y)| {
        let r = y - intercept - slope * x;
        (s + r * r, m.max(r.abs()))
    });
    Line {
        slope,
        intercept,
        rms_residual: (sse / n).sqrt(),
        max_abs_residual: max_abs,
    }
}

/// How many distinct values `values` holds when values no more than `tol` apart (after
/// sorting, neighbour to neighbour) count as one.
pub(crate) fn count_distinct(values: impl Iterator<Item = f64>, tol: f64) -> usize {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return 0;
    }
    1 + v.windows(2).filter(|w| w[1] - w[0] > tol).count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn fits_a_line_through_hand_worked_points() {
        // (0, 1), (1, 3), (2, 4): x̄ = 1, ȳ = 8/3, Sxx = 2, Sxy = 3 → slope 1.5,
        // intercept 8/3 − 1.5 = 7/6; residuals −1/6, 1/3, −1/6.
        let pts = [(0.0, 1.0), (1.0, 3.0), (2.0, 4.0)];
        let l = fit_line(pts.iter().copied());
        assert_abs_diff_eq!(l.slope, 1.5, epsilon = 1e-15);
        assert_abs_diff_eq!(l.intercept, 7.0 / 6.0, epsilon = 1e-15);
        assert_abs_diff_eq!(l.max_abs_residual, 1.0 / 3.0, epsilon = 1e-15);
        let rms = ((1.0 / 36.0 + 1.0 / 9.0 + 1.0 / 36.0) / 3.0f64).sqrt();
        assert_abs_diff_eq!(l.rms_residual, rms, epsilon = 1e-15);
    }

    #[test]
    fn counts_values_closer_than_the_tolerance_as_one() {
        assert_eq!(
            count_distinct([10.0, -10.0, 10.2, 0.0, 0.1].into_iter(), 0.5),
            3
        );
        assert_eq!(count_distinct([1.0, 1.0].into_iter(), 0.0), 1);
        assert_eq!(count_distinct(std::iter::empty(), 0.5), 0);
    }
}
