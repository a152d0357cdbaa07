//! [`Session`]: one calibration job's imported runs and settings, and the stages
//! computed from them — points → nominal → split → model — with explicit
//! invalidation: a change recomputes exactly the stages downstream of it.

use std::sync::Arc;

use crate::calib::split::{self, SplitStrategy};
use crate::calib::{
    DEFAULT_GROUP_TOL_C, Nominal, NominalFitParams, ScaleFactorReport, scale_factor_report,
};
use crate::import::TempSource;
use crate::model_file::{InputFile, TemperatureInput, TemperatureKind};
use crate::progress::CancelToken;
use crate::report::{FitOutcome, FitStage, ModelSettings, Sources};

use super::inputs::{ImportedRun, RunContent, RunKind};
use super::results::{ModelJob, NominalInUse, RunPoints, SplitSets, StageResult, points_of};
use super::settings::{NominalSettings, Settings, SplitSettings};

/// A stage of the calibration, upstream first. Each stage depends on every stage
/// before it, and on its own settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    /// The runs' logs, read (set from outside: [`Session::set_run`]).
    Import,
    /// Rate plateaus → calibration points, per run ([`Settings::plateau`]).
    Points,
    /// K0/u0 ([`Settings::nominal`]).
    Nominal,
    /// Modelling and verification sets ([`Settings::split`]).
    Split,
    /// The trained model and its report ([`Settings::model`]).
    Model,
}

impl Stage {
    /// Every stage, upstream first.
    pub const ALL: [Self; 5] = [
        Self::Import,
        Self::Points,
        Self::Nominal,
        Self::Split,
        Self::Model,
    ];

    fn index(self) -> usize {
        self as usize
    }
}

/// One calibration job: imported runs, settings, and the stages computed from them.
///
/// Setters invalidate their stage and everything downstream ([`Stage`]);
/// [`refresh`](Self::refresh) recomputes the invalid cheap stages (points, nominal,
/// split) in order; the model stage is run with [`model_job`](Self::model_job) (on a
/// worker, as the workbench does) and [`accept_model`](Self::accept_model), or in
/// place with [`compute`](Self::compute).
#[derive(Clone, Debug, Default)]
pub struct Session {
    settings: Settings,
    runs: [Option<Arc<ImportedRun>>; 2],
    points: [StageResult<RunPoints>; 2],
    scale_factor: StageResult<ScaleFactorReport>,
    nominal: StageResult<NominalInUse>,
    split: StageResult<SplitSets>,
    model: StageResult<Arc<FitOutcome>>,
    /// Stages that must be recomputed.
    stale: [bool; 5],
    /// Recomputations of each stage (for views and for tests of the invalidation).
    computed: [u64; 5],
    /// Counts the split's recomputations; a model job from an older generation was
    /// made from other sets.
    generation: u64,
    /// Counts the invalidations of the model stage; a model job of an older revision
    /// was made with other settings.
    revision: u64,
}

impl Session {
    /// An empty session with `settings`.
    pub fn new(settings: Settings) -> Self {
        Self {
            settings,
            stale: [true; 5],
            ..Self::default()
        }
    }

    /// The settings of every stage.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The run imported as `run`, if any.
    pub fn run(&self, run: RunKind) -> Option<&Arc<ImportedRun>> {
        self.runs[run.index()].as_ref()
    }

    /// How often `stage` was recomputed.
    pub fn recomputations(&self, stage: Stage) -> u64 {
        self.computed[stage.index()]
    }

    /// Whether `stage` waits for a recomputation.
    pub fn is_stale(&self, stage: Stage) -> bool {
        self.stale[stage.index()]
    }

    fn invalidate(&mut self, from: Stage) {
        for s in Stage::ALL.into_iter().filter(|s| *s >= from) {
            self.stale[s.index()] = true;
        }
        self.revision += 1;
    }

    /// Replace (or clear) a run's imported data: its points and everything downstream
    /// are recomputed.
    pub fn set_run(&mut self, run: RunKind, data: Option<Arc<ImportedRun>>) {
        self.runs[run.index()] = data;
        self.computed[Stage::Import.index()] += 1;
        self.invalidate(Stage::Points);
    }

    /// New settings: the first stage whose settings changed and everything downstream
    /// are recomputed; nothing upstream.
    pub fn set_settings(&mut self, settings: Settings) {
        let old = std::mem::replace(&mut self.settings, settings);
        let s = &self.settings;
        let first = if old.plateau != s.plateau {
            Some(Stage::Points)
        } else if old.nominal != s.nominal {
            Some(Stage::Nominal)
        } else if old.split != s.split {
            Some(Stage::Split)
        } else if old.model != s.model || old.uncertainty != s.uncertainty {
            Some(Stage::Model)
        } else {
            None
        };
        if let Some(stage) = first {
            self.invalidate(stage);
        }
    }

    /// Change the plateau settings (points and downstream).
    pub fn set_plateau(&mut self, plateau: crate::points::PlateauOptions) {
        let mut s = self.settings.clone();
        s.plateau = plateau;
        self.set_settings(s);
    }

    /// Change the nominal settings (nominal and downstream).
    pub fn set_nominal(&mut self, nominal: NominalSettings) {
        let mut s = self.settings.clone();
        s.nominal = nominal;
        self.set_settings(s);
    }

    /// Change the split settings (split and the model).
    pub fn set_split(&mut self, split: SplitSettings) {
        let mut s = self.settings.clone();
        s.split = split;
        self.set_settings(s);
    }

    /// Change the model settings (the model only).
    pub fn set_model(&mut self, model: ModelSettings) {
        let mut s = self.settings.clone();
        s.model = model;
        self.set_settings(s);
    }

    /// Recompute the stale cheap stages — points, nominal, split — in order. The model
    /// stage stays stale until a model is accepted.
    pub fn refresh(&mut self) {
        if self.stale[Stage::Import.index()] {
            self.stale[Stage::Import.index()] = false;
        }
        if self.stale[Stage::Points.index()] {
            self.compute_points();
        }
        if self.stale[Stage::Nominal.index()] {
            self.compute_nominal();
        }
        if self.stale[Stage::Split.index()] {
            self.compute_split();
        }
    }

    fn done(&mut self, stage: Stage) {
        self.stale[stage.index()] = false;
        self.computed[stage.index()] += 1;
    }

    fn compute_points(&mut self) {
        let params = self.settings.plateau.check().map_err(|e| e.to_string());
        for run in RunKind::ALL {
            self.points[run.index()] = self.runs[run.index()].as_ref().map(|imported| {
                let params = params.clone()?;
                points_of(imported, params)
            });
        }
        let tol = params.map(|p| p.rate_tol_dps());
        self.scale_factor = self.points(RunKind::Modelling).map(|rp| {
            let tol = tol.clone()?;
            scale_factor_report(&rp.points, DEFAULT_GROUP_TOL_C, tol).map_err(|e| e.to_string())
        });
        self.done(Stage::Points);
    }

    fn compute_nominal(&mut self) {
        self.nominal = match self.settings.nominal.data_sheet() {
            Some(given) => Some(
                given
                    .map(NominalInUse::DataSheet)
                    .map_err(|e| e.to_string()),
            ),
            None => self.points(RunKind::Modelling).map(|rp| {
                NominalFitParams::new()
                    .fit(&rp.points)
                    .map(NominalInUse::Fitted)
                    .map_err(|e| format!("modelling run: {e}"))
            }),
        };
        self.done(Stage::Nominal);
    }

    fn compute_split(&mut self) {
        let m = self.points(RunKind::Modelling).map(|r| r.points.clone());
        let v = self.points(RunKind::Verification).map(|r| r.points.clone());
        let settings = &self.settings.split;
        self.split = m.map(|m| {
            let mut pool = match (&settings.strategy, v) {
                (SplitStrategy::SeparateRuns, Some(v)) => split::join_runs(m, v),
                (SplitStrategy::SeparateRuns, None) => {
                    return Err(
                        "the split 'separate runs' needs a verification run: import \
                                one, or choose another strategy"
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
        self.generation += 1;
        self.model = None;
        self.done(Stage::Split);
    }

    /// A run's points, when they were extracted.
    pub fn points(&self, run: RunKind) -> Option<&RunPoints> {
        self.points[run.index()]
            .as_ref()
            .and_then(|r| r.as_ref().ok())
    }

    /// A run's points stage, with its error.
    pub fn points_result(&self, run: RunKind) -> Option<&Result<RunPoints, String>> {
        self.points[run.index()].as_ref()
    }

    /// The scale-factor figures of the modelling run.
    pub fn scale_factor(&self) -> Option<&Result<ScaleFactorReport, String>> {
        self.scale_factor.as_ref()
    }

    /// The nominal stage, with its error.
    pub fn nominal_result(&self) -> Option<&Result<NominalInUse, String>> {
        self.nominal.as_ref()
    }

    /// K0/u0, when available.
    pub fn nominal(&self) -> Option<Nominal> {
        self.nominal
            .as_ref()
            .and_then(|n| n.as_ref().ok())
            .map(NominalInUse::nominal)
    }

    /// The split stage, with its error.
    pub fn split_result(&self) -> Option<&Result<SplitSets, String>> {
        self.split.as_ref()
    }

    /// The split sets, when the split succeeded.
    pub fn sets(&self) -> Option<&SplitSets> {
        self.split.as_ref().and_then(|s| s.as_ref().ok())
    }

    /// The split generation: counts the split's recomputations.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The input files of the imported runs, with their roles and SHA-256, and the
    /// split: the provenance of a model made now.
    pub fn sources(&self) -> Sources {
        let mut input_files: Vec<InputFile> = Vec::new();
        for r in self.runs.iter().flatten() {
            input_files.extend(r.files.iter().cloned());
        }
        // A points file given as both runs was split before (`fogcal split`); its
        // strategy is not known here.
        let same_file = match (&self.runs[0], &self.runs[1]) {
            (Some(m), Some(v)) => {
                m.files.first().map(|f| &f.sha256) == v.files.first().map(|f| &f.sha256)
            }
            _ => false,
        };
        let split = (!same_file).then(|| self.settings.split.strategy.clone());
        let temperature = self.run(RunKind::Modelling).and_then(|r| match &r.content {
            RunContent::Samples { summary, .. } => Some(TemperatureInput {
                source: match summary.temperature.source() {
                    TempSource::Chamber => TemperatureKind::Chamber,
                    _ => TemperatureKind::Gyro,
                },
                column: summary.temperature.column().to_owned(),
            }),
            RunContent::Points { temperature, .. } => temperature.clone(),
        });
        Sources {
            input_files,
            split,
            temperature,
        }
    }

    /// The model stage's job, when the cheap stages are fresh and succeeded.
    pub fn model_job(&self) -> Result<ModelJob, String> {
        let stale = [Stage::Points, Stage::Nominal, Stage::Split]
            .into_iter()
            .find(|s| self.is_stale(*s));
        if let Some(s) = stale {
            return Err(format!("the {s:?} stage is stale (call refresh first)"));
        }
        let nominal = match &self.nominal {
            Some(Ok(n)) => n,
            Some(Err(e)) => return Err(format!("nominal calibration: {e}")),
            None => return Err("no modelling run: import one".to_owned()),
        };
        let sets = match &self.split {
            Some(Ok(s)) => s,
            Some(Err(e)) => return Err(format!("split: {e}")),
            None => return Err("no points to split: import a modelling run".to_owned()),
        };
        Ok(ModelJob {
            settings: self.settings.model,
            uncertainty: self.settings.uncertainty.clone(),
            firmware: self.settings.firmware.clone(),
            nominal: nominal.nominal(),
            nominal_source: nominal.source(),
            modelling: sets.modelling(),
            verification: sets.verification(),
            sources: self.sources(),
            generation: self.generation,
            revision: self.revision,
        })
    }

    /// Take the result of a model job. A result made before the last change of the
    /// sets or of the settings is refused (`false`): the session has moved on.
    pub fn accept_model(
        &mut self,
        job: &ModelJob,
        result: Result<Arc<FitOutcome>, String>,
    ) -> bool {
        if job.generation != self.generation || job.revision != self.revision {
            return false;
        }
        self.model = Some(result);
        self.done(Stage::Model);
        true
    }

    /// Refresh, then run the model stage here (the CLI and batch runs).
    pub fn compute(
        &mut self,
        progress: &mut dyn FnMut(FitStage),
        cancel: &CancelToken,
    ) -> Result<Arc<FitOutcome>, String> {
        self.refresh();
        if !self.is_stale(Stage::Model)
            && let Some(Ok(outcome)) = &self.model
        {
            return Ok(outcome.clone());
        }
        let job = self.model_job()?;
        let result = job.run(progress, cancel).map(Arc::new);
        self.accept_model(&job, result);
        match &self.model {
            Some(Ok(o)) => Ok(o.clone()),
            Some(Err(e)) => Err(e.clone()),
            None => Err("no model".to_owned()),
        }
    }

    /// The model stage, with its error (`None`: not trained yet).
    pub fn model_result(&self) -> Option<&Result<Arc<FitOutcome>, String>> {
        self.model.as_ref()
    }

    /// The trained model's outcome, when the last training succeeded.
    pub fn outcome(&self) -> Option<&Arc<FitOutcome>> {
        self.model.as_ref().and_then(|m| m.as_ref().ok())
    }
}
