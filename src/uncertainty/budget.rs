//! The budget's data (what a model file stores) and its evaluation at one reading.

use serde::{Deserialize, Serialize};

use super::settings::{Averaging, UncertaintySettings};
use super::student::coverage_factor;
use crate::model_file::CalibrationModel;
use crate::points::CalibrationPoint;

/// Points whose temperatures differ by more than this from the previous one (in
/// temperature order) start a new set point, °C. Chamber set points are 5 °C or more
/// apart; a soaked plateau's temperature varies by tenths of a degree.
pub const SETPOINT_GAP_C: f64 = 2.0;

/// The verification scatter at one temperature set point and rate band.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScatterCell {
    /// Mean temperature of the cell's points, °C.
    pub temperature_c: f64,
    /// Rate band index (see [`UncertaintySettings::band_of`]).
    pub band: usize,
    /// Verification points in the cell.
    pub points: usize,
    /// RMS of the residuals ω − ω̂ about zero, deg/s (bias included).
    pub residual_rms_dps: f64,
    /// RMS over the points of their averaged voltage noise in rate units,
    /// `(s_u/√N)·|∂ω̂/∂u|`, deg/s: the part of the scatter that averaging changes.
    pub voltage_noise_rms_dps: f64,
    /// Pooled per-sample standard deviation of u, `√(mean s_u²)`, V.
    pub voltage_std_v: f64,
    /// Degrees of freedom of the pooled `s_u`: `Σ (N_i − 1)`; 0 when no point has
    /// sample statistics (a points table without `voltage_std_v` and `samples`), and
    /// then the voltage noise stays in the scatter and its own row is not stated.
    pub voltage_dof: f64,
}

/// Everything the budget needs at any reading, as the model file stores it under
/// `uncertainty`: the settings, the verification scatter per cell and the firmware
/// approximation's bound.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintyModel {
    /// The lab's inputs.
    pub settings: UncertaintySettings,
    /// N of the certificate's plateau averaging (1 for a single reading).
    pub averaging_samples: u64,
    /// The verification scatter per set point and band, set points in rising order.
    pub cells: Vec<ScatterCell>,
    /// Largest |ω̂_firmware − ω̂| over the modelling range, deg/s, of the firmware
    /// evaluation named by `firmware`.
    pub firmware_bound_dps: f64,
    /// Which firmware evaluation the bound is of (e.g. `float32 C source`).
    pub firmware: String,
}

/// GUM's evaluation types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum EvaluationType {
    /// By statistical analysis of a series of observations (GUM §4.2).
    A,
    /// By other means: specifications, bounds (GUM §4.3).
    B,
}

/// One row of the budget, at one reading.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BudgetRow {
    /// What the row is.
    pub component: String,
    /// Where its value comes from, and what it already contains.
    pub source: String,
    /// A or B.
    #[serde(rename = "type")]
    pub kind: EvaluationType,
    /// The unit of the input quantity (`deg/s`, `°C`, `V`, `1`).
    pub unit: String,
    /// The input's standard uncertainty u(x_i), in `unit` (deg/s for every row whose
    /// input is a rate); `None`: not stated.
    pub standard_uncertainty_dps: Option<f64>,
    /// |∂ω̂/∂x_i|, deg/s per `unit`.
    pub sensitivity: f64,
    /// `|c_i|·u(x_i)`, deg/s; `None`: not stated.
    pub contribution_dps: Option<f64>,
    /// Degrees of freedom ν_i; `None`: infinite.
    pub dof: Option<f64>,
}

/// The budget at one reading (u, T, N).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Budget {
    /// The reading's voltage, V.
    pub voltage_v: f64,
    /// The reading's temperature, °C.
    pub temperature_c: f64,
    /// Samples averaged.
    pub samples: u64,
    /// The compensated rate ω̂, deg/s.
    pub rate_est_dps: f64,
    /// The set point of the verification scatter used, °C.
    pub setpoint_c: f64,
    /// The rows.
    pub rows: Vec<BudgetRow>,
    /// u_c = √(Σ contribution²), deg/s.
    pub combined_dps: f64,
    /// Welch–Satterthwaite ν_eff = u_c⁴ / Σ (u_i⁴/ν_i) (GUM G.4.1); `None`: infinite.
    pub effective_dof: Option<f64>,
    /// k = t_p(ν_eff).
    pub coverage_factor: f64,
    /// p.
    pub coverage_probability: f64,
    /// U = k·u_c, deg/s.
    pub expanded_dps: f64,
}

/// ∂ω̂/∂u (deg/s per V) and ∂ω̂/∂T (deg/s per °C) at (u, T) by central differences
/// of 1e-4 of the modelling range of each input.
pub fn sensitivities(model: &CalibrationModel, voltage_v: f64, temp_c: f64) -> (f64, f64) {
    let [u, t] = &model.inputs().variables;
    let hu = 1e-4 * (u.max - u.min).abs().max(1e-6);
    let ht = 1e-4 * (t.max - t.min).abs().max(1e-3);
    let du = (model.rate_est_dps(voltage_v + hu, temp_c)
        - model.rate_est_dps(voltage_v - hu, temp_c))
        / (2.0 * hu);
    let dt = (model.rate_est_dps(voltage_v, temp_c + ht)
        - model.rate_est_dps(voltage_v, temp_c - ht))
        / (2.0 * ht);
    (du, dt)
}

/// Group `points` (sorted by temperature) into set points: runs of points no more
/// than [`SETPOINT_GAP_C`] apart. Returns index lists.
fn setpoint_groups(points: &[CalibrationPoint]) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].temperature_c.total_cmp(&points[b].temperature_c));
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut last = f64::NEG_INFINITY;
    for i in order {
        let t = points[i].temperature_c;
        match groups.last_mut() {
            Some(g) if t - last <= SETPOINT_GAP_C => g.push(i),
            _ => groups.push(vec![i]),
        }
        last = t;
    }
    groups
}

impl UncertaintyModel {
    /// The budget's data from the verification points (independent of the modelling
    /// set) of `model`: per set point and rate band, the residual RMS, its averaged
    /// voltage noise and the pooled voltage standard deviation.
    pub fn new(
        model: &CalibrationModel,
        verification: &[CalibrationPoint],
        settings: &UncertaintySettings,
        firmware_bound_dps: f64,
        firmware: &str,
    ) -> Self {
        let mut cells = Vec::new();
        for group in setpoint_groups(verification) {
            let temperature_c = group
                .iter()
                .map(|&i| verification[i].temperature_c)
                .sum::<f64>()
                / group.len() as f64;
            let bands = settings.rate_bands_dps.len() + 1;
            for band in 0..bands {
                let members: Vec<&CalibrationPoint> = group
                    .iter()
                    .map(|&i| &verification[i])
                    .filter(|p| settings.band_of(p.rate_dps) == band)
                    .collect();
                if members.is_empty() {
                    continue;
                }
                let n = members.len() as f64;
                let (mut r2, mut noise2, mut s2, mut dof) = (0.0, 0.0, 0.0, 0.0);
                let mut with_stats = 0usize;
                for p in &members {
                    let r = p.rate_dps - model.rate_est_dps(p.voltage_v, p.temperature_c);
                    r2 += r * r;
                    // A points table without sample statistics leaves the noise in
                    // the scatter (nothing is taken out, nothing put back).
                    let sem = p.voltage_sem_v();
                    if p.samples >= 2 && sem.is_finite() && p.voltage_std_v.is_finite() {
                        let (du, _) = sensitivities(model, p.voltage_v, p.temperature_c);
                        noise2 += (sem * du).powi(2);
                        s2 += p.voltage_std_v.powi(2);
                        dof += (p.samples - 1) as f64;
                        with_stats += 1;
                    }
                }
                cells.push(ScatterCell {
                    temperature_c,
                    band,
                    points: members.len(),
                    residual_rms_dps: (r2 / n).sqrt(),
                    voltage_noise_rms_dps: (noise2 / n).sqrt(),
                    voltage_std_v: (s2 / with_stats.max(1) as f64).sqrt(),
                    voltage_dof: dof,
                });
            }
        }
        let averaging_samples = match settings.averaging {
            Averaging::Single => 1,
            Averaging::Plateau => settings
                .averaging_samples
                .unwrap_or_else(|| median_samples(verification)),
        };
        Self {
            settings: settings.clone(),
            averaging_samples,
            cells,
            firmware_bound_dps,
            firmware: firmware.to_owned(),
        }
    }

    /// The budget at reading (u, T) averaged over `samples` samples: of the two set
    /// points around T (one outside their span), the larger U; `None` when the
    /// verification set has no point in the reading's rate band at those set points.
    pub fn at(
        &self,
        model: &CalibrationModel,
        voltage_v: f64,
        temp_c: f64,
        samples: u64,
    ) -> Option<Budget> {
        let rate = model.rate_est_dps(voltage_v, temp_c);
        let band = self.settings.band_of(rate);
        let in_band: Vec<&ScatterCell> = self.cells.iter().filter(|c| c.band == band).collect();
        let below = in_band
            .iter()
            .filter(|c| c.temperature_c <= temp_c)
            .max_by(|a, b| a.temperature_c.total_cmp(&b.temperature_c));
        let above = in_band
            .iter()
            .filter(|c| c.temperature_c > temp_c)
            .min_by(|a, b| a.temperature_c.total_cmp(&b.temperature_c));
        [below, above]
            .into_iter()
            .flatten()
            .map(|cell| self.budget_in(model, cell, voltage_v, temp_c, rate, samples.max(1)))
            .max_by(|a, b| a.expanded_dps.total_cmp(&b.expanded_dps))
    }

    fn budget_in(
        &self,
        model: &CalibrationModel,
        cell: &ScatterCell,
        voltage_v: f64,
        temp_c: f64,
        rate: f64,
        samples: u64,
    ) -> Budget {
        let s = &self.settings;
        let (du, dt) = sensitivities(model, voltage_v, temp_c);
        let rect = |a: Option<f64>| a.map(|a| a / 3f64.sqrt());
        let dps = "deg/s".to_owned();
        let row = |component: &str,
                   source: String,
                   kind,
                   unit: &str,
                   u: Option<f64>,
                   c: f64,
                   dof: Option<f64>| BudgetRow {
            component: component.to_owned(),
            source,
            kind,
            unit: unit.to_owned(),
            standard_uncertainty_dps: u,
            sensitivity: c.abs(),
            contribution_dps: u.map(|u| u * c.abs()),
            dof,
        };
        let not_stated = |key: &str| format!("not stated ([settings.uncertainty] {key})");
        let spec = |key: &str, a: Option<f64>, unit: &str, tail: &str| match a {
            Some(a) => format!("specification ±{a} {unit}, rectangular (a/√3); {tail}"),
            None => not_stated(key),
        };
        let scatter = (cell.residual_rms_dps.powi(2) - cell.voltage_noise_rms_dps.powi(2))
            .max(0.0)
            .sqrt();
        let band = s.band_label(cell.band);
        let mut rows = vec![
            row(
                "verification scatter",
                format!(
                    "RMS of ω − ω̂ over the {n} verification points at {t:.1} °C, {band}, less \
                     their averaged voltage noise; it contains the plateau repeatability, the \
                     model's estimation and interpolation error at points it was not trained \
                     on, the table's rate noise and the temperature noise",
                    n = cell.points,
                    t = cell.temperature_c
                ),
                EvaluationType::A,
                &dps,
                Some(scatter),
                1.0,
                Some(cell.points as f64),
            ),
            if cell.voltage_dof > 0.0 {
                row(
                    "voltage noise of the averaging",
                    format!(
                        "pooled sample standard deviation of u at this set point and band \
                         over N = {samples} samples (s_u/√N); the scatter row has this part \
                         removed"
                    ),
                    EvaluationType::A,
                    "V",
                    Some(cell.voltage_std_v / (samples as f64).sqrt()),
                    du,
                    Some(cell.voltage_dof),
                )
            } else {
                row(
                    "voltage noise of the averaging",
                    "not stated: the verification points carry no sample statistics \
                     (voltage_std_v, samples), so the scatter keeps its noise and U holds \
                     for readings averaged as the verification points were"
                        .to_owned(),
                    EvaluationType::A,
                    "V",
                    None,
                    du,
                    None,
                )
            },
            row(
                "firmware approximation",
                format!(
                    "largest deviation of the {} from ω̂ over the modelling range, \
                     rectangular (a/√3); not in the scatter, which is evaluated in double \
                     precision",
                    self.firmware
                ),
                EvaluationType::B,
                &dps,
                Some(self.firmware_bound_dps / 3f64.sqrt()),
                1.0,
                None,
            ),
            row(
                "reference rate, relative part",
                spec(
                    "reference_rate_relative",
                    s.reference_rate_relative,
                    "× rate",
                    "not in the scatter: both runs share the table, so the model learns its error",
                ),
                EvaluationType::B,
                "1",
                rect(s.reference_rate_relative),
                rate,
                None,
            ),
            row(
                "reference rate, absolute part",
                spec(
                    "reference_rate_dps",
                    s.reference_rate_dps,
                    "deg/s",
                    "not in the scatter: both runs share the table",
                ),
                EvaluationType::B,
                &dps,
                rect(s.reference_rate_dps),
                1.0,
                None,
            ),
        ];
        // The temperature sensor's and the voltage measurement's errors, each at
        // calibration and in use (independent), through their sensitivities.
        for (name, key, limit, unit, sensitivity) in [
            (
                "temperature sensor",
                "temperature_c",
                s.temperature_c,
                "°C",
                dt,
            ),
            ("voltage measurement", "voltage_v", s.voltage_v, "V", du),
        ] {
            for (stage, tail) in [
                (
                    "at calibration",
                    "the model learns it, so the scatter does not show it",
                ),
                ("in use", "independent of its error at calibration"),
            ] {
                rows.push(row(
                    &format!("{name} {stage}"),
                    spec(key, limit, unit, tail),
                    EvaluationType::B,
                    unit,
                    rect(limit),
                    sensitivity,
                    None,
                ));
            }
        }
        combine(
            rows,
            voltage_v,
            temp_c,
            samples,
            rate,
            cell.temperature_c,
            s.coverage_probability,
        )
    }
}

/// u_c, ν_eff (Welch–Satterthwaite) and U = k·u_c of `rows`.
fn combine(
    rows: Vec<BudgetRow>,
    voltage_v: f64,
    temperature_c: f64,
    samples: u64,
    rate_est_dps: f64,
    setpoint_c: f64,
    p: f64,
) -> Budget {
    let combined_dps = rows
        .iter()
        .filter_map(|r| r.contribution_dps)
        .map(|c| c * c)
        .sum::<f64>()
        .sqrt();
    let effective_dof = welch_satterthwaite(
        combined_dps,
        rows.iter()
            .filter_map(|r| r.contribution_dps.map(|c| (c, r.dof))),
    );
    let k = coverage_factor(p, effective_dof);
    Budget {
        voltage_v,
        temperature_c,
        samples,
        rate_est_dps,
        setpoint_c,
        rows,
        combined_dps,
        effective_dof,
        coverage_factor: k,
        coverage_probability: p,
        expanded_dps: k * combined_dps,
    }
}

/// ν_eff = u_c⁴ / Σ_i (u_i⁴/ν_i) over the contributions `(u_i, ν_i)` with finite ν_i
/// (JCGM 100:2008 G.4.1, Eq. G.2b); `None` (infinite) when every ν_i is infinite or
/// every contribution with finite ν_i is zero.
pub fn welch_satterthwaite(
    combined: f64,
    contributions: impl IntoIterator<Item = (f64, Option<f64>)>,
) -> Option<f64> {
    let denom: f64 = contributions
        .into_iter()
        .filter_map(|(u, nu)| nu.map(|nu| u.powi(4) / nu))
        .sum();
    (denom > 0.0).then(|| combined.powi(4) / denom)
}

/// The median sample count of `points` (1 for none).
fn median_samples(points: &[CalibrationPoint]) -> u64 {
    let mut n: Vec<u64> = points.iter().map(|p| p.samples).collect();
    n.sort_unstable();
    n.get(n.len() / 2).copied().unwrap_or(1).max(1)
}
