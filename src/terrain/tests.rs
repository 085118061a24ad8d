use super::sanitise::sanitise_f32;
use super::*;

#[test]
fn the_float32_loop_sanitises_as_the_general_one() {
    let nodata = -3.402_823e38_f32;
    let samples = [
        12.5,
        nodata,
        f32::NAN,
        -2.25,
        -0.0,
        0.0,
        358.45,
        1e-40,
        48.92,
        -1.0e30,
    ];
    let fast = sanitise_f32(samples.to_vec(), Some(nodata));
    let general = sanitise(samples.iter().map(|&s| (f64::from(s), s == nodata)));
    let bits = |h: &[f32]| h.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&fast.heights), bits(&general.heights));
    // By hand: NoData and NaN are 2 cells; the range is over the rest,
    // the negatives included; they become 0 like the missing cells.
    assert_eq!((fast.nodata_cells, general.nodata_cells), (2, 2));
    assert_eq!(
        (fast.min_height, fast.max_height),
        (-1.0e30_f32 as f64, 358.45_f32 as f64)
    );
    assert_eq!(
        (fast.min_height, fast.max_height),
        (general.min_height, general.max_height)
    );
    assert_eq!(bits(&fast.heights[..4]), bits(&[12.5, 0.0, 0.0, 0.0]));
    // Nothing valid: a range of 0 .. 0 in both.
    let empty = sanitise_f32(vec![f32::NAN, nodata], Some(nodata));
    assert_eq!(
        (empty.min_height, empty.max_height, empty.nodata_cells),
        (0.0, 0.0, 2)
    );
}

/// A built-in DEM read whole borrows its heights from the binary (no
/// copy), on x86_64 where the alignment is always right. That they
/// equal the TIFF's decoded at run time is `tests/data.rs`'s check.
#[cfg(target_arch = "x86_64")]
#[test]
fn a_built_in_dem_read_whole_borrows_its_heights() {
    for name in BUILT_IN_DEMS {
        let dem = DemSource::BuiltIn(name).read().unwrap();
        assert!(matches!(dem.heights, Cow::Borrowed(_)), "{name}");
        let window = Window {
            col0: 1,
            row0: 2,
            columns: 3,
            rows: 4,
        };
        let part = DemSource::BuiltIn(name).read_window(window).unwrap();
        assert!(matches!(part.heights, Cow::Owned(_)), "{name}");
    }
}

/// A window of a file that is a built-in DEM byte for byte comes from the
/// built-in samples; the same bytes with one more byte after them (still
/// the same TIFF) are decoded tile by tile. Both give the same window, and
/// the file's path and name.
#[test]
fn a_window_of_a_built_in_copy_is_the_files_decoded_window() {
    let dir = std::env::temp_dir().join(format!("nmopso-builtin-window-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let window = Window {
        col0: 37,
        row0: 101,
        columns: 250,
        rows: 180,
    };
    for name in BUILT_IN_DEMS {
        let bytes = built_in_dem(name).unwrap();
        let (same, longer) = (dir.join(name), dir.join(format!("longer-{name}")));
        std::fs::write(&same, bytes).unwrap();
        std::fs::write(&longer, [bytes, &[0u8]].concat()).unwrap();
        assert_eq!(same_as_built_in(&same).unwrap(), built_in_index(name));
        assert_eq!(same_as_built_in(&longer).unwrap(), None);
        let a = DemSource::File(same.clone()).read_window(window).unwrap();
        let b = DemSource::File(longer).read_window(window).unwrap();
        assert_eq!(a.heights, b.heights, "{name}");
        assert_eq!(
            (a.min_height, a.max_height, a.nodata_cells),
            (b.min_height, b.max_height, b.nodata_cells),
            "{name}"
        );
        assert_eq!((a.path.as_path(), a.name.as_str()), (same.as_path(), name));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `grid_index` is the plain formula its doc gives, for every kind of
/// coordinate: in range, outside, halves, huge, infinite and NaN.
#[test]
fn grid_index_is_round_clamp_subtract() {
    let reference = |v: f64, n: usize| ((v + 0.5) as usize).min(n).max(1) - 1;
    let mut values = vec![
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MAX,
        f64::MIN,
        -0.0,
        0.0,
        0.49999999999999994,
        0.5,
        1.5,
        2.5,
        4503599627370497.0,
        1e300,
    ];
    let mut rng = <rand::rngs::StdRng as rand::SeedableRng>::seed_from_u64(7);
    for _ in 0..20_000 {
        // Values over -10..1100, halves included.
        let v: f64 = rand::Rng::random_range(&mut rng, -10.0..1100.0);
        values.extend([v, (2.0 * v).round() / 2.0]);
    }
    for n in [0, 1, 2, 879, 1045] {
        for &v in &values {
            assert_eq!(grid_index(v, n), reference(v, n), "{v} {n}");
        }
    }
}

// The walk held to every cell: `Dem`'s own segment checks, which call
// `clearance::walk`, against a brute-force pass over the cells.
/// Every cell of `dem` whose closed square the segment meets, by brute
/// force: the segment clipped against each cell on its own.
fn brute_force(dem: &Dem, a: [f64; 3], b: [f64; 3]) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    let (c, r) = (dem.columns(), dem.rows());
    for row in 0..r {
        for col in 0..c {
            // Cell coordinates and the crossing formula of the walk, so
            // that corners touched exactly agree to the bit.
            let lo = |i: usize| if i == 0 { f64::NEG_INFINITY } else { i as f64 };
            let hi = |i: usize, n: usize| {
                if i + 1 == n {
                    f64::INFINITY
                } else {
                    i as f64 + 1.0
                }
            };
            let mut t = (0.0f64, 1.0f64);
            let mut inside = true;
            for (p, q, l, h) in [
                (a[0], b[0], lo(col), hi(col, c)),
                (a[1], b[1], lo(row), hi(row, r)),
            ] {
                let (p, q) = (p - 0.5, q - 0.5);
                if p == q {
                    inside &= l <= p && p <= h;
                } else {
                    let inv = 1.0 / (q - p);
                    let (s0, s1) = ((l - p) * inv, (h - p) * inv);
                    t = (t.0.max(s0.min(s1)), t.1.min(s0.max(s1)));
                }
            }
            if inside && t.0 <= t.1 {
                let ground = f64::from(dem.sample(col, row).unwrap());
                out.push((t.0, t.1, ground));
            }
        }
    }
    out
}

#[test]
fn the_pyramid_walk_decides_as_every_cell_would() {
    use rand::Rng;
    let mut rng = <rand::rngs::StdRng as rand::SeedableRng>::seed_from_u64(11);
    let (c, r) = (37, 29);
    // Rolling ground with a few spikes.
    let heights: Vec<f32> = (0..c * r)
        .map(|k| {
            let (x, y) = ((k % c) as f32, (k / c) as f32);
            let spike = if rng.random_bool(0.03) { 40.0 } else { 0.0 };
            50.0 + 20.0 * (x / 6.0).sin() * (y / 5.0).cos() + spike
        })
        .collect();
    let dem = Dem::from_heights(c, r, heights, [5.0, 5.0], [0.0, 0.0]);
    let (mut passed, mut failed) = (0, 0);
    for n in 0..20_000 {
        let point = |rng: &mut rand::rngs::StdRng| {
            let (x, y) = if n % 5 == 0 {
                // On cell boundaries and centres, and axis-parallel runs.
                (
                    f64::from(rng.random_range(2..2 * c as i32)) / 2.0,
                    f64::from(rng.random_range(2..2 * r as i32)) / 2.0,
                )
            } else {
                (
                    rng.random_range(0.0..c as f64 + 1.5),
                    rng.random_range(0.0..r as f64 + 1.5),
                )
            };
            [x, y, rng.random_range(40.0..140.0)]
        };
        let a = point(&mut rng);
        let mut b = point(&mut rng);
        if n % 7 == 0 {
            b[0] = a[0];
        }
        if n % 11 == 0 {
            b[1] = a[1];
        }
        let cells = brute_force(&dem, a, b);
        let z = |t: f64| (1.0 - t) * a[2] + t * b[2];
        let (h_min, h_max) = (rng.random_range(0.0..30.0), rng.random_range(40.0..90.0));
        let expected = cells
            .iter()
            .all(|&(ta, tb, g)| z(ta).min(z(tb)) >= g + h_min && z(ta).max(z(tb)) <= g + h_max);
        assert_eq!(
            dem.segment_in_band(a, b, h_min, h_max),
            expected,
            "{a:?} {b:?} {h_min} {h_max}"
        );
        if expected {
            passed += 1;
        } else {
            failed += 1;
        }
        let low = cells
            .iter()
            .map(|&(ta, tb, g)| (z(ta) - g).min(z(tb) - g))
            .fold(f64::INFINITY, f64::min);
        let high = cells
            .iter()
            .map(|&(ta, tb, g)| (z(ta) - g).max(z(tb) - g))
            .fold(f64::NEG_INFINITY, f64::max);
        let got = dem.segment_clearance(a, b);
        assert!(
            (got.min - low).abs() < 1e-9 && (got.max - high).abs() < 1e-9,
            "{got:?} vs {low} {high}"
        );
        let steps = dem.cells_under(a, b);
        assert_eq!(steps.len(), cells.len(), "{a:?} {b:?}");
    }
    assert!(
        passed > 1000 && failed > 1000,
        "{passed} passed, {failed} failed"
    );
}
