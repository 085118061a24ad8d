//! Draw `compare`'s top views again from a finished comparison directory
//! (its front files), without rerunning it:
//!
//! ```sh
//! cargo run --release --example top_views -- compare christmas-1 christmas-2 christmas-3 christmas-4
//! ```
//!
//! writes `compare/top-view-<scenario>.svg` as `compare` does.

use nmopso::compare::overlay::{chosen_paths, top_view_svg};
use nmopso::compare::{Outcome, front_path};
use nmopso::front::FrontFile;
use nmopso::optim::Algorithm;
use nmopso::scenario::Source;
use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = PathBuf::from(&args[0]);
    for name in &args[1..] {
        let problem = Source::load(name)
            .and_then(|s| s.problem(None, None))
            .unwrap_or_else(|e| panic!("{e}"));
        let mut outcomes = Vec::new();
        for &a in Algorithm::ALL {
            for seed in 1.. {
                let file = front_path(&dir, name, a, seed);
                if !file.exists() {
                    break;
                }
                let front = FrontFile::read(&file).unwrap_or_else(|e| panic!("{e}"));
                outcomes.push(Outcome {
                    scenario: 0,
                    algorithm: a,
                    seed,
                    front: front.solutions.iter().map(|s| s.objectives).collect(),
                    evaluations: front.evaluations,
                    seconds: 0.0,
                    checkpoints: Vec::new(),
                    file,
                });
            }
        }
        let present: Vec<Algorithm> = Algorithm::ALL
            .iter()
            .copied()
            .filter(|a| outcomes.iter().any(|o| o.algorithm == *a))
            .collect();
        let mine: Vec<&Outcome> = outcomes.iter().collect();
        let paths = chosen_paths(&mine, &present).unwrap_or_else(|e| panic!("{e}"));
        let out = dir.join(format!("top-view-{name}.svg"));
        std::fs::write(&out, top_view_svg(&problem, &paths)).expect("write");
        eprintln!("wrote {}", out.display());
    }
}
