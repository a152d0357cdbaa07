//! Firmware artefacts that are data, not compiled-in code: a per-gyro calibration
//! record (`calibration.bin`, with its C array, Intel HEX and test vectors) and the
//! one portable C99 evaluator that reads any record (`fogcal_eval.c`).
//!
//! - [`layout`]: the record's bytes (the README's offset table).
//! - [`build()`]: a record from a model file (float32 bound measured, neurons that
//!   cannot matter pruned, check vectors).
//! - [`Record::to_bytes`] / [`Record::parse`]: writer and checking reader.
//! - [`eval()`]: the record evaluated in `f32` as the C evaluator does.
//! - [`files`]: what `fogcal export --format record|evaluator` writes.

pub mod apply_model;
mod bound;
mod build;
mod cost;
mod crc;
mod eval;
pub mod files;
mod hex;
pub mod layout;
mod policy;
pub mod prefix;
mod reader;
mod record;
mod record_error;
mod vectors;

pub use apply_model::{RecordFileError, RecordModel, is_record_file};
pub use bound::{BOUND_MARGIN, F32Bound, GRID_MAX, GRID_SETTLED, GRID_START};
pub use build::{
    BuildError, Built, PRUNE_FRACTION, build, largest_contributions, model_id, model_id_text,
};
pub use cost::Operations;
pub use crc::crc32;
pub use eval::{eval, rate_unchecked};
pub use hex::{HexError, intel_hex};
pub use policy::{OutOfRange, RANGE_MARGIN_FRACTION, Status, in_range_box};
pub use reader::RecordError;
pub use record::{
    ChebyshevTrend, CheckVector, EvalBlock, Identity, Neuron, PhysicalTrend, Record, RecordTrend,
    model_id_hex, model_id_of,
};
pub use vectors::{VECTORS_HEADER, parse_vectors, vector_inputs, vectors_csv};
