//! A calibration record: one gyro's calibration as data, for an EEPROM or a flash
//! sector, read by the one C evaluator (`fogcal_eval.c`) and by [`Record::parse`].
//!
//! The layout is in [`layout`](super::layout) and the README. [`Record::to_bytes`]
//! fills in the model id (the first 8 bytes of SHA-256 over the evaluator block,
//! every number the evaluator uses and nothing else) and the CRC-32.

use sha2::{Digest, Sha256};

use super::crc::crc32;
use super::layout::{self, MAGIC, SERIAL_LEN, VERSION, off};
use super::policy::{OutOfRange, Status};
use crate::model_file::{Target, TemperatureKind};

/// The trend of a record, one of the model file's trend kinds.
#[derive(Clone, Debug, PartialEq)]
pub enum RecordTrend {
    /// A Chebyshev polynomial in (u, T) (kind 1).
    Polynomial(ChebyshevTrend),
    /// The inverse of the sensor equation (kind 2).
    Physical(PhysicalTrend),
}

impl RecordTrend {
    /// The kind byte ([`layout::TREND_POLYNOMIAL`] or [`layout::TREND_PHYSICAL`]).
    pub fn kind(&self) -> u8 {
        match self {
            Self::Polynomial(_) => layout::TREND_POLYNOMIAL,
            Self::Physical(_) => layout::TREND_PHYSICAL,
        }
    }

    /// The degree byte: the polynomial's total degree, or the physical trend's degree
    /// in T.
    pub fn degree(&self) -> usize {
        match self {
            Self::Polynomial(t) => t.degree,
            Self::Physical(t) => t.degree,
        }
    }

    /// A short description (`Chebyshev degree 7`, `physical degree 3`).
    pub fn describe(&self) -> String {
        match self {
            Self::Polynomial(t) => format!("Chebyshev degree {}", t.degree),
            Self::Physical(t) => format!("physical degree {}", t.degree),
        }
    }
}

/// The inverse of the sensor equation `u = u0(T) + kd(T)·sin(kg(T)·ω)` (paper Eq. 1):
/// `trend = asin(z)/kg(T) − (u − u0_nom)/K0_nom` with `z = (u − u0(T))/kd(T)`, where
/// u0, kd, kg are Chebyshev series `Σ_k c_k·T_k(T')` in `T' = (2T − sum)/width` (0 when
/// width is 0), and the nominal term is left out when `nominal[0]` (K0) is 0. A reading
/// with |z| > 1 lies off the sensor curve: it is out of range.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicalTrend {
    /// Degree D in T of u0, kd and kg.
    pub degree: usize,
    /// `[T_max + T_min, T_max − T_min]`, °C.
    pub t_scale: [f32; 2],
    /// The nominal calibration the trend subtracts, `[K0 (V per deg/s), u0 (V)]`;
    /// `[0, 0]` for none (the rate target).
    pub nominal: [f32; 2],
    /// u0(T)'s D + 1 coefficients, V.
    pub u0_v: Vec<f32>,
    /// kd(T)'s D + 1 coefficients, V.
    pub kd_v: Vec<f32>,
    /// kg(T)'s D + 1 coefficients, rad per deg/s.
    pub kg_rad_per_dps: Vec<f32>,
}

/// A Chebyshev polynomial trend
/// `Σ_{i+j≤d} c_ij·T_i(u')·T_j(T')`, `x' = (2x − sum)/width` (0 when width is 0).
#[derive(Clone, Debug, PartialEq)]
pub struct ChebyshevTrend {
    /// Total degree d.
    pub degree: usize,
    /// `[u_max + u_min, u_max − u_min]`, V.
    pub u_scale: [f32; 2],
    /// `[T_max + T_min, T_max − T_min]`, °C.
    pub t_scale: [f32; 2],
    /// Coefficients by rising j, then rising i within j: `c_00, c_10 … c_d0, c_01 …
    /// c_(d−1)1, …, c_0d` (the order Clenshaw's recurrence reads them in), deg/s.
    pub coefficients: Vec<f32>,
}

/// One neuron: centre in network coordinates and weight (deg/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neuron {
    /// Centre `[x_u, x_T]`.
    pub centre: [f32; 2],
    /// Output weight, deg/s.
    pub weight: f32,
}

/// Every number the evaluator uses, in `f32` (the evaluator block).
#[derive(Clone, Debug, PartialEq)]
pub struct EvalBlock {
    /// Out-of-range policy.
    pub policy: OutOfRange,
    /// What the network learnt.
    pub target: Target,
    /// In-range box `[u_lo, u_hi, t_lo, t_hi]`, V and °C.
    pub range: [f32; 4],
    /// Nominal K0, V/(deg/s).
    pub k0: f32,
    /// Nominal u0, V.
    pub u0: f32,
    /// Network input offsets (u, T).
    pub offset: [f32; 2],
    /// Network input half ranges (u, T).
    pub half_range: [f32; 2],
    /// Squared neuron bias b².
    pub b2: f32,
    /// Output bias, deg/s.
    pub output_bias: f32,
    /// The trend, if any.
    pub trend: Option<RecordTrend>,
    /// The neurons, in the network's order.
    pub neurons: Vec<Neuron>,
}

/// Who and what the record is (the header): nothing here changes a rate.
#[derive(Clone, Debug, PartialEq)]
pub struct Identity {
    /// The gyro's serial (at most 16 bytes of UTF-8; empty when none was given).
    pub serial: String,
    /// Calibration date, Unix seconds UTC (0 when unknown).
    pub date_unix_s: u32,
    /// The fogcal version that wrote the model: major, minor, patch.
    pub fogcal_version: [u16; 3],
    /// Which temperature to feed; `None` when the model file did not record it.
    pub temperature: Option<TemperatureKind>,
    /// Verification RMS of ω − ω̂, deg/s (NaN when not measured).
    pub verification_rms_dps: f32,
    /// Verification max |ω − ω̂|, deg/s (NaN when not measured).
    pub verification_max_dps: f32,
    /// The stated float32 bound, deg/s: the check vectors' tolerance.
    pub f32_bound_dps: f32,
}

/// One check vector: inputs, expected rate (the double-precision model's) and status.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckVector {
    /// Gyro output voltage, V.
    pub u_v: f32,
    /// Temperature, °C.
    pub t_c: f32,
    /// Expected compensated rate, deg/s.
    pub rate_dps: f32,
    /// Expected status.
    pub status: Status,
}

/// A whole calibration record.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// The header's identity fields.
    pub identity: Identity,
    /// The evaluator's numbers.
    pub eval: EvalBlock,
    /// The four check vectors.
    pub vectors: [CheckVector; layout::VECTORS],
}

/// Little-endian byte writer.
struct Out(Vec<u8>);

impl Out {
    fn u8(&mut self, x: u8) {
        self.0.push(x);
    }
    fn u16(&mut self, x: u16) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn f32(&mut self, x: f32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
}

impl EvalBlock {
    /// The evaluator block's bytes, as the record holds them from offset 64.
    pub fn to_bytes(&self) -> Vec<u8> {
        let e = self;
        let mut o = Out(Vec::new());
        o.u8(e.policy.code());
        o.u8(match e.target {
            Target::Error => 0,
            Target::Rate => 1,
        });
        o.u8(e
            .trend
            .as_ref()
            .map_or(layout::TREND_NONE, RecordTrend::kind));
        // The degree is at most MAX_TREND_DEGREE and the neurons at most MAX_NEURONS
        // (checked by `build` and `parse`), so both fit.
        o.u8(e.trend.as_ref().map_or(0, |t| t.degree() as u8));
        o.u16(e.neurons.len() as u16);
        o.u16(0);
        for x in e.range {
            o.f32(x);
        }
        for x in [e.k0, e.u0, e.offset[0], e.offset[1]] {
            o.f32(x);
        }
        for x in [e.half_range[0], e.half_range[1], e.b2, e.output_bias] {
            o.f32(x);
        }
        match &e.trend {
            Some(RecordTrend::Polynomial(t)) => {
                for x in [t.u_scale[0], t.u_scale[1], t.t_scale[0], t.t_scale[1]] {
                    o.f32(x);
                }
                for &c in &t.coefficients {
                    o.f32(c);
                }
            }
            Some(RecordTrend::Physical(t)) => {
                for x in [t.t_scale[0], t.t_scale[1], t.nominal[0], t.nominal[1]] {
                    o.f32(x);
                }
                for &c in t.u0_v.iter().chain(&t.kd_v).chain(&t.kg_rad_per_dps) {
                    o.f32(c);
                }
            }
            None => {}
        }
        for n in &e.neurons {
            o.f32(n.centre[0]);
            o.f32(n.centre[1]);
            o.f32(n.weight);
        }
        o.0
    }
}

/// The byte stored for a temperature source.
pub fn temperature_code(t: Option<TemperatureKind>) -> u8 {
    match t {
        None => 0,
        Some(TemperatureKind::Gyro) => 1,
        Some(TemperatureKind::Chamber) => 2,
    }
}

impl Record {
    /// Bytes of the record: length [`layout::record_len`].
    pub fn len(&self) -> usize {
        let t = &self.eval.trend;
        layout::record_len(
            t.as_ref().map_or(layout::TREND_NONE, RecordTrend::kind),
            t.as_ref().map_or(0, RecordTrend::degree),
            self.eval.neurons.len(),
        )
    }

    /// Never: a record has at least its header.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The evaluator block's bytes (offset 64 up to the check vectors).
    pub fn eval_block_bytes(&self) -> Vec<u8> {
        self.eval.to_bytes()
    }

    /// The model id: the first 8 bytes of SHA-256 over [`eval_block_bytes`](Self::eval_block_bytes).
    pub fn model_id(&self) -> [u8; 8] {
        model_id_of(&self.eval_block_bytes())
    }

    /// The record's bytes, model id and CRC-32 filled in.
    pub fn to_bytes(&self) -> Vec<u8> {
        let block = self.eval_block_bytes();
        let vectors_at = layout::HEADER_LEN + block.len();
        let total = vectors_at + layout::VECTORS * layout::VECTOR_LEN + 4;
        let id = &self.identity;
        let mut o = Out(Vec::with_capacity(total));
        o.0.extend_from_slice(&MAGIC);
        o.u16(VERSION);
        o.u16(layout::HEADER_LEN as u16);
        o.u32(total as u32);
        o.0.extend_from_slice(&model_id_of(&block));
        let mut serial = [0u8; SERIAL_LEN];
        let s = id.serial.as_bytes();
        let n = s.len().min(SERIAL_LEN);
        serial[..n].copy_from_slice(&s[..n]);
        o.0.extend_from_slice(&serial);
        o.u32(id.date_unix_s);
        for v in id.fogcal_version {
            o.u16(v);
        }
        o.u8(temperature_code(id.temperature));
        o.u8(0);
        o.f32(id.verification_rms_dps);
        o.f32(id.verification_max_dps);
        o.f32(id.f32_bound_dps);
        o.u32(vectors_at as u32);
        debug_assert_eq!(o.0.len(), off::POLICY);
        o.0.extend_from_slice(&block);
        for v in &self.vectors {
            o.f32(v.u_v);
            o.f32(v.t_c);
            o.f32(v.rate_dps);
            o.u32(u32::from(v.status.code()));
        }
        let crc = crc32(&o.0);
        o.u32(crc);
        o.0
    }
}

/// The first 8 bytes of SHA-256 of `block`.
pub fn model_id_of(block: &[u8]) -> [u8; 8] {
    let digest = Sha256::digest(block);
    let mut id = [0u8; 8];
    id.copy_from_slice(&digest[..8]);
    id
}

/// `id` as 16 lowercase hexadecimal digits.
pub fn model_id_hex(id: &[u8; 8]) -> String {
    id.iter().map(|b| format!("{b:02x}")).collect()
}
