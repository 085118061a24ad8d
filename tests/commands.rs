//! The commands end to end through the binary: `plan --algorithm`, what a
//! front file records of its run, the printed summary, `--help`, the units
//! of errors, `validate`'s ground range, and a sweep that does not repeat a
//! baseline across a parameter it does not use.

use serde_json::Value;
use std::path::Path;

mod common;
use common::{nmopso, ok};

fn read(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).expect("file")).expect("JSON")
}

const SMALL: [&str; 5] = ["--particles", "10", "--iterations", "5", "--quiet"];

/// NMOPSO's calls at 10 particles, 5 iterations, mu 0.5: the swarm, one
/// call a particle and iteration, and mutations at rates (1 - t/4)^2 =
/// 1, 0.5625, 0.25, 0.0625, 0: 10 * (1 + 5 + 1.875) = 78.75, so 79. A
/// baseline of 10 makes 10 calls at the start and 10 an iteration: it gets
/// ceil((79 - 10) / 10) = 7 iterations and makes 80 calls.
#[test]
fn plan_runs_a_baseline_under_nmopsos_budget_and_records_its_own_parameters() {
    let dir = tempfile::tempdir().unwrap();
    for (name, own, foreign) in [("pso", "c1", "kappa"), ("de", "crossover_rate", "c1")] {
        let out = format!("{name}.json");
        ok(&nmopso(
            dir.path(),
            &[
                &["plan", "field", "--algorithm", name, "--out", &out][..],
                &SMALL,
            ]
            .concat(),
        ));
        let front = read(&dir.path().join(&out));
        assert_eq!(front["algorithm"], name);
        let params = &front["params"];
        assert!(params.get(own).is_some(), "{name} records {own}: {params}");
        assert!(
            params.get(foreign).is_none(),
            "{name} does not record {foreign}: {params}"
        );
        assert_eq!(params["encoding"], "cartesian");
        assert_eq!(params["budget"]["kind"], "evaluations");
        assert_eq!(params["budget"]["iterations"], 7);
        assert_eq!(params["budget"]["max_evaluations"], 79);
        assert_eq!(front["evaluations"], 80);
    }
    ok(&nmopso(
        dir.path(),
        &[&["plan", "field", "--out", "n.json"][..], &SMALL].concat(),
    ));
    let front = read(&dir.path().join("n.json"));
    assert_eq!(front["algorithm"], "nmopso");
    assert_eq!(front["params"]["kappa"], 2.0);
    assert_eq!(front["params"]["encoding"], "nav");
    assert_eq!(front["params"]["budget"]["iterations"], 5);
    let unknown = nmopso(dir.path(), &["plan", "field", "--algorithm", "sa"]);
    assert_eq!(unknown.status.code(), Some(2));
}

/// The summary `plan` prints agrees with the front file it wrote.
#[test]
fn plan_prints_a_summary_of_the_front_it_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let stdout = ok(&nmopso(
        dir.path(),
        &[
            "plan",
            "field",
            "--seed",
            "3",
            "--particles",
            "20",
            "--iterations",
            "10",
        ],
    ));
    let front = read(&dir.path().join("field.front.json"));
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines[0],
        "scenario field  algorithm nmopso  seed 3  particles 20  iterations 10"
    );
    let n = front["solutions"].as_array().unwrap().len();
    assert!(
        lines[1].starts_with(&format!(
            "front: {n} solutions, {} evaluations, ",
            front["evaluations"]
        )),
        "{}",
        lines[1]
    );
    for (k, name) in ["F1 length", "F2 threat", "F3 altitude", "F4 smooth"]
        .iter()
        .enumerate()
    {
        let row = lines
            .iter()
            .find(|l| l.starts_with(name))
            .expect("objective row");
        let cols: Vec<f64> = row[name.len()..]
            .split_whitespace()
            .map(|c| c.parse().unwrap())
            .collect();
        let values: Vec<f64> = front["solutions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["objectives"][k].as_f64().unwrap())
            .collect();
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        for (shown, exact) in [(cols[0], min), (cols[1], max), (cols[2], mean)] {
            assert!((shown - exact).abs() <= 5e-5, "{name}: {shown} vs {exact}");
        }
    }
    let hv = front["metrics"]["hypervolume"].as_f64().unwrap();
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with(&format!("hypervolume {hv:.4}"))),
        "{stdout}"
    );
    assert_eq!(lines.last().copied(), Some("wrote field.front.json"));
}

#[test]
fn help_documents_the_exit_codes_and_sweep_help_the_file_format() {
    let dir = tempfile::tempdir().unwrap();
    let help = ok(&nmopso(dir.path(), &["--help"]));
    assert!(
        help.contains("Exit codes: 0 success, 2 bad input"),
        "{help}"
    );
    assert!(help.contains("3 no feasible path found"), "{help}");
    let sweep = ok(&nmopso(dir.path(), &["sweep", "--help"]));
    assert!(
        sweep.contains("\"scenarios\"") && sweep.contains("\"seeds\""),
        "{sweep}"
    );
    assert!(
        !sweep.contains("README"),
        "an installed binary has no README: {sweep}"
    );
}

#[test]
fn angle_errors_answer_in_degrees() {
    let dir = tempfile::tempdir().unwrap();
    let out = nmopso(dir.path(), &["plan", "field", "--theta-max-deg", "100"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("`--theta-max-deg` = 100: must be in (0, 90) degrees"),
        "{err}"
    );
    assert!(!err.contains("radians"), "{err}");
}

#[test]
fn an_unknown_key_inside_terrain_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = r#"{"name": "t", "frame": "local",
        "terrain": {"flat": {"height": 0, "width": 100, "length": 100}, "slope": 3},
        "start": [5, 5, 10], "goal": [95, 95, 10], "altitude": {"min": 5, "max": 30},
        "uav": {"size": 0.5, "danger_distance": 5}, "threats": [], "nodes": 5}"#;
    std::fs::write(dir.path().join("t.json"), scenario).unwrap();
    let out = nmopso(dir.path(), &["validate", "t.json"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown field `slope`"), "{err}");
}

/// christmas-3's DEM has raw heights down to -2.2 m (and NoData sea); the
/// planner reads both as 0, so the ground it plans over starts at 0.
#[test]
fn validate_prints_the_ground_the_planner_uses_and_the_raw_range() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok(&nmopso(dir.path(), &["validate", "christmas-3"]));
    assert!(out.contains("ground 0.0 .. 358.4 m as planned"), "{out}");
    assert!(out.contains("raw heights -2.2 .. 358.4 m"), "{out}");
}

/// 2 algorithms over a kappa axis of 2 values and 2 seeds: nmopso uses
/// kappa (4 runs), pso does not (2 runs, not 4 with repeated results).
#[test]
fn a_sweep_runs_a_baseline_once_per_parameter_set_it_uses() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = r#"{"scenarios": ["field"], "seeds": [1, 2],
        "params": {"particles": [8], "iterations": [3], "kappa": [1, 3]},
        "algorithms": ["nmopso", "pso"]}"#;
    std::fs::write(dir.path().join("s.json"), sweep).unwrap();
    let out = nmopso(dir.path(), &["sweep", "s.json", "--out", "r.jsonl"]);
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("note: pso does not use kappa"), "{err}");
    let text = std::fs::read_to_string(dir.path().join("r.jsonl")).unwrap();
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let count = |a: &str| lines.iter().filter(|l| l["algorithm"] == a).count();
    assert_eq!((count("nmopso"), count("pso")), (4, 2));
    let mut ids: Vec<&str> = lines
        .iter()
        .map(|l| l["run_id"].as_str().unwrap())
        .collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), 6, "every run id once");
    let csv = ok(&nmopso(
        dir.path(),
        &[
            "sweep",
            "summarize",
            "r.jsonl",
            "--by",
            "algorithm,kappa",
            "--quiet",
        ],
    ));
    for key in ["nmopso,1,", "nmopso,3,"] {
        assert!(
            csv.lines().any(|l| l.starts_with(key)),
            "integral kappa prints as given: {csv}"
        );
    }
}

/// A geographic DEM (EPSG:4326, as GLO-30 and SRTM are) is named as such,
/// its pixels in degrees, and planning over it in the grid frame warns.
#[test]
fn a_geographic_dem_is_recognised_and_planning_over_it_warns() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/geographic-4326.tif"),
        dir.path().join("geo.tif"),
    )
    .unwrap();
    let scenario = r#"{"name": "g", "frame": "grid", "terrain": {"dem": "geo.tif"},
        "start": [3, 3, 150], "goal": [37, 37, 150], "altitude": {"min": 100, "max": 200},
        "uav": {"size": 0.1, "danger_distance": 0.5}, "threats": [], "nodes": 4}"#;
    std::fs::write(dir.path().join("g.json"), scenario).unwrap();
    let out = ok(&nmopso(dir.path(), &["validate", "g.json"]));
    assert!(
        out.contains("pixel 0.00025000 x 0.00025000 degrees, CRS EPSG:4326 (geographic)"),
        "{out}"
    );
    let plan = nmopso(
        dir.path(),
        &["plan", "g.json", "--particles", "10", "--iterations", "3"],
    );
    ok(&plan);
    let err = String::from_utf8_lossy(&plan.stderr);
    assert!(
        err.contains("warning: ") && err.contains("geographic (EPSG:4326)"),
        "{err}"
    );
}
