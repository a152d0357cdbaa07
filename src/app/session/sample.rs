//! The bundled sample session (`sample_data/`, from fogcal's simulator of the paper's
//! experiment), embedded in the binary so the workbench opens worked through without
//! any file.

use crate::import::LogSource;

use super::spec::{RunSpec, SourceSpec};

/// The embedded logs: name (as in `sample_data/`) and content.
const FILES: [(&str, &[u8]); 4] = [
    (
        "modelling_turntable.csv",
        include_bytes!("../../../sample_data/modelling_turntable.csv"),
    ),
    (
        "modelling_thermostat.csv",
        include_bytes!("../../../sample_data/modelling_thermostat.csv"),
    ),
    (
        "verification_turntable.csv",
        include_bytes!("../../../sample_data/verification_turntable.csv"),
    ),
    (
        "verification_thermostat.csv",
        include_bytes!("../../../sample_data/verification_thermostat.csv"),
    ),
];

/// The name a sample log is shown under: `sample_data/<name>`.
pub fn display_name(name: &str) -> String {
    format!("sample_data/{name}")
}

/// The content of an embedded sample log.
pub fn bytes(name: &str) -> Option<&'static [u8]> {
    FILES.iter().find(|(n, _)| *n == name).map(|(_, b)| *b)
}

/// The library source of an embedded sample log.
pub fn source(name: &str) -> anyhow::Result<LogSource> {
    let bytes = bytes(name).ok_or_else(|| {
        anyhow::anyhow!(
            "'{name}' is not a log of the bundled sample session (known: {})",
            FILES.map(|(n, _)| n).join(", ")
        )
    })?;
    Ok(LogSource::bytes(display_name(name), bytes))
}

/// The sample session's two runs, with their columns left to the guess.
pub fn runs() -> [RunSpec; 2] {
    let run = |prefix: &str| RunSpec {
        turntable: Some(SourceSpec::Sample(format!("{prefix}_turntable.csv"))),
        thermostat: Some(SourceSpec::Sample(format!("{prefix}_thermostat.csv"))),
        ..RunSpec::default()
    };
    [run("modelling"), run("verification")]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sample_log_is_embedded_and_opens() {
        for run in runs() {
            for s in [run.turntable, run.thermostat].into_iter().flatten() {
                assert!(s.open().is_ok(), "{s:?}");
            }
        }
        assert!(source("nonexistent.csv").is_err());
    }
}
