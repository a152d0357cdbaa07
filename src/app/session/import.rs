//! Importing one run (thermostat log, then the turntable log streamed) on a worker,
//! keeping the samples in memory for the raw-log plot and for re-segmentation when
//! the plateau settings change.

use sha2::{Digest, Sha256};

use crate::import::{
    FilePreview, ImportSummary, ThermostatLog, TurntableSample, preview, read_thermostat_from,
    stream_turntable,
};
use crate::progress::CancelToken;

use super::spec::{LogKind, RunSpec, SourceSpec};
use crate::app::worker::Reporter;

/// Rows shown in the column-mapping view.
pub const PREVIEW_ROWS: usize = 8;

/// A run as imported: what was read, the samples, and the SHA-256 of each input.
#[derive(Clone, Debug)]
pub struct ImportedRun {
    /// The logs and mapping it was imported from.
    pub spec: RunSpec,
    /// What the turntable import read (columns used, rows, span, temperature source,
    /// skipped rows and warnings).
    pub summary: ImportSummary,
    /// The thermostat log, when one was given.
    pub thermostat: Option<ThermostatLog>,
    /// Every sample of the turntable log, in file order.
    pub samples: Vec<TurntableSample>,
    /// The sample times, s (a copy of `samples[i].time_s`, for plotting by slice).
    pub times_s: Vec<f64>,
    /// Time spans of the log's sweeps, s: runs of samples with no pause longer than
    /// [`SWEEP_GAP_S`] (one per chamber temperature in a session like the paper's).
    pub sweeps: Vec<(f64, f64)>,
    /// SHA-256 of the turntable log's bytes, lowercase hex.
    pub turntable_sha256: String,
    /// SHA-256 of the thermostat log's bytes, lowercase hex.
    pub thermostat_sha256: Option<String>,
}

/// Import a run: read the thermostat log (if any), then stream the turntable log.
/// Reports progress in bytes of the turntable log; stops with an error when cancelled.
pub fn import_run(
    spec: RunSpec,
    reporter: &Reporter,
    cancel: &CancelToken,
) -> anyhow::Result<ImportedRun> {
    let turntable = spec.turntable.as_ref().ok_or_else(|| {
        anyhow::anyhow!("no turntable log chosen: pick, drop or type the path of one")
    })?;
    let thermostat = match &spec.thermostat {
        Some(s) => {
            reporter.message(format!("reading {}", s.display()));
            Some(read_thermostat_from(&s.open()?, &spec.settings)?)
        }
        None => None,
    };
    reporter.message(format!("reading {}", turntable.display()));
    let source = turntable.open()?;
    let mut samples = Vec::new();
    let summary = stream_turntable(
        &source,
        &spec.settings,
        thermostat.as_ref(),
        &mut |p| reporter.progress(p),
        cancel,
        &mut |s| samples.push(*s),
    )?;
    reporter.message("checking file hashes");
    let turntable_sha256 = sha256_of(turntable)?;
    let thermostat_sha256 = spec.thermostat.as_ref().map(sha256_of).transpose()?;
    let times_s: Vec<f64> = samples.iter().map(|s| s.time_s).collect();
    let sweeps = sweeps(&times_s);
    Ok(ImportedRun {
        spec,
        summary,
        thermostat,
        samples,
        times_s,
        sweeps,
        turntable_sha256,
        thermostat_sha256,
    })
}

/// A pause in a turntable log longer than this separates two sweeps, s.
pub const SWEEP_GAP_S: f64 = 60.0;

/// The spans of the runs of `times_s` without a pause longer than [`SWEEP_GAP_S`].
pub fn sweeps(times_s: &[f64]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for &t in times_s {
        match out.last_mut() {
            Some(last) if t - last.1 <= SWEEP_GAP_S => last.1 = t,
            _ => out.push((t, t)),
        }
    }
    out
}

/// The first rows of one log of a run with the guessed column roles.
pub fn preview_log(spec: &RunSpec, log: LogKind) -> Option<anyhow::Result<FilePreview>> {
    let source = spec.source(log)?;
    Some(
        source
            .open()
            .and_then(|s| preview(&s, PREVIEW_ROWS, spec.unused(log)).map_err(Into::into)),
    )
}

/// SHA-256 of a log's bytes, lowercase hex (recorded in the session file so a reopened
/// session can tell when a file changed).
pub fn sha256_of(source: &SourceSpec) -> anyhow::Result<String> {
    let digest = match source {
        SourceSpec::File(p) => {
            use std::io::Read;
            let err = |e| anyhow::anyhow!("{}: cannot read: {e}", p.display());
            let mut file = std::fs::File::open(p).map_err(err)?;
            let mut h = Sha256::new();
            let mut buf = vec![0u8; 1 << 16];
            loop {
                let n = file.read(&mut buf).map_err(err)?;
                if n == 0 {
                    break;
                }
                h.update(&buf[..n]);
            }
            h.finalize()
        }
        SourceSpec::Sample(name) => Sha256::digest(super::sample::bytes(name).unwrap_or_default()),
    };
    Ok(digest.iter().map(|b| format!("{b:02x}")).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_pause_starts_a_new_sweep() {
        let t = [0.0, 1.0, 2.0, 500.0, 501.0, 502.5];
        assert_eq!(sweeps(&t), vec![(0.0, 2.0), (500.0, 502.5)]);
        assert!(sweeps(&[]).is_empty());
    }
}
