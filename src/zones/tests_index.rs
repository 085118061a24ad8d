//! The box tree's checks and gap against the brute-force ones they
//! replace, kept here as the oracles, and the work they save counted.

use super::*;
use rand::Rng;

fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
}

// ---- The indexed validity checks against the brute-force ones they replace ----

/// The sweep over x that [`find_pair`] replaced, kept as the oracle: edges
/// sorted by their smallest x, each tried against every later one that
/// overlaps it along x and y. Also returns the pairs it stepped over.
fn sweep_find_pair(
    edges: &mut [Edge],
    hit: impl Fn(&Edge, &Edge) -> bool,
) -> (Option<(Edge, Edge)>, usize) {
    let lo = |e: &Edge| e.a[0].min(e.b[0]);
    edges.sort_by(|e, f| lo(e).total_cmp(&lo(f)));
    let mut steps = 0;
    for (i, e) in edges.iter().enumerate() {
        let x_hi = e.a[0].max(e.b[0]);
        let (y_lo, y_hi) = (e.a[1].min(e.b[1]), e.a[1].max(e.b[1]));
        for f in &edges[i + 1..] {
            steps += 1;
            if lo(f) > x_hi {
                break;
            }
            if f.a[1].max(f.b[1]) < y_lo || f.a[1].min(f.b[1]) > y_hi {
                continue;
            }
            if hit(e, f) {
                return (Some((*e, *f)), steps);
            }
        }
    }
    (None, steps)
}

/// The old `on_ring`: every edge asked.
fn brute_on_ring(ring: &[[f64; 2]], p: [f64; 2]) -> bool {
    ring.windows(2).any(|w| on_segment(p, w[0], w[1]))
}

/// The old `polygon_problem`, the sweep and the brute-force `on_ring` in
/// place of the indexed ones, word for word otherwise.
fn brute_polygon_problem(rings: &[Vec<[f64; 2]>]) -> Option<(usize, String)> {
    for (r, ring) in rings.iter().enumerate() {
        if ring.len() < 4 {
            return Some((
                r,
                format!(
                    "has {} distinct vertices; a ring needs at least 3",
                    ring.len().saturating_sub(1)
                ),
            ));
        }
        if ring.windows(2).all(|w| cross(ring[0], w[0], w[1]) == 0.0) {
            return Some((r, "has no area (its vertices are on one line)".into()));
        }
    }
    let mut edges: Vec<Edge> = rings
        .iter()
        .enumerate()
        .flat_map(|(r, ring)| {
            ring.windows(2).enumerate().map(move |(k, w)| Edge {
                ring: r,
                index: k,
                a: w[0],
                b: w[1],
            })
        })
        .collect();
    let sides = |r: usize| rings[r].len() - 1;
    let (found, _) = sweep_find_pair(&mut edges, |e, f| {
        if e.ring != f.ring {
            return properly_cross(e.a, e.b, f.a, f.b);
        }
        let (i, j) = (e.index.min(f.index), e.index.max(f.index));
        let m = sides(e.ring);
        if j == i + 1 || (i == 0 && j == m - 1) {
            let (p, q) = if e.b == f.a { (e, f) } else { (f, e) };
            on_segment(p.a, q.a, q.b) || on_segment(q.b, p.a, p.b)
        } else {
            touch(e.a, e.b, f.a, f.b)
        }
    });
    if let Some((e, f)) = found {
        let (e, f) = if (e.ring, e.index) <= (f.ring, f.index) {
            (e, f)
        } else {
            (f, e)
        };
        return Some(if e.ring == f.ring {
            (
                e.ring,
                format!(
                    "crosses itself: edge {} ({:?} to {:?}) meets edge {} ({:?} to {:?})",
                    e.index, e.a, e.b, f.index, f.a, f.b
                ),
            )
        } else {
            (f.ring, format!("crosses ring {}", e.ring))
        });
    }
    let outer = &rings[0];
    for (r, hole) in rings.iter().enumerate().skip(1) {
        let inside = match hole.iter().find(|&&p| !brute_on_ring(outer, p)) {
            Some(p) => ring_contains(outer, p[0], p[1]),
            None => true,
        };
        if !inside {
            return Some((r, "is a hole outside the outer ring".into()));
        }
        if hole.iter().all(|&p| brute_on_ring(outer, p))
            && outer.iter().all(|&p| brute_on_ring(hole, p))
        {
            return Some((r, "is a hole equal to the outer ring".into()));
        }
    }
    None
}

/// A random closed ring of 3 to 9 vertices on a small integer lattice
/// (so that shared vertices, collinear edges and touching rings are
/// common), consecutive repeats dropped as the reader drops them.
fn lattice_ring(rng: &mut impl rand::Rng, span: i32) -> Vec<[f64; 2]> {
    let n = rng.random_range(3..10);
    let mut ring: Vec<[f64; 2]> = Vec::new();
    for _ in 0..n {
        let p = [
            f64::from(rng.random_range(0..=span)),
            f64::from(rng.random_range(0..=span)),
        ];
        if ring.last() != Some(&p) {
            ring.push(p);
        }
    }
    let first = ring[0];
    if ring.last() != Some(&first) {
        ring.push(first);
    }
    ring
}

#[test]
fn the_indexed_polygon_check_decides_as_the_brute_force_one_did() {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(25);
    let (mut valid, mut kinds) = (0, std::collections::BTreeSet::new());
    for case in 0..40_000 {
        let rings: Vec<Vec<[f64; 2]>> = if case % 4 == 0 {
            // A square shell with random holes, so holes inside, outside,
            // touching and equal to it all come up.
            let mut rings = vec![square(0.0, 0.0, 6.0, 6.0)];
            for _ in 0..rng.random_range(1..3) {
                rings.push(if rng.random_range(0..8) == 0 {
                    square(0.0, 0.0, 6.0, 6.0).into_iter().rev().collect()
                } else {
                    lattice_ring(&mut rng, 6)
                });
            }
            rings
        } else {
            (0..rng.random_range(1..3))
                .map(|_| lattice_ring(&mut rng, 4))
                .collect()
        };
        let want = brute_polygon_problem(&rings);
        assert_eq!(polygon_problem(&rings), want, "{rings:?}");
        match &want {
            None => valid += 1,
            Some((_, reason)) => {
                kinds.insert(reason.split(':').next().unwrap_or("").to_string());
            }
        }
    }
    // Both answers, and every kind of refusal, came up many times.
    assert!(valid > 2_000, "{valid} valid");
    for kind in [
        "distinct vertices",
        "no area",
        "crosses itself",
        "crosses ring",
        "hole outside",
        "equal to the outer ring",
    ] {
        assert!(kinds.iter().any(|k| k.contains(kind)), "{kind}: {kinds:?}");
    }
}

#[test]
fn the_indexed_on_ring_agrees_with_asking_every_edge() {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut on = 0;
    for _ in 0..2_000 {
        let ring = lattice_ring(&mut rng, 8);
        let indexed = IndexedRing::new(&ring);
        for _ in 0..20 {
            // Lattice points and half-lattice points, on edges and off.
            let p = [
                f64::from(rng.random_range(0..=16)) / 2.0,
                f64::from(rng.random_range(0..=16)) / 2.0,
            ];
            let want = brute_on_ring(&ring, p);
            assert_eq!(indexed.holds(p), want, "{p:?} {ring:?}");
            on += usize::from(want);
        }
    }
    assert!(on > 1_000, "{on} on a ring");
}

/// A comb of `n` positions (closed) across x from `x0` to `x1`, its teeth
/// stacked in y from `y0` over `h`: every long edge overlaps every other
/// along x, the case that made the sweep over x quadratic.
fn comb(n: usize, x0: f64, x1: f64, y0: f64, h: f64) -> Vec<[f64; 2]> {
    let k = (n - 3) / 4;
    let d = h / (2 * k) as f64;
    let e = x0 + 10.0;
    let mut ring = vec![[x0, y0]];
    for i in 0..k {
        let y = y0 + (2 * i) as f64 * d;
        ring.extend([[x1, y], [x1, y + d], [e, y + d], [e, y + 2.0 * d]]);
    }
    ring.last_mut().unwrap()[0] = x0;
    ring.push([x0, y0]);
    ring
}

#[test]
fn ten_rings_of_ten_thousand_vertices_cost_a_near_linear_number_of_tests() {
    // A rectangle of 10,000 positions around 9 combs of 10,000 each.
    let mut outer = Vec::new();
    for i in 0..2_500 {
        let t = i as f64 / 2_500.0;
        outer.push([1000.0 * t, 0.0]);
    }
    for i in 0..2_500 {
        outer.push([1000.0, 1000.0 * i as f64 / 2_500.0]);
    }
    for i in 0..2_500 {
        outer.push([1000.0 - 1000.0 * i as f64 / 2_500.0, 1000.0]);
    }
    for i in 0..2_499 {
        outer.push([0.0, 1000.0 - 1000.0 * i as f64 / 2_500.0]);
    }
    outer.push(outer[0]);
    let mut rings = vec![outer];
    for j in 0..9 {
        rings.push(comb(10_000, 20.0, 980.0, 20.0 + 106.0 * j as f64, 90.0));
    }
    assert!(rings.iter().all(|r| r.len() <= MAX_RING_VERTICES));
    assert_eq!(polygon_problem(&rings), None, "a valid polygon");
    let edges: Vec<Edge> = rings
        .iter()
        .enumerate()
        .flat_map(|(r, ring)| {
            ring.windows(2).enumerate().map(move |(k, w)| Edge {
                ring: r,
                index: k,
                a: w[0],
                b: w[1],
            })
        })
        .collect();
    let n = edges.len();
    assert!(n > 99_900, "{n} edges");
    let search = find_pair(&edges, |_, _| false);
    assert!(search.pair.is_none());
    // Each edge's box meets its two neighbours' (they share a vertex) and,
    // at a tooth, the short edge joining two long ones: at most 3 pairs an
    // edge. The tree's tests grow as n log n: a query descends its 14
    // levels (log2 of n / 8) along the few paths to the boxes it meets,
    // testing the nodes beside them too: about 130 boxes an edge.
    assert!(
        search.pairs <= 3 * n,
        "{} pairs for {n} edges",
        search.pairs
    );
    assert!(
        search.boxes <= 200 * n,
        "{} boxes for {n} edges",
        search.boxes
    );
    // The sweep over x steps over every pair of long edges of the combs
    // (9 x 2,500 of them): 2.5e8 steps, against the tree's few million.
    let mut few: Vec<Edge> = edges.iter().filter(|e| e.ring <= 2).copied().collect();
    let (none, steps) = sweep_find_pair(&mut few, |_, _| false);
    assert!(none.is_none());
    assert!(steps > 5_000_000, "{steps} steps for 3 rings");
}

/// A star-shaped ring of `n` vertices about `(cx, cy)`, radii in `[r0,
/// r1]`, counter-clockwise (or clockwise for a hole), closed.
fn star(rng: &mut impl rand::Rng, n: usize, c: [f64; 2], r: [f64; 2], ccw: bool) -> Vec<[f64; 2]> {
    let mut ring: Vec<[f64; 2]> = (0..n)
        .map(|j| {
            let t = (j as f64 + rng.random_range(0.0..0.9)) * std::f64::consts::TAU / n as f64;
            let radius = rng.random_range(r[0]..r[1]);
            [c[0] + radius * t.cos(), c[1] + radius * t.sin()]
        })
        .collect();
    if !ccw {
        ring.reverse();
    }
    ring.push(ring[0]);
    ring
}

#[test]
fn the_indexed_gap_is_the_brute_force_gap_to_the_bit() {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2025);
    let (mut zero, mut positive, mut indexed) = (0, 0, 0);
    for case in 0..60 {
        // Far from the origin, as map coordinates are, with holes.
        let c = [500_000.0 + 100.0 * case as f64, 4_000_000.0];
        let n = rng.random_range(20..400);
        let mut rings = vec![star(&mut rng, n, c, [600.0, 1000.0], true)];
        for h in 0..case % 3 {
            let a = h as f64 * 2.1;
            let hc = [c[0] + 300.0 * a.cos(), c[1] + 300.0 * a.sin()];
            let m = rng.random_range(8..200);
            rings.push(star(&mut rng, m, hc, [60.0, 150.0], false));
        }
        if polygon_problem(&rings).is_some() {
            continue;
        }
        let zone = Zone::Polygon {
            rings,
            name: None,
            limits: crate::zones::Limits::NONE,
        };
        let set = ZoneSet::new(vec![zone.clone()]);
        indexed += usize::from(set.indexes[0].is_some());
        for k in 0..400 {
            let end = |rng: &mut rand_chacha::ChaCha8Rng| {
                [
                    c[0] + rng.random_range(-1500.0..1500.0),
                    c[1] + rng.random_range(-1500.0..1500.0),
                    50.0,
                ]
            };
            let a = end(&mut rng);
            // Short and long segments, and points.
            let b = match k % 3 {
                0 => a,
                1 => [
                    a[0] + rng.random_range(-50.0..50.0),
                    a[1] + rng.random_range(-50.0..50.0),
                    60.0,
                ],
                _ => end(&mut rng),
            };
            let want = zone.gap(a, b);
            assert_eq!(
                set.gap(0, a, b).to_bits(),
                want.to_bits(),
                "case {case}: {a:?} {b:?}"
            );
            let p = [a[0], a[1]];
            assert_eq!(
                set.indexes[0].as_ref().map(|i| i.contains(p[0], p[1])),
                Some(zone.contains(p[0], p[1])).filter(|_| set.indexes[0].is_some())
            );
            if want == 0.0 {
                zero += 1;
            } else {
                positive += 1;
            }
        }
    }
    assert!(indexed > 30, "{indexed} indexed polygons");
    assert!(
        zero > 2_000 && positive > 2_000,
        "{zero} zero, {positive} positive"
    );
}
