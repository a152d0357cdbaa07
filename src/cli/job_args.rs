//! The flags that describe a calibration job — inputs, how they are read, every
//! stage's settings, the gyro and the acceptance limits — shared by `fogcal fit`,
//! `fogcal tune` and `fogcal job new`. Each maps onto a field of the library's
//! settings types ([`fogcal::session`]); a flag not given keeps the library's default.

use std::path::PathBuf;

use fogcal::model_file::{FirmwareSettings, Target};
use fogcal::rbf::InputMode;
use fogcal::report::{Setting, TrendSetting};
use fogcal::session::job::{AcceptanceLimits, GyroInfo, LabInfo};
use fogcal::session::{JobFile, ModelSettings, NominalSettings, RunInputs, Settings};
use fogcal::uncertainty::conformity::DecisionRule;
use fogcal::uncertainty::{Averaging, UncertaintySettings};

use super::import_args::{MappingArgs, PlateauArgs};

/// Input scaling, as named on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InputsArg {
    /// No scaling, as MATLAB's newrb (spread in mixed V/°C units).
    Raw,
    /// u and T each mapped to [−1, 1] by the modelling set's range.
    Scaled,
}

impl From<InputsArg> for InputMode {
    fn from(a: InputsArg) -> Self {
        match a {
            InputsArg::Raw => InputMode::Raw,
            InputsArg::Scaled => InputMode::Scaled,
        }
    }
}

/// Network target, as named on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TargetArg {
    /// The angular-rate error Δω (the paper's method).
    Error,
    /// The angular rate ω directly (the paper's ref. [3]).
    Rate,
}

impl From<TargetArg> for Target {
    fn from(a: TargetArg) -> Self {
        match a {
            TargetArg::Error => Target::Error,
            TargetArg::Rate => Target::Rate,
        }
    }
}

/// The modelling and verification runs' files.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Modelling points (from `fogcal points` or `fogcal split`), or the modelling
    /// run's raw turntable log. A points file with a `set` column contributes its
    /// modelling points.
    #[arg(long, value_name = "M.csv")]
    pub modelling: PathBuf,
    /// Verification points, or the verification run's raw turntable log. A points
    /// file with a `set` column contributes its verification points (so one split
    /// file may be given to both flags).
    #[arg(long, value_name = "V.csv")]
    pub verification: PathBuf,
    /// Thermostat log of the modelling run, when --modelling is a raw turntable log.
    #[arg(long, value_name = "F")]
    pub modelling_thermostat: Option<PathBuf>,
    /// Thermostat log of the verification run, when --verification is a raw log.
    #[arg(long, value_name = "F")]
    pub verification_thermostat: Option<PathBuf>,
    #[command(flatten)]
    pub mapping: MappingArgs,
}

impl RunArgs {
    /// Both runs' inputs (the same reading settings for both).
    pub fn inputs(&self) -> [RunInputs; 2] {
        let import = self.mapping.import_settings();
        [
            (&self.modelling, &self.modelling_thermostat),
            (&self.verification, &self.verification_thermostat),
        ]
        .map(|(turntable, thermostat)| RunInputs {
            turntable: Some(turntable.clone()),
            thermostat: thermostat.clone(),
            import: import.clone(),
        })
    }
}

/// The model stage's flags ([`ModelSettings`]).
#[derive(Debug, Clone, clap::Args)]
pub struct ModelArgs {
    /// Spread (distance at which a neuron's output is 0.5, network input units), or
    /// `auto` to choose it by cross-validation on the modelling set. The paper: 0.96.
    #[arg(long, value_name = "S|auto", allow_negative_numbers = true,
          default_value_t = ModelSettings::default().spread)]
    pub spread: Setting,
    /// Mean squared error goal, (deg/s)², or `auto`. The paper: 5e-6.
    #[arg(long, value_name = "G|auto", allow_negative_numbers = true,
          default_value_t = ModelSettings::default().goal)]
    pub goal: Setting,
    /// The ridge parameter λ ≥ 0 of regularised selection (Chen, Chng & Alkadhimi
    /// 1996), or `auto`: chosen by cross-validation with the spread or goal when either
    /// is `auto`, else 1e-10 (the smallest ridge, which keeps training well posed). `0`
    /// trains exactly as MATLAB's newrb (the paper's method, dependent neurons
    /// included).
    #[arg(long, value_name = "λ|auto", default_value_t = ModelSettings::default().regularization)]
    pub regularization: Setting,
    /// A trend under the network: `auto` (the family and degree whose trend alone has
    /// the smallest float32-safe CV RMS on the modelling set: polynomial degrees 0 to
    /// 10 and physical degrees 0 to 4; none with `--regularization 0`, exact newrb),
    /// `none` (the network alone, as in the paper), a polynomial degree 0 to 10, or
    /// `physical[:D]`: the inverse of the sensor equation u = u0 + kd·sin(kg·ω) with
    /// u0, kd, kg polynomials of degree D (default 2) in T. The network then models
    /// what the trend leaves, with small weights that single precision can add up.
    #[arg(long, value_name = "auto|none|D|physical[:D]", default_value_t = ModelSettings::default().trend)]
    pub trend: TrendSetting,
    /// Most neurons to add [default: one per modelling point].
    #[arg(long, value_name = "N")]
    pub max_neurons: Option<usize>,
    /// Input scaling [default: scaled].
    #[arg(long, value_enum)]
    pub inputs: Option<InputsArg>,
    /// What the network learns [default: error].
    #[arg(long, value_enum)]
    pub target: Option<TargetArg>,
    /// Nominal scale factor K0, V per deg/s (with --u0) [default: fitted on the
    /// modelling points with |rate| ≤ 10 deg/s at the temperature nearest 20 °C].
    #[arg(long, value_name = "K", requires = "u0", allow_negative_numbers = true)]
    pub k0: Option<f64>,
    /// Zero-rate output u0, V (with --k0).
    #[arg(long, value_name = "U", requires = "k0", allow_negative_numbers = true)]
    pub u0: Option<f64>,
    /// Folds of the cross-validations (settings search, polynomial degree).
    #[arg(long, value_name = "K", default_value_t = ModelSettings::default().folds)]
    pub folds: usize,
    /// Also train the rate-target network and the polynomial baseline on the same
    /// split, and report them under the report's `comparison` key.
    #[arg(long)]
    pub compare: bool,
}

impl ModelArgs {
    /// The model settings these flags give.
    pub fn model_settings(&self) -> ModelSettings {
        let d = ModelSettings::default();
        ModelSettings {
            spread: self.spread,
            goal: self.goal,
            regularization: self.regularization,
            trend: self.trend,
            max_neurons: self.max_neurons,
            inputs: self.inputs.map_or(d.inputs, Into::into),
            target: self.target.map_or(d.target, Into::into),
            folds: self.folds,
            compare: self.compare,
        }
    }

    /// K0/u0 from the data sheet when given, else fitted.
    pub fn nominal_settings(&self) -> NominalSettings {
        match (self.k0, self.u0) {
            (Some(k0_v_per_dps), Some(u0_v)) => NominalSettings::DataSheet { k0_v_per_dps, u0_v },
            _ => NominalSettings::Fitted,
        }
    }
}

/// The gyro, the operator and the acceptance limits, for the calibration report.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct RecordArgs {
    /// The gyro's serial number.
    #[arg(long, value_name = "SN")]
    pub serial: Option<String>,
    /// The gyro's type (model designation).
    #[arg(long, value_name = "TYPE")]
    pub gyro_type: Option<String>,
    /// The operator's name.
    #[arg(long, value_name = "NAME")]
    pub operator: Option<String>,
    /// The laboratory.
    #[arg(long, value_name = "NAME")]
    pub lab: Option<String>,
    /// Acceptance limit: largest verification RMS after compensation, deg/s.
    #[arg(long, value_name = "DPS")]
    pub accept_rms_dps: Option<f64>,
    /// Acceptance limit: largest |error| on the verification set after compensation,
    /// deg/s.
    #[arg(long, value_name = "DPS")]
    pub accept_max_dps: Option<f64>,
    /// Acceptance limit: smallest reduction of the verification RMS by the
    /// compensation, %.
    #[arg(long, value_name = "PCT")]
    pub accept_min_reduction_pct: Option<f64>,
    /// How --accept-max-dps is judged at each verification point (ILAC-G8): simple
    /// acceptance, or guarded acceptance with guard band w = U.
    #[arg(long, value_enum, default_value_t = DecisionRuleArg::Simple)]
    pub decision_rule: DecisionRuleArg,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum DecisionRuleArg {
    #[default]
    Simple,
    Guarded,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AveragingArg {
    Plateau,
    Single,
}

/// The lab's inputs to the uncertainty budget (`[settings.uncertainty]`): each
/// specification is the ± half-width of a rectangular distribution; unset ones are
/// listed as "not stated".
#[derive(Debug, Clone, Default, clap::Args)]
pub struct UncertaintyArgs {
    /// Rate table reference error, relative part: ± fraction of the rate (1e-4 = ±0.01 %).
    #[arg(long, value_name = "FRACTION")]
    pub ref_rate_rel: Option<f64>,
    /// Rate table reference error, absolute part, ± deg/s.
    #[arg(long, value_name = "DPS")]
    pub ref_rate_dps: Option<f64>,
    /// Temperature sensor error, ± °C.
    #[arg(long, value_name = "C", allow_negative_numbers = true)]
    pub temp_error_c: Option<f64>,
    /// Voltage measurement error, ± V.
    #[arg(long, value_name = "V", allow_negative_numbers = true)]
    pub voltage_error_v: Option<f64>,
    /// The averaging the certificate's U applies to: a plateau mean, or one reading.
    #[arg(long, value_enum)]
    pub averaging: Option<AveragingArg>,
    /// N of the plateau mean (default: the verification points' median sample count).
    #[arg(long, value_name = "N")]
    pub averaging_samples: Option<u64>,
    /// Coverage probability of U (default 0.95).
    #[arg(long, value_name = "P")]
    pub coverage_probability: Option<f64>,
}

impl UncertaintyArgs {
    /// The uncertainty settings these flags give (unset ones at the library's defaults).
    pub fn settings(&self) -> UncertaintySettings {
        let d = UncertaintySettings::default();
        UncertaintySettings {
            reference_rate_relative: self.ref_rate_rel,
            reference_rate_dps: self.ref_rate_dps,
            temperature_c: self.temp_error_c,
            voltage_v: self.voltage_error_v,
            averaging: match self.averaging {
                Some(AveragingArg::Plateau) => Averaging::Plateau,
                Some(AveragingArg::Single) => Averaging::Single,
                None => d.averaging,
            },
            averaging_samples: self.averaging_samples,
            coverage_probability: self.coverage_probability.unwrap_or(d.coverage_probability),
            ..d
        }
    }
}

/// Everything that describes one calibration job on the command line.
#[derive(Debug, Clone, clap::Args)]
pub struct JobArgs {
    #[command(flatten)]
    pub runs: RunArgs,
    #[command(flatten)]
    pub plateau: PlateauArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub record: RecordArgs,
    #[command(flatten)]
    pub uncertainty: UncertaintyArgs,
    /// What firmware evaluations outside the range return: stored in the model file
    /// (`out_of_range`) and in the job (`[settings.firmware] out_of_range`) [default:
    /// clamp].
    #[arg(long, value_enum)]
    pub out_of_range: Option<super::export::OutOfRangeArg>,
}

impl JobArgs {
    /// The settings of every stage.
    pub fn settings(&self) -> Settings {
        Settings {
            plateau: self.plateau.plateau_settings(),
            nominal: self.model.nominal_settings(),
            split: Default::default(),
            model: self.model.model_settings(),
            firmware: FirmwareSettings {
                out_of_range: self.out_of_range.map(Into::into).unwrap_or_default(),
                ..Default::default()
            },
            uncertainty: self.uncertainty.settings(),
        }
    }

    /// The job these flags describe (outputs at their defaults).
    pub fn job_file(&self) -> JobFile {
        let [modelling, verification] = self.runs.inputs();
        let r = &self.record;
        let text = |s: &Option<String>| s.clone().unwrap_or_default();
        JobFile {
            gyro: GyroInfo {
                serial: text(&r.serial),
                kind: text(&r.gyro_type),
                notes: String::new(),
            },
            lab: LabInfo {
                operator: text(&r.operator),
                lab: text(&r.lab),
            },
            acceptance: AcceptanceLimits {
                verification_rms_dps: r.accept_rms_dps,
                verification_max_abs_dps: r.accept_max_dps,
                verification_min_rms_reduction_pct: r.accept_min_reduction_pct,
                decision_rule: match r.decision_rule {
                    DecisionRuleArg::Simple => DecisionRule::Simple,
                    DecisionRuleArg::Guarded => DecisionRule::Guarded,
                },
            },
            ..JobFile::new(modelling, verification, self.settings())
        }
    }
}
