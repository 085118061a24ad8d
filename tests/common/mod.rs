//! Helpers the binary tests share: run `nmopso` in a directory with no
//! `$NMOPSO_DATA_DIR`, and insist that it succeeded.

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
