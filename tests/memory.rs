//! The documented memory of a swarm holds: a run of `plan` peaks at about
//! [`BYTES_PER_VARIABLE`] bytes per decision variable (particles x nodes x
//! 3), as docs/parameters.md says. Alone in its test binary: the peak of
//! `getrusage(RUSAGE_CHILDREN)` is that of the largest child waited for,
//! so no other test's child may run beside it.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_nmopso");

/// The figure docs/parameters.md gives ("about 80 bytes per decision
/// variable"): positions, velocities, personal bests, the mutant buffer
/// and the move's uniforms of each particle (6 x 8 bytes a variable), its
/// decoding scratch (2 x 8) and the initial draw (8).
const BYTES_PER_VARIABLE: u64 = 80;

/// What the process holds whatever the swarm (a 10,000-particle run of
/// `field` peaks at about 30 MB).
const BASE: u64 = 40 << 20;

#[test]
fn a_swarm_takes_the_documented_memory_per_variable() {
    let dir = tempfile::tempdir().unwrap();
    let particles: u64 = 100_000;
    // field has 10 interior nodes, 3 variables each.
    let variables = particles * 10 * 3;
    let out = Command::new(BIN)
        .current_dir(dir.path())
        .args(["plan", "field", "--iterations", "1", "--quiet"])
        .args(["--particles", &particles.to_string()])
        .env_remove("NMOPSO_DATA_DIR")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // SAFETY: getrusage only writes the struct it is given.
    let peak = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        assert_eq!(libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage), 0);
        usage.ru_maxrss as u64 * 1024 // kB on Linux
    };
    let limit = BYTES_PER_VARIABLE * variables + BASE;
    assert!(
        peak <= limit,
        "peak {} MB, documented at most {} MB",
        peak >> 20,
        limit >> 20
    );
    // And the figure is not far above what a swarm takes.
    assert!(
        peak >= BYTES_PER_VARIABLE * variables * 3 / 4,
        "peak {} MB, far below the documented figure",
        peak >> 20
    );
}
