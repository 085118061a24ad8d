//! What the peer planners of `scripts/peers/` rely on, and what they left:
//! `nmopso evaluate --violation` (the constraint violation pymoo ranks
//! infeasible paths by) against values worked out here on the built-in
//! `field` (flat ground at 0, start (5, 5, 10), goal (95, 95, 10), band
//! 5..30 m checked along the segments, UAV 0.5 m, danger distance 5 m,
//! threats (30, 28, 8), (58, 42, 10), (36, 70, 9), (76, 74, 7), 10 nodes:
//! r_min = 90 sqrt 2 / 30); and the committed pymoo results
//! (`docs/results/pymoo/`), each front evaluated again through the crate
//! and its hypervolume recomputed with `nmopso::metrics::hypervolume`.

use nmopso::cartesian::CartesianEncoding;
use nmopso::metrics::{HV_REFERENCE, hypervolume};
use nmopso::optim::Evaluator;
use nmopso::problem::Scratch;
use nmopso::scenario::Source;
use serde_json::{Value, json};
use std::path::Path;
use std::process::Command;

fn evaluate(paths: &Value, flags: &[&str]) -> Vec<Value> {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("paths.json");
    std::fs::write(&file, paths.to_string()).expect("write");
    let o = Command::new(env!("CARGO_BIN_EXE_nmopso"))
        .args(["evaluate", "field"])
        .arg(&file)
        .args(flags)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out: Value = serde_json::from_slice(&o.stdout).expect("JSON");
    out.as_array().expect("a list").clone()
}

/// Horizontal distance from (cx, cy) to the segment a-b, written out
/// again here (projection clamped to the segment).
fn distance(cx: f64, cy: f64, a: [f64; 3], b: [f64; 3]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((cx - a[0]) * dx + (cy - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (cx - a[0] - t * dx).hypot(cy - a[1] - t * dy)
}

const START: [f64; 3] = [5.0, 5.0, 10.0];
const GOAL: [f64; 3] = [95.0, 95.0, 10.0];
const THREATS: [(f64, f64, f64); 4] = [
    (30.0, 28.0, 8.0),
    (58.0, 42.0, 10.0),
    (36.0, 70.0, 9.0),
    (76.0, 74.0, 7.0),
];

#[test]
fn violation_is_zero_exactly_for_feasible_paths_and_measures_the_rest() {
    // 1. The straight line at 10 m in 11 equal segments: it passes
    //    2 / sqrt 2 = 1.41 from the axes of threats 1 and 4 (inside
    //    S + R = 8.5 and 7.5): the violation is the sum over the
    //    segment-threat pairs of S + R - d where positive. Segments are
    //    11.57 long (> r_min 4.24), nodes at 10 m (in the band).
    let mut straight = vec![START];
    straight.extend((1..=10).map(|k| {
        let t = k as f64 / 11.0;
        [5.0 + 90.0 * t, 5.0 + 90.0 * t, 10.0]
    }));
    straight.push(GOAL);
    let mut expected = 0.0;
    for w in straight.windows(2) {
        for (x, y, r) in THREATS {
            expected += (0.5 + r - distance(x, y, w[0], w[1])).max(0.0);
        }
    }
    // Two pairs at least (the closest approaches), about 7 + 6 deep.
    assert!(expected > 12.0, "{expected}");
    // 2. Round the threats by the bottom and right edges at 17.5 m
    //    (tests/evaluate.rs shows it feasible): 0.
    let around = [[50.0, 5.0, 17.5], [95.0, 5.0, 17.5], [95.0, 50.0, 17.5]];
    // 3. Its middle node at 40 m, 10 above the band: the node is 10 out.
    //    The ground along the segments is walked only for a path feasible
    //    at its nodes (src/violation.rs), so that is all: 10.
    let high = [[50.0, 5.0, 17.5], [95.0, 5.0, 40.0], [95.0, 50.0, 17.5]];
    // 4. Its first node twice: one segment of length 0, r_min short.
    let twice = [
        [50.0, 5.0, 17.5],
        [50.0, 5.0, 17.5],
        [95.0, 5.0, 17.5],
        [95.0, 50.0, 17.5],
    ];
    let r_min = 90.0 * 2f64.sqrt() / 30.0;
    let paths = json!([
        {"waypoints": straight},
        {"waypoints": around},
        {"waypoints": high},
        {"waypoints": twice},
    ]);
    let out = evaluate(&paths, &["--violation"]);
    let v: Vec<f64> = out
        .iter()
        .map(|o| o["violation"].as_f64().expect("a number"))
        .collect();
    let feasible: Vec<bool> = out.iter().map(|o| o["feasible"] == true).collect();
    assert_eq!(feasible, [false, true, false, false]);
    assert!(
        (v[0] - expected).abs() < 1e-9,
        "{} against {expected}",
        v[0]
    );
    assert_eq!(v[1], 0.0);
    assert!((v[2] - 10.0).abs() < 1e-9, "{}", v[2]);
    assert!((v[3] - r_min).abs() < 1e-9, "{} against {r_min}", v[3]);
    // Without the flag the entries are as they were: no violation.
    let plain = evaluate(&paths, &[]);
    assert!(plain.iter().all(|o| o.get("violation").is_none()));
    for (a, b) in plain.iter().zip(&out) {
        assert_eq!(a["objectives"], b["objectives"]);
    }
}

#[test]
fn violation_agrees_with_the_verdict_on_random_cartesian_paths() {
    // The route round the threats by the bottom and right edges, 10 nodes
    // along it, each moved up to 6 m across and given a height in 2..33 m
    // (the band is 5..30), from a fixed LCG: feasible paths, and paths
    // infeasible by a node out of the band, a segment too short or a
    // threat come too close; each infeasible one must have a violation
    // above 0, each feasible one exactly 0.
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let paths: Vec<Value> = (0..400)
        .map(|_| {
            let nodes: Vec<f64> = (1..=10)
                .flat_map(|k| {
                    // 180 m of route: along y = 5 to x = 95, then up x = 95.
                    let s = 180.0 * k as f64 / 11.0;
                    let (x, y) = if s < 90.0 {
                        (5.0 + s, 5.0)
                    } else {
                        (95.0, s - 85.0)
                    };
                    let h = 2.0 + 31.0 * next();
                    [x + 12.0 * (next() - 0.5), y + 12.0 * (next() - 0.5), h]
                })
                .collect();
            json!({"cartesian": nodes})
        })
        .collect();
    let out = evaluate(&Value::Array(paths), &["--violation"]);
    let feasible = out.iter().filter(|o| o["feasible"] == true).count();
    assert!(feasible > 0 && feasible < out.len(), "{feasible} feasible");
    for o in &out {
        let v = o["violation"].as_f64().expect("a number");
        if o["feasible"] == true {
            assert_eq!(v, 0.0, "{o}");
        } else {
            assert!(v > 0.0, "{o}");
        }
    }
}

/// Scenarios and seeds the committed pymoo runs cover at least; every
/// run file present is checked.
const SCENARIOS: [&str; 4] = ["christmas-1", "christmas-2", "christmas-3", "christmas-4"];
const SEEDS: std::ops::RangeInclusive<u64> = 1..=7;

/// The seeds of `scenario`'s run files in `dir`, each of [`SEEDS`] included.
fn seeds_on_file(dir: &Path, scenario: &str) -> Vec<u64> {
    let prefix = format!("{scenario}.seed");
    let mut seeds: Vec<u64> = std::fs::read_dir(dir)
        .expect("docs/results/pymoo")
        .filter_map(|e| {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            name.strip_prefix(&prefix)?
                .strip_suffix(".json")?
                .parse()
                .ok()
        })
        .collect();
    seeds.sort_unstable();
    for k in SEEDS {
        assert!(seeds.contains(&k), "no run of {scenario} seed {k}");
    }
    seeds
}

#[test]
fn committed_pymoo_fronts_score_as_recorded_under_our_objectives_and_hypervolume() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/results/pymoo");
    for scenario in SCENARIOS {
        let source = Source::load(scenario).expect("built in");
        let problem = source.problem(None, None).expect("loads");
        let n = problem.nodes;
        let encoding = CartesianEncoding::new(problem.start, problem.goal, n, problem.bounds);
        let eval = Evaluator {
            problem: &problem,
            encoding: &encoding,
        };
        let mut scratch = Scratch::new(n);
        for seed in seeds_on_file(&dir, scenario) {
            let file = dir.join(format!("{scenario}.seed{seed}.json"));
            let run: Value = serde_json::from_slice(&std::fs::read(&file).unwrap_or_else(|e| {
                panic!("{}: {e}", file.display());
            }))
            .expect("JSON");
            let at = file.display();
            assert_eq!(run["scenario"], scenario, "{at}");
            assert_eq!(run["seed"], seed, "{at}");
            // The budget: NMOPSO's 66,783 calls at the paper budget, in
            // whole generations of the population.
            let pop = run["population"].as_u64().unwrap();
            let calls = run["evaluations"].as_u64().unwrap();
            assert!(
                (66_783..66_783 + pop).contains(&calls) && calls.is_multiple_of(pop),
                "{at}: {calls}"
            );
            let front = run["front"].as_array().expect("a front");
            assert!(!front.is_empty(), "{at}");
            let mut points = Vec::new();
            for (i, member) in front.iter().enumerate() {
                let x: Vec<f64> = member["cartesian"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                assert_eq!(x.len(), 3 * n);
                let cost = eval.cost(&x, &mut scratch);
                let recorded: Vec<f64> = member["objectives"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                for (c, r) in cost.iter().zip(&recorded) {
                    assert!(
                        c.is_finite() && (c - r).abs() <= 1e-12,
                        "{at}: member {i}: {cost:?} against {recorded:?}"
                    );
                }
                points.push(cost.to_vec());
            }
            // A front: no member dominates another.
            for a in &points {
                for b in &points {
                    let dominates =
                        a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y);
                    assert!(!dominates, "{at}: {a:?} dominates {b:?}");
                }
            }
            let ours = hypervolume(&points, &HV_REFERENCE[..4]);
            let recorded = run["hypervolume"].as_f64().unwrap();
            assert!(
                (ours - recorded).abs() <= 1e-12,
                "{at}: our hypervolume {ours}, pymoo's {recorded}"
            );
        }
    }
}
