//! `fogcal job new [every fit flag] --out-dir DIR --out job.toml`: write a job file
//! without running it, and `fogcal run JOB.toml… [--summary summary.csv] [--jobs N]`:
//! run jobs into their output folders, in parallel, with one summary row each.

use std::path::PathBuf;

use anyhow::bail;
use fogcal::fsio::{Overwrite, write_atomic_with};
use fogcal::session::batch::{SUMMARY_COLUMNS, SummaryRow, run_jobs};

use super::job_args::JobArgs;

/// `fogcal job …`.
#[derive(Debug, clap::Args)]
pub struct JobCommand {
    #[command(subcommand)]
    pub action: JobAction,
}

/// What to do with a job file.
#[derive(Debug, clap::Subcommand)]
pub enum JobAction {
    /// Write a job file from the same flags as `fogcal fit`, without running it.
    New(Box<JobNewArgs>),
}

/// Arguments of `fogcal job new`.
#[derive(Debug, clap::Args)]
pub struct JobNewArgs {
    #[command(flatten)]
    pub job: JobArgs,
    /// The job's output folder (stored relative to the job file's folder).
    #[arg(long, value_name = "DIR")]
    pub out_dir: PathBuf,
    /// Where to write the job file (TOML).
    #[arg(long, value_name = "job.toml")]
    pub out: PathBuf,
    /// Replace an existing --out file.
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `fogcal run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Job files (from `fogcal job new`, or written by hand or by the workbench).
    #[arg(value_name = "JOB.toml", required = true)]
    pub job_files: Vec<PathBuf>,
    /// Write one row per job to this CSV file.
    #[arg(long, value_name = "summary.csv")]
    pub summary: Option<PathBuf>,
    /// Jobs run at once [default: the number of cores].
    #[arg(long = "jobs", value_name = "N")]
    pub jobs_at_once: Option<usize>,
    /// Replace existing output files of the jobs, and the --summary file.
    #[arg(long)]
    pub force: bool,
}

pub fn run_job_command(cmd: JobCommand) -> anyhow::Result<()> {
    match cmd.action {
        JobAction::New(args) => new(*args),
    }
}

fn new(args: JobNewArgs) -> anyhow::Result<()> {
    let mut job = args.job.job_file();
    job.outputs.dir = args.out_dir.clone();
    let base = args
        .out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    std::fs::create_dir_all(base)
        .map_err(|e| anyhow::anyhow!("{}: cannot create the folder: {e}", base.display()))?;
    job.relative_to(base)
        .save(&args.out, Overwrite::from_force(args.force))?;
    println!("wrote {}", args.out.display());
    Ok(())
}

pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let overwrite = Overwrite::from_force(args.force);
    if let Some(s) = &args.summary {
        fogcal::fsio::ensure_writable(s, overwrite)?;
    }
    let threads = args.jobs_at_once.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    if threads == 0 {
        bail!("--jobs 0: expected at least 1 job at once");
    }
    let rows = run_jobs(
        &args.job_files,
        threads,
        overwrite,
        &|row: &SummaryRow| match &row.result {
            Ok(s) => {
                for w in &s.warnings {
                    eprintln!("{}: warning: {w}", row.job.display());
                }
                eprintln!(
                    "{}: ok, {} neurons, verification RMS {:.4} → {:.4} deg/s",
                    row.job.display(),
                    s.neurons,
                    s.verification_rms_before_dps,
                    s.verification_rms_after_dps
                )
            }
            Err(e) => eprintln!("{}: failed: {e}", row.job.display()),
        },
    );
    if let Some(path) = &args.summary {
        write_atomic_with(path, overwrite, |w| {
            let mut csv = csv::Writer::from_writer(w);
            csv.write_record(SUMMARY_COLUMNS)?;
            for row in &rows {
                csv.write_record(row.cells())?;
            }
            csv.flush()
        })?;
        println!("wrote {}", path.display());
    }
    let failed = rows.iter().filter(|r| r.result.is_err()).count();
    println!("{} of {} jobs ok", rows.len() - failed, rows.len());
    if failed > 0 {
        bail!(
            "{failed} of {} jobs failed (see the messages above)",
            rows.len()
        );
    }
    Ok(())
}
