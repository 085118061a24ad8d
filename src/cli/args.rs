//! Flags several commands share: the optimiser parameters, `--pick`, and
//! the parser that turns a library enum's names into a clap value.

use clap::Args;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use nmopso::params::Params;
use nmopso::pick::Pick;
use nmopso::{Error, Result};
use std::path::PathBuf;
use std::str::FromStr;

/// A clap parser for a library enum with `names` and a `FromStr`: `--help`
/// lists the names, a wrong one is refused by clap with them.
pub fn names<T>(names: &'static [&'static str]) -> impl TypedValueParser<Value = T>
where
    T: FromStr + Clone + Send + Sync + 'static,
{
    PossibleValuesParser::new(names).map(|s| match s.parse::<T>() {
        Ok(v) => v,
        // PossibleValuesParser let only the names through, and each parses.
        Err(_) => unreachable!("`{s}` is one of the names"),
    })
}

/// A `--seed`: an integer `0..=u64::MAX`. The flags that take it allow a
/// leading hyphen, so `--seed -1` reaches here and gets this line instead
/// of clap's "unexpected argument".
pub fn parse_seed(s: &str) -> std::result::Result<u64, String> {
    s.trim()
        .parse()
        .map_err(|_| format!("the seed must be an integer 0..={}", u64::MAX))
}

fn parse_pick(s: &str) -> std::result::Result<Pick, String> {
    s.parse()
}

/// The `--pick` flag shared by the commands that show one path.
#[derive(Debug, Args)]
pub struct PickArg {
    /// The solution to fly / highlight: knee (closest to the ideal point after
    /// normalising each objective over the front), min-f1 .. min-f4, index:N
    /// (counted from 0 in the front file's `solutions`, as every printed pick
    /// and picture caption numbers them), or weights:a,b,c,d (smallest
    /// weighted sum of normalised objectives).
    #[arg(long, default_value = "knee", value_parser = parse_pick)]
    pub pick: Pick,
}

/// Optimiser parameters; each overrides `--params FILE`, which overrides the defaults.
#[derive(Debug, Args)]
pub struct ParamArgs {
    /// JSON file with any subset of the parameters (names as in the front file's `params`).
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Swarm (population) size [default: 100].
    #[arg(long)]
    pub particles: Option<usize>,
    /// Population of every baseline (GA, DE, ABC's colony, PSO, QPSO,
    /// theta-PSO, MOPSO, PESA-II's internal population, NSGA-II); NMOPSO's
    /// swarm is --particles [default: --particles; NSGA-II 50, or
    /// --particles if fewer].
    #[arg(long)]
    pub population: Option<usize>,
    /// Iterations [default: 500].
    #[arg(long)]
    pub iterations: Option<usize>,
    /// Repository capacity [default: 50].
    #[arg(long)]
    pub repository: Option<usize>,
    /// Interior path nodes [default: the scenario's].
    #[arg(long)]
    pub nodes: Option<usize>,
    /// Initial inertia weight [default: 1].
    #[arg(long)]
    pub w: Option<f64>,
    /// Inertia damping per iteration [default: 0.98].
    #[arg(long)]
    pub w_damp: Option<f64>,
    /// Cognitive coefficient [default: 1.5].
    #[arg(long)]
    pub c1: Option<f64>,
    /// Social coefficient [default: 1.5].
    #[arg(long)]
    pub c2: Option<f64>,
    /// Hypergrid divisions per objective, M [default: 7].
    #[arg(long)]
    pub grid_divisions: Option<usize>,
    /// Leader selection pressure [default: 2].
    #[arg(long)]
    pub kappa: Option<f64>,
    /// Deletion selection pressure [default: 2].
    #[arg(long)]
    pub gamma: Option<f64>,
    /// Mutation coefficient Delta of the gain tanh(Delta / N_r) [default: 5].
    #[arg(long)]
    pub delta: Option<f64>,
    /// Mutation-rate exponent mu [default: 0.5].
    #[arg(long)]
    pub mu: Option<f64>,
    /// Mutation operator: the paper's, the authors' MATLAB behaviour (to
    /// reproduce their numbers), or none [default: paper].
    #[arg(long, value_parser = names::<nmopso::params::Mutation>(&nmopso::params::Mutation::NAMES))]
    pub mutation: Option<nmopso::params::Mutation>,
    /// Velocity limit as a fraction of each variable's range [default: 0.5].
    #[arg(long)]
    pub velocity_limit: Option<f64>,
    /// Largest climb angle per node, degrees, in (0, 90) [default: 45].
    #[arg(long)]
    pub theta_max_deg: Option<f64>,
    /// Largest turn angle per node, degrees, in (0, 180] [default: 45].
    #[arg(long)]
    pub psi_max_deg: Option<f64>,
    /// Redraws of the initial swarm to find a feasible particle [default: 100].
    #[arg(long)]
    pub init_attempts: Option<usize>,
}

impl ParamArgs {
    /// Defaults, then the `--params` file, then the flags.
    pub fn resolve(&self) -> Result<Params> {
        let mut p = match &self.params {
            Some(path) => Params::from_file(path)?,
            None => Params::default(),
        };
        macro_rules! set {
            ($($field:ident),*) => { $( if let Some(v) = self.$field { p.$field = v; } )* };
        }
        set!(
            particles,
            iterations,
            repository,
            w,
            w_damp,
            c1,
            c2,
            grid_divisions,
            kappa,
            gamma,
            delta,
            mu,
            mutation,
            velocity_limit,
            init_attempts
        );
        if self.population.is_some() {
            p.population = self.population;
        }
        if self.nodes.is_some() {
            p.nodes = self.nodes;
        }
        // Checked in the unit the user typed, before the conversion.
        let degrees =
            |flag: &str, value: Option<f64>, max: f64, closed: bool| -> Result<Option<f64>> {
                match value {
                    Some(d) if !(d > 0.0 && (d < max || closed && d == max)) => Err(Error::field(
                        "command line",
                        flag,
                        d,
                        format!(
                            "must be in (0, {max}{} degrees",
                            if closed { "]" } else { ")" }
                        ),
                    )),
                    v => Ok(v.map(f64::to_radians)),
                }
            };
        if let Some(r) = degrees("--theta-max-deg", self.theta_max_deg, 90.0, false)? {
            p.theta_max = r;
        }
        if let Some(r) = degrees("--psi-max-deg", self.psi_max_deg, 180.0, true)? {
            p.psi_max = r;
        }
        p.validate("command line")?;
        Ok(p)
    }
}
