//! What an evaluation returns besides the rate: the status codes shared by every
//! firmware format, and the out-of-range policy.
//!
//! "In range" is the modelling rectangle widened on each side by
//! [`RANGE_MARGIN_FRACTION`] of its span, the margin `fogcal apply` judges raw
//! readings with, so that readings of the outermost plateaus (which scatter around
//! the plateau means the rectangle is made of) are in range.

use serde::{Deserialize, Serialize};

pub use crate::apply::RANGE_MARGIN_FRACTION;
use crate::model_file::CalibrationModel;

/// The status of one evaluation; the same integer codes as `fogcal_status` in
/// `fogcal_status.h` and the `status` column of `vectors.csv`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Status {
    /// In range: the rate is the model's.
    Ok = 0,
    /// Outside the range under the `clamp` policy: the rate is the model's at the
    /// input clamped onto the range.
    Clamped = 1,
    /// Outside the range under `extrapolate` (the extrapolated rate) or `nan` (NaN).
    OutOfRange = 2,
    /// A NaN or infinite input: the rate is NaN.
    InvalidInput = 3,
    /// The record failed its checks: nothing is evaluated.
    BadRecord = 4,
}

impl Status {
    /// The integer code.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// The C enumerator's name, e.g. `FOGCAL_CLAMPED`.
    pub fn c_name(self) -> &'static str {
        match self {
            Self::Ok => "FOGCAL_OK",
            Self::Clamped => "FOGCAL_CLAMPED",
            Self::OutOfRange => "FOGCAL_OUT_OF_RANGE",
            Self::InvalidInput => "FOGCAL_INVALID_INPUT",
            Self::BadRecord => "FOGCAL_BAD_RECORD",
        }
    }

    /// The status of a code, `None` for an unknown one.
    pub fn from_code(code: u8) -> Option<Self> {
        Some(match code {
            0 => Self::Ok,
            1 => Self::Clamped,
            2 => Self::OutOfRange,
            3 => Self::InvalidInput,
            4 => Self::BadRecord,
            _ => return None,
        })
    }
}

/// What an evaluation outside the range returns (`--out-of-range`, model-file key
/// `out_of_range`).
///
/// The default is [`Clamp`](Self::Clamp): a rate loop or attitude filter fed by
/// firmware must never see a wild number or a NaN that spreads through its state, and
/// clamping keeps the output within what the calibration covered while the status
/// (`FOGCAL_CLAMPED`) still tells the caller the reading was outside. Extrapolating
/// the degree-7 trend gives errors of 10 deg/s 10 % beyond the temperature range and
/// 92,000 deg/s at a failed sensor's 273 °C; `nan` suits firmware that treats a NaN
/// as "sensor invalid" anyway.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OutOfRange {
    /// Evaluate at the input clamped onto the range; status `FOGCAL_CLAMPED`.
    #[default]
    Clamp,
    /// Evaluate the model where it is; status `FOGCAL_OUT_OF_RANGE`.
    Extrapolate,
    /// Return NaN; status `FOGCAL_OUT_OF_RANGE`.
    Nan,
}

impl OutOfRange {
    /// `clamp`, `extrapolate` or `nan`, as on the command line and in files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Clamp => "clamp",
            Self::Extrapolate => "extrapolate",
            Self::Nan => "nan",
        }
    }

    /// The byte stored in a record: 0, 1, 2.
    pub fn code(self) -> u8 {
        match self {
            Self::Clamp => 0,
            Self::Extrapolate => 1,
            Self::Nan => 2,
        }
    }

    /// The policy of a record byte, `None` for an unknown one.
    pub fn from_code(code: u8) -> Option<Self> {
        Some(match code {
            0 => Self::Clamp,
            1 => Self::Extrapolate,
            2 => Self::Nan,
            _ => return None,
        })
    }
}

/// The range in which a model's evaluation is `FOGCAL_OK`:
/// `[u_min − m·(u_max − u_min), u_max + m·(u_max − u_min)]` and the same for T, with
/// `m` = [`RANGE_MARGIN_FRACTION`]; `[u_lo, u_hi, t_lo, t_hi]`, V and °C.
pub fn in_range_box(model: &CalibrationModel) -> [f64; 4] {
    let [u, t] = &model.inputs().variables;
    crate::apply::widened([u.min, u.max, t.min, t.max])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_codes_are_the_c_enumerators_values() {
        for code in 0..=4u8 {
            let s = Status::from_code(code).unwrap();
            assert_eq!(s.code(), code);
        }
        assert_eq!(Status::from_code(5), None);
        assert_eq!(Status::Clamped.c_name(), "FOGCAL_CLAMPED");
    }

    #[test]
    fn policies_round_trip_through_their_record_byte() {
        for p in [OutOfRange::Clamp, OutOfRange::Extrapolate, OutOfRange::Nan] {
            assert_eq!(OutOfRange::from_code(p.code()), Some(p));
        }
        assert_eq!(OutOfRange::from_code(3), None);
        assert_eq!(OutOfRange::default(), OutOfRange::Clamp);
    }
}
