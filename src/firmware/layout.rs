//! The byte layout of a calibration record, schema version 1 (the README's table).
//!
//! Integers are little-endian `u16`/`u32`, reals IEEE-754 binary32 little-endian.
//! A fixed 64-byte header (identity, no number the evaluator uses) is followed by the
//! evaluator block (every number the evaluator uses, hashed into the model id), the
//! four check vectors and the CRC-32 over everything before it.

/// `FOGC` in ASCII, bytes 0–3.
pub const MAGIC: [u8; 4] = *b"FOGC";
/// The schema version this fogcal writes and reads.
pub const VERSION: u16 = 1;
/// Bytes of the fixed header; the evaluator block starts here.
pub const HEADER_LEN: usize = 64;
/// Bytes of the serial field (UTF-8, NUL-padded; at most this many bytes).
pub const SERIAL_LEN: usize = 16;
/// Largest trend degree a record holds.
pub const MAX_TREND_DEGREE: usize = 12;
/// Trend kind byte: no trend.
pub const TREND_NONE: u8 = 0;
/// Trend kind byte: a Chebyshev polynomial in (u, T).
pub const TREND_POLYNOMIAL: u8 = 1;
/// Trend kind byte: the inverse of the sensor equation (paper Eq. 1).
pub const TREND_PHYSICAL: u8 = 2;
/// Largest degree in T of a physical trend's u0, kd and kg.
pub const MAX_PHYSICAL_DEGREE: usize = crate::trend::MAX_PHYSICAL_DEGREE;
/// Largest network a record holds, neurons (a record is meant for an EEPROM).
pub const MAX_NEURONS: usize = 4096;
/// Check vectors in every record.
pub const VECTORS: usize = 4;
/// Bytes of one check vector: u, T, rate (f32) and status (u32).
pub const VECTOR_LEN: usize = 16;

/// Header offsets.
pub mod off {
    /// `u8[4]` magic.
    pub const MAGIC: usize = 0;
    /// `u16` schema version.
    pub const VERSION: usize = 4;
    /// `u16` header length = offset of the evaluator block.
    pub const HEADER_LEN: usize = 6;
    /// `u32` total length, CRC included.
    pub const LENGTH: usize = 8;
    /// `u8[8]` model id.
    pub const MODEL_ID: usize = 12;
    /// `u8[16]` serial.
    pub const SERIAL: usize = 20;
    /// `u32` calibration date, Unix seconds UTC.
    pub const DATE: usize = 36;
    /// `u16[3]` fogcal version major, minor, patch.
    pub const FOGCAL_VERSION: usize = 40;
    /// `u8` temperature source: 0 not recorded, 1 gyro sensor, 2 chamber.
    pub const TEMP_SOURCE: usize = 46;
    /// `u8` reserved, 0.
    pub const RESERVED_47: usize = 47;
    /// `f32` verification RMS, deg/s (NaN when not measured).
    pub const VERIFICATION_RMS: usize = 48;
    /// `f32` verification max |ω − ω̂|, deg/s (NaN when not measured).
    pub const VERIFICATION_MAX: usize = 52;
    /// `f32` float32 bound, deg/s: the check vectors' tolerance.
    pub const F32_BOUND: usize = 56;
    /// `u32` offset of the check vectors.
    pub const VECTORS: usize = 60;

    /// Evaluator block: `u8` out-of-range policy (0 clamp, 1 extrapolate, 2 nan).
    pub const POLICY: usize = 64;
    /// `u8` target: 0 error (ω̂ = ω_c + y), 1 rate (ω̂ = y).
    pub const TARGET: usize = 65;
    /// `u8` trend kind: 0 none, 1 Chebyshev polynomial, 2 physical (inverse of Eq. 1).
    pub const TREND_KIND: usize = 66;
    /// `u8` trend degree d (0 without a trend).
    pub const TREND_DEGREE: usize = 67;
    /// `u16` neurons N.
    pub const NEURONS: usize = 68;
    /// `u16` reserved, 0.
    pub const RESERVED_70: usize = 70;
    /// `f32[4]` in-range box u_lo, u_hi (V), t_lo, t_hi (°C).
    pub const RANGE: usize = 72;
    /// `f32` K0, V/(deg/s).
    pub const K0: usize = 88;
    /// `f32` u0, V.
    pub const U0: usize = 92;
    /// `f32[2]` network input offsets (u, T).
    pub const OFFSET: usize = 96;
    /// `f32[2]` network input half ranges (u, T).
    pub const HALF_RANGE: usize = 104;
    /// `f32` b², the squared neuron bias.
    pub const B2: usize = 112;
    /// `f32` output bias b2, deg/s.
    pub const OUTPUT_BIAS: usize = 116;
    /// Start of the trend (if any), then the neurons.
    pub const TREND: usize = 120;
}

/// Bytes of the trend section of `kind` and `degree`:
/// - kind 1 (polynomial): scaling `f32[4]` (u_max + u_min, u_max − u_min, T_max + T_min,
///   T_max − T_min) and (d + 1)(d + 2)/2 coefficients;
/// - kind 2 (physical): `f32[4]` (T_max + T_min, T_max − T_min, nominal K0, nominal u0;
///   K0 = 0 when the trend subtracts no nominal rate) and the d + 1 Chebyshev
///   coefficients in T of each of u0 (V), kd (V) and kg (rad per deg/s);
/// - kind 0 or any other: none.
pub fn trend_len(kind: u8, degree: usize) -> usize {
    match kind {
        TREND_POLYNOMIAL => 4 * (4 + crate::poly::term_count(degree)),
        TREND_PHYSICAL => 4 * (4 + 3 * (degree + 1)),
        _ => 0,
    }
}

/// Offset of the check vectors (= end of the evaluator block).
pub fn vectors_offset(kind: u8, degree: usize, neurons: usize) -> usize {
    off::TREND + trend_len(kind, degree) + 12 * neurons
}

/// Total record length, CRC included.
pub fn record_len(kind: u8, degree: usize, neurons: usize) -> usize {
    vectors_offset(kind, degree, neurons) + VECTORS * VECTOR_LEN + 4
}
