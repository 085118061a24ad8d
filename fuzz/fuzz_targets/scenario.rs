//! Fuzz target: the scenario reader. The bytes are a scenario file; it is
//! loaded, validated into a problem (its DEM too, if a built-in one is
//! named) and, if valid, a straight path from start to goal is evaluated.
//! Errors are fine; a panic, a hang or a blow-up of memory is a crash.
#![cfg_attr(fuzzing, no_main)]

#[path = "../src/scratch.rs"]
mod scratch;
use scratch::scratch;

/// Run `data` through the reader (also called by tests/fuzz_corpus.rs).
pub fn check(data: &[u8]) {
    let path = scratch("scenario.json", data);
    let Ok(source) = nmopso::scenario::Source::load(path.to_str().unwrap()) else {
        return;
    };
    let Ok(problem) = source.problem(None, None) else {
        return;
    };
    let n = problem.nodes;
    let nodes: Vec<[f64; 3]> = (1..=n)
        .map(|i| {
            let t = i as f64 / (n + 1) as f64;
            std::array::from_fn(|k| problem.start[k] + t * (problem.goal[k] - problem.start[k]))
        })
        .collect();
    let mut abs = Vec::new();
    let _ = problem.evaluate(&nodes, &mut abs);
}

#[cfg(fuzzing)]
libfuzzer_sys::fuzz_target!(|data: &[u8]| check(data));

#[cfg(not(fuzzing))]
#[allow(dead_code)]
fn main() {}
