//! Sweeps on real engines: `tests/engines/run.sh` runs docs/sweeps.md's GNU
//! parallel line and its Slurm array script (on a one-node cluster it starts
//! and stops) against the binary cargo built, and checks that the merged
//! shards equal the unsharded sweep run for run.
//!
//! The script installs the engines when they are missing (Debian packages,
//! as root). When they cannot be installed or started it exits 77 and this
//! test passes with a "skipped: reason" line, except under `CI=true`, where a
//! skip is a failure: CI must run the engines.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

/// Exit status of `run.sh` when an engine cannot be installed or started.
const SKIPPED: i32 = 77;

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "a 200-run sweep three times over: run it with `cargo test --release`"
)]
fn sweeps_on_gnu_parallel_and_a_slurm_array_equal_the_unsharded_sweep() {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/engines/run.sh");
    let out = Command::new("bash")
        .arg(&script)
        .arg(env!("CARGO_BIN_EXE_nmopso"))
        .stdin(Stdio::null())
        .output()
        .expect("bash runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    // Straight to the process's stderr, past the test harness's capture: the
    // figures and any skip are seen in a plain `cargo test --release`.
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{}", stdout.trim_end());
    match out.status.code() {
        Some(0) => {}
        Some(SKIPPED) if !ci => {
            let _ = writeln!(
                err,
                "(the engines test passes as skipped; under CI=true it fails)"
            );
        }
        Some(SKIPPED) => panic!(
            "CI=true and the engines were skipped; CI must install and run them\n{stdout}\n{stderr}"
        ),
        code => panic!("tests/engines/run.sh exited {code:?}\n{stdout}\nstderr:\n{stderr}"),
    }
}
