use super::*;

#[test]
fn welch_satterthwaite_matches_a_hand_worked_two_component_case() {
    // u1 = 0.3 (ν = 4), u2 = 0.4 (ν = ∞): u_c = 0.5, ν_eff = 0.5⁴ / (0.3⁴/4) = 30.86.
    let nu = welch_satterthwaite(0.5, [(0.3, Some(4.0)), (0.4, None)]).unwrap();
    assert!((nu - 0.0625 / (0.0081 / 4.0)).abs() < 1e-9, "{nu}");
    assert!((nu - 30.864_197).abs() < 1e-5);
}

#[test]
fn welch_satterthwaite_is_infinite_when_every_dof_is() {
    assert_eq!(welch_satterthwaite(1.0, [(1.0, None), (0.5, None)]), None);
    assert_eq!(
        welch_satterthwaite(1.0, [(0.0, Some(3.0)), (1.0, None)]),
        None
    );
}

#[test]
fn a_single_type_a_component_keeps_its_own_dof() {
    let nu = welch_satterthwaite(0.2, [(0.2, Some(7.0))]).unwrap();
    assert!((nu - 7.0).abs() < 1e-12);
}

#[test]
fn settings_refuse_a_negative_limit_a_bad_probability_and_unsorted_bands() {
    let bad = UncertaintySettings {
        temperature_c: Some(-0.1),
        ..UncertaintySettings::default()
    };
    assert_eq!(bad.check().unwrap_err().field, "temperature_c");
    let bad = UncertaintySettings {
        coverage_probability: 1.0,
        ..UncertaintySettings::default()
    };
    assert_eq!(bad.check().unwrap_err().field, "coverage_probability");
    let bad = UncertaintySettings {
        rate_bands_dps: vec![150.0, 30.0],
        ..UncertaintySettings::default()
    };
    assert_eq!(bad.check().unwrap_err().field, "rate_bands_dps");
    assert!(UncertaintySettings::default().check().is_ok());
}

#[test]
fn rates_fall_into_the_bands_their_edges_name() {
    let s = UncertaintySettings::default();
    assert_eq!(s.band_of(0.0), 0);
    assert_eq!(s.band_of(-29.9), 0);
    assert_eq!(s.band_of(30.0), 1);
    assert_eq!(s.band_of(-149.0), 1);
    assert_eq!(s.band_of(280.0), 2);
    assert_eq!(s.band_label(0), "|ω| < 30 deg/s");
    assert_eq!(s.band_label(2), "|ω| ≥ 150 deg/s");
}
