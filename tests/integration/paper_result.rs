//! The paper's result (section 4.6) on simulated sessions: `fogcal fit --spread auto
//! --goal auto` reduces the verification max, min and RMS errors by at least the
//! paper's 97.0 %, 97.1 % and 96.5 %, on the bundled sample session and on a second,
//! different simulated gyro; the error-target network is compared with the
//! rate-target one; and what the paper's own settings (spread 0.96, goal 5e-6) give
//! with raw and with scaled inputs is recorded.

use crate::common;

use fogcal::calib::NominalFitParams;
use fogcal::calib::SplitStrategy;
use fogcal::import::{ImportSettings, LogSource};
use fogcal::model_file::Target;
use fogcal::points::table::read_points_file;
use fogcal::points::{CalibrationPoint, ExtractInput, PlateauParams, extract_points};
use fogcal::progress::CancelToken;
use fogcal::rbf::InputMode;
use fogcal::report::{
    Method, ModelSettings, NominalSource, Report, Setting, Sources, fit_and_report,
};
use fogcal::sim::{ExperimentPlan, GyroModel, simulate, write_thermostat_log, write_turntable_log};

/// The paper's verification reductions, % (max, min, RMS).
const PAPER: [f64; 3] = [97.0, 97.1, 96.5];

/// Points of both runs of a session simulated in memory with `gyro`.
fn simulated_points(gyro: &GyroModel, seed: u64) -> [Vec<CalibrationPoint>; 2] {
    let session = simulate(gyro, &ExperimentPlan::paper(), seed).unwrap();
    session.runs().map(|run| {
        let mut turntable = Vec::new();
        write_turntable_log(&mut turntable, run.turntable_rows()).unwrap();
        let mut thermostat = Vec::new();
        write_thermostat_log(&mut thermostat, run.thermostat_rows()).unwrap();
        let (turntable, thermostat) = (
            LogSource::bytes("turntable.csv", turntable),
            LogSource::bytes("thermostat.csv", thermostat),
        );
        extract_points(
            &ExtractInput {
                turntable: &turntable,
                thermostat: Some(&thermostat),
                settings: &ImportSettings::default(),
            },
            PlateauParams::default(),
            &mut |_| {},
            &CancelToken::new(),
        )
        .unwrap()
        .points
    })
}

fn fit(m: &[CalibrationPoint], v: &[CalibrationPoint], spec: &ModelSettings) -> Report {
    let sources = Sources {
        input_files: Vec::new(),
        split: Some(SplitStrategy::SeparateRuns),
        temperature: None,
    };
    let nominal = NominalFitParams::new().fit(m).unwrap().nominal;
    let spec = ModelSettings {
        compare: true,
        ..*spec
    };
    fit_and_report(
        &spec,
        nominal,
        NominalSource::Fitted,
        m,
        v,
        &sources,
        &mut |_| {},
        &CancelToken::new(),
    )
    .unwrap()
    .report
}

/// The paper's method: spread 0.96, goal 5e-6, MATLAB's exact newrb (no ridge).
fn paper_settings(inputs: InputMode) -> ModelSettings {
    ModelSettings {
        regularization: Setting::Given(0.0),
        spread: Setting::Given(0.96),
        goal: Setting::Given(5e-6),
        inputs,
        ..ModelSettings::default()
    }
}

fn auto() -> ModelSettings {
    ModelSettings {
        spread: Setting::Auto,
        goal: Setting::Auto,
        ..ModelSettings::default()
    }
}

fn reductions(r: &Report, method: Method) -> [f64; 3] {
    let c = r.comparison.iter().find(|c| c.method == method).unwrap();
    [
        c.reduction_pct.max_pct,
        c.reduction_pct.min_pct,
        c.reduction_pct.rms_pct,
    ]
}

fn meets_paper(red: [f64; 3]) -> bool {
    red.iter().zip(PAPER).all(|(r, p)| *r >= p)
}

fn print(label: &str, r: &Report) {
    for c in &r.comparison {
        let v = &c.verification_after;
        println!(
            "{label}: {:<18} spread {:?} goal {:?} neurons {:?} degree {:?}: verification max {:.4} min {:.4} RMS {:.4} deg/s, reduction {:.2} / {:.2} / {:.2} %",
            c.method.label(),
            c.spread,
            c.goal,
            c.neurons,
            c.degree,
            v.max_dps,
            v.min_dps,
            v.rms_dps,
            c.reduction_pct.max_pct,
            c.reduction_pct.min_pct,
            c.reduction_pct.rms_pct,
        );
    }
}

#[test]
fn fit_with_auto_settings_meets_the_papers_reductions_on_the_sample_session() {
    let dir = tempfile::tempdir().unwrap();
    let (m, v) = (
        common::sample_points_file(dir.path(), "modelling"),
        common::sample_points_file(dir.path(), "verification"),
    );
    let report = dir.path().join("report.json");
    common::training_command("fit", &m, &v)
        .args(["--spread", "auto", "--goal", "auto", "--compare", "--out"])
        .arg(dir.path().join("model.json"))
        .arg("--report")
        .arg(&report)
        .assert()
        .success();
    let r: Report = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    print("sample session, auto", &r);
    let p = &r.reduction_pct;
    assert!(meets_paper([p.max_pct, p.min_pct, p.rms_pct]), "{p:?}");
    assert_eq!(
        (r.model.spread_source.as_str(), r.model.goal_source.as_str()),
        ("auto", "auto")
    );
    // The chosen setting is the cross-validation minimum of the error-target search.
    let tuning = r.tuning.iter().find(|t| t.target == Target::Error).unwrap();
    assert_eq!(r.model.spread, tuning.result.best_cell().spread);
    // The rate-target network, tuned the same way, meets them too: on this gyro the
    // smooth networks the search prefers represent ω's linear part as well as Δω.
    assert!(meets_paper(reductions(&r, Method::RbfRate)));

    // The paper's settings, as they stand: with scaled inputs they still meet the
    // paper's reductions here; with raw inputs (spread in mixed V/°C units, as MATLAB
    // would see them) the network interpolates the modelling points but generalises
    // poorly across the verification run's slightly different temperatures.
    let (mp, vp) = (read_points_file(&m).unwrap(), read_points_file(&v).unwrap());
    let scaled = fit(&mp, &vp, &paper_settings(InputMode::Scaled));
    let raw = fit(&mp, &vp, &paper_settings(InputMode::Raw));
    print("sample session, spread 0.96 goal 5e-6 scaled", &scaled);
    print("sample session, spread 0.96 goal 5e-6 raw", &raw);
    assert!(meets_paper(reductions(&scaled, Method::RbfError)));
    assert!(
        raw.model.train_mse < 5e-6,
        "raw inputs fit the modelling set to the goal"
    );
    assert!(raw.verification.after.rms_dps > 5.0 * scaled.verification.after.rms_dps);
    // Where the network cannot absorb the linear part of ω (raw inputs), learning the
    // error Δω rather than ω is what keeps the compensation useful: section 3.1's point.
    let rms = |r: &Report, m: Method| {
        r.comparison
            .iter()
            .find(|c| c.method == m)
            .unwrap()
            .verification_after
            .rms_dps
    };
    assert!(rms(&raw, Method::RbfError) < rms(&raw, Method::RbfRate) / 2.0);
}

#[test]
fn auto_settings_meet_the_papers_reductions_on_a_different_gyro_too() {
    let [m, v] = simulated_points(&GyroModel::alternate(), 2015);
    let r = fit(&m, &v, &auto());
    print("alternate gyro, auto", &r);
    let p = &r.reduction_pct;
    assert!(meets_paper([p.max_pct, p.min_pct, p.rms_pct]), "{p:?}");
    assert!(meets_paper(reductions(&r, Method::RbfRate)));
    let scaled = fit(&m, &v, &paper_settings(InputMode::Scaled));
    let raw = fit(&m, &v, &paper_settings(InputMode::Raw));
    print("alternate gyro, spread 0.96 goal 5e-6 scaled", &scaled);
    print("alternate gyro, spread 0.96 goal 5e-6 raw", &raw);
    // Settings chosen for the data beat the paper's fixed ones on this gyro.
    assert!(r.verification.after.rms_dps < scaled.verification.after.rms_dps);
    assert!(scaled.verification.after.rms_dps < raw.verification.after.rms_dps);
}
