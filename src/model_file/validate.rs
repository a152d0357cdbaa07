//! The rules every calibration model obeys, checked on load and on construction.
//!
//! Each broken rule names the field by its path in the model file
//! (`network.weights[17]`, `inputs.variables[1].half_range`).

use super::model::CalibrationModel;
use super::{MAX_INPUT_FILES, MAX_NEURONS};
use crate::calib::nominal::MIN_ABS_K0_V_PER_DPS;
use crate::rbf::InputMode;

/// Relative tolerance on `b·spread = sqrt(ln 2)`.
const B_SPREAD_REL_TOL: f64 = 1e-9;

/// A rule of the model format that a model breaks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A number is NaN or infinite.
    #[error("{field} = {value}: expected a finite number")]
    NonFinite {
        /// Path of the field in the file.
        field: String,
        /// Its value.
        value: f64,
    },
    /// A number that must be positive is not.
    #[error("{field} = {value}: expected a positive number")]
    NotPositive {
        /// Path of the field in the file.
        field: String,
        /// Its value.
        value: f64,
    },
    /// A number that must be non-negative is negative.
    #[error("{field} = {value}: expected a number ≥ 0")]
    Negative {
        /// Path of the field in the file.
        field: String,
        /// Its value.
        value: f64,
    },
    /// A setting stored with the uncertainty budget is out of range.
    #[error("uncertainty.settings: {0}")]
    UncertaintySetting(crate::uncertainty::SettingError),
    /// The network has no neurons (the exported C code needs at least one).
    #[error("network.neurons = 0: expected at least 1 neuron")]
    NoNeurons,
    /// More neurons than fogcal accepts.
    #[error("{field} = {count}: expected at most {MAX_NEURONS} neurons")]
    TooManyNeurons {
        /// Path of the field in the file.
        field: String,
        /// The count.
        count: usize,
    },
    /// More input files than fogcal accepts.
    #[error("provenance.input_files has {count} entries: expected at most {MAX_INPUT_FILES}")]
    TooManyInputFiles {
        /// The count.
        count: usize,
    },
    /// A per-neuron array's length differs from `network.neurons`.
    #[error("{field} has {len} entries but network.neurons = {neurons}: expected one per neuron")]
    LengthMismatch {
        /// Path of the array in the file.
        field: String,
        /// Its length.
        len: usize,
        /// The neuron count.
        neurons: usize,
    },
    /// `b` and `spread` disagree.
    #[error(
        "network.b = {b} but network.spread = {spread} gives b = sqrt(ln 2)/spread = {expected}"
    )]
    BiasSpread {
        /// The stored b.
        b: f64,
        /// The stored spread.
        spread: f64,
        /// `sqrt(ln 2)/spread`.
        expected: f64,
    },
    /// K0 is zero or too small to divide by.
    #[error(
        "nominal.k0_v_per_dps = {0:e}: expected |K0| > {MIN_ABS_K0_V_PER_DPS:e} V/(deg/s) \
         (ω_c = (u − u0)/K0)"
    )]
    ScaleFactor(f64),
    /// A modelling range whose minimum exceeds its maximum.
    #[error("{field}: min = {min} > max = {max}: expected min ≤ max")]
    Range {
        /// Path of the input in the file.
        field: String,
        /// The minimum.
        min: f64,
        /// The maximum.
        max: f64,
    },
    /// A text field does not have the value the format prescribes.
    #[error("{field} = {found:?}: expected {expected}")]
    Text {
        /// Path of the field in the file.
        field: String,
        /// What the file has.
        found: String,
        /// What it must be.
        expected: &'static str,
    },
    /// A raw-mode input with a scaling other than the identity.
    #[error("{field} = {value}: inputs.mode is raw, which expects {expected}")]
    RawScaling {
        /// Path of the field in the file.
        field: String,
        /// Its value.
        value: f64,
        /// 0 for offsets, 1 for half-ranges.
        expected: f64,
    },
    /// Fewer training samples than neurons (each neuron is centred on a sample).
    #[error(
        "provenance.samples = {samples} but network.neurons = {neurons}: each neuron is a \
         training sample, so expected samples ≥ neurons"
    )]
    Samples {
        /// Training samples.
        samples: usize,
        /// Neurons.
        neurons: usize,
    },
}

/// Check every rule of the format on `m` (see [`ModelError`]).
pub(super) fn validate(m: &CalibrationModel) -> Result<(), ModelError> {
    inputs(m)?;
    network(m)?;
    let k0 = m.nominal.k0_v_per_dps;
    finite("nominal.k0_v_per_dps", k0)?;
    finite("nominal.u0_v", m.nominal.u0_v)?;
    if k0.abs() <= MIN_ABS_K0_V_PER_DPS {
        return Err(ModelError::ScaleFactor(k0));
    }
    provenance(m)?;
    health(m)?;
    uncertainty(m)
}

/// The budget's numbers: finite and ≥ 0 where they are magnitudes.
fn uncertainty(m: &CalibrationModel) -> Result<(), ModelError> {
    let Some(u) = &m.uncertainty else {
        return Ok(());
    };
    let non_negative = |field: String, value: f64| {
        finite(&field, value)?;
        if value < 0.0 {
            return Err(ModelError::Negative { field, value });
        }
        Ok(())
    };
    non_negative(
        "uncertainty.firmware_bound_dps".into(),
        u.firmware_bound_dps,
    )?;
    for (i, c) in u.cells.iter().enumerate() {
        finite(
            &format!("uncertainty.cells[{i}].temperature_c"),
            c.temperature_c,
        )?;
        for (key, v) in [
            ("residual_rms_dps", c.residual_rms_dps),
            ("voltage_noise_rms_dps", c.voltage_noise_rms_dps),
            ("voltage_std_v", c.voltage_std_v),
            ("voltage_dof", c.voltage_dof),
        ] {
            non_negative(format!("uncertainty.cells[{i}].{key}"), v)?;
        }
    }
    u.settings.check().map_err(ModelError::UncertaintySetting)
}

/// Stored health figures are finite and non-negative.
fn health(m: &CalibrationModel) -> Result<(), ModelError> {
    let Some(h) = &m.health else {
        return Ok(());
    };
    for (field, x) in [
        ("health.weight_abs_sum", h.weight_abs_sum),
        ("health.weight_abs_max", h.weight_abs_max),
        ("health.condition", h.condition),
        ("health.f32_max_deviation_dps", h.f32_max_deviation_dps),
    ] {
        finite(field, x)?;
        if x < 0.0 {
            return Err(ModelError::Negative {
                field: field.to_owned(),
                value: x,
            });
        }
    }
    Ok(())
}

fn inputs(m: &CalibrationModel) -> Result<(), ModelError> {
    let expected = [("u", "\"u\"", "V", "\"V\""), ("T", "\"T\"", "°C", "\"°C\"")];
    for (k, (v, (name, name_q, unit, unit_q))) in
        m.inputs.variables.iter().zip(expected).enumerate()
    {
        let at = |f: &str| format!("inputs.variables[{k}].{f}");
        text(at("name"), &v.name, name, name_q)?;
        text(at("unit"), &v.unit, unit, unit_q)?;
        for (f, x) in [
            ("offset", v.offset),
            ("half_range", v.half_range),
            ("min", v.min),
            ("max", v.max),
        ] {
            finite(&at(f), x)?;
        }
        if !(v.half_range > 0.0 && v.half_range.is_normal()) {
            return Err(ModelError::NotPositive {
                field: at("half_range"),
                value: v.half_range,
            });
        }
        if v.min > v.max {
            return Err(ModelError::Range {
                field: format!("inputs.variables[{k}]"),
                min: v.min,
                max: v.max,
            });
        }
        if m.inputs.mode == InputMode::Raw {
            for (f, x, want) in [("offset", v.offset, 0.0), ("half_range", v.half_range, 1.0)] {
                if x != want {
                    return Err(ModelError::RawScaling {
                        field: at(f),
                        value: x,
                        expected: want,
                    });
                }
            }
        }
    }
    Ok(())
}

fn network(m: &CalibrationModel) -> Result<(), ModelError> {
    let n = &m.network;
    if n.neurons == 0 {
        return Err(ModelError::NoNeurons);
    }
    if n.neurons > MAX_NEURONS {
        return Err(ModelError::TooManyNeurons {
            field: "network.neurons".to_owned(),
            count: n.neurons,
        });
    }
    for (field, len) in [
        ("network.centres", n.centres.len()),
        ("network.weights", n.weights.len()),
    ] {
        if len != n.neurons {
            return Err(ModelError::LengthMismatch {
                field: field.to_owned(),
                len,
                neurons: n.neurons,
            });
        }
    }
    for (field, x) in [("network.b", n.b), ("network.spread", n.spread)] {
        finite(field, x)?;
        if x <= 0.0 {
            return Err(ModelError::NotPositive {
                field: field.to_owned(),
                value: x,
            });
        }
    }
    let expected = std::f64::consts::LN_2.sqrt() / n.spread;
    if (n.b - expected).abs() > B_SPREAD_REL_TOL * expected {
        return Err(ModelError::BiasSpread {
            b: n.b,
            spread: n.spread,
            expected,
        });
    }
    for (j, c) in n.centres.iter().enumerate() {
        for (k, &x) in c.iter().enumerate() {
            finite(&format!("network.centres[{j}][{k}]"), x)?;
        }
    }
    for (j, &w) in n.weights.iter().enumerate() {
        finite(&format!("network.weights[{j}]"), w)?;
    }
    finite("network.output_bias", n.output_bias)
}

fn provenance(m: &CalibrationModel) -> Result<(), ModelError> {
    let p = &m.provenance;
    if p.input_files.len() > MAX_INPUT_FILES {
        return Err(ModelError::TooManyInputFiles {
            count: p.input_files.len(),
        });
    }
    for (i, f) in p.input_files.iter().enumerate() {
        let is_hex = |c: char| c.is_ascii_digit() || ('a'..='f').contains(&c);
        if f.sha256.len() != 64 || !f.sha256.chars().all(is_hex) {
            return Err(ModelError::Text {
                field: format!("provenance.input_files[{i}].sha256"),
                found: f.sha256.clone(),
                expected: "64 lowercase hexadecimal digits (SHA-256)",
            });
        }
    }
    for (field, x) in [
        ("provenance.goal", p.goal),
        ("provenance.train_mse", p.train_mse),
    ] {
        finite(field, x)?;
        if x < 0.0 {
            return Err(ModelError::Negative {
                field: field.to_owned(),
                value: x,
            });
        }
    }
    if p.max_neurons == Some(0) {
        return Err(ModelError::NotPositive {
            field: "provenance.max_neurons".to_owned(),
            value: 0.0,
        });
    }
    if p.samples < m.network.neurons {
        return Err(ModelError::Samples {
            samples: p.samples,
            neurons: m.network.neurons,
        });
    }
    Ok(())
}

fn finite(field: &str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::NonFinite {
            field: field.to_owned(),
            value,
        })
    }
}

fn text(field: String, found: &str, want: &str, quoted: &'static str) -> Result<(), ModelError> {
    if found == want {
        Ok(())
    } else {
        Err(ModelError::Text {
            field,
            found: found.to_owned(),
            expected: quoted,
        })
    }
}
