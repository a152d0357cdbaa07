//! The session file: everything needed to redo a calibration session — each log's
//! source with its SHA-256, the column mappings, the plateau, nominal, split and model
//! settings — as JSON, to save and reopen.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::settings::{ModelSettings, NominalChoice, SplitSettings};
use super::spec::{RunSpec, SourceSpec};
use crate::fsio::{Overwrite, write_atomic};
use crate::points::PlateauOptions;

/// The `format` field of a session file.
pub const FORMAT: &str = "fogcal-session";
/// The version written; files of a newer version are refused.
pub const VERSION: u32 = 1;
/// Largest session file read, bytes (a session is a few kB; this guards against
/// opening a log by mistake).
pub const MAX_BYTES: u64 = 4 << 20;

/// A log's source and the SHA-256 of its bytes when the session was saved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecordedLog {
    /// Where it came from.
    pub source: SourceSpec,
    /// Lowercase hex SHA-256, when the log had been imported.
    pub sha256: Option<String>,
}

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

/// The whole session file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SessionFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`] when written.
    pub version: u32,
    /// The fogcal version that wrote it.
    pub fogcal_version: String,
    /// Modelling run, then verification run.
    pub runs: [RecordedRun; 2],
    /// Plateau detection.
    pub plateau: PlateauOptions,
    /// K0/u0 source.
    pub nominal: NominalChoice,
    /// The split.
    pub split: SplitSettings,
    /// The RBF settings.
    pub model: ModelSettings,
}

impl SessionFile {
    /// Serialise as pretty JSON and write atomically (never replacing a file unless
    /// `overwrite` allows it).
    pub fn save(&self, path: &Path, overwrite: Overwrite) -> anyhow::Result<()> {
        let json = serde_json::to_vec_pretty(self)?;
        Ok(write_atomic(path, &json, overwrite)?)
    }

    /// Read and check a session file: size, JSON, format name and version.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let shown = path.display();
        let meta =
            std::fs::metadata(path).map_err(|e| anyhow::anyhow!("{shown}: cannot read: {e}"))?;
        if meta.len() > MAX_BYTES {
            anyhow::bail!(
                "{shown}: {} bytes; a session file is at most {MAX_BYTES} bytes — is this a log?",
                meta.len()
            );
        }
        let bytes =
            std::fs::read(path).map_err(|e| anyhow::anyhow!("{shown}: cannot read: {e}"))?;
        let head: serde_json::Value = serde_json::from_slice(&bytes).map_err(|e| {
            anyhow::anyhow!(
                "{shown}: line {}, column {}: not a fogcal session file (invalid JSON: {e})",
                e.line(),
                e.column()
            )
        })?;
        let format = head.get("format").and_then(|f| f.as_str());
        if format != Some(FORMAT) {
            anyhow::bail!("{shown}: field 'format' is {format:?}; expected \"{FORMAT}\"");
        }
        let version = head.get("version").and_then(|v| v.as_u64());
        if version.is_none_or(|v| v > u64::from(VERSION)) {
            anyhow::bail!(
                "{shown}: session file version {version:?}; this fogcal reads version {VERSION} (upgrade fogcal)"
            );
        }
        serde_json::from_value(head).map_err(|e| anyhow::anyhow!("{shown}: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn session() -> SessionFile {
        SessionFile {
            format: FORMAT.into(),
            version: VERSION,
            fogcal_version: "test".into(),
            runs: Default::default(),
            plateau: PlateauOptions::default(),
            nominal: NominalChoice::DataSheet {
                k0_v_per_dps: 8.4e-3,
                u0_v: 0.0126,
            },
            split: SplitSettings::default(),
            model: ModelSettings::default(),
        }
    }

    #[test]
    fn a_saved_session_reopens_identical() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.json");
        let mut s = session();
        s.runs[0].spec.turntable = Some(SourceSpec::File("/lab/run1.csv".into()));
        s.runs[0].turntable_sha256 = Some("ab".repeat(32));
        s.save(&p, Overwrite::Refuse).unwrap();
        assert_eq!(SessionFile::load(&p).unwrap(), s);
        assert!(
            s.save(&p, Overwrite::Refuse).is_err(),
            "must not overwrite without asking"
        );
    }

    #[test]
    fn refuses_a_file_of_another_format_or_a_newer_version() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.json");
        std::fs::write(&p, r#"{"format":"fogcal-model","version":1}"#).unwrap();
        assert!(
            SessionFile::load(&p)
                .unwrap_err()
                .to_string()
                .contains("format")
        );
        std::fs::write(&p, r#"{"format":"fogcal-session","version":99}"#).unwrap();
        assert!(
            SessionFile::load(&p)
                .unwrap_err()
                .to_string()
                .contains("version")
        );
        std::fs::write(&p, "time,rate\n1,2\n").unwrap();
        assert!(
            SessionFile::load(&p)
                .unwrap_err()
                .to_string()
                .contains("line 1")
        );
    }
}
