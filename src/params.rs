//! Optimiser parameters with the SPEC section 2 defaults, their JSON form
//! (`--params FILE.json`, unknown fields rejected) and their validation.

use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_4;

/// Most interior nodes a path may have.
pub const MAX_NODES: usize = 10_000;

/// Most threats a scenario (or a front file's problem) may have. Every
/// evaluation measures each path segment against each threat, so a run's
/// time grows with their number: 10,000 threats already make an evaluation
/// about a thousand times costlier than a scenario's usual handful.
pub const MAX_THREATS: usize = 10_000;

/// Refuse a list of `count` threats (at `field` of `origin`) longer than
/// [`MAX_THREATS`].
pub fn check_threat_count(count: usize, origin: &str, field: &str) -> Result<()> {
    if count > MAX_THREATS {
        return Err(Error::field(
            origin,
            field,
            format!("{count} threats"),
            format!("at most {MAX_THREATS} threats are allowed"),
        ));
    }
    Ok(())
}

/// Largest swarm, in decision variables, a run may hold. A run takes about
/// 80 bytes a variable (positions, velocities, personal bests, mutants, the
/// move's uniforms, decoding scratch; measured by tests/memory.rs), so
/// about 2.4 GB at this cap.
pub const MAX_SWARM_VARIABLES: usize = 30_000_000;

/// Refuse, before anything is allocated, a swarm of `particles` paths of
/// `nodes` interior nodes (3 variables each) larger than
/// [`MAX_SWARM_VARIABLES`]. Every command that runs an optimiser checks it.
pub fn check_swarm(particles: usize, nodes: usize, origin: &str) -> Result<()> {
    let variables = particles.saturating_mul(nodes).saturating_mul(3);
    if variables > MAX_SWARM_VARIABLES {
        return Err(Error::field(
            origin,
            "particles",
            particles,
            format!(
                "{particles} particles x {nodes} nodes x 3 = {variables} variables is more than the {MAX_SWARM_VARIABLES} allowed"
            ),
        ));
    }
    Ok(())
}

/// Every tunable of NMOPSO. Field names are the keys of `--params` files and
/// of the front file's `params` object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Swarm size.
    pub particles: usize,
    /// Iterations of the main loop.
    pub iterations: usize,
    /// Repository capacity.
    pub repository: usize,
    /// Interior path nodes; `None` keeps the scenario's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nodes: Option<usize>,
    /// Population of every baseline (not NMOPSO's swarm, which is
    /// `particles`); `None` gives each baseline its default: `particles`,
    /// but NSGA-II's own [`crate::optim::nsga2::NSGA2_POPULATION`] (or
    /// `particles` if fewer).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub population: Option<usize>,
    /// Initial inertia weight.
    pub w: f64,
    /// Inertia damping per iteration.
    pub w_damp: f64,
    /// Cognitive coefficient.
    pub c1: f64,
    /// Social coefficient.
    pub c2: f64,
    /// Hypergrid divisions per objective, M.
    pub grid_divisions: usize,
    /// Leader selection pressure.
    pub kappa: f64,
    /// Deletion selection pressure.
    pub gamma: f64,
    /// Mutation coefficient of the gain `tanh(delta / N_r)`.
    pub delta: f64,
    /// Mutation-rate exponent: rate `(1 - t / (T - 1))^(1 / mu)`.
    pub mu: f64,
    /// Which mutation runs (see [`Mutation`]).
    pub mutation: Mutation,
    /// Velocity limit as a fraction of each variable's range.
    pub velocity_limit: f64,
    /// Largest climb angle per node, radians.
    pub theta_max: f64,
    /// Largest turn angle per node, radians.
    pub psi_max: f64,
    /// How many times the initial swarm is redrawn to find a feasible particle.
    pub init_attempts: usize,
}

/// The mutation operator of NMOPSO.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mutation {
    /// The paper's eq. (Mutation): one component moves by N(0, 1) tanh(delta / N_r) pbest_j.
    Paper,
    /// The authors' MATLAB behaviour, only to reproduce their numbers.
    //
    // Their swapped clamp puts every mutant on the lower corner of the bounds
    // (r = r_min, theta = -theta_max, psi = -psi_max). On the Christmas Island
    // scenarios that path is infeasible, so it only ever replaces infeasible
    // particles (by the fair coin): in effect a restart of lost particles. A
    // defect per SPEC section 2, kept as an option because it is what the
    // authors' published numbers were made with.
    Authors,
    /// No mutation.
    Off,
}

impl Mutation {
    /// The names `--mutation` takes.
    pub const NAMES: [&'static str; 3] = ["paper", "authors", "off"];
}

impl std::str::FromStr for Mutation {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Mutation, String> {
        match s {
            "paper" => Ok(Mutation::Paper),
            "authors" => Ok(Mutation::Authors),
            "off" => Ok(Mutation::Off),
            _ => Err(format!("`{s}`: expected paper, authors or off")),
        }
    }
}

impl Default for Params {
    fn default() -> Self {
        Params {
            particles: 100,
            iterations: 500,
            repository: 50,
            nodes: None,
            population: None,
            w: 1.0,
            w_damp: 0.98,
            c1: 1.5,
            c2: 1.5,
            grid_divisions: 7,
            kappa: 2.0,
            gamma: 2.0,
            delta: 5.0,
            mu: 0.5,
            mutation: Mutation::Paper,
            velocity_limit: 0.5,
            theta_max: FRAC_PI_4,
            psi_max: FRAC_PI_4,
            init_attempts: 100,
        }
    }
}

impl Params {
    /// Read a `--params` file: a JSON object with any subset of the fields.
    pub fn from_file(path: &std::path::Path) -> Result<Params> {
        let text =
            crate::input::read(path, crate::input::Kind::Params).map_err(|source| Error::Read {
                path: path.to_path_buf(),
                source,
            })?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| Error::json(path, &e))?;
        // serde reads a struct from a list too; a parameter file is an object.
        if !value.is_object() {
            return Err(Error::field(
                path.display().to_string(),
                "(top level)",
                if value.is_array() {
                    "a list"
                } else {
                    "not an object"
                },
                "a parameter file is a JSON object of names and values",
            ));
        }
        let params: Params = serde_json::from_str(&text).map_err(|e| Error::json(path, &e))?;
        params.validate(&path.display().to_string())?;
        Ok(params)
    }

    /// Check every value against its valid range; `origin` names the source.
    pub fn validate(&self, origin: &str) -> Result<()> {
        let counts = [
            ("particles", self.particles, 1_000_000),
            ("iterations", self.iterations, 10_000_000),
            ("repository", self.repository, 100_000),
            ("init_attempts", self.init_attempts, 100_000),
            ("nodes", self.nodes.unwrap_or(1), MAX_NODES),
            ("population", self.population.unwrap_or(1), 1_000_000),
        ];
        for (field, v, max) in counts {
            if !(1..=max).contains(&v) {
                return Err(Error::field(
                    origin,
                    field,
                    v,
                    format!("must be in 1..={max}"),
                ));
            }
        }
        if self.grid_divisions < 2 {
            return Err(Error::field(
                origin,
                "grid_divisions",
                self.grid_divisions,
                "must be at least 2",
            ));
        }
        let finite_non_negative = [
            ("w", self.w),
            ("w_damp", self.w_damp),
            ("c1", self.c1),
            ("c2", self.c2),
            ("kappa", self.kappa),
            ("gamma", self.gamma),
            ("delta", self.delta),
        ];
        for (field, v) in finite_non_negative {
            if !v.is_finite() || v < 0.0 {
                return Err(Error::field(
                    origin,
                    field,
                    v,
                    "must be a finite number >= 0",
                ));
            }
        }
        if !self.mu.is_finite() || self.mu <= 0.0 {
            return Err(Error::field(
                origin,
                "mu",
                self.mu,
                "must be a finite number > 0",
            ));
        }
        if !(self.velocity_limit > 0.0 && self.velocity_limit <= 1.0) {
            return Err(Error::field(
                origin,
                "velocity_limit",
                self.velocity_limit,
                "must be in (0, 1]",
            ));
        }
        if !(self.theta_max > 0.0 && self.theta_max < std::f64::consts::FRAC_PI_2) {
            return Err(Error::field(
                origin,
                "theta_max",
                self.theta_max,
                "must be in (0, pi/2) radians",
            ));
        }
        if !(self.psi_max > 0.0 && self.psi_max <= std::f64::consts::PI) {
            return Err(Error::field(
                origin,
                "psi_max",
                self.psi_max,
                "must be in (0, pi] radians",
            ));
        }
        Ok(())
    }
}
