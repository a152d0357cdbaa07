//! The training job run on a worker whenever the sets or the settings change: the RBF
//! model of the chosen target, the other target's model and the polynomial baseline
//! for the comparison table, and everything the Results step draws.

use std::sync::Arc;
use std::time::Instant;

use crate::app::session::settings::ModelSettings;
use crate::app::worker::Reporter;
use crate::calib::Nominal;
use crate::model_file::Target;
use crate::points::CalibrationPoint;
use crate::poly::{PolyModel, PolyParams, choose_degree};
use crate::progress::CancelToken;
use crate::rbf::{Input, RbfModel};

use super::points::{DeltaMap, ResultPoints};
use super::table::{ModelKind, ResultsTable};

/// Highest polynomial degree tried by cross-validation.
pub const POLY_MAX_DEGREE: usize = 8;
/// Folds of the polynomial degree choice.
pub const POLY_FOLDS: usize = 5;
/// Grid of the Δω map, cells in u and in T.
pub const MAP_CELLS: [usize; 2] = [80, 48];

/// What a training job needs.
#[derive(Clone, Debug)]
pub struct TrainInput {
    /// The split pool (every point has its set).
    pub pool: Vec<CalibrationPoint>,
    /// Indices of the modelling points in the pool.
    pub modelling: Vec<usize>,
    /// Indices of the verification points.
    pub verification: Vec<usize>,
    /// K0, u0.
    pub nominal: Nominal,
    /// RBF settings.
    pub settings: ModelSettings,
    /// The polynomial baseline when it is already fitted on these sets (it does not
    /// depend on the RBF settings).
    pub poly: Option<Arc<PolyModel>>,
}

/// A trained model and everything shown about it.
pub struct Trained {
    /// The settings it was trained with.
    pub settings: ModelSettings,
    /// The RBF network of the chosen target.
    pub model: RbfModel,
    /// The RBF network of the other target (for the comparison).
    pub other: RbfModel,
    /// The polynomial baseline on Δω, degree chosen by cross-validation.
    pub poly: Arc<PolyModel>,
    /// The K0, u0 it was trained with.
    pub nominal: Nominal,
    /// Before/after statistics.
    pub table: ResultsTable,
    /// The points with the chosen model's estimates.
    pub points: ResultPoints,
    /// Learned Δω over (u, T).
    pub map: DeltaMap,
    /// Wall time of the whole job, ms.
    pub elapsed_ms: f64,
    /// Which generation of the sets it was trained on (set by the workbench).
    pub sets_generation: u64,
    /// Wall time of its parts, ms: chosen model, other model, polynomial, table and map.
    pub parts_ms: [f64; 4],
}

impl Trained {
    /// The table column of the chosen model.
    pub fn primary(&self) -> ModelKind {
        match self.settings.target {
            Target::Error => ModelKind::RbfError,
            Target::Rate => ModelKind::RbfRate,
        }
    }

    /// The compensated rate ω̂ of a point by one of the models, deg/s.
    pub fn rate_est_dps(&self, kind: ModelKind, p: &CalibrationPoint) -> f64 {
        compensated(
            kind,
            &self.settings,
            &self.model,
            &self.other,
            &self.poly,
            self.nominal,
            p,
        )
    }
}

/// ω̂ of a point: ω_c + Δω̂ for error models, the network's output for the rate model.
fn compensated(
    kind: ModelKind,
    settings: &ModelSettings,
    model: &RbfModel,
    other: &RbfModel,
    poly: &PolyModel,
    nominal: Nominal,
    p: &CalibrationPoint,
) -> f64 {
    let omega_c = nominal.omega_c_dps(p.voltage_v);
    let (error_model, rate_model) = match settings.target {
        Target::Error => (model, other),
        Target::Rate => (other, model),
    };
    match kind {
        ModelKind::RbfError => omega_c + error_model.predict(p.voltage_v, p.temperature_c),
        ModelKind::RbfRate => rate_model.predict(p.voltage_v, p.temperature_c),
        ModelKind::Polynomial => omega_c + poly.predict(p.voltage_v, p.temperature_c),
    }
}

/// The polynomial baseline on Δω, its degree chosen by cross-validation.
fn fit_poly(m: &[&CalibrationPoint], delta: &[f64]) -> anyhow::Result<PolyModel> {
    let xy: Vec<[f64; 2]> = m.iter().map(|p| [p.voltage_v, p.temperature_c]).collect();
    let max_degree = POLY_MAX_DEGREE.min(m.len().saturating_sub(1));
    let degree = choose_degree(&xy, delta, max_degree, POLY_FOLDS.min(m.len()))?.degree;
    Ok(PolyParams::new(degree).fit(&xy, delta)?)
}

/// Train and evaluate; `reporter` gets neurons and MSE after every neuron of the
/// chosen target's network, and the MSE-against-neurons curve.
pub fn train(
    input: TrainInput,
    reporter: &Reporter,
    cancel: &CancelToken,
) -> anyhow::Result<Trained> {
    let started = Instant::now();
    let TrainInput {
        pool,
        modelling,
        verification,
        nominal,
        settings,
        poly,
    } = input;
    let m: Vec<&CalibrationPoint> = modelling.iter().map(|&i| &pool[i]).collect();
    let inputs: Vec<Input> = m
        .iter()
        .map(|p| Input::new(p.voltage_v, p.temperature_c))
        .collect();
    let delta: Vec<f64> = m.iter().map(|p| nominal.delta_omega_dps(p)).collect();
    let rate: Vec<f64> = m.iter().map(|p| p.rate_dps).collect();
    let (primary_t, other_t) = match settings.target {
        Target::Error => (&delta, &rate),
        Target::Rate => (&rate, &delta),
    };
    let params = settings.params().check()?;
    reporter.clear_series();
    let model = params.fit(
        &inputs,
        primary_t,
        |tp| {
            reporter.point([tp.neurons as f64, tp.mse]);
            reporter.report(
                Some(tp.progress()),
                Some(format!(
                    "training: {} neurons, MSE {:.3e} (deg/s)²",
                    tp.neurons, tp.mse
                )),
            );
        },
        cancel,
    )?;
    let t_primary = started.elapsed().as_secs_f64() * 1e3;
    reporter.message("training the comparison models");
    let other = params.fit(&inputs, other_t, |_| {}, cancel)?;
    let t_other = started.elapsed().as_secs_f64() * 1e3;
    let poly = match poly {
        Some(p) => p,
        None => Arc::new(fit_poly(&m, &delta)?),
    };
    let t_poly = started.elapsed().as_secs_f64() * 1e3;
    let est = |kind, p: &CalibrationPoint| {
        compensated(kind, &settings, &model, &other, &poly, nominal, p)
    };
    let table = ResultsTable::new(&pool, &modelling, &verification, nominal, &est)?;
    let primary = match settings.target {
        Target::Error => ModelKind::RbfError,
        Target::Rate => ModelKind::RbfRate,
    };
    let points = ResultPoints::new(&pool, nominal, |p| Some(est(primary, p)));
    let (u_box, t_box) = points.input_box().unwrap_or(([0.0, 1.0], [0.0, 1.0]));
    let map = DeltaMap::sample(
        u_box,
        t_box,
        MAP_CELLS[0],
        MAP_CELLS[1],
        |u, t| match settings.target {
            Target::Error => model.predict(u, t),
            Target::Rate => model.predict(u, t) - nominal.omega_c_dps(u),
        },
    );
    let elapsed_ms = started.elapsed().as_secs_f64() * 1e3;
    Ok(Trained {
        settings,
        model,
        other,
        poly,
        nominal,
        table,
        points,
        map,
        elapsed_ms,
        sets_generation: 0,
        parts_ms: [
            t_primary,
            t_other - t_primary,
            t_poly - t_other,
            elapsed_ms - t_poly,
        ],
    })
}
