//! What the stages produce — a run's points, the nominal calibration in use, the
//! split sets — and the model stage's owned job, which runs on a worker thread.

use crate::calib::split::Split;
use crate::calib::{Nominal, NominalFit};
use crate::import::TurntableSample;
use crate::points::{CalibrationPoint, PlateauDetector, PlateauParams, no_plateaus};
use crate::progress::CancelToken;
use crate::report::{FitOutcome, FitStage, ModelSettings, NominalSource, Sources, fit_and_report};

use super::inputs::{ImportedRun, RunContent};
use crate::model_file::FirmwareSettings;
use crate::uncertainty::{UncertaintySettings, add_budget};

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

    /// Where they came from, as the report records it.
    pub fn source(&self) -> NominalSource {
        match self {
            Self::Fitted(_) => NominalSource::Fitted,
            Self::DataSheet(_) => NominalSource::Given,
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

impl SplitSets {
    /// The modelling points.
    pub fn modelling(&self) -> Vec<CalibrationPoint> {
        self.split
            .modelling
            .iter()
            .map(|&i| self.points[i].clone())
            .collect()
    }

    /// The verification points.
    pub fn verification(&self) -> Vec<CalibrationPoint> {
        self.split
            .verification
            .iter()
            .map(|&i| self.points[i].clone())
            .collect()
    }
}

/// A stage's result: computed, failed with a message, or not computable yet (an
/// upstream stage is missing).
pub type StageResult<T> = Option<Result<T, String>>;

/// Everything the model stage needs, owned, so that it can run on a worker thread.
#[derive(Clone, Debug)]
pub struct ModelJob {
    /// The model settings.
    pub settings: ModelSettings,
    /// The uncertainty budget's settings.
    pub uncertainty: UncertaintySettings,
    /// The firmware evaluation (the budget's firmware row).
    pub firmware: FirmwareSettings,
    /// K0/u0 and where they came from.
    pub nominal: Nominal,
    /// `given` or `fitted`.
    pub nominal_source: NominalSource,
    /// The modelling points.
    pub modelling: Vec<CalibrationPoint>,
    /// The verification points.
    pub verification: Vec<CalibrationPoint>,
    /// The input files and the split, for provenance.
    pub sources: Sources,
    /// The split generation it was made from (see [`Session::accept_model`]).
    pub generation: u64,
    /// The model settings' revision it was made with.
    pub revision: u64,
}

impl ModelJob {
    /// Train and evaluate (the library's fit-and-report pipeline), then make the
    /// uncertainty budget from the verification points.
    pub fn run(
        &self,
        progress: &mut dyn FnMut(FitStage),
        cancel: &CancelToken,
    ) -> Result<FitOutcome, String> {
        let mut outcome = fit_and_report(
            &self.settings,
            self.nominal,
            self.nominal_source,
            &self.modelling,
            &self.verification,
            &self.sources,
            progress,
            cancel,
        )
        .map_err(|e| e.to_string())?;
        add_budget(
            &mut outcome,
            &self.uncertainty,
            &self.firmware,
            &self.verification,
        )
        .map_err(|e| e.to_string())?;
        Ok(outcome)
    }
}

/// The points of one imported run: a points table as it is, or the plateaus of the
/// samples of a log.
pub(super) fn points_of(
    imported: &ImportedRun,
    params: PlateauParams,
) -> Result<RunPoints, String> {
    match &imported.content {
        RunContent::Points { points, .. } => Ok(RunPoints {
            points: points.clone(),
            rejected_short: 0,
        }),
        RunContent::Samples { samples, summary } => {
            let rp = detect(samples, params);
            if rp.points.is_empty() {
                return Err(no_plateaus(summary, rp.rejected_short).to_string());
            }
            Ok(rp)
        }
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
