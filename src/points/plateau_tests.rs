//! Plateau detection on synthetic logs built here: a table that ramps at finite
//! acceleration between commanded rates, dwells, and idles through soak gaps.

use super::*;

/// One commanded step of a synthetic session.
#[derive(Clone, Copy)]
struct Step {
    command_dps: f64,
    dwell_s: f64,
    /// Time without samples before the step (a soak), s.
    gap_before_s: f64,
    temp_c: f64,
}

/// The default rate tolerance, deg/s.
const DEFAULT_TOL_DPS: f64 = 0.5;

fn step(command_dps: f64, dwell_s: f64) -> Step {
    Step {
        command_dps,
        dwell_s,
        gap_before_s: 0.0,
        temp_c: 20.0,
    }
}

/// The gyro output of the synthetic sensor, V, for rate `w` and temperature `t`.
fn gyro_v(w: f64, t: f64) -> f64 {
    1.0 + 0.002 * (t - 20.0) + 1e-3 * w
}

/// Sample `steps` at `rate_hz`: the command steps at the start of each step's ramp,
/// the table accelerates at `accel` deg/s² toward it, then dwells `dwell_s` on it.
/// Measured rate and voltage carry an alternating ±`noise` (zero mean over pairs).
/// Returns the samples and, per step, the time of the first sample within the default
/// rate tolerance of the command (where the plateau begins before settling).
fn synth(
    steps: &[Step],
    accel: f64,
    rate_hz: f64,
    noise: f64,
    with_command: bool,
) -> (Vec<TurntableSample>, Vec<f64>) {
    let dt = 1.0 / rate_hz;
    let (mut t, mut w) = (0.0, 0.0);
    let mut k = 0u64;
    let mut out = Vec::new();
    let mut arrivals = Vec::new();
    for s in steps {
        t += s.gap_before_s;
        let mut emit = |t: f64, w: f64, out: &mut Vec<TurntableSample>| {
            let sign = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
            k += 1;
            out.push(TurntableSample {
                time_s: t,
                command_dps: with_command.then_some(s.command_dps),
                rate_dps: w + sign * noise,
                voltage_v: gyro_v(w, s.temp_c) + sign * noise * 1e-2,
                temp_c: s.temp_c,
            });
        };
        let mut entry = None;
        if (w - s.command_dps).abs() <= DEFAULT_TOL_DPS {
            entry = Some(t);
        }
        while w != s.command_dps {
            w += (s.command_dps - w).clamp(-accel * dt, accel * dt);
            if entry.is_none() && (w - s.command_dps).abs() <= DEFAULT_TOL_DPS {
                entry = Some(t);
            }
            emit(t, w, &mut out);
            t += dt;
        }
        arrivals.push(entry.unwrap_or(t));
        let end = t + s.dwell_s;
        while t < end - 1e-9 {
            emit(t, w, &mut out);
            t += dt;
        }
    }
    (out, arrivals)
}

fn detect(
    samples: &[TurntableSample],
    params: PlateauParams,
) -> (Vec<CalibrationPoint>, PlateauDetector) {
    let mut d = PlateauDetector::new(params);
    let mut points: Vec<CalibrationPoint> = samples.iter().filter_map(|s| d.push(s)).collect();
    points.extend(d.finish());
    (points, d)
}

#[test]
fn recovers_every_step_of_a_sweep_that_ramps_between_rates() {
    let steps: Vec<Step> = [0.0, 300.0, -300.0, 10.0, -10.0, 0.0]
        .into_iter()
        .map(|w| step(w, 10.0))
        .collect();
    let (samples, arrivals) = synth(&steps, 50.0, 100.0, 0.01, true);
    let (points, d) = detect(&samples, PlateauParams::default());
    assert_eq!(points.len(), steps.len());
    assert_eq!(d.rejected_short(), 0);
    for ((p, s), arrival) in points.iter().zip(&steps).zip(&arrivals) {
        assert_eq!(p.command_dps, Some(s.command_dps));
        assert!((p.rate_dps - s.command_dps).abs() < 1e-3, "{p:?}");
        // Alternating noise of ±1e-4 V averages to within 1e-4/n of the clean value.
        let clean = gyro_v(s.command_dps, s.temp_c);
        assert!(
            (p.voltage_v - clean).abs() <= 1e-4 / p.samples as f64 + 1e-12,
            "{p:?}"
        );
        assert!((p.voltage_std_v - 1e-4).abs() < 1e-6, "{p:?}");
        // The averaged part starts one settle time after arrival and runs to the end.
        assert!(
            p.t_start_s >= arrival + 1.0 - 1e-9 && p.t_start_s < arrival + 1.02,
            "{p:?} {arrival}"
        );
        assert!((p.t_end_s - (arrival + 10.0)).abs() < 0.03, "{p:?}");
        assert!(p.temp_stable && p.temp_span_c == 0.0);
    }
}

#[test]
fn a_plateau_starts_only_once_the_table_reaches_the_commanded_rate() {
    // 300 → −300 deg/s at 20 deg/s²: 30 s of ramp before the plateau.
    let steps = [step(300.0, 5.0), step(-300.0, 5.0)];
    let (samples, arrivals) = synth(&steps, 20.0, 50.0, 0.0, true);
    let (points, _) = detect(&samples, PlateauParams::default());
    assert_eq!(points.len(), 2);
    assert!(arrivals[1] - arrivals[0] > 30.0);
    assert!(points[1].t_start_s >= arrivals[1] + 1.0 - 1e-9);
    assert_eq!(points[1].rate_dps, -300.0);
}

#[test]
fn a_gap_ends_a_plateau_and_repeated_rates_are_told_apart_by_time() {
    let mut steps = vec![step(100.0, 8.0), step(-100.0, 8.0)];
    for temp_c in [30.0, 40.0] {
        steps.push(Step {
            gap_before_s: 3600.0,
            temp_c,
            ..step(100.0, 8.0)
        });
    }
    // The same command straddles the first gap: 100 deg/s at 30 °C right after 40 °C would
    // otherwise merge with it, so also repeat a rate without any command change.
    steps.push(Step {
        gap_before_s: 3600.0,
        temp_c: 50.0,
        ..step(100.0, 8.0)
    });
    let (samples, _) = synth(&steps, 50.0, 100.0, 0.0, true);
    let (points, _) = detect(&samples, PlateauParams::default());
    let temps: Vec<f64> = points.iter().map(|p| p.temperature_c).collect();
    assert_eq!(temps, [20.0, 20.0, 30.0, 40.0, 50.0]);
    assert!(points.windows(2).all(|w| w[0].t_end_s < w[1].t_start_s));
}

#[test]
fn without_a_command_column_a_steady_measured_rate_makes_a_plateau() {
    let steps: Vec<Step> = [0.0, 300.0, -300.0, 60.0, -60.0, 1.0, -1.0]
        .into_iter()
        .map(|w| step(w, 6.0))
        .collect();
    let (samples, _) = synth(&steps, 50.0, 100.0, 0.01, false);
    let (points, _) = detect(&samples, PlateauParams::default());
    let rates: Vec<f64> = points.iter().map(|p| p.rate_dps).collect();
    assert_eq!(points.len(), steps.len(), "{rates:?}");
    for (p, s) in points.iter().zip(&steps) {
        assert_eq!(p.command_dps, None);
        assert!((p.rate_dps - s.command_dps).abs() < 0.02, "{rates:?}");
        assert!(p.dwell_s() >= 2.0);
    }
}

#[test]
fn drops_a_plateau_shorter_than_the_minimum_dwell_and_counts_it() {
    // 2.5 s on the rate: 1 s of settling leaves 1.5 s < 2 s.
    let steps = [step(50.0, 6.0), step(100.0, 2.5), step(150.0, 6.0)];
    let (samples, _) = synth(&steps, 100.0, 100.0, 0.0, true);
    let (points, d) = detect(&samples, PlateauParams::default());
    let commands: Vec<_> = points.iter().map(|p| p.command_dps).collect();
    assert_eq!(commands, [Some(50.0), Some(150.0)]);
    assert_eq!(d.rejected_short(), 1);
    assert_eq!(d.plateaus(), 2);
}

#[test]
fn a_rate_excursion_beyond_the_tolerance_ends_the_plateau() {
    let (mut samples, _) = synth(&[step(200.0, 12.0)], 100.0, 100.0, 0.0, true);
    let last = samples.last().map(|s| s.time_s).unwrap_or_default();
    let mid = samples.iter().position(|s| s.time_s > last - 6.0).unwrap();
    samples[mid].rate_dps += 2.0;
    let (points, _) = detect(&samples, PlateauParams::default());
    assert_eq!(points.len(), 2);
    assert!(
        points[0].t_end_s < samples[mid].time_s
            && points[1].t_start_s > samples[mid].time_s + 1.0 - 1e-9
    );
}

#[test]
fn flags_a_plateau_whose_temperature_drifts() {
    let (mut samples, _) = synth(&[step(10.0, 10.0)], 100.0, 100.0, 0.0, true);
    for s in &mut samples {
        s.temp_c = 20.0 + 0.1 * s.time_s;
    }
    let (points, _) = detect(
        &samples,
        PlateauOptions::new().temp_tol_c(0.5).check().unwrap(),
    );
    assert_eq!(points.len(), 1);
    assert!(!points[0].temp_stable);
    assert!((points[0].temp_span_c - 0.1 * points[0].dwell_s()).abs() < 1e-9);
}

#[test]
fn checks_its_options() {
    assert!(PlateauOptions::new().settle_s(0.0).check().is_ok());
    let err = PlateauOptions::new().rate_tol_dps(0.0).check().unwrap_err();
    assert_eq!(
        err.to_string(),
        "plateau option rate-tol-dps = 0: expected a finite number > 0"
    );
    assert!(PlateauOptions::new().min_dwell_s(f64::NAN).check().is_err());
    assert!(PlateauOptions::new().settle_s(-1.0).check().is_err());
}
