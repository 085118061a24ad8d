//! Tests of `nmopso::terrain`: reading GeoTIFF DEMs (the two Christmas Island
//! rasters the crate ships in `data/`, small files written here with the tiff
//! encoder, and a tiled deflate fixture made with tifffile), the grid frame,
//! and the data-directory lookup. Expected values come from outside this
//! crate: the data's README, Python tifffile, or the formulas the fixtures
//! were written with.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use nmopso::Error;
use nmopso::terrain::{BUILT_IN_DEMS, Dem, DemSource, locate_with_env};
use tiff::encoder::colortype::{self, ColorType};
use tiff::encoder::{TiffEncoder, TiffValue};
use tiff::tags::Tag;

// ---------------------------------------------------------------------------
// The Christmas Island DEMs in data/

/// Path of a DEM the crate ships.
fn data_dem(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(name)
}

/// The GDAL_NODATA tag of both DEMs, as the README gives it.
const GDAL_NODATA_TEXT: &str = "-3.40282299999999995e+38";

fn read_data(name: &str) -> Dem {
    let path = data_dem(name);
    Dem::read(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn assert_close(actual: f64, expected: f64, tol: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tol,
        "{what}: got {actual}, expected {expected} +- {tol}"
    );
}

#[test]
fn christmas1_metadata_matches_readme() {
    let dem = read_data("ChrismasTerrain.tif");
    assert_eq!((dem.columns(), dem.rows()), (1045, 879));
    assert_eq!(dem.heights().len(), 1045 * 879);
    assert_eq!(dem.pixel_scale(), [5.0, 5.0]);
    // The file stores 566710.0000000009 (seen with tifffile).
    assert_close(dem.tiepoint()[0], 566710.0, 1e-6, "E0");
    assert_close(dem.tiepoint()[1], 8842640.0, 1e-6, "N0");
    assert_eq!(dem.epsg(), Some(28348));
    assert_eq!(dem.nodata(), Some(GDAL_NODATA_TEXT.parse().unwrap()));
    assert_eq!(dem.nodata_cells(), 0);
    assert_close(dem.min_height(), 48.9, 0.1, "min height");
    assert_close(dem.max_height(), 296.0, 0.1, "max height");
    assert!(dem.path().ends_with("ChrismasTerrain.tif"));
}

#[test]
fn christmas2_metadata_matches_readme() {
    let dem = read_data("ChrismasTerrain2.tif");
    assert_eq!((dem.columns(), dem.rows()), (923, 1001));
    assert_eq!(dem.pixel_scale(), [5.0, 5.0]);
    assert_close(dem.tiepoint()[0], 562550.0, 1e-6, "E0");
    assert_close(dem.tiepoint()[1], 8843245.0, 1e-6, "N0");
    assert_eq!(dem.epsg(), Some(28348));
    assert_eq!(dem.nodata(), Some(GDAL_NODATA_TEXT.parse().unwrap()));
    // The README's "53,173 NoData cells" is the number of cells below 0.
    // tifffile 2026.3.3 counts 53,131 cells equal to the NoData value
    // (np.sum(a == np.float32(-3.40282299999999995e+38))) plus 42 valid cells
    // slightly below sea level (-2.205 .. -0.037); all 53,173 read as 0.
    assert_eq!(dem.nodata_cells(), 53_131);
    let zeros = dem.heights().iter().filter(|&&h| h == 0.0).count();
    assert_eq!(zeros, 53_173);
    // The raw minimum is one of those below-sea-level cells (tifffile: -2.2050648).
    assert_close(dem.min_height(), -2.2050648, 1e-5, "min height");
    assert_close(dem.max_height(), 358.4, 0.1, "max height");
}

// Reference heights read with tifffile 2026.3.3 (numpy 2.4.6), row/col 0-based,
// from the original, uncompressed files (the copies in data/ decode to the same
// samples, tests/data.rs):
//   python3 -c "import tifffile; print(repr(tifffile.imread('ChrismasTerrain.tif')[99, 199]))"

#[test]
fn christmas1_heights_match_tifffile() {
    let dem = read_data("ChrismasTerrain.tif");
    let cells: [(usize, usize, f32); 6] = [
        (99, 199, 216.92612), // scenario cell (x=200, y=100)
        (99, 198, 216.57289),
        (799, 799, 166.52745),
        (0, 0, 117.20305),
        (878, 1044, 219.575), // last cell
        (440, 520, 181.33498),
    ];
    for (row, col, expected) in cells {
        assert_eq!(dem.sample(col, row), Some(expected), "row {row} col {col}");
        let at = dem.height_at((col + 1) as f64, (row + 1) as f64);
        assert_eq!(at, f64::from(expected), "height_at for row {row} col {col}");
    }
    assert_eq!(dem.sample(1045, 0), None);
    assert_eq!(dem.sample(0, 879), None);
}

#[test]
fn christmas2_heights_match_tifffile() {
    let dem = read_data("ChrismasTerrain2.tif");
    let cells: [(usize, usize, f32); 4] = [
        (49, 49, 208.1847),
        (0, 0, 174.28561),
        (1000, 922, 94.559456), // last cell
        (500, 461, 295.00156),
    ];
    for (row, col, expected) in cells {
        assert_eq!(dem.sample(col, row), Some(expected), "row {row} col {col}");
        let at = dem.height_at((col + 1) as f64, (row + 1) as f64);
        assert_eq!(at, f64::from(expected), "height_at for row {row} col {col}");
    }
    // tifffile: a[0, 555] == -3.402823e+38 (NoData, the sea) and
    // a[13, 576] == -0.16859159 (valid, below 0): both sanitised to 0.
    assert_eq!(dem.height_at(556.0, 1.0), 0.0);
    assert_eq!(dem.sample(555, 0), Some(0.0));
    assert_eq!(dem.height_at(577.0, 14.0), 0.0);
}

#[test]
fn height_at_rounds_half_away_from_zero() {
    let dem = read_data("ChrismasTerrain.tif");
    // Row 100 (0-based 99): column 200 is 216.92612, column 199 is 216.57289.
    assert_eq!(dem.height_at(199.5, 100.0), f64::from(216.92612_f32));
    assert_eq!(dem.height_at(199.49, 100.0), f64::from(216.57289_f32));
    assert_eq!(dem.height_at(200.49, 99.5), f64::from(216.92612_f32));
    assert_eq!(dem.height_at(200.0, 100.49), f64::from(216.92612_f32));
}

#[test]
fn grid_to_model_maps_cell_centres() {
    let dem = read_data("ChrismasTerrain.tif");
    let (e, n) = dem.grid_to_model(1.0, 1.0);
    assert_close(e, 566712.5, 1e-6, "easting of cell (1, 1)");
    assert_close(n, 8842637.5, 1e-6, "northing of cell (1, 1)");
    // The outer corner of the last cell: 1045 * 5 m east, 879 * 5 m south.
    let (e, n) = dem.grid_to_model(1045.5, 879.5);
    assert_close(e, 566710.0 + 5225.0, 1e-6, "easting of far corner");
    assert_close(n, 8842640.0 - 4395.0, 1e-6, "northing of far corner");
}

#[test]
fn truncated_dem_is_an_error() {
    let bytes = std::fs::read(data_dem("ChrismasTerrain.tif")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("truncated.tif");
    std::fs::write(&path, &bytes[..10_000]).unwrap();
    match Dem::read(&path) {
        Err(Error::Dem { reason, .. }) => {
            assert!(reason.contains("truncated or corrupt"), "{reason}")
        }
        other => panic!("expected Error::Dem, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------
// Small GeoTIFFs written here with the tiff crate's encoder

/// GeoKeyDirectory with ProjectedCSTypeGeoKey 32748 (WGS 84 / UTM zone 48S).
const GEOKEYS_32748: [u16; 12] = [1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 32748];

struct Geo<'a> {
    scale: Option<[f64; 3]>,
    tiepoint: Option<[f64; 6]>,
    geokeys: Option<&'a [u16]>,
    nodata: Option<&'a str>,
}

const GEO: Geo<'static> = Geo {
    scale: Some([2.0, 3.0, 0.0]),
    tiepoint: Some([0.0, 0.0, 0.0, 400000.0, 9000000.0, 0.0]),
    geokeys: Some(&GEOKEYS_32748),
    nodata: None,
};

fn encode<C: ColorType>(columns: u32, rows: u32, data: &[C::Inner], geo: &Geo) -> Vec<u8>
where
    [C::Inner]: TiffValue,
{
    let mut out = Cursor::new(Vec::new());
    let mut tiff = TiffEncoder::new(&mut out).unwrap();
    let mut image = tiff.new_image::<C>(columns, rows).unwrap();
    // Two rows per strip, so readers must stitch several strips.
    image.rows_per_strip(2).unwrap();
    let dir = image.encoder();
    if let Some(scale) = geo.scale {
        dir.write_tag(Tag::ModelPixelScaleTag, &scale[..]).unwrap();
    }
    if let Some(tiepoint) = geo.tiepoint {
        dir.write_tag(Tag::ModelTiepointTag, &tiepoint[..]).unwrap();
    }
    if let Some(keys) = geo.geokeys {
        dir.write_tag(Tag::GeoKeyDirectoryTag, keys).unwrap();
    }
    if let Some(nodata) = geo.nodata {
        dir.write_tag(Tag::GdalNodata, nodata).unwrap();
    }
    image.write_data(data).unwrap();
    out.into_inner()
}

/// Write `bytes` into a fresh temporary directory; keep the guard alive.
fn temp_file(bytes: &[u8]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dem.tif");
    std::fs::write(&path, bytes).unwrap();
    (dir, path)
}

fn read_bytes(bytes: &[u8]) -> nmopso::Result<Dem> {
    let (_dir, path) = temp_file(bytes);
    Dem::read(&path)
}

/// 7 x 5 int16 heights: 10 * row + col - 12, so the first row and a half is negative.
fn int16_heights() -> Vec<i16> {
    (0..5)
        .flat_map(|row| (0..7).map(move |col| 10 * row + col - 12))
        .collect()
}

#[test]
fn int16_geotiff_reads_back() {
    let bytes = encode::<colortype::GrayI16>(7, 5, &int16_heights(), &GEO);
    let dem = read_bytes(&bytes).unwrap();
    assert_eq!((dem.columns(), dem.rows()), (7, 5));
    assert_eq!(dem.epsg(), Some(32748));
    assert_eq!(dem.pixel_scale(), [2.0, 3.0]);
    assert_eq!(dem.tiepoint(), [400000.0, 9000000.0]);
    assert_eq!(dem.nodata(), None);
    assert_eq!(dem.nodata_cells(), 0);
    assert_eq!(dem.min_height(), -12.0);
    assert_eq!(dem.max_height(), 40.0 + 6.0 - 12.0);
    for row in 0..5 {
        for col in 0..7 {
            let raw = 10 * row as i32 + col as i32 - 12;
            let expected = raw.max(0) as f32;
            assert_eq!(dem.sample(col, row), Some(expected), "row {row} col {col}");
        }
    }
    // Grid (x=3, y=2) is 0-based col 2, row 1: 10 + 2 - 12 = 0; (7, 5) is 34.
    assert_eq!(dem.height_at(3.0, 2.0), 0.0);
    assert_eq!(dem.height_at(7.0, 5.0), 34.0);
    assert_eq!(dem.height_at(1.0, 1.0), 0.0);
}

#[test]
fn int16_nodata_is_counted_and_zeroed() {
    let mut heights = int16_heights();
    heights[20] = -32768; // row 2, col 6
    heights[34] = -32768; // last cell
    let geo = Geo {
        nodata: Some("-32768"),
        ..GEO
    };
    let dem = read_bytes(&encode::<colortype::GrayI16>(7, 5, &heights, &geo)).unwrap();
    assert_eq!(dem.nodata(), Some(-32768.0));
    assert_eq!(dem.nodata_cells(), 2);
    assert_eq!(dem.sample(6, 2), Some(0.0));
    assert_eq!(dem.sample(6, 4), Some(0.0));
    // Max over valid cells: the last cell (34) is NoData, so row 4 col 5 = 33.
    assert_eq!(dem.max_height(), 33.0);
    assert_eq!(dem.min_height(), -12.0);
}

#[test]
fn uint16_geotiff_reads_back() {
    let heights: Vec<u16> = (0..12).map(|i| 1000 + 7 * i).collect();
    let dem = read_bytes(&encode::<colortype::Gray16>(4, 3, &heights, &GEO)).unwrap();
    assert_eq!((dem.columns(), dem.rows()), (4, 3));
    assert_eq!(
        dem.heights(),
        heights.iter().map(|&h| f32::from(h)).collect::<Vec<_>>()
    );
    assert_eq!((dem.min_height(), dem.max_height()), (1000.0, 1077.0));
    assert_eq!(dem.epsg(), Some(32748));
}

#[test]
fn float64_geotiff_with_nodata_and_nan() {
    let heights = [12.25, f64::NAN, -9999.0, -0.5, 300.125, 7.0];
    let geo = Geo {
        nodata: Some("  -9999 "),
        ..GEO
    };
    let dem = read_bytes(&encode::<colortype::Gray64Float>(3, 2, &heights, &geo)).unwrap();
    assert_eq!(dem.nodata(), Some(-9999.0));
    assert_eq!(dem.nodata_cells(), 2); // the NaN and the -9999
    assert_eq!(dem.heights(), &[12.25, 0.0, 0.0, 0.0, 300.125, 7.0]);
    assert_eq!((dem.min_height(), dem.max_height()), (-0.5, 300.125));
}

#[test]
fn tiepoint_away_from_origin_is_moved_to_the_corner() {
    // Raster point (2, 1) at model (404, 8999997) with scale 2 x 3: corner is
    // (404 - 2*2, 8999997 + 1*3).
    let geo = Geo {
        tiepoint: Some([2.0, 1.0, 0.0, 404.0, 8999997.0, 0.0]),
        ..GEO
    };
    let dem = read_bytes(&encode::<colortype::GrayI16>(7, 5, &int16_heights(), &geo)).unwrap();
    assert_eq!(dem.tiepoint(), [400.0, 9000000.0]);
}

fn epsg_of(keys: Option<&[u16]>) -> Option<u32> {
    let geo = Geo {
        geokeys: keys,
        ..GEO
    };
    read_bytes(&encode::<colortype::GrayI16>(7, 5, &int16_heights(), &geo))
        .unwrap()
        .epsg()
}

#[test]
fn epsg_is_derived_from_projection_and_datum() {
    // ProjectedCSType user-defined; UTM 48S (16148) with datum GDA94 (6283).
    let gda94 = [
        1, 1, 0, 3, 2050, 0, 1, 6283, 3072, 0, 1, 32767, 3074, 0, 1, 16148,
    ];
    assert_eq!(epsg_of(Some(&gda94)), Some(28348));
    // Same through GeographicTypeGeoKey 4283 (GDA94) and no ProjectedCSType.
    let gda94_gcs = [1, 1, 0, 2, 2048, 0, 1, 4283, 3074, 0, 1, 16148];
    assert_eq!(epsg_of(Some(&gda94_gcs)), Some(28348));
    // WGS 84: UTM 48N (16048) -> 32648, UTM 55S (16155) -> 32755.
    let wgs84_n = [1, 1, 0, 2, 2050, 0, 1, 6326, 3074, 0, 1, 16048];
    assert_eq!(epsg_of(Some(&wgs84_n)), Some(32648));
    let wgs84_s = [1, 1, 0, 2, 2048, 0, 1, 4326, 3074, 0, 1, 16155];
    assert_eq!(epsg_of(Some(&wgs84_s)), Some(32755));
    // Undeterminable: no datum, a non-UTM projection, no keys, a short directory.
    let no_datum = [1, 1, 0, 1, 3074, 0, 1, 16148];
    assert_eq!(epsg_of(Some(&no_datum)), None);
    let not_utm = [1, 1, 0, 2, 2050, 0, 1, 6283, 3074, 0, 1, 17348];
    assert_eq!(epsg_of(Some(&not_utm)), None);
    assert_eq!(epsg_of(None), None);
    // Claims 9 keys but holds 1.
    assert_eq!(epsg_of(Some(&[1, 1, 0, 9, 3072, 0, 1, 28350])), Some(28350));
    assert_eq!(epsg_of(Some(&[1, 1])), None);
}

#[test]
fn missing_georeferencing_is_an_error_naming_the_tag() {
    let heights = int16_heights();
    let no_scale = Geo { scale: None, ..GEO };
    let no_tie = Geo {
        tiepoint: None,
        ..GEO
    };
    for (geo, tag) in [
        (no_scale, "ModelPixelScaleTag"),
        (no_tie, "ModelTiepointTag"),
    ] {
        match read_bytes(&encode::<colortype::GrayI16>(7, 5, &heights, &geo)) {
            Err(Error::Dem { reason, .. }) => assert!(reason.contains(tag), "{reason}"),
            other => panic!("expected Error::Dem naming {tag}, got {other:?}"),
        }
    }
}

#[test]
fn bad_nodata_text_is_an_error() {
    let geo = Geo {
        nodata: Some("none"),
        ..GEO
    };
    match read_bytes(&encode::<colortype::GrayI16>(7, 5, &int16_heights(), &geo)) {
        Err(Error::Dem { reason, .. }) => assert!(reason.contains("GDAL_NODATA"), "{reason}"),
        other => panic!("expected Error::Dem, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------
// The tiled, deflate-compressed fixture (tests/data/README.md says how it was made)

#[test]
fn tiled_deflate_fixture_matches_formula() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tiled_deflate.tif");
    let dem = Dem::read(&path).unwrap();
    assert_eq!((dem.columns(), dem.rows()), (40, 30));
    assert_eq!(dem.pixel_scale(), [2.5, 2.5]);
    // Tiepoint raster (10, 4) = model (500025, 8799990).
    assert_eq!(dem.tiepoint(), [500000.0, 8800000.0]);
    assert_eq!(dem.epsg(), Some(28348));
    assert_eq!(dem.nodata(), Some(-9999.0));
    assert_eq!(dem.nodata_cells(), 1);
    for row in 0..30 {
        for col in 0..40 {
            let expected = if (row, col) == (29, 39) {
                0.0 // the one NoData cell
            } else {
                100.0 + col as f32 + 0.5 * row as f32
            };
            assert_eq!(dem.sample(col, row), Some(expected), "row {row} col {col}");
        }
    }
    assert_eq!(dem.min_height(), 100.0);
    // The highest valid cell is row 28, col 39 (the corner one is NoData).
    assert_eq!(dem.max_height(), 100.0 + 39.0 + 0.5 * 28.0);
}

// ---------------------------------------------------------------------------
// Bad input

fn dem_error(bytes: &[u8]) -> String {
    match read_bytes(bytes) {
        Err(Error::Dem { reason, .. }) => reason,
        other => panic!("expected Error::Dem, got {other:?}"),
    }
}

#[test]
fn not_a_tiff_is_an_error() {
    assert!(dem_error(b"hello").contains("not a TIFF"));
    assert!(dem_error(b"").contains("not a TIFF"));
    // Byte-order mark but magic number 99 instead of 42 (TIFF) or 43 (BigTIFF).
    assert!(dem_error(b"II\x63\x00\x08\x00\x00\x00").contains("not a TIFF"));
    // BigTIFF magic with nothing after it is a TIFF cut short.
    assert!(dem_error(b"II\x2b\x00").contains("truncated"));
}

#[test]
fn every_truncation_of_a_small_geotiff_is_an_error() {
    let bytes = encode::<colortype::GrayI16>(7, 5, &int16_heights(), &GEO);
    assert!(bytes.len() > 100);
    for len in 0..bytes.len() {
        match read_bytes(&bytes[..len]) {
            Err(Error::Dem { .. }) => {}
            other => panic!("prefix of {len} bytes: expected Error::Dem, got {other:?}"),
        }
    }
}

#[test]
fn corrupted_bytes_never_panic() {
    let bytes = encode::<colortype::GrayI16>(7, 5, &int16_heights(), &GEO);
    for i in 0..bytes.len() {
        for value in [0x00, 0x7f, 0xff] {
            let mut corrupt = bytes.clone();
            corrupt[i] = value;
            // Either outcome is fine; what matters is returning at all.
            let _ = read_bytes(&corrupt);
        }
    }
}

#[test]
fn rgb_tiff_is_rejected_for_its_bands() {
    let rgb: Vec<u8> = (0..4 * 3 * 3).map(|i| i as u8).collect();
    let reason = dem_error(&encode::<colortype::RGB8>(4, 3, &rgb, &GEO));
    assert!(reason.contains("has 3 bands"), "{reason}");
}

#[test]
fn missing_file_is_a_read_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("absent.tif");
    match Dem::read(&path) {
        Err(Error::Read { path: p, .. }) => assert_eq!(p, path),
        other => panic!("expected Error::Read, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------
// In-memory DEMs and the grid frame

#[test]
fn from_heights_sanitises_and_clamps() {
    // 3 x 2: row 1 = [1, NaN, -4], row 2 = [-3.4e38, 5, 6].
    let dem = Dem::from_heights(
        3,
        2,
        vec![1.0, f32::NAN, -4.0, -3.4e38, 5.0, 6.0],
        [10.0, 10.0],
        [0.0, 20.0],
    );
    assert_eq!(dem.heights(), &[1.0, 0.0, 0.0, 0.0, 5.0, 6.0]);
    assert_eq!(dem.nodata_cells(), 1);
    assert_eq!(dem.epsg(), None);
    assert_eq!(dem.height_at(1.0, 1.0), 1.0);
    assert_eq!(dem.height_at(3.0, 2.0), 6.0);
    // Out of range clamps to the edge; NaN clamps to 1.
    assert_eq!(dem.height_at(0.0, 0.0), 1.0);
    assert_eq!(dem.height_at(-7.3, 1.0), 1.0);
    assert_eq!(dem.height_at(f64::NAN, f64::NAN), 1.0);
    assert_eq!(dem.height_at(99.0, 99.0), 6.0);
    assert_eq!(dem.height_at(f64::INFINITY, 2.0), 6.0);
    assert_eq!(dem.height_at(2.5, 1.5), 6.0); // rounds to (3, 2)
    assert_eq!(dem.height_at(2.49, 1.5), 5.0); // rounds to (2, 2)
    assert_eq!(dem.height_at(1.4999, 1.4999), 1.0);
    assert_eq!(dem.grid_to_model(1.0, 1.0), (5.0, 15.0));
}

#[test]
fn height_at_agrees_with_f64_round_then_clamp() {
    // Each cell holds its own 1-based column, so height_at reveals the column.
    let n = 50;
    let dem = Dem::from_heights(
        n,
        1,
        (1..=n).map(|c| c as f32).collect(),
        [1.0, 1.0],
        [0.0, 0.0],
    );
    let reference = |x: f64| {
        let r = x.round();
        if r.is_nan() || r < 1.0 {
            1.0
        } else {
            r.min(n as f64)
        }
    };
    let mut xs = vec![
        0.49999999999999994,
        0.5,
        -0.5,
        -0.49,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MAX,
        4503599627370497.0, // 2^52 + 1
        49.5,
        50.5,
        1.5 - f64::EPSILON,
    ];
    xs.extend((-400..=6000).map(|i| f64::from(i) * 0.01));
    xs.extend((1..=50).flat_map(|c| {
        let half = f64::from(c) + 0.5;
        [half, half.next_down(), half.next_up()]
    }));
    for x in xs {
        assert_eq!(dem.height_at(x, 1.0), reference(x), "x = {x:e}");
    }
}

// ---------------------------------------------------------------------------
// locate

#[test]
fn locate_searches_data_dir_then_env_then_scenario_dir() {
    let name = "nmopso-locate-test.tif";
    let dirs: Vec<tempfile::TempDir> = (0..3).map(|_| tempfile::tempdir().unwrap()).collect();
    for d in &dirs {
        std::fs::write(d.path().join(name), b"x").unwrap();
    }
    let [data, env, scenario] = [0, 1, 2].map(|i| Some(dirs[i].path()));
    let found = |expected: usize| {
        let got = locate_with_env(name, data, env, scenario).unwrap();
        assert_eq!(got, DemSource::File(dirs[expected].path().join(name)));
    };
    found(0);
    std::fs::remove_file(dirs[0].path().join(name)).unwrap();
    found(1);
    std::fs::remove_file(dirs[1].path().join(name)).unwrap();
    found(2);
    // A directory of that name is not a file.
    std::fs::remove_file(dirs[2].path().join(name)).unwrap();
    std::fs::create_dir(dirs[2].path().join(name)).unwrap();
    assert!(locate_with_env(name, data, env, scenario).is_err());
}

#[test]
fn locate_skips_absent_directories() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("only-here.tif"), b"x").unwrap();
    let got = locate_with_env("only-here.tif", None, None, Some(dir.path())).unwrap();
    assert_eq!(got, DemSource::File(dir.path().join("only-here.tif")));
}

#[test]
fn locate_uses_an_absolute_name_directly() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("abs.tif");
    std::fs::write(&path, b"x").unwrap();
    let other = tempfile::tempdir().unwrap();
    let got = locate_with_env(path.to_str().unwrap(), Some(other.path()), None, None).unwrap();
    assert_eq!(got, DemSource::File(path));
}

#[test]
fn locate_does_not_turn_a_missing_absolute_path_into_a_built_in() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ChrismasTerrain.tif");
    let err = locate_with_env(path.to_str().unwrap(), None, None, None).unwrap_err();
    let Error::DemNotFound {
        searched, built_in, ..
    } = &err
    else {
        panic!("expected Error::DemNotFound, got {err:?}");
    };
    assert_eq!(searched, &[path]);
    assert!(built_in.is_empty());
    assert!(!err.to_string().contains("built into"), "{err}");
}

#[test]
fn locate_failure_lists_every_directory_and_the_built_in_copies() {
    let name = "no-such-dem-anywhere.tif";
    let [a, b, c] = [0, 1, 2].map(|_| tempfile::tempdir().unwrap());
    let err = locate_with_env(name, Some(a.path()), Some(b.path()), Some(c.path())).unwrap_err();
    let Error::DemNotFound {
        name: n,
        searched,
        built_in,
    } = &err
    else {
        panic!("expected Error::DemNotFound, got {err:?}");
    };
    assert_eq!(n, name);
    let expected = [
        a.path().join(name),
        b.path().join(name),
        c.path().join(name),
        Path::new("./data").join(name),
    ];
    assert_eq!(searched, &expected);
    assert_eq!(built_in, &BUILT_IN_DEMS);
    let message = err.to_string();
    for place in &expected {
        assert!(message.contains(&place.display().to_string()), "{message}");
    }
    assert!(
        message.ends_with(
            "./data/no-such-dem-anywhere.tif, \
             built into the binary: ChrismasTerrain.tif, ChrismasTerrain2.tif, ChristmasGeo.tif"
        ),
        "{message}"
    );
    assert!(!message.contains("shared"), "{message}");
}

#[test]
fn locate_only_falls_back_to_the_built_in_names_as_given() {
    let empty = tempfile::tempdir().unwrap();
    let e = Some(empty.path());
    // Another spelling or a path with a directory is not a built-in copy.
    for name in [
        "chrismasterrain.tif",
        "sub/ChrismasTerrain.tif",
        "ChristmasTerrain.tif",
    ] {
        match locate_with_env(name, e, e, e) {
            Err(Error::DemNotFound { .. }) => {}
            other => panic!("{name}: expected Error::DemNotFound, got {other:?}"),
        }
    }
}

#[test]
fn built_in_source_reads_the_embedded_copy() {
    let source = DemSource::BuiltIn("ChrismasTerrain.tif");
    assert_eq!(source.path(), Path::new("built-in:ChrismasTerrain.tif"));
    let built_in = source.read().unwrap();
    let file = Dem::read(&data_dem("ChrismasTerrain.tif")).unwrap();
    assert_eq!(built_in.heights(), file.heights());
    assert_eq!(built_in.path(), Path::new("built-in:ChrismasTerrain.tif"));
    assert_eq!(built_in.name(), file.name());
}

#[test]
fn built_in_source_of_another_name_is_an_error() {
    let source = DemSource::BuiltIn("NoSuchTerrain.tif");
    for result in [
        source.read().map(|_| ()),
        source.raw_sample_bytes().map(|_| ()),
    ] {
        match result {
            Err(Error::Dem { path, reason }) => {
                assert_eq!(path, Path::new("built-in:NoSuchTerrain.tif"));
                assert!(
                    reason.contains("no DEM of that name is built into"),
                    "{reason}"
                );
                assert!(reason.contains("ChrismasTerrain2.tif"), "{reason}");
            }
            other => panic!("expected Error::Dem, got {other:?}"),
        }
    }
}
