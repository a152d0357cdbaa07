//! Trained calibration models of a simulated open-loop gyro, shared by the model file
//! tests.

#![allow(dead_code)] // Each test module uses part of it.

use std::path::Path;

use fogcal::calib::Nominal;
use fogcal::model_file::{CalibrationModel, InputMode, Provenance, Target};
use fogcal::progress::CancelToken;
use fogcal::rbf::{Input, RbfParams};

/// Nominal calibration of the simulated gyro: K0 = kd·kg = 2 V · 0.002 rad/(deg/s).
pub fn nominal() -> Nominal {
    Nominal::new(4e-3, 0.01).unwrap()
}

/// Gyro output `u = u0(T) + kd(T)·sin(kg·ω)` (paper Eq. 1) with kd = 2 V·(1 + 5e-4/°C ·
/// (T − 20 °C)), kg = 0.002 rad/(deg/s), u0 = 10 mV + 0.1 mV/°C · (T − 20 °C).
pub fn voltage_v(rate_dps: f64, temp_c: f64) -> f64 {
    let kd = 2.0 * (1.0 + 5e-4 * (temp_c - 20.0));
    let u0 = 0.01 + 1e-4 * (temp_c - 20.0);
    u0 + kd * (0.002 * rate_dps).sin()
}

/// Calibration points (rate, T, u) at ±300 deg/s in steps of 50 and −20, 10, 40 °C.
pub fn points() -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    for t in [-20.0, 10.0, 40.0] {
        for i in -6..=6 {
            let w = 50.0 * f64::from(i);
            out.push((w, t, voltage_v(w, t)));
        }
    }
    out
}

/// A model of `target` trained on [`points`] with `newrb` (spread 0.5 in scaled mode,
/// 30 in raw mode; goal 1e-4 (deg/s)²).
pub fn trained(target: Target, mode: InputMode) -> CalibrationModel {
    trained_with(target, mode, None)
}

/// [`trained`] on a polynomial trend of degree `trend`, if given.
pub fn trained_with(target: Target, mode: InputMode, trend: Option<usize>) -> CalibrationModel {
    trained_on(
        target,
        mode,
        trend.map(fogcal::trend::TrendSpec::Polynomial),
    )
}

/// [`trained`] on the physical trend of degree `degree` (for the error target, on
/// the Δω of [`nominal`]).
pub fn trained_physical(target: Target, mode: InputMode, degree: usize) -> CalibrationModel {
    let nominal = match target {
        Target::Error => Some(nominal()),
        Target::Rate => None,
    };
    trained_on(
        target,
        mode,
        Some(fogcal::trend::TrendSpec::Physical { degree, nominal }),
    )
}

/// [`trained`] on `trend`, if given.
pub fn trained_on(
    target: Target,
    mode: InputMode,
    trend: Option<fogcal::trend::TrendSpec>,
) -> CalibrationModel {
    let pts = points();
    let inputs: Vec<Input> = pts.iter().map(|&(_, t, u)| Input::new(u, t)).collect();
    let n = nominal();
    let targets: Vec<f64> = pts
        .iter()
        .map(|&(w, _, u)| match target {
            Target::Error => w - n.omega_c_dps(u),
            Target::Rate => w,
        })
        .collect();
    let spread = match mode {
        InputMode::Scaled => 0.5,
        InputMode::Raw => 30.0,
    };
    let fit = RbfParams::new()
        .spread(spread)
        .goal(1e-4)
        .inputs(mode)
        .trend(trend)
        .check()
        .unwrap()
        .fit(&inputs, &targets, |_| {}, &CancelToken::new())
        .unwrap();
    let provenance = Provenance::of_fit(Vec::new(), fit.training());
    CalibrationModel::from_fit(target, &fit, n, provenance).unwrap()
}

/// Save `model` as `name` in `dir`.
pub fn save(model: &CalibrationModel, dir: &Path, name: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    model.save(&path, fogcal::fsio::Overwrite::Refuse).unwrap();
    path
}

/// A grid of `(nu + 1) × (nt + 1)` points (u outer, T inner) over the modelling range
/// widened by 10 % on each side, so that some points extrapolate.
pub fn widened_grid(model: &CalibrationModel, nu: u32, nt: u32) -> Vec<(f64, f64)> {
    let [u, t] = &model.inputs().variables;
    let at = |lo: f64, hi: f64, i: u32, n: u32| {
        let w = hi - lo;
        lo - 0.1 * w + 1.2 * w * f64::from(i) / f64::from(n)
    };
    (0..=nu)
        .flat_map(|i| (0..=nt).map(move |k| (at(u.min, u.max, i, nu), at(t.min, t.max, k, nt))))
        .collect()
}

/// The system C compiler, or `None` (with a message naming `what` is skipped) when
/// there is none.
pub fn c_compiler(what: &str) -> Option<&'static str> {
    let found = std::process::Command::new("cc").arg("--version").output();
    if found.is_ok_and(|o| o.status.success()) {
        Some("cc")
    } else {
        eprintln!("skipping {what}: no C compiler `cc` on this machine");
        None
    }
}
