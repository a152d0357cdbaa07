//! `fogcal fit --modelling M.csv --verification V.csv [--spread S|auto] [--goal G|auto]
//! [--max-neurons N] [--inputs raw|scaled] [--target error|rate] [--k0 K --u0 U]
//! [--compare] --out model.json [--report report.json] [--force]`: train the
//! compensation model, print the paper's before/after table, and save.
//!
//! M and V are points files, or raw turntable logs: those are turned into points
//! first, exactly as `fogcal points` would (same column and plateau flags, and
//! `--modelling-thermostat`/`--verification-thermostat` for the chamber logs). The
//! job runs through the library's session core, as `fogcal run` and the workbench do.

use std::path::PathBuf;

use anyhow::bail;
use fogcal::fsio::Overwrite;
use fogcal::progress::CancelToken;
use fogcal::report::{FitStage, render_table};
use fogcal::session::artefacts::{check_outputs, write_report_html, write_report_json};
use fogcal::session::batch::compute_job;
use fogcal::session::{RunContent, RunKind};

use super::job_args::JobArgs;

/// Arguments of `fogcal fit`.
#[derive(Debug, clap::Args)]
pub struct FitArgs {
    #[command(flatten)]
    pub job: JobArgs,
    /// Where to write the model file.
    #[arg(long, value_name = "model.json")]
    pub out: PathBuf,
    /// Where to write the JSON report.
    #[arg(long, value_name = "report.json")]
    pub report: Option<PathBuf>,
    /// Where to write the printable calibration report (one self-contained HTML
    /// file: print it from a browser to A4 or Letter).
    #[arg(long, value_name = "report.html")]
    pub html: Option<PathBuf>,
    /// Replace existing --out, --report and --html files.
    #[arg(long)]
    pub force: bool,
}

/// A line per training stage on stderr, once each.
pub fn stage_printer(command: &'static str) -> impl FnMut(FitStage) {
    let mut last: Option<String> = None;
    move |stage| {
        let name = match stage {
            FitStage::Tuning(t, _) => format!("searching spread and goal ({} target)", t.as_str()),
            FitStage::Training(t, _) => format!("training ({} target)", t.as_str()),
            FitStage::Baseline => "polynomial baseline".to_owned(),
        };
        if last.as_ref() != Some(&name) {
            eprintln!("fogcal {command}: {name}…");
            last = Some(name);
        }
    }
}

pub fn run(args: FitArgs) -> anyhow::Result<()> {
    let overwrite = Overwrite::from_force(args.force);
    let mut outputs = vec![args.out.clone()];
    outputs.extend(args.report.clone());
    outputs.extend(args.html.clone());
    if args.report.as_ref() == Some(&args.out) {
        bail!("--report and --out name the same file");
    }
    check_outputs(&outputs, overwrite)?;
    let job = args.job.job_file();
    let (session, outcome) = compute_job(&job, &mut stage_printer("fit"), &CancelToken::new())?;
    for run in RunKind::ALL {
        for w in session.run(run).map_or(&[][..], |r| &r.warnings) {
            eprintln!("fogcal fit: warning: {w}");
        }
        if let (Some(r), Some(p)) = (session.run(run), session.points(run))
            && matches!(r.content, RunContent::Samples { .. })
        {
            eprintln!(
                "{}: {} calibration points extracted from the raw log",
                r.name.display(),
                p.points.len()
            );
        }
    }
    print!("{}", render_table(&outcome.report));
    outcome.model.save(&args.out, overwrite)?;
    println!("wrote {}", args.out.display());
    if let Some(path) = &args.report {
        write_report_json(path, &outcome.report, overwrite)?;
        println!("wrote {}", path.display());
    }
    if let (Some(path), Some(sets)) = (&args.html, session.sets()) {
        write_report_html(
            path,
            &job.report_meta(),
            &outcome,
            &sets.modelling(),
            &sets.verification(),
            overwrite,
        )?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
