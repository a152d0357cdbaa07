//! `fogcal split --points P.csv [--verification V.csv] --strategy S … --out split.csv`:
//! assign every point to the modelling or the verification set and write the points
//! with their `set` column.

use std::path::{Path, PathBuf};

use anyhow::bail;
use fogcal::calib::{self, SplitStrategy};
use fogcal::fsio::{self, Overwrite};
use fogcal::points::table::{read_points_file, write_points};

/// How to split, as named on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum StrategyName {
    /// Keep the sets of separately acquired runs (--points models, --verification
    /// verifies), or the `set` column the points file already has.
    Separate,
    /// Every k-th point verifies (--k, --offset).
    EveryKth,
    /// The points at the --hold-out-temps temperatures verify.
    HoldOut,
    /// A seeded random --fraction of the points verifies (--seed).
    Random,
}

/// Arguments of `fogcal split`.
#[derive(Debug, clap::Args)]
pub struct SplitArgs {
    /// Points file (from `fogcal points`); the modelling run with --strategy separate.
    #[arg(long, value_name = "P.csv")]
    pub points: PathBuf,
    /// The separately acquired verification run's points (only with --strategy separate).
    #[arg(long, value_name = "V.csv")]
    pub verification: Option<PathBuf>,
    /// How to split.
    #[arg(long, value_enum)]
    pub strategy: StrategyName,
    /// every-kth: one point in K verifies (K ≥ 2).
    #[arg(long, value_name = "N")]
    pub k: Option<usize>,
    /// every-kth: which point of each K verifies, from 0 [default: 0].
    #[arg(long, value_name = "N")]
    pub offset: Option<usize>,
    /// hold-out: temperatures held out for verification, °C, comma-separated.
    #[arg(
        long,
        value_name = "T,T,…",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub hold_out_temps: Option<Vec<f64>>,
    /// hold-out: a point within this many °C of a held-out temperature verifies
    /// [default: 2].
    #[arg(long, value_name = "C")]
    pub hold_out_tol: Option<f64>,
    /// random: fraction of the points that verifies, in (0, 1).
    #[arg(long, value_name = "F")]
    pub fraction: Option<f64>,
    /// random: seed of the generator; the same seed gives the same split [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Where to write the points with their set column.
    #[arg(long, value_name = "split.csv")]
    pub out: PathBuf,
    /// Replace an existing --out file.
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: SplitArgs) -> anyhow::Result<()> {
    let strategy = strategy(&args)?;
    let overwrite = Overwrite::from_force(args.force);
    let inputs: Vec<&Path> = std::iter::once(args.points.as_path())
        .chain(args.verification.as_deref())
        .collect();
    for input in &inputs {
        if same_file(input, &args.out) {
            bail!(
                "--out {} is an input file; fogcal never changes its inputs: choose another --out",
                args.out.display()
            );
        }
    }
    fsio::ensure_writable(&args.out, overwrite)?;
    let mut points = read_points_file(&args.points)?;
    if let Some(v) = &args.verification {
        points = calib::join_runs(points, read_points_file(v)?);
    }
    let split = calib::apply_split(&strategy, &mut points)?;
    let names: Vec<String> = inputs.iter().map(|p| p.display().to_string()).collect();
    let comments = vec![
        format!(
            "fogcal {} split of {}",
            env!("CARGO_PKG_VERSION"),
            names.join(" + ")
        ),
        format!("split: {}", serde_json::to_string(&strategy)?),
        format!(
            "{} modelling, {} verification points",
            split.modelling.len(),
            split.verification.len()
        ),
    ];
    fsio::write_atomic_with(&args.out, overwrite, |w| {
        write_points(w, &points, &comments)
    })?;
    println!(
        "split '{strategy}': {} modelling, {} verification of {} points; wrote {}",
        split.modelling.len(),
        split.verification.len(),
        points.len(),
        args.out.display()
    );
    Ok(())
}

/// The strategy the flags describe; a flag that belongs to another strategy, or a
/// missing required one, is an error naming both.
fn strategy(a: &SplitArgs) -> anyhow::Result<SplitStrategy> {
    let s = a.strategy;
    let only = |set: bool, flag: &str, owner: StrategyName, owner_name: &str| {
        if set && s != owner {
            bail!("{flag} is only used with --strategy {owner_name}");
        }
        Ok(())
    };
    only(
        a.verification.is_some(),
        "--verification",
        StrategyName::Separate,
        "separate",
    )?;
    only(a.k.is_some(), "--k", StrategyName::EveryKth, "every-kth")?;
    only(
        a.offset.is_some(),
        "--offset",
        StrategyName::EveryKth,
        "every-kth",
    )?;
    only(
        a.hold_out_temps.is_some(),
        "--hold-out-temps",
        StrategyName::HoldOut,
        "hold-out",
    )?;
    only(
        a.hold_out_tol.is_some(),
        "--hold-out-tol",
        StrategyName::HoldOut,
        "hold-out",
    )?;
    only(
        a.fraction.is_some(),
        "--fraction",
        StrategyName::Random,
        "random",
    )?;
    only(a.seed.is_some(), "--seed", StrategyName::Random, "random")?;
    Ok(match s {
        StrategyName::Separate => SplitStrategy::SeparateRuns,
        StrategyName::EveryKth => {
            let Some(k) = a.k else {
                bail!("--strategy every-kth needs --k N (one point in N verifies)");
            };
            SplitStrategy::EveryKth {
                k,
                offset: a.offset.unwrap_or(0),
            }
        }
        StrategyName::HoldOut => {
            let Some(temps_c) = a.hold_out_temps.clone() else {
                bail!("--strategy hold-out needs --hold-out-temps T[,T…] (°C)");
            };
            SplitStrategy::HoldOutTemperatures {
                temps_c,
                tol_c: a.hold_out_tol.unwrap_or(calib::DEFAULT_GROUP_TOL_C),
            }
        }
        StrategyName::Random => {
            let Some(fraction) = a.fraction else {
                bail!("--strategy random needs --fraction F (the verifying fraction, in (0, 1))");
            };
            SplitStrategy::Random {
                fraction,
                seed: a.seed.unwrap_or(1),
            }
        }
    })
}

/// Whether two paths name the same existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}
