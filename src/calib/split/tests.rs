use super::*;
use crate::calib::temperature::tests::pt;

fn points(n: usize) -> Vec<CalibrationPoint> {
    (0..n)
        .map(|i| pt(-30.0 + 10.0 * (i % 9) as f64, i as f64, 0.0))
        .collect()
}

#[test]
fn every_kth_sends_one_point_in_k_to_verification() {
    let mut p = points(10);
    let s = apply(&SplitStrategy::EveryKth { k: 3, offset: 1 }, &mut p).unwrap();
    assert_eq!(s.verification, vec![1, 4, 7]);
    assert_eq!(s.modelling, vec![0, 2, 3, 5, 6, 8, 9]);
    assert_eq!(p[4].set, Some(SetRole::Verification));
    assert_eq!(p[5].set, Some(SetRole::Modelling));
}

#[test]
fn hold_out_temperatures_verifies_on_the_listed_temperatures_only() {
    let mut p = points(18);
    p[3].temperature_c = 0.4; // still 0 °C within 0.5
    let strategy = SplitStrategy::HoldOutTemperatures {
        temps_c: vec![0.0, 40.0],
        tol_c: 0.5,
    };
    let s = apply(&strategy, &mut p).unwrap();
    assert_eq!(s.verification, vec![3, 7, 12, 16]);
    assert_eq!(s.modelling.len(), 14);
    let err = apply(
        &SplitStrategy::HoldOutTemperatures {
            temps_c: vec![25.0],
            tol_c: 2.0,
        },
        &mut p,
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("no point within 2 °C of 25 °C"),
        "{err}"
    );
}

#[test]
fn random_split_is_deterministic_and_draws_the_rounded_fraction() {
    let strategy = SplitStrategy::Random {
        fraction: 0.25,
        seed: 42,
    };
    let (mut a, mut b) = (points(135), points(135));
    let sa = apply(&strategy, &mut a).unwrap();
    let sb = apply(&strategy, &mut b).unwrap();
    assert_eq!(sa, sb);
    assert_eq!(a, b);
    assert_eq!(sa.verification.len(), 34); // round(0.25 · 135) = round(33.75) = 34
    assert_eq!(sa.modelling.len() + sa.verification.len(), 135);
    let other = apply(
        &SplitStrategy::Random {
            fraction: 0.25,
            seed: 43,
        },
        &mut points(135),
    )
    .unwrap();
    assert_ne!(other.verification, sa.verification);
}

#[test]
fn separate_runs_keeps_the_sets_of_the_two_files() {
    let mut p = join_runs(points(4), points(3));
    let s = apply(&SplitStrategy::SeparateRuns, &mut p).unwrap();
    assert_eq!(s.modelling, vec![0, 1, 2, 3]);
    assert_eq!(s.verification, vec![4, 5, 6]);
    let mut q = points(2);
    q[0].set = Some(SetRole::Modelling);
    let err = apply(&SplitStrategy::SeparateRuns, &mut q).unwrap_err();
    assert_eq!(err, SplitError::Unassigned { index: 1, row: 2 });
}

#[test]
fn an_empty_set_is_an_error_naming_the_strategy_and_counts_and_changes_nothing() {
    let mut p = points(3);
    let err = apply(
        &SplitStrategy::Random {
            fraction: 0.1,
            seed: 1,
        },
        &mut p,
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "split 'random fraction 0.1 with seed 1' leaves the verification set empty \
         (3 modelling, 0 verification points of 3)"
    );
    assert!(p.iter().all(|q| q.set.is_none()));
    let mut p = join_runs(Vec::new(), points(2));
    let err = apply(&SplitStrategy::SeparateRuns, &mut p).unwrap_err();
    assert!(
        matches!(
            err,
            SplitError::EmptySet {
                empty: "modelling",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn rejects_out_of_range_parameters() {
    let mut p = points(5);
    for s in [
        SplitStrategy::EveryKth { k: 1, offset: 0 },
        SplitStrategy::EveryKth { k: 3, offset: 3 },
        SplitStrategy::Random {
            fraction: 1.0,
            seed: 0,
        },
        SplitStrategy::HoldOutTemperatures {
            temps_c: vec![],
            tol_c: 1.0,
        },
    ] {
        let err = apply(&s, &mut p).unwrap_err();
        assert!(matches!(err, SplitError::BadParam { .. }), "{s}: {err}");
    }
}

#[test]
fn strategy_serialises_with_a_kind_tag() {
    let s = SplitStrategy::EveryKth { k: 4, offset: 1 };
    let json = serde_json::to_value(&s).unwrap();
    assert_eq!(
        json,
        serde_json::json!({"kind": "every_kth", "k": 4, "offset": 1})
    );
    assert_eq!(serde_json::from_value::<SplitStrategy>(json).unwrap(), s);
}

#[test]
fn uniform_below_covers_its_range_evenly() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut counts = [0u32; 5];
    for _ in 0..50_000 {
        counts[uniform_below(&mut rng, 5) as usize] += 1;
    }
    // Expected 10,000 each; binomial std ≈ 89, so ±500 is more than 5 sigma.
    assert!(
        counts.iter().all(|&c| (9_500..=10_500).contains(&c)),
        "{counts:?}"
    );
}
