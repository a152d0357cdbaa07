//! A calibration record as what `fogcal apply` compensates with: each row gets the
//! rate the C evaluator gives (float32, the record's out-of-range policy), so a
//! record read back from a unit can be checked against recorded data.

use std::path::{Path, PathBuf};

use super::eval::eval;
use super::layout::MAGIC;
use super::reader::RecordError;
use super::record::Record;
use crate::apply::{Compensator, RANGE_MARGIN_FRACTION};
use crate::model_file::{Estimate, TemperatureInput};

/// Largest record file read, bytes (a record of the most neurons is about 50 kB).
pub const MAX_RECORD_FILE_BYTES: u64 = 1 << 20;

/// Why a record file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum RecordFileError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is larger than any record.
    #[error("{}: {bytes} bytes; a calibration record has at most {MAX_RECORD_FILE_BYTES}", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: u64,
    },
    /// The bytes are not a valid record.
    #[error("{}: not a valid calibration record: {source}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        source: RecordError,
    },
}

/// Whether the file at `path` starts with the record magic `FOGC`.
pub fn is_record_file(path: &Path) -> bool {
    use std::io::Read as _;
    let mut magic = [0u8; 4];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut magic))
        .is_ok_and(|()| magic == MAGIC)
}

/// A checked record and its bytes.
#[derive(Clone, Debug)]
pub struct RecordModel {
    /// The record.
    pub record: Record,
    /// Its bytes as read.
    pub bytes: Vec<u8>,
}

impl RecordModel {
    /// Read and check the record at `path`.
    pub fn load(path: &Path) -> Result<Self, RecordFileError> {
        let io = |source| RecordFileError::Io {
            path: path.to_path_buf(),
            source,
        };
        let bytes_len = std::fs::metadata(path).map_err(io)?.len();
        if bytes_len > MAX_RECORD_FILE_BYTES {
            return Err(RecordFileError::TooLarge {
                path: path.to_path_buf(),
                bytes: bytes_len,
            });
        }
        let bytes = std::fs::read(path).map_err(io)?;
        let record = Record::parse(&bytes).map_err(|source| RecordFileError::Invalid {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Self { record, bytes })
    }
}

impl Compensator for RecordModel {
    /// ω̂ and its status as `fogcal_eval` gives them (float32, the record's policy);
    /// ω_c = (u − u0)/K0 in float32; Δω̂ = ω̂ − ω_c.
    fn estimate(&self, voltage_v: f64, temperature_c: f64) -> Estimate {
        let e = &self.record.eval;
        let (u, t) = (voltage_v as f32, temperature_c as f32);
        let (rate, _) = eval::<false>(e, u, t);
        let omega_c = (u - e.u0) / e.k0;
        Estimate {
            omega_c_dps: f64::from(omega_c),
            delta_omega_est_dps: f64::from(rate) - f64::from(omega_c),
            rate_est_dps: f64::from(rate),
        }
    }

    /// The in-range box narrowed back by [`RANGE_MARGIN_FRACTION`] of the span.
    fn modelling_range(&self) -> [f64; 4] {
        let r = self.record.eval.range.map(f64::from);
        let inner = |lo: f64, hi: f64| {
            let m = RANGE_MARGIN_FRACTION * (hi - lo) / (1.0 + 2.0 * RANGE_MARGIN_FRACTION);
            [lo + m, hi - m]
        };
        let [u0, u1] = inner(r[0], r[1]);
        let [t0, t1] = inner(r[2], r[3]);
        [u0, u1, t0, t1]
    }

    /// The record names the source, not the column: the importer's usual column.
    fn temperature(&self) -> Option<TemperatureInput> {
        self.record
            .identity
            .temperature
            .map(|source| TemperatureInput {
                source,
                column: String::new(),
            })
    }
}
