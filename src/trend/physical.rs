//! The paper's sensor equation as a trend: the inverse of Eq. 1,
//! `ω = asin((u − u0(T))/kd(T))/kg(T)`, with u0 (V), kd (V) and kg (rad per deg/s)
//! polynomials of degree D in the scaled temperature `T' = (2T − (max + min))/(max − min)`
//! (Chebyshev basis `T_k(T')`, the modelling set's range).
//!
//! Fit: weighted nonlinear least squares by Levenberg–Marquardt (Marquardt's diagonal
//! scaling) on the forward model `u = u0(T) + kd(T)·sin(kg(T)·ω)`, each residual
//! divided by the local slope `du/dω = kd·kg·cos(kg·ω)` (evaluated at the current
//! parameters), so that the fit minimises the rate residuals to first order without
//! taking an arcsine of a reading the current parameters cannot reach. The start is
//! the nominal calibration's shape: kg constant, chosen from a grid of nonlinearities
//! `kg·max|ω|` ∈ (0, 1.5] rad, and for each, u0(T) and kd(T) by linear least squares
//! (for a fixed kg the model is linear in them), so that `kd·kg` is the fitted scale
//! factor K0 at every temperature.
//!
//! Domain: a reading with `|u − u0(T)| > kd(T)` has no rate on the sensor curve; the
//! prediction then takes the arcsine at ±1 (the curve's end, a finite number) and
//! [`PhysicalModel::in_domain`] says it is out of range, which the model file reports
//! as an extrapolation.

use serde::{Deserialize, Serialize};

use crate::calib::Nominal;
use crate::poly::PolyError;

/// Highest degree of u0(T), kd(T), kg(T): beyond it a few temperature set points
/// cannot determine the coefficients.
pub const MAX_PHYSICAL_DEGREE: usize = 4;

/// The inverse sensor equation, fitted (see the module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PhysicalFields", into = "PhysicalFields")]
pub struct PhysicalModel {
    degree: usize,
    t_range_c: [f64; 2],
    u0_v: Vec<f64>,
    kd_v: Vec<f64>,
    kg_rad_per_dps: Vec<f64>,
    nominal: Option<Nominal>,
    train_rms: f64,
}

/// The serialised form: `kind = "physical"` marks it among the trend kinds.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PhysicalFields {
    kind: String,
    degree: usize,
    t_range_c: [f64; 2],
    u0_v: Vec<f64>,
    kd_v: Vec<f64>,
    kg_rad_per_dps: Vec<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    nominal: Option<Nominal>,
    train_rms: f64,
}

/// The `kind` value of a physical trend in a model file.
pub const PHYSICAL_KIND: &str = "physical";

impl From<PhysicalModel> for PhysicalFields {
    fn from(m: PhysicalModel) -> Self {
        Self {
            kind: PHYSICAL_KIND.to_owned(),
            degree: m.degree,
            t_range_c: m.t_range_c,
            u0_v: m.u0_v,
            kd_v: m.kd_v,
            kg_rad_per_dps: m.kg_rad_per_dps,
            nominal: m.nominal,
            train_rms: m.train_rms,
        }
    }
}

impl TryFrom<PhysicalFields> for PhysicalModel {
    type Error = PolyError;

    fn try_from(f: PhysicalFields) -> Result<Self, PolyError> {
        let invalid = |s: String| Err(PolyError::Invalid(s));
        if f.kind != PHYSICAL_KIND {
            return invalid(format!("kind = {:?}, expected {PHYSICAL_KIND:?}", f.kind));
        }
        if f.degree > MAX_PHYSICAL_DEGREE {
            return invalid(format!(
                "physical trend degree {} exceeds {MAX_PHYSICAL_DEGREE}",
                f.degree
            ));
        }
        for (name, c) in [
            ("u0_v", &f.u0_v),
            ("kd_v", &f.kd_v),
            ("kg_rad_per_dps", &f.kg_rad_per_dps),
        ] {
            if c.len() != f.degree + 1 {
                return invalid(format!(
                    "{name} has {} coefficients, expected {} for degree {}",
                    c.len(),
                    f.degree + 1,
                    f.degree
                ));
            }
            if let Some(i) = c.iter().position(|x| !x.is_finite()) {
                return invalid(format!("{name}[{i}] is not a finite number"));
            }
        }
        let [lo, hi] = f.t_range_c;
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return invalid(format!("t_range_c = [{lo}, {hi}] is not a finite range"));
        }
        if let Some(n) = f.nominal
            && !(n.k0_v_per_dps.is_finite() && n.k0_v_per_dps != 0.0 && n.u0_v.is_finite())
        {
            return invalid(format!(
                "nominal K0 = {}, u0 = {}: expected finite numbers, K0 ≠ 0",
                n.k0_v_per_dps, n.u0_v
            ));
        }
        if !(f.train_rms.is_finite() && f.train_rms >= 0.0) {
            return invalid(format!("train_rms {} out of range", f.train_rms));
        }
        Ok(Self {
            degree: f.degree,
            t_range_c: f.t_range_c,
            u0_v: f.u0_v,
            kd_v: f.kd_v,
            kg_rad_per_dps: f.kg_rad_per_dps,
            nominal: f.nominal,
            train_rms: f.train_rms,
        })
    }
}

/// `T_0(x) … T_D(x)` into a fixed array.
pub(super) fn chebyshev(x: f64, degree: usize) -> [f64; MAX_PHYSICAL_DEGREE + 1] {
    let mut t = [0.0; MAX_PHYSICAL_DEGREE + 1];
    t[0] = 1.0;
    if degree >= 1 {
        t[1] = x;
    }
    for k in 2..=degree.min(MAX_PHYSICAL_DEGREE) {
        t[k] = 2.0 * x * t[k - 1] - t[k - 2];
    }
    t
}

fn scale([lo, hi]: [f64; 2], x: f64) -> f64 {
    if hi <= lo {
        0.0
    } else {
        (2.0 * x - (hi + lo)) / (hi - lo)
    }
}

pub(super) fn dot(b: &[f64], c: &[f64]) -> f64 {
    b.iter().zip(c).map(|(b, c)| b * c).sum()
}

impl PhysicalModel {
    /// Fit the inverse sensor equation of degree `degree` to `inputs` = `[u_v, temp_c]`
    /// and `targets`: the rate ω (deg/s) when `nominal` is `None`, else the error
    /// Δω = ω − (u − u0)/K0 of that nominal calibration (the trend then predicts Δω).
    pub fn fit(
        degree: usize,
        inputs: &[[f64; 2]],
        targets: &[f64],
        nominal: Option<Nominal>,
    ) -> Result<Self, PolyError> {
        if degree > MAX_PHYSICAL_DEGREE {
            return Err(PolyError::Invalid(format!(
                "physical trend degree {degree}: expected 0 to {MAX_PHYSICAL_DEGREE}"
            )));
        }
        super::check_samples(inputs, targets)?;
        let n = inputs.len();
        let m = 3 * (degree + 1);
        if n < m {
            return Err(PolyError::TooFewSamples {
                degree,
                terms: m,
                samples: n,
            });
        }
        let (lo, hi) = inputs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                (l.min(x[1]), h.max(x[1]))
            });
        let t_range_c = [lo, hi];
        // A single temperature determines the constant terms only.
        let active = if hi > lo { degree + 1 } else { 1 };
        let rates: Vec<f64> = inputs
            .iter()
            .zip(targets)
            .map(|(x, y)| y + nominal.map_or(0.0, |n| n.omega_c_dps(x[0])))
            .collect();
        let basis: Vec<[f64; MAX_PHYSICAL_DEGREE + 1]> = inputs
            .iter()
            .map(|x| chebyshev(scale(t_range_c, x[1]), degree))
            .collect();
        let u: Vec<f64> = inputs.iter().map(|x| x[0]).collect();
        let problem = super::fit::Problem {
            u: &u,
            rates: &rates,
            basis: &basis,
            active,
        };
        let start = problem.start();
        let p = problem.levenberg_marquardt(start);
        let split = |k: usize| {
            let mut c = vec![0.0; degree + 1];
            c[..active].copy_from_slice(&p.as_slice()[k * active..(k + 1) * active]);
            c
        };
        let mut model = Self {
            degree,
            t_range_c,
            u0_v: split(0),
            kd_v: split(1),
            kg_rad_per_dps: split(2),
            nominal,
            train_rms: 0.0,
        };
        model.train_rms = crate::poly::train_rms(inputs, targets, |u, t| model.predict(u, t));
        if !model.train_rms.is_finite() {
            return Err(PolyError::Invalid(
                "the physical trend's fit did not converge to finite parameters".into(),
            ));
        }
        Ok(model)
    }

    /// `(u0, kd, kg)` at `temp_c` (V, V, rad per deg/s).
    pub fn parameters_at(&self, temp_c: f64) -> [f64; 3] {
        let b = chebyshev(scale(self.t_range_c, temp_c), self.degree);
        let b = &b[..=self.degree];
        [
            dot(b, &self.u0_v),
            dot(b, &self.kd_v),
            dot(b, &self.kg_rad_per_dps),
        ]
    }

    /// The trend at (u in V, T in °C): `asin(z)/kg` with `z = (u − u0)/kd` taken at
    /// ±1 beyond the curve's end, less `(u − u0_nom)/K0` for the error target; deg/s.
    pub fn predict(&self, u_v: f64, temp_c: f64) -> f64 {
        let [u0, kd, kg] = self.parameters_at(temp_c);
        let z = ((u_v - u0) / kd).clamp(-1.0, 1.0);
        let rate = z.asin() / kg;
        match self.nominal {
            Some(n) => rate - (u_v - n.u0_v) / n.k0_v_per_dps,
            None => rate,
        }
    }

    /// [`predict`](Self::predict) in single precision, as the `--precision f32` C
    /// export evaluates it (`asinf`): every constant rounded to `f32`, the same
    /// operations in the same order.
    pub fn predict_f32(&self, u_v: f32, temp_c: f32) -> f32 {
        let [lo, hi] = self.t_range_c;
        let x = if hi <= lo {
            0.0
        } else {
            (2.0 * temp_c - (hi + lo) as f32) / (hi - lo) as f32
        };
        let mut b = [0.0f32; MAX_PHYSICAL_DEGREE + 1];
        b[0] = 1.0;
        if self.degree >= 1 {
            b[1] = x;
        }
        for k in 2..=self.degree {
            b[k] = 2.0 * x * b[k - 1] - b[k - 2];
        }
        let eval = |c: &[f64]| {
            let mut acc = 0.0f32;
            for (bk, &ck) in b.iter().zip(c) {
                acc += *bk * ck as f32;
            }
            acc
        };
        let (u0, kd, kg) = (
            eval(&self.u0_v),
            eval(&self.kd_v),
            eval(&self.kg_rad_per_dps),
        );
        let z = ((u_v - u0) / kd).clamp(-1.0, 1.0);
        let rate = z.asin() / kg;
        match self.nominal {
            Some(n) => rate - (u_v - n.u0_v as f32) / n.k0_v_per_dps as f32,
            None => rate,
        }
    }

    /// Whether T lies in the modelling range and the reading on the sensor curve,
    /// `|u − u0(T)| ≤ kd(T)`.
    pub fn in_domain(&self, u_v: f64, temp_c: f64) -> bool {
        let [u0, kd, _] = self.parameters_at(temp_c);
        let [lo, hi] = self.t_range_c;
        (lo..=hi).contains(&temp_c) && (u_v - u0).abs() <= kd.abs()
    }

    /// Degree D of u0(T), kd(T), kg(T).
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Modelling range of T, `[min, max]`, °C.
    pub fn t_range_c(&self) -> [f64; 2] {
        self.t_range_c
    }

    /// Chebyshev coefficients of u0(T'), V.
    pub fn u0_v(&self) -> &[f64] {
        &self.u0_v
    }

    /// Chebyshev coefficients of kd(T'), V.
    pub fn kd_v(&self) -> &[f64] {
        &self.kd_v
    }

    /// Chebyshev coefficients of kg(T'), rad per deg/s.
    pub fn kg_rad_per_dps(&self) -> &[f64] {
        &self.kg_rad_per_dps
    }

    /// The nominal calibration subtracted for the error target (`None`: the trend
    /// predicts the rate).
    pub fn nominal(&self) -> Option<Nominal> {
        self.nominal
    }

    /// RMS of the training residuals, in the targets' unit.
    pub fn train_rms(&self) -> f64 {
        self.train_rms
    }
}
