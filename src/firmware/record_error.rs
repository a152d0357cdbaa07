//! Why bytes are not a valid calibration record: one variant per broken rule, each
//! naming the offset and the field.

use super::layout::VERSION;

/// Why bytes are not a valid calibration record.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordError {
    /// Fewer bytes than the fixed header and the CRC.
    #[error("{len} bytes: a calibration record has at least {min} (header and CRC)")]
    TooShort {
        /// Bytes given.
        len: usize,
        /// Smallest record.
        min: usize,
    },
    /// The first 4 bytes are not `FOGC`.
    #[error(
        "offset 0: magic {found:02x?}, expected \"FOGC\" (46 4f 47 43): not a fogcal calibration record"
    )]
    BadMagic {
        /// The bytes found.
        found: [u8; 4],
    },
    /// A schema version this fogcal cannot read.
    #[error("offset 4: schema version {found}, expected {VERSION}")]
    BadVersion {
        /// The version found.
        found: u16,
    },
    /// The stored length or the header length is not the record's.
    #[error("offset {offset}: {field} = {found}, expected {expected}")]
    BadLength {
        /// Where the field is.
        offset: usize,
        /// `length`, `header_length`, `vectors_offset` or `bytes read`.
        field: &'static str,
        /// The value found.
        found: usize,
        /// What the layout requires.
        expected: usize,
    },
    /// The CRC does not match: the bytes were changed after writing.
    #[error(
        "offset {offset}: CRC-32 stored 0x{stored:08x}, computed 0x{computed:08x} over bytes \
         [0, {offset}): the record is corrupt"
    )]
    BadCrc {
        /// Where the CRC is (length − 4).
        offset: usize,
        /// The stored CRC.
        stored: u32,
        /// The CRC of the bytes.
        computed: u32,
    },
    /// The model id is not the hash of the evaluator block.
    #[error("offset 12: model id {stored} is not the SHA-256 of the evaluator block ({computed})")]
    BadModelId {
        /// Stored id, hex.
        stored: String,
        /// Computed id, hex.
        computed: String,
    },
    /// An enumerated byte has no meaning.
    #[error("offset {offset}: {field} = {found}, expected {expected}")]
    BadCode {
        /// Where the field is.
        offset: usize,
        /// The field.
        field: &'static str,
        /// The value found.
        found: u32,
        /// The values allowed.
        expected: &'static str,
    },
    /// A real is NaN or infinite, or out of its domain.
    #[error("offset {offset}: {field} = {value}, expected {expected}")]
    BadNumber {
        /// Where the number is.
        offset: usize,
        /// The field.
        field: String,
        /// The value found.
        value: f32,
        /// What it must be.
        expected: &'static str,
    },
    /// A range with its lower end above its upper end.
    #[error("offset {offset}: {field} = [{lo}, {hi}] is inverted: expected lower ≤ upper")]
    InvertedRange {
        /// Where the range is.
        offset: usize,
        /// `u range` or `T range`.
        field: &'static str,
        /// Lower end.
        lo: f32,
        /// Upper end.
        hi: f32,
    },
    /// The serial is not NUL-padded UTF-8.
    #[error("offset 20: the serial is not NUL-padded UTF-8")]
    BadSerial,
}
