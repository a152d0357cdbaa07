use super::*;
use approx::assert_abs_diff_eq;
use proptest::prelude::*;

/// A grid of (u, T) inputs over the paper's ranges: u in ±1.3 V, T in −30…50 °C.
fn grid(nu: usize, nt: usize) -> Vec<[f64; 2]> {
    let mut x = Vec::new();
    for a in 0..nu {
        for b in 0..nt {
            let u = -1.3 + 2.6 * a as f64 / (nu - 1) as f64;
            let t = -30.0 + 80.0 * b as f64 / (nt - 1) as f64;
            x.push([u, t]);
        }
    }
    x
}

/// Σ c_k·uⁱ·Tʲ over the monomials of total degree ≤ d, in `basis::terms` order, and
/// the same sum of absolute values.
fn monomial(c: &[f64], d: usize, u: f64, t: f64) -> (f64, f64) {
    basis::terms(d)
        .iter()
        .zip(c)
        .map(|(&(i, j), c)| c * u.powi(i as i32) * t.powi(j as i32))
        .fold((0.0, 0.0), |(s, a), v| (s + v, a + v.abs()))
}

proptest! {
    #[test]
    fn recovers_a_known_polynomial_exactly_from_noise_free_samples(
        d in 0usize..=4,
        c in proptest::collection::vec(-1.0f64..1.0, 15),
        probe in proptest::collection::vec((-1.3f64..1.3, -30.0f64..50.0), 5),
    ) {
        let c = &c[..term_count(d)];
        let x = grid(8, 9);
        let y: Vec<f64> = x.iter().map(|p| monomial(c, d, p[0], p[1]).0).collect();
        let model = PolyParams::new(d).fit(&x, &y).unwrap();
        prop_assert_eq!(model.rank(), term_count(d));
        // The tolerance is relative to the size of the terms over the domain: an
        // exact zero at a probe can be the difference of terms of order 10⁶.
        let scale = x.iter().map(|p| monomial(c, d, p[0], p[1]).1).fold(0.0, f64::max);
        for (u, t) in probe {
            let exact = monomial(c, d, u, t).0;
            let got = model.predict(u, t);
            prop_assert!((got - exact).abs() <= 1e-9 * (1.0 + scale), "{got} vs {exact}");
        }
    }
}

#[test]
fn a_single_temperature_gives_a_model_that_ignores_temperature() {
    let x: Vec<[f64; 2]> = (0..7).map(|k| [-1.2 + 0.4 * k as f64, 20.0]).collect();
    let y: Vec<f64> = x.iter().map(|p| 3.0 * p[0] * p[0] - p[0] + 0.5).collect();
    let model = PolyParams::new(2).fit(&x, &y).unwrap();
    assert_eq!(model.rank(), 3);
    for t in [-30.0, 20.0, 50.0] {
        assert_abs_diff_eq!(
            model.predict(0.3, t),
            3.0 * 0.09 - 0.3 + 0.5,
            epsilon = 1e-12
        );
    }
    assert!(!model.in_range(0.3, 21.0));
}

#[test]
fn rejects_bad_degree_lengths_non_finite_values_and_too_few_samples() {
    let x = grid(3, 3);
    let y = vec![0.0; 9];
    assert_eq!(
        PolyParams::new(MAX_DEGREE + 1).check().unwrap_err(),
        PolyError::BadDegree {
            degree: MAX_DEGREE + 1
        }
    );
    assert!(matches!(
        PolyParams::new(1).fit(&x, &y[..8]),
        Err(PolyError::LengthMismatch {
            inputs: 9,
            targets: 8
        })
    ));
    let mut bad = x.clone();
    bad[4][1] = f64::NAN;
    let err = PolyParams::new(1).fit(&bad, &y).unwrap_err();
    assert!(
        err.to_string().starts_with("sample #4: temp_c = NaN"),
        "{err}"
    );
    let err = PolyParams::new(3).fit(&x, &y).unwrap_err();
    assert_eq!(
        err,
        PolyError::TooFewSamples {
            degree: 3,
            terms: 10,
            samples: 9
        }
    );
}

#[test]
fn cross_validation_picks_the_true_degree_of_noise_free_data() {
    // A cubic in u with a linear temperature drift: degree 3 exactly.
    let x = grid(10, 9);
    let f = |u: f64, t: f64| 2.0 * u - 0.7 * u.powi(3) + 0.01 * t * u + 0.002 * t;
    let y: Vec<f64> = x.iter().map(|p| f(p[0], p[1])).collect();
    let choice = choose_degree(&x, &y, 6, 5).unwrap();
    assert_eq!(choice.degree, 3, "{:?}", choice.cv_rms);
    assert_eq!(choice.cv_rms.len(), 7);
    let cv2 = choice.cv_rms[2].unwrap();
    let cv3 = choice.cv_rms[3].unwrap();
    assert!(cv2 > 1e-3 && cv3 < 1e-9, "{cv2} {cv3}");
    assert!(matches!(
        choose_degree(&x, &y, 3, 1),
        Err(PolyError::BadFolds { .. })
    ));
}

#[test]
fn cross_validation_stops_at_degrees_the_folds_cannot_determine() {
    let x = grid(3, 3); // 9 samples, 3 folds → 6 per training fold: degree ≤ 1 (3 terms) and 2 (6 terms)
    let y: Vec<f64> = x.iter().map(|p| p[0] + p[1]).collect();
    let choice = choose_degree(&x, &y, 4, 3).unwrap();
    assert!(choice.cv_rms[2].is_some());
    assert_eq!(&choice.cv_rms[3..], &[None, None]);
}

#[test]
fn a_model_survives_a_json_round_trip_and_corrupt_files_are_rejected() {
    let x = grid(6, 5);
    let y: Vec<f64> = x.iter().map(|p| p[0].sin() + 0.01 * p[1]).collect();
    let model = PolyParams::new(3).fit(&x, &y).unwrap();
    let json = serde_json::to_string(&model).unwrap();
    let back: PolyModel = serde_json::from_str(&json).unwrap();
    assert_eq!(back, model);
    for p in &x {
        assert_eq!(
            back.predict(p[0], p[1]).to_bits(),
            model.predict(p[0], p[1]).to_bits()
        );
    }
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    v["coefficients"].as_array_mut().unwrap().pop();
    let err = serde_json::from_value::<PolyModel>(v).unwrap_err();
    assert!(
        err.to_string()
            .contains("9 coefficients for degree 3, expected 10"),
        "{err}"
    );
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    v["t_range_c"] = serde_json::json!([50.0, -30.0]);
    let err = serde_json::from_value::<PolyModel>(v).unwrap_err();
    assert!(err.to_string().contains("t_range_c"), "{err}");
}
