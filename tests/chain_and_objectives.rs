//! The navigation chain and the objectives F1..F4 on small hand-made paths.
//! Every expected value is worked out by hand in the comment beside it.

use nmopso::path::{Bounds, Encoding, NavEncoding, Point, segment_limits};
use nmopso::problem::{
    Frame, Problem, Spec, Terrain, Threat, altitude_cost, distance_to_segment, max_turn_and_climb,
    path_length_cost, smoothness_cost, threat_cost,
};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_6, PI};

const WIDE: Bounds = Bounds {
    x: [-1e6, 1e6],
    y: [-1e6, 1e6],
    h: [-1e6, 1e6],
};

fn decode(enc: &NavEncoding, nav: &[[f64; 3]]) -> Vec<Point> {
    let x: Vec<f64> = nav.iter().flatten().copied().collect();
    let mut out = vec![[0.0; 3]; nav.len()];
    enc.decode(&x, &mut out);
    out
}

fn assert_close(a: Point, b: Point) {
    for i in 0..3 {
        assert!((a[i] - b[i]).abs() < 1e-9, "{a:?} != {b:?}");
    }
}

#[test]
fn zero_angles_put_nodes_on_the_start_goal_line_at_cumulative_lengths() {
    // Direction (3, 4, 12) has length 13: a node at cumulative length s sits
    // at start + s (3, 4, 12) / 13.
    let start = [1.0, 2.0, 3.0];
    let goal = [1.0 + 30.0, 2.0 + 40.0, 3.0 + 120.0];
    let enc = NavEncoding::new(start, goal, 3, WIDE, FRAC_PI_4, FRAC_PI_4);
    let nodes = decode(&enc, &[[13.0, 0.0, 0.0], [26.0, 0.0, 0.0], [6.5, 0.0, 0.0]]);
    assert_close(nodes[0], [4.0, 6.0, 15.0]); // s = 13
    assert_close(nodes[1], [10.0, 14.0, 39.0]); // s = 39
    assert_close(nodes[2], [11.5, 16.0, 45.0]); // s = 45.5
}

#[test]
fn a_ninety_degree_left_turn_then_a_right_turn() {
    // Facing +x; turning +90 degrees (counter-clockwise from above) faces +y.
    let enc = NavEncoding::new([0.0; 3], [100.0, 0.0, 0.0], 3, WIDE, FRAC_PI_4, FRAC_PI_4);
    let nodes = decode(
        &enc,
        &[
            [10.0, 0.0, FRAC_PI_2],
            [10.0, 0.0, 0.0],
            [10.0, 0.0, -FRAC_PI_2],
        ],
    );
    assert_close(nodes[0], [0.0, 10.0, 0.0]);
    assert_close(nodes[1], [0.0, 20.0, 0.0]);
    assert_close(nodes[2], [10.0, 20.0, 0.0]); // back to +x
}

#[test]
fn a_climb_is_relative_to_the_previous_segment() {
    // Climb 30 degrees: (10 cos 30, 0, 10 sin 30) = (8.660.., 0, 5); then
    // -30 relative levels off: + (10, 0, 0).
    let enc = NavEncoding::new([0.0; 3], [100.0, 0.0, 0.0], 3, WIDE, FRAC_PI_4, FRAC_PI_4);
    let c = 10.0 * FRAC_PI_6.cos();
    let nodes = decode(
        &enc,
        &[
            [10.0, FRAC_PI_6, 0.0],
            [10.0, -FRAC_PI_6, 0.0],
            [10.0, 0.0, FRAC_PI_2],
        ],
    );
    assert_close(nodes[0], [c, 0.0, 5.0]);
    assert_close(nodes[1], [c + 10.0, 0.0, 5.0]);
    // A level 90-degree turn from +x faces +y.
    assert_close(nodes[2], [c + 10.0, 10.0, 5.0]);
}

#[test]
fn the_start_frame_is_pitched_towards_the_goal() {
    // Goal 100 ahead and 100 up: pitch 45 degrees, so a zero-angle segment of
    // length sqrt(2) rises by 1 and advances by 1.
    let enc = NavEncoding::new([0.0; 3], [100.0, 0.0, 100.0], 1, WIDE, FRAC_PI_4, FRAC_PI_4);
    let nodes = decode(&enc, &[[2f64.sqrt(), 0.0, 0.0]]);
    assert_close(nodes[0], [1.0, 0.0, 1.0]);
}

#[test]
fn the_clamp_changes_the_node_but_not_the_chain() {
    // Start at h = 150 facing +x, band [100, 200]. Climb 45 degrees over 100:
    // unclamped (70.71, 0, 220.71), reported h clamped to 200. Then pitch
    // -90 relative (now 45 degrees down) over 100: unclamped chain gives
    // (141.42, 0, 150.0); a chain continued from the clamped node would give
    // h = 200 - 70.71 = 129.29.
    let bounds = Bounds {
        x: [0.0, 1000.0],
        y: [-50.0, 50.0],
        h: [100.0, 200.0],
    };
    let enc = NavEncoding::new(
        [0.0, 0.0, 150.0],
        [1000.0, 0.0, 150.0],
        2,
        bounds,
        FRAC_PI_4,
        FRAC_PI_4,
    );
    let d = 100.0 * FRAC_PI_4.cos();
    let nodes = decode(&enc, &[[100.0, FRAC_PI_4, 0.0], [100.0, -FRAC_PI_2, 0.0]]);
    assert_close(nodes[0], [d, 0.0, 200.0]);
    assert_close(nodes[1], [2.0 * d, 0.0, 150.0]);

    // The map clamps x and y the same way. Map [0, 50] x [-5, 5]: 100 ahead
    // reaches (100, 0), reported (50, 0); turning back (psi = pi) for 70
    // reaches (30, 0), which a chain continued from the clamped x = 50 would
    // have put at -20, reported 0; a right turn (now facing +y) for 10
    // reaches (30, 10), reported (30, 5).
    let map = Bounds {
        x: [0.0, 50.0],
        y: [-5.0, 5.0],
        h: [100.0, 200.0],
    };
    let enc = NavEncoding::new(
        [0.0, 0.0, 150.0],
        [1000.0, 0.0, 150.0],
        3,
        map,
        FRAC_PI_4,
        FRAC_PI_4,
    );
    let nodes = decode(
        &enc,
        &[[100.0, 0.0, 0.0], [70.0, 0.0, PI], [10.0, 0.0, -FRAC_PI_2]],
    );
    assert_close(nodes[0], [50.0, 0.0, 150.0]);
    assert_close(nodes[1], [30.0, 0.0, 150.0]);
    assert_close(nodes[2], [30.0, 5.0, 150.0]);
}

#[test]
fn bounds_follow_the_spec() {
    // |goal - start| = |(30, 40, 0)| = 50; n = 5: r_max = 3 * 50 / 5 = 30, r_min = 30 / 9.
    let [r_min, r_max] = segment_limits([0.0, 0.0, 10.0], [30.0, 40.0, 10.0], 5);
    assert!((r_max - 30.0).abs() < 1e-12);
    assert!((r_min - 30.0 / 9.0).abs() < 1e-12);
    let enc = NavEncoding::new([0.0, 0.0, 10.0], [30.0, 40.0, 10.0], 5, WIDE, 0.5, 0.7);
    assert_eq!(enc.dim(), 15);
    assert_eq!(&enc.lower()[..3], &[30.0 / 9.0, -0.5, -0.7]);
    assert_eq!(&enc.upper()[..3], &[30.0, 0.5, 0.7]);
}

#[test]
fn f1_is_one_minus_direct_over_travelled() {
    // Legs 5 and 5 (3-4-5 triangles), direct 6: F1 = 1 - 6/10 = 0.4.
    let abs = [[0.0, 0.0, 0.0], [3.0, 4.0, 0.0], [6.0, 0.0, 0.0]];
    assert!((path_length_cost(&abs, 1.0) - 0.4).abs() < 1e-12);
    // A straight path costs nothing.
    let straight = [[0.0; 3], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]];
    assert!(path_length_cost(&straight, 0.1).abs() < 1e-12);
    // A leg of 5 below r_min = 5.5 is infeasible; exactly r_min is not.
    assert_eq!(path_length_cost(&abs, 5.5), f64::INFINITY);
    assert!(path_length_cost(&abs, 5.0).is_finite());
    // A zero-length segment is shorter than any positive r_min.
    let repeated = [[0.0; 3], [0.0; 3], [1.0, 0.0, 0.0]];
    assert_eq!(path_length_cost(&repeated, 0.1), f64::INFINITY);
}

#[test]
fn distance_is_to_the_segment_not_the_line() {
    // (20, 0) is on the line through (-10, 0)-(10, 0) but 10 from the segment.
    assert!(
        (distance_to_segment(20.0, 0.0, [-10.0, 0.0, 0.0], [10.0, 0.0, 0.0]) - 10.0).abs() < 1e-12
    );
    assert!(
        (distance_to_segment(0.0, 5.0, [-10.0, 0.0, 0.0], [10.0, 0.0, 0.0]) - 5.0).abs() < 1e-12
    );
    // A degenerate segment is a point: distance to (3, 4) from the origin is 5.
    assert!((distance_to_segment(3.0, 4.0, [0.0; 3], [0.0; 3]) - 5.0).abs() < 1e-12);
}

#[test]
fn f2_averages_danger_over_segments_and_threats() {
    // D = 1, S = 10, threat radius 2 at (0, 5): collision below 3, safe from 13.
    let threat = [Threat {
        x: 0.0,
        y: 5.0,
        radius: 2.0,
    }];
    // Segment 1 (-10,0)-(10,0): d = 5 -> 1 - (5 - 3)/10 = 0.8.
    // Segment 2 (10,0)-(10,20): d = 10 -> 1 - 7/10 = 0.3. F2 = 1.1 / 2 = 0.55.
    let abs = [[-10.0, 0.0, 50.0], [10.0, 0.0, 60.0], [10.0, 20.0, 70.0]];
    assert!((threat_cost(&abs, &threat, 1.0, 10.0) - 0.55).abs() < 1e-12);
    // Adding a far threat doubles K: (0.8 + 0.3 + 0 + 0) / 4 = 0.275.
    let two = [
        threat[0],
        Threat {
            x: 500.0,
            y: 500.0,
            radius: 1.0,
        },
    ];
    assert!((threat_cost(&abs, &two, 1.0, 10.0) - 0.275).abs() < 1e-12);
    // d = 13 exactly is safe; d = 3 exactly collides.
    let at_safe = [Threat {
        x: 0.0,
        y: 13.0,
        radius: 2.0,
    }];
    assert_eq!(threat_cost(&abs[..2], &at_safe, 1.0, 10.0), 0.0);
    let at_collision = [Threat {
        x: 0.0,
        y: 3.0,
        radius: 2.0,
    }];
    assert_eq!(
        threat_cost(&abs[..2], &at_collision, 1.0, 10.0),
        f64::INFINITY
    );
    // No threats: 0.
    assert_eq!(threat_cost(&abs, &[], 1.0, 10.0), 0.0);
}

#[test]
fn f3_measures_distance_from_the_middle_of_the_band() {
    // Band [100, 200], middle 150: 150 -> 0, 100 -> 1, 200 -> 1, 175 -> 0.5.
    let h = [150.0, 100.0, 200.0, 175.0];
    assert!((altitude_cost(h.into_iter(), 100.0, 200.0) - 2.5 / 4.0).abs() < 1e-12);
    assert_eq!(
        altitude_cost([150.0, 99.9].into_iter(), 100.0, 200.0),
        f64::INFINITY
    );
    assert_eq!(
        altitude_cost([200.1].into_iter(), 100.0, 200.0),
        f64::INFINITY
    );
}

#[test]
fn f4_averages_turn_angles_over_pi() {
    // Two right angles at the two interior points: (pi/2 + pi/2) / (2 pi) = 0.5.
    let zigzag = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [2.0, 1.0, 0.0],
    ];
    assert!((smoothness_cost(&zigzag) - 0.5).abs() < 1e-12);
    // A 45 degree climb and back to level: (pi/4 + pi/4) / (2 pi) = 0.25.
    let climb = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [2.0, 0.0, 1.0],
        [3.0, 0.0, 1.0],
    ];
    assert!((smoothness_cost(&climb) - (FRAC_PI_4 + FRAC_PI_4) / (2.0 * PI)).abs() < 1e-12);
}

#[test]
fn f4_skips_zero_length_segments() {
    // Segments (1,0,0), 0, (0,1,0). At P1 the outgoing segment is zero, so
    // the next non-zero one (0,1,0) is used: 90 degrees. At P2 the incoming
    // one is zero, so the previous (1,0,0) is used: 90 degrees. F4 = 0.5.
    let abs = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    assert!((smoothness_cost(&abs) - 0.5).abs() < 1e-12);
    // All points equal: nothing turns.
    assert_eq!(smoothness_cost(&[[1.0; 3]; 4]), 0.0);
}

#[test]
fn evaluate_combines_the_four_on_flat_ground() {
    // Flat ground at 7 m: z_abs = h + 7 everywhere. Start (0,0,10), goal
    // (40,0,10), one interior node (20, 15, 10): legs 25 and 25 (15-20-25), direct 40.
    let bounds = Bounds {
        x: [0.0, 100.0],
        y: [-50.0, 50.0],
        h: [5.0, 15.0],
    };
    let problem = Problem::new(Spec {
        name: "t".into(),
        frame: Frame::Local,
        terrain: Terrain::Flat(7.0),
        threats: vec![Threat {
            x: 20.0,
            y: -10.0,
            radius: 2.0,
        }],
        start: [0.0, 0.0, 10.0],
        goal: [40.0, 0.0, 10.0],
        bounds,
        nodes: 1,
        uav_size: 1.0,
        danger_distance: 10.0,
    });
    // r_max = 3 * 40 / 1 = 120, r_min = 13.33: both legs are longer.
    let mut abs = Vec::new();
    let f = problem.evaluate(&[[20.0, 15.0, 10.0]], &mut abs);
    assert_eq!(abs[0], [0.0, 0.0, 17.0]);
    // F1 = 1 - 40 / 50 = 0.2.
    assert!((f[0] - 0.2).abs() < 1e-12);
    // Threat at (20, -10): distance to leg 1 (0,0)-(20,15) is |15*20 - 20*(-10)| / 25 = 500/25 = 20,
    // the same to leg 2 by symmetry; both beyond 1 + 2 + 10 = 13, so F2 = 0.
    assert_eq!(f[1], 0.0);
    // F3: h = 10 is the middle of [5, 15]: 0.
    assert_eq!(f[2], 0.0);
    // F4: the legs turn by 2 atan(15/20) = 73.74 degrees; / 180.
    assert!((f[3] - 2.0 * (15.0f64 / 20.0).atan() / PI).abs() < 1e-12);
}

#[test]
fn max_turn_and_climb_cover_the_last_leg() {
    // A level leg, then at the last interior point a 90 degree turn onto a
    // climbing last leg.
    let pts = [
        [0.0, 0.0, 0.0],
        [10.0, 0.0, 0.0],
        [10.0, 10.0, 10.0 * 2f64.sqrt()],
    ];
    let (turn, climb) = max_turn_and_climb(&pts);
    assert!((turn - 90.0).abs() < 1e-9);
    // The last leg's horizontal length is 10 and rise 14.14: atan(sqrt 2) = 54.74 degrees.
    assert!((climb - 2f64.sqrt().atan().to_degrees()).abs() < 1e-9);
    // Heading wraps: from 170 to -170 degrees is a 20 degree turn, not 340.
    let a = 170f64.to_radians();
    let b = (-170f64).to_radians();
    let wrap = [
        [0.0; 3],
        [a.cos(), a.sin(), 0.0],
        [a.cos() + b.cos(), a.sin() + b.sin(), 0.0],
    ];
    assert!((max_turn_and_climb(&wrap).0 - 20.0).abs() < 1e-9);
}

#[test]
fn a_long_chain_of_equal_turns_then_of_equal_climbs_walks_a_polygon() {
    // 40 nodes, more than one batch of the decoder's sines and cosines.
    // Turning by a = pi/10 at every node, segments of length 1 from the
    // origin facing +x: segment j (1-based) heads j a, so node k is at
    // (sum cos(j a), sum sin(j a)) over j = 1..k: a regular 20-gon, walked
    // twice, back at the origin after node 20 and node 40.
    let n = 40;
    let a = PI / 10.0;
    let enc = NavEncoding::new([0.0; 3], [100.0, 0.0, 0.0], n, WIDE, FRAC_PI_4, FRAC_PI_4);
    let nodes = decode(&enc, &vec![[1.0, 0.0, a]; n]);
    let (mut x, mut y) = (0.0, 0.0);
    for (k, node) in nodes.iter().enumerate() {
        let heading = (k + 1) as f64 * a;
        x += heading.cos();
        y += heading.sin();
        assert_close(*node, [x, y, 0.0]);
    }
    assert_close(nodes[19], [0.0; 3]);
    assert_close(nodes[39], [0.0; 3]);

    // The same with climbs of a / 2 in the vertical plane through x: a
    // 40-gon in (x, z), once round.
    let nodes = decode(&enc, &vec![[1.0, a / 2.0, 0.0]; n]);
    let (mut x, mut z) = (0.0, 0.0);
    for (k, node) in nodes.iter().enumerate() {
        let pitch = (k + 1) as f64 * a / 2.0;
        x += pitch.cos();
        z += pitch.sin();
        assert_close(*node, [x, 0.0, z]);
    }
    assert_close(nodes[39], [0.0; 3]);
}
