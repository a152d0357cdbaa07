//! A small synthetic rate-table session and writers for it in the ways lab software
//! writes CSV, shared by the integration tests.

#![allow(dead_code)] // Each test module uses part of it.

use std::fmt::Write as _;
use std::path::Path;

/// One turntable sample.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    pub time_s: f64,
    pub command_dps: f64,
    pub rate_dps: f64,
    pub voltage_v: f64,
    pub temp_c: f64,
}

/// Chamber temperatures of the session, °C.
pub const TEMPS_C: [f64; 3] = [-10.0, 20.0, 50.0];
/// Rates of the sweep at each temperature, deg/s.
pub const RATES_DPS: [f64; 5] = [0.0, 300.0, -300.0, 10.0, -10.0];
/// Soak between temperatures, during which the log has no samples, s.
pub const SOAK_S: f64 = 600.0;

/// A deterministic noise source (xorshift), uniform in [-1, 1).
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The session: at each temperature, the sweep of [`RATES_DPS`], each held `dwell_s`
/// after a ramp at 60 deg/s², sampled at `rate_hz`; the gyro temperature rises
/// slightly during each sweep.
pub fn session(rate_hz: f64, dwell_s: f64) -> Vec<Row> {
    let dt = 1.0 / rate_hz;
    let accel = 60.0;
    let mut noise = Noise(0x9E37_79B9_7F4A_7C15);
    let mut rows = Vec::new();
    let mut k: u64 = 0;
    let mut w = 0.0;
    for (i, &temp) in TEMPS_C.iter().enumerate() {
        let t0 = i as f64 * (SOAK_S + 200.0);
        let mut n: u64 = 0;
        for &cmd in &RATES_DPS {
            let mut left = dwell_s;
            loop {
                let time_s = t0 + n as f64 * dt;
                n += 1;
                k += 1;
                let step = (cmd - w).clamp(-accel * dt, accel * dt);
                w += step;
                if w == cmd {
                    left -= dt;
                }
                let temp_c = temp + 0.001 * (n as f64 * dt) + 0.01 * noise.next();
                rows.push(Row {
                    time_s: (time_s * 1e6).round() / 1e6,
                    command_dps: cmd,
                    rate_dps: w + 0.005 * noise.next(),
                    voltage_v: 0.05
                        + 0.0003 * temp
                        + 0.9 * (2.1e-3 * w).sin()
                        + 1e-3 * noise.next(),
                    temp_c,
                });
                if left <= 0.0 {
                    break;
                }
            }
        }
        let _ = k;
    }
    rows
}

/// How a file is written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    /// Comma-separated, decimal point, LF, the simulator's headers.
    Plain,
    /// Semicolon-separated, decimal comma, CRLF, a BOM, `#` comments and German headers.
    European,
}

fn num(x: f64, style: Style) -> String {
    let s = format!("{x:.6}");
    match style {
        Style::Plain => s,
        Style::European => s.replace('.', ","),
    }
}

/// The turntable log as text; without `with_temp` the temperature column is left out.
pub fn turntable_text(rows: &[Row], style: Style, with_temp: bool) -> String {
    let (sep, nl) = match style {
        Style::Plain => (",", "\n"),
        Style::European => (";", "\r\n"),
    };
    let mut out = String::new();
    let mut headers = match style {
        Style::Plain => vec![
            "time [s]",
            "rate_cmd [deg/s]",
            "rate [deg/s]",
            "u [V]",
            "T_gyro [°C]",
        ],
        Style::European => vec!["Zeit (s)", "Soll", "Ist", "Ausgang", "Kreisel"],
    };
    if !with_temp {
        headers.pop();
    }
    if style == Style::European {
        out.push('\u{feff}');
        out.push_str("# Drehtisch 2, Messung vom 3. März");
        out.push_str(nl);
        out.push_str("# Kanäle: Zeit, Soll-/Istrate, Ausgangsspannung");
        out.push_str(nl);
    }
    out.push_str(&headers.join(sep));
    out.push_str(nl);
    for (i, r) in rows.iter().enumerate() {
        if style == Style::European && i > 0 && rows[i - 1].time_s + 1.0 < r.time_s {
            let _ = write!(out, "# Kammer stabilisiert{nl}");
        }
        let mut cells = vec![
            num(r.time_s, style),
            num(r.command_dps, style),
            num(r.rate_dps, style),
            num(r.voltage_v, style),
        ];
        if with_temp {
            cells.push(num(r.temp_c, style));
        }
        out.push_str(&cells.join(sep));
        out.push_str(nl);
    }
    out
}

/// A thermostat log at 1 Hz covering the whole session, as text.
pub fn thermostat_text(rows: &[Row], style: Style) -> String {
    let (sep, nl) = match style {
        Style::Plain => (",", "\n"),
        Style::European => (";", "\r\n"),
    };
    let head = match style {
        Style::Plain => ["time [s]", "setpoint [°C]", "T_chamber [°C]"],
        Style::European => ["Zeit", "Sollwert", "Kammer"],
    };
    let mut out = head.join(sep) + nl;
    let end = rows.last().map_or(0.0, |r| r.time_s).ceil() as u64;
    for s in 0..=end {
        let t = s as f64;
        let stage = (t / (SOAK_S + 200.0)).floor() as usize;
        let set = TEMPS_C[stage.min(TEMPS_C.len() - 1)];
        let chamber = set + 0.05 * (t * 0.01).sin();
        let _ = write!(
            out,
            "{}{sep}{}{sep}{}{nl}",
            num(t, style),
            num(set, style),
            num(chamber, style)
        );
    }
    out
}

/// Write `text` to `dir/name` and return the path.
pub fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The bundled sample session.
pub const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/sample_data");

/// Run `fogcal points` on the sample session's `run` ("modelling" or "verification")
/// with its thermostat log, writing `dir/{run}.csv` (reused when it is already there).
pub fn sample_points_file(dir: &Path, run: &str) -> std::path::PathBuf {
    let out = dir.join(format!("{run}.csv"));
    if out.exists() {
        return out;
    }
    assert_cmd::cargo::cargo_bin_cmd!("fogcal")
        .arg("points")
        .arg("--turntable")
        .arg(Path::new(SAMPLE).join(format!("{run}_turntable.csv")))
        .arg("--thermostat")
        .arg(Path::new(SAMPLE).join(format!("{run}_thermostat.csv")))
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    out
}

/// `fogcal <subcommand> --modelling M --verification V`, for `fit` and `tune`; the
/// caller adds the rest.
pub fn training_command(
    subcommand: &str,
    modelling: &Path,
    verification: &Path,
) -> assert_cmd::Command {
    let mut cmd = assert_cmd::cargo::cargo_bin_cmd!("fogcal");
    cmd.arg(subcommand)
        .arg("--modelling")
        .arg(modelling)
        .arg("--verification")
        .arg(verification);
    cmd
}
