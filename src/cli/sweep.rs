//! The `nmopso sweep` command line: run a sweep, or `sweep summarize` results.

use super::progress::Bar;
use clap::{Args, Subcommand};
use nmopso::Result;
use nmopso::front::check_writable;
use nmopso::sweep::{Options, Shard, Sweep, execute, summary};
use std::path::PathBuf;

/// The sweep file, as `sweep --help` shows it.
const SWEEP_FILE: &str = r#"The sweep file (JSON):
  { "scenarios": ["christmas-1", "my.json"],       built-in names or files (relative to the sweep file)
    "seeds": "1..30",                              or one seed, or a list [1, 2, 5]
    "params": { "particles": [50, 100],            any plan parameter: a list of values,
                "kappa": { "from": 1, "to": 4, "steps": 4 } },   or n evenly spaced values
    "algorithms": ["nmopso", "pso"] }              optional; default ["nmopso"]
Runs: every algorithm x scenario x value of each parameter it uses x seed. An
algorithm runs once per distinct set of the parameters it uses (pso ignores
kappa, so a kappa axis does not repeat its runs). Each run has a stable id
(a hash of algorithm, scenario content, parameters and seed), so a rerun with
the same --out skips finished runs and --shard K/N splits the runs by index
across machines. Baselines get NMOPSO's cost-function calls at the same
parameters. Results: one JSON line per run; merge shards with
`nmopso sweep summarize results*.jsonl --by particles,kappa`."#;

#[derive(Debug, Args)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    after_long_help = SWEEP_FILE
)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// The sweep file: scenarios, seeds, parameter values (format: `sweep --help`).
    #[arg(required = true)]
    pub sweep: Option<PathBuf>,
    /// Results file, one JSON line per run; runs already in it are skipped.
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// Run only the runs whose index mod N is K (K/N, 0-based K).
    #[arg(long, value_name = "K/N", default_value = "0/1")]
    pub shard: Shard,
    /// Also write each run's front file to DIR/<run_id>.front.json.
    #[arg(long, value_name = "DIR")]
    pub keep_fronts: Option<PathBuf>,
    /// Directory searched first for the scenarios' DEMs.
    #[arg(long)]
    pub data_dir: Option<PathBuf>,
    /// Print nothing but errors: no progress bar, no summary.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Subcommand)]
pub enum SweepAction {
    /// Merge results files and tabulate mean, std and median per group.
    Summarize(SummarizeArgs),
}

#[derive(Debug, Args)]
pub struct SummarizeArgs {
    /// Results files (the shards of a sweep, in any order).
    #[arg(required = true)]
    pub results: Vec<PathBuf>,
    /// Comma-separated fields to group by: parameters, algorithm, scenario, seed.
    /// Seeds and parameters left out are pooled; two scenarios or algorithms never are.
    #[arg(long, value_delimiter = ',')]
    pub by: Vec<String>,
    /// CSV output [default: stdout].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print no notes on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// Run `nmopso sweep ...`.
pub fn run(args: &SweepArgs) -> Result<()> {
    if let Some(SweepAction::Summarize(s)) = &args.action {
        return summarize(s);
    }
    let (Some(file), Some(out)) = (&args.sweep, &args.out) else {
        // clap requires both when there is no subcommand.
        return Ok(());
    };
    let sweep = Sweep::from_file(file)?;
    check_writable(out)?;
    let options = Options {
        out: out.clone(),
        shard: args.shard,
        keep_fronts: args.keep_fronts.clone(),
        data_dir: args.data_dir.clone(),
    };
    if !args.quiet {
        for (algorithm, unused) in sweep.unused() {
            nmopso::note!(
                "note: {algorithm} does not use {}: it runs once per value of the parameters it uses",
                unused.join(", ")
            );
        }
    }
    let bar = Bar::new("runs", args.quiet);
    let o = execute(&sweep, &options, &bar);
    drop(bar);
    let o = o?;
    if !args.quiet {
        nmopso::say!(
            "shard {}/{}: {} runs, {} already in {}, {} made now{}",
            args.shard.k,
            args.shard.n,
            o.runs,
            o.skipped,
            out.display(),
            o.done,
            if o.failed > 0 {
                format!(" ({} found no feasible start)", o.failed)
            } else {
                String::new()
            }
        );
    }
    Ok(())
}

fn summarize(args: &SummarizeArgs) -> Result<()> {
    if let Some(out) = &args.out {
        check_writable(out)?;
    }
    let (csv, merged) = summary::summarize(&args.results, &args.by)?;
    summary::write(&csv, args.out.as_deref())?;
    if !args.quiet {
        for file in &merged.torn {
            nmopso::note!(
                "note: {}: left out its unterminated last line",
                file.display()
            );
        }
        nmopso::note!(
            "{} runs from {} files ({} duplicate lines merged){}",
            merged.runs,
            args.results.len(),
            merged.duplicates,
            args.out
                .as_ref()
                .map_or(String::new(), |p| format!(", wrote {}", p.display()))
        );
    }
    Ok(())
}
