//! Choosing the one Pareto solution that a mission file, a highlighted path
//! or a side profile shows: `--pick knee|min-f1..min-f5|index:N|weights:a,b,..`
//! (`min-f5` and a fifth weight for a front that plans the flight time F5).
//!
//! Objectives are first normalised over the front, `(F_i - min_i) / (max_i -
//! min_i)` (0 for an objective that is the same for every member). The knee is
//! the member closest (Euclidean) to the ideal point, the origin of that
//! normalised space; `weights` minimises the weighted sum of the normalised
//! objectives. Ties go to the lowest index, so the choice is deterministic.

use crate::front::FrontFile;
use crate::problem::Objectives;
use crate::{Error, Result};
use std::fmt;
use std::str::FromStr;

/// How to choose one solution of a front.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pick {
    Knee,
    /// The smallest value of objective `i` (0-based), ties broken by the knee distance.
    Min(usize),
    Index(usize),
    Weights(Objectives),
}

impl fmt::Display for Pick {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Pick::Knee => write!(f, "knee"),
            Pick::Min(i) => write!(f, "min-f{}", i + 1),
            Pick::Index(n) => write!(f, "index:{n}"),
            Pick::Weights(w) => {
                let w: Vec<String> = w.iter().map(f64::to_string).collect();
                write!(f, "weights:{}", w.join(","))
            }
        }
    }
}

impl FromStr for Pick {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Pick, String> {
        let usage = "expected knee, min-f1 .. min-f5, index:N or weights:a,b,c,d[,e]";
        match s {
            "knee" => return Ok(Pick::Knee),
            "min-f1" | "min-f2" | "min-f3" | "min-f4" | "min-f5" => {
                return Ok(Pick::Min(usize::from(s.as_bytes()[5] - b'1')));
            }
            _ => {}
        }
        if let Some(n) = s.strip_prefix("index:") {
            return n
                .parse()
                .map(Pick::Index)
                .map_err(|_| format!("`{n}` is not a solution index; {usage}"));
        }
        if let Some(list) = s.strip_prefix("weights:") {
            let w: Vec<f64> = list
                .split(',')
                .map(|v| v.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| format!("`{list}` is not four or five numbers; {usage}"))?;
            if !(crate::objective::PAPER..=crate::types::MAX_OBJECTIVES).contains(&w.len()) {
                return Err(format!("`{list}` is not four or five numbers; {usage}"));
            }
            let w = Objectives::new(&w);
            if w.iter().any(|v| !v.is_finite() || *v < 0.0) || w.iter().sum::<f64>() <= 0.0 {
                return Err(format!(
                    "weights `{list}` must be finite, >= 0 and not all 0"
                ));
            }
            return Ok(Pick::Weights(w));
        }
        Err(format!("`{s}`: {usage}"))
    }
}

/// Each member's objectives normalised over the front (see the module doc).
pub fn normalised(costs: &[Objectives]) -> Vec<Objectives> {
    let m = costs.first().map_or(0, |c| c.len());
    let mut lo = Objectives::filled(m, f64::INFINITY);
    let mut hi = Objectives::filled(m, f64::NEG_INFINITY);
    for c in costs {
        for i in 0..m {
            lo[i] = lo[i].min(c[i]);
            hi[i] = hi[i].max(c[i]);
        }
    }
    costs
        .iter()
        .map(|c| {
            let mut n = *c;
            for i in 0..m {
                let span = hi[i] - lo[i];
                n[i] = if span > 0.0 {
                    (c[i] - lo[i]) / span
                } else {
                    0.0
                };
            }
            n
        })
        .collect()
}

/// The index minimising `key`, the first on ties.
fn argmin(values: impl Iterator<Item = (f64, f64)>) -> usize {
    let mut best = (0, (f64::INFINITY, f64::INFINITY));
    for (i, k) in values.enumerate() {
        if k.0 < best.1.0 || (k.0 == best.1.0 && k.1 < best.1.1) {
            best = (i, k);
        }
    }
    best.0
}

impl Pick {
    /// The index into `costs` this pick selects.
    ///
    /// Errors: an index past the end, or an empty front.
    pub fn select(&self, costs: &[Objectives], origin: &str) -> Result<usize> {
        if costs.is_empty() {
            return Err(Error::field(
                origin,
                "solutions",
                "[]",
                "the front is empty",
            ));
        }
        let m = costs[0].len();
        let fits = match self {
            Pick::Min(i) => *i < m,
            Pick::Weights(w) => w.len() == m,
            _ => true,
        };
        if !fits {
            return Err(Error::field(
                origin,
                "--pick",
                self,
                format!(
                    "the front has {m} objectives ({})",
                    crate::objective::keys(m).collect::<Vec<_>>().join(", ")
                ),
            ));
        }
        let norm = normalised(costs);
        let knee: Vec<f64> = norm
            .iter()
            .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
            .collect();
        Ok(match *self {
            Pick::Knee => argmin(knee.iter().map(|&d| (d, 0.0))),
            Pick::Min(i) => argmin(costs.iter().zip(&knee).map(|(c, &d)| (c[i], d))),
            Pick::Index(n) => {
                if n >= costs.len() {
                    return Err(Error::field(
                        origin,
                        "--pick",
                        format!("index:{n}"),
                        format!(
                            "the front has {} solutions, index:0 .. index:{} (counted from 0)",
                            costs.len(),
                            costs.len() - 1
                        ),
                    ));
                }
                n
            }
            Pick::Weights(w) => argmin(
                norm.iter()
                    .zip(&knee)
                    .map(|(c, &d)| (c.iter().zip(&w).map(|(v, w)| v * w).sum::<f64>(), d)),
            ),
        })
    }

    /// Select from a front file.
    pub fn choose(&self, front: &FrontFile, origin: &str) -> Result<usize> {
        let costs: Vec<Objectives> = front.solutions.iter().map(|s| s.objectives).collect();
        self.select(&costs, origin)
    }

    /// The line a command prints about the solution it picked, once its
    /// work has succeeded: its index as `--pick index:N` takes it (counted
    /// from 0, the order of the front file's `solutions`).
    pub fn describe(&self, front: &FrontFile, i: usize) -> String {
        format!(
            "picked index:{i} ({self}), of {} solutions numbered from 0: {}",
            front.solutions.len(),
            crate::objective::describe(&front.solutions[i].objectives, "  ")
        )
    }
}
