//! The improved `nmopso` off the paper's shape, through the binary (the
//! cheap half of docs/RESULTS.md's generalisation study; the whole study is
//! `scripts/generalisation.sh`): a rugged instance that the corridor search
//! certifies, which `nmopso` plans clear of every threat where
//! `nmopso-paper` exits 3; and start and goal low in the band on
//! christmas-3, where the improved start must not lose to the paper's.

mod common;

use common::distance_to_segment as distance;
use std::path::Path;
use std::process::Command;

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("readable")).expect("JSON")
}

#[test]
fn a_certified_rugged_instance_is_planned_by_nmopso_where_the_papers_algorithm_exits_3() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Class 0 of the study: 15 threats, relief 300 m, segments check.
    let o = common::nmopso(
        d,
        &[
            "scenarios",
            "generate",
            "--seed",
            "8",
            "--class",
            "rugged",
            "--threats",
            "15",
            "--check",
            "segments",
            "--relief",
            "300",
            "--out",
            "r.json",
            "--certify",
        ],
    );
    common::ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("solvable: "));
    let o = common::nmopso(
        d,
        &[
            "plan",
            "r.json",
            "--quiet",
            "--iterations",
            "30",
            "--out",
            "n.json",
        ],
    );
    common::ok(&o);
    let scenario = json(&d.join("r.json"));
    let size = scenario["uav"]["size"].as_f64().unwrap();
    let threats = scenario["threats"].as_array().unwrap();
    let front = json(&d.join("n.json"));
    let solutions = front["solutions"].as_array().unwrap();
    assert!(!solutions.is_empty());
    for s in solutions {
        let points: Vec<Vec<f64>> = s["waypoints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                p.as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect()
            })
            .collect();
        for w in points.windows(2) {
            for t in threats {
                let (x, y, r) = (
                    t["x"].as_f64().unwrap(),
                    t["y"].as_f64().unwrap(),
                    t["radius"].as_f64().unwrap(),
                );
                assert!(distance(x, y, &w[0], &w[1]) > r + size);
            }
        }
        // Along the segments, the front's own clearance stays in the band.
        let (lo, hi) = (
            s["min_clearance"].as_f64().unwrap(),
            s["max_agl"].as_f64().unwrap(),
        );
        assert!(lo >= 100.0 - 1e-9 && hi <= 200.0 + 1e-9, "{lo} .. {hi}");
    }
    // Seeded from the corridor and guided by Deb's rule, the front is the
    // same on one thread as on two, and the summary says the search ran.
    let one = Command::new(env!("CARGO_BIN_EXE_nmopso"))
        .args(["plan", "r.json", "--iterations", "30", "--out", "one.json"])
        .env("RAYON_NUM_THREADS", "1")
        .current_dir(d)
        .output()
        .unwrap();
    assert!(one.status.success());
    // The summary reports the search and its cost.
    let summary = String::from_utf8_lossy(&one.stdout);
    assert!(
        summary.contains("corridor search (no random path of the first draw was feasible): "),
        "{summary}"
    );
    assert_eq!(json(&d.join("one.json"))["solutions"], front["solutions"]);
    let o = common::nmopso(
        d,
        &[
            "plan",
            "r.json",
            "--quiet",
            "--iterations",
            "30",
            "--algorithm",
            "nmopso-paper",
            "--out",
            "p.json",
        ],
    );
    assert_eq!(o.status.code(), Some(3));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("corridor search: solvable"), "{err}");
    assert!(!d.join("p.json").exists());
}

#[test]
fn start_and_goal_low_in_the_band_cost_nmopso_nothing_against_the_papers_algorithm() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut s = json(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/christmas-3.json"));
    s["name"] = "christmas-3-110".into();
    s["start"][2] = 110.into();
    s["goal"][2] = 110.into();
    std::fs::write(d.join("low.json"), s.to_string()).unwrap();
    let o = common::nmopso(
        d,
        &[
            "compare",
            "low.json",
            "--algorithms",
            "nmopso,nmopso-paper",
            "--seeds",
            "1..3",
            "--quiet",
            "--out",
            "out",
        ],
    );
    common::ok(&o);
    let runs = std::fs::read_to_string(d.join("out/runs.csv")).unwrap();
    let header: Vec<&str> = runs.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (alg, hv) = (col("algorithm"), col("hypervolume"));
    let mean = |which: &str| {
        let v: Vec<f64> = runs
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|f| f[alg] == which)
            .map(|f| f[hv].parse().unwrap())
            .collect();
        assert_eq!(v.len(), 3);
        v.iter().sum::<f64>() / 3.0
    };
    let (improved, paper) = (mean("nmopso"), mean("nmopso-paper"));
    // The level start this replaced held the start's 110 m: HV 0.19.
    assert!(
        improved >= paper,
        "nmopso {improved:.3} < nmopso-paper {paper:.3}"
    );
    assert!(improved > 0.7, "{improved}");
}
