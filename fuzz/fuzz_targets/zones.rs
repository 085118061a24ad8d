//! Fuzz target: the no-fly zone reader (GeoJSON and ED-269). The bytes are a zone file;
//! it is parsed with a projection to a local frame (a transverse Mercator
//! at Christmas Island, as christmas-geo's) and, if it holds zones, each
//! one's gap (horizontal and 3D, over flat ground) to a fixed segment is
//! taken, as F2 does. Errors are fine; a
//! panic, a hang or a blow-up of memory is a crash.
#![cfg_attr(fuzzing, no_main)]

/// Run `data` through the reader (also called by tests/fuzz_corpus.rs).
pub fn check(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(geo) = nmopso::geo::Geo::new(nmopso::geo::Georef::Geo {
        origin: nmopso::scenario::Origin {
            lat: -10.483,
            lon: 105.591,
        },
        spacing: 5.0,
    }) else {
        return;
    };
    let to_frame = |lat: f64, lon: f64| geo.from_wgs84(lat, lon);
    let Ok(zones) = nmopso::zones::parse(text, "fuzz", &to_frame) else {
        return;
    };
    for z in &zones {
        let _ = z.gap([-500.0, -500.0, 100.0], [800.0, 300.0, 120.0]);
        let _ = z.gap_3d([-500.0, -500.0, 100.0], [800.0, 300.0, 120.0], &50.0);
        let _ = z.contains(0.0, 0.0);
    }
}

#[cfg(fuzzing)]
libfuzzer_sys::fuzz_target!(|data: &[u8]| check(data));

#[cfg(not(fuzzing))]
#[allow(dead_code)]
fn main() {}
