//! The hot path's AVX2 copies (`fastmath::avx2_twin!`: the chain, F1..F4,
//! NMOPSO's move, the batches of sines, cosines and arctangents) give the
//! same fronts as the copies as built, which `NMOPSO_NO_AVX2` selects: a
//! plan each way, through the binary, with the same seed. On a CPU without
//! AVX2 both runs take the copies as built.

use nmopso::front::FrontFile;
use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

fn plan(args: &[&str], out: &Path, without_avx2: bool) -> FrontFile {
    let mut command = Command::new(BIN);
    command
        .arg("plan")
        .args(args)
        .arg("--quiet")
        .arg("--out")
        .arg(out);
    if without_avx2 {
        command.env("NMOPSO_NO_AVX2", "1");
    } else {
        command.env_remove("NMOPSO_NO_AVX2");
    }
    let output = command.output().expect("binary runs");
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&std::fs::read(out).expect("front file")).expect("front file parses")
}

#[test]
fn fronts_are_the_same_with_and_without_avx2() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("front.json");
    // The default scenario's size, 40 nodes (more than one batch of every
    // batched loop, and a remainder), and an operator's scenario whose band
    // is checked along the segments.
    let cases: [&[&str]; 3] = [
        &["christmas-3", "--seed", "3"],
        &["christmas-4", "--nodes", "40", "--iterations", "100"],
        &["christmas-geo", "--iterations", "100"],
    ];
    for args in cases {
        let with = plan(args, &out, false);
        let without = plan(args, &out, true);
        assert!(!with.solutions.is_empty(), "{args:?}: an empty front");
        let bits = |front: &FrontFile| -> Vec<Vec<u64>> {
            let solutions = front.solutions.iter();
            solutions
                .map(|s| s.objectives.iter().map(|v| v.to_bits()).collect())
                .collect()
        };
        assert_eq!(bits(&with), bits(&without), "{args:?}: objectives");
        let waypoints = |front: &FrontFile| -> Vec<Vec<[u64; 3]>> {
            let solutions = front.solutions.iter();
            let point = |p: &[f64; 3]| p.map(f64::to_bits);
            solutions
                .map(|s| s.waypoints.iter().map(point).collect())
                .collect()
        };
        assert_eq!(waypoints(&with), waypoints(&without), "{args:?}: waypoints");
    }
}
