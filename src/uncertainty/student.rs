//! Student's t quantiles for the coverage factor (JCGM 100:2008, annex G.3 and
//! table G.2): `k = t_p(ν)`, the two-sided quantile with `P(|t_ν| ≤ k) = p`.
//!
//! The t distribution's CDF is the regularised incomplete beta function,
//! `P(t_ν ≤ t) = 1 − ½·I_{ν/(ν+t²)}(ν/2, ½)` for t ≥ 0 (Abramowitz & Stegun 26.7.1),
//! evaluated by its continued fraction (Lentz's method); the quantile is found by
//! bisection. For infinite ν the normal distribution's quantile is used, from the
//! complementary error function.

/// `ln Γ(x)` for x > 0 (Lanczos approximation, g = 7, 9 terms; relative error below
/// 1e-15 for the half-integers and integers used here).
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x)Γ(1 − x) = π / sin(πx).
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, &c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The continued fraction of the incomplete beta function (Lentz's method).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    // One of Lentz's steps with coefficient aa: the factor d·c that h is multiplied by.
    let step = |aa: f64, c: &mut f64, d: &mut f64| {
        *d = 1.0 + aa * *d;
        if d.abs() < TINY {
            *d = TINY;
        }
        *c = 1.0 + aa / *c;
        if c.abs() < TINY {
            *c = TINY;
        }
        *d = 1.0 / *d;
        *d * *c
    };
    for m in 1..=10_000 {
        let m = f64::from(m);
        let m2 = 2.0 * m;
        h *= step(m * (b - m) * x / ((qam + m2) * (a + m2)), &mut c, &mut d);
        let del = step(
            -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)),
            &mut c,
            &mut d,
        );
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// The regularised incomplete beta function `I_x(a, b)`, 0 ≤ x ≤ 1.
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, 1.0 - x) / b
    }
}

/// `P(|t_ν| ≤ t)` for t ≥ 0: `1 − I_{ν/(ν+t²)}(ν/2, ½)`.
fn two_sided_t(t: f64, dof: f64) -> f64 {
    1.0 - incomplete_beta(dof / 2.0, 0.5, dof / (dof + t * t))
}

/// `erfc(x)` (Numerical Recipes' Chebyshev fit, fractional error below 1.2e-7).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let ans = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 { ans } else { 2.0 - ans }
}

/// `P(|z| ≤ x)` for a standard normal z: `1 − erfc(x/√2)`.
fn two_sided_normal(x: f64) -> f64 {
    1.0 - erfc(x / std::f64::consts::SQRT_2)
}

/// The coverage factor `k = t_p(ν)`: the two-sided Student-t quantile with
/// `P(|t_ν| ≤ k) = p` (GUM G.3.4, table G.2). `dof = None` is ν = ∞, the normal
/// quantile (1.960 for p = 0.95). A non-integer ν is first truncated to the next lower
/// integer, as GUM G.4.1 note 1 prescribes, and a ν below 1 counts as 1. `p` must lie
/// in (0, 1); outside it the result is NaN.
pub fn coverage_factor(p: f64, dof: Option<f64>) -> f64 {
    if !(p > 0.0 && p < 1.0) {
        return f64::NAN;
    }
    let cdf: Box<dyn Fn(f64) -> f64> = match dof {
        None => Box::new(two_sided_normal),
        Some(nu) if nu.is_infinite() => Box::new(two_sided_normal),
        Some(nu) => {
            let nu = nu.floor().max(1.0);
            Box::new(move |t| two_sided_t(t, nu))
        }
    };
    // The quantile lies below 1e6 for every p ≤ 1 − 1e-12 at ν ≥ 1.
    let (mut lo, mut hi) = (0.0f64, 1e6f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if cdf(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two-sided 95 % points of Student's t, as printed in statistical tables
    /// (e.g. GUM table G.2 gives the 95 % column to two decimals; these are the
    /// three-decimal values of the usual t tables, t_0.975(ν)).
    #[test]
    fn the_coverage_factor_for_95_percent_matches_the_published_t_table() {
        let table = [
            (1.0, 12.706),
            (2.0, 4.303),
            (3.0, 3.182),
            (4.0, 2.776),
            (5.0, 2.571),
            (10.0, 2.228),
            (20.0, 2.086),
            (30.0, 2.042),
            (100.0, 1.984),
        ];
        for (nu, t) in table {
            let k = coverage_factor(0.95, Some(nu));
            assert!((k - t).abs() < 5e-4, "ν = {nu}: {k} vs table {t}");
        }
        assert!((coverage_factor(0.95, None) - 1.960).abs() < 5e-4);
    }

    #[test]
    fn the_gum_table_g2_column_for_95_45_percent_gives_k_2_at_infinite_dof() {
        // GUM table G.2, p = 95.45 %: ν = 10 → 2.28, ν = 50 → 2.05, ν = ∞ → 2.00.
        for (nu, t) in [(Some(10.0), 2.28), (Some(50.0), 2.05), (None, 2.00)] {
            let k = coverage_factor(0.9545, nu);
            assert!((k - t).abs() < 5e-3, "ν = {nu:?}: {k} vs {t}");
        }
    }

    #[test]
    fn a_fractional_dof_is_truncated_as_gum_g41_says() {
        assert_eq!(
            coverage_factor(0.95, Some(10.9)),
            coverage_factor(0.95, Some(10.0))
        );
        assert_eq!(
            coverage_factor(0.95, Some(0.3)),
            coverage_factor(0.95, Some(1.0))
        );
    }

    #[test]
    fn a_probability_outside_zero_to_one_gives_nan() {
        assert!(coverage_factor(1.0, None).is_nan());
        assert!(coverage_factor(0.0, Some(3.0)).is_nan());
    }
}
