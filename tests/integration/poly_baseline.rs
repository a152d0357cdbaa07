//! The polynomial baseline on the bundled sample session: Δω = p(u, T) fitted on the
//! modelling run, tested on the separately acquired verification run (paper
//! section 4.6's comparison, with the classical model).

use crate::common;

use std::fs;
use std::path::Path;

use fogcal::calib::{ErrorStats, Nominal, Reduction};
use fogcal::points::CalibrationPoint;
use fogcal::points::table::read_points_file;
use fogcal::poly::{PolyParams, choose_degree};
use fogcal::sim::SessionTruth;

use common::SAMPLE;

fn sample_points(dir: &Path, run: &str) -> Vec<CalibrationPoint> {
    read_points_file(&common::sample_points_file(dir, run)).unwrap()
}

#[test]
fn a_cross_validated_polynomial_compensates_most_of_the_verification_error() {
    let dir = tempfile::tempdir().unwrap();
    let modelling = sample_points(dir.path(), "modelling");
    let verification = sample_points(dir.path(), "verification");
    let truth =
        SessionTruth::from_json(&fs::read_to_string(Path::new(SAMPLE).join("truth.json")).unwrap())
            .unwrap();
    let nominal = Nominal::new(truth.factory.k0_v_per_dps, truth.factory.u0_v).unwrap();
    let inputs = |p: &[CalibrationPoint]| -> Vec<[f64; 2]> {
        p.iter().map(|q| [q.voltage_v, q.temperature_c]).collect()
    };
    let x = inputs(&modelling);
    let y = nominal.delta_omegas_dps(&modelling);
    let choice = choose_degree(&x, &y, 8, 5).unwrap();
    let model = PolyParams::new(choice.degree).fit(&x, &y).unwrap();
    let before = ErrorStats::of_delta_omega(&nominal, &verification).unwrap();
    // After compensation: ω − (ω_c + Δω̂) = Δω − Δω̂.
    let residual: Vec<f64> = verification
        .iter()
        .map(|p| nominal.delta_omega_dps(p) - model.predict(p.voltage_v, p.temperature_c))
        .collect();
    let after = ErrorStats::from_errors_dps(&residual).unwrap();
    let r = Reduction::between(&before, &after).unwrap();
    // The simulator's Δω is smooth in (u, T), so the classical baseline already
    // meets the paper's RBF reductions (97.0 %, 97.1 %, 96.5 %, section 4.6).
    assert!(
        r.max_pct >= 97.0,
        "{r:?} after {after:?}, degree {}",
        choice.degree
    );
    assert!(
        r.min_pct >= 97.1,
        "{r:?} after {after:?}, degree {}",
        choice.degree
    );
    assert!(
        r.rms_pct >= 96.5,
        "{r:?} after {after:?}, degree {}",
        choice.degree
    );
    // The degree chosen minimises the cross-validated error among those computed.
    let chosen = choice.cv_rms[choice.degree].unwrap();
    assert!(
        choice
            .cv_rms
            .iter()
            .flatten()
            .all(|&e| chosen <= e * (1.0 + 1e-6))
    );
    // Cross-validation and verification agree on the size of the remaining error
    // (both are errors on points the model was not fitted to).
    assert!(
        after.rms_dps < 5.0 * chosen && chosen < 5.0 * after.rms_dps,
        "{chosen} vs {after:?}"
    );
}
