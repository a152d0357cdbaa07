use serde::{Deserialize, Serialize};

/// Which set a point belongs to after a split (recorded in the points file's `set`
/// column so that a split is reproducible from the data alone).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SetRole {
    /// Used to train the model (the paper's "modelling data").
    Modelling,
    /// Held back to test the model (the paper's "verification data").
    Verification,
}

impl SetRole {
    /// The name written in the points file: `modelling` or `verification`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Modelling => "modelling",
            Self::Verification => "verification",
        }
    }

    /// Parse `modelling` / `verification` (case-insensitive; `modeling` accepted).
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "modelling" | "modeling" => Some(Self::Modelling),
            "verification" => Some(Self::Verification),
            _ => None,
        }
    }
}

/// One calibration point: the averages over one rate plateau of a turntable log.
///
/// `rate_dps` is the true input rate ω (the paper's ω_z), the mean of the table's
/// measured rate over the plateau; `voltage_v` is the mean gyro output u and
/// `temperature_c` the mean temperature T over the same samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationPoint {
    /// Mean temperature over the plateau, °C.
    pub temperature_c: f64,
    /// Mean measured table rate over the plateau, deg/s.
    pub rate_dps: f64,
    /// Mean gyro output voltage u, V.
    pub voltage_v: f64,
    /// Sample standard deviation of u over the plateau, V.
    pub voltage_std_v: f64,
    /// Number of samples averaged.
    pub samples: u64,
    /// Time of the first sample averaged, s (the log's own clock).
    pub t_start_s: f64,
    /// Time of the last sample averaged, s.
    pub t_end_s: f64,
    /// The commanded table rate, deg/s, when the log has a command column.
    pub command_dps: Option<f64>,
    /// Temperature excursion (max − min) over the plateau, °C.
    pub temp_span_c: f64,
    /// Whether the temperature was steady over the plateau (span within tolerance).
    /// An unsettled point is kept but flagged: the chamber had not soaked.
    pub temp_stable: bool,
    /// The set this point was assigned to by a split, if any.
    pub set: Option<SetRole>,
}

impl CalibrationPoint {
    /// Duration of the averaged part of the plateau, s.
    pub fn dwell_s(&self) -> f64 {
        self.t_end_s - self.t_start_s
    }

    /// Standard error of the mean voltage, V: `voltage_std_v / sqrt(samples)`.
    pub fn voltage_sem_v(&self) -> f64 {
        if self.samples == 0 {
            f64::NAN
        } else {
            self.voltage_std_v / (self.samples as f64).sqrt()
        }
    }
}
