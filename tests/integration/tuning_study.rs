//! How well cross-validation choices predict a separate verification run, on the
//! simulated sessions (a measurement, not a check: run with `--ignored`, it prints).
//!
//! `FOGCAL_STUDY_DIR` holds one directory per gyro with `modelling_points.csv`,
//! `verification_points.csv` and `truth.json` (from `fogcal simulate` and
//! `fogcal points`).

use std::path::Path;

use fogcal::calib::NominalFitParams;
use fogcal::points::table::read_points_file;
use fogcal::progress::CancelToken;
use fogcal::rbf::tune::{FoldGrouping, Samples, TuneParams, tune};
use fogcal::rbf::{Input, RbfParams};
use fogcal::sim::SessionTruth;

#[test]
#[ignore = "a measurement on simulated sessions; prints its table"]
fn cross_validation_groupings_against_the_verification_run() {
    let Ok(root) = std::env::var("FOGCAL_STUDY_DIR") else {
        return;
    };
    for gyro in ["default", "alt", "rough"] {
        let dir = Path::new(&root).join(gyro);
        let m = read_points_file(&dir.join("modelling_points.csv")).unwrap();
        let v = read_points_file(&dir.join("verification_points.csv")).unwrap();
        let truth =
            SessionTruth::from_json(&std::fs::read_to_string(dir.join("truth.json")).unwrap())
                .unwrap();
        let floor = truth.run("verification").unwrap().oracle_rms_dps.unwrap();
        let nominal = NominalFitParams::new().fit(&m).unwrap().nominal;
        let xy = |pts: &[fogcal::points::CalibrationPoint]| -> (Vec<Input>, Vec<f64>) {
            (
                pts.iter()
                    .map(|p| Input::new(p.voltage_v, p.temperature_c))
                    .collect(),
                pts.iter()
                    .map(|p| p.rate_dps - nominal.omega_c_dps(p.voltage_v))
                    .collect(),
            )
        };
        let (xm, tm) = xy(&m);
        let (xv, tv) = xy(&v);
        for grouping in [
            FoldGrouping::Interleaved,
            FoldGrouping::Temperature,
            FoldGrouping::Rate,
        ] {
            for score_extrapolation in [false, true] {
                let params = TuneParams {
                    grouping,
                    score_extrapolation,
                    ..TuneParams::default()
                };
                let Ok(r) = tune(
                    &params,
                    Samples {
                        inputs: &xm,
                        targets: &tm,
                    },
                    Some(Samples {
                        inputs: &xv,
                        targets: &tv,
                    }),
                    &mut |_| {},
                    &CancelToken::new(),
                ) else {
                    println!("{gyro} {grouping:?} extrapolation {score_extrapolation}: no folds");
                    continue;
                };
                let chosen = r.best_cell();
                let min = r.cells[r.min_cv];
                let best_v = r
                    .cells
                    .iter()
                    .filter_map(|c| c.verification_rms)
                    .fold(f64::INFINITY, f64::min);
                // Spearman rank correlation of CV and verification RMS over the cells.
                let rank = |f: &dyn Fn(&fogcal::rbf::tune::TuneCell) -> f64| {
                    let mut idx: Vec<usize> = (0..r.cells.len()).collect();
                    idx.sort_by(|&a, &b| f(&r.cells[a]).total_cmp(&f(&r.cells[b])));
                    let mut rk = vec![0.0; idx.len()];
                    for (k, &i) in idx.iter().enumerate() {
                        rk[i] = k as f64;
                    }
                    rk
                };
                let a = rank(&|c| c.cv_rms);
                let b = rank(&|c| c.verification_rms.unwrap_or(f64::NAN));
                let n = a.len() as f64;
                let d2: f64 = a.iter().zip(&b).map(|(x, y)| (x - y).powi(2)).sum();
                let rho = 1.0 - 6.0 * d2 / (n * (n * n - 1.0));
                let model = chosen
                    .params(RbfParams::new())
                    .check()
                    .unwrap()
                    .fit(&xm, &tm, |_| {}, &CancelToken::new())
                    .unwrap();
                let wmax = model.weights().iter().fold(0.0f64, |m, w| m.max(w.abs()));
                println!(
                    "{gyro:8} {:12} extrap {:5}: floor {floor:.4} | one-SE verif {:.4} ({} n, s {:.3}, λ {:.0e}, g {:.1e}, |w|max {wmax:.2e}, f32 safe {}) | min-CV verif {:.4} ({} n) | best verif in grid {best_v:.4} | rho {rho:.3} | widen {:?}",
                    grouping.as_str(),
                    score_extrapolation,
                    chosen.verification_rms.unwrap(),
                    chosen.neurons,
                    chosen.spread,
                    chosen.regularization,
                    chosen.goal,
                    r.f32_safe,
                    min.verification_rms.unwrap(),
                    min.neurons,
                    r.widening,
                );
            }
        }
    }
}
