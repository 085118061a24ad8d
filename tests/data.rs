//! The DEMs the crate ships (`data/`, built into the binary): that the crate's
//! own reader decodes them to exactly the samples of the authors' originals,
//! and that the built-in scenarios run from an installed binary with no data
//! directory anywhere.
//!
//! The expected checksums are the ones `data/README.md` records, computed from
//! the original, uncompressed files with numpy and with GDAL (not with this
//! crate); the tests also check that the README still says so.

use std::path::{Path, PathBuf};
use std::process::Command;

use nmopso::terrain::{BUILT_IN_DEMS, DemSource, Window, built_in_dem, locate_with_env};
use sha2::{Digest, Sha256};

/// What `data/README.md` records of a shipped DEM.
struct Shipped {
    name: &'static str,
    /// sha256 of the decoded samples, little-endian float32, row-major.
    samples_sha256: &'static str,
    /// sha256 of the shipped (compressed) file.
    file_sha256: &'static str,
    columns: usize,
    rows: usize,
    tiepoint: [f64; 2],
}

const DEMS: [Shipped; 2] = [
    Shipped {
        name: "ChrismasTerrain.tif",
        samples_sha256: "355009b36b4d86aa91b07d8daff54d822e7e4e4c1bdc88aeed8e1a9699092936",
        file_sha256: "5d0b3601ae5f7a248d6222acb2e43cb8069d4ee4c4ae4fc2bc9944f53a16602f",
        columns: 1045,
        rows: 879,
        // The eastings are stored as in the originals, with the tail.
        tiepoint: [566_710.000_000_000_9, 8_842_640.0],
    },
    Shipped {
        name: "ChrismasTerrain2.tif",
        samples_sha256: "d9f9aa51fda3f49d9be472023de3ec79a90d5348cf953aa446155e0a87fbd657",
        file_sha256: "51ae3f9a81e71e37446d8a9357e2b6eb75f5e78edfd1dbfd313351520293585b",
        columns: 923,
        rows: 1001,
        tiepoint: [562_550.000_000_000_9, 8_843_245.0],
    },
];

/// `ChristmasGeo.tif`, `ChrismasTerrain2.tif` warped to EPSG:4326 with
/// GDAL (the command is in `data/README.md`); its checksums and size are
/// GDAL's (python3-gdal, numpy), not this crate's.
const GEO: Shipped = Shipped {
    name: "ChristmasGeo.tif",
    samples_sha256: "d7abcb53ef49b3dabee802b4290b598f0701ba864a5229fef2a41ddeca2fd00f",
    file_sha256: "aaa8a97d8bd04766fcd90f940184c3ead6af5c21c57442fd4963bb1b02cbbfad",
    columns: 930,
    rows: 998,
    tiepoint: [105.571_555_375_510_84, -10.463_773_698_530_048],
};

/// The originals' `GDAL_NODATA` tag text, which the shipped copies keep.
const GDAL_NODATA_TEXT: &str = "-3.40282299999999995e+38";

/// The crate's own data directory.
fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn sha256_hex_matches_a_known_digest() {
    // FIPS 180-2's "abc" example, so a broken digest cannot pass the rest.
    assert_eq!(
        sha256_hex(b"abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
}

#[test]
fn shipped_files_decode_to_the_originals_samples() {
    for dem in DEMS.into_iter().chain([GEO]) {
        let name = dem.name;
        let source = DemSource::File(data_dir().join(name));
        let samples = source.raw_sample_bytes().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            samples.len(),
            4 * dem.columns * dem.rows,
            "{name}: float32 samples"
        );
        assert_eq!(
            sha256_hex(&samples),
            dem.samples_sha256,
            "{name}: decoded samples"
        );
    }
}

#[test]
fn built_in_copies_are_the_shipped_files() {
    assert_eq!(BUILT_IN_DEMS[..2], DEMS.map(|d| d.name));
    assert_eq!(BUILT_IN_DEMS[2], GEO.name);
    for dem in DEMS.into_iter().chain([GEO]) {
        let name = dem.name;
        let bytes = built_in_dem(name).expect("built in");
        assert_eq!(sha256_hex(bytes), dem.file_sha256, "{name}: built-in bytes");
        let on_disk = std::fs::read(data_dir().join(name)).expect("data/ file");
        assert_eq!(sha256_hex(&on_disk), dem.file_sha256, "{name}: data/ file");
        let samples = DemSource::BuiltIn(name)
            .raw_sample_bytes()
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            sha256_hex(&samples),
            dem.samples_sha256,
            "{name}: built-in samples"
        );
    }
    assert_eq!(built_in_dem("chrismasterrain.tif"), None);
    assert_eq!(built_in_dem("data/ChrismasTerrain.tif"), None);
}

#[test]
fn shipped_files_keep_the_georeferencing() {
    for Shipped {
        name,
        columns,
        rows,
        tiepoint,
        ..
    } in DEMS
    {
        for source in [
            DemSource::File(data_dir().join(name)),
            DemSource::BuiltIn(name),
        ] {
            let dem = source.read().unwrap_or_else(|e| panic!("{e}"));
            let what = source.path().display().to_string();
            assert_eq!((dem.columns(), dem.rows()), (columns, rows), "{what}");
            assert_eq!(dem.pixel_scale(), [5.0, 5.0], "{what}");
            assert_eq!(dem.tiepoint(), tiepoint, "{what}");
            // Derived from the user-defined CRS keys (UTM 48 south, GDA94).
            assert_eq!(dem.epsg(), Some(28348), "{what}");
            assert_eq!(
                dem.nodata(),
                Some(GDAL_NODATA_TEXT.parse().unwrap()),
                "{what}"
            );
            assert_eq!(dem.name(), name, "{what}");
            assert_eq!(dem.path(), source.path(), "{what}");
        }
    }
}

#[test]
fn the_geographic_copy_keeps_gdals_georeferencing() {
    for source in [
        DemSource::File(data_dir().join(GEO.name)),
        DemSource::BuiltIn(GEO.name),
    ] {
        let dem = source.read().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((dem.columns(), dem.rows()), (GEO.columns, GEO.rows));
        assert_eq!(dem.tiepoint(), GEO.tiepoint);
        assert_eq!(dem.pixel_scale(), [4.543679561146669e-05; 2]);
        assert_eq!(dem.epsg(), Some(4326));
        assert!(dem.geographic());
        // GDAL's count of NoData cells (the sea and the warp's corners).
        assert_eq!(dem.nodata_cells(), 56_692);
    }
}

/// The built-in copies (and files equal to them) are read from samples
/// decoded at build time; they must give the DEM, and every window of it,
/// that decoding the shipped TIFF gives, bit for bit.
#[test]
fn built_in_samples_read_as_the_shipped_tiffs() {
    let bits = |dem: &nmopso::terrain::Dem| -> Vec<u32> {
        dem.heights().iter().map(|h| h.to_bits()).collect()
    };
    let dir = tempfile::tempdir().unwrap();
    for name in BUILT_IN_DEMS {
        // A file that is byte for byte a built-in DEM is read from its
        // built-in samples too; one byte more after the TIFF's end makes
        // it decoded from the TIFF.
        let mut bytes = std::fs::read(data_dir().join(name)).unwrap();
        bytes.push(0);
        std::fs::write(dir.path().join(name), bytes).unwrap();
        let file = DemSource::File(dir.path().join(name));
        let built_in = DemSource::BuiltIn(name);
        let windows = [
            None,
            Some(Window {
                col0: 0,
                row0: 0,
                columns: 1,
                rows: 1,
            }),
            // Across tile boundaries (256 x 256 tiles), to the last row.
            Some(Window {
                col0: 200,
                row0: 500,
                columns: 333,
                rows: 300,
            }),
            Some(Window {
                col0: 17,
                row0: 600,
                columns: 600,
                rows: 279,
            }),
        ];
        for window in windows {
            let (a, b) = match window {
                None => (file.read().unwrap(), built_in.read().unwrap()),
                Some(w) => (
                    file.read_window(w).unwrap(),
                    built_in.read_window(w).unwrap(),
                ),
            };
            let what = format!("{name} {window:?}");
            assert_eq!((a.columns(), a.rows()), (b.columns(), b.rows()), "{what}");
            assert!(bits(&a) == bits(&b), "{what}: heights differ");
            assert_eq!(a.tiepoint(), b.tiepoint(), "{what}");
            assert_eq!(a.nodata_cells(), b.nodata_cells(), "{what}");
            assert_eq!(a.min_height().to_bits(), b.min_height().to_bits(), "{what}");
            assert_eq!(a.max_height().to_bits(), b.max_height().to_bits(), "{what}");
        }
        let outside = Window {
            col0: 900,
            row0: 0,
            columns: 200,
            rows: 1,
        };
        let error = built_in.read_window(outside).unwrap_err().to_string();
        assert!(error.contains("is not inside"), "{error}");
    }
}

#[test]
fn built_in_dems_report_a_built_in_path() {
    let dem = DemSource::BuiltIn("ChrismasTerrain2.tif").read().unwrap();
    assert_eq!(dem.path(), Path::new("built-in:ChrismasTerrain2.tif"));
    assert_eq!(dem.name(), "ChrismasTerrain2.tif");
    assert_eq!(dem.nodata_cells(), 53_131);
}

#[test]
fn readme_records_the_checksums_tested_here() {
    let readme = std::fs::read_to_string(data_dir().join("README.md")).expect("data/README.md");
    for dem in DEMS.into_iter().chain([GEO]) {
        for sha in [dem.samples_sha256, dem.file_sha256] {
            let line = format!("{sha}  {} ", dem.name);
            assert!(readme.contains(&line), "data/README.md lacks `{line}`");
        }
    }
}

#[test]
fn a_copy_in_a_searched_directory_wins_over_the_built_in_one() {
    let dir = tempfile::tempdir().unwrap();
    let empty = tempfile::tempdir().unwrap();
    for name in BUILT_IN_DEMS {
        std::fs::write(dir.path().join(name), b"not the built-in").unwrap();
        let expected = DemSource::File(dir.path().join(name));
        let d = Some(dir.path());
        let e = Some(empty.path());
        assert_eq!(locate_with_env(name, d, e, e).unwrap(), expected);
        assert_eq!(locate_with_env(name, e, d, e).unwrap(), expected);
        assert_eq!(locate_with_env(name, e, e, d).unwrap(), expected);
        // Tests run in the crate root, so `./data` is the crate's data/; the
        // binary tests below run where there is no `./data` at all.
        assert_eq!(
            locate_with_env(name, e, e, e).unwrap(),
            DemSource::File(Path::new("./data").join(name))
        );
    }
}

/// The release binary copied into an empty directory, as if installed there.
struct Installed {
    dir: tempfile::TempDir,
    bin: PathBuf,
}

impl Installed {
    fn new() -> Installed {
        let dir = tempfile::tempdir().unwrap();
        let bin = dir.path().join("nmopso");
        std::fs::copy(env!("CARGO_BIN_EXE_nmopso"), &bin).expect("copy the binary");
        Installed { dir, bin }
    }

    /// `nmopso <args>` in the directory, with no `$NMOPSO_DATA_DIR`.
    fn run(&self, args: &[&str]) -> std::process::Output {
        Command::new(&self.bin)
            .args(args)
            .current_dir(self.dir.path())
            .env_remove("NMOPSO_DATA_DIR")
            .output()
            .expect("run the copied binary")
    }
}

fn assert_success(out: &std::process::Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}: {:?}\nstdout: {}\nstderr: {}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn installed_binary_plans_every_built_in_with_no_data_directory() {
    let installed = Installed::new();
    let dir = installed.dir.path();
    assert!(!dir.join("data").exists());
    for (scenario, dem) in [
        ("christmas-1", "ChrismasTerrain.tif"),
        ("christmas-2", "ChrismasTerrain.tif"),
        ("christmas-3", "ChrismasTerrain2.tif"),
        ("christmas-4", "ChrismasTerrain2.tif"),
        ("christmas-geo", "ChristmasGeo.tif"),
    ] {
        let out = installed.run(&["plan", scenario, "--iterations", "5", "--quiet"]);
        assert_success(&out, scenario);
        let path = dir.join(format!("{scenario}.front.json"));
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{scenario}: {}: {e}", path.display()));
        let front: serde_json::Value = serde_json::from_str(&text).expect("front JSON");
        assert_eq!(front["problem"]["terrain"]["dem"], dem, "{scenario}");
        let solutions = front["solutions"].as_array().expect("solutions");
        assert!(!solutions.is_empty(), "{scenario}: empty front");

        let out = installed.run(&["validate", scenario]);
        assert_success(&out, scenario);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            stdout.contains(&format!("terrain: built-in:{dem}")),
            "{scenario}: {stdout}"
        );
    }
    // A scenario file beside the binary names its DEM by file name only.
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/christmas-2.json");
    std::fs::copy(scenario, dir.join("mine.json")).unwrap();
    let out = installed.run(&[
        "plan",
        "mine.json",
        "--iterations",
        "5",
        "--quiet",
        "--out",
        "mine.front.json",
    ]);
    assert_success(&out, "mine.json");
    assert!(dir.join("mine.front.json").is_file());
    // The front's DEM is found again from the built-in copy.
    let out = installed.run(&["render", "christmas-3.front.json", "--quiet"]);
    assert_success(&out, "render christmas-3");
    assert!(dir.join("christmas-3-top.png").is_file());
}

#[test]
fn installed_binary_names_the_built_in_copies_when_a_dem_is_missing() {
    let installed = Installed::new();
    let scenario = serde_json::json!({
        "name": "missing",
        "frame": "grid",
        "terrain": { "dem": "NoSuchTerrain.tif" },
        "start": [50, 50, 150],
        "goal": [800, 800, 150],
        "altitude": { "min": 100, "max": 200 },
        "uav": { "size": 1, "danger_distance": 10 },
        "threats": [],
        "nodes": 10
    });
    let path = installed.dir.path().join("missing.json");
    std::fs::write(&path, scenario.to_string()).unwrap();
    let out = installed.run(&["plan", "missing.json", "--quiet"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("DEM `NoSuchTerrain.tif` not found"),
        "{stderr}"
    );
    assert!(stderr.contains("./data/NoSuchTerrain.tif"), "{stderr}");
    assert!(
        stderr.contains("built into the binary: ChrismasTerrain.tif, ChrismasTerrain2.tif"),
        "{stderr}"
    );
    assert!(!stderr.contains("shared"), "{stderr}");
}
