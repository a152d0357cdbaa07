//! The workbench's session as it is saved and reopened: each run's logs (a file, or a
//! log of the embedded sample) with their SHA-256 and column mapping, and every
//! stage's settings. On disk it is the library's job file (TOML, `fogcal run` runs
//! it); between runs of the workbench it is kept in eframe's storage.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::sample;
use super::spec::{RunKind, RunSpec, SourceSpec};
use crate::fsio::{Overwrite, write_atomic};
use crate::session::{Job, JobFile, RunInputs, Settings};

/// A run as recorded.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RecordedRun {
    /// The logs and column mappings.
    pub spec: RunSpec,
    /// SHA-256 of the turntable log.
    pub turntable_sha256: Option<String>,
    /// SHA-256 of the thermostat log.
    pub thermostat_sha256: Option<String>,
}

/// The workbench's session: the runs and every stage's settings.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SessionFile {
    /// Modelling run, then verification run.
    pub runs: [RecordedRun; 2],
    /// Every stage's settings.
    pub settings: Settings,
    /// The job's record fields (gyro, lab, acceptance, outputs) as last opened, kept
    /// when the session is saved again.
    pub record: Option<JobFile>,
}

impl SessionFile {
    /// The job file of this session, to be written into `dir`: file paths relative to
    /// it; a log of the embedded sample session is written into `dir` first (unless a
    /// file of that name is there already), so that the job runs anywhere.
    pub fn to_job(&self, dir: &Path) -> anyhow::Result<JobFile> {
        let mut runs = Vec::new();
        for run in &self.runs {
            let path = |source: &Option<SourceSpec>| -> anyhow::Result<Option<PathBuf>> {
                match source {
                    None => Ok(None),
                    Some(SourceSpec::File(p)) => Ok(Some(p.clone())),
                    Some(SourceSpec::Sample(name)) => {
                        let bytes = sample::bytes(name).ok_or_else(|| {
                            anyhow::anyhow!("'{name}' is not a log of the bundled sample session")
                        })?;
                        let p = dir.join(name);
                        if !p.exists() {
                            write_atomic(&p, bytes, Overwrite::Refuse)?;
                        }
                        Ok(Some(p))
                    }
                }
            };
            runs.push(RunInputs {
                turntable: path(&run.spec.turntable)?,
                thermostat: path(&run.spec.thermostat)?,
                import: run.spec.settings.clone(),
            });
        }
        let verification = runs.pop().unwrap_or_default();
        let modelling = runs.pop().unwrap_or_default();
        let mut job = self.record.clone().unwrap_or_default();
        job.modelling = modelling;
        job.verification = verification;
        job.settings = self.settings.clone();
        Ok(job.relative_to(dir))
    }

    /// Save as a job file at `path`.
    pub fn save(&self, path: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        crate::fsio::ensure_writable(path, overwrite)?;
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        Ok(self.to_job(dir)?.save(path, overwrite)?)
    }

    /// The session of a loaded job (paths already resolved against its folder).
    pub fn from_job(job: &Job) -> Self {
        let run = |r: RunKind| {
            let inputs = job.inputs(r);
            let spec = RunSpec {
                turntable: inputs.turntable.clone().map(SourceSpec::File),
                thermostat: inputs.thermostat.clone().map(SourceSpec::File),
                settings: inputs.import.clone(),
            };
            RecordedRun {
                spec,
                ..RecordedRun::default()
            }
        };
        Self {
            runs: [run(RunKind::Modelling), run(RunKind::Verification)],
            settings: job.file.settings.clone(),
            record: Some(job.file.clone()),
        }
    }

    /// Open a job file. A session file of an earlier fogcal (JSON) is refused with a
    /// message saying what to do.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let head = std::fs::read(path)
            .map(|b| b.iter().copied().take(4096).collect::<Vec<u8>>())
            .map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", path.display()))?;
        let text = String::from_utf8_lossy(&head);
        if text.trim_start().starts_with('{') && text.contains("\"fogcal-session\"") {
            anyhow::bail!(
                "{}: a session file of an earlier fogcal (JSON); fogcal now saves sessions as \
                 job files (TOML). Import its logs again (their paths are in its \"runs\" \
                 field) and save the session: the job file then opens here and runs with \
                 `fogcal run`",
                path.display()
            );
        }
        Ok(Self::from_job(&JobFile::load(path)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_saved_session_reopens_with_the_same_files_and_settings() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("job.toml");
        let mut s = SessionFile::default();
        s.runs[0].spec.turntable = Some(SourceSpec::File(dir.path().join("run1.csv")));
        s.settings.model.goal = crate::report::Setting::Auto;
        s.save(&p, Overwrite::Refuse).unwrap();
        let back = SessionFile::load(&p).unwrap();
        assert_eq!(back.runs[0].spec.turntable, s.runs[0].spec.turntable);
        assert_eq!(back.settings, s.settings);
        assert!(
            s.save(&p, Overwrite::Refuse).is_err(),
            "must not overwrite without asking"
        );
    }

    #[test]
    fn the_bundled_sample_is_written_beside_the_job_so_that_it_runs_anywhere() {
        let dir = tempfile::tempdir().unwrap();
        let mut s = SessionFile::default();
        for (k, spec) in sample::runs().into_iter().enumerate() {
            s.runs[k].spec = spec;
        }
        let job = s.to_job(dir.path()).unwrap();
        assert_eq!(
            job.modelling.turntable,
            Some(PathBuf::from("modelling_turntable.csv"))
        );
        assert!(dir.path().join("verification_thermostat.csv").exists());
    }

    #[test]
    fn an_old_json_session_file_gets_a_message_saying_what_to_do() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.json");
        std::fs::write(&p, r#"{"format":"fogcal-session","version":1}"#).unwrap();
        let e = SessionFile::load(&p).unwrap_err().to_string();
        assert!(
            e.contains("earlier fogcal") && e.contains("job file"),
            "{e}"
        );
    }
}
