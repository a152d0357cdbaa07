use super::*;
use crate::calib::temperature::tests::pt;
use approx::assert_relative_eq;

#[test]
fn computes_omega_c_and_delta_omega_on_hand_worked_numbers() {
    // K0 = 0.004 V/(deg/s), u0 = 0.01 V; u = 1.19 V → ω_c = 1.18/0.004 = 295 deg/s.
    let nominal = Nominal::new(0.004, 0.01).unwrap();
    assert_relative_eq!(nominal.omega_c_dps(1.19), 295.0, max_relative = 1e-12);
    // A true rate of 300 deg/s read as 295 deg/s leaves Δω = +5 deg/s.
    assert_relative_eq!(
        nominal.delta_omega_dps(&pt(20.0, 300.0, 1.19)),
        5.0,
        max_relative = 1e-9
    );
    // u = u0 reads zero rate.
    assert_eq!(nominal.omega_c_dps(0.01), 0.0);
}

#[test]
fn rejects_a_zero_or_non_finite_given_calibration() {
    assert_eq!(
        Nominal::new(0.0, 0.0),
        Err(NominalError::ZeroScaleFactor { k0_v_per_dps: 0.0 })
    );
    assert!(matches!(
        Nominal::new(f64::NAN, 0.0),
        Err(NominalError::NonFinite {
            field: "k0_v_per_dps",
            ..
        })
    ));
    assert!(matches!(
        Nominal::new(0.004, f64::INFINITY),
        Err(NominalError::NonFinite { field: "u0_v", .. })
    ));
}

/// Points on an exact line u = u0 + K0·ω at 20 °C for |ω| ≤ 10, and points that
/// must be ignored: a wrong line at 30 °C, and off-line points at |ω| > 10.
fn session(k0: f64, u0: f64) -> Vec<CalibrationPoint> {
    let mut points = Vec::new();
    for (i, w) in [-10.0, -5.0, 0.0, 1.0, 8.0, 10.0].into_iter().enumerate() {
        let t = 20.0 + 0.1 * i as f64;
        points.push(pt(t, w + 0.003, u0 + k0 * (w + 0.003)));
        points.push(pt(30.0, w, 5.0 + 3.0 * w));
    }
    for w in [-300.0, -60.0, 60.0, 300.0] {
        points.push(pt(19.9, w, 1.0 + 2.0 * u0 + 0.1 * w));
    }
    points
}

#[test]
fn fit_recovers_k0_u0_from_linear_points_at_20_c_only() {
    let (k0, u0) = (0.004_123, -0.0215);
    let points = session(k0, u0);
    let fit = NominalFitParams::new().fit(&points).unwrap();
    assert_relative_eq!(fit.nominal.k0_v_per_dps, k0, max_relative = 1e-12);
    assert_relative_eq!(fit.nominal.u0_v, u0, epsilon = 1e-14);
    assert!(fit.residual_rms_v < 1e-14, "{}", fit.residual_rms_v);
    assert_eq!(fit.used.len(), 6);
    assert!(
        fit.used
            .iter()
            .all(|&i| (points[i].temperature_c - 20.0).abs() < 1.0)
    );
    // The 20 °C group holds 20.0, 20.1, …, 20.5 and the four 19.9 °C points.
    let group_mean = (20.0 + 20.1 + 20.2 + 20.3 + 20.4 + 20.5 + 4.0 * 19.9) / 10.0;
    assert_relative_eq!(fit.temp_c, group_mean, epsilon = 1e-12);
}

#[test]
fn fit_selects_by_command_rate_and_allows_slack_at_the_boundary() {
    let (k0, u0) = (0.005, 0.002);
    let mut points: Vec<_> = [-10.04, 0.0, 10.04]
        .into_iter()
        .map(|w| pt(20.0, w, u0 + k0 * w))
        .collect();
    // Measured 10.6 deg/s, beyond the 0.5 slack: kept only because its command is 10.
    let mut far = pt(20.0, 10.6, u0 + k0 * 10.6);
    far.command_dps = Some(10.0);
    points.push(far);
    // Measured 9.9 deg/s but commanded 60 (a ramp the plateau finder kept): ignored.
    let mut ramp = pt(20.0, 9.9, 1.0);
    ramp.command_dps = Some(60.0);
    points.push(ramp);
    let fit = NominalFitParams::new().fit(&points).unwrap();
    assert_eq!(fit.used, vec![0, 1, 2, 3]);
    assert_relative_eq!(fit.nominal.k0_v_per_dps, k0, max_relative = 1e-12);
}

#[test]
fn fit_needs_two_distinct_rates() {
    let points = vec![
        pt(20.0, 0.0, 0.01),
        pt(20.1, 0.2, 0.011),
        pt(40.0, 10.0, 0.05),
    ];
    let err = NominalFitParams::new().fit(&points).unwrap_err();
    assert!(
        matches!(
            err,
            NominalError::TooFewRates {
                used: 2,
                distinct: 1,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("--k0"), "{err}");
    assert_eq!(
        NominalFitParams::new().fit(&[]),
        Err(NominalError::NoPoints)
    );
}

#[test]
fn fit_rejects_a_flat_output_as_a_zero_scale_factor() {
    let points = vec![pt(20.0, -10.0, 0.01), pt(20.0, 10.0, 0.01)];
    let err = NominalFitParams::new().fit(&points).unwrap_err();
    assert!(matches!(err, NominalError::ZeroScaleFactor { .. }), "{err}");
}

#[test]
fn check_rejects_out_of_range_settings() {
    let err = NominalFitParams::new()
        .max_rate_dps(0.0)
        .check()
        .unwrap_err();
    assert!(err.to_string().contains("max_rate_dps"), "{err}");
    let err = NominalFitParams::new()
        .group_tol_c(-1.0)
        .check()
        .unwrap_err();
    assert!(err.to_string().contains("group_tol_c"), "{err}");
    let err = NominalFitParams::new()
        .reference_temp_c(f64::NAN)
        .check()
        .unwrap_err();
    assert!(err.to_string().contains("reference_temp_c"), "{err}");
}
