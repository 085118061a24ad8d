use super::*;

#[test]
fn pyramid_levels_hold_block_extremes_up_to_one_block() {
    // 5 x 3 raster, heights = 10 * row + column.
    let heights: Vec<f32> = (0..15).map(|k| (10 * (k / 5) + k % 5) as f32).collect();
    let p = Pyramid::new(&heights, 5, 3);
    let dims: Vec<(usize, usize)> = p.levels.iter().map(|l| (l.columns, l.rows)).collect();
    assert_eq!(dims, [(3, 2), (2, 1), (1, 1)]);
    let range = |k: usize, q: usize| p.levels[k].range[q];
    // Level 1 block (2, 1) covers column 4, row 2 only.
    assert_eq!(range(0, 3 + 2), [24.0, 24.0]);
    // Block (0, 0) of level 1: columns 0..2, rows 0..2.
    assert_eq!(range(0, 0), [0.0, 11.0]);
    assert_eq!(range(2, 0), [0.0, 24.0]);
}

#[test]
fn slabs_give_the_part_over_a_closed_box() {
    let ray = Ray::new([0.5, 0.5, 0.0], [4.5, 0.5, 4.0]);
    // u from 0 to 4 along v = 0: slab [1, 2] is t in [0.25, 0.5].
    let s = ray.u.slab(1.0, 2.0);
    assert_eq!((s.enter, s.leave), (0.25, 0.5));
    let [l, r] = ray.u.split(s, 1.5);
    assert_eq!(
        (l.enter, l.leave, r.enter, r.leave),
        (0.25, 0.375, 0.375, 0.5)
    );
    // v does not move: its slab is all or nothing, its edge included.
    assert_eq!(ray.v.slab(0.0, 1.0).leave, f64::INFINITY);
    assert!(ray.v.slab(0.5, 1.0).enter > ray.v.slab(0.5, 1.0).leave);
    let [below, above] = ray.v.split(ray.v.slab(-1.0, 1.0), 0.0);
    assert!(below.enter <= below.leave && above.enter <= above.leave);
    // Backwards along u: the halves swap.
    let back = Ray::new([4.5, 0.5, 0.0], [0.5, 0.5, 4.0]);
    let s = back.u.slab(1.0, 2.0);
    assert_eq!((s.enter, s.leave), (0.5, 0.75));
    let [l, r] = back.u.split(s, 1.5);
    assert_eq!(
        (l.enter, l.leave, r.enter, r.leave),
        (0.625, 0.75, 0.5, 0.625)
    );
    assert_eq!(ray.z(0.25), 1.0);
    assert_eq!(ray.z(1.0), 4.0);
}

#[test]
fn march_and_quadtree_reach_the_same_cells() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(12);
    let (c, r) = (70, 45);
    let heights: Vec<f32> = (0..c * r).map(|_| rng.random_range(0.0..30.0)).collect();
    let ground = Heights {
        values: &heights,
        columns: c,
        rows: r,
    };
    let pyramid = Pyramid::new(&heights, c, r);
    let (mut marched, mut fell_back) = (0, 0);
    for _ in 0..5_000 {
        let mut point = || {
            [
                rng.random_range(1.0..c as f64),
                rng.random_range(1.0..r as f64),
                rng.random_range(20.0..60.0),
            ]
        };
        let (a, b) = (point(), point());
        let ray = Ray::new(a, b);
        let extent = (b[0] - a[0]).abs().max((b[1] - a[1]).abs());
        let bits = (u64::BITS - (extent as u64).leading_zeros()) as usize;
        for (levels, dims) in [
            (&pyramid.levels[..], &pyramid.dims[..]),
            (&[][..], &pyramid.dims[..1]),
        ] {
            let walker = Walker {
                dem: ground,
                levels,
                dims,
                ray: &ray,
            };
            let top = levels.len();
            let start = bits.saturating_sub(2).min(top);
            let mut band = BandCheck {
                h_min: 5.0,
                h_max: 40.0,
            };
            let mut cells = Cells::default();
            let mut clearance = SegmentClearance::default();
            let (Some(m), Some(_), Some(_)) = (
                walker.march(start, &mut band),
                walker.march(start, &mut cells),
                walker.march(start, &mut clearance),
            ) else {
                fell_back += 1;
                continue;
            };
            marched += 1;
            let mut all = Cells::default();
            let mut whole = SegmentClearance::default();
            assert_eq!(
                m,
                walker.quadtree(bits.min(top), a, b, &mut band),
                "{a:?} {b:?}"
            );
            walker.quadtree(bits.min(top), a, b, &mut all);
            walker.quadtree(bits.min(top), a, b, &mut whole);
            // The march meets the cells in order along the segment.
            assert!(
                cells.0.windows(2).all(|w| w[0].tb == w[1].ta),
                "{a:?} {b:?}"
            );
            all.0.sort_by(|p, q| p.ta.total_cmp(&q.ta));
            assert_eq!(cells.0, all.0, "{a:?} {b:?}");
            assert_eq!((clearance.min, clearance.max), (whole.min, whole.max));
        }
    }
    assert!(
        marched > 9_000 && fell_back < 10,
        "{marched} marched, {fell_back} fell back"
    );
}
