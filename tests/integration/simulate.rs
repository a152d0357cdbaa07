//! The simulator against the physics and the plan it claims to follow.

use approx::assert_abs_diff_eq;
use fogcal::sim::{
    self, ExperimentPlan, GyroModel, RunTruth, Session, TurntableRow, write_thermostat_log,
    write_turntable_log,
};

fn session(gyro: &GyroModel, seed: u64) -> Result<Session, sim::SimError> {
    sim::simulate(gyro, &ExperimentPlan::paper(), seed)
}

/// Δω = ω − (u − u0)/K0 at 20 °C, from Eq. 1 and the ±10 deg/s least-squares line
/// worked out by hand: slope kd·sin(10·kg)/10, intercept u0.
fn rate_error_at_20c(gyro: &GyroModel, rate_dps: f64) -> f64 {
    let (kd, kg) = (gyro.kd.at_20c, gyro.kg.at_20c);
    let k0 = kd * (10.0 * kg).sin() / 10.0;
    rate_dps - kd * (kg * rate_dps).sin() / k0
}

#[test]
fn default_gyro_leaves_about_19_5_deg_per_s_of_error_at_300_deg_per_s() {
    let s = session(&GyroModel::default(), 1).unwrap();
    let g = &s.truth.gyro;
    let up = rate_error_at_20c(g, 300.0);
    let down = rate_error_at_20c(g, -300.0);
    assert!((19.0..=20.0).contains(&up), "Δω(+300) = {up}");
    assert_abs_diff_eq!(down, -up, epsilon = 1e-12);
    // The data sheet values in the truth are the same line.
    let k0 = g.kd.at_20c * (10.0 * g.kg.at_20c).sin() / 10.0;
    assert_abs_diff_eq!(s.truth.factory.k0_v_per_dps, k0, epsilon = 1e-15);
    assert_abs_diff_eq!(s.truth.factory.u0_v, g.u0.at_20c_v, epsilon = 1e-15);
    assert_abs_diff_eq!(
        s.truth
            .factory
            .rate_error_dps(300.0, g.voltage_v(300.0, 20.0)),
        up,
        epsilon = 1e-9
    );
}

#[test]
fn alternate_gyro_has_a_smaller_error_from_its_smaller_kg() {
    let g = GyroModel::alternate();
    let up = rate_error_at_20c(&g, 300.0);
    assert!((13.5..=15.5).contains(&up), "Δω(+300) = {up}");
    assert_abs_diff_eq!(g.noise_sigma_v, 2.0 * GyroModel::default().noise_sigma_v);
}

fn check_run_follows_plan(run: &RunTruth, plan: &ExperimentPlan, rates: &[f64]) {
    assert_eq!(run.setpoints.len(), plan.setpoints_c.len());
    assert_eq!(run.plateaus.len(), plan.setpoints_c.len() * rates.len());
    for (i, sp) in run.setpoints.iter().enumerate() {
        assert_eq!(sp.setpoint_c, plan.setpoints_c[i]);
        let at_sp = &run.plateaus[i * rates.len()..(i + 1) * rates.len()];
        let cmds: Vec<f64> = at_sp.iter().map(|p| p.rate_cmd_dps).collect();
        assert_eq!(cmds, rates);
        for p in at_sp {
            assert_eq!(p.setpoint_c, sp.setpoint_c);
            assert_abs_diff_eq!(p.t_end_s - p.t_start_s, plan.dwell_s, epsilon = 1e-9);
            // 8 s at 20 Hz: 160 samples, give or take one at either edge.
            assert!((159..=161).contains(&p.samples), "{} samples", p.samples);
        }
    }
}

#[test]
fn set_points_rates_and_plateau_counts_equal_the_plan() {
    let s = session(&GyroModel::default(), 3).unwrap();
    let plan = &s.truth.plan;
    let m = s.truth.run("modelling").unwrap();
    let v = s.truth.run("verification").unwrap();
    assert_eq!(m.plateaus.len(), 9 * 15);
    assert_eq!(v.plateaus.len(), 9 * 18);
    check_run_follows_plan(m, plan, &plan.modelling.rates_dps);
    check_run_follows_plan(v, plan, &plan.verification.rates_dps);
    let mut mags: Vec<f64> = plan
        .verification
        .rates_dps
        .iter()
        .map(|r| r.abs())
        .collect();
    mags.dedup();
    assert_eq!(mags, [1.0, 5.0, 8.0, 15.0, 20.0, 40.0, 120.0, 180.0, 280.0]);
}

fn write_all(s: &Session) -> std::io::Result<Vec<Vec<u8>>> {
    let mut out = Vec::new();
    for run in s.runs() {
        let mut a = Vec::new();
        write_turntable_log(&mut a, run.turntable_rows())?;
        let mut b = Vec::new();
        write_thermostat_log(&mut b, run.thermostat_rows())?;
        out.push(a);
        out.push(b);
    }
    Ok(out)
}

#[test]
fn the_same_seed_gives_the_same_bytes_and_another_seed_does_not() {
    let g = GyroModel::default();
    let a = write_all(&session(&g, 42).unwrap()).unwrap();
    let b = write_all(&session(&g, 42).unwrap()).unwrap();
    let c = write_all(&session(&g, 43).unwrap()).unwrap();
    assert!(a == b, "same seed, different logs");
    for (x, y) in a.iter().zip(&c) {
        let ratio = x.len() as f64 / y.len() as f64;
        assert!(
            (0.99..1.01).contains(&ratio),
            "sizes {} and {}",
            x.len(),
            y.len()
        );
        assert!(x != y, "different seeds, identical log");
    }
    assert_eq!(
        session(&g, 42).unwrap().truth,
        session(&g, 42).unwrap().truth
    );
}

#[test]
fn thermostat_covers_the_turntable_span_and_the_table_idles_while_soaking() {
    let s = session(&GyroModel::default(), 5).unwrap();
    for (run, truth) in s.runs().into_iter().zip(&s.truth.runs) {
        let rows: Vec<TurntableRow> = run.turntable_rows().collect();
        assert_eq!(rows.len() as u64, truth.turntable_rows);
        let thermo: Vec<_> = run.thermostat_rows().collect();
        assert_eq!(thermo.len() as u64, truth.thermostat_rows);
        let (first, last) = (rows[0].time_s, rows[rows.len() - 1].time_s);
        assert!(
            thermo[0].time_s <= first - 60.0,
            "{} vs {first}",
            thermo[0].time_s
        );
        assert!(thermo[thermo.len() - 1].time_s >= last + 30.0);
        for w in thermo.windows(2) {
            assert_abs_diff_eq!(w[1].time_s - w[0].time_s, 1.0, epsilon = 1e-9);
        }
        // Eight gaps of a soak's length between nine sweeps, and no other gap.
        let gaps: Vec<f64> = rows
            .windows(2)
            .map(|w| w[1].time_s - w[0].time_s)
            .filter(|&dt| dt > 0.051)
            .collect();
        assert_eq!(gaps.len(), 8, "{gaps:?}");
        assert!(gaps.iter().all(|&g| g > s.truth.plan.soak_s));
        assert!(rows.windows(2).all(|w| w[1].time_s > w[0].time_s));
    }
}

#[test]
fn measured_rate_reaches_the_command_only_after_the_ramp() {
    let s = session(&GyroModel::default(), 7).unwrap();
    let truth = s.truth.run("modelling").unwrap();
    // The last step of the first sweep: +300 → −300 deg/s at 60 deg/s² takes 10 s.
    let p = &truth.plateaus[14];
    assert_eq!(p.rate_cmd_dps, -300.0);
    assert_abs_diff_eq!(p.t_start_s - p.command_time_s, 10.0, epsilon = 1e-9);
    let rows: Vec<TurntableRow> = s
        .modelling
        .turntable_rows()
        .filter(|r| r.time_s >= p.command_time_s && r.time_s < p.t_end_s)
        .collect();
    for r in &rows {
        assert_eq!(r.rate_cmd_dps, -300.0, "the command steps at once");
        let expected = 300.0 - 60.0 * (r.time_s - p.command_time_s).min(10.0);
        assert_abs_diff_eq!(r.rate_dps, expected, epsilon = 0.02);
        // Within 0.02 deg/s of the command: on the hold, and never 1 ms (0.06 deg/s of
        // ramp) or more before it.
        let arrived = (r.rate_dps - r.rate_cmd_dps).abs() < 0.02;
        if r.time_s >= p.t_start_s {
            assert!(arrived, "t = {}: {}", r.time_s, r.rate_dps);
        } else if r.time_s < p.t_start_s - 0.001 {
            assert!(!arrived, "t = {}: {}", r.time_s, r.rate_dps);
        }
    }
}

#[test]
fn plateau_means_agree_with_the_truth_within_the_noise_of_a_mean() {
    let s = session(&GyroModel::default(), 11).unwrap();
    let truth = s.truth.run("verification").unwrap();
    let rows: Vec<TurntableRow> = s.verification.turntable_rows().collect();
    for p in &truth.plateaus {
        let held: Vec<&TurntableRow> = rows
            .iter()
            .filter(|r| r.time_s >= p.t_start_s && r.time_s < p.t_end_s)
            .collect();
        assert_eq!(held.len() as u64, p.samples);
        let n = held.len() as f64;
        let mean_u = held.iter().map(|r| r.voltage_v).sum::<f64>() / n;
        let var = held
            .iter()
            .map(|r| (r.voltage_v - mean_u).powi(2))
            .sum::<f64>()
            / (n - 1.0);
        // 5 standard errors of the mean (plus the 0.5 µV of the printed digits).
        let tol = 5.0 * p.noise_sigma_v / n.sqrt() + 0.5e-6;
        assert_abs_diff_eq!(mean_u, p.voltage_v, epsilon = tol);
        assert!(
            (0.7..1.3).contains(&(var.sqrt() / p.noise_sigma_v)),
            "σ = {}",
            var.sqrt()
        );
        let mean_t = held.iter().map(|r| r.temp_gyro_c).sum::<f64>() / n;
        assert_abs_diff_eq!(mean_t, p.temp_gyro_c, epsilon = 0.03);
    }
}

#[test]
fn the_gyro_sensor_reads_in_sixteenths_of_a_degree_and_runs_warm() {
    let s = session(&GyroModel::default(), 13).unwrap();
    for r in s.modelling.turntable_rows().step_by(97) {
        let steps = r.temp_gyro_c / 0.0625;
        assert_abs_diff_eq!(steps, steps.round(), epsilon = 1e-9);
    }
    for sp in &s.truth.runs[0].setpoints {
        assert!((sp.chamber_target_c - sp.setpoint_c).abs() <= 0.3);
    }
    for p in &s.truth.runs[0].plateaus {
        let warm = p.temp_gyro_c - p.temp_chamber_c;
        assert!((1.3..1.7).contains(&warm), "self-heating {warm} °C");
    }
}

#[test]
fn the_verification_run_is_a_separate_acquisition() {
    let s = session(&GyroModel::default(), 17).unwrap();
    let (m, v) = (&s.truth.runs[0], &s.truth.runs[1]);
    assert_ne!(m.day, v.day);
    assert_ne!(m.thermostat_start_s, v.thermostat_start_s);
    for (a, b) in m.setpoints.iter().zip(&v.setpoints) {
        assert_eq!(a.setpoint_c, b.setpoint_c);
        assert_ne!(a.chamber_target_c, b.chamber_target_c);
    }
}

#[test]
fn benchmark_rows_come_in_the_requested_number_with_rising_time() {
    let rows: Vec<TurntableRow> =
        sim::benchmark_turntable_rows(&GyroModel::default(), &ExperimentPlan::paper(), 1, 100_000)
            .unwrap()
            .collect();
    assert_eq!(rows.len(), 100_000);
    assert!(rows.windows(2).all(|w| w[1].time_s > w[0].time_s));
}

#[test]
fn truth_json_round_trips() {
    let s = session(&GyroModel::alternate(), 19).unwrap();
    let text = serde_json::to_string(&s.truth).unwrap();
    let back = sim::SessionTruth::from_json(&text).unwrap();
    assert!(back == s.truth, "truth changed in a JSON round trip");
}
