//! Helpers the binary tests share: run `nmopso` in a directory with no
//! `$NMOPSO_DATA_DIR`, and insist that it succeeded.

// Each test crate that includes this uses some of it.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

pub fn nmopso(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nmopso"))
        .current_dir(dir)
        .env_remove("NMOPSO_DATA_DIR")
        .args(args)
        .output()
        .expect("the binary runs")
}

pub fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "exit {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).to_string()
}

/// Horizontal distance from `(cx, cy)` to the segment `a`-`b` (`x`, `y`
/// first), by projection clamped to the segment: written here, not the
/// crate's, for the tests that check paths against threats.
pub fn distance_to_segment(cx: f64, cy: f64, a: &[f64], b: &[f64]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((cx - a[0]) * dx + (cy - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a[0] + t * dx - cx).hypot(a[1] + t * dy - cy)
}
