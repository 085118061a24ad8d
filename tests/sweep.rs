//! End-to-end tests of `nmopso sweep` and `nmopso sweep summarize` through
//! the binary, on the flat built-in `field` (no DEM needed) with tiny budgets.

use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

fn nmopso(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env_remove("NMOPSO_DATA_DIR")
        .output()
        .expect("binary runs")
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "exit {:?}, stderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Exit code 2 and one `error:` line on stderr that contains every `needle`.
fn bad_input(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert_eq!(err.lines().count(), 1, "stderr: {err}");
    assert!(err.starts_with("error: "), "stderr: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

/// 2 particle counts x 2 kappas x 3 seeds = 12 runs of 10 iterations.
fn sweep_json() -> Value {
    json!({
        "scenarios": ["field"],
        "seeds": "1..3",
        "params": {
            "particles": [8, 12],
            "iterations": [10],
            "kappa": { "from": 1, "to": 3, "steps": 2 }
        }
    })
}

fn write(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, v.to_string()).expect("write");
    p
}

/// The lines of a results file by run id, without the wall time (which
/// legitimately differs between two runs of the same id).
fn by_id(path: &Path) -> BTreeMap<String, Value> {
    let text = std::fs::read_to_string(path).expect("results file");
    assert!(text.is_empty() || text.ends_with('\n'), "torn last line");
    let mut map = BTreeMap::new();
    for line in text.lines() {
        let mut v: Value = serde_json::from_str(line).expect("JSON line");
        v.as_object_mut().expect("object").remove("wall_seconds");
        let id = v["run_id"].as_str().expect("run_id").to_string();
        assert!(
            map.insert(id, v).is_none(),
            "a run id twice in {}",
            path.display()
        );
    }
    map
}

#[test]
fn sweep_writes_one_line_per_run_with_every_parameter() {
    let dir = tempfile::tempdir().expect("tempdir");
    write(dir.path(), "s.json", &sweep_json());
    ok(&nmopso(
        dir.path(),
        &[
            "sweep",
            "s.json",
            "--out",
            "r.jsonl",
            "--quiet",
            "--keep-fronts",
            "fronts",
        ],
    ));
    let lines = by_id(&dir.path().join("r.jsonl"));
    assert_eq!(lines.len(), 12);
    let mut combos = std::collections::BTreeSet::new();
    for (id, line) in &lines {
        assert_eq!(id.len(), 16);
        assert_eq!(line["scenario"], "field");
        assert_eq!(line["algorithm"], "nmopso");
        assert_eq!(line["params"]["iterations"], 10);
        assert_eq!(line["params"]["nodes"], 10);
        combos.insert((
            line["params"]["particles"].to_string(),
            line["params"]["kappa"].to_string(),
            line["seed"].to_string(),
        ));
        // Every run evaluates its swarm at least once per iteration and at init.
        let particles = line["params"]["particles"].as_u64().expect("particles");
        assert!(line["evaluations"].as_u64().expect("evaluations") >= particles * 11);
        // The kept front file is that run's: same size and hypervolume.
        let front: Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join(format!("fronts/{id}.front.json")))
                .expect("front kept"),
        )
        .expect("front JSON");
        assert_eq!(front["seed"], line["seed"]);
        assert_eq!(front["metrics"]["size"], line["front_size"]);
        assert_eq!(front["metrics"]["hypervolume"], line["hypervolume"]);
    }
    // kappa 1..3 in 2 steps is {1, 3}: the product has all 2 x 2 x 3 combinations.
    assert_eq!(combos.len(), 12);
    assert!(combos.contains(&("12".into(), "3.0".into(), "2".into())));
}

#[test]
fn a_sweep_runs_the_baselines_with_their_own_encoding() {
    // NSGA-II searches Cartesian waypoints (no `nav` in its front file),
    // MOPSO on navigation variables does (n = 10 triples).
    let dir = tempfile::tempdir().expect("tempdir");
    let sweep = json!({
        "scenarios": ["field"],
        "seeds": "1..2",
        "algorithms": ["nsga2", "mopso-nav"],
        "params": { "particles": [10], "iterations": [5] }
    });
    write(dir.path(), "s.json", &sweep);
    ok(&nmopso(
        dir.path(),
        &[
            "sweep",
            "s.json",
            "--out",
            "r.jsonl",
            "--quiet",
            "--keep-fronts",
            "fronts",
        ],
    ));
    let lines = by_id(&dir.path().join("r.jsonl"));
    assert_eq!(lines.len(), 4);
    for (id, line) in &lines {
        let front: Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join(format!("fronts/{id}.front.json")))
                .expect("front kept"),
        )
        .expect("front JSON");
        assert_eq!(front["algorithm"], line["algorithm"]);
        let nav = front["solutions"]
            .as_array()
            .expect("solutions")
            .iter()
            .map(|s| s.get("nav").is_some());
        match line["algorithm"].as_str() {
            Some("nsga2") => assert!(nav.clone().all(|has| !has)),
            Some("mopso-nav") => assert!(nav.clone().all(|has| has)),
            other => panic!("unexpected algorithm {other:?}"),
        }
    }
}

#[test]
fn union_of_shards_equals_the_unsharded_sweep() {
    let dir = tempfile::tempdir().expect("tempdir");
    write(dir.path(), "s.json", &sweep_json());
    ok(&nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "all.jsonl", "--quiet"],
    ));
    let all = by_id(&dir.path().join("all.jsonl"));
    let mut union = BTreeMap::new();
    for k in 0..3 {
        let out = format!("shard{k}.jsonl");
        ok(&nmopso(
            dir.path(),
            &[
                "sweep",
                "s.json",
                "--out",
                &out,
                "--shard",
                &format!("{k}/3"),
                "--quiet",
            ],
        ));
        let shard = by_id(&dir.path().join(&out));
        assert_eq!(shard.len(), 4, "12 runs split 4 / 4 / 4");
        for (id, line) in shard {
            assert!(union.insert(id, line).is_none(), "shards overlap");
        }
    }
    assert_eq!(union, all);
}

#[test]
fn interrupted_and_resumed_equals_uninterrupted() {
    let dir = tempfile::tempdir().expect("tempdir");
    write(dir.path(), "s.json", &sweep_json());
    ok(&nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "full.jsonl", "--quiet"],
    ));
    let full_text = std::fs::read_to_string(dir.path().join("full.jsonl")).expect("full");
    // A kill after 5 finished runs, in the middle of writing the 6th line.
    let lines: Vec<&str> = full_text.split_inclusive('\n').collect();
    let cut = lines[..5].concat() + &lines[5][..lines[5].len() / 2];
    std::fs::write(dir.path().join("cut.jsonl"), &cut).expect("write");
    let out = nmopso(dir.path(), &["sweep", "s.json", "--out", "cut.jsonl"]);
    ok(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("12 runs, 5 already in cut.jsonl, 7 made now"),
        "{stdout}"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("torn last line"));
    let resumed = by_id(&dir.path().join("cut.jsonl"));
    assert_eq!(resumed, by_id(&dir.path().join("full.jsonl")));
    // The five lines that were whole are untouched, byte for byte.
    let text = std::fs::read_to_string(dir.path().join("cut.jsonl")).expect("cut");
    assert!(text.starts_with(&lines[..5].concat()));
    // A third run has nothing left to do.
    let again = nmopso(dir.path(), &["sweep", "s.json", "--out", "cut.jsonl"]);
    assert!(String::from_utf8_lossy(&again.stdout).contains("12 already in cut.jsonl, 0 made now"));
}

#[test]
fn run_ids_depend_on_content_not_on_the_sweep_files_layout() {
    let dir = tempfile::tempdir().expect("tempdir");
    write(dir.path(), "a.json", &sweep_json());
    // The same runs written differently: parameters in another order, seeds as
    // a list, kappa as a list, the field scenario as a file.
    let scenario = json!({
        "name": "field", "frame": "local",
        "origin": { "lat": -33.876399, "lon": 151.192293 },
        "terrain": { "flat": { "height": 0, "width": 100, "length": 100 } },
        "start": [5, 5, 10], "goal": [95, 95, 10],
        "altitude": { "min": 5, "max": 30 },
        "uav": { "size": 0.5, "danger_distance": 5 },
        "threats": [
            { "x": 30, "y": 28, "radius": 8 }, { "x": 58, "y": 42, "radius": 10 },
            { "x": 36, "y": 70, "radius": 9 }, { "x": 76, "y": 74, "radius": 7 }
        ],
        "nodes": 10
    });
    write(dir.path(), "field-copy.json", &scenario);
    write(
        dir.path(),
        "b.json",
        &json!({
            "params": { "kappa": [3.0, 1], "iterations": [10], "particles": [12, 8] },
            "seeds": [3, 1, 2],
            "scenarios": ["field-copy.json"],
            "algorithms": ["nmopso"]
        }),
    );
    ok(&nmopso(
        dir.path(),
        &["sweep", "a.json", "--out", "a.jsonl", "--quiet"],
    ));
    ok(&nmopso(
        dir.path(),
        &["sweep", "b.json", "--out", "b.jsonl", "--quiet"],
    ));
    let a = by_id(&dir.path().join("a.jsonl"));
    let b = by_id(&dir.path().join("b.jsonl"));
    let ids = |m: &BTreeMap<String, Value>| m.keys().cloned().collect::<Vec<_>>();
    assert_eq!(ids(&a), ids(&b));
    // Same ids, same results (the scenario label differs, nothing else).
    for (id, line) in &a {
        let mut other = b[id].clone();
        other["scenario"] = "field".into();
        assert_eq!(*line, other);
    }
}

/// Three hand-made lines: two runs with 50 particles (hypervolume 0.5 and
/// 0.8, F1 min 0.1 and 0.2), one with 100 (hypervolume 0.9), and a repeat of
/// the first from another shard.
fn hand_made(dir: &Path) -> [PathBuf; 2] {
    let line = |id: &str, particles: u64, seed: u64, hv: f64, f1: f64| {
        let mut params = json!({
            "particles": 100, "iterations": 500, "repository": 50, "nodes": 10, "w": 1.0,
            "w_damp": 0.98, "c1": 1.5, "c2": 1.5, "grid_divisions": 7, "kappa": 2.0,
            "gamma": 2.0, "delta": 5.0, "mu": 0.5, "mutation": "paper", "velocity_limit": 0.5,
            "theta_max": std::f64::consts::FRAC_PI_4, "psi_max": std::f64::consts::FRAC_PI_4, "init_attempts": 100
        });
        params["particles"] = particles.into();
        json!({
            "run_id": id, "algorithm": "nmopso", "scenario": "field", "params": params,
            "seed": seed, "front_size": 10, "f1_min": f1, "f1_mean": 0.3, "f2_min": 0.0,
            "f2_mean": 0.0, "f3_min": 0.1, "f3_mean": 0.2, "f4_min": 0.01, "f4_mean": 0.02,
            "hypervolume": hv, "sd": 1.0, "evaluations": 1000, "wall_seconds": 0.5
        })
        .to_string()
    };
    let a = dir.join("a.jsonl");
    let b = dir.join("b.jsonl");
    std::fs::write(
        &a,
        format!(
            "{}\n{}\n",
            line("0000000000000001", 50, 1, 0.5, 0.1),
            line("0000000000000002", 50, 2, 0.8, 0.2)
        ),
    )
    .expect("write");
    let mut repeat: Value =
        serde_json::from_str(&line("0000000000000001", 50, 1, 0.5, 0.1)).expect("json");
    repeat["wall_seconds"] = 0.7.into(); // only the wall time may differ
    std::fs::write(
        &b,
        format!("{}\n{repeat}\n", line("0000000000000003", 100, 1, 0.9, 0.3)),
    )
    .expect("write");
    [a, b]
}

#[test]
fn summarize_hand_made_lines_gives_hand_computed_statistics() {
    let dir = tempfile::tempdir().expect("tempdir");
    hand_made(dir.path());
    let out = nmopso(
        dir.path(),
        &[
            "sweep",
            "summarize",
            "a.jsonl",
            "b.jsonl",
            "--by",
            "particles",
            "--out",
            "s.csv",
        ],
    );
    ok(&out);
    let csv = std::fs::read_to_string(dir.path().join("s.csv")).expect("csv");
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let col = |name: &str| rows[0].iter().position(|c| *c == name).expect(name);
    assert_eq!(rows.len(), 3, "{csv}");
    let num = |r: usize, name: &str| rows[r][col(name)].parse::<f64>().expect("number");
    // particles 50: hypervolume 0.5, 0.8 -> mean 0.65, sample std
    // sqrt(2 * 0.15^2 / 1) = 0.212132..., median 0.65.
    assert_eq!(rows[1][col("particles")], "50");
    assert_eq!(rows[1][col("runs")], "2");
    assert!((num(1, "hypervolume_mean") - 0.65).abs() < 1e-12);
    assert!((num(1, "hypervolume_std") - 0.212_132_034_355_964_3).abs() < 1e-12);
    assert!((num(1, "hypervolume_median") - 0.65).abs() < 1e-12);
    assert!((num(1, "f1_min_mean") - 0.15).abs() < 1e-12);
    // particles 100: one run, std 0.
    assert_eq!(rows[2][col("particles")], "100");
    assert_eq!(rows[2][col("runs")], "1");
    assert!((num(2, "hypervolume_mean") - 0.9).abs() < 1e-12);
    assert_eq!(num(2, "hypervolume_std"), 0.0);
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("3 runs from 2 files (1 duplicate lines merged)")
    );
}

#[test]
fn summarize_refuses_duplicates_that_disagree() {
    let dir = tempfile::tempdir().expect("tempdir");
    let [a, _] = hand_made(dir.path());
    let text = std::fs::read_to_string(&a).expect("a");
    let first = text
        .lines()
        .next()
        .expect("line")
        .replace("\"hypervolume\":0.5", "\"hypervolume\":0.6");
    std::fs::write(dir.path().join("c.jsonl"), format!("{first}\n")).expect("write");
    let out = nmopso(
        dir.path(),
        &["sweep", "summarize", "a.jsonl", "c.jsonl", "--out", "s.csv"],
    );
    bad_input(&out, &["c.jsonl: line 1", "0000000000000001", "a.jsonl:1"]);
    assert!(!dir.path().join("s.csv").exists());
}

#[test]
fn bad_sweep_input_names_the_place() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cases: Vec<(Value, Vec<&str>)> = vec![
        (
            json!({"scenarios": ["field"], "seeds": "1..2", "params": {"particlez": [5]}}),
            vec!["s.json", "params.particlez", "unknown parameter"],
        ),
        (
            json!({"scenarios": ["field"], "seeds": "1..2", "params": {"kappa": []}}),
            vec!["s.json", "params.kappa", "empty"],
        ),
        (
            json!({"scenarios": ["field"], "seeds": "1..2", "params": {"particles": [5, 0]}}),
            vec!["s.json", "params.particles[1]", "= 0", "1..="],
        ),
        (
            json!({"scenarios": ["field"], "seeds": "1..2", "params": {"velocity_limit": {"from": 0.5, "to": 2, "steps": 3}}}),
            vec!["params.velocity_limit[1]", "(0, 1]"],
        ),
        (
            json!({"scenarios": ["field"], "seeds": "1..2", "params": {"kappa": {"from": 1, "to": 2}}}),
            vec!["params.kappa.steps"],
        ),
        (
            json!({"scenarios": ["field"], "seeds": "5..2"}),
            vec!["`seeds`", "empty"],
        ),
        (
            json!({"scenarios": ["field"], "seeds": "1..2", "algorithms": ["nmopso", "nsga3"]}),
            vec!["algorithms[1]", "nsga3", "known: nmopso", "nsga2", "ga"],
        ),
        (
            json!({"scenarios": ["nowhere.json"], "seeds": "1..2"}),
            vec!["nowhere.json"],
        ),
        (
            json!({"scenarios": [], "seeds": "1..2"}),
            vec!["`scenarios`", "empty"],
        ),
    ];
    for (sweep, needles) in cases {
        write(dir.path(), "s.json", &sweep);
        let out = nmopso(
            dir.path(),
            &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
        );
        bad_input(&out, &needles);
        assert!(
            !dir.path().join("r.jsonl").exists(),
            "no output after bad input"
        );
    }
}

#[test]
fn a_malformed_line_in_the_results_file_is_an_error_not_overwritten() {
    let dir = tempfile::tempdir().expect("tempdir");
    write(dir.path(), "s.json", &sweep_json());
    let garbage = "{\"run_id\": \"x\"}\nnot json\n";
    std::fs::write(dir.path().join("r.jsonl"), garbage).expect("write");
    let out = nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
    );
    bad_input(&out, &["r.jsonl: line 1", "not a sweep result line"]);
    assert_eq!(
        std::fs::read_to_string(dir.path().join("r.jsonl")).expect("r"),
        garbage
    );
    let out = nmopso(dir.path(), &["sweep", "summarize", "r.jsonl"]);
    bad_input(&out, &["r.jsonl: line 1"]);
    let out = nmopso(
        dir.path(),
        &["sweep", "summarize", "r.jsonl", "--by", "colour"],
    );
    bad_input(&out, &["--by", "colour", "unknown field"]);
    let out = nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "r.jsonl", "--shard", "3/3"],
    );
    assert_eq!(out.status.code(), Some(2));
}

/// A scenario file of `field`'s shape named `name`, its first threat moved
/// by `shift` metres, so each shift is another scenario's content.
fn scenario_file(dir: &Path, name: &str, shift: f64) {
    let scenario = json!({
        "name": "s", "frame": "local",
        "terrain": {"flat": {"height": 0, "width": 100, "length": 100}},
        "start": [5, 5, 10], "goal": [95, 95, 10],
        "altitude": {"min": 5, "max": 30},
        "uav": {"size": 0.5, "danger_distance": 5},
        "threats": [{"x": 30.0 + shift, "y": 28, "radius": 8}],
        "nodes": 10
    });
    write(dir, name, &scenario);
}

/// 3,000 scenario files, every one another scenario, start (shard 0/100000
/// makes one run); then the last made a copy of the first's content is
/// refused naming both. The duplicate check looks each scenario up once
/// (before, it compared each with all before it: 8,000 files took minutes).
#[test]
fn thousands_of_scenario_files_are_checked_against_each_other_by_content() {
    let dir = tempfile::tempdir().expect("tempdir");
    let n = 3000;
    let names: Vec<String> = (0..n).map(|i| format!("s{i}.json")).collect();
    for (i, name) in names.iter().enumerate() {
        scenario_file(dir.path(), name, i as f64 * 0.001);
    }
    let sweep = json!({"scenarios": names, "seeds": [1],
        "params": {"particles": [4], "iterations": [2]}});
    write(dir.path(), "s.json", &sweep);
    let args = [
        "sweep", "s.json", "--out", "r.jsonl", "--quiet", "--shard", "0/100000",
    ];
    ok(&nmopso(dir.path(), &args));
    let lines = by_id(&dir.path().join("r.jsonl"));
    assert_eq!(lines.len(), 1);
    assert_eq!(lines.values().next().expect("line")["scenario"], "s0.json");

    // The same content under another name and another layout of its JSON.
    let first: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("s0.json")).expect("s0"))
            .expect("json");
    std::fs::write(
        dir.path().join(&names[n - 1]),
        serde_json::to_string_pretty(&first).expect("json"),
    )
    .expect("write");
    std::fs::remove_file(dir.path().join("r.jsonl")).expect("rm");
    let out = nmopso(dir.path(), &args);
    bad_input(
        &out,
        &[
            &format!("scenarios[{}]", n - 1),
            &names[n - 1],
            "the same scenario as \"s0.json\"",
        ],
    );
    assert!(!dir.path().join("r.jsonl").exists());
}

/// Hand-made lines of two scenarios (a, b) and, in another file, two
/// algorithms: grouped by particles alone, each group would mix them.
#[test]
fn summarize_refuses_to_pool_scenarios_or_algorithms_not_in_by() {
    let dir = tempfile::tempdir().expect("tempdir");
    let [a, b] = hand_made(dir.path());
    // b.jsonl's new run (id 3) under scenario b; its repeat of run 1 is
    // left out (it would disagree with a.jsonl's scenario).
    let text = std::fs::read_to_string(&b).expect("b");
    let first = text.lines().next().expect("line");
    std::fs::write(
        dir.path().join("two.jsonl"),
        format!(
            "{}{}\n",
            std::fs::read_to_string(&a).expect("a"),
            first.replace("\"scenario\":\"field\"", "\"scenario\":\"b\"")
        ),
    )
    .expect("write");
    let summarize = |by: &str, file: &str| {
        nmopso(
            dir.path(),
            &["sweep", "summarize", file, "--by", by, "--out", "s.csv"],
        )
    };
    let out = summarize("particles", "two.jsonl");
    bad_input(
        &out,
        &[
            "--by",
            "particles",
            "2 scenarios (b, field)",
            "add scenario to --by",
        ],
    );
    assert!(!dir.path().join("s.csv").exists());
    // With scenario in --by each group holds one scenario: (b, 100), (field, 50).
    ok(&summarize("scenario,particles", "two.jsonl"));
    let csv = std::fs::read_to_string(dir.path().join("s.csv")).expect("csv");
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3, "{csv}");
    assert_eq!(&rows[1][..4], ["b", "100", "1", "0"]);
    assert_eq!(&rows[2][..4], ["field", "50", "2", "0"]);
    std::fs::remove_file(dir.path().join("s.csv")).expect("rm");

    // Two algorithms and two scenarios, no --by at all: both named.
    let mixed = std::fs::read_to_string(dir.path().join("two.jsonl"))
        .expect("two")
        .replacen("\"algorithm\":\"nmopso\"", "\"algorithm\":\"pso\"", 1);
    std::fs::write(dir.path().join("mixed.jsonl"), mixed).expect("write");
    let out = nmopso(dir.path(), &["sweep", "summarize", "mixed.jsonl"]);
    bad_input(
        &out,
        &[
            "(none)",
            "2 algorithms (nmopso, pso) and 2 scenarios (b, field)",
            "add algorithm,scenario to --by",
        ],
    );
    ok(&summarize("algorithm,scenario", "mixed.jsonl"));
}

/// Run `args` in `dir` under a file-size limit of `kib` KiB (`ulimit -f`,
/// SIGXFSZ ignored so a write past it fails with EFBIG): a full disk
/// without root.
fn nmopso_with_file_limit(dir: &Path, kib: u64, args: &[&str]) -> Output {
    Command::new("bash")
        .current_dir(dir)
        .env_remove("NMOPSO_DATA_DIR")
        .arg("-c")
        .arg(format!("trap '' XFSZ; ulimit -f {kib}; exec \"$0\" \"$@\""))
        .arg(BIN)
        .args(args)
        .output()
        .expect("bash runs")
}

/// One `error:` line naming the results file's write failure, exit 1.
fn write_failure(out: &Output) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {err}");
    assert_eq!(err.lines().count(), 1, "stderr: {err}");
    assert!(
        err.starts_with("error: r.jsonl: cannot write"),
        "stderr: {err}"
    );
}

#[test]
fn a_sweep_onto_a_full_disk_leaves_no_results_file_or_only_whole_lines() {
    let dir = tempfile::tempdir().expect("tempdir");
    write(dir.path(), "s.json", &sweep_json());
    let args = ["sweep", "s.json", "--out", "r.jsonl", "--quiet"];
    // No room at all: no results file (it was a 0-byte file).
    let out = nmopso_with_file_limit(dir.path(), 0, &args);
    write_failure(&out);
    assert!(!dir.path().join("r.jsonl").exists());

    // Room for a few of the 12 lines (about 700 bytes each): the file
    // keeps whole lines only, the last write cut back off.
    let out = nmopso_with_file_limit(dir.path(), 2, &args);
    write_failure(&out);
    let partial = by_id(&dir.path().join("r.jsonl"));
    assert!(partial.len() < 12, "{} lines", partial.len());
    let before = std::fs::read(dir.path().join("r.jsonl")).expect("r");

    // An old file is kept whole when the next lines do not fit.
    let limit = (before.len() as u64).div_ceil(1024);
    let out = nmopso_with_file_limit(dir.path(), limit, &args);
    let after = std::fs::read(dir.path().join("r.jsonl")).expect("r");
    assert!(after.starts_with(&before));
    let kept = by_id(&dir.path().join("r.jsonl"));
    if kept.len() < 12 {
        write_failure(&out);
    }

    // With room, the resume completes what an uninterrupted sweep makes.
    ok(&nmopso(dir.path(), &args));
    ok(&nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "whole.jsonl", "--quiet"],
    ));
    assert_eq!(
        by_id(&dir.path().join("r.jsonl")),
        by_id(&dir.path().join("whole.jsonl"))
    );
}

/// A sweep of a scenario that plans F5 (the flight time) summarises F5 too,
/// after F4, from the lines' own values; a group of four-objective runs
/// beside it leaves those cells empty.
#[test]
fn summarize_carries_the_objectives_past_f4() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut field: Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/field.json"))
            .expect("field scenario"),
    )
    .expect("field JSON");
    field["objectives"] = json!(["F1", "F2", "F3", "F4", "F5"]);
    write(dir.path(), "field5.json", &field);
    let sweep = json!({
        "scenarios": ["field5.json"],
        "seeds": "1..3",
        "params": { "particles": [8], "iterations": [10] }
    });
    write(dir.path(), "s.json", &sweep);
    ok(&nmopso(
        dir.path(),
        &["sweep", "s.json", "--out", "r.jsonl", "--quiet"],
    ));
    hand_made(dir.path());
    let out = nmopso(
        dir.path(),
        &[
            "sweep",
            "summarize",
            "r.jsonl",
            "a.jsonl",
            "--by",
            "scenario",
            "--out",
            "s.csv",
        ],
    );
    ok(&out);
    // The F5 minima of the three runs, and their mean and sample deviation
    // worked out here.
    let f5: Vec<f64> = by_id(&dir.path().join("r.jsonl"))
        .values()
        .map(|line| line["f5_min"].as_f64().expect("f5_min in every line"))
        .collect();
    assert_eq!(f5.len(), 3);
    let mean = f5.iter().sum::<f64>() / 3.0;
    let std = (f5.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    let csv = std::fs::read_to_string(dir.path().join("s.csv")).expect("csv");
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3, "{csv}");
    let col = |name: &str| rows[0].iter().position(|c| *c == name).expect(name);
    assert_eq!(col("f5_min_mean"), col("f4_mean_median") + 1, "{csv}");
    assert_eq!(col("hypervolume_mean"), col("f5_mean_median") + 1, "{csv}");
    let five = rows[1..]
        .iter()
        .find(|r| r[col("scenario")] != "field")
        .expect("the F5 scenario's row");
    let four = rows[1..]
        .iter()
        .find(|r| r[col("scenario")] == "field")
        .expect("the hand-made row");
    let num = |r: &[&str], name: &str| r[col(name)].parse::<f64>().expect(name);
    assert!((num(five, "f5_min_mean") - mean).abs() <= 1e-12 * mean.abs().max(1.0));
    assert!((num(five, "f5_min_std") - std).abs() <= 1e-12 * std.max(1.0));
    assert!(mean > 0.0 && std > 0.0, "{f5:?}");
    assert_eq!(four[col("f5_min_mean")], "", "{csv}");
    assert_eq!(four[col("f5_mean_median")], "", "{csv}");
    assert!((num(four, "f1_min_mean") - 0.15).abs() < 1e-12, "{csv}");
}
