//! What really happened in a simulated session (`truth.json`): the gyro's true
//! parameters, its factory calibration, the plan, and every plateau's true values, so
//! that tests can check what the calibration pipeline recovers.

use serde::{Deserialize, Serialize};

use super::gyro::{FactoryCalibration, GyroModel};
use super::plan::ExperimentPlan;
use super::run::SimulatedRun;

/// Identifies the layout of `truth.json`.
pub const TRUTH_FORMAT: &str = "fogcal-sim-truth/1";

/// The content of `truth.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SessionTruth {
    /// Always [`TRUTH_FORMAT`].
    pub format: String,
    /// The seed the session was generated with.
    pub seed: u64,
    /// The gyro's true parameters.
    pub gyro: GyroModel,
    /// The data sheet's K0 and u0 (±10 deg/s least squares at 20 °C, noise-free).
    pub factory: FactoryCalibration,
    /// The plan both runs followed.
    pub plan: ExperimentPlan,
    /// Modelling run, then verification run.
    pub runs: Vec<RunTruth>,
    /// The session's drawn instrument errors, when the plan has any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instrument_errors: Option<super::DrawnErrors>,
}

/// The truth about one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunTruth {
    /// `modelling` or `verification`.
    pub name: String,
    /// File name of the run's turntable log inside the session directory.
    pub turntable_file: String,
    /// File name of the run's thermostat log.
    pub thermostat_file: String,
    /// Campaign day the run was acquired on.
    pub day: u32,
    /// Time of the first thermostat row, s.
    pub thermostat_start_s: f64,
    /// Time of the last thermostat row, s.
    pub thermostat_end_s: f64,
    /// Number of rows in the turntable log (header excluded).
    pub turntable_rows: u64,
    /// Number of rows in the thermostat log (header excluded).
    pub thermostat_rows: u64,
    /// One entry per set point, in the order they were run.
    pub setpoints: Vec<SetpointTruth>,
    /// One entry per commanded rate per set point, in time order.
    pub plateaus: Vec<PlateauTruth>,
    /// The oracle floor, deg/s: the RMS over the plateaus of
    /// `oracle_rate_dps − rate_cmd_dps`, the error of the exact inverse of the true
    /// output curve at the measured voltages. No calibration model can do better on
    /// average, since it sees only those voltages.
    #[serde(default)]
    pub oracle_rms_dps: Option<f64>,
}

/// One set point of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetpointTruth {
    /// The chamber set point, °C.
    pub setpoint_c: f64,
    /// Where the chamber air settles (set point + the controller's static error), °C.
    pub chamber_target_c: f64,
    /// Time the set point was applied, s.
    pub setpoint_time_s: f64,
    /// Time of the sweep's first turntable sample, s (the soak ends).
    pub sweep_start_s: f64,
    /// End of the sweep's last hold, s.
    pub sweep_end_s: f64,
}

/// One rate plateau: the table holding a commanded rate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlateauTruth {
    /// The chamber set point, °C.
    pub setpoint_c: f64,
    /// The commanded (and, while holding, true) rate ω, deg/s.
    pub rate_cmd_dps: f64,
    /// When the command was given, s (the table starts ramping).
    pub command_time_s: f64,
    /// When the table reached the commanded rate, s (the hold starts).
    pub t_start_s: f64,
    /// When the hold ends (the next command), s.
    pub t_end_s: f64,
    /// Logged samples with `t_start_s ≤ t < t_end_s`.
    pub samples: u64,
    /// Mean true internal temperature of the gyro over those samples, °C.
    pub temp_gyro_c: f64,
    /// Mean true chamber air temperature over those samples, °C.
    pub temp_chamber_c: f64,
    /// Mean noise-free output over those samples, including the repeatability
    /// offset, V: what an infinitely long plateau would average to.
    pub voltage_v: f64,
    /// The plateau's run-to-run repeatability offset, V (included in `voltage_v`).
    pub repeatability_offset_v: f64,
    /// Standard deviation of the white output noise of each sample, V.
    pub noise_sigma_v: f64,
    /// Δω = ω − (u − u0)/K0 of `voltage_v` under the factory calibration (Eqs. 2–3),
    /// deg/s.
    pub rate_error_dps: f64,
    /// Mean of the logged (noisy) output over the hold, V: what the plateau measures.
    #[serde(default)]
    pub measured_voltage_v: Option<f64>,
    /// The exact inverse of the true output curve at `measured_voltage_v` and the mean
    /// internal temperature `temp_gyro_c`, deg/s ([`GyroModel::inverse_rate_dps`]).
    #[serde(default)]
    pub oracle_rate_dps: Option<f64>,
}

impl SessionTruth {
    /// Parse `truth.json`.
    pub fn from_json(text: &str) -> Result<Self, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// The run named `name`, if any.
    pub fn run(&self, name: &str) -> Option<&RunTruth> {
        self.runs.iter().find(|r| r.name == name)
    }
}

/// File names of a run's logs: `<name>_turntable.csv` and `<name>_thermostat.csv`.
pub fn log_file_names(run_name: &str) -> (String, String) {
    (
        format!("{run_name}_turntable.csv"),
        format!("{run_name}_thermostat.csv"),
    )
}

/// Work out the truth of `run` from its timeline (noise-free, sample by sample).
pub(crate) fn run_truth(run: &SimulatedRun, factory: &FactoryCalibration) -> RunTruth {
    let spec = &*run.spec;
    let g = &spec.gyro;
    let (turntable_file, thermostat_file) = log_file_names(&run.plan.name);
    let mut plateaus = Vec::new();
    let mut setpoints = Vec::new();
    let mut turntable_rows = 0;
    for sweep in &spec.sweeps {
        setpoints.push(SetpointTruth {
            setpoint_c: sweep.setpoint_c,
            chamber_target_c: sweep.target_c,
            setpoint_time_s: sweep.t_setpoint_s,
            sweep_start_s: sweep.t_start_s,
            sweep_end_s: sweep.t_end_s,
        });
        let mut k = 0;
        for step in &sweep.steps {
            let (mut n, mut sum_u, mut sum_g, mut sum_c) = (0u64, 0.0, 0.0, 0.0);
            loop {
                let t = spec.sample_time_s(sweep, k);
                if t >= step.t_end_s || t >= sweep.t_end_s {
                    break;
                }
                k += 1;
                turntable_rows += 1;
                if t >= step.t_hold_s {
                    let temp = spec.temperatures(t);
                    n += 1;
                    sum_u += g.voltage_v(step.rate_cmd_dps, temp.gyro_c) + step.offset_v;
                    sum_g += temp.gyro_c;
                    sum_c += temp.chamber_c;
                }
            }
            let mean = |s: f64| if n == 0 { f64::NAN } else { s / n as f64 };
            let voltage_v = mean(sum_u);
            plateaus.push(PlateauTruth {
                setpoint_c: sweep.setpoint_c,
                rate_cmd_dps: step.rate_cmd_dps,
                command_time_s: step.t_command_s,
                t_start_s: step.t_hold_s,
                t_end_s: step.t_end_s,
                samples: n,
                temp_gyro_c: mean(sum_g),
                temp_chamber_c: mean(sum_c),
                voltage_v,
                repeatability_offset_v: step.offset_v,
                noise_sigma_v: g.noise_sigma_v,
                rate_error_dps: factory.rate_error_dps(step.rate_cmd_dps, voltage_v),
                measured_voltage_v: None,
                oracle_rate_dps: None,
            });
        }
    }
    RunTruth {
        name: run.plan.name.clone(),
        turntable_file,
        thermostat_file,
        day: run.plan.day,
        thermostat_start_s: spec.thermostat_time_s(0),
        thermostat_end_s: spec.thermostat_time_s(spec.thermostat_rows.saturating_sub(1)),
        turntable_rows,
        thermostat_rows: spec.thermostat_rows,
        setpoints,
        plateaus,
        oracle_rms_dps: None,
    }
}

/// Fill in the measured voltages, the oracle's rates and the oracle floor of `truth`,
/// from the logged (noisy) rows of `run`: one pass over its turntable log.
pub(crate) fn add_oracle(run: &SimulatedRun, truth: &mut RunTruth) {
    let g = &run.spec.gyro;
    let mut sums = vec![(0.0f64, 0u64); truth.plateaus.len()];
    let mut p = 0;
    for row in run.turntable_rows() {
        while p < truth.plateaus.len() && row.time_s >= truth.plateaus[p].t_end_s {
            p += 1;
        }
        let Some(plateau) = truth.plateaus.get(p) else {
            break;
        };
        if row.time_s >= plateau.t_start_s {
            sums[p].0 += row.voltage_v;
            sums[p].1 += 1;
        }
    }
    let mut sse = 0.0;
    let mut n = 0usize;
    for (plateau, (sum, count)) in truth.plateaus.iter_mut().zip(sums) {
        if count == 0 {
            continue;
        }
        let u = sum / count as f64;
        plateau.measured_voltage_v = Some(u);
        plateau.oracle_rate_dps = g.inverse_rate_dps(u, plateau.temp_gyro_c);
        if let Some(w) = plateau.oracle_rate_dps {
            sse += (w - plateau.rate_cmd_dps).powi(2);
            n += 1;
        }
    }
    truth.oracle_rms_dps = (n > 0).then(|| (sse / n as f64).sqrt());
}
