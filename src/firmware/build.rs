//! A record from a model file: the model's numbers rounded to `f32` in the
//! evaluator's order, neurons that cannot matter pruned, the float32 bound measured,
//! the check vectors computed by the double-precision model.

use super::bound::{self, F32Bound};
use super::layout::{MAX_NEURONS, MAX_TREND_DEGREE, SERIAL_LEN, VECTORS};
use super::policy::{OutOfRange, Status, in_range_box};
use super::record::{
    ChebyshevTrend, CheckVector, EvalBlock, Identity, Neuron, PhysicalTrend, Record, RecordTrend,
    model_id_hex, model_id_of,
};
use crate::model_file::CalibrationModel;
use crate::poly::PolyModel;
use crate::trend::{PhysicalModel, Trend};

/// A neuron is pruned when its largest contribution over the in-range box,
/// `|w_j|·exp(−b²·dist²(box, c_j))`, is below this fraction of the float32 bound of
/// the unpruned record: all pruned neurons together then move no rate by more than
/// a few percent of the bound.
pub const PRUNE_FRACTION: f64 = 0.01;

/// Why a model cannot become a record.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// The serial does not fit its field.
    #[error(
        "serial '{serial}' is {bytes} bytes; a calibration record holds at most {SERIAL_LEN}: use a shorter --serial"
    )]
    SerialTooLong {
        /// The serial.
        serial: String,
        /// Its length in bytes.
        bytes: usize,
    },
    /// Too many neurons for a record.
    #[error(
        "{neurons} neurons after pruning; a calibration record holds at most {MAX_NEURONS}: train a smaller network (--max-neurons)"
    )]
    TooManyNeurons {
        /// Neurons.
        neurons: usize,
    },
    /// The trend's degree is too high.
    #[error(
        "trend of degree {degree}; a calibration record holds at most degree {MAX_TREND_DEGREE}"
    )]
    TrendDegree {
        /// The degree.
        degree: usize,
    },
}

/// A record and what making it measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Built {
    /// The record.
    pub record: Record,
    /// The float32 bound of the record.
    pub bound: F32Bound,
    /// Neurons of the model file.
    pub neurons_in: usize,
    /// Neurons pruned.
    pub pruned: usize,
}

/// The model's trend as the record holds it, every number rounded to `f32`.
fn record_trend(t: &Trend) -> RecordTrend {
    match t {
        Trend::Polynomial(p) => RecordTrend::Polynomial(chebyshev_trend(p)),
        Trend::Physical(p) => RecordTrend::Physical(physical_trend(p)),
    }
}

/// A physical trend: the T scaling, the nominal it subtracts and the three series.
fn physical_trend(p: &PhysicalModel) -> PhysicalTrend {
    let [lo, hi] = p.t_range_c();
    let f = |c: &[f64]| c.iter().map(|&x| x as f32).collect();
    PhysicalTrend {
        degree: p.degree(),
        t_scale: [(hi + lo) as f32, (hi - lo) as f32],
        nominal: p
            .nominal()
            .map_or([0.0, 0.0], |n| [n.k0_v_per_dps as f32, n.u0_v as f32]),
        u0_v: f(p.u0_v()),
        kd_v: f(p.kd_v()),
        kg_rad_per_dps: f(p.kg_rad_per_dps()),
    }
}

/// A polynomial trend in record order (by rising j, then rising i).
fn chebyshev_trend(p: &PolyModel) -> ChebyshevTrend {
    let d = p.degree();
    let c = p.coefficients();
    // The model's order: by total degree s = i + j, then rising j; index of (i, j) is
    // s(s + 1)/2 + j.
    let mut coefficients = Vec::with_capacity(c.len());
    for j in 0..=d {
        for i in 0..=d - j {
            let s = i + j;
            coefficients.push(c.get(s * (s + 1) / 2 + j).map_or(0.0, |&x| x as f32));
        }
    }
    let scale = |[lo, hi]: [f64; 2]| [(hi + lo) as f32, (hi - lo) as f32];
    ChebyshevTrend {
        degree: d,
        u_scale: scale(p.u_range_v()),
        t_scale: scale(p.t_range_c()),
        coefficients,
    }
}

/// The evaluator block of `model` with all its neurons.
fn eval_block(model: &CalibrationModel, policy: OutOfRange) -> EvalBlock {
    let [u, t] = &model.inputs().variables;
    let n = model.network();
    let b = n.b as f32;
    EvalBlock {
        policy,
        target: model.target(),
        range: in_range_box(model).map(|x| x as f32),
        k0: model.nominal().k0_v_per_dps as f32,
        u0: model.nominal().u0_v as f32,
        offset: [u.offset as f32, t.offset as f32],
        half_range: [u.half_range as f32, t.half_range as f32],
        b2: b * b,
        output_bias: n.output_bias as f32,
        trend: model.trend().map(record_trend),
        neurons: n
            .centres
            .iter()
            .zip(&n.weights)
            .map(|(c, &w)| Neuron {
                centre: [c[0] as f32, c[1] as f32],
                weight: w as f32,
            })
            .collect(),
    }
}

/// The largest `|w_j|·φ_j` of each neuron over the in-range box, deg/s.
pub fn largest_contributions(model: &CalibrationModel) -> Vec<f64> {
    let bx = in_range_box(model);
    let lo = model.inputs().to_network(bx[0], bx[2]);
    let hi = model.inputs().to_network(bx[1], bx[3]);
    let n = model.network();
    let b2 = n.b * n.b;
    n.centres
        .iter()
        .zip(&n.weights)
        .map(|(c, w)| {
            let gap = |k: usize| {
                let (a, b) = (lo[k].min(hi[k]), lo[k].max(hi[k]));
                (a - c[k]).max(0.0).max(c[k] - b)
            };
            let d2 = gap(0).powi(2) + gap(1).powi(2);
            w.abs() * (-(b2 * d2)).exp()
        })
        .collect()
}

/// Seconds since 1970 of an RFC 3339 time stamp (0 when it cannot be read).
fn unix_seconds(created: &str) -> u32 {
    created
        .parse::<jiff::Timestamp>()
        .ok()
        .and_then(|t| u32::try_from(t.as_second()).ok())
        .unwrap_or(0)
}

/// `major.minor.patch` of a version string (missing parts 0).
pub fn version_triple(v: &str) -> [u16; 3] {
    let mut out = [0u16; 3];
    for (slot, part) in out.iter_mut().zip(v.split(['.', '-', '+'])) {
        *slot = part.parse().unwrap_or(0);
    }
    out
}

/// Verification RMS and max |ω − ω̂| from the fit's statistics, NaN when absent.
pub fn verification_figures(model: &CalibrationModel) -> (f64, f64) {
    let after = &model.provenance().statistics["verification"]["after"];
    let get = |k: &str| after[k].as_f64().unwrap_or(f64::NAN);
    let max = get("max_dps").abs().max(get("min_dps").abs());
    (get("rms_dps"), max)
}

/// The four check vectors: the centre of the modelling rectangle, two of its
/// corners and a point between, each with the double-precision model's rate.
fn vectors(model: &CalibrationModel) -> [CheckVector; VECTORS] {
    let [u, t] = &model.inputs().variables;
    let at = |fu: f64, ft: f64| {
        let uf = (u.min + fu * (u.max - u.min)) as f32;
        let tf = (t.min + ft * (t.max - t.min)) as f32;
        CheckVector {
            u_v: uf,
            t_c: tf,
            rate_dps: model.rate_est_dps(f64::from(uf), f64::from(tf)) as f32,
            status: Status::Ok,
        }
    };
    [at(0.5, 0.5), at(0.0, 0.0), at(1.0, 1.0), at(0.25, 0.75)]
}

/// The evaluator block of `model` under `policy` with the neurons pruned whose
/// largest contribution over the range is below [`PRUNE_FRACTION`] of the float32
/// bound, and the bound of what is left.
struct Pruned {
    eval: EvalBlock,
    bound: F32Bound,
    neurons_in: usize,
    pruned: usize,
}

fn pruned_block(model: &CalibrationModel, policy: OutOfRange) -> Pruned {
    let range = in_range_box(model);
    let mut eval = eval_block(model, policy);
    let neurons_in = eval.neurons.len();
    let full = bound::measure(model, &eval, range);
    let contributions = largest_contributions(model);
    let limit = PRUNE_FRACTION * full.bound_dps;
    let kept: Vec<Neuron> = eval
        .neurons
        .iter()
        .zip(&contributions)
        .filter(|(_, c)| **c >= limit)
        .map(|(n, _)| *n)
        .collect();
    let pruned = neurons_in - kept.len();
    eval.neurons = kept;
    let bound = if pruned > 0 {
        bound::measure(model, &eval, range)
    } else {
        full
    };
    Pruned {
        eval,
        bound,
        neurons_in,
        pruned,
    }
}

/// The model id of `model`: the first 8 bytes of SHA-256 over the evaluator block its
/// calibration record holds (every number the evaluator uses, under the model file's
/// out-of-range policy, pruned as the record is), the id that record, its
/// `fogcal_info`, the run summary and the certificate all carry.
pub fn model_id(model: &CalibrationModel) -> [u8; 8] {
    model_id_of(&pruned_block(model, model.out_of_range()).eval.to_bytes())
}

/// [`model_id`] as 16 lowercase hexadecimal digits.
pub fn model_id_text(model: &CalibrationModel) -> String {
    model_id_hex(&model_id(model))
}

/// The record of `model`: policy `policy` (the model file's when `None`), serial
/// from the model file.
pub fn build(model: &CalibrationModel, policy: Option<OutOfRange>) -> Result<Built, BuildError> {
    let policy = policy.unwrap_or_else(|| model.out_of_range());
    let serial = model.provenance().serial.clone().unwrap_or_default();
    if serial.len() > SERIAL_LEN {
        return Err(BuildError::SerialTooLong {
            bytes: serial.len(),
            serial,
        });
    }
    if let Some(p) = model.trend()
        && p.degree() > MAX_TREND_DEGREE
    {
        return Err(BuildError::TrendDegree { degree: p.degree() });
    }
    let Pruned {
        eval,
        bound,
        neurons_in,
        pruned,
    } = pruned_block(model, policy);
    if eval.neurons.len() > MAX_NEURONS {
        return Err(BuildError::TooManyNeurons {
            neurons: eval.neurons.len(),
        });
    }
    let (rms, max) = verification_figures(model);
    let p = model.provenance();
    let record = Record {
        identity: Identity {
            serial,
            date_unix_s: unix_seconds(&p.created),
            fogcal_version: version_triple(&p.fogcal_version),
            temperature: p.temperature.as_ref().map(|t| t.source),
            verification_rms_dps: rms as f32,
            verification_max_dps: max as f32,
            f32_bound_dps: bound.bound_dps as f32,
        },
        eval,
        vectors: vectors(model),
    };
    Ok(Built {
        record,
        bound,
        neurons_in,
        pruned,
    })
}
