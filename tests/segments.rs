//! The terrain check along segments: a hand-worked DEM where one tall cell
//! on a segment's line makes a path infeasible with `"segments"` and not
//! with `"nodes"`; every front path of a segments-mode plan over Christmas
//! Island kept in the band by an independent sampler; the front file's mode
//! and clearances; and `export` refusing a path that flies too low unless
//! `--force`.
//!
//! The Christmas Island cases read the crate's `data/`.

use nmopso::front::FrontFile;
use nmopso::optim::{Algorithm, Evaluator, run_algorithm};
use nmopso::params::Params;
use nmopso::path::{Bounds, NavEncoding};
use nmopso::problem::{Frame, Problem, Spec, Terrain, TerrainCheck};
use nmopso::run::Budget;
use nmopso::scenario::Source;
use nmopso::terrain::Dem;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

// ------------------------------------------------------------ hand-worked

/// A 20 x 10 raster of flat ground at 0 m but for `tall` (1-based column,
/// row) at 40 m; the band is 30..120 m above ground.
fn flat_with_tall_cell(
    tall: (usize, usize),
    check: TerrainCheck,
    start: [f64; 2],
    goal: [f64; 2],
) -> Problem {
    let (columns, rows) = (20, 10);
    let mut heights = vec![0.0f32; columns * rows];
    heights[(tall.1 - 1) * columns + tall.0 - 1] = 40.0;
    let dem = Dem::from_heights(columns, rows, heights, [5.0, 5.0], [0.0, 0.0]);
    let bounds = Bounds {
        x: [1.0, columns as f64],
        y: [1.0, rows as f64],
        h: [30.0, 120.0],
    };
    Problem::new(Spec {
        name: "tall-cell".into(),
        frame: Frame::Grid,
        terrain: Terrain::Dem(dem),
        threats: vec![],
        start: [start[0], start[1], 50.0],
        goal: [goal[0], goal[1], 50.0],
        bounds,
        nodes: 1,
        uav_size: 1.0,
        danger_distance: 10.0,
    })
    .with_terrain_check(check)
}

fn evaluate(p: &Problem, node: [f64; 3]) -> nmopso::types::Objectives {
    let mut abs = Vec::new();
    p.evaluate(&[node], &mut abs)
}

#[test]
fn a_tall_cell_on_the_line_is_infeasible_along_segments_only() {
    // Start (2, 5), node (10, 5), goal (18, 5), all 50 m above flat ground
    // at 0: the path flies level at 50 m. The cell at column 6, row 5
    // (x 5.5..6.5) is 40 m high, so over it the path is 10 m above ground,
    // below the band's 30 m; every node is at 50 m, inside the band.
    let node = [10.0, 5.0, 50.0];
    let nodes = flat_with_tall_cell((6, 5), TerrainCheck::Nodes, [2.0, 5.0], [18.0, 5.0]);
    let segments = flat_with_tall_cell((6, 5), TerrainCheck::Segments, [2.0, 5.0], [18.0, 5.0]);
    let (f_nodes, f_segments) = (evaluate(&nodes, node), evaluate(&segments, node));
    assert!(f_nodes.iter().all(|f| f.is_finite()), "{f_nodes:?}");
    // Only F3 marks it, as a node outside the band would.
    assert_eq!(f_segments[2], f64::INFINITY, "{f_segments:?}");
    for k in [0, 1, 3] {
        assert_eq!(f_segments[k], f_nodes[k]);
    }
    // F3 with nodes: one node at 50 m, band mean 75, half-width 45.
    assert!((f_nodes[2] - 25.0 / 45.0).abs() < 1e-12);

    // The lowest point is where the path enters the tall cell, x = 5.5
    // (t = 3.5 / 8 along the first segment), 10 m above it; the highest
    // is 50 m anywhere else.
    let waypoints = [[2.0, 5.0, 50.0], [10.0, 5.0, 50.0], [18.0, 5.0, 50.0]];
    let c = segments
        .terrain
        .path_clearance(&waypoints)
        .expect("two segments");
    assert_eq!(c.low.clearance, 10.0);
    assert_eq!(c.low.segment, 0);
    assert_eq!(c.low.point, [5.5, 5.0, 50.0]);
    assert_eq!(c.high.clearance, 50.0);

    // The same cell two rows off the line: feasible in both modes.
    let off = flat_with_tall_cell((6, 7), TerrainCheck::Segments, [2.0, 5.0], [18.0, 5.0]);
    assert!(evaluate(&off, node).iter().all(|f| f.is_finite()));
}

#[test]
fn a_segment_descending_over_a_tall_cell_leaves_the_band_where_it_leaves_the_cell() {
    // Start (2, 5) at 78 m, node (10, 5) and goal (18, 5) at 62 m over
    // flat ground: the first segment descends 2 m per cell, z = 71 - 2 (x
    // - 5.5). Over the 40 m cell at column 6 (x 5.5..6.5) it is 31 m up
    // where it enters (in the band) and 29 m where it leaves (1 m below
    // it); the next cell is flat ground, 69 m below. Only the cell's far
    // edge is out of the band.
    let node = [10.0, 5.0, 62.0];
    let mut p = flat_with_tall_cell((6, 5), TerrainCheck::Segments, [2.0, 5.0], [18.0, 5.0]);
    p.start[2] = 78.0;
    p.goal[2] = 62.0;
    let f = evaluate(&p, node);
    assert_eq!(f[2], f64::INFINITY, "29 m over the cell's far edge: {f:?}");
    let Terrain::Dem(dem) = &p.terrain else {
        panic!("a grid problem")
    };
    let waypoints = [[2.0, 5.0, 78.0], [10.0, 5.0, 62.0], [18.0, 5.0, 62.0]];
    let (lo, _) = exact_clearance(dem, &waypoints);
    assert!((lo - 29.0).abs() < 1e-12, "{lo}");
    let c = p.terrain.path_clearance(&waypoints).expect("two segments");
    assert!((c.low.clearance - 29.0).abs() < 1e-12, "{:?}", c.low);
    assert_eq!(c.low.segment, 0);
    // 2 m higher all along: 31 m at the far edge, feasible.
    let mut q = p.clone();
    q.start[2] = 80.0;
    q.goal[2] = 64.0;
    let f = evaluate(&q, [10.0, 5.0, 64.0]);
    assert!(f.iter().all(|v| v.is_finite()), "{f:?}");
}

#[test]
fn a_tall_cell_on_the_last_leg_into_the_goal_is_infeasible_too() {
    // The same level path at 50 m from (2, 5) by (10, 5) to (18, 5), the
    // 40 m cell now at column 14, row 5 (x 13.5..14.5), on the leg into
    // the goal: 10 m above it there, below the band's 30; the last node and
    // the goal are at 50 m.
    let node = [10.0, 5.0, 50.0];
    let nodes = flat_with_tall_cell((14, 5), TerrainCheck::Nodes, [2.0, 5.0], [18.0, 5.0]);
    let segments = flat_with_tall_cell((14, 5), TerrainCheck::Segments, [2.0, 5.0], [18.0, 5.0]);
    assert!(evaluate(&nodes, node).iter().all(|f| f.is_finite()));
    let f = evaluate(&segments, node);
    assert_eq!(f[2], f64::INFINITY, "the last leg is not checked: {f:?}");
    // The walk here agrees: 10 m at the lowest, on the second segment only.
    let Terrain::Dem(dem) = &segments.terrain else {
        panic!("a grid problem")
    };
    let waypoints = [[2.0, 5.0, 50.0], [10.0, 5.0, 50.0], [18.0, 5.0, 50.0]];
    assert_eq!(exact_clearance(dem, &waypoints[..2]), (50.0, 50.0));
    assert_eq!(exact_clearance(dem, &waypoints[1..]), (10.0, 50.0));
    let c = segments
        .terrain
        .path_clearance(&waypoints)
        .expect("two segments");
    assert_eq!((c.low.clearance, c.low.segment), (10.0, 1));
    assert_eq!(c.low.point, [13.5, 5.0, 50.0]);
}

#[test]
fn a_segment_through_a_cell_corner_meets_that_cell() {
    // Cells are closed squares: the diagonal through (5.5, 5.5), the top
    // left corner of the tall cell (6, 5) (x 5.5..6.5, y 4.5..5.5), touches
    // it and is checked against it; a line 0.01 higher misses it.
    for (lift, feasible) in [(0.0, false), (0.01, true)] {
        let p = flat_with_tall_cell(
            (6, 5),
            TerrainCheck::Segments,
            [2.0, 2.0 + lift],
            [9.0, 9.0 + lift],
        );
        let f = evaluate(&p, [5.5, 5.5 + lift, 50.0]);
        assert_eq!(
            f.iter().all(|v| v.is_finite()),
            feasible,
            "lift {lift}: {f:?}"
        );
        let nodes = p.clone().with_terrain_check(TerrainCheck::Nodes);
        assert!(
            evaluate(&nodes, [5.5, 5.5 + lift, 50.0])
                .iter()
                .all(|v| v.is_finite())
        );
    }
}

// ----------------------------------------------- the independent sampler

/// Ground under grid point (x, y) read from the raster through the public
/// API: the cell at (round(x), round(y)), rounding half away from zero and
/// clamping into the raster, as SPEC section 1 defines the grid frame.
fn cell_ground(dem: &Dem, x: f64, y: f64) -> f64 {
    let index = |v: f64, n: usize| (v.round().clamp(1.0, n as f64) as usize) - 1;
    f64::from(
        dem.sample(index(x, dem.columns()), index(y, dem.rows()))
            .expect("inside"),
    )
}

/// Lowest and highest height above ground of a polyline `[x, y, z_abs]`,
/// sampled 16 times per cell crossed along each segment, the altitude
/// linear along it.
fn sampled_clearance(dem: &Dem, waypoints: &[[f64; 3]]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for w in waypoints.windows(2) {
        let (a, b) = (w[0], w[1]);
        let n = (16.0 * ((b[0] - a[0]).abs() + (b[1] - a[1]).abs())).ceil() as usize + 1;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let p: Vec<f64> = (0..3).map(|i| (1.0 - t) * a[i] + t * b[i]).collect();
            let h = p[2] - cell_ground(dem, p[0], p[1]);
            lo = lo.min(h);
            hi = hi.max(h);
        }
    }
    (lo, hi)
}

/// The cells (0-based column, row) whose closed squares hold grid point
/// `(x, y)`: cell `(c, r)` (1-based) covers `x` in `[c - 0.5, c + 0.5]`,
/// `y` in `[r - 0.5, r + 0.5]`, the edge cells reaching out to infinity;
/// a point on a boundary is in the cells on both sides (SPEC section 1,
/// `round` half away from zero, and the closed squares of the segment
/// check).
fn cells_at(dem: &Dem, x: f64, y: f64) -> Vec<(usize, usize)> {
    let axis = |v: f64, n: usize| -> Vec<usize> {
        let clamp = |k: f64| (k.clamp(1.0, n as f64) as usize) - 1;
        if (v - 0.5).fract() == 0.0 {
            // On the boundary between cells v - 0.5 and v + 0.5.
            vec![clamp(v - 0.5), clamp(v + 0.5)]
        } else {
            vec![clamp(v.round())]
        }
    };
    let mut out = Vec::new();
    for c in axis(x, dem.columns()) {
        for r in axis(y, dem.rows()) {
            if !out.contains(&(c, r)) {
                out.push((c, r));
            }
        }
    }
    out
}

/// Lowest and highest height above ground of a polyline `[x, y, z_abs]`
/// over every cell each segment crosses or touches, exactly: the segment
/// is cut where it crosses a cell boundary (`x` or `y` half an integer);
/// over each piece it is above one cell (two along a boundary), its
/// altitude linear, so its extremes there are at the piece's ends; a cell
/// met at one point only (a corner) is checked at that point. Written here
/// from the raster's cells, not the planner's walk.
fn exact_clearance(dem: &Dem, waypoints: &[[f64; 3]]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for w in waypoints.windows(2) {
        let (a, b) = (w[0], w[1]);
        let at = |t: f64| -> [f64; 3] {
            if t == 1.0 {
                return b;
            }
            [0, 1, 2].map(|i| a[i] + t * (b[i] - a[i]))
        };
        // Parameters where the segment crosses x = k + 0.5 or y = k + 0.5.
        let mut cuts = vec![0.0, 1.0];
        for i in 0..2 {
            let (p, q) = (a[i].min(b[i]), a[i].max(b[i]));
            if q > p {
                let mut k = (p - 0.5).floor() + 1.0;
                while k + 0.5 < q {
                    cuts.push((k + 0.5 - a[i]) / (b[i] - a[i]));
                    k += 1.0;
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        let mut take = |p: [f64; 3], cells: &[(usize, usize)]| {
            for &(c, r) in cells {
                let h = p[2] - f64::from(dem.sample(c, r).expect("inside"));
                lo = lo.min(h);
                hi = hi.max(h);
            }
        };
        for t in &cuts {
            let p = at(*t);
            take(p, &cells_at(dem, p[0], p[1]));
        }
        for pair in cuts.windows(2) {
            let (t0, t1) = (pair[0], pair[1]);
            if t1 > t0 {
                let m = at(0.5 * (t0 + t1));
                let cells = cells_at(dem, m[0], m[1]);
                take(at(t0), &cells);
                take(at(t1), &cells);
            }
        }
    }
    (lo, hi)
}

/// christmas-3 with the band 30..120 m above ground and start and goal at
/// 60 m, checked as `check` says.
fn low_christmas_3(check: TerrainCheck) -> Problem {
    let mut scenario = nmopso::scenario::builtin("christmas-3").expect("built-in");
    scenario.name = "christmas-3-low".into();
    scenario.altitude.min = 30.0;
    scenario.altitude.max = 120.0;
    scenario.start = scenario.start.with_agl(60.0);
    scenario.goal = scenario.goal.with_agl(60.0);
    scenario.terrain_check = check;
    let source = Source {
        scenario,
        origin: "test christmas-3-low".into(),
        dir: None,
    };
    source
        .problem(Some(&data_dir()), None)
        .expect("christmas-3 loads")
}

fn paper_front(problem: &Problem, seed: u64) -> FrontFile {
    let params = Params::default();
    let encoding = NavEncoding::for_problem(problem, &params);
    let eval = Evaluator {
        problem,
        encoding: &encoding,
    };
    let done = run_algorithm(
        Algorithm::NmopsoPaper,
        eval,
        &params,
        seed,
        Budget::Evaluations,
        |_, _| {},
    )
    .expect("feasible");
    FrontFile::new(problem, &encoding, seed, Budget::Evaluations, &done)
}

#[test]
fn every_segments_front_path_over_christmas_3_stays_in_the_band() {
    let dem = Dem::read(&data_dir().join("ChrismasTerrain2.tif")).expect("DEM");
    let mut leaving = Vec::new();
    for check in [TerrainCheck::Segments, TerrainCheck::Nodes] {
        let problem = low_christmas_3(check);
        let front = paper_front(&problem, 1);
        assert_eq!(front.problem.terrain_check, check);
        let mut out = 0;
        let mut lowest = f64::INFINITY;
        for (i, s) in front.solutions.iter().enumerate() {
            let (lo, hi) = exact_clearance(&dem, &s.waypoints);
            lowest = lowest.min(lo);
            let (min, _, max, _) = s.clearance().expect("recorded");
            // The walk here and the planner's are both exact: the same
            // extremes, up to the rounding of the crossing points.
            assert!(
                (lo - min).abs() < 1e-6 && (hi - max).abs() < 1e-6,
                "{i}: {lo} {hi} vs {min} {max}"
            );
            // A sampler 16 times per cell crossed sees a subset of the
            // points the exact walk does: never lower or higher.
            let (slo, shi) = sampled_clearance(&dem, &s.waypoints);
            assert!(
                slo >= lo - 1e-9 && shi <= hi + 1e-9,
                "{i}: sampled {slo} {shi} vs exact {lo} {hi}"
            );
            // And so never lower or higher than what the planner's walk
            // recorded.
            assert!(
                slo >= min - 1e-9 && shi <= max + 1e-9,
                "{i}: sampled {slo} {shi} vs recorded {min} {max}"
            );
            if lo < 30.0 - 1e-9 || hi > 120.0 + 1e-9 {
                out += 1;
            }
        }
        eprintln!(
            "{check:?}: {out} of {} front paths leave 30..120 m along their segments, lowest point {lowest:.1} m",
            front.solutions.len()
        );
        leaving.push(out);
    }
    assert_eq!(leaving[0], 0, "a segments-mode path leaves the band");
    // The same sampler on the paper's model: most paths leave the band
    // between their nodes, so it would notice if the check let one through.
    assert!(leaving[1] > 10, "{leaving:?}");
}

// ------------------------------------------------- front files and export

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env("NMOPSO_DATA_DIR", data_dir())
        .output()
        .expect("run nmopso")
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "nmopso failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).to_string()
}

/// Exit 2 and one `error:` line naming every needle.
fn refused(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    assert!(err.starts_with("error: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).expect("read")).expect("JSON")
}

fn plan(dir: &Path, scenario: &str, out: &str, quick: bool) {
    let mut args = vec!["plan", scenario, "--quiet", "--out", out];
    if quick {
        args.extend(["--particles", "30", "--iterations", "15"]);
    }
    ok(&run(dir, &args));
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

#[test]
fn front_files_record_the_check_and_the_clearances_and_readers_check_them() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plan(dir, "field", "f.json", true);
    plan(dir, "christmas-1", "c1.json", true);
    let field = read_json(&dir.join("f.json"));
    let c1 = read_json(&dir.join("c1.json"));
    assert_eq!(field["problem"]["terrain_check"], "segments");
    assert_eq!(c1["problem"]["terrain_check"], "nodes");
    // Flat ground: the height above ground is linear along a segment, so
    // its extremes are the waypoints' own.
    for s in field["solutions"].as_array().unwrap() {
        let agl: Vec<f64> = s["agl"].as_array().unwrap().iter().map(f).collect();
        let lo = agl.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = agl.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(f(&s["min_clearance"]), lo);
        assert_eq!(f(&s["max_agl"]), hi);
        let k = s["lowest"]["segment"].as_u64().unwrap() as usize;
        let low_z = f(&s["lowest"]["point"][2]);
        assert!(low_z == f(&s["waypoints"][k][2]) || low_z == f(&s["waypoints"][k + 1][2]));
    }
    // Over the DEM the lowest point is on its segment and no higher than
    // any waypoint.
    let dem = Dem::read(&data_dir().join("ChrismasTerrain.tif")).expect("DEM");
    for s in c1["solutions"].as_array().unwrap() {
        let w: Vec<[f64; 3]> = s["waypoints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| [f(&p[0]), f(&p[1]), f(&p[2])])
            .collect();
        let (lo, hi) = sampled_clearance(&dem, &w);
        assert!(lo >= f(&s["min_clearance"]) - 1e-9 && hi <= f(&s["max_agl"]) + 1e-9);
        let (lo, hi) = exact_clearance(&dem, &w);
        assert!(
            (lo - f(&s["min_clearance"])).abs() < 1e-6 && (hi - f(&s["max_agl"])).abs() < 1e-6,
            "exact {lo} {hi} vs recorded {} {}",
            s["min_clearance"],
            s["max_agl"]
        );
    }

    // Readers: a file without the four fields (an older one) reads; one
    // field missing, a clearance above a waypoint's own height, or a
    // segments front out of its band does not.
    let tamper = |name: &str, edit: &dyn Fn(&mut Value)| {
        let mut v = field.clone();
        edit(&mut v);
        std::fs::write(dir.join(name), v.to_string()).unwrap();
    };
    let drop_fields = |v: &mut Value, names: &[&str]| {
        for s in v["solutions"].as_array_mut().unwrap() {
            for n in names {
                s.as_object_mut().unwrap().remove(*n);
            }
        }
    };
    tamper("old.json", &|v| {
        drop_fields(v, &["min_clearance", "lowest", "max_agl", "highest"]);
        v["problem"]
            .as_object_mut()
            .unwrap()
            .remove("terrain_check");
    });
    tamper("half.json", &|v| drop_fields(v, &["highest"]));
    tamper("above.json", &|v| {
        v["solutions"][0]["min_clearance"] = Value::from(29.5);
        v["solutions"][0]["max_agl"] = Value::from(29.9);
    });
    tamper("outside.json", &|v| {
        v["solutions"][0]["min_clearance"] = Value::from(4.0);
    });
    let old = FrontFile::read(&dir.join("old.json")).expect("an older front reads");
    assert_eq!(old.problem.terrain_check, TerrainCheck::Nodes);
    assert!(old.solutions.iter().all(|s| s.clearance().is_none()));
    let error = |name: &str| FrontFile::read(&dir.join(name)).unwrap_err().to_string();
    let e = error("half.json");
    assert!(
        e.contains("solutions[0].highest") && e.contains("together"),
        "{e}"
    );
    let e = error("above.json");
    assert!(
        e.contains("solutions[0].min_clearance") && e.contains("waypoints"),
        "{e}"
    );
    let e = error("outside.json");
    assert!(
        e.contains("solutions[0].min_clearance") && e.contains("altitude band"),
        "{e}"
    );
}

#[test]
fn export_refuses_a_path_below_the_uav_size_and_warns_out_of_the_band() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let scenario = |check: Option<&str>| {
        let mut s =
            serde_json::to_value(nmopso::scenario::builtin("christmas-3").unwrap()).unwrap();
        s["name"] = "c3-low".into();
        s["altitude"] = serde_json::json!({"min": 30, "max": 120});
        s["start"][2] = 60.into();
        s["goal"][2] = 60.into();
        match check {
            Some(c) => s["terrain_check"] = c.into(),
            None => {
                s.as_object_mut().unwrap().remove("terrain_check");
            }
        }
        s.to_string()
    };
    std::fs::write(dir.join("nodes.json"), scenario(Some("nodes"))).unwrap();
    std::fs::write(dir.join("segments.json"), scenario(None)).unwrap();
    plan(dir, "segments.json", "s.front.json", false);
    // The fixture: a nodes front with a path below the UAV size (1 pixel of
    // 5 m). Most seeds give one (seeds 2..5 of this version: 31 to 50 of
    // their paths), some do not (seed 1: its lowest is 14 m), so take the
    // first seed that does.
    let lowest = |front: &Value| {
        let sols = front["solutions"].as_array().unwrap();
        (0..sols.len())
            .min_by(|&a, &b| {
                let c = |i: usize| f(&sols[i]["min_clearance"]);
                c(a).total_cmp(&c(b))
            })
            .unwrap()
    };
    let front = (1..=5)
        .map(|seed| {
            let seed = seed.to_string();
            let args = [
                "plan",
                "nodes.json",
                "--quiet",
                "--out",
                "n.front.json",
                "--seed",
                &seed,
            ];
            ok(&run(dir, &args));
            read_json(&dir.join("n.front.json"))
        })
        .find(|front| f(&front["solutions"][lowest(front)]["min_clearance"]) < 5.0)
        .expect("a nodes front with a path below 5 m in seeds 1..5");
    let sols = front["solutions"].as_array().unwrap();
    let clearance = |i: usize| f(&sols[i]["min_clearance"]);
    let low = lowest(&front);
    let index = format!("index:{low}");
    let export = |pick: &str, extra: &[&str]| {
        let mut args = vec![
            "export",
            "n.front.json",
            "--pick",
            pick,
            "--mission",
            "m.plan",
            // Relative heights: no word on the DEM's vertical datum, which
            // an amsl export would give for a scenario that does not state it.
            "--alt-frame",
            "relative",
        ];
        args.extend(extra);
        run(dir, &args)
    };
    let _ = std::fs::remove_file(dir.join("m.plan"));
    refused(
        &export(&index, &[]),
        &[
            &format!("solutions[{low}]"),
            &format!("{:.2} m above ground", clearance(low)),
            "UAV size (5 m)",
            &format!("segment {}", sols[low]["lowest"]["segment"]),
            "lat",
            "--force",
        ],
    );
    assert!(!dir.join("m.plan").exists(), "refused, yet written");
    let stderr = ok(&export(&index, &["--force"]));
    assert!(dir.join("m.plan").exists());
    assert!(!stderr.contains("warning"), "{stderr}");

    // A path above the UAV size that leaves the band between its nodes:
    // written, with one warning line naming where.
    let leaves = (0..sols.len())
        .find(|&i| clearance(i) >= 5.0 && (clearance(i) < 30.0 || f(&sols[i]["max_agl"]) > 120.0))
        .expect("a path out of the band but above the ground");
    let stderr = ok(&export(&format!("index:{leaves}"), &["--quiet"]));
    let warnings: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("warning: "))
        .collect();
    assert_eq!(warnings.len(), 1, "{stderr}");
    assert!(
        warnings[0].contains(&format!("solutions[{leaves}]")) && warnings[0].contains("30..120")
    );
    assert!(warnings[0].contains("terrain_check \"nodes\""), "{stderr}");
    let stderr = ok(&export(&format!("index:{leaves}"), &["--force"]));
    assert!(!stderr.contains("warning"), "{stderr}");

    // A segments front: every path in the band, no warning.
    for i in 0..read_json(&dir.join("s.front.json"))["solutions"]
        .as_array()
        .unwrap()
        .len()
    {
        let out = run(
            dir,
            &[
                "export",
                "s.front.json",
                "--pick",
                &format!("index:{i}"),
                "--geojson",
                "g.geojson",
                "--quiet",
            ],
        );
        assert_eq!(ok(&out), "", "solution {i}");
    }

    // A front without clearances cannot be checked: refused unless --force.
    let mut old = front.clone();
    for s in old["solutions"].as_array_mut().unwrap() {
        for n in ["min_clearance", "lowest", "max_agl", "highest"] {
            s.as_object_mut().unwrap().remove(n);
        }
    }
    std::fs::write(dir.join("old.json"), old.to_string()).unwrap();
    refused(
        &run(dir, &["export", "old.json", "--mission", "o.plan"]),
        &["old.json", "min_clearance", "(missing)", "--force"],
    );
    ok(&run(
        dir,
        &["export", "old.json", "--mission", "o.plan", "--force"],
    ));
}
