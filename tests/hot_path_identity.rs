//! The optimised hot path gives the same bits as the plain reference code:
//! `Problem::evaluate` against the four objective functions one by one, F2's
//! culled pair loop against every pair, the navigation chain against the
//! nalgebra matrix chain it replaced, and the linear `smoothness_cost`
//! against the direct nearest-non-zero search, and the terrain check in
//! its hot-path order against every segment in turn. Random
//! paths, clamped paths with repeated points, and threats on the edge of the
//! bounding-box cull. The hot path takes the chain's sines and cosines and
//! F4's arctangents in batches, the reference one call per angle; a 40-node
//! problem needs more than one batch.

use nalgebra::{Matrix3, Vector3};
use nmopso::fastmath::sin_cos;
use nmopso::objective;
use nmopso::optim::stream;
use nmopso::path::{Bounds, Encoding, NavEncoding, Point};
use nmopso::problem::{
    Frame, Problem, Spec, Terrain, TerrainCheck, Threat, altitude_cost, angle_between,
    path_length_cost, smoothness_cost, threat_cost,
};
use nmopso::scenario::Source;
use rand::Rng;
use std::path::Path;

/// The crate's own DEMs.
const DATA_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data");

fn bits(f: impl AsRef<[f64]>) -> Vec<u64> {
    f.as_ref().iter().map(|v| v.to_bits()).collect()
}

/// F2 as first written: every segment-threat pair, no cull.
fn threat_by_every_pair(abs: &[[f64; 3]], threats: &[Threat], size: f64, danger: f64) -> f64 {
    let segments = abs.len() - 1;
    if threats.is_empty() {
        return 0.0;
    }
    let mut sum = 0.0;
    for t in threats {
        let (collide, safe) = (size + t.radius, size + t.radius + danger);
        for w in abs.windows(2) {
            let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
            let (px, py) = (t.x - w[0][0], t.y - w[0][1]);
            let len2 = dx * dx + dy * dy;
            let s = if len2 > 0.0 {
                ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (ex, ey) = (px - s * dx, py - s * dy);
            let d2 = ex * ex + ey * ey;
            if d2 >= safe * safe {
                continue;
            }
            if d2 <= collide * collide {
                return f64::INFINITY;
            }
            sum += 1.0 - (d2.sqrt() - collide) / danger;
        }
    }
    sum / (threats.len() * segments) as f64
}

fn reference(problem: &Problem, nodes: &[Point]) -> [f64; 4] {
    let mut abs = Vec::new();
    problem.absolute_path(nodes, &mut abs);
    let [h_min, h_max] = problem.bounds.h;
    let f2 = threat_cost(
        &abs,
        &problem.threats,
        problem.uav_size,
        problem.danger_distance,
    );
    let uncut = threat_by_every_pair(
        &abs,
        &problem.threats,
        problem.uav_size,
        problem.danger_distance,
    );
    assert_eq!(f2.to_bits(), uncut.to_bits(), "the cull changed F2");
    let f1 = path_length_cost(&abs, problem.r_min);
    let mut f3 = altitude_cost(nodes.iter().map(|p| p[2]), h_min, h_max);
    // Along segments, an otherwise feasible path leaving the band anywhere
    // (its segments in order, not in the hot path's order) is infeasible.
    if problem.terrain_check == TerrainCheck::Segments
        && f1.is_finite()
        && f2.is_finite()
        && f3.is_finite()
        && !abs
            .windows(2)
            .all(|w| problem.terrain.segment_in_band(w[0], w[1], h_min, h_max))
    {
        f3 = f64::INFINITY;
    }
    let f = [f1, f2, f3, smoothness_cost(&abs)];
    // The objective set, each evaluated on its own, gives the same bits
    // (before the segments check, which is the problem's, not an objective's).
    let each = objective::evaluate_each(&problem.inputs(nodes, &abs));
    let nodes_only = [
        f1,
        f2,
        altitude_cost(nodes.iter().map(|p| p[2]), h_min, h_max),
        f[3],
    ];
    assert_eq!(bits(each), bits(nodes_only), "the objective set differs");
    f
}

/// The chain as it was written with nalgebra before the hand-written product,
/// its sines and cosines from the same `fastmath::sin_cos` as the chain's (a
/// check of the restructured product, not of libm).
fn nalgebra_decode(start: Point, goal: Point, bounds: Bounds, x: &[f64]) -> Vec<Point> {
    let turn_then_climb = |psi: f64, theta: f64| {
        let (sp, cp) = sin_cos(psi);
        let (st, ct) = sin_cos(theta);
        Matrix3::new(cp * ct, -sp, -cp * st, sp * ct, cp, -sp * st, st, 0.0, ct)
    };
    let s = Vector3::from(start);
    let d = Vector3::from(goal) - s;
    let mut rotation = turn_then_climb(d.y.atan2(d.x), d.z.atan2(d.x.hypot(d.y)));
    let mut position = s;
    x.chunks_exact(3)
        .map(|nav| {
            rotation *= turn_then_climb(nav[2], nav[1]);
            position += rotation.column(0) * nav[0];
            [
                position.x.clamp(bounds.x[0], bounds.x[1]),
                position.y.clamp(bounds.y[0], bounds.y[1]),
                position.z.clamp(bounds.h[0], bounds.h[1]),
            ]
        })
        .collect()
}

fn problems() -> Vec<Problem> {
    let mut out = vec![
        Source::load("field")
            .and_then(|s| s.problem(None, None))
            .expect("built-in field"),
    ];
    for name in ["christmas-1", "christmas-4"] {
        let source = Source::load(name).expect("built-in");
        out.push(
            source
                .problem(Some(Path::new(DATA_DIR)), None)
                .expect("the DEMs in data/"),
        );
    }
    // And with 40 nodes: more than one batch of the chain's sines and
    // cosines and of F4's arctangents.
    let mut long = Source::load("christmas-4")
        .expect("built-in")
        .problem(Some(Path::new(DATA_DIR)), Some(40))
        .expect("the DEMs in data/");
    long.name = "christmas-4 with 40 nodes".into();
    out.push(long);
    // And over a DEM with the band checked along the segments.
    let source = Source::load("christmas-3").expect("built-in");
    let mut segments = source
        .problem(Some(Path::new(DATA_DIR)), None)
        .expect("the shared DEMs")
        .with_terrain_check(TerrainCheck::Segments);
    segments.name = "christmas-3 along segments".into();
    out.push(segments);
    out
}

/// The navigation encoding of `problem` with the default climb and turn
/// limits (pi / 4).
fn encoding(problem: &Problem) -> NavEncoding {
    NavEncoding::new(
        problem.start,
        problem.goal,
        problem.nodes,
        problem.bounds,
        std::f64::consts::FRAC_PI_4,
        std::f64::consts::FRAC_PI_4,
    )
}

#[test]
fn evaluate_and_decode_match_the_reference_bit_for_bit() {
    for problem in problems() {
        let enc = encoding(&problem);
        // Steered vectors (as the planner starts a segments run) climb to
        // the middle of the band: among uniform ones a feasible path along
        // the segments is rare.
        let steered = enc.clone().steered();
        let (lo, hi) = (enc.lower(), enc.upper());
        let mut rng = stream(7, 0, 0);
        let mut nodes = vec![[0.0; 3]; enc.nodes()];
        let mut abs = Vec::new();
        let mut feasible = 0;
        for i in 0..20_000 {
            // Every fourth vector pushes components past their bounds, so
            // nodes pile up on the map's edge: repeated points, zero segments.
            let stretch = if i % 4 == 0 { 3.0 } else { 1.0 };
            let mut x: Vec<f64> = lo
                .iter()
                .zip(hi)
                .map(|(&a, &b)| {
                    let mid = 0.5 * (a + b);
                    mid + stretch * (b - a) * (rng.random::<f64>() - 0.5)
                })
                .collect();
            if i % 4 == 2 {
                steered.arrange(&mut x);
            }
            enc.decode(&x, &mut nodes);
            assert_eq!(
                nodes,
                nalgebra_decode(problem.start, problem.goal, problem.bounds, &x),
                "{}: chain differs",
                problem.name
            );
            let fast = problem.evaluate(&nodes, &mut abs);
            assert_eq!(
                bits(fast),
                bits(reference(&problem, &nodes)),
                "{}: {fast:?}",
                problem.name
            );
            feasible += usize::from(fast.iter().all(|v| v.is_finite()));
        }
        assert!(feasible > 0, "{}: no feasible path tried", problem.name);
    }
}

#[test]
fn threats_at_the_edge_of_the_cull_give_the_reference_value() {
    // One segment along y = 0 from x = 0 to 100; threats whose danger zone
    // (D + R + S = 1 + 5 + 10 = 16) ends just before, at and just after it.
    let abs_nodes: Vec<Point> = vec![[50.0, 0.0, 150.0]];
    let bounds = Bounds {
        x: [-1000.0, 1000.0],
        y: [-1000.0, 1000.0],
        h: [100.0, 200.0],
    };
    for offset in [-1e-9, -1e-12, 0.0, 1e-12, 1e-9, 1e-7, 1e-3] {
        let d = 16.0 + offset;
        let threats = vec![
            Threat {
                x: 50.0,
                y: d,
                radius: 5.0,
            },
            Threat {
                x: -d,
                y: 0.0,
                radius: 5.0,
            },
            Threat {
                x: 100.0 + d,
                y: 0.0,
                radius: 5.0,
            },
            Threat {
                x: 100.0 + d * std::f64::consts::FRAC_1_SQRT_2,
                y: -d * std::f64::consts::FRAC_1_SQRT_2,
                radius: 5.0,
            },
        ];
        let problem = Problem::new(Spec {
            name: "edge".into(),
            frame: Frame::Local,
            terrain: Terrain::Flat(0.0),
            threats,
            start: [0.0, 0.0, 150.0],
            goal: [100.0, 0.0, 150.0],
            bounds,
            nodes: 1,
            uav_size: 1.0,
            danger_distance: 10.0,
        });
        let mut abs = Vec::new();
        let fast = problem.evaluate(&abs_nodes, &mut abs);
        assert_eq!(
            bits(fast),
            bits(reference(&problem, &abs_nodes)),
            "offset {offset}"
        );
    }
}

/// F4 as first written: for each interior point, search backwards and
/// forwards for the nearest non-zero segment (quadratic with many zeros).
fn smoothness_by_search(abs: &[[f64; 3]]) -> f64 {
    let n = abs.len() - 2;
    let seg = |k: usize| {
        let (a, b) = (abs[k], abs[k + 1]);
        [b[0] - a[0], b[1] - a[1], b[2] - a[2]]
    };
    let nonzero = |v: &[f64; 3]| *v != [0.0; 3];
    let mut sum = 0.0;
    for j in 1..=n {
        let incoming = (0..j).rev().map(seg).find(nonzero);
        let outgoing = (j..=n).map(seg).find(nonzero);
        if let (Some(a), Some(b)) = (incoming, outgoing) {
            sum += angle_between(a, b);
        }
    }
    sum / (n as f64 * std::f64::consts::PI)
}

#[test]
fn linear_smoothness_equals_the_nearest_non_zero_search() {
    let mut rng = stream(3, 0, 0);
    for _ in 0..2_000 {
        let n = rng.random_range(1..40);
        // Points drawn from a handful of places, so runs of repeats are common.
        let places: Vec<[f64; 3]> = (0..4)
            .map(|_| [rng.random(), rng.random(), rng.random()])
            .collect();
        let spread = if rng.random_bool(0.5) { 1 } else { 4 };
        let abs: Vec<[f64; 3]> = (0..n + 2)
            .map(|_| places[rng.random_range(0..spread)])
            .collect();
        assert_eq!(
            smoothness_cost(&abs).to_bits(),
            smoothness_by_search(&abs).to_bits(),
            "{abs:?}"
        );
    }
}

/// `Evaluator::decode` then `cost_decoded` (the swarm's two halves, with the
/// ground prefetched between) give `Evaluator::cost`'s bits, over a `grid`
/// DEM, a `geo` raster and flat ground; prefetching off the map or at NaN
/// is harmless.
#[test]
fn a_decoded_then_evaluated_path_costs_the_same() {
    let mut all = problems();
    all.push(
        Source::load("christmas-geo")
            .and_then(|s| s.problem(Some(Path::new(DATA_DIR)), None))
            .expect("the geo DEM in data/"),
    );
    for problem in all {
        let enc = encoding(&problem);
        let eval = nmopso::optim::Evaluator {
            problem: &problem,
            encoding: &enc,
        };
        let (lo, hi) = (enc.lower(), enc.upper());
        let mut rng = stream(11, 0, 0);
        let (mut whole, mut halves) = (
            nmopso::problem::Scratch::new(problem.nodes),
            nmopso::problem::Scratch::new(problem.nodes),
        );
        for _ in 0..2_000 {
            let x: Vec<f64> = lo
                .iter()
                .zip(hi)
                .map(|(&a, &b)| a + (b - a) * rng.random::<f64>())
                .collect();
            let cost = eval.cost(&x, &mut whole);
            eval.decode(&x, &mut halves);
            assert_eq!(
                bits(eval.cost_decoded(&mut halves)),
                bits(cost),
                "{}",
                problem.name
            );
        }
        let (x, y) = (problem.bounds.x, problem.bounds.y);
        let odd = [
            [f64::NAN, f64::NAN, 0.0],
            [x[0] - 1e9, y[1] + 1e9, 0.0],
            [f64::INFINITY, f64::NEG_INFINITY, 0.0],
        ];
        problem.prefetch_ground(&odd);
    }
}
