//! The calibration model a model file holds, and its predictions.

use serde::{Deserialize, Serialize};

use super::bounded;
use super::health::Health;
use super::provenance::Provenance;
use super::validate::{ModelError, validate};
use super::{FORMAT_NAME, SCHEMA_VERSION};
use crate::calib::Nominal;
use crate::firmware::OutOfRange;
use crate::rbf::kernel::{dist2, radbas_sq};
use crate::rbf::{InputMode, InputScaling, RbfModel};
use crate::trend::Trend;
use crate::uncertainty::UncertaintyModel;

/// What the network learnt (the paper's comparison, section 4.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Target {
    /// The angular-rate error `Δω = f(u, T)`; the compensated rate is
    /// `ω̂ = ω_c + Δω̂` (the paper's method, Eq. 9).
    Error,
    /// The rate itself, `ω = f(u, T)` (direct modelling, the paper's reference \[3\]).
    Rate,
}

impl Target {
    /// The name used on the command line and in files: `error` or `rate`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Error => "error",
            Self::Rate => "rate",
        }
    }
}

/// One network input: its name and unit, its scaling and its modelling range.
///
/// The network coordinate is `x = (value − offset)/half_range`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputVariable {
    /// `u` (gyro output voltage) or `T` (temperature).
    pub name: String,
    /// `V` for u, `°C` for T.
    pub unit: String,
    /// Subtracted from the value, in its unit.
    pub offset: f64,
    /// Divides the value after the offset, in its unit; positive.
    pub half_range: f64,
    /// Smallest value in the modelling set, in its unit.
    pub min: f64,
    /// Largest value in the modelling set, in its unit; outside `[min, max]` the
    /// network extrapolates.
    pub max: f64,
}

/// The network's inputs: u (V) then T (°C).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inputs {
    /// Raw or scaled.
    pub mode: InputMode,
    /// `[u, T]`, in that order.
    pub variables: [InputVariable; 2],
}

impl Inputs {
    /// Inputs with the given mode, `offset`, `half_range` and modelling range, each
    /// `[u (V), T (°C)]`, named and with units filled in.
    pub fn new(
        mode: InputMode,
        offset: [f64; 2],
        half_range: [f64; 2],
        min: [f64; 2],
        max: [f64; 2],
    ) -> Self {
        let var = |k: usize, name: &str, unit: &str| InputVariable {
            name: name.to_owned(),
            unit: unit.to_owned(),
            offset: offset[k],
            half_range: half_range[k],
            min: min[k],
            max: max[k],
        };
        Self {
            mode,
            variables: [var(0, "u", "V"), var(1, "T", "°C")],
        }
    }

    /// The inputs of a trained network: its scaling and modelling range.
    pub fn from_scaling(s: &InputScaling) -> Self {
        Self::new(s.mode, s.offset, s.half_range, s.min, s.max)
    }

    /// Network coordinates `[(u − offset_u)/half_range_u, (T − offset_T)/half_range_T]`
    /// (the same operations as [`InputScaling::apply`]).
    #[inline]
    pub fn to_network(&self, voltage_v: f64, temperature_c: f64) -> [f64; 2] {
        let [u, t] = &self.variables;
        [
            (voltage_v - u.offset) / u.half_range,
            (temperature_c - t.offset) / t.half_range,
        ]
    }

    /// Whether (u, T) lies outside the modelling range of u or of T.
    pub fn is_extrapolation(&self, voltage_v: f64, temperature_c: f64) -> bool {
        let [u, t] = &self.variables;
        !(u.min..=u.max).contains(&voltage_v) || !(t.min..=t.max).contains(&temperature_c)
    }
}

/// The RBF network `y(x) = Σ_j w_j·exp(−b²‖x − c_j‖²) + b2` in network coordinates x.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Network {
    /// Number of hidden neurons; stated first so that a loader can refuse an absurd
    /// size before reading the arrays.
    pub neurons: usize,
    /// Shared neuron bias `b = sqrt(−ln 0.5)/spread`, per network input unit.
    pub b: f64,
    /// Distance at which a neuron's output falls to 0.5, network input units.
    pub spread: f64,
    /// Neuron centres `c_j` in network coordinates, in the order training chose them.
    #[serde(deserialize_with = "bounded::neuron_vec")]
    pub centres: Vec<[f64; 2]>,
    /// Output weights `w_j`, target units (deg/s).
    #[serde(deserialize_with = "bounded::neuron_vec")]
    pub weights: Vec<f64>,
    /// Output bias `b2`, target units (deg/s).
    pub output_bias: f64,
}

impl Network {
    /// The network of a trained model.
    pub fn from_rbf(m: &RbfModel) -> Self {
        Self {
            neurons: m.neurons(),
            b: m.b(),
            spread: m.training().spread,
            centres: m.centres().to_vec(),
            weights: m.weights().to_vec(),
            output_bias: m.output_bias(),
        }
    }

    /// The output at network coordinates `x`: `Σ_j w_j·exp(−(b²·‖x − c_j‖²)) + b2`,
    /// summed in centre order, then the bias added: the operations, in the order, of
    /// [`RbfModel::predict_network`] and of the exported C code.
    #[inline]
    pub fn output(&self, x: [f64; 2]) -> f64 {
        let b2 = self.b * self.b;
        let mut acc = 0.0;
        for (&c, &w) in self.centres.iter().zip(&self.weights) {
            acc += w * radbas_sq(b2, dist2(x, c));
        }
        acc + self.output_bias
    }
}

/// A model's estimates at one (u, T), deg/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Nominal rate ω_c = (u − u0)/K0.
    pub omega_c_dps: f64,
    /// Estimated rate error Δω̂.
    pub delta_omega_est_dps: f64,
    /// Compensated rate ω̂.
    pub rate_est_dps: f64,
}

/// A trained calibration model: nominal calibration, RBF network and provenance; what
/// a model file holds (see [the module docs](super) for the format).
///
/// Every `CalibrationModel` is valid: it is only made by [`CalibrationModel::from_parts`]
/// or by loading, which both run the same checks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationModel {
    pub(super) format: String,
    pub(super) schema_version: u32,
    pub(super) target: Target,
    pub(super) inputs: Inputs,
    pub(super) network: Network,
    /// The trend under the network (absent: none, as in `newrb`): a polynomial
    /// object as it always was, or one with `"kind": "physical"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) trend: Option<Trend>,
    pub(super) nominal: Nominal,
    pub(super) provenance: Provenance,
    /// Numerical health, measured when the model was made (absent in older files).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) health: Option<Health>,
    /// The uncertainty budget's data (absent: no budget was made).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) uncertainty: Option<UncertaintyModel>,
    /// What firmware evaluations outside the range return (absent: the default,
    /// [`OutOfRange::Clamp`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) out_of_range: Option<OutOfRange>,
}

impl CalibrationModel {
    /// A model from its parts, checked as a loaded file is (finite numbers, consistent
    /// lengths, `b > 0`, K0 ≠ 0, sane sizes); the error names the offending field by
    /// its path in the file, e.g. `network.weights[17]`. Its [`Health`] is measured
    /// here and saved with it.
    pub fn from_parts(
        target: Target,
        inputs: Inputs,
        network: Network,
        trend: Option<Trend>,
        nominal: Nominal,
        provenance: Provenance,
    ) -> Result<Self, ModelError> {
        let model = Self {
            format: FORMAT_NAME.to_owned(),
            schema_version: SCHEMA_VERSION,
            target,
            inputs,
            network,
            trend,
            nominal,
            provenance,
            health: None,
            uncertainty: None,
            out_of_range: None,
        };
        validate(&model)?;
        let health = Health::of(&model);
        Ok(Self {
            health: Some(health),
            ..model
        })
    }

    /// This model with the uncertainty budget's data `u`, checked as a loaded file is.
    pub fn with_uncertainty(self, u: UncertaintyModel) -> Result<Self, ModelError> {
        let model = Self {
            uncertainty: Some(u),
            ..self
        };
        validate(&model)?;
        Ok(model)
    }

    /// The uncertainty budget's data, when the model has a budget.
    pub fn uncertainty(&self) -> Option<&UncertaintyModel> {
        self.uncertainty.as_ref()
    }

    /// The expanded uncertainty U (deg/s) of the compensated rate at the reading
    /// (u in V, T in °C) averaged over `samples` samples (see
    /// [`UncertaintyModel::at`]); `None` without a budget, or where the verification
    /// set has no point in the reading's rate band.
    pub fn expanded_uncertainty_dps(
        &self,
        voltage_v: f64,
        temp_c: f64,
        samples: u64,
    ) -> Option<f64> {
        let u = self.uncertainty.as_ref()?;
        u.at(self, voltage_v, temp_c, samples)
            .map(|b| b.expanded_dps)
    }

    /// The numerical health measured when the model was made; `None` for a file
    /// written before fogcal stored it (then [`Health::of`] measures it).
    pub fn health(&self) -> Option<&Health> {
        self.health.as_ref()
    }

    /// The stored health, or, for an older file, a fresh measurement.
    pub fn health_or_measure(&self) -> Health {
        self.health.unwrap_or_else(|| Health::of(self))
    }

    /// The model file of a trained network: `fit` learnt `target` on inputs (u, T)
    /// with the nominal calibration `nominal`; `provenance` usually comes from
    /// [`Provenance::of_fit`]. Its predictions equal `fit.predict` bit for bit.
    pub fn from_fit(
        target: Target,
        fit: &RbfModel,
        nominal: Nominal,
        provenance: Provenance,
    ) -> Result<Self, ModelError> {
        Self::from_parts(
            target,
            Inputs::from_scaling(fit.scaling()),
            Network::from_rbf(fit),
            fit.trend().cloned(),
            nominal,
            provenance,
        )
    }

    /// What firmware evaluations outside the range return (model-file key
    /// `out_of_range`; [`OutOfRange::Clamp`] when the file does not say).
    pub fn out_of_range(&self) -> OutOfRange {
        self.out_of_range.unwrap_or_default()
    }

    /// The model with the out-of-range policy `policy`.
    pub fn with_out_of_range(self, policy: OutOfRange) -> Self {
        Self {
            out_of_range: Some(policy),
            ..self
        }
    }

    /// The model with the gyro serial `serial` in its provenance (`None` removes it).
    pub fn with_serial(mut self, serial: Option<String>) -> Self {
        self.provenance.serial = serial;
        self
    }

    /// What the network predicts.
    pub fn target(&self) -> Target {
        self.target
    }

    /// The inputs, their scaling and modelling range.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// The RBF network.
    pub fn network(&self) -> &Network {
        &self.network
    }

    /// The nominal calibration K0, u0 (paper Eq. 2).
    pub fn nominal(&self) -> &Nominal {
        &self.nominal
    }

    /// How the model was made.
    pub fn provenance(&self) -> &Provenance {
        &self.provenance
    }

    /// The trend under the network, if any.
    pub fn trend(&self) -> Option<&Trend> {
        self.trend.as_ref()
    }

    /// The raw output at (u in V, T in °C), target units (deg/s): the trend, if any,
    /// plus the network, as [`RbfModel::predict`] computes it.
    #[inline]
    pub fn network_output(&self, voltage_v: f64, temperature_c: f64) -> f64 {
        let network = self
            .network
            .output(self.inputs.to_network(voltage_v, temperature_c));
        match &self.trend {
            Some(p) => p.predict(voltage_v, temperature_c) + network,
            None => network,
        }
    }

    /// Nominal rate `ω_c = (u − u0)/K0`, deg/s (paper Eq. 2).
    #[inline]
    pub fn omega_c_dps(&self, voltage_v: f64) -> f64 {
        self.nominal.omega_c_dps(voltage_v)
    }

    /// Estimated angular-rate error `Δω̂`, deg/s: the network output for the `error`
    /// target, `ω̂ − ω_c` for the `rate` target.
    #[inline]
    pub fn delta_omega_est_dps(&self, voltage_v: f64, temperature_c: f64) -> f64 {
        let y = self.network_output(voltage_v, temperature_c);
        match self.target {
            Target::Error => y,
            Target::Rate => y - self.omega_c_dps(voltage_v),
        }
    }

    /// Compensated angular rate `ω̂`, deg/s: `ω_c + Δω̂` for the `error` target
    /// (paper section 3), the network output for the `rate` target.
    #[inline]
    pub fn rate_est_dps(&self, voltage_v: f64, temperature_c: f64) -> f64 {
        let y = self.network_output(voltage_v, temperature_c);
        match self.target {
            Target::Error => self.omega_c_dps(voltage_v) + y,
            Target::Rate => y,
        }
    }

    /// ω_c, Δω̂ and ω̂ at (u in V, T in °C) with one network evaluation; each equals
    /// what [`omega_c_dps`](Self::omega_c_dps), [`delta_omega_est_dps`](Self::delta_omega_est_dps)
    /// and [`rate_est_dps`](Self::rate_est_dps) return, bit for bit.
    #[inline]
    pub fn estimate(&self, voltage_v: f64, temperature_c: f64) -> Estimate {
        let y = self.network_output(voltage_v, temperature_c);
        let omega_c_dps = self.omega_c_dps(voltage_v);
        let (delta_omega_est_dps, rate_est_dps) = match self.target {
            Target::Error => (y, omega_c_dps + y),
            Target::Rate => (y - omega_c_dps, y),
        };
        Estimate {
            omega_c_dps,
            delta_omega_est_dps,
            rate_est_dps,
        }
    }

    /// Whether (u, T) lies outside the modelling range of u or of T, where the network
    /// extrapolates and its estimate is not backed by calibration data, or, with a
    /// physical trend, off the sensor curve (`|u − u0(T)| > kd(T)`), where the
    /// arcsine has no value and the trend returns the curve's end.
    pub fn is_extrapolation(&self, voltage_v: f64, temperature_c: f64) -> bool {
        self.inputs.is_extrapolation(voltage_v, temperature_c)
            || matches!(&self.trend, Some(Trend::Physical(p)) if !p.in_domain(voltage_v, temperature_c))
    }
}
