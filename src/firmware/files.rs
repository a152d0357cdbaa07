//! The files of `fogcal export --format record` and `--format evaluator`, each
//! format declared once ([`RECORD_FILES`], [`EVALUATOR_FILES`]) for the command line,
//! the job outputs and the workbench.

use crate::model_file::export_c::ExportError;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::build::{BuildError, Built, build};
use super::hex::{HexError, intel_hex};
use super::policy::OutOfRange;
use super::record::model_id_hex;
use super::vectors::vectors_csv;
use crate::fsio::{Overwrite, WriteError, ensure_writable, write_atomic};
use crate::model_file::{CalibrationModel, TemperatureKind};

/// The record's files: the bytes, the same bytes as a C array, Intel HEX, vectors.
pub const RECORD_FILES: [&str; 4] = [
    "calibration.bin",
    "calibration_record.c",
    "calibration.hex",
    "vectors.csv",
];

/// The evaluator's files.
pub const EVALUATOR_FILES: [&str; 3] = ["fogcal_status.h", "fogcal_eval.h", "fogcal_eval.c"];

/// `fogcal_status.h` as shipped (the version filled in at write time).
pub const STATUS_H: &str = include_str!("c/fogcal_status.h");
/// `fogcal_eval.h`.
pub const EVAL_H: &str = include_str!("c/fogcal_eval.h");
/// `fogcal_eval.c`.
pub const EVAL_C: &str = include_str!("c/fogcal_eval.c");

/// Why firmware files could not be written.
#[derive(Debug, thiserror::Error)]
pub enum FilesError {
    /// The output directory could not be created.
    #[error(transparent)]
    Dir(#[from] ExportError),
    /// A file exists and may not be replaced, or could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The model does not fit a record.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The HEX address is out of range.
    #[error(transparent)]
    Hex(#[from] HexError),
}

/// Settings of `--format record`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RecordOptions {
    /// Overrides the model file's out-of-range policy.
    pub out_of_range: Option<OutOfRange>,
    /// Start address of `calibration.hex`.
    pub hex_address: u64,
}

/// The evaluator's sources with this fogcal's version in their comments.
pub fn evaluator_sources() -> [(&'static str, String); 3] {
    let v = env!("CARGO_PKG_VERSION");
    let fill = |s: &str| s.replace("FOGCAL_VERSION_TEXT", v);
    [
        (EVALUATOR_FILES[0], fill(STATUS_H)),
        (EVALUATOR_FILES[1], fill(EVAL_H)),
        (EVALUATOR_FILES[2], fill(EVAL_C)),
    ]
}

fn prepare(dir: &Path, names: &[&str], overwrite: Overwrite) -> Result<Vec<PathBuf>, FilesError> {
    std::fs::create_dir_all(dir).map_err(|source| ExportError::CreateDir {
        dir: dir.to_path_buf(),
        source,
    })?;
    let paths: Vec<PathBuf> = names.iter().map(|n| dir.join(n)).collect();
    for p in &paths {
        ensure_writable(p, overwrite)?;
    }
    Ok(paths)
}

/// Write the evaluator into `dir`; the paths written.
pub fn write_evaluator(dir: &Path, overwrite: Overwrite) -> Result<Vec<PathBuf>, FilesError> {
    let paths = prepare(dir, &EVALUATOR_FILES, overwrite)?;
    for (p, (_, text)) in paths.iter().zip(evaluator_sources()) {
        write_atomic(p, text.as_bytes(), overwrite)?;
    }
    Ok(paths)
}

/// The temperature to feed, for comments and summaries.
pub fn temperature_text(t: Option<TemperatureKind>) -> &'static str {
    match t {
        Some(TemperatureKind::Gyro) => "the gyro's own temperature sensor",
        Some(TemperatureKind::Chamber) => "the thermal chamber's temperature",
        None => "not recorded in the model file",
    }
}

/// `calibration_record.c`: the bytes as a C array.
pub fn record_c(built: &Built, bytes: &[u8]) -> String {
    let id = &built.record.identity;
    let mut s = String::new();
    let _ = write!(
        s,
        "/* fogcal calibration record, {} bytes: model id {}, serial \"{}\", fogcal {}.\n \
         * Temperature input: {}.\n \
         * Open with fogcal_record_open(fogcal_calibration_record, \
         fogcal_calibration_record_len, &rec) (fogcal_eval.h). */\n\
         #include <stddef.h>\n\n\
         extern const unsigned char fogcal_calibration_record[{}];\n\
         extern const size_t fogcal_calibration_record_len;\n\n\
         const unsigned char fogcal_calibration_record[{}] = {{",
        bytes.len(),
        model_id_hex(&built.record.model_id()),
        // A serial cannot end the comment early.
        id.serial.escape_default().to_string().replace("*/", "*\\/"),
        env!("CARGO_PKG_VERSION"),
        temperature_text(id.temperature),
        bytes.len(),
        bytes.len()
    );
    for (k, b) in bytes.iter().enumerate() {
        if k % 12 == 0 {
            s.push_str("\n   ");
        }
        let _ = write!(s, " 0x{b:02x},");
    }
    let _ = writeln!(
        s,
        "\n}};\nconst size_t fogcal_calibration_record_len = sizeof fogcal_calibration_record;"
    );
    s
}

/// Build the record of `model` and write [`RECORD_FILES`] into `dir`.
pub fn write_record(
    model: &CalibrationModel,
    dir: &Path,
    options: RecordOptions,
    overwrite: Overwrite,
) -> Result<(Built, Vec<PathBuf>), FilesError> {
    let built = build(model, options.out_of_range)?;
    let bytes = built.record.to_bytes();
    let hex = intel_hex(&bytes, options.hex_address)?;
    let paths = prepare(dir, &RECORD_FILES, overwrite)?;
    let c = record_c(&built, &bytes);
    let v = vectors_csv(&built.record.eval);
    for (p, content) in paths
        .iter()
        .zip([&bytes[..], c.as_bytes(), hex.as_bytes(), v.as_bytes()])
    {
        write_atomic(p, content, overwrite)?;
    }
    Ok((built, paths))
}
