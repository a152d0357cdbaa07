//! Reading a record back: every check the C evaluator's `fogcal_record_open` makes,
//! each failure a [`RecordError`] naming the offset and the field.

use super::crc::crc32;
use super::layout::{self, MAGIC, MAX_NEURONS, MAX_TREND_DEGREE, SERIAL_LEN, VERSION, off};
use super::policy::{OutOfRange, Status};
use super::record::{
    ChebyshevTrend, CheckVector, EvalBlock, Identity, Neuron, PhysicalTrend, Record, RecordTrend,
};
pub use super::record_error::RecordError;
use crate::model_file::{Target, TemperatureKind};

/// Little-endian reads at fixed offsets (bounds checked by the caller's length
/// check: every offset read lies below the checked length).
struct In<'a>(&'a [u8]);

impl In<'_> {
    fn u8(&self, at: usize) -> u8 {
        self.0.get(at).copied().unwrap_or(0)
    }
    fn u16(&self, at: usize) -> u16 {
        u16::from_le_bytes([self.u8(at), self.u8(at + 1)])
    }
    fn u32(&self, at: usize) -> u32 {
        u32::from_le_bytes([
            self.u8(at),
            self.u8(at + 1),
            self.u8(at + 2),
            self.u8(at + 3),
        ])
    }
    fn f32(&self, at: usize) -> f32 {
        f32::from_bits(self.u32(at))
    }
}

/// A finite real at `at`.
/// The binary32 at `at` when `ok` accepts it; else the error naming the offset, the
/// field and what was `expected`.
fn checked(
    b: &In,
    at: usize,
    field: impl Into<String>,
    ok: impl Fn(f32) -> bool,
    expected: &'static str,
) -> Result<f32, RecordError> {
    let value = b.f32(at);
    if ok(value) {
        Ok(value)
    } else {
        Err(RecordError::BadNumber {
            offset: at,
            field: field.into(),
            value,
            expected,
        })
    }
}

fn finite(b: &In, at: usize, field: impl Into<String>) -> Result<f32, RecordError> {
    checked(b, at, field, f32::is_finite, "a finite number")
}

/// The finite binary32 at `at`, which must also be ≥ 0.
fn non_negative(b: &In, at: usize, field: &str) -> Result<f32, RecordError> {
    checked(
        b,
        at,
        field,
        |v| v.is_finite() && v >= 0.0,
        "a finite number ≥ 0",
    )
}

fn code(at: usize, field: &'static str, found: u32, expected: &'static str) -> RecordError {
    RecordError::BadCode {
        offset: at,
        field,
        found,
        expected,
    }
}

impl Record {
    /// Check `bytes` as `fogcal_record_open` does and read them: magic, version,
    /// lengths, CRC, model id, every code and every number.
    pub fn parse(bytes: &[u8]) -> Result<Self, RecordError> {
        let min = layout::record_len(layout::TREND_NONE, 0, 0);
        if bytes.len() < min {
            return Err(RecordError::TooShort {
                len: bytes.len(),
                min,
            });
        }
        let b = In(bytes);
        let magic = [b.u8(0), b.u8(1), b.u8(2), b.u8(3)];
        if magic != MAGIC {
            return Err(RecordError::BadMagic { found: magic });
        }
        let version = b.u16(off::VERSION);
        if version != VERSION {
            return Err(RecordError::BadVersion { found: version });
        }
        let stored_len = b.u32(off::LENGTH) as usize;
        if stored_len != bytes.len() {
            return Err(RecordError::BadLength {
                offset: off::LENGTH,
                field: "length",
                found: stored_len,
                expected: bytes.len(),
            });
        }
        let crc_at = bytes.len() - 4;
        let stored = b.u32(crc_at);
        let computed = crc32(&bytes[..crc_at]);
        if stored != computed {
            return Err(RecordError::BadCrc {
                offset: crc_at,
                stored,
                computed,
            });
        }
        let header_len = usize::from(b.u16(off::HEADER_LEN));
        if header_len != layout::HEADER_LEN {
            return Err(RecordError::BadLength {
                offset: off::HEADER_LEN,
                field: "header_length",
                found: header_len,
                expected: layout::HEADER_LEN,
            });
        }
        let kind = b.u8(off::TREND_KIND);
        if kind > layout::TREND_PHYSICAL {
            return Err(code(
                off::TREND_KIND,
                "trend kind",
                kind.into(),
                "0 (none), 1 (Chebyshev) or 2 (physical)",
            ));
        }
        let degree = usize::from(b.u8(off::TREND_DEGREE));
        let max_degree = match kind {
            layout::TREND_NONE => 0,
            layout::TREND_PHYSICAL => layout::MAX_PHYSICAL_DEGREE,
            _ => MAX_TREND_DEGREE,
        };
        if degree > max_degree {
            return Err(code(
                off::TREND_DEGREE,
                "trend degree",
                degree as u32,
                "0 to 12 (Chebyshev), 0 to 4 (physical), 0 without a trend",
            ));
        }
        let neurons = usize::from(b.u16(off::NEURONS));
        if neurons > MAX_NEURONS {
            return Err(code(
                off::NEURONS,
                "neurons",
                neurons as u32,
                "at most 4096",
            ));
        }
        let expected = layout::record_len(kind, degree, neurons);
        if expected != bytes.len() {
            return Err(RecordError::BadLength {
                offset: 0,
                field: "bytes read",
                found: bytes.len(),
                expected,
            });
        }
        let vectors_at = layout::vectors_offset(kind, degree, neurons);
        let stored_vectors = b.u32(off::VECTORS) as usize;
        if stored_vectors != vectors_at {
            return Err(RecordError::BadLength {
                offset: off::VECTORS,
                field: "vectors_offset",
                found: stored_vectors,
                expected: vectors_at,
            });
        }
        for (at, field) in [
            (off::RESERVED_47, "reserved byte"),
            (off::RESERVED_70, "reserved u16"),
        ] {
            let v = if at == off::RESERVED_70 {
                u32::from(b.u16(at))
            } else {
                u32::from(b.u8(at))
            };
            if v != 0 {
                return Err(code(at, field, v, "0"));
            }
        }
        let id = Identity::read(&b)?;
        let eval = EvalBlock::read(&b, kind, degree, neurons)?;
        let vectors = read_vectors(&b, vectors_at)?;
        let record = Record {
            identity: id,
            eval,
            vectors,
        };
        let stored_id: [u8; 8] = std::array::from_fn(|k| b.u8(off::MODEL_ID + k));
        let block_id = super::record::model_id_of(&bytes[off::POLICY..vectors_at]);
        if stored_id != block_id {
            return Err(RecordError::BadModelId {
                stored: super::record::model_id_hex(&stored_id),
                computed: super::record::model_id_hex(&block_id),
            });
        }
        Ok(record)
    }
}

impl Identity {
    fn read(b: &In) -> Result<Self, RecordError> {
        let raw = &b.0[off::SERIAL..off::SERIAL + SERIAL_LEN];
        let end = raw.iter().position(|&c| c == 0).unwrap_or(SERIAL_LEN);
        if raw[end..].iter().any(|&c| c != 0) {
            return Err(RecordError::BadSerial);
        }
        let serial = std::str::from_utf8(&raw[..end])
            .map_err(|_| RecordError::BadSerial)?
            .to_owned();
        let temperature = match b.u8(off::TEMP_SOURCE) {
            0 => None,
            1 => Some(TemperatureKind::Gyro),
            2 => Some(TemperatureKind::Chamber),
            c => {
                return Err(code(
                    off::TEMP_SOURCE,
                    "temperature source",
                    c.into(),
                    "0 (not recorded), 1 (gyro) or 2 (chamber)",
                ));
            }
        };
        // The verification figures may be NaN (not measured), never negative or infinite.
        let figure = |at: usize, field: &str| {
            checked(
                b,
                at,
                field,
                |v| v.is_nan() || (v.is_finite() && v >= 0.0),
                "a non-negative number, or NaN when not measured",
            )
        };
        let bound = non_negative(b, off::F32_BOUND, "float32 bound")?;
        Ok(Self {
            serial,
            date_unix_s: b.u32(off::DATE),
            fogcal_version: [0, 1, 2].map(|k| b.u16(off::FOGCAL_VERSION + 2 * k)),
            temperature,
            verification_rms_dps: figure(off::VERIFICATION_RMS, "verification RMS")?,
            verification_max_dps: figure(off::VERIFICATION_MAX, "verification max")?,
            f32_bound_dps: bound,
        })
    }
}

impl EvalBlock {
    fn read(b: &In, kind: u8, degree: usize, neurons: usize) -> Result<Self, RecordError> {
        let p = b.u8(off::POLICY);
        let policy = OutOfRange::from_code(p).ok_or_else(|| {
            code(
                off::POLICY,
                "out-of-range policy",
                p.into(),
                "0 (clamp), 1 (extrapolate) or 2 (nan)",
            )
        })?;
        let target = match b.u8(off::TARGET) {
            0 => Target::Error,
            1 => Target::Rate,
            c => {
                return Err(code(
                    off::TARGET,
                    "target",
                    c.into(),
                    "0 (error) or 1 (rate)",
                ));
            }
        };
        let names = ["u_lo", "u_hi", "t_lo", "t_hi"];
        let mut range = [0.0f32; 4];
        for (k, r) in range.iter_mut().enumerate() {
            *r = finite(b, off::RANGE + 4 * k, names[k])?;
        }
        for (k, field) in [(0, "u range"), (2, "T range")] {
            if range[k] > range[k + 1] {
                return Err(RecordError::InvertedRange {
                    offset: off::RANGE + 4 * k,
                    field,
                    lo: range[k],
                    hi: range[k + 1],
                });
            }
        }
        let nonzero = |at: usize, field: &str, positive: bool| {
            let v = finite(b, at, field)?;
            if positive {
                checked(b, at, field, |v| v > 0.0, "> 0")
            } else {
                checked(b, at, field, |v| v != 0.0, "≠ 0")
            }
            .map(|_| v)
        };
        let k0 = nonzero(off::K0, "K0", false)?;
        let u0 = finite(b, off::U0, "u0")?;
        let offset = [
            finite(b, off::OFFSET, "offset_u")?,
            finite(b, off::OFFSET + 4, "offset_T")?,
        ];
        let half_range = [
            nonzero(off::HALF_RANGE, "half_range_u", true)?,
            nonzero(off::HALF_RANGE + 4, "half_range_T", true)?,
        ];
        let b2 = non_negative(b, off::B2, "b²")?;
        let output_bias = finite(b, off::OUTPUT_BIAS, "output bias")?;
        let mut at = off::TREND;
        let trend = if kind == layout::TREND_POLYNOMIAL {
            let s = [
                finite(b, at, "trend scaling")?,
                non_negative(b, at + 4, "trend u width")?,
                finite(b, at + 8, "trend scaling")?,
                non_negative(b, at + 12, "trend T width")?,
            ];
            at += 16;
            let n = crate::poly::term_count(degree);
            let mut coefficients = Vec::with_capacity(n);
            for k in 0..n {
                coefficients.push(finite(b, at, format!("trend coefficient #{k}"))?);
                at += 4;
            }
            Some(RecordTrend::Polynomial(ChebyshevTrend {
                degree,
                u_scale: [s[0], s[1]],
                t_scale: [s[2], s[3]],
                coefficients,
            }))
        } else if kind == layout::TREND_PHYSICAL {
            let t_scale = [
                finite(b, at, "trend T scaling")?,
                non_negative(b, at + 4, "trend T width")?,
            ];
            let nominal = [
                finite(b, at + 8, "trend nominal K0")?,
                finite(b, at + 12, "trend nominal u0")?,
            ];
            at += 16;
            let mut series = |name: &str| -> Result<Vec<f32>, RecordError> {
                let mut c = Vec::with_capacity(degree + 1);
                for k in 0..=degree {
                    c.push(finite(b, at, format!("trend {name} coefficient #{k}"))?);
                    at += 4;
                }
                Ok(c)
            };
            let u0_v = series("u0")?;
            let kd_v = series("kd")?;
            let kg_rad_per_dps = series("kg")?;
            Some(RecordTrend::Physical(PhysicalTrend {
                degree,
                t_scale,
                nominal,
                u0_v,
                kd_v,
                kg_rad_per_dps,
            }))
        } else {
            None
        };
        let mut list = Vec::with_capacity(neurons);
        for j in 0..neurons {
            let c0 = finite(b, at, format!("neuron #{j} centre u"))?;
            let c1 = finite(b, at + 4, format!("neuron #{j} centre T"))?;
            let w = finite(b, at + 8, format!("neuron #{j} weight"))?;
            list.push(Neuron {
                centre: [c0, c1],
                weight: w,
            });
            at += 12;
        }
        Ok(Self {
            policy,
            target,
            range,
            k0,
            u0,
            offset,
            half_range,
            b2,
            output_bias,
            trend,
            neurons: list,
        })
    }
}

fn read_vectors(b: &In, at: usize) -> Result<[CheckVector; layout::VECTORS], RecordError> {
    let mut out = [CheckVector {
        u_v: 0.0,
        t_c: 0.0,
        rate_dps: 0.0,
        status: Status::Ok,
    }; layout::VECTORS];
    for (k, v) in out.iter_mut().enumerate() {
        let o = at + k * layout::VECTOR_LEN;
        let s = b.u32(o + 12);
        let status = u8::try_from(s)
            .ok()
            .and_then(Status::from_code)
            .filter(|s| *s != Status::BadRecord)
            .ok_or_else(|| code(o + 12, "check vector status", s, "0 to 3"))?;
        *v = CheckVector {
            u_v: finite(b, o, format!("check vector #{k} u"))?,
            t_c: finite(b, o + 4, format!("check vector #{k} T"))?,
            rate_dps: b.f32(o + 8),
            status,
        };
    }
    Ok(out)
}
