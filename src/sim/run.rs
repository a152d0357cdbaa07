//! One acquisition run: its timeline (set points, soaks, rate steps) and the rows of
//! its turntable and thermostat logs, generated lazily in time order.

use std::sync::Arc;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::gyro::GyroModel;
use super::instruments::DrawnErrors;
use super::plan::{ExperimentPlan, RunPlan};
use super::thermal::{Temperatures, ThermalTrack};

/// One row of a turntable log (the columns of
/// [`TURNTABLE_HEADER`](super::TURNTABLE_HEADER)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurntableRow {
    /// Lab-clock time, s.
    pub time_s: f64,
    /// Commanded table rate, deg/s (changes at the start of a step).
    pub rate_cmd_dps: f64,
    /// Measured table rate (true motion + encoder noise), deg/s.
    pub rate_dps: f64,
    /// Gyro output voltage u, V.
    pub voltage_v: f64,
    /// The gyro's internal temperature sensor reading, °C.
    pub temp_gyro_c: f64,
}

/// One row of a thermostat log (the columns of
/// [`THERMOSTAT_HEADER`](super::THERMOSTAT_HEADER)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermostatRow {
    /// Lab-clock time, s.
    pub time_s: f64,
    /// Chamber set point, °C.
    pub setpoint_c: f64,
    /// Chamber air temperature reading, °C.
    pub temp_chamber_c: f64,
}

/// One commanded rate of a sweep: the table ramps from `from_dps` at constant
/// acceleration from `t_command_s`, reaches `rate_cmd_dps` at `t_hold_s` and holds it
/// until `t_end_s`, when the next command is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Step {
    pub rate_cmd_dps: f64,
    pub from_dps: f64,
    pub t_command_s: f64,
    pub t_hold_s: f64,
    pub t_end_s: f64,
    /// This plateau's run-to-run repeatability offset of the gyro output, V.
    pub offset_v: f64,
}

impl Step {
    /// The table's true rate at `t_s` within the step, deg/s.
    pub fn true_rate_dps(&self, t_s: f64, accel_dps2: f64) -> f64 {
        if t_s >= self.t_hold_s {
            return self.rate_cmd_dps;
        }
        let dir = (self.rate_cmd_dps - self.from_dps).signum();
        self.from_dps + dir * accel_dps2 * (t_s - self.t_command_s).max(0.0)
    }
}

/// One set point: the step of the chamber, the soak, and the logged rate sweep.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Sweep {
    pub setpoint_c: f64,
    /// Where the chamber air actually settles (set point + control offset), °C.
    pub target_c: f64,
    pub t_setpoint_s: f64,
    /// First turntable sample.
    pub t_start_s: f64,
    /// End of the last hold; samples are logged for `t_start_s ≤ t < t_end_s`.
    pub t_end_s: f64,
    pub steps: Vec<Step>,
}

/// Everything a run's rows are generated from; shared by its row iterators.
#[derive(Debug)]
pub(crate) struct RunSpec {
    pub gyro: GyroModel,
    pub sweeps: Vec<Sweep>,
    pub thermal: ThermalTrack,
    pub accel_dps2: f64,
    pub encoder_noise_dps: f64,
    pub sample_rate_hz: f64,
    pub chamber_noise_c: f64,
    pub thermostat_period_s: f64,
    pub t_thermostat_start_s: f64,
    /// Rows of the thermostat log: it covers every sweep plus the plan's tail.
    pub thermostat_rows: u64,
    pub seed: u64,
    /// First of this run's three random streams (draws, turntable, thermostat).
    pub stream_base: u64,
    /// The session's instrument errors.
    pub errors: DrawnErrors,
}

impl RunSpec {
    /// Time of sample `k` of a sweep, s.
    pub fn sample_time_s(&self, sweep: &Sweep, k: u64) -> f64 {
        sweep.t_start_s + k as f64 / self.sample_rate_hz
    }

    /// Time of thermostat row `n`, s.
    pub fn thermostat_time_s(&self, n: u64) -> f64 {
        self.t_thermostat_start_s + n as f64 * self.thermostat_period_s
    }

    /// Temperatures at `t_s`.
    pub fn temperatures(&self, t_s: f64) -> Temperatures {
        self.thermal.at(t_s)
    }

    fn rng(&self, stream: u64) -> ChaCha8Rng {
        rng_for(self.seed, self.stream_base + stream)
    }
}

/// The generator for one independent random stream of a session's seed.
fn rng_for(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

/// A simulated acquisition run whose logs can be read as row iterators.
#[derive(Clone, Debug)]
pub struct SimulatedRun {
    /// The plan this run followed.
    pub plan: RunPlan,
    pub(crate) spec: Arc<RunSpec>,
}

/// Random streams per run: draws (offsets), turntable noise, thermostat noise.
const STREAMS_PER_RUN: u64 = 3;

impl SimulatedRun {
    /// Lay out run number `index` of `plan` (0 = modelling, 1 = verification) and draw
    /// its chamber control offsets and plateau repeatability offsets.
    pub(crate) fn new(
        gyro: &GyroModel,
        plan: &ExperimentPlan,
        run: &RunPlan,
        index: u64,
        seed: u64,
    ) -> Self {
        let mut draws = rng_for(seed, index * STREAMS_PER_RUN);
        let targets_c: Vec<f64> = plan
            .setpoints_c
            .iter()
            .map(|&sp| {
                let u: f64 = draws.random();
                sp + plan.chamber.control_offset_max_c * (2.0 * u - 1.0)
            })
            .collect();
        let mut spec = RunSpec {
            gyro: gyro.clone(),
            sweeps: Vec::with_capacity(plan.setpoints_c.len()),
            thermal: ThermalTrack::new(
                run.clock_start_s,
                plan.chamber.ambient_c,
                // `ExperimentPlan::check` guarantees at least one set point.
                targets_c.first().copied().unwrap_or(plan.chamber.ambient_c),
                plan.chamber.time_constant_s,
                gyro.thermal.time_constant_s,
                gyro.thermal.self_heating_c,
            ),
            accel_dps2: plan.accel_dps2,
            encoder_noise_dps: plan.encoder_noise_dps,
            sample_rate_hz: plan.sample_rate_hz,
            chamber_noise_c: plan.chamber.sensor_noise_c,
            thermostat_period_s: plan.thermostat_period_s,
            t_thermostat_start_s: run.clock_start_s,
            thermostat_rows: 0,
            seed,
            stream_base: index * STREAMS_PER_RUN,
            errors: plan.instruments.draw(seed),
        };
        let mut t = run.clock_start_s;
        for (i, (&setpoint_c, &target_c)) in plan.setpoints_c.iter().zip(&targets_c).enumerate() {
            let soak_s = if i == 0 {
                plan.initial_soak_s
            } else {
                spec.thermal.step(t, target_c);
                plan.soak_s
            };
            let t_start_s = t + soak_s;
            let mut steps = Vec::with_capacity(run.rates_dps.len());
            let (mut from_dps, mut t_command_s) = (0.0, t_start_s);
            for &rate_cmd_dps in &run.rates_dps {
                let z: f64 = StandardNormal.sample(&mut draws);
                let t_hold_s = t_command_s + (rate_cmd_dps - from_dps).abs() / plan.accel_dps2;
                let t_end_s = t_hold_s + plan.dwell_s;
                steps.push(Step {
                    rate_cmd_dps,
                    from_dps,
                    t_command_s,
                    t_hold_s,
                    t_end_s,
                    offset_v: gyro.repeatability_sigma_v * z,
                });
                from_dps = rate_cmd_dps;
                t_command_s = t_end_s;
            }
            spec.sweeps.push(Sweep {
                setpoint_c,
                target_c,
                t_setpoint_s: t,
                t_start_s,
                t_end_s: t_command_s,
                steps,
            });
            // The operator applies the next set point on the next whole second.
            t = t_start_s + (t_command_s - t_start_s).ceil();
        }
        let span_s = t + plan.thermostat_tail_s - run.clock_start_s;
        spec.thermostat_rows = (span_s / plan.thermostat_period_s).ceil() as u64 + 1;
        Self {
            plan: run.clone(),
            spec: Arc::new(spec),
        }
    }

    /// The turntable log's rows in time order (logged only while the table sweeps).
    pub fn turntable_rows(&self) -> TurntableRows {
        TurntableRows {
            spec: Arc::clone(&self.spec),
            rng: self.spec.rng(1),
            sweep: 0,
            step: 0,
            k: 0,
        }
    }

    /// The thermostat log's rows in time order (logged throughout the run).
    pub fn thermostat_rows(&self) -> ThermostatRows {
        ThermostatRows {
            spec: Arc::clone(&self.spec),
            rng: self.spec.rng(2),
            n: 0,
        }
    }
}

/// Iterator over a run's turntable log rows; see [`SimulatedRun::turntable_rows`].
#[derive(Debug)]
pub struct TurntableRows {
    spec: Arc<RunSpec>,
    rng: ChaCha8Rng,
    sweep: usize,
    step: usize,
    k: u64,
}

impl Iterator for TurntableRows {
    type Item = TurntableRow;

    fn next(&mut self) -> Option<TurntableRow> {
        let spec = &*self.spec;
        let (sweep, t) = loop {
            let sweep = spec.sweeps.get(self.sweep)?;
            let t = spec.sample_time_s(sweep, self.k);
            if t < sweep.t_end_s {
                break (sweep, t);
            }
            self.sweep += 1;
            self.step = 0;
            self.k = 0;
        };
        self.k += 1;
        while self.step + 1 < sweep.steps.len() && t >= sweep.steps[self.step].t_end_s {
            self.step += 1;
        }
        let step = &sweep.steps[self.step];
        let true_rate_dps = step.true_rate_dps(t, spec.accel_dps2);
        let temp = spec.temperatures(t);
        let g = &spec.gyro;
        let z: [f64; 3] = std::array::from_fn(|_| StandardNormal.sample(&mut self.rng));
        let voltage_v = g.voltage_v(true_rate_dps, temp.gyro_c) + step.offset_v;
        let res = g.thermal.sensor_resolution_c;
        let e = &spec.errors;
        Some(TurntableRow {
            time_s: t,
            rate_cmd_dps: step.rate_cmd_dps,
            rate_dps: true_rate_dps * (1.0 + e.rate_relative)
                + e.rate_dps
                + spec.encoder_noise_dps * z[0],
            voltage_v: voltage_v + e.voltage_v + g.noise_sigma_v * z[1],
            temp_gyro_c: ((temp.gyro_c + e.temperature_c + g.thermal.sensor_noise_c * z[2]) / res)
                .round()
                * res,
        })
    }
}

/// Iterator over a run's thermostat log rows; see [`SimulatedRun::thermostat_rows`].
#[derive(Debug)]
pub struct ThermostatRows {
    spec: Arc<RunSpec>,
    rng: ChaCha8Rng,
    n: u64,
}

impl Iterator for ThermostatRows {
    type Item = ThermostatRow;

    fn next(&mut self) -> Option<ThermostatRow> {
        let spec = &*self.spec;
        if self.n >= spec.thermostat_rows {
            return None;
        }
        let t = spec.thermostat_time_s(self.n);
        self.n += 1;
        // Rows start at the first set point, so at least one sweep precedes `t`.
        let i = spec.sweeps.partition_point(|s| s.t_setpoint_s <= t);
        let setpoint_c = spec.sweeps.get(i.saturating_sub(1))?.setpoint_c;
        let z: f64 = StandardNormal.sample(&mut self.rng);
        Some(ThermostatRow {
            time_s: t,
            setpoint_c,
            temp_chamber_c: spec.temperatures(t).chamber_c
                + spec.errors.temperature_c
                + spec.chamber_noise_c * z,
        })
    }
}
