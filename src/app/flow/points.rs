//! From imported samples to the sets a model trains and is tested on: plateaus →
//! calibration points per run, the nominal calibration (K0, u0), the split. Each stage
//! keeps its result or the reason it failed; all are recomputed synchronously when an
//! input changes (the samples are in memory and a pass over them takes about a
//! millisecond at the paper's size).

use crate::app::session::RunKind;
use crate::app::session::settings::{NominalChoice, SplitSettings};
use crate::app::workbench::WorkbenchApp;
use crate::calib::split::{self, Split, SplitStrategy};
use crate::calib::{
    DEFAULT_GROUP_TOL_C, Nominal, NominalFit, NominalFitParams, ScaleFactorReport,
    scale_factor_report,
};
use crate::import::TurntableSample;
use crate::points::PlateauOptions;
use crate::points::{CalibrationPoint, PlateauDetector, PlateauParams};

/// The calibration points of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunPoints {
    /// One point per plateau, in time order.
    pub points: Vec<CalibrationPoint>,
    /// Plateaus dropped as shorter than the minimum dwell.
    pub rejected_short: u64,
}

/// The nominal calibration in use.
#[derive(Clone, Debug, PartialEq)]
pub enum NominalInUse {
    /// Fitted on the modelling run.
    Fitted(NominalFit),
    /// Given from the data sheet.
    DataSheet(Nominal),
}

impl NominalInUse {
    /// K0 and u0.
    pub fn nominal(&self) -> Nominal {
        match self {
            Self::Fitted(f) => f.nominal,
            Self::DataSheet(n) => *n,
        }
    }
}

/// The split pool with every point's set, and the index lists.
#[derive(Clone, Debug, PartialEq)]
pub struct SplitSets {
    /// The points that were split (set assigned), modelling run first.
    pub points: Vec<CalibrationPoint>,
    /// Which of them model and which verify.
    pub split: Split,
}

/// Settings and results of the Points and Split steps.
#[derive(Default)]
pub struct PointsState {
    /// Plateau detection settings.
    pub plateau: PlateauOptions,
    /// K0/u0 source.
    pub nominal_choice: Option<NominalChoice>,
    /// Split settings.
    pub split_settings: SplitSettings,
    /// Points of each run (None: run not imported).
    pub runs: [Option<Result<RunPoints, String>>; 2],
    /// The nominal calibration, or why there is none.
    pub nominal: Option<Result<NominalInUse, String>>,
    /// The split, or why it failed.
    pub split: Option<Result<SplitSets, String>>,
    /// Counts every recomputation of the split (a model trained on an older
    /// generation was trained on other sets).
    pub generation: u64,
    /// Scale-factor figures of the modelling run, or why there are none.
    pub scale_factor: Option<Result<ScaleFactorReport, String>>,
}

impl PointsState {
    /// The points of a run, when they were extracted.
    pub fn run(&self, run: RunKind) -> Option<&RunPoints> {
        self.runs[run.index()]
            .as_ref()
            .and_then(|r| r.as_ref().ok())
    }

    /// K0/u0, when available.
    pub fn nominal(&self) -> Option<Nominal> {
        self.nominal
            .as_ref()
            .and_then(|n| n.as_ref().ok())
            .map(NominalInUse::nominal)
    }

    /// The split sets, when the split succeeded.
    pub fn sets(&self) -> Option<&SplitSets> {
        self.split.as_ref().and_then(|s| s.as_ref().ok())
    }
}

/// Segment a run's samples into plateaus.
pub fn detect(samples: &[TurntableSample], params: PlateauParams) -> RunPoints {
    let mut detector = PlateauDetector::new(params);
    let mut points: Vec<CalibrationPoint> =
        samples.iter().filter_map(|s| detector.push(s)).collect();
    points.extend(detector.finish());
    RunPoints {
        points,
        rejected_short: detector.rejected_short(),
    }
}

impl WorkbenchApp {
    /// Recompute points, nominal calibration and split from the imported data.
    pub(crate) fn recompute_points(&mut self) {
        let params = self.points.plateau.check().map_err(|e| e.to_string());
        for run in RunKind::ALL {
            self.points.runs[run.index()] = self.data.run(run).map(|imported| {
                let params = params.clone()?;
                let rp = detect(&imported.samples, params);
                if rp.points.is_empty() {
                    return Err(format!(
                        "{}: no rate plateaus in {} samples ({} too short); lower the settle \
                         time or the minimum dwell, or widen the rate tolerance",
                        imported.summary.file.display(),
                        imported.samples.len(),
                        rp.rejected_short
                    ));
                }
                Ok(rp)
            });
        }
        let tol = self.points.plateau.rate_tol_dps;
        self.points.scale_factor = self.points.run(RunKind::Modelling).map(|rp| {
            scale_factor_report(&rp.points, DEFAULT_GROUP_TOL_C, tol).map_err(|e| e.to_string())
        });
        self.recompute_nominal();
    }

    /// Recompute K0/u0 (fitted on the modelling run, or from the data sheet), then the split.
    pub(crate) fn recompute_nominal(&mut self) {
        let choice = self.points.nominal_choice.unwrap_or(NominalChoice::Fitted);
        self.points.nominal = match choice.data_sheet() {
            Some(given) => Some(
                given
                    .map(NominalInUse::DataSheet)
                    .map_err(|e| e.to_string()),
            ),
            None => self.points.run(RunKind::Modelling).map(|rp| {
                NominalFitParams::new()
                    .fit(&rp.points)
                    .map(NominalInUse::Fitted)
                    .map_err(|e| format!("modelling run: {e}"))
            }),
        };
        self.recompute_split();
    }

    /// Recompute the split from the runs' points, then retrain.
    pub(crate) fn recompute_split(&mut self) {
        let m = self
            .points
            .run(RunKind::Modelling)
            .map(|r| r.points.clone());
        let v = self
            .points
            .run(RunKind::Verification)
            .map(|r| r.points.clone());
        self.points.generation += 1;
        let settings = &self.points.split_settings;
        self.points.split = m.map(|m| {
            let mut pool = match (&settings.strategy, v) {
                (SplitStrategy::SeparateRuns, Some(v)) => split::join_runs(m, v),
                (SplitStrategy::SeparateRuns, None) => {
                    return Err(
                        "split 'separate runs' needs a verification run: import one in \
                                Data, or choose another strategy"
                            .to_owned(),
                    );
                }
                (_, Some(v)) if settings.pool_both_runs => split::join_runs(m, v),
                (_, _) => m,
            };
            let split = split::apply(&settings.strategy, &mut pool).map_err(|e| e.to_string())?;
            Ok(SplitSets {
                points: pool,
                split,
            })
        });
        self.on_sets_changed();
    }
}
