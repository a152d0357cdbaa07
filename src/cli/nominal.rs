//! `fogcal nominal --points P.csv [--k0 K --u0 U] [--json out.json [--force]]`: the
//! nominal calibration, the Δω statistics and the scale-factor figures of a points
//! file.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use fogcal::calib::{
    self, ErrorStats, Nominal, NominalFit, NominalFitParams, ScaleFactorReport, TemperatureStats,
};
use fogcal::fsio::{self, Overwrite};
use fogcal::points::table::read_points_file;
use serde::Serialize;

/// Arguments of `fogcal nominal`.
#[derive(Debug, clap::Args)]
pub struct NominalArgs {
    /// Points file (from `fogcal points`).
    #[arg(long, value_name = "P.csv")]
    pub points: PathBuf,
    /// Nominal scale factor K0 from the data sheet, V per deg/s (with --u0). Without
    /// it, K0 and u0 are fitted on the points with |rate| ≤ 10 deg/s at the
    /// temperature nearest 20 °C.
    #[arg(long, value_name = "K", requires = "u0", allow_negative_numbers = true)]
    pub k0: Option<f64>,
    /// Zero-rate output u0 from the data sheet, V (with --k0).
    #[arg(long, value_name = "U", requires = "k0", allow_negative_numbers = true)]
    pub u0: Option<f64>,
    /// Points whose temperatures are this close belong to one temperature, °C.
    #[arg(long, value_name = "C", default_value_t = calib::DEFAULT_GROUP_TOL_C)]
    pub group_tol: f64,
    /// Also write the figures as JSON to this file.
    #[arg(long, value_name = "out.json")]
    pub json: Option<PathBuf>,
    /// Replace an existing --json file.
    #[arg(long, requires = "json")]
    pub force: bool,
}

/// Where K0 and u0 came from.
#[derive(Debug, Serialize)]
#[serde(rename_all = "snake_case")]
enum Source {
    /// `--k0` and `--u0`.
    Given,
    /// Least squares on the points.
    Fitted(NominalFit),
}

/// The JSON written by `--json`.
#[derive(Debug, Serialize)]
struct Summary {
    points_file: String,
    nominal: Nominal,
    nominal_source: Source,
    delta_omega: DeltaOmega,
    scale_factor: ScaleFactorReport,
}

/// Δω statistics overall and per temperature.
#[derive(Debug, Serialize)]
struct DeltaOmega {
    overall: ErrorStats,
    per_temperature: Vec<TemperatureStats>,
}

pub fn run(args: NominalArgs) -> anyhow::Result<()> {
    if let Some(json) = &args.json {
        fsio::ensure_writable(json, Overwrite::from_force(args.force))?;
    }
    let points = read_points_file(&args.points)?;
    let src = args.points.display();
    let (nominal, source) = match (args.k0, args.u0) {
        (Some(k0), Some(u0)) => (Nominal::new(k0, u0).context("--k0/--u0")?, Source::Given),
        _ => {
            let fit = NominalFitParams::new()
                .group_tol_c(args.group_tol)
                .fit(&points)
                .with_context(|| format!("{src}: nominal calibration"))?;
            (fit.nominal, Source::Fitted(fit))
        }
    };
    let errors = nominal.delta_omegas_dps(&points);
    let overall = ErrorStats::from_errors_dps(&errors).with_context(|| format!("{src}: Δω"))?;
    let per_temperature = calib::stats_per_temperature(&points, &errors, args.group_tol)
        .with_context(|| format!("{src}: Δω per temperature"))?;
    let scale_factor =
        calib::scale_factor_report(&points, args.group_tol, calib::DEFAULT_RATE_TOL_DPS)
            .with_context(|| format!("{src}: scale factor"))?;
    let summary = Summary {
        points_file: args.points.display().to_string(),
        nominal,
        nominal_source: source,
        delta_omega: DeltaOmega {
            overall,
            per_temperature,
        },
        scale_factor,
    };
    print!("{}", render(&summary));
    if let Some(json) = &args.json {
        let mut bytes = serde_json::to_vec_pretty(&summary)?;
        bytes.push(b'\n');
        fsio::write_atomic(json, &bytes, Overwrite::from_force(args.force))?;
        println!("wrote {}", json.display());
    }
    Ok(())
}

/// The human-readable report. `write!` into a `String` cannot fail.
fn render(s: &Summary) -> String {
    let mut o = String::new();
    let n = &s.nominal;
    match &s.nominal_source {
        Source::Given => o.push_str("Nominal calibration (given)\n"),
        Source::Fitted(f) => {
            let _ = writeln!(
                o,
                "Nominal calibration (least squares on {} points with |rate| <= 10 deg/s at {:.2} °C; residual RMS {:.3} mV)",
                f.used.len(),
                f.temp_c,
                1e3 * f.residual_rms_v
            );
        }
    }
    let _ = writeln!(o, "  K0 = {:.6e} V/(deg/s)", n.k0_v_per_dps);
    let _ = writeln!(o, "  u0 = {:.6e} V", n.u0_v);
    if let Some(note) = n.polarity_note() {
        let _ = writeln!(o, "  {note}");
    }
    let _ = writeln!(
        o,
        "\nAngular-rate error Δω = ω − ω_c, deg/s (paper Eq. 3; RMS is the paper's \"mean square error\", std is the population std)"
    );
    let _ = writeln!(
        o,
        "  {:>11} {:>6} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "temperature", "points", "max", "min", "RMS", "mean", "std"
    );
    let row = |o: &mut String, label: &str, e: &ErrorStats| {
        let _ = writeln!(
            o,
            "  {label:>11} {:>6} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9.3}",
            e.count, e.max_dps, e.min_dps, e.rms_dps, e.mean_dps, e.std_dps
        );
    };
    row(&mut o, "all", &s.delta_omega.overall);
    for t in &s.delta_omega.per_temperature {
        row(&mut o, &format!("{:.1} °C", t.temp_c), &t.stats);
    }
    let sf = &s.scale_factor;
    let _ = writeln!(
        o,
        "\nScale factor (IEEE 952; least-squares line over all rates), per temperature"
    );
    let _ = writeln!(
        o,
        "  {:>11} {:>13} {:>11} {:>10} {:>14} {:>10} {:>12}",
        "temperature",
        "K [V/(deg/s)]",
        "bias [V]",
        "bias [°/s]",
        "nonlin. [ppm]",
        "nonlin. %",
        "asym. [ppm]"
    );
    for t in &sf.per_temperature {
        let asym = t
            .asymmetry_ppm
            .map_or_else(|| "-".to_owned(), |a| format!("{a:.1}"));
        let _ = writeln!(
            o,
            "  {:>11} {:>13.6e} {:>11.4e} {:>10.4} {:>14.1} {:>10.4} {:>12}",
            format!("{:.1} °C", t.temp_c),
            t.scale_factor_v_per_dps,
            t.bias_v,
            t.bias_dps,
            t.nonlinearity_ppm,
            t.nonlinearity_pct,
            asym
        );
    }
    for t in &sf.skipped_temps_c {
        let _ = writeln!(
            o,
            "  {:>11} (fewer than two distinct rates; not fitted)",
            format!("{t:.1} °C")
        );
    }
    match &sf.coefficients {
        Some(c) => {
            let _ = writeln!(
                o,
                "  temperature coefficients: bias {:.4e} V/°C ({:.4e} deg/s/°C), scale factor {:.2} ppm/°C",
                c.bias_v_per_c, c.bias_dps_per_c, c.scale_factor_ppm_per_c
            );
        }
        None => o.push_str("  temperature coefficients: need two or more temperatures\n"),
    }
    o
}
