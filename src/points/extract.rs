//! From lab logs to calibration points in one pass: import the turntable log (with the
//! thermostat log joined by time when needed) and segment it into plateaus.

use std::path::PathBuf;

use crate::import::{
    ImportError, ImportSummary, LogSource, Span, ThermostatMapping, TurntableMapping,
    read_thermostat_from, stream_turntable,
};
use crate::location::Location;
use crate::progress::{CancelToken, Progress};

use super::{CalibrationPoint, PlateauDetector, PlateauParams};

/// The logs of one run and how to read them.
#[derive(Clone, Debug)]
pub struct ExtractInput<'a> {
    /// The turntable log.
    pub turntable: &'a LogSource,
    /// Its column mapping (`Default` guesses every column).
    pub turntable_mapping: &'a TurntableMapping,
    /// The thermostat log, when temperatures should come from the chamber.
    pub thermostat: Option<&'a LogSource>,
    /// Its column mapping.
    pub thermostat_mapping: &'a ThermostatMapping,
}

/// What a thermostat log contributed.
#[derive(Clone, Debug, PartialEq)]
pub struct ThermostatSummary {
    /// The file, as named in messages.
    pub file: PathBuf,
    /// Samples read.
    pub rows: usize,
    /// First and last time stamps, s.
    pub span: Span,
}

/// What an extraction read and found.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtractSummary {
    /// The turntable import.
    pub import: ImportSummary,
    /// The thermostat log, when one was given.
    pub thermostat: Option<ThermostatSummary>,
    /// Plateaus found (= points).
    pub plateaus: u64,
    /// Plateaus dropped as shorter than the minimum dwell.
    pub rejected_short: u64,
    /// Points whose temperature span exceeded the tolerance (`temp_stable == false`).
    pub unstable: usize,
}

/// Calibration points and how they were obtained.
#[derive(Clone, Debug, PartialEq)]
pub struct Extraction {
    /// One point per plateau, in time order.
    pub points: Vec<CalibrationPoint>,
    /// Counts and provenance.
    pub summary: ExtractSummary,
}

/// Why no points could be extracted.
#[derive(Debug, thiserror::Error)]
pub enum ExtractError {
    /// A log could not be read.
    #[error(transparent)]
    Import(#[from] ImportError),
    /// The log was read but holds no plateau long enough.
    #[error(
        "{file}: no rate plateaus found in {rows} rows ({rejected_short} too short); expected the \
         table to dwell at each rate for the settle time plus the minimum dwell \
         (check --settle-s, --min-dwell-s and --rate-tol-dps)"
    )]
    NoPlateaus {
        /// The turntable log.
        file: Location,
        /// Rows read.
        rows: u64,
        /// Plateaus dropped as too short.
        rejected_short: u64,
    },
}

/// Import `input` and return one calibration point per plateau (see
/// [`PlateauDetector`]). `progress` reports bytes of the turntable log read; `cancel`
/// stops the work with [`ImportError::Cancelled`]. Nothing partial is returned: any
/// bad row is an error.
pub fn extract_points(
    input: &ExtractInput<'_>,
    params: PlateauParams,
    progress: &mut dyn FnMut(Progress),
    cancel: &CancelToken,
) -> Result<Extraction, ExtractError> {
    let thermostat = input
        .thermostat
        .map(|source| read_thermostat_from(source, input.thermostat_mapping))
        .transpose()?;
    let mut detector = PlateauDetector::new(params);
    let mut points = Vec::new();
    let import = stream_turntable(
        input.turntable,
        input.turntable_mapping,
        thermostat.as_ref(),
        progress,
        cancel,
        &mut |s| points.extend(detector.push(s)),
    )?;
    points.extend(detector.finish());
    if points.is_empty() {
        return Err(ExtractError::NoPlateaus {
            file: Location::file(&import.file),
            rows: import.rows,
            rejected_short: detector.rejected_short(),
        });
    }
    let unstable = points.iter().filter(|p| !p.temp_stable).count();
    Ok(Extraction {
        summary: ExtractSummary {
            thermostat: thermostat.map(|t| ThermostatSummary {
                file: t.file.clone(),
                rows: t.len(),
                span: t.span(),
            }),
            import,
            plateaus: detector.plateaus(),
            rejected_short: detector.rejected_short(),
            unstable,
        },
        points,
    })
}
