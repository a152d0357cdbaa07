//! `fogcal simulate --out DIR [--seed N]`.

use std::path::PathBuf;

/// Arguments of `fogcal simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Directory to write the session into.
    #[arg(long)]
    pub out: PathBuf,
    /// Seed of the noise generator; the same seed gives the same files.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    anyhow::bail!(
        "simulate {} --seed {}: not built yet",
        args.out.display(),
        args.seed
    )
}
