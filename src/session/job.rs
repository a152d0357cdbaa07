//! The job file: how one gyro is calibrated, as TOML — the gyro, the operator and lab,
//! the input files with how they are read, every stage's settings, the acceptance
//! limits and the outputs. Paths are relative to the job file's folder. `fogcal run`
//! runs it, `fogcal job new` writes it, and the workbench saves and opens it.
//!
//! ```toml
//! format = "fogcal-job"
//! version = 1
//!
//! [gyro]
//! serial = "SN 1234"
//! type = "OFOG-300"
//!
//! [modelling]
//! turntable = "logs/modelling_turntable.csv"
//! thermostat = "logs/modelling_thermostat.csv"
//!
//! [verification]
//! turntable = "logs/verification_turntable.csv"
//! thermostat = "logs/verification_thermostat.csv"
//!
//! [settings.model]
//! spread = "auto"
//! goal = "auto"
//!
//! [outputs]
//! dir = "out/SN1234"
//! ```

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::inputs::{RunInputs, RunKind};
use super::settings::Settings;
use crate::fsio::{Overwrite, WriteError, write_atomic};
pub use crate::report::html::{AcceptanceLimits, GyroInfo, LabInfo};

/// The `format` field of a job file.
pub const FORMAT: &str = "fogcal-job";
/// The version written; files of a newer version are refused.
pub const VERSION: u32 = 1;
/// Largest job file read, bytes (a job is a few kB; this guards against opening a log).
pub const MAX_BYTES: u64 = 1 << 20;

/// What a job writes, into `dir`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Outputs {
    /// The output folder (relative to the job file), created if missing.
    pub dir: PathBuf,
    /// Write the C99 source (`fogcal_model.h`, `fogcal_model.c`) in the precision of
    /// `[settings.firmware]`.
    pub c_source: bool,
    /// Write the lookup table of `[settings.firmware.lut]` into the folder `lut`
    /// (`fogcal_model.h`, `fogcal_model.c`, `fogcal_lut.csv`); a table that cannot meet
    /// its bound within its node limit fails the job.
    pub lut: bool,
    /// Write the printable calibration report (`report.html`).
    pub html: bool,
    /// Write the calibration record into the folder `record` (`calibration.bin`,
    /// `calibration_record.c`, `calibration.hex`, `vectors.csv`) with the policy of
    /// `[settings.firmware] out_of_range`.
    pub record: bool,
    /// Write the C evaluator of records into the folder `evaluator`
    /// (`fogcal_status.h`, `fogcal_eval.h`, `fogcal_eval.c`).
    pub evaluator: bool,
}

impl Default for Outputs {
    fn default() -> Self {
        Self {
            dir: PathBuf::from("out"),
            c_source: true,
            lut: false,
            html: true,
            record: false,
            evaluator: false,
        }
    }
}

/// A job file's content.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JobFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`] when written.
    pub version: u32,
    /// The gyro.
    #[serde(default)]
    pub gyro: GyroInfo,
    /// Operator and lab.
    #[serde(default)]
    pub lab: LabInfo,
    /// Acceptance limits.
    #[serde(default)]
    pub acceptance: AcceptanceLimits,
    /// The modelling run.
    #[serde(default)]
    pub modelling: RunInputs,
    /// The verification run.
    #[serde(default)]
    pub verification: RunInputs,
    /// Every stage's settings.
    #[serde(default)]
    pub settings: Settings,
    /// What is written.
    #[serde(default)]
    pub outputs: Outputs,
}

impl Default for JobFile {
    fn default() -> Self {
        Self {
            format: FORMAT.into(),
            version: VERSION,
            gyro: GyroInfo::default(),
            lab: LabInfo::default(),
            acceptance: AcceptanceLimits::default(),
            modelling: RunInputs::default(),
            verification: RunInputs::default(),
            settings: Settings::default(),
            outputs: Outputs::default(),
        }
    }
}

/// Why a job file could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The job file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is too large to be a job file.
    #[error("{}: {bytes} bytes; a job file is at most {MAX_BYTES} bytes (is this a log?)", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: u64,
    },
    /// Not TOML, or a field is wrong (the message names line, column and field).
    #[error("{}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// Another format, or a newer version.
    #[error("{}: {message}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The job could not be serialised.
    #[error("cannot write the job as TOML: {0}")]
    Serialize(#[from] toml::ser::Error),
    /// Writing failed.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// A job as loaded: its content with every path resolved against the job file's
/// folder, and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// The job file as given.
    pub path: PathBuf,
    /// The content, with resolved paths.
    pub file: JobFile,
}

impl JobFile {
    /// The report's identification and limits.
    pub fn report_meta(&self) -> crate::report::html::ReportMeta {
        crate::report::html::ReportMeta {
            gyro: self.gyro.clone(),
            lab: self.lab.clone(),
            limits: self.acceptance,
        }
    }
}

impl Job {
    /// The inputs of `run`.
    pub fn inputs(&self, run: RunKind) -> &RunInputs {
        match run {
            RunKind::Modelling => &self.file.modelling,
            RunKind::Verification => &self.file.verification,
        }
    }
}

impl JobFile {
    /// A new job with these inputs and settings, in the current format.
    pub fn new(modelling: RunInputs, verification: RunInputs, settings: Settings) -> Self {
        Self {
            modelling,
            verification,
            settings,
            ..Self::default()
        }
    }

    /// As TOML text.
    pub fn to_toml(&self) -> Result<String, JobError> {
        Ok(toml::to_string_pretty(self)?)
    }

    /// Write as TOML (never replacing a file unless `overwrite` allows it).
    pub fn save(&self, path: &Path, overwrite: Overwrite) -> Result<(), JobError> {
        Ok(write_atomic(path, self.to_toml()?.as_bytes(), overwrite)?)
    }

    /// Parse job-file text; `path` names it in messages.
    pub fn parse(text: &str, path: &Path) -> Result<Self, JobError> {
        let value: toml::Table = text.parse().map_err(|e: toml::de::Error| JobError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let format_err = |message: String| JobError::Format {
            path: path.to_path_buf(),
            message,
        };
        match value.get("format").and_then(|f| f.as_str()) {
            Some(FORMAT) => {}
            other => {
                return Err(format_err(format!(
                    "field 'format' is {other:?}; expected \"{FORMAT}\" (is this a fogcal job file?)"
                )));
            }
        }
        match value.get("version").and_then(|v| v.as_integer()) {
            Some(v) if (1..=i64::from(VERSION)).contains(&v) => {}
            other => {
                return Err(format_err(format!(
                    "job file version {other:?}; this fogcal reads versions 1 to {VERSION} \
                     (upgrade fogcal)"
                )));
            }
        }
        toml::from_str(text).map_err(|e| JobError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Read and check a job file, and resolve its paths against its folder.
    pub fn load(path: &Path) -> Result<Job, JobError> {
        let read_err = |source| JobError::Read {
            path: path.to_path_buf(),
            source,
        };
        let meta = std::fs::metadata(path).map_err(read_err)?;
        if meta.len() > MAX_BYTES {
            return Err(JobError::TooLarge {
                path: path.to_path_buf(),
                bytes: meta.len(),
            });
        }
        let text = std::fs::read_to_string(path).map_err(read_err)?;
        let mut file = Self::parse(&text, path)?;
        let base = path.parent().unwrap_or(Path::new(""));
        file.modelling = file.modelling.resolved(base);
        file.verification = file.verification.resolved(base);
        file.outputs.dir = base.join(&file.outputs.dir);
        Ok(Job {
            path: path.to_path_buf(),
            file,
        })
    }

    /// This job with every path made relative to `base` where the two share a folder
    /// (for writing a job file into `base`); other paths are kept absolute.
    pub fn relative_to(&self, base: &Path) -> Self {
        let rel = |p: &Path| -> PathBuf {
            let abs = absolute(p);
            relative_path(&abs, &absolute(base)).unwrap_or(abs)
        };
        let mut out = self.clone();
        for run in [&mut out.modelling, &mut out.verification] {
            run.turntable = run.turntable.as_deref().map(rel);
            run.thermostat = run.thermostat.as_deref().map(rel);
        }
        out.outputs.dir = rel(&self.outputs.dir);
        out
    }
}

fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}

/// `path` relative to `base` (both absolute), with `..` where needed, when the two
/// share a folder below the root (`/lab/jobs` and `/lab/logs`); `None` otherwise.
fn relative_path(path: &Path, base: &Path) -> Option<PathBuf> {
    use std::path::Component;
    let (p, b): (Vec<_>, Vec<_>) = (path.components().collect(), base.components().collect());
    let common = p.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let shared_folder = p[..common]
        .iter()
        .any(|c| matches!(c, Component::Normal(_)));
    if !shared_folder {
        return None;
    }
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &p[common..] {
        out.push(c);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::Setting;

    #[test]
    fn a_job_written_as_toml_reads_back_identical() {
        let mut job = JobFile::default();
        job.gyro.serial = "SN 1234".into();
        job.modelling.turntable = Some("logs/m.csv".into());
        job.settings.model.spread = Setting::Auto;
        job.settings.model.max_neurons = Some(40);
        job.acceptance.verification_rms_dps = Some(0.1);
        let text = job.to_toml().unwrap();
        assert_eq!(JobFile::parse(&text, Path::new("j.toml")).unwrap(), job);
        assert!(text.contains("spread = \"auto\""), "{text}");
    }

    #[test]
    fn a_minimal_job_takes_every_default() {
        let text = "format = \"fogcal-job\"\nversion = 1\n[modelling]\nturntable = \"m.csv\"\n";
        let job = JobFile::parse(text, Path::new("j.toml")).unwrap();
        assert_eq!(job.settings, Settings::default());
        assert_eq!(job.outputs, Outputs::default());
    }

    #[test]
    fn refuses_another_format_a_newer_version_and_an_unknown_field_naming_the_line() {
        let p = Path::new("j.toml");
        let e = JobFile::parse("format = \"fogcal-model\"\nversion = 1\n", p).unwrap_err();
        assert!(e.to_string().contains("expected \"fogcal-job\""), "{e}");
        let e = JobFile::parse("format = \"fogcal-job\"\nversion = 9\n", p).unwrap_err();
        assert!(e.to_string().contains("upgrade fogcal"), "{e}");
        let text = "format = \"fogcal-job\"\nversion = 1\n[settings.model]\nsprad = 1.0\n";
        let e = JobFile::parse(text, p).unwrap_err().to_string();
        assert!(e.contains("line 4") && e.contains("sprad"), "{e}");
    }

    #[test]
    fn paths_are_resolved_against_the_job_files_folder_and_written_relative_to_it() {
        let dir = tempfile::tempdir().unwrap();
        let mut job = JobFile::default();
        job.modelling.turntable = Some(dir.path().join("logs/m.csv"));
        job.outputs.dir = dir.path().join("out/SN1");
        let rel = job.relative_to(dir.path());
        assert_eq!(rel.modelling.turntable, Some(PathBuf::from("logs/m.csv")));
        let path = dir.path().join("job.toml");
        rel.save(&path, Overwrite::Refuse).unwrap();
        let loaded = JobFile::load(&path).unwrap();
        assert_eq!(
            loaded.file.modelling.turntable,
            Some(dir.path().join("logs/m.csv"))
        );
        assert_eq!(loaded.file.outputs.dir, dir.path().join("out/SN1"));
    }
}
