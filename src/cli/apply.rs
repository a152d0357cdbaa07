//! `fogcal apply --model model.json --input points.csv|turntable-log [--thermostat F]
//! --out out.csv [--force]`: compensate every row of a points file or a turntable log.
//!
//! A points file is copied row for row (cells as they are) with `omega_c_dps`,
//! `delta_omega_est_dps`, `rate_est_dps` and `residual_dps` (ω − ω̂) appended. A
//! turntable log (any dialect `fogcal points` reads) is written row for row in base
//! units, `time_s, command_dps, rate_dps, voltage_v, temp_c`, with the same four
//! columns appended (its measured rate is the true rate). Rows outside the modelling
//! range of u or T are counted and reported: the model extrapolates there.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use fogcal::fsio::{self, Overwrite};
use fogcal::import::{LogSource, read_thermostat, stream_turntable};
use fogcal::model_file::CalibrationModel;
use fogcal::points::table::{is_points_file, read_points_file};
use fogcal::progress::CancelToken;

use super::import_args::MappingArgs;

/// The columns `apply` adds.
pub const ADDED: [&str; 4] = [
    "omega_c_dps",
    "delta_omega_est_dps",
    "rate_est_dps",
    "residual_dps",
];

/// Arguments of `fogcal apply`.
#[derive(Debug, clap::Args)]
pub struct ApplyArgs {
    /// Model file (from `fogcal fit`).
    #[arg(long, value_name = "model.json")]
    pub model: PathBuf,
    /// A points file (from `fogcal points`) or a turntable log.
    #[arg(long, value_name = "FILE")]
    pub input: PathBuf,
    /// Thermostat log, for a turntable log without a temperature column.
    #[arg(long, value_name = "F")]
    pub thermostat: Option<PathBuf>,
    #[command(flatten)]
    pub mapping: MappingArgs,
    /// Where to write the compensated rows.
    #[arg(long, value_name = "out.csv")]
    pub out: PathBuf,
    /// Replace an existing --out file.
    #[arg(long)]
    pub force: bool,
}

/// Rows written and rows outside the modelling range.
struct Counts {
    rows: u64,
    outside: u64,
}

fn fmt(x: f64) -> String {
    format!("{x}")
}

/// The four added cells for a reading with true rate `rate_dps`.
fn added(
    model: &CalibrationModel,
    voltage_v: f64,
    temp_c: f64,
    rate_dps: f64,
    counts: &mut Counts,
) -> [String; 4] {
    counts.rows += 1;
    if model.is_extrapolation(voltage_v, temp_c) {
        counts.outside += 1;
    }
    let e = model.estimate(voltage_v, temp_c);
    [
        fmt(e.omega_c_dps),
        fmt(e.delta_omega_est_dps),
        fmt(e.rate_est_dps),
        fmt(rate_dps - e.rate_est_dps),
    ]
}

pub fn run(args: ApplyArgs) -> anyhow::Result<()> {
    let overwrite = Overwrite::from_force(args.force);
    if args.input == args.out {
        bail!(
            "--out {} is the input file; fogcal never changes its inputs",
            args.out.display()
        );
    }
    fsio::ensure_writable(&args.out, overwrite)?;
    let model = CalibrationModel::load(&args.model)?;
    let mut counts = Counts {
        rows: 0,
        outside: 0,
    };
    if is_points_file(&args.input)
        .with_context(|| format!("{}: cannot read", args.input.display()))?
    {
        apply_points(&model, &args.input, &args.out, overwrite, &mut counts)?;
    } else {
        apply_log(&model, &args, overwrite, &mut counts)?;
    }
    println!("wrote {} ({} rows)", args.out.display(), counts.rows);
    if counts.outside > 0 {
        let [u, t] = &model.inputs().variables;
        eprintln!(
            "fogcal apply: warning: {} of {} rows lie outside the modelling range \
             (u {} … {} V, T {} … {} °C); the model extrapolates there",
            counts.outside, counts.rows, u.min, u.max, t.min, t.max
        );
    }
    Ok(())
}

fn apply_points(
    model: &CalibrationModel,
    input: &Path,
    out: &Path,
    overwrite: Overwrite,
    counts: &mut Counts,
) -> anyhow::Result<()> {
    // Validated values for the computation; the raw cells for the copy.
    let points = read_points_file(input)?;
    let mut raw = csv::ReaderBuilder::new()
        .has_headers(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(input)
        .with_context(|| format!("{}: cannot read", input.display()))?;
    let header = raw.headers()?.clone();
    let rows: Vec<csv::StringRecord> = raw
        .records()
        .filter(|r| r.as_ref().map_or(true, |r| r.iter().any(|c| !c.is_empty())))
        .collect::<Result<_, _>>()?;
    if rows.len() != points.len() {
        bail!(
            "{}: {} rows read as points but {} as CSV records",
            input.display(),
            points.len(),
            rows.len()
        );
    }
    fsio::write_atomic_with(out, overwrite, |w| {
        let mut csv = csv::Writer::from_writer(w);
        csv.write_record(header.iter().chain(ADDED))?;
        for (rec, p) in rows.iter().zip(&points) {
            let extra = added(model, p.voltage_v, p.temperature_c, p.rate_dps, counts);
            csv.write_record(rec.iter().chain(extra.iter().map(String::as_str)))?;
        }
        csv.flush()
    })?;
    Ok(())
}

fn apply_log(
    model: &CalibrationModel,
    args: &ApplyArgs,
    overwrite: Overwrite,
    counts: &mut Counts,
) -> anyhow::Result<()> {
    let thermostat = args
        .thermostat
        .as_ref()
        .map(|p| read_thermostat(p, &args.mapping.import_settings()))
        .transpose()?;
    let source = LogSource::file(&args.input);
    let mut import_error = None;
    let written = fsio::write_atomic_with(&args.out, overwrite, |w: &mut dyn Write| {
        let mut csv = csv::Writer::from_writer(w);
        csv.write_record(
            ["time_s", "command_dps", "rate_dps", "voltage_v", "temp_c"]
                .iter()
                .chain(ADDED.iter()),
        )?;
        let mut write_error: Option<io::Error> = None;
        let result = stream_turntable(
            &source,
            &args.mapping.import_settings(),
            thermostat.as_ref(),
            &mut |_| {},
            &CancelToken::new(),
            &mut |s| {
                if write_error.is_some() {
                    return;
                }
                let extra = added(model, s.voltage_v, s.temp_c, s.rate_dps, counts);
                let cells = [
                    fmt(s.time_s),
                    s.command_dps.map(fmt).unwrap_or_default(),
                    fmt(s.rate_dps),
                    fmt(s.voltage_v),
                    fmt(s.temp_c),
                ];
                if let Err(e) = csv.write_record(cells.iter().chain(extra.iter())) {
                    write_error = Some(e.into());
                }
            },
        );
        if let Some(e) = write_error {
            return Err(e);
        }
        if let Err(e) = result {
            import_error = Some(e);
            return Err(io::Error::other("the input could not be read"));
        }
        csv.flush()
    });
    if let Some(e) = import_error {
        return Err(e.into());
    }
    written?;
    Ok(())
}
