//! The README's examples, run through the built binary, so that every output
//! it shows is what `nmopso` prints.
//!
//! The convention (the README says it too, under "Examples"): a fenced
//! block whose info string is `console` is a session. Each line `$ COMMAND`
//! is run with `sh -c COMMAND` in a fresh temporary directory per block (so
//! a block's later commands see the files its earlier ones wrote), the built
//! `nmopso` first on `PATH` and `NMOPSO_DATA_DIR` unset. The lines after a
//! command, up to the next `$ ` line or the end of the block, are what it
//! prints: its stdout, then its stderr. They are compared line by line,
//! trailing spaces and trailing empty lines aside, with two elisions:
//!
//! - a line that is exactly `...` stands for any number of lines, none
//!   included;
//! - `...` inside a line stands for any text within that line (a time, say).
//!
//! A last line `[exit N]` expects exit status N; otherwise the command must
//! succeed. A `$ ` line in a block of any other kind would be output nobody
//! checks, so it fails the test. Every Markdown page under `docs/` is held
//! to the same convention.

use std::path::{Path, PathBuf};
use std::process::Command;

/// One `$ COMMAND` of a console block and the output shown after it.
struct Example {
    /// `file:line` of the `$ ` line.
    place: String,
    command: String,
    expected: Vec<String>,
    exit: i32,
}

/// The console blocks of a Markdown text, each a list of examples; and the
/// places of `$ ` lines found in other blocks.
fn parse(name: &str, text: &str) -> (Vec<Vec<Example>>, Vec<String>) {
    let mut blocks = Vec::new();
    let mut strays = Vec::new();
    let mut fence: Option<(String, bool)> = None; // (fence, is console)
    let mut block: Vec<Example> = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let place = format!("{name}:{}", index + 1);
        let trimmed = line.trim_start();
        match &fence {
            None => {
                if let Some(rest) = trimmed.strip_prefix("```") {
                    let ticks = 3 + rest.chars().take_while(|&c| c == '`').count();
                    let info = rest.trim_start_matches('`').trim();
                    fence = Some(("`".repeat(ticks), info == "console"));
                    block = Vec::new();
                }
            }
            Some((ticks, console)) => {
                if trimmed.starts_with(ticks.as_str()) && trimmed.trim_matches('`').is_empty() {
                    if *console {
                        blocks.push(std::mem::take(&mut block));
                    }
                    fence = None;
                } else if let Some(command) = line.strip_prefix("$ ") {
                    if *console {
                        block.push(Example {
                            place,
                            command: command.to_string(),
                            expected: Vec::new(),
                            exit: 0,
                        });
                    } else {
                        strays.push(place);
                    }
                } else if *console {
                    match block.last_mut() {
                        Some(example) => example.expected.push(line.trim_end().to_string()),
                        None => strays.push(format!("{place} (output before any `$ ` line)")),
                    }
                }
            }
        }
    }
    assert!(fence.is_none(), "{name}: a code block is not closed");
    for example in blocks.iter_mut().flatten() {
        while example.expected.last().is_some_and(|l| l.is_empty()) {
            example.expected.pop();
        }
        if let Some(last) = example.expected.last()
            && let Some(n) = last
                .strip_prefix("[exit ")
                .and_then(|r| r.strip_suffix(']'))
        {
            example.exit = n
                .parse()
                .unwrap_or_else(|_| panic!("{}: bad `{last}`", example.place));
            example.expected.pop();
            while example.expected.last().is_some_and(|l| l.is_empty()) {
                example.expected.pop();
            }
        }
    }
    (blocks, strays)
}

/// Whether `line` matches `pattern`, in which `...` stands for any text.
fn line_matches(pattern: &str, line: &str) -> bool {
    let parts: Vec<&str> = pattern.split("...").collect();
    if parts.len() == 1 {
        return pattern == line;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !line.starts_with(first) || line.len() < first.len() + last.len() || !line.ends_with(last) {
        return false;
    }
    let mut rest = &line[first.len()..line.len() - last.len()];
    for part in &parts[1..parts.len() - 1] {
        match rest.find(part) {
            Some(at) => rest = &rest[at + part.len()..],
            None => return false,
        }
    }
    true
}

/// Whether the lines `actual` match the lines `expected`, in which a line
/// `...` stands for any number of lines.
fn lines_match(expected: &[String], actual: &[String]) -> bool {
    match expected.split_first() {
        None => actual.is_empty(),
        Some((first, rest)) if first == "..." => {
            (0..=actual.len()).any(|skip| lines_match(rest, &actual[skip..]))
        }
        Some((first, rest)) => {
            !actual.is_empty() && line_matches(first, &actual[0]) && lines_match(rest, &actual[1..])
        }
    }
}

fn output_lines(stdout: &[u8], stderr: &[u8]) -> Vec<String> {
    let mut text = String::from_utf8_lossy(stdout).to_string();
    if !text.is_empty() && !text.ends_with('\n') {
        text.push('\n');
    }
    text.push_str(&String::from_utf8_lossy(stderr));
    let mut lines: Vec<String> = text.lines().map(|l| l.trim_end().to_string()).collect();
    while lines.last().is_some_and(|l| l.is_empty()) {
        lines.pop();
    }
    lines
}

/// Runs every console block of `path`; returns the number of commands run.
fn check_file(path: &Path) -> usize {
    let name = path
        .strip_prefix(env!("CARGO_MANIFEST_DIR"))
        .unwrap_or(path)
        .display()
        .to_string();
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{name}: {e}"));
    let (blocks, strays) = parse(&name, &text);
    assert!(
        strays.is_empty(),
        "`$ ` lines outside a ```console block, or output before a command (not checked by this test): {strays:?}"
    );
    let binary = PathBuf::from(env!("CARGO_BIN_EXE_nmopso"));
    let bin_dir = binary.parent().expect("the binary's directory");
    let path_var = match std::env::var_os("PATH") {
        Some(p) => {
            let mut dirs = vec![bin_dir.to_path_buf()];
            dirs.extend(std::env::split_paths(&p));
            std::env::join_paths(dirs).expect("PATH")
        }
        None => bin_dir.as_os_str().to_owned(),
    };
    let mut failures = Vec::new();
    let mut run = 0;
    for block in &blocks {
        let dir = tempfile::tempdir().expect("a temporary directory");
        for example in block {
            let out = Command::new("sh")
                .arg("-c")
                .arg(&example.command)
                .current_dir(dir.path())
                .env("PATH", &path_var)
                .env_remove("NMOPSO_DATA_DIR")
                .env_remove("RAYON_NUM_THREADS")
                .output()
                .expect("sh runs");
            run += 1;
            let actual = output_lines(&out.stdout, &out.stderr);
            let code = out.status.code().unwrap_or(-1);
            if code != example.exit || !lines_match(&example.expected, &actual) {
                failures.push(format!(
                    "{}: $ {}\n--- shown (exit {}):\n{}\n--- printed (exit {code}):\n{}\n",
                    example.place,
                    example.command,
                    example.exit,
                    example.expected.join("\n"),
                    actual.join("\n")
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} example(s) differ:\n\n{}",
        failures.len(),
        failures.join("\n")
    );
    run
}

#[test]
fn the_readme_shows_what_the_binary_prints() {
    let readme = Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let run = check_file(&readme);
    // The README's promise is one example a command: a README that lost its
    // console blocks (or their convention) must not pass by having none.
    assert!(run >= 10, "README.md has only {run} checked commands");
    let text = std::fs::read_to_string(&readme).unwrap();
    assert!(
        text.contains("$ nmopso plan christmas-3 --seed 7"),
        "the plan example is gone"
    );
}

#[test]
fn the_docs_pages_show_what_the_binary_prints() {
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs");
    let mut pages: Vec<PathBuf> = std::fs::read_dir(&docs)
        .expect("docs/")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    pages.sort();
    assert!(!pages.is_empty());
    for page in pages {
        check_file(&page);
    }
}

#[test]
fn the_matching_rules() {
    let l = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert!(line_matches(
        "front: 50 solutions, ... s",
        "front: 50 solutions, 0.061 s"
    ));
    assert!(!line_matches(
        "front: 50 solutions, ... s",
        "front: 49 solutions, 0.061 s"
    ));
    assert!(line_matches("a...b...c", "a-b-c"));
    assert!(!line_matches("a...b...c", "a-c"));
    assert!(!line_matches("ab...ba", "aba"));
    assert!(lines_match(
        &l(&["a", "...", "d"]),
        &l(&["a", "b", "c", "d"])
    ));
    assert!(lines_match(&l(&["a", "...", "b"]), &l(&["a", "b"])));
    assert!(!lines_match(&l(&["a", "b"]), &l(&["a", "b", "c"])));
    assert!(!lines_match(&l(&["a"]), &l(&[])));
    let (blocks, strays) = parse(
        "t.md",
        "```console\n$ nmopso x\nout\n\n[exit 3]\n```\n\n```sh\n$ nmopso y\n```\n",
    );
    assert_eq!(blocks.len(), 1);
    assert_eq!(blocks[0][0].exit, 3);
    assert_eq!(blocks[0][0].expected, l(&["out"]));
    assert_eq!(strays, vec!["t.md:9".to_string()]);
}
