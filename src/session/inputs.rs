//! The import stage: a run's files (a turntable log with its thermostat log, or a
//! points table), how they are read, and the run as imported, with each file's role
//! and SHA-256 for provenance.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::results::detect;
use crate::import::{
    ImportError, ImportSettings, ImportSummary, ImportWarning, LogSource, read_thermostat_from,
    stream_turntable,
};
use crate::import::{TempUsed, ThermostatLog, TurntableSample};
use crate::location::Location;
use crate::model_file::InputFile;
use crate::points::table::{PointsFileError, is_points_file, read_points_file};
use crate::points::{
    CalibrationPoint, FahrenheitAsCelsius, PlateauParams, SetRole, check_gyro_against_chamber,
};
use crate::progress::{CancelToken, Progress};

/// The modelling run (trains the model) or the separately acquired verification run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunKind {
    /// The run the model is trained on (paper section 4.2, modelling data).
    Modelling,
    /// The run at other rates that tests it (verification data).
    Verification,
}

impl RunKind {
    /// Both runs, modelling first.
    pub const ALL: [Self; 2] = [Self::Modelling, Self::Verification];

    /// "Modelling run" / "Verification run".
    pub fn label(self) -> &'static str {
        match self {
            Self::Modelling => "Modelling run",
            Self::Verification => "Verification run",
        }
    }

    /// `modelling` / `verification`, as in file names, roles and job files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Modelling => "modelling",
            Self::Verification => "verification",
        }
    }

    /// 0 for modelling, 1 for verification (array index).
    pub fn index(self) -> usize {
        match self {
            Self::Modelling => 0,
            Self::Verification => 1,
        }
    }

    /// The points-file set of this run.
    pub fn set_role(self) -> SetRole {
        match self {
            Self::Modelling => SetRole::Modelling,
            Self::Verification => SetRole::Verification,
        }
    }
}

/// What an input file is to a run. The provenance role is the run's name for its main
/// file (the turntable log or points table: `modelling`, `verification`) and
/// `<run>_thermostat` for its thermostat log. The one place where roles are named
/// (model files, reports, job outputs, the workbench).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A turntable log.
    Turntable,
    /// A thermostat (chamber) log.
    Thermostat,
    /// A points table.
    Points,
}

impl FileKind {
    /// `turntable`, `thermostat` or `points`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Turntable => "turntable",
            Self::Thermostat => "thermostat",
            Self::Points => "points",
        }
    }
}

/// The provenance role of a file of `run`.
pub fn input_role(run: RunKind, kind: FileKind) -> String {
    match kind {
        FileKind::Turntable | FileKind::Points => run.as_str().to_owned(),
        FileKind::Thermostat => format!("{}_{}", run.as_str(), kind.as_str()),
    }
}

/// A run's files and how to read them, as a job file and the CLI give them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunInputs {
    /// The turntable log, or a points table (from `fogcal points` or `fogcal split`:
    /// recognised by its header; a `set` column contributes this run's points).
    pub turntable: Option<PathBuf>,
    /// The thermostat log, for a turntable log (its chamber temperature).
    pub thermostat: Option<PathBuf>,
    /// How the logs are read.
    pub import: ImportSettings,
}

impl RunInputs {
    /// These inputs with relative paths taken relative to `base`.
    pub fn resolved(&self, base: &Path) -> Self {
        let join = |p: &Option<PathBuf>| p.as_ref().map(|p| base.join(p));
        Self {
            turntable: join(&self.turntable),
            thermostat: join(&self.thermostat),
            import: self.import.clone(),
        }
    }
}

/// What a run's import read.
#[derive(Clone, Debug, PartialEq)]
pub enum RunContent {
    /// Every sample of a turntable log, in file order, and what its import read
    /// (columns, rows, temperature source).
    Samples {
        /// The samples.
        samples: Vec<crate::import::TurntableSample>,
        /// The import's summary.
        summary: Box<ImportSummary>,
    },
    /// The points of a points table that belong to this run.
    Points {
        /// The points.
        points: Vec<CalibrationPoint>,
        /// The temperature its comment lines record (`# temp_source`, `# temp_column`,
        /// as `fogcal points` writes them); `None` for a table made elsewhere.
        temperature: Option<crate::model_file::TemperatureInput>,
    },
}

/// A run as imported.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedRun {
    /// The turntable log or points table, as named in messages.
    pub name: PathBuf,
    /// What it holds.
    pub content: RunContent,
    /// The files read, with their provenance roles and SHA-256 (turntable log or points
    /// table first).
    pub files: Vec<InputFile>,
    /// What the import of both logs noticed and worked around (a cut-off last line
    /// dropped, rows skipped, which temperature was used).
    pub warnings: Vec<ImportWarning>,
}

/// Why a run could not be imported.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// No turntable log or points table was named.
    #[error("the {0} run names no turntable log or points table")]
    Missing(&'static str),
    /// A file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A log is malformed.
    #[error(transparent)]
    Import(#[from] ImportError),
    /// A points table is malformed.
    #[error(transparent)]
    Points(#[from] PointsFileError),
    /// A thermostat log was given with a points table.
    #[error(
        "{}: a points table already has its temperatures; the thermostat log {} goes with a \
         raw turntable log (remove it, or name the turntable log)",
        points.display(), thermostat.display()
    )]
    ThermostatWithPoints {
        /// The points table.
        points: PathBuf,
        /// The thermostat log given with it.
        thermostat: PathBuf,
    },
    /// The gyro and chamber temperatures are related as °F and °C.
    #[error(transparent)]
    FahrenheitAsCelsius(Box<FahrenheitAsCelsius>),
    /// None of a points table's points belongs to this run.
    #[error(
        "{}: none of its {total} points is a {run} point (its `set` column marks them all \
         otherwise)",
        path.display()
    )]
    NoPointsOfRun {
        /// The points table.
        path: PathBuf,
        /// Points in it.
        total: usize,
        /// The run asked for.
        run: &'static str,
    },
}

fn hash(run: RunKind, kind: FileKind, path: &Path) -> Result<InputFile, InputError> {
    InputFile::hash(&input_role(run, kind), path).map_err(|source| InputError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Import `run` from `inputs`: a points table's points of this run, or every sample of
/// a turntable log (joined with its thermostat log by time where needed). `progress`
/// reports bytes of the turntable log read.
pub fn import_run(
    run: RunKind,
    inputs: &RunInputs,
    progress: &mut dyn FnMut(Progress),
    cancel: &CancelToken,
) -> Result<ImportedRun, InputError> {
    let path = inputs
        .turntable
        .as_ref()
        .ok_or(InputError::Missing(run.as_str()))?;
    let is_points = is_points_file(path).map_err(|source| InputError::Read {
        path: path.clone(),
        source,
    })?;
    if is_points {
        if let Some(t) = &inputs.thermostat {
            return Err(InputError::ThermostatWithPoints {
                points: path.clone(),
                thermostat: t.clone(),
            });
        }
        let points = read_points_file(path)?;
        let total = points.len();
        let role = run.set_role();
        let chosen: Vec<CalibrationPoint> = points
            .into_iter()
            .filter(|p| p.set.is_none_or(|s| s == role))
            .collect();
        if chosen.is_empty() {
            return Err(InputError::NoPointsOfRun {
                path: path.clone(),
                total,
                run: run.as_str(),
            });
        }
        let meta = crate::points::table::read_points_meta(path).map_err(|source| {
            InputError::Points(crate::points::table::PointsFileError::Io {
                file: crate::location::Location::file(path),
                source,
            })
        })?;
        let temperature = meta
            .temp_source
            .map(|s| crate::model_file::TemperatureInput {
                source: match s {
                    crate::import::TempSource::Chamber => {
                        crate::model_file::TemperatureKind::Chamber
                    }
                    _ => crate::model_file::TemperatureKind::Gyro,
                },
                column: meta.temp_column.unwrap_or_default(),
            });
        return Ok(ImportedRun {
            name: path.clone(),
            content: RunContent::Points {
                points: chosen,
                temperature,
            },
            files: vec![hash(run, FileKind::Points, path)?],
            warnings: Vec::new(),
        });
    }
    let thermostat = inputs
        .thermostat
        .as_ref()
        .map(|t| read_thermostat_from(&LogSource::file(t), &inputs.import))
        .transpose()?;
    let mut samples = Vec::new();
    let summary = stream_turntable(
        &LogSource::file(path),
        &inputs.import,
        thermostat.as_ref(),
        progress,
        cancel,
        &mut |s| samples.push(*s),
    )?;
    let mut files = vec![hash(run, FileKind::Turntable, path)?];
    if let Some(t) = &inputs.thermostat {
        files.push(hash(run, FileKind::Thermostat, t)?);
    }
    let mut warnings: Vec<ImportWarning> = Vec::new();
    if let Some(th) = &thermostat {
        warnings.extend(th.warnings.iter().cloned());
        warnings.extend(gyro_against_chamber(&samples, &summary, th)?);
    }
    warnings.extend(summary.warnings.iter().cloned());
    Ok(ImportedRun {
        name: path.clone(),
        content: RunContent::Samples {
            samples,
            summary: Box::new(summary),
        },
        files,
        warnings,
    })
}

/// [`check_gyro_against_chamber`] on the plateaus of `samples` found with the default
/// plateau settings (the run's own settings apply later, at the plateau stage; the
/// check needs only the settled plateaus' temperatures), when the gyro column is the
/// temperature used.
fn gyro_against_chamber(
    samples: &[TurntableSample],
    summary: &ImportSummary,
    thermostat: &ThermostatLog,
) -> Result<Option<ImportWarning>, InputError> {
    let TempUsed::Gyro { column } = &summary.temperature else {
        return Ok(None);
    };
    let gyro = Location {
        column: Some(column.clone()),
        ..Location::file(&summary.file)
    };
    let points = detect(samples, PlateauParams::default()).points;
    check_gyro_against_chamber(&points, &gyro, thermostat)
        .map_err(|e| InputError::FahrenheitAsCelsius(Box::new(e)))
}
