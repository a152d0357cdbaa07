use approx::assert_abs_diff_eq;

use super::*;

/// Eq. 1 with quadratic drifts, as the simulator's default gyro (kd = 4 V,
/// kg = 2.104e-3 rad per deg/s at 20 °C).
fn truth(t: f64) -> [f64; 3] {
    let dt = t - 20.0;
    [
        0.0125 + 0.12e-3 * dt + 1.5e-6 * dt * dt,
        4.0 * (1.0 + 150e-6 * dt + 1.2e-6 * dt * dt),
        2.104e-3 * (1.0 - 110e-6 * dt + 0.6e-6 * dt * dt),
    ]
}

/// Rates −300…300 deg/s at −40…60 °C, the reading exactly on the curve.
fn noise_free() -> (Vec<[f64; 2]>, Vec<f64>) {
    let mut x = Vec::new();
    let mut w = Vec::new();
    for t in [-40.0, -20.0, 0.0, 20.0, 40.0, 60.0] {
        let [u0, kd, kg] = truth(t);
        for k in -6..=6 {
            let rate = 50.0 * f64::from(k);
            x.push([u0 + kd * (kg * rate).sin(), t]);
            w.push(rate);
        }
    }
    (x, w)
}

#[test]
fn a_quadratic_physical_trend_recovers_noise_free_readings_of_eq_1() {
    let (x, w) = noise_free();
    let m = PhysicalModel::fit(2, &x, &w, None).unwrap();
    for (x, w) in x.iter().zip(&w) {
        assert_abs_diff_eq!(m.predict(x[0], x[1]), *w, epsilon = 1e-6);
    }
    // The parameters at 35 °C are the truth's (a quadratic in T is one in T').
    let [u0, kd, kg] = m.parameters_at(35.0);
    let [tu0, tkd, tkg] = truth(35.0);
    assert_abs_diff_eq!(u0, tu0, epsilon = 1e-9);
    assert_abs_diff_eq!(kd, tkd, epsilon = 1e-7);
    assert_abs_diff_eq!(kg, tkg, epsilon = 1e-11);
}

#[test]
fn for_the_error_target_the_trend_is_the_rate_less_the_nominal_rate() {
    let (x, w) = noise_free();
    let nominal = Nominal {
        k0_v_per_dps: 4.0 * 2.104e-3,
        u0_v: 0.0125,
    };
    let dw: Vec<f64> = x
        .iter()
        .zip(&w)
        .map(|(x, w)| w - nominal.omega_c_dps(x[0]))
        .collect();
    let m = PhysicalModel::fit(2, &x, &dw, Some(nominal)).unwrap();
    for (x, d) in x.iter().zip(&dw) {
        assert_abs_diff_eq!(m.predict(x[0], x[1]), *d, epsilon = 1e-6);
    }
}

#[test]
fn a_reading_beyond_the_curve_is_out_of_the_domain_and_predicts_a_finite_rate() {
    let (x, w) = noise_free();
    let m = PhysicalModel::fit(1, &x, &w, None).unwrap();
    let [u0, kd, kg] = m.parameters_at(20.0);
    assert!(m.in_domain(u0 + 0.5 * kd, 20.0));
    assert!(!m.in_domain(u0 + 1.01 * kd, 20.0));
    assert!(!m.in_domain(u0, 80.0));
    let end = m.predict(u0 + 1.5 * kd, 20.0);
    assert_abs_diff_eq!(end, std::f64::consts::FRAC_PI_2 / kg, epsilon = 1e-9);
    assert!(m.predict_f32((u0 + 1.5 * kd) as f32, 20.0).is_finite());
}

#[test]
fn single_precision_stays_within_the_float32_bound_on_the_modelling_range() {
    let (x, w) = noise_free();
    let m = PhysicalModel::fit(2, &x, &w, None).unwrap();
    for x in &x {
        let (u, t) = (f64::from(x[0] as f32), f64::from(x[1] as f32));
        let d = f64::from(m.predict_f32(u as f32, t as f32)) - m.predict(u, t);
        assert!(d.abs() < crate::rbf::F32_SAFE_DPS, "{d} at {u} V, {t} °C");
    }
}

#[test]
fn a_physical_trend_round_trips_through_json_with_its_kind() {
    let (x, w) = noise_free();
    let t = TrendSpec::Physical {
        degree: 2,
        nominal: None,
    }
    .fit(&x, &w)
    .unwrap();
    let json = serde_json::to_string(&t).unwrap();
    assert!(json.contains("\"kind\":\"physical\""));
    let back: Trend = serde_json::from_str(&json).unwrap();
    assert_eq!(back, t);
    assert_eq!(
        back.predict(0.3, 12.0).to_bits(),
        t.predict(0.3, 12.0).to_bits()
    );
}

#[test]
fn a_polynomial_trend_is_written_and_read_as_before_without_a_kind() {
    let (x, w) = noise_free();
    let p = PolyParams::new(3).fit(&x, &w).unwrap();
    let old = serde_json::to_string(&p).unwrap();
    let t: Trend = serde_json::from_str(&old).unwrap();
    assert_eq!(t, Trend::Polynomial(p.clone()));
    assert_eq!(serde_json::to_string(&t).unwrap(), old);
    assert_eq!(
        t.predict(0.3, 12.0).to_bits(),
        p.predict(0.3, 12.0).to_bits()
    );
}

#[test]
fn an_unknown_trend_kind_is_refused_by_name() {
    let e = serde_json::from_str::<Trend>(r#"{"kind": "spline"}"#).unwrap_err();
    assert!(e.to_string().contains("\"spline\""), "{e}");
}
