//! No-fly zones in F2: a polygon zone's term worked out by hand for short
//! paths, a circle zone equal to the same cylinder given as a threat (to
//! the bit), a path through a zone infeasible, and no zones leaving F2 as
//! it was.

use nmopso::optim::stream;
use nmopso::path::{Bounds, Point};
use nmopso::problem::{Frame, Problem, Terrain, Threat, threat_and_zone_cost, threat_cost};
use nmopso::zones::{Zone, ZoneSet};
use rand::Rng;

/// The square [0, 10]^2, and the same with the hole [3, 7]^2.
fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
}

fn ten() -> Zone {
    Zone::Polygon {
        rings: vec![square(0.0, 0.0, 10.0, 10.0)],
    }
}

const D: f64 = 1.0;
const S: f64 = 10.0;

fn near(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} vs {b}");
}

#[test]
fn a_polygon_zone_costs_one_less_its_gap_over_the_danger_distance() {
    let zones = ZoneSet::new(vec![ten()]);
    // Five right of the edge x = 10: 1 - (5 - D) / S = 0.6.
    let one = [[15.0, -5.0, 150.0], [15.0, 20.0, 150.0]];
    near(threat_and_zone_cost(&one, &[], &zones, D, S), 0.6);
    // Then along y = 20 from x = 15 to 40: the corner (10, 10) is
    // sqrt(5^2 + 10^2) = 11.18 > D + S away, no cost; 0.6 over two segments.
    let two = [one[0], one[1], [40.0, 20.0, 150.0]];
    near(threat_and_zone_cost(&two, &[], &zones, D, S), 0.3);
    // A threat of radius 2 at (50, 20), 10 from the end of segment 1:
    // 1 - (10 - 2 - D) / S = 0.3; (0.6 + 0.3) over 2 x 2 pairs.
    let threat = [Threat {
        x: 50.0,
        y: 20.0,
        radius: 2.0,
    }];
    near(threat_and_zone_cost(&two, &threat, &zones, D, S), 0.225);
    // Just outside the UAV size (gap 1.5), and inside it (gap 0.5).
    let close = [[11.5, -5.0, 150.0], [11.5, 20.0, 150.0]];
    near(threat_and_zone_cost(&close, &[], &zones, D, S), 0.95);
    let touching = [[10.5, -5.0, 150.0], [10.5, 20.0, 150.0]];
    assert_eq!(
        threat_and_zone_cost(&touching, &[], &zones, D, S),
        f64::INFINITY
    );
    // Through the zone: inf, even though both ends are far outside it.
    let through = [[-20.0, 5.0, 150.0], [30.0, 5.0, 150.0]];
    assert_eq!(
        threat_and_zone_cost(&through, &[], &zones, D, S),
        f64::INFINITY
    );
}

#[test]
fn a_path_through_a_hole_pays_only_for_the_hole_s_edge() {
    let zones = ZoneSet::new(vec![Zone::Polygon {
        rings: vec![
            square(0.0, 0.0, 100.0, 100.0),
            square(20.0, 20.0, 80.0, 80.0),
        ],
    }]);
    // In the hole, 20 from every edge: free.
    let middle = [[40.0, 50.0, 150.0], [60.0, 50.0, 150.0]];
    assert_eq!(threat_and_zone_cost(&middle, &[], &zones, D, S), 0.0);
    // In the hole, 5 from its edge x = 20: 1 - (5 - 1) / 10.
    let edge = [[25.0, 50.0, 150.0], [25.0, 60.0, 150.0]];
    near(threat_and_zone_cost(&edge, &[], &zones, D, S), 0.6);
    // Out of the hole into the filled band.
    let out = [[50.0, 50.0, 150.0], [50.0, 90.0, 150.0]];
    assert_eq!(threat_and_zone_cost(&out, &[], &zones, D, S), f64::INFINITY);
}

fn problem(threats: Vec<Threat>) -> Problem {
    Problem::new(
        "zones".into(),
        Frame::Local,
        Terrain::Flat(20.0),
        threats,
        [10.0, 10.0, 150.0],
        [390.0, 290.0, 150.0],
        Bounds {
            x: [0.0, 400.0],
            y: [0.0, 300.0],
            h: [100.0, 200.0],
        },
        6,
        D,
        S,
    )
}

/// Three cylinders 50 to 60 off the straight line from start to goal.
fn cylinders() -> [Threat; 3] {
    [
        Threat {
            x: 88.0,
            y: 142.0,
            radius: 25.0,
        },
        Threat {
            x: 271.0,
            y: 134.0,
            radius: 20.0,
        },
        Threat {
            x: 303.0,
            y: 288.0,
            radius: 15.0,
        },
    ]
}

fn circle(t: Threat) -> Zone {
    Zone::Circle {
        x: t.x,
        y: t.y,
        radius: t.radius,
    }
}

#[test]
fn a_circle_zone_is_the_same_cylinder_as_a_threat() {
    let [a, b, c] = cylinders();
    let as_threats = problem(vec![a, b, c]);
    let mixed = problem(vec![a]).with_zones(vec![circle(b), circle(c)]);
    let only_zones = problem(vec![]).with_zones(vec![circle(a), circle(b), circle(c)]);
    let mut rng = stream(11, 0, 0);
    let mut abs = Vec::new();
    let (mut finite, mut infinite) = (0, 0);
    for _ in 0..2000 {
        // Near the straight line from start to goal, so that many paths
        // miss every cylinder and many graze one.
        let nodes: Vec<Point> = (1..=6)
            .map(|k| {
                let t = f64::from(k) / 7.0;
                [
                    10.0 + 380.0 * t + rng.random_range(-40.0..40.0),
                    10.0 + 280.0 * t + rng.random_range(-40.0..40.0),
                    rng.random_range(100.0..200.0),
                ]
            })
            .collect();
        let want = as_threats.evaluate(&nodes, &mut abs);
        for p in [&mixed, &only_zones] {
            let got = p.evaluate(&nodes, &mut abs);
            assert_eq!(want.map(f64::to_bits), got.map(f64::to_bits), "{nodes:?}");
        }
        if want[1].is_finite() {
            finite += usize::from(want[1] > 0.0);
        } else {
            infinite += 1;
        }
    }
    // Both branches of F2 were taken, not only the easy zero.
    assert!(finite > 100 && infinite > 100, "{finite} {infinite}");
}

#[test]
fn no_zones_leave_f2_as_the_threats_alone_give_it() {
    let threats = cylinders().to_vec();
    let plain = problem(threats.clone());
    let empty = problem(threats.clone()).with_zones(Vec::new());
    let mut rng = stream(12, 0, 0);
    let mut abs = Vec::new();
    for _ in 0..500 {
        let nodes: Vec<Point> = (0..6)
            .map(|_| {
                [
                    rng.random_range(0.0..400.0),
                    rng.random_range(0.0..300.0),
                    rng.random_range(100.0..200.0),
                ]
            })
            .collect();
        let f = plain.evaluate(&nodes, &mut abs);
        assert_eq!(f[1].to_bits(), threat_cost(&abs, &threats, D, S).to_bits());
        assert_eq!(
            threat_and_zone_cost(&abs, &threats, &ZoneSet::default(), D, S).to_bits(),
            f[1].to_bits()
        );
        let g = empty.evaluate(&nodes, &mut abs);
        assert_eq!(f.map(f64::to_bits), g.map(f64::to_bits));
    }
}

#[test]
fn evaluate_counts_a_polygon_zone_over_threats_plus_zones() {
    // Start, one node and goal: segment 1 runs x = 15 five right of the
    // square (0.6), segment 2 along y = 20 past it (0). One threat far away.
    let far = Threat {
        x: 390.0,
        y: 290.0,
        radius: 5.0,
    };
    let mut p = problem(vec![far]).with_zones(vec![ten()]);
    p.start = [15.0, -5.0, 150.0];
    p.goal = [40.0, 20.0, 150.0];
    p.nodes = 1;
    let mut abs = Vec::new();
    let f = p.evaluate(&[[15.0, 20.0, 150.0]], &mut abs);
    near(f[1], 0.6 / 4.0);
}
