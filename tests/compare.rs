//! `nmopso compare` end to end through the binary: every front it writes
//! passes the feasibility checks of a planned path (re-derived from the
//! file, not taken from the optimiser), the report files exist with one row
//! per (scenario, algorithm), a run that finds nothing feasible writes an
//! empty front and the tables say so, fronts do not depend on the thread
//! count, and bad input fails with exit code 2 and one line.

use nmopso::front::FrontFile;
use nmopso::optim::baseline::initial_population;
use nmopso::optim::{Algorithm, Evaluator};
use nmopso::params::Params;
use nmopso::pareto::dominates;
use nmopso::problem::{Problem, distance_to_segment};
use nmopso::scenario::Source;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");
/// The crate's own DEMs.
const DATA_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data");

fn sandbox(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("nmopso-compare-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn compare(args: &[&str], out: &Path, threads: &str) -> Output {
    Command::new(BIN)
        .arg("compare")
        .args(args)
        .arg("--out")
        .arg(out)
        .args(["--data-dir", DATA_DIR, "--quiet"])
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .expect("binary runs")
}

fn problem(name: &str) -> Problem {
    Source::load(name)
        .and_then(|s| s.problem(Some(Path::new(DATA_DIR)), None))
        .expect("scenario loads")
}

fn read_front(path: &Path) -> FrontFile {
    serde_json::from_slice(&std::fs::read(path).expect("front file")).expect("front file parses")
}

/// The checks every planned path must pass, from the file's own waypoints:
/// finite objectives that equal F1..F4 recomputed from the waypoints, start
/// and goal in place, nodes in the map and the altitude band, no segment
/// shorter than r_min, no segment through a threat's collision zone, and no
/// member dominating another.
fn assert_feasible(front: &FrontFile, p: &Problem) {
    assert_eq!(front.format, "nmopso-front/1");
    assert!(front.params.r_min > 0.0 && (front.params.r_min - p.r_min).abs() < 1e-12);
    let lenient = Problem {
        r_min: p.r_min - 1e-9,
        ..p.clone()
    };
    for s in &front.solutions {
        assert!(
            s.objectives.iter().all(|v| v.is_finite()),
            "{}: {:?}",
            front.algorithm,
            s.objectives
        );
        assert_eq!(s.waypoints.len(), p.nodes + 2);
        assert_eq!(s.agl.len(), p.nodes + 2);
        assert_eq!(s.waypoints[0], p.absolute(p.start));
        assert_eq!(s.waypoints[p.nodes + 1], p.absolute(p.goal));
        let nodes: Vec<[f64; 3]> = (1..=p.nodes)
            .map(|j| [s.waypoints[j][0], s.waypoints[j][1], s.agl[j]])
            .collect();
        for n in &nodes {
            assert!(n[0] >= p.bounds.x[0] && n[0] <= p.bounds.x[1]);
            assert!(n[1] >= p.bounds.y[0] && n[1] <= p.bounds.y[1]);
            assert!(n[2] >= p.bounds.h[0] && n[2] <= p.bounds.h[1]);
        }
        for w in s.waypoints.windows(2) {
            let d = ((w[1][0] - w[0][0]).powi(2)
                + (w[1][1] - w[0][1]).powi(2)
                + (w[1][2] - w[0][2]).powi(2))
            .sqrt();
            assert!(d >= p.r_min - 1e-9, "segment {d} < r_min {}", p.r_min);
            for t in &p.threats {
                assert!(distance_to_segment(t.x, t.y, w[0], w[1]) > p.uav_size + t.radius);
            }
        }
        // JSON keeps the numbers to about 1e-16 (serde_json's default parser
        // may miss the last bit), so allow for that, also in a segment of
        // exactly r_min (a clamped navigation step).
        let mut abs = Vec::new();
        let again = lenient.evaluate(&nodes, &mut abs);
        for (a, b) in again.iter().zip(&s.objectives) {
            assert!(
                (a - b).abs() < 1e-12,
                "{}: {again:?} vs {:?}",
                front.algorithm,
                s.objectives
            );
        }
        for o in &front.solutions {
            assert!(!dominates(&o.objectives, &s.objectives));
        }
    }
}

/// Cost-function calls of the initial population of baseline `name` in a
/// run of [`SMALL`] on `p` (12 paths, 6 food sources for ABC), drawn again
/// until one is feasible.
fn initial_evaluations(p: &Problem, name: &str, seed: u64) -> u64 {
    let algorithm = Algorithm::from_name(name).expect("an algorithm");
    let params = Params {
        particles: 12,
        ..Params::default()
    };
    let encoding = algorithm.encoding(p, &params);
    let eval = Evaluator {
        problem: p,
        encoding: encoding.as_ref(),
    };
    let n = if name == "abc" { 6 } else { 12 };
    let mut spent = 0;
    initial_population(&eval, n, params.init_attempts, seed, &mut spent).expect("feasible");
    spent
}

const SMALL: [&str; 4] = ["--particles", "12", "--iterations", "15"];

#[test]
fn every_front_is_feasible_and_the_reports_cover_every_algorithm() {
    let out = sandbox("all");
    let mut args = vec![
        "field",
        "christmas-3",
        "--algorithms",
        "all",
        "--seeds",
        "1..2",
    ];
    args.extend(SMALL);
    let o = compare(&args, &out, "2");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names = [
        "nmopso",
        "nmopso-paper",
        "nmopso-no-mutation",
        "mopso-nav",
        "mopso",
        "nsga2",
        "pesa2",
        "pso",
        "qpso",
        "theta-pso",
        "abc",
        "de",
        "ga",
        "lattice",
    ];
    for scenario in ["field", "christmas-3"] {
        let p = problem(scenario);
        for name in names {
            for seed in 1..=2 {
                let path = out
                    .join(scenario)
                    .join(format!("{name}.seed{seed}.front.json"));
                let front = read_front(&path);
                if !front.solutions.is_empty() {
                    // What `export` and `render` accept, georeferenced like `plan`'s.
                    FrontFile::read(&path).expect("readable by export and render");
                    let n = p.nodes + 2;
                    assert!(
                        front
                            .solutions
                            .iter()
                            .all(|s| s.geo.as_ref().map(Vec::len) == Some(n))
                    );
                }
                assert_eq!(front.algorithm, name);
                assert_eq!(front.seed, seed);
                assert_feasible(&front, &p);
                let nav = [
                    "nmopso",
                    "nmopso-paper",
                    "nmopso-no-mutation",
                    "mopso-nav",
                    "lattice",
                ]
                .contains(&name);
                assert_eq!(front.params.encoding, if nav { "nav" } else { "cartesian" });
                for s in &front.solutions {
                    assert_eq!(s.nav.is_some(), nav);
                }
                // Equal budgets: NMOPSO's expected 12 (1 + 15 + sum over t of
                // (1 - t/14)^2 = 1015/196) = 254.1, so 254; NMOPSO itself makes
                // its swarm and 15 iterations plus a random number of
                // mutations. The others stop at the first iteration past the
                // budget, or at their planned iterations (MOPSO's include an
                // expected number of mutations).
                // An initial population redrawn past the budget (christmas-3
                // seed 1: 29 draws of 12 Cartesian paths before one is
                // feasible) leaves no iteration to run.
                let e = front.evaluations;
                if name == "lattice" {
                    // One search, priced at its segment checks over the
                    // path's segments plus the fits it evaluates: under
                    // 3 % of the paper budget (66,700); one shortest path.
                    assert!((1..2_000).contains(&e), "{name} {e}");
                    assert_eq!(front.solutions.len(), 1);
                } else if name.starts_with("nmopso") && name != "nmopso-no-mutation" {
                    // nmopso runs the corridor search when its first draw
                    // holds nothing feasible, and counts its cost: the
                    // lattice front's evaluations, the same search.
                    let corridor = if name == "nmopso" {
                        let lattice = out
                            .join(scenario)
                            .join(format!("lattice.seed{seed}.front.json"));
                        read_front(&lattice).evaluations
                    } else {
                        0
                    };
                    let swarm = 12 + 12 * 15..=12 + 2 * 12 * 15;
                    let seeded = e.checked_sub(corridor);
                    assert!(
                        swarm.contains(&e) || seeded.is_some_and(|s| swarm.contains(&s)),
                        "{name} {e} {corridor}"
                    );
                } else {
                    let init = initial_evaluations(&p, name, seed);
                    let budget = 254.max(init);
                    assert!((230..=budget + 2 * 12).contains(&e), "{name} {e} {init}");
                }
                if !nav && !["mopso", "nsga2", "pesa2"].contains(&name) {
                    assert!(front.solutions.len() <= 1);
                }
            }
        }
    }
    let csv = std::fs::read_to_string(out.join("compare.csv")).expect("csv");
    assert_eq!(csv.lines().count(), 1 + 2 * names.len());
    let md = std::fs::read_to_string(out.join("compare.md")).expect("md");
    for label in [
        "NMOPSO",
        "MOPSO (nav)",
        "NSGA-II",
        "PESA-II",
        "θ-PSO",
        "ABC",
        "DE",
        "GA",
        "p vs NMOPSO",
    ] {
        assert!(md.contains(label), "{label}");
    }
    let runs = std::fs::read_to_string(out.join("runs.csv")).expect("runs");
    assert_eq!(runs.lines().count(), 1 + 2 * names.len() * 2);
    for scenario in ["field", "christmas-3"] {
        let svg =
            std::fs::read_to_string(out.join(format!("convergence-{scenario}.svg"))).expect("svg");
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<polyline").count(), names.len());
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn fronts_are_the_same_on_one_and_two_threads() {
    let (a, b) = (sandbox("t1"), sandbox("t2"));
    let mut args = vec![
        "christmas-1",
        "--algorithms",
        "nmopso,mopso,nsga2,pesa2,abc,de",
        "--seeds",
        "3",
    ];
    args.extend(SMALL);
    assert!(compare(&args, &a, "1").status.success());
    assert!(compare(&args, &b, "2").status.success());
    for name in ["nmopso", "mopso", "nsga2", "pesa2", "abc", "de"] {
        let file = format!("christmas-1/{name}.seed3.front.json");
        let (x, y) = (read_front(&a.join(&file)), read_front(&b.join(&file)));
        assert_eq!(x.solutions, y.solutions, "{name}");
        assert_eq!(x.evaluations, y.evaluations);
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn a_run_with_nothing_feasible_writes_an_empty_front_and_the_tables_say_so() {
    // Two random Cartesian paths, drawn once, across christmas-4's eight
    // threats: essentially never feasible.
    let out = sandbox("empty");
    let args = [
        "christmas-4",
        "--algorithms",
        "pso,de",
        "--seeds",
        "1",
        "--particles",
        "2",
        "--iterations",
        "3",
        "--init-attempts",
        "1",
    ];
    let o = compare(&args, &out, "2");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let front = read_front(&out.join("christmas-4/pso.seed1.front.json"));
    assert!(front.solutions.is_empty());
    assert_eq!(front.metrics.size, 0);
    let text =
        std::fs::read_to_string(out.join("christmas-4/pso.seed1.front.json")).expect("front");
    assert!(text.contains("\"solutions\": []"));
    let md = std::fs::read_to_string(out.join("compare.md")).expect("md");
    // Population 2 (`--particles 2`), no feasible run of 1.
    assert!(md.contains("| PSO | cartesian | 2 | 0/1 |"), "{md}");
    assert!(md.contains("no feasible path"));
    let _ = std::fs::remove_dir_all(&out);
}

fn assert_bad_input(o: &Output, words: &[&str], out: &Path) {
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: "), "{err}");
    for w in words {
        assert!(err.contains(w), "`{w}` not in {err}");
    }
    assert!(!out.exists(), "no output directory after bad input");
}

#[test]
fn bad_input_names_what_is_valid_and_exits_2() {
    let base = sandbox("bad");
    let out = base.join("out");
    let o = compare(&["field", "--algorithms", "nmopso,simplex"], &out, "1");
    assert_bad_input(
        &o,
        &[
            "--algorithms",
            "`simplex`",
            "valid: all, nmopso",
            "theta-pso",
            "ga",
        ],
        &out,
    );
    let o = compare(&["field", "--seeds", "30..1"], &out, "1");
    assert_bad_input(&o, &["--seeds", "30..1", "empty seed range"], &out);
    let o = compare(&["field", "--seeds", "one"], &out, "1");
    assert_bad_input(&o, &["--seeds", "one"], &out);
    let o = compare(&["christmas-9"], &out, "1");
    assert_bad_input(
        &o,
        &["christmas-9", "not a built-in scenario", "christmas-1"],
        &out,
    );
    let _ = std::fs::remove_dir_all(&base);
}
