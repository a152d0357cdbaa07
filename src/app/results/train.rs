//! The training job run on a worker whenever the sets or the settings change: the
//! library's fit-and-report pipeline (the network of the chosen target, the other
//! target's and the polynomial baseline, evaluated on both sets; a spread/goal search
//! first when auto-tuning), then what the Results step draws.

use std::time::Instant;

use std::sync::Arc;

use crate::app::worker::Reporter;
use crate::calib::Nominal;
use crate::model_file::Target;
use crate::points::CalibrationPoint;
use crate::progress::CancelToken;
use crate::rbf::RbfModel;
use crate::report::{FitOutcome, FitStage, Method};
use crate::session::{ModelJob, ModelSettings};

use super::points::{DeltaMap, ResultPoints};
use super::table::ResultsTable;

/// Grid of the Δω map, cells in u and in T.
pub const MAP_CELLS: [usize; 2] = [80, 48];

/// A trained model and everything shown about it.
pub struct Trained {
    /// The settings it was trained with (`auto` where the spread or goal was searched;
    /// the values chosen are in the outcome's report).
    pub settings: ModelSettings,
    /// The library's outcome: model file, networks, baseline, report.
    pub outcome: Arc<FitOutcome>,
    /// The split pool it was trained and tested on (every point has its set).
    pub pool: Vec<CalibrationPoint>,
    /// Before/after statistics as the table shows them.
    pub table: ResultsTable,
    /// The points with the model's estimates.
    pub points: ResultPoints,
    /// Learned Δω over (u, T).
    pub map: DeltaMap,
    /// Wall time of the whole job, ms.
    pub elapsed_ms: f64,
    /// Which generation of the sets it was trained on (set by the workbench).
    pub sets_generation: u64,
}

impl Trained {
    /// The network of the chosen target.
    pub fn network(&self) -> &RbfModel {
        &self.outcome.network
    }

    /// K0, u0 the model corrects.
    pub fn nominal(&self) -> Nominal {
        *self.outcome.model.nominal()
    }

    /// The table column of the chosen model.
    pub fn primary(&self) -> Method {
        match self.settings.target {
            Target::Error => Method::RbfError,
            Target::Rate => Method::RbfRate,
        }
    }

    /// Degree of the polynomial baseline.
    pub fn poly_degree(&self) -> Option<usize> {
        self.outcome.baseline.as_ref().map(|b| b.degree())
    }
}

/// Run the model job (always with the comparison models, which the Results step
/// shows); `reporter` gets neurons and MSE after every neuron of the chosen target's
/// network (and the MSE-against-neurons curve), or the search's progress.
pub fn train(
    mut job: ModelJob,
    pool: Vec<CalibrationPoint>,
    reporter: &Reporter,
    cancel: &CancelToken,
) -> anyhow::Result<(ModelJob, Trained)> {
    let started = Instant::now();
    let settings = job.settings;
    job.settings.compare = true;
    reporter.clear_series();
    let primary = settings.target;
    let outcome = job
        .run(
            &mut |stage| match stage {
                FitStage::Training(t, tp) if t == primary => {
                    reporter.point([tp.neurons as f64, tp.mse]);
                    reporter.report(
                        Some(tp.progress()),
                        Some(format!(
                            "training: {} neurons, MSE {:.3e} (deg/s)²",
                            tp.neurons, tp.mse
                        )),
                    );
                }
                FitStage::Training(t, _) => reporter.message(format!(
                    "training the {} model for the comparison",
                    t.as_str()
                )),
                FitStage::Tuning(t, p) => reporter.report(
                    Some(p),
                    Some(format!(
                        "auto-tune, {} target: {} of {} trainings",
                        t.as_str(),
                        p.done,
                        p.total.unwrap_or(0)
                    )),
                ),
                FitStage::Baseline => reporter.message("fitting the polynomial baseline"),
            },
            cancel,
        )
        .map_err(|e| anyhow::anyhow!(e))?;
    let table = ResultsTable::of_report(&outcome.report)?;
    let model = &outcome.model;
    let nominal = job.nominal;
    let points = ResultPoints::from_pool(&pool, nominal, |p| {
        Some(model.rate_est_dps(p.voltage_v, p.temperature_c))
    });
    let (u_box, t_box) = points.input_box().unwrap_or(([0.0, 1.0], [0.0, 1.0]));
    let map = DeltaMap::sample(u_box, t_box, MAP_CELLS[0], MAP_CELLS[1], |u, t| {
        model.delta_omega_est_dps(u, t)
    });
    let trained = Trained {
        settings,
        outcome: Arc::new(outcome),
        pool,
        table,
        points,
        map,
        elapsed_ms: started.elapsed().as_secs_f64() * 1e3,
        sets_generation: 0,
    };
    Ok((job, trained))
}
