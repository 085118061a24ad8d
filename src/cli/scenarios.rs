//! `nmopso scenarios`: list the built-in scenarios, or with `generate`
//! write one of the generated scenarios of [`crate::compare::generate`]
//! (the out-of-sample set of docs/RESULTS.md) as a scenario file.

use crate::compare::generate::generate;
use crate::front::write_atomic;
use crate::{Error, Result};
use clap::{Args, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct ScenariosArgs {
    #[command(subcommand)]
    pub command: Option<ScenariosCommand>,
}

#[derive(Debug, Subcommand)]
pub enum ScenariosCommand {
    /// Write generated scenario K (`generated-K`: seeded threats on a
    /// Christmas Island DEM, start and goal near opposite corners) as a
    /// scenario file that `plan`, `validate` and `evaluate` read.
    Generate(GenerateArgs),
}

#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// The scenario's seed K: the same K gives the same file.
    #[arg(long)]
    pub seed: u64,
    /// Write the scenario here instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn run(args: &ScenariosArgs) -> Result<()> {
    match &args.command {
        None => super::scenarios(),
        Some(ScenariosCommand::Generate(g)) => write(g),
    }
}

/// The scenario file of `generate(seed)`: pretty JSON, a final newline.
/// Its DEM is named as the built-in scenarios name theirs (one of
/// [`crate::terrain::BUILT_IN_DEMS`]), so it loads from any directory.
pub fn text(seed: u64) -> Result<String> {
    let scenario = generate(seed);
    let origin = format!("generated scenario {seed}");
    serde_json::to_string_pretty(&scenario)
        .map(|t| t + "\n")
        .map_err(|e| Error::json(&origin, &e))
}

fn write(args: &GenerateArgs) -> Result<()> {
    let text = text(args.seed)?;
    match &args.out {
        Some(path) => write_atomic(path, text.as_bytes()),
        None => {
            crate::say!("{}", text.trim_end());
            Ok(())
        }
    }
}
