//! `fogcal apply --model model.json|calibration.bin --input points.csv|turntable-log
//! [--thermostat F] --out out.csv [--force]`: compensate every row of a points file or
//! a turntable log (see [`fogcal::apply`] for what is written and how the temperature
//! is chosen) with a model file or a calibration record (evaluated in float32 as the
//! C evaluator does, under the record's out-of-range policy).

use std::io::{self, Write};
use std::path::PathBuf;

use anyhow::{Context, bail};
use fogcal::apply::{ApplyError, Compensator, RangeCounts, apply_log, apply_points};
use fogcal::firmware::{RecordModel, is_record_file};
use fogcal::fsio::{self, Overwrite};
use fogcal::import::{LogSource, read_thermostat};
use fogcal::model_file::CalibrationModel;
use fogcal::points::table::is_points_file;
use fogcal::progress::CancelToken;

use super::import_args::MappingArgs;

/// Arguments of `fogcal apply`.
#[derive(Debug, clap::Args)]
pub struct ApplyArgs {
    /// Model file (from `fogcal fit`), or a calibration record (`calibration.bin`
    /// from `fogcal export --format record`, or one read back from a unit).
    #[arg(long, value_name = "model.json")]
    pub model: PathBuf,
    /// A points file (from `fogcal points`) or a turntable log.
    #[arg(long, value_name = "FILE")]
    pub input: PathBuf,
    /// Thermostat log, for a turntable log without a temperature column (and for a
    /// model that learned on the chamber temperature).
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

pub fn run(args: ApplyArgs) -> anyhow::Result<()> {
    let overwrite = Overwrite::from_force(args.force);
    if args.input == args.out {
        bail!(
            "--out {} is the input file; fogcal never changes its inputs",
            args.out.display()
        );
    }
    fsio::ensure_writable(&args.out, overwrite)?;
    let model: Box<dyn Compensator> = if is_record_file(&args.model) {
        Box::new(RecordModel::load(&args.model)?)
    } else {
        Box::new(CalibrationModel::load(&args.model)?)
    };
    let model = model.as_ref();
    let points = is_points_file(&args.input)
        .with_context(|| format!("{}: cannot read", args.input.display()))?;
    let thermostat = match (&args.thermostat, points) {
        (Some(p), false) => Some(read_thermostat(p, &args.mapping.import_settings())?),
        _ => None,
    };
    let mut result: Option<Result<RangeCounts, ApplyError>> = None;
    let written = fsio::write_atomic_with(&args.out, overwrite, |w: &mut dyn Write| {
        let r = if points {
            apply_points(model, &args.input, w)
        } else {
            apply_log(
                model,
                &LogSource::file(&args.input),
                &args.mapping.import_settings(),
                thermostat.as_ref(),
                w,
                &CancelToken::new(),
            )
        };
        let failed = r.is_err();
        result = Some(r);
        if failed {
            Err(io::Error::other("the input could not be compensated"))
        } else {
            Ok(())
        }
    });
    let counts = match result {
        Some(Err(e)) => return Err(e.into()),
        Some(Ok(c)) => c,
        None => RangeCounts::default(),
    };
    written?;
    println!("wrote {} ({} rows)", args.out.display(), counts.rows);
    if let Some(w) = counts.warning(model) {
        eprintln!("fogcal apply: warning: {w}");
    }
    Ok(())
}
