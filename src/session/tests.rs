//! The session's stages and their invalidation, on the bundled sample session.

use std::path::Path;
use std::sync::Arc;

use super::*;
use crate::calib::SplitStrategy;
use crate::progress::CancelToken;
use crate::report::{Setting, TrendSetting};

fn sample(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("sample_data")
        .join(name)
}

fn sample_inputs(run: RunKind) -> RunInputs {
    RunInputs {
        turntable: Some(sample(&format!("{}_turntable.csv", run.as_str()))),
        thermostat: Some(sample(&format!("{}_thermostat.csv", run.as_str()))),
        ..RunInputs::default()
    }
}

fn imported_session(settings: Settings) -> Session {
    let mut s = Session::new(settings);
    for run in RunKind::ALL {
        let r = import_run(run, &sample_inputs(run), &mut |_| {}, &CancelToken::new()).unwrap();
        s.set_run(run, Some(Arc::new(r)));
    }
    s.refresh();
    s
}

fn counts(s: &Session) -> [u64; 5] {
    Stage::ALL.map(|st| s.recomputations(st))
}

fn small_model() -> ModelSettings {
    ModelSettings {
        spread: Setting::Given(0.96),
        goal: Setting::Given(1e-3),
        // The network alone, so that a smaller goal needs more neurons.
        trend: TrendSetting::None,
        ..ModelSettings::default()
    }
}

#[test]
fn a_plateau_change_recomputes_points_and_everything_downstream_and_nothing_upstream() {
    let mut s = imported_session(Settings {
        model: small_model(),
        ..Settings::default()
    });
    s.compute(&mut |_| {}, &CancelToken::new()).unwrap();
    let before = counts(&s);
    let points_before = s.points(RunKind::Modelling).unwrap().points.clone();
    s.set_plateau(crate::points::PlateauOptions::new().settle_s(3.0));
    for st in [Stage::Points, Stage::Nominal, Stage::Split, Stage::Model] {
        assert!(s.is_stale(st), "{st:?} must be stale");
    }
    assert!(!s.is_stale(Stage::Import));
    s.compute(&mut |_| {}, &CancelToken::new()).unwrap();
    let after = counts(&s);
    assert_eq!(after[0], before[0], "the import is not redone");
    for i in 1..5 {
        assert_eq!(after[i], before[i] + 1, "stage {:?}", Stage::ALL[i]);
    }
    let points_after = &s.points(RunKind::Modelling).unwrap().points;
    assert_eq!(points_after.len(), points_before.len());
    assert!(
        points_after
            .iter()
            .zip(&points_before)
            .all(|(a, b)| a.t_start_s > b.t_start_s),
        "a longer settle time starts every plateau later"
    );
}

#[test]
fn a_model_change_retrains_only_the_model() {
    let mut s = imported_session(Settings {
        model: small_model(),
        ..Settings::default()
    });
    s.compute(&mut |_| {}, &CancelToken::new()).unwrap();
    let before = counts(&s);
    let neurons_before = s.outcome().unwrap().report.model.neurons;
    s.set_model(ModelSettings {
        goal: Setting::Given(1e-4),
        ..small_model()
    });
    assert!(s.is_stale(Stage::Model) && !s.is_stale(Stage::Split));
    s.compute(&mut |_| {}, &CancelToken::new()).unwrap();
    let after = counts(&s);
    assert_eq!(&after[..4], &before[..4]);
    assert_eq!(after[4], before[4] + 1);
    assert!(s.outcome().unwrap().report.model.neurons > neurons_before);
}

#[test]
fn a_split_change_redoes_the_split_and_the_model_but_keeps_points_and_nominal() {
    let mut s = imported_session(Settings {
        model: small_model(),
        ..Settings::default()
    });
    s.compute(&mut |_| {}, &CancelToken::new()).unwrap();
    let before = counts(&s);
    s.set_split(SplitSettings {
        strategy: SplitStrategy::EveryKth { k: 4, offset: 1 },
        pool_both_runs: false,
    });
    s.compute(&mut |_| {}, &CancelToken::new()).unwrap();
    let after = counts(&s);
    assert_eq!(&after[..3], &before[..3]);
    assert_eq!(after[3], before[3] + 1);
    assert_eq!(after[4], before[4] + 1);
    let sets = s.sets().unwrap();
    assert_eq!(
        sets.points.len(),
        s.points(RunKind::Modelling).unwrap().points.len()
    );
}

#[test]
fn a_model_trained_on_an_older_split_is_not_taken() {
    let mut s = imported_session(Settings {
        model: small_model(),
        ..Settings::default()
    });
    let job = s.model_job().unwrap();
    let outcome = job.run(&mut |_| {}, &CancelToken::new()).map(Arc::new);
    s.set_nominal(NominalSettings::DataSheet {
        k0_v_per_dps: 8.4e-3,
        u0_v: 0.0125,
    });
    s.refresh();
    assert!(!s.accept_model(&job, outcome));
    assert!(s.outcome().is_none());
}

#[test]
fn without_a_verification_run_the_paper_split_says_what_to_do() {
    let mut s = Session::new(Settings::default());
    let r = import_run(
        RunKind::Modelling,
        &sample_inputs(RunKind::Modelling),
        &mut |_| {},
        &CancelToken::new(),
    )
    .unwrap();
    s.set_run(RunKind::Modelling, Some(Arc::new(r)));
    s.refresh();
    let err = s.model_job().unwrap_err();
    assert!(err.contains("needs a verification run"), "{err}");
}

#[test]
fn the_sources_name_each_file_by_run_and_kind() {
    let s = imported_session(Settings::default());
    let roles: Vec<String> = s
        .sources()
        .input_files
        .into_iter()
        .map(|f| f.role)
        .collect();
    assert_eq!(
        roles,
        [
            "modelling",
            "modelling_thermostat",
            "verification",
            "verification_thermostat"
        ]
    );
}
