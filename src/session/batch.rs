//! Running jobs: one job into its output folder ([`run_job`]), many in parallel with
//! one summary row each ([`run_jobs`], `fogcal run`).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use super::artefacts::{
    HtmlWriteError, check_outputs, write_points_file, write_report_html, write_report_json,
    write_residuals,
};
use super::inputs::{InputError, RunKind, import_run};
use super::job::{Job, JobError, JobFile};
use super::stages::Session;
use crate::firmware::files::{
    EVALUATOR_FILES, FilesError, RECORD_FILES, RecordOptions, write_evaluator, write_record,
};
use crate::firmware::prefix::{DEFAULT_PREFIX, c_named, check_prefix, file_names, write_named};
use crate::fsio::{Overwrite, WriteError};
use crate::model_file::SaveError;
use crate::model_file::export_c::{ExportError, HEADER_NAME, SOURCE_NAME};
use crate::model_file::export_lut::{CSV_NAME, LutError, lut, write_lut};
use crate::progress::CancelToken;
use crate::report::{FitOutcome, FitStage};
use crate::uncertainty::conformity::conformity;

/// The file names a job writes into its output folder.
pub mod names {
    /// The modelling run's points.
    pub const MODELLING_POINTS: &str = "modelling_points.csv";
    /// The verification run's points.
    pub const VERIFICATION_POINTS: &str = "verification_points.csv";
    /// The model file.
    pub const MODEL: &str = "model.json";
    /// The JSON report (the keys of `fogcal fit --report`).
    pub const REPORT: &str = "report.json";
    /// Every point of the split with the model's estimates (the table of `fogcal apply`).
    pub const RESIDUALS: &str = "residuals.csv";
    /// The printable calibration report.
    pub const HTML: &str = "report.html";
    /// The folder of the lookup-table export.
    pub const LUT_DIR: &str = "lut";
    /// The folder of the calibration record (`[outputs] record`).
    pub const RECORD_DIR: &str = "record";
    /// The folder of the C evaluator (`[outputs] evaluator`).
    pub const EVALUATOR_DIR: &str = "evaluator";
}

/// Why a job failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The job file.
    #[error(transparent)]
    Job(#[from] JobError),
    /// An input.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A stage failed (points, nominal, split or model).
    #[error("{0}")]
    Stage(String),
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The model file could not be written.
    #[error(transparent)]
    Save(#[from] SaveError),
    /// The C source could not be written.
    #[error(transparent)]
    Export(#[from] ExportError),
    /// The calibration record or the evaluator could not be made or written.
    #[error(transparent)]
    Firmware(#[from] FilesError),
    /// The lookup table could not be made or written.
    #[error("lookup table ([settings.firmware.lut]): {0}")]
    Lut(#[from] LutError),
    /// The calibration report could not be written.
    #[error(transparent)]
    Html(#[from] HtmlWriteError),
    /// The output folder could not be made.
    #[error("{}: cannot create the output folder: {source}", dir.display())]
    CreateDir {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// Import both runs of `job` into a new session and compute every stage.
pub fn compute_job(
    job: &JobFile,
    progress: &mut dyn FnMut(FitStage),
    cancel: &CancelToken,
) -> Result<(Session, Arc<FitOutcome>), RunError> {
    let mut session = Session::new(job.settings.clone());
    for run in RunKind::ALL {
        let inputs = match run {
            RunKind::Modelling => &job.modelling,
            RunKind::Verification => &job.verification,
        };
        if run == RunKind::Verification && inputs.turntable.is_none() {
            continue;
        }
        let imported = import_run(run, inputs, &mut |_| {}, cancel)?;
        session.set_run(run, Some(Arc::new(imported)));
    }
    let mut outcome = session.compute(progress, cancel).map_err(RunError::Stage)?;
    if let Some(sets) = session.sets() {
        let c = conformity(
            &outcome.model,
            &sets.verification(),
            &job.acceptance,
            &outcome.report,
        )
        .map_err(|e| RunError::Stage(format!("[acceptance] {e}")))?;
        if c.is_some() {
            Arc::make_mut(&mut outcome).report.conformity = c;
        }
    }
    // The gyro's serial and the firmware policy belong to the model file: records and
    // exports made from it later carry them.
    let serial = Some(job.gyro.serial.trim().to_owned()).filter(|s| !s.is_empty());
    let mut stamped = (*outcome).clone();
    stamped.model = stamped
        .model
        .with_serial(serial)
        .with_out_of_range(job.settings.firmware.out_of_range);
    Ok((session, Arc::new(stamped)))
}

/// What a finished job reports.
#[derive(Clone, Debug, PartialEq)]
pub struct JobSummary {
    /// The files written.
    pub written: Vec<PathBuf>,
    /// Hidden neurons of the model.
    pub neurons: usize,
    /// The model id ([`crate::firmware::model_id`]).
    pub model_id: String,
    /// Verification RMS before compensation, deg/s.
    pub verification_rms_before_dps: f64,
    /// Verification RMS after compensation, deg/s.
    pub verification_rms_after_dps: f64,
    /// Reduction of the verification RMS, %.
    pub reduction_rms_pct: f64,
    /// What the imports noticed and worked around.
    pub warnings: Vec<String>,
}

/// Run `job` into its output folder: the points of each run, the model file, the
/// report, the residual table and (unless switched off) the C source. Every output is
/// checked before any work, so an existing file stops the job before it trains.
pub fn run_job(job: &Job, overwrite: Overwrite) -> Result<JobSummary, RunError> {
    let dir = &job.file.outputs.dir;
    let mut paths: Vec<PathBuf> = [
        names::MODELLING_POINTS,
        names::VERIFICATION_POINTS,
        names::MODEL,
        names::REPORT,
        names::RESIDUALS,
    ]
    .iter()
    .map(|n| dir.join(n))
    .collect();
    let prefix = job
        .file
        .settings
        .firmware
        .c_prefix
        .clone()
        .unwrap_or_else(|| DEFAULT_PREFIX.to_owned());
    if job.file.outputs.c_source {
        check_prefix(&prefix)
            .map_err(|e| RunError::Stage(format!("[settings.firmware] c_prefix: {e}")))?;
        paths.extend(file_names(&prefix).map(|n| dir.join(n)));
    }
    let lut_dir = dir.join(names::LUT_DIR);
    if job.file.outputs.lut {
        paths.extend([HEADER_NAME, SOURCE_NAME, CSV_NAME].map(|n| lut_dir.join(n)));
    }
    if job.file.outputs.html {
        paths.push(dir.join(names::HTML));
    }
    let record_dir = dir.join(names::RECORD_DIR);
    if job.file.outputs.record {
        paths.extend(RECORD_FILES.map(|n| record_dir.join(n)));
    }
    let evaluator_dir = dir.join(names::EVALUATOR_DIR);
    if job.file.outputs.evaluator {
        paths.extend(EVALUATOR_FILES.map(|n| evaluator_dir.join(n)));
    }
    check_outputs(&paths, overwrite)?;
    if job.file.outputs.lut {
        job.file.settings.firmware.lut.check()?;
    }
    let (session, outcome) = compute_job(&job.file, &mut |_| {}, &CancelToken::new())?;
    // A table that cannot be made fails the job before anything is written.
    let firmware = &job.file.settings.firmware;
    let table = if job.file.outputs.lut {
        Some(lut(&outcome.model, firmware.lut)?)
    } else {
        None
    };
    std::fs::create_dir_all(dir).map_err(|source| RunError::CreateDir {
        dir: dir.clone(),
        source,
    })?;
    let mut written = Vec::new();
    let comment = |run: RunKind| {
        vec![format!(
            "fogcal {} {}: {} run of job {}",
            env!("CARGO_PKG_VERSION"),
            "points",
            run.as_str(),
            job.path.display()
        )]
    };
    for (run, name) in [
        (RunKind::Modelling, names::MODELLING_POINTS),
        (RunKind::Verification, names::VERIFICATION_POINTS),
    ] {
        if let Some(rp) = session.points(run) {
            let p = dir.join(name);
            write_points_file(&p, &rp.points, &comment(run), overwrite)?;
            written.push(p);
        }
    }
    let p = dir.join(names::MODEL);
    outcome.model.save(&p, overwrite)?;
    written.push(p);
    let p = dir.join(names::REPORT);
    write_report_json(&p, &outcome.report, overwrite)?;
    written.push(p);
    if let Some(sets) = session.sets() {
        let p = dir.join(names::RESIDUALS);
        write_residuals(&p, &outcome.model, &sets.points, overwrite)?;
        written.push(p);
    }
    if job.file.outputs.c_source {
        let (header, source) = c_named(
            &outcome.model,
            firmware.precision,
            &prefix,
            outcome.model.out_of_range(),
        );
        let [h, c] = file_names(&prefix);
        written.extend(write_named(dir, &[(h, header), (c, source)], overwrite)?);
    }
    if let Some(table) = &table {
        written
            .extend(write_lut(&outcome.model, table, &lut_dir, overwrite).map_err(LutError::from)?);
    }
    if job.file.outputs.record {
        let options = RecordOptions {
            out_of_range: None,
            hex_address: 0,
        };
        written.extend(write_record(&outcome.model, &record_dir, options, overwrite)?.1);
    }
    if job.file.outputs.evaluator {
        written.extend(write_evaluator(&evaluator_dir, overwrite)?);
    }
    if job.file.outputs.html
        && let Some(sets) = session.sets()
    {
        let p = dir.join(names::HTML);
        write_report_html(
            &p,
            &job.file.report_meta(),
            &outcome,
            &sets.modelling(),
            &sets.verification(),
            overwrite,
        )?;
        written.push(p);
    }
    let r = &outcome.report;
    Ok(JobSummary {
        written,
        neurons: r.model.neurons,
        model_id: crate::firmware::model_id_text(&outcome.model),
        verification_rms_before_dps: r.verification.before.rms_dps,
        verification_rms_after_dps: r.verification.after.rms_dps,
        reduction_rms_pct: r.reduction_pct.rms_pct,
        warnings: RunKind::ALL
            .iter()
            .filter_map(|&run| session.run(run))
            .flat_map(|r| r.warnings.iter().map(ToString::to_string))
            .collect(),
    })
}

/// One row of a batch summary.
#[derive(Clone, Debug, PartialEq)]
pub struct SummaryRow {
    /// The job file, as given.
    pub job: PathBuf,
    /// The outcome: the job's figures, or why it failed.
    pub result: Result<JobSummary, String>,
}

/// The summary table's columns (an interface: scripts read them).
pub const SUMMARY_COLUMNS: [&str; 8] = [
    "job",
    "status",
    "message",
    "neurons",
    "verification_rms_before_dps",
    "verification_rms_after_dps",
    "reduction_rms_pct",
    "model_id",
];

impl SummaryRow {
    /// The row's cells, in the order of [`SUMMARY_COLUMNS`].
    pub fn cells(&self) -> [String; 8] {
        let job = self.job.display().to_string();
        match &self.result {
            Ok(s) => [
                job,
                "ok".into(),
                std::iter::once(format!("wrote {} files", s.written.len()))
                    .chain(s.warnings.iter().map(|w| format!("warning: {w}")))
                    .collect::<Vec<_>>()
                    .join("; "),
                s.neurons.to_string(),
                s.verification_rms_before_dps.to_string(),
                s.verification_rms_after_dps.to_string(),
                s.reduction_rms_pct.to_string(),
                s.model_id.clone(),
            ],
            Err(e) => [
                job,
                "failed".into(),
                e.clone(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
            ],
        }
    }
}

/// Load and run one job file; any failure becomes the row's message.
pub fn run_job_file(path: &Path, overwrite: Overwrite) -> SummaryRow {
    let result = JobFile::load(path)
        .map_err(RunError::from)
        .and_then(|job| run_job(&job, overwrite))
        .map_err(|e| e.to_string());
    SummaryRow {
        job: path.to_path_buf(),
        result,
    }
}

/// Run every job in `paths` on `threads` threads (at least one); one job's failure does
/// not stop the others. `on_done` sees each row as its job ends; the rows are returned
/// in the order of `paths`.
pub fn run_jobs(
    paths: &[PathBuf],
    threads: usize,
    overwrite: Overwrite,
    on_done: &(dyn Fn(&SummaryRow) + Sync),
) -> Vec<SummaryRow> {
    let next = AtomicUsize::new(0);
    let rows: Mutex<Vec<Option<SummaryRow>>> = Mutex::new(vec![None; paths.len()]);
    std::thread::scope(|scope| {
        for _ in 0..threads.clamp(1, paths.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(path) = paths.get(i) else { break };
                    let row = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        run_job_file(path, overwrite)
                    }))
                    .unwrap_or_else(|_| SummaryRow {
                        job: path.clone(),
                        result: Err("fogcal stopped on an internal error (a panic)".into()),
                    });
                    on_done(&row);
                    // A poisoned lock means another job's thread panicked while holding
                    // it; the rows stored so far are still valid.
                    let mut rows = rows.lock().unwrap_or_else(|p| p.into_inner());
                    rows[i] = Some(row);
                }
            });
        }
    });
    rows.into_inner()
        .unwrap_or_else(|p| p.into_inner())
        .into_iter()
        .zip(paths)
        .map(|(row, path)| {
            row.unwrap_or_else(|| SummaryRow {
                job: path.clone(),
                result: Err("the job's thread stopped before it finished".into()),
            })
        })
        .collect()
}
