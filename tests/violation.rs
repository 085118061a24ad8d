//! The degree of constraint violation (`nmopso::violation`) the baselines
//! rank infeasible paths by: values worked out by hand on small flat-ground
//! and one-tall-cell problems (a path through a threat by a known depth, a
//! short segment, a node below the band, above it, under the ground, a
//! no-fly zone, a segment over a tall cell), and, on Christmas Island, zero
//! exactly for the paths `evaluate` calls feasible: random ones, a planned
//! segments-mode front's and those moved a little, a minimum of each kind
//! in each terrain check.

use nmopso::cartesian::CartesianEncoding;
use nmopso::front::FrontFile;
use nmopso::optim::baseline::random_position;
use nmopso::optim::{Algorithm, Evaluator, run_algorithm};
use nmopso::params::Params;
use nmopso::pareto::feasible;
use nmopso::path::{Bounds, Encoding, NavEncoding, Point};
use nmopso::problem::{Frame, Problem, Spec, Terrain, TerrainCheck, Threat};
use nmopso::run::Budget;
use nmopso::scenario::Source;
use nmopso::terrain::Dem;
use nmopso::violation::{
    node_excess, segment_excess, shortness, threat_depth, violation, zone_depth,
};
use nmopso::zones::Zone;
use rand::Rng;
use std::path::Path;

/// Flat ground at 0, map 0..100 x 0..100, band 10..50 above ground, start
/// (0, 50) and goal (100, 50) at 30 m, one interior node: r_max = 3 * 100
/// / 1 = 300, r_min = r_max / 9 = 33.33..; UAV size 1, danger 10.
fn flat(threats: Vec<Threat>, check: TerrainCheck) -> Problem {
    Problem::new(Spec {
        name: "flat".into(),
        frame: Frame::Local,
        terrain: Terrain::Flat(0.0),
        threats,
        start: [0.0, 50.0, 30.0],
        goal: [100.0, 50.0, 30.0],
        bounds: Bounds {
            x: [0.0, 100.0],
            y: [0.0, 100.0],
            h: [10.0, 50.0],
        },
        nodes: 1,
        uav_size: 1.0,
        danger_distance: 10.0,
    })
    .with_terrain_check(check)
}

/// Objectives and violation of the path through the one interior `node`.
fn measure(p: &Problem, node: Point) -> (nmopso::types::Objectives, f64) {
    let mut abs = Vec::new();
    let cost = p.evaluate(&[node], &mut abs);
    let v = violation(p, &[node], &abs, &cost);
    (cost, v)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9 * b.abs().max(1.0)
}

#[test]
fn a_feasible_path_violates_nothing() {
    // Threat of radius 5 at (50, 60): 10 from the straight path, outside
    // the collision distance D + R = 6 (inside the danger zone, so F2 > 0).
    let p = flat(
        vec![Threat {
            x: 50.0,
            y: 60.0,
            radius: 5.0,
        }],
        TerrainCheck::Nodes,
    );
    let (cost, v) = measure(&p, [50.0, 50.0, 30.0]);
    assert!(feasible(&cost) && cost[1] > 0.0, "{cost:?}");
    assert_eq!(v, 0.0);
}

#[test]
fn a_path_through_a_threat_violates_by_its_depth() {
    // Threat of radius 5 at (50, 53): both segments (y = 50, x from 0 to
    // 50 and 50 to 100) pass 3 from its axis, 6 - 3 = 3 inside the
    // collision distance each: 6 in all.
    let p = flat(
        vec![Threat {
            x: 50.0,
            y: 53.0,
            radius: 5.0,
        }],
        TerrainCheck::Nodes,
    );
    let (cost, v) = measure(&p, [50.0, 50.0, 30.0]);
    assert_eq!(cost[1], f64::INFINITY);
    assert!(close(v, 6.0), "{v}");
    // Deeper: the axis on the path, 6 per segment.
    let p = flat(
        vec![Threat {
            x: 50.0,
            y: 50.0,
            radius: 5.0,
        }],
        TerrainCheck::Nodes,
    );
    assert!(close(measure(&p, [50.0, 50.0, 30.0]).1, 12.0));
    // A threat the second segment only grazes: (80, 54.5) is 4.5 from
    // the line y = 50 (1.5 deep) for the second segment; the first ends
    // at x = 50, sqrt(30^2 + 4.5^2) away: 1.5 in all.
    let p = flat(
        vec![Threat {
            x: 80.0,
            y: 54.5,
            radius: 5.0,
        }],
        TerrainCheck::Nodes,
    );
    assert!(close(measure(&p, [50.0, 50.0, 30.0]).1, 1.5));
}

#[test]
fn a_short_segment_violates_by_what_it_lacks() {
    // Node at x = 20: segments of 20 and 80; r_min = 100 / 3: short by 40/3.
    let p = flat(vec![], TerrainCheck::Nodes);
    let (cost, v) = measure(&p, [20.0, 50.0, 30.0]);
    assert_eq!(cost[0], f64::INFINITY);
    assert!(close(v, 100.0 / 3.0 - 20.0), "{v}");
}

#[test]
fn a_node_out_of_the_band_violates_by_its_distance_from_it() {
    let nodes = flat(vec![], TerrainCheck::Nodes);
    let segments = flat(vec![], TerrainCheck::Segments);
    // 5 m above ground: 5 below the band's 10. A node out of the band
    // counts the same along segments (the ground is not walked for it).
    let (cost, v) = measure(&nodes, [50.0, 50.0, 5.0]);
    assert_eq!(cost[2], f64::INFINITY);
    assert!(close(v, 5.0), "{v}");
    assert!(close(measure(&segments, [50.0, 50.0, 5.0]).1, 5.0));
    // 60 m: 10 above the band's 50.
    assert!(close(measure(&nodes, [50.0, 50.0, 60.0]).1, 10.0));
    assert!(close(measure(&segments, [50.0, 50.0, 60.0]).1, 10.0));
    // 3 m under the ground: 13 below the band.
    assert!(close(measure(&nodes, [50.0, 50.0, -3.0]).1, 13.0));
}

#[test]
fn violations_add_up() {
    // Node at (20, 50, 5): short by 40/3, 5 below the band, and a threat
    // of radius 5 at (10, 51) 1 from the first segment (5 deep; the second
    // segment, from x = 20, is sqrt(100 + 1) away, outside 6).
    let p = flat(
        vec![Threat {
            x: 10.0,
            y: 51.0,
            radius: 5.0,
        }],
        TerrainCheck::Nodes,
    );
    let (_, v) = measure(&p, [20.0, 50.0, 5.0]);
    // The 3D lengths: the first segment from (0, 50, 30) to (20, 50, 5) is
    // sqrt(400 + 625) = 32.02 (short by 100/3 - 32.02), the second
    // sqrt(6400 + 625) = 83.8.
    let short = 100.0 / 3.0 - (400.0f64 + 625.0).sqrt();
    assert!(close(v, 5.0 + short + 5.0), "{v}");
}

#[test]
fn a_path_through_a_no_fly_zone_violates_by_its_depth() {
    // UAV size 3 for the zones' gap: a square x 40..60, y 52..60 is 2 from
    // both segments on y = 50, 3 - 2 = 1 inside each: 2. A circle zone of
    // radius 2.5 at (50, 53) has a gap 3 - 2.5 = 0.5 to both: 2.5 each.
    let with = |zone: Zone| {
        let mut p = flat(vec![], TerrainCheck::Nodes);
        p.uav_size = 3.0;
        p.with_zones(vec![zone])
    };
    let square = Zone::Polygon {
        rings: vec![vec![
            [40.0, 52.0],
            [60.0, 52.0],
            [60.0, 60.0],
            [40.0, 60.0],
            [40.0, 52.0],
        ]],
        name: None,
        limits: nmopso::zones::Limits::NONE,
    };
    let (cost, v) = measure(&with(square), [50.0, 50.0, 30.0]);
    assert_eq!(cost[1], f64::INFINITY);
    assert!(close(v, 2.0), "{v}");
    let circle = Zone::Circle {
        x: 50.0,
        y: 53.0,
        radius: 2.5,
        name: None,
        limits: nmopso::zones::Limits::NONE,
    };
    assert!(close(measure(&with(circle), [50.0, 50.0, 30.0]).1, 5.0));
}

#[test]
fn a_segment_over_a_tall_cell_violates_by_its_lowest_point() {
    // tests/segments.rs's case: flat ground at 0 but a 40 m cell at column
    // 6, row 5; band 30..120; the path flies level at 50 m from (2, 5) by
    // (10, 5) to (18, 5). Over the cell it is 10 m above ground, 20 below
    // the band, on the first segment only; the nodes are in the band.
    let mut heights = vec![0.0f32; 20 * 10];
    heights[4 * 20 + 5] = 40.0;
    let dem = Dem::from_heights(20, 10, heights, [5.0, 5.0], [0.0, 0.0]);
    let p = |check| {
        Problem::new(Spec {
            name: "tall-cell".into(),
            frame: Frame::Grid,
            terrain: Terrain::Dem(dem.clone()),
            threats: vec![],
            start: [2.0, 5.0, 50.0],
            goal: [18.0, 5.0, 50.0],
            bounds: Bounds {
                x: [1.0, 20.0],
                y: [1.0, 10.0],
                h: [30.0, 120.0],
            },
            nodes: 1,
            uav_size: 1.0,
            danger_distance: 10.0,
        })
        .with_terrain_check(check)
    };
    let (cost, v) = measure(&p(TerrainCheck::Segments), [10.0, 5.0, 50.0]);
    assert_eq!(cost[2], f64::INFINITY);
    assert!(close(v, 20.0), "{v}");
    let (cost, v) = measure(&p(TerrainCheck::Nodes), [10.0, 5.0, 50.0]);
    assert!(feasible(&cost));
    assert_eq!(v, 0.0);
}

/// The violation's terms (`nmopso::violation`'s, each taken on its own, not
/// through `violation`, which returns 0 for a feasible cost before looking
/// at any): threats, zones, short segments, nodes out of the band, and the
/// band along the segments.
fn terms(p: &Problem, nodes: &[Point], abs: &[[f64; 3]]) -> [f64; 5] {
    [
        threat_depth(p, abs),
        zone_depth(p, abs),
        shortness(abs, p.r_min),
        node_excess(p, nodes),
        if p.terrain_check == TerrainCheck::Segments {
            segment_excess(p, abs)
        } else {
            0.0
        },
    ]
}

/// The interior nodes `(x, y, h)` of a segments-mode front over `problem`
/// (NMOPSO, seed 3, a short run): paths the planner calls feasible, as
/// Cartesian decision vectors.
fn planned(problem: &Problem) -> Vec<Vec<f64>> {
    let params = Params {
        particles: 60,
        iterations: 60,
        ..Params::default()
    };
    let encoding = NavEncoding::for_problem(problem, &params);
    let eval = Evaluator {
        problem,
        encoding: &encoding,
    };
    let done = run_algorithm(
        Algorithm::Nmopso,
        eval,
        &params,
        3,
        Budget::Evaluations,
        |_, _| {},
    )
    .expect("a feasible front");
    let front = FrontFile::new(problem, &encoding, 3, Budget::Evaluations, &done);
    front
        .solutions
        .iter()
        .map(|s| {
            let n = s.waypoints.len() - 2;
            (1..=n)
                .flat_map(|k| [s.waypoints[k][0], s.waypoints[k][1], s.agl[k]])
                .collect()
        })
        .collect()
}

#[test]
fn violation_is_zero_exactly_for_the_paths_evaluate_calls_feasible() {
    // Over christmas-3, both terrain checks, through the evaluator's entry
    // point: random Cartesian paths (both kinds occur at the nodes; along
    // the segments no random path is feasible), the paths of a front
    // planned with the segments check (feasible in both modes), and those
    // paths moved a little (some kept feasible, some pushed out of the band
    // along their segments only). A feasible path has every term 0; an
    // infeasible one has one above 0, and its violation is above 0.
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    let source = Source::load("christmas-3").unwrap();
    let segments_problem = source
        .problem(Some(&data), None)
        .unwrap()
        .with_terrain_check(TerrainCheck::Segments);
    let front = planned(&segments_problem);
    assert!(front.len() >= 10, "a front of {}", front.len());
    for check in [TerrainCheck::Nodes, TerrainCheck::Segments] {
        let problem = source
            .problem(Some(&data), None)
            .unwrap()
            .with_terrain_check(check);
        let enc =
            CartesianEncoding::new(problem.start, problem.goal, problem.nodes, problem.bounds);
        let eval = Evaluator {
            problem: &problem,
            encoding: &enc,
        };
        let mut scratch = nmopso::problem::Scratch::new(enc.nodes());
        let mut rng = nmopso::optim::stream(11, 0, 0);
        let mut paths: Vec<(&str, Vec<f64>)> = (0..3000)
            .map(|_| ("random", random_position(&eval, &mut rng)))
            .collect();
        for x in &front {
            paths.push(("planned", x.clone()));
            for _ in 0..20 {
                // Up to 3 cells and 3 m off, node by node.
                let moved = x
                    .iter()
                    .map(|v| v + 6.0 * (rng.random::<f64>() - 0.5))
                    .collect();
                paths.push(("moved", moved));
            }
        }
        let (mut good, mut bad, mut only_segments) = (0, 0, 0);
        let mut planned_good = 0;
        for (kind, x) in &paths {
            let cost = eval.cost(x, &mut scratch);
            let v = eval.violation(x, &cost, &mut scratch);
            let mut nodes = vec![[0.0; 3]; enc.nodes()];
            enc.decode(x, &mut nodes);
            let mut abs = Vec::new();
            problem.absolute_path(&nodes, &mut abs);
            let t = terms(&problem, &nodes, &abs);
            if feasible(&cost) {
                assert_eq!(v, 0.0);
                assert_eq!(t, [0.0; 5], "{check:?} {kind} path feasible, yet {t:?}");
                good += 1;
                planned_good += usize::from(*kind == "planned");
            } else {
                assert!(v > 0.0 && v.is_finite(), "{cost:?} {v}");
                assert!(
                    t.iter().any(|&d| d > 0.0),
                    "{check:?} {kind} path infeasible ({cost:?}), yet every term is 0"
                );
                if t[..4] == [0.0; 4] {
                    // Out of the band between its nodes only: the violation
                    // is the segments' excess.
                    assert_eq!(v, t[4], "{check:?} {kind}");
                    only_segments += 1;
                }
                bad += 1;
            }
        }
        eprintln!(
            "{check:?}: {good} feasible ({planned_good} planned), {bad} not, \
             {only_segments} of them along the segments only"
        );
        // Every planned path is feasible under either check, and the
        // feasible half is not vacuous in either mode.
        assert_eq!(planned_good, front.len(), "{check:?}");
        assert!(
            good >= 100 && bad >= 100,
            "{check:?}: {good} feasible, {bad} not"
        );
        if check == TerrainCheck::Segments {
            assert!(
                only_segments >= 20,
                "{only_segments} out along the segments only"
            );
        } else {
            assert_eq!(only_segments, 0);
        }
    }
}
