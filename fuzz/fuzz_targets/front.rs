//! Fuzz target: the front-file reader. The bytes are a front file; if it
//! is accepted, every path's nodes must lie near the map (what render and
//! export rely on): each waypoint within the map's own width and height of
//! `problem.map` (README, "Limits"), with a finite altitude, a finite
//! `agl` for each, and `geo` (if any) a latitude and longitude. A file the
//! reader accepts that breaks this is a crash, as is a panic, a hang or a
//! blow-up of memory; errors are fine.
#![cfg_attr(fuzzing, no_main)]

#[path = "../src/scratch.rs"]
mod scratch;
use scratch::scratch;

use nmopso::front::FrontFile;

/// Why `front` breaks the promise above (the first node that does), or
/// `Ok` if every node of every path keeps it. Worked out here from the
/// file's own `problem.map`, not by the reader's check.
pub fn nodes_near_map(front: &FrontFile) -> Result<(), String> {
    let [[x0, x1], [y0, y1]] = front.problem.map;
    let (w, h) = (x1 - x0, y1 - y0);
    if !(w > 0.0 && h > 0.0 && w.is_finite() && h.is_finite()) {
        return Err(format!(
            "problem.map {:?} is not an area",
            front.problem.map
        ));
    }
    for (i, s) in front.solutions.iter().enumerate() {
        if s.waypoints.len() < 2 || s.agl.len() != s.waypoints.len() {
            return Err(format!(
                "solutions[{i}]: {} waypoints, {} agl",
                s.waypoints.len(),
                s.agl.len()
            ));
        }
        for (j, p) in s.waypoints.iter().enumerate() {
            let near = p[0] >= x0 - w && p[0] <= x1 + w && p[1] >= y0 - h && p[1] <= y1 + h;
            if !near || !p[2].is_finite() {
                return Err(format!(
                    "solutions[{i}].waypoints[{j}] {p:?} is not within the map's size of {:?}",
                    front.problem.map
                ));
            }
        }
        if let Some(j) = s.agl.iter().position(|a| !a.is_finite()) {
            return Err(format!("solutions[{i}].agl[{j}] = {}", s.agl[j]));
        }
        if let Some(geo) = &s.geo {
            if geo.len() != s.waypoints.len() {
                return Err(format!("solutions[{i}]: {} geo entries", geo.len()));
            }
            for (j, g) in geo.iter().enumerate() {
                let ok = (-90.0..=90.0).contains(&g[0])
                    && (-180.0..=180.0).contains(&g[1])
                    && g[2].is_finite();
                if !ok {
                    return Err(format!("solutions[{i}].geo[{j}] {g:?}"));
                }
            }
        }
    }
    Ok(())
}

/// Run `data` through the reader (also called by tests/fuzz_corpus.rs):
/// whatever it accepts must keep [`nodes_near_map`] and serialise again.
pub fn check(data: &[u8]) {
    let path = scratch("front.json", data);
    let Ok(front) = FrontFile::read(&path) else {
        return;
    };
    if let Err(why) = nodes_near_map(&front) {
        panic!("the reader accepted a front whose {why}");
    }
    let _ = serde_json::to_vec(&front).unwrap();
}

#[cfg(fuzzing)]
libfuzzer_sys::fuzz_target!(|data: &[u8]| check(data));

#[cfg(not(fuzzing))]
#[allow(dead_code)]
fn main() {}
