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
