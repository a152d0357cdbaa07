//! The trend under the network: a bivariate polynomial p(u, T) ([`crate::poly`]) or
//! the paper's sensor equation inverted ([`physical`]). The network models what the
//! trend leaves.
//!
//! In a model file a polynomial trend is stored as it always was (a [`PolyModel`]
//! object, no `kind`); a physical one carries `"kind": "physical"`.

mod fit;
pub mod physical;

use serde::{Deserialize, Serialize};

use crate::calib::Nominal;
use crate::poly::{PolyError, PolyModel, PolyParams};
pub use physical::{MAX_PHYSICAL_DEGREE, PHYSICAL_KIND, PhysicalModel};

/// Which trend to fit: the family and its degree.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrendSpec {
    /// A bivariate polynomial of this total degree (0 to [`crate::poly::MAX_DEGREE`]).
    Polynomial(usize),
    /// The inverse sensor equation with u0, kd, kg of this degree in T (0 to
    /// [`MAX_PHYSICAL_DEGREE`]); `nominal` is the calibration whose ω_c the targets
    /// have subtracted (the error target), `None` for the rate target.
    Physical {
        /// Degree D.
        degree: usize,
        /// K0/u0 of the Δω targets.
        nominal: Option<Nominal>,
    },
}

impl TrendSpec {
    /// The degree.
    pub fn degree(&self) -> usize {
        match *self {
            Self::Polynomial(d) | Self::Physical { degree: d, .. } => d,
        }
    }

    /// `polynomial` or `physical`.
    pub fn family(&self) -> &'static str {
        match self {
            Self::Polynomial(_) => "polynomial",
            Self::Physical { .. } => PHYSICAL_KIND,
        }
    }

    /// Whether the degree is within its family's limit.
    pub fn is_valid(&self) -> bool {
        match *self {
            Self::Polynomial(d) => d <= crate::poly::MAX_DEGREE,
            Self::Physical { degree, .. } => degree <= MAX_PHYSICAL_DEGREE,
        }
    }

    /// Fit the trend to `inputs` = `[u_v, temp_c]` → `targets` (deg/s).
    pub fn fit(&self, inputs: &[[f64; 2]], targets: &[f64]) -> Result<Trend, PolyError> {
        Ok(match *self {
            Self::Polynomial(d) => Trend::Polynomial(PolyParams::new(d).fit(inputs, targets)?),
            Self::Physical { degree, nominal } => {
                Trend::Physical(PhysicalModel::fit(degree, inputs, targets, nominal)?)
            }
        })
    }
}

impl std::fmt::Display for TrendSpec {
    /// `degree D polynomial` or `physical degree D`, for people.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Polynomial(d) => write!(f, "degree-{d} polynomial"),
            Self::Physical { degree, .. } => write!(f, "physical (degree {degree})"),
        }
    }
}

/// A fitted trend.
#[derive(Clone, Debug, PartialEq)]
pub enum Trend {
    /// A bivariate Chebyshev polynomial in (u, T).
    Polynomial(PolyModel),
    /// The inverse of the sensor equation (paper Eq. 1).
    Physical(PhysicalModel),
}

impl Serialize for Trend {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Polynomial(p) => p.serialize(s),
            Self::Physical(p) => p.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Trend {
    /// A `kind` of `physical` is the physical trend; no `kind` (every file written
    /// before there were two kinds) or `polynomial`, the polynomial.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_json::Value::deserialize(d)?;
        match value.get("kind").map(|k| k.as_str()) {
            None => PolyModel::deserialize(value)
                .map(Self::Polynomial)
                .map_err(D::Error::custom),
            Some(Some("polynomial")) => {
                let mut v = value;
                if let Some(o) = v.as_object_mut() {
                    o.remove("kind");
                }
                PolyModel::deserialize(v)
                    .map(Self::Polynomial)
                    .map_err(D::Error::custom)
            }
            Some(Some(PHYSICAL_KIND)) => PhysicalModel::deserialize(value)
                .map(Self::Physical)
                .map_err(D::Error::custom),
            Some(other) => Err(D::Error::custom(format_args!(
                "trend kind {}: expected \"polynomial\" or \"physical\"",
                other.map_or_else(|| value["kind"].to_string(), |s| format!("{s:?}"))
            ))),
        }
    }
}

impl Trend {
    /// The trend at (u in V, T in °C), in the targets' unit (deg/s).
    #[inline]
    pub fn predict(&self, u_v: f64, temp_c: f64) -> f64 {
        match self {
            Self::Polynomial(p) => p.predict(u_v, temp_c),
            Self::Physical(p) => p.predict(u_v, temp_c),
        }
    }

    /// [`predict`](Self::predict) in single precision, as the `--precision f32` C
    /// export evaluates it.
    #[inline]
    pub fn predict_f32(&self, u_v: f32, temp_c: f32) -> f32 {
        match self {
            Self::Polynomial(p) => p.predict_f32(u_v, temp_c),
            Self::Physical(p) => p.predict_f32(u_v, temp_c),
        }
    }

    /// Whether the trend is defined at (u, T) without extrapolating: within the
    /// polynomial's ranges; for the physical trend, T within its range and the reading
    /// on the sensor curve.
    pub fn in_domain(&self, u_v: f64, temp_c: f64) -> bool {
        match self {
            Self::Polynomial(p) => p.in_range(u_v, temp_c),
            Self::Physical(p) => p.in_domain(u_v, temp_c),
        }
    }

    /// The degree (total degree of the polynomial; of u0, kd, kg in T for the physical).
    pub fn degree(&self) -> usize {
        match self {
            Self::Polynomial(p) => p.degree(),
            Self::Physical(p) => p.degree(),
        }
    }

    /// `polynomial` or `physical`.
    pub fn family(&self) -> &'static str {
        match self {
            Self::Polynomial(_) => "polynomial",
            Self::Physical(_) => PHYSICAL_KIND,
        }
    }

    /// RMS of the training residuals, deg/s.
    pub fn train_rms(&self) -> f64 {
        match self {
            Self::Polynomial(p) => p.train_rms(),
            Self::Physical(p) => p.train_rms(),
        }
    }

    /// The polynomial, if this is one.
    pub fn as_polynomial(&self) -> Option<&PolyModel> {
        match self {
            Self::Polynomial(p) => Some(p),
            Self::Physical(_) => None,
        }
    }
}

pub(crate) use crate::poly::check_samples;

#[cfg(test)]
mod tests;
