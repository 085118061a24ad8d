//! What the file-reading targets share (included by each with `#[path]`).

use std::path::PathBuf;

/// `data` written to `name` in a directory of this process and thread alone
/// (the readers take paths), which holds nothing else the reader could find.
pub fn scratch(name: &str, data: &[u8]) -> PathBuf {
    let base = if std::path::Path::new("/dev/shm").is_dir() {
        PathBuf::from("/dev/shm")
    } else {
        std::env::temp_dir()
    };
    let thread = format!("{:?}", std::thread::current().id());
    let dir = base.join(format!(
        "nmopso-fuzz-{}-{}",
        std::process::id(),
        thread.trim_start_matches("ThreadId(").trim_end_matches(')')
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, data).unwrap();
    path
}
