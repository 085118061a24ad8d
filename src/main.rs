//! The `nmopso` binary: parse arguments, call the library, map errors to exit
//! codes (0 success, 2 bad input, 3 no feasible path, 1 any other failure).
//! Every failure is one line on stderr.

mod cli;

use clap::Parser;
use nmopso::{Error, note};

/// `text` on one line: control characters (a newline in a file name, say)
/// shown as escapes.
fn one_line(text: &str) -> String {
    text.chars()
        .flat_map(|c| {
            if c.is_control() {
                c.escape_default().collect::<Vec<_>>()
            } else {
                vec![c]
            }
        })
        .collect()
}

/// End the process on a stdout that cannot be written: exit 1 with one line
/// on stderr. A reader that closed the pipe (`| head`) wants no more and
/// knows it: that ends quietly with exit 0, as documented (docs/parameters.md)
/// and held by `tests/faults.rs`, so `nmopso ... | head` in a script with
/// `set -o pipefail` does not fail for having been read in part.
fn fail_stdout(e: std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    note!("error: {}", one_line(&Error::Stdout(e).to_string()));
    std::process::exit(1);
}

fn main() {
    let cli = match cli::Cli::try_parse() {
        Ok(cli) => cli,
        // --help and --version go to stdout, whole; a stdout that cannot
        // take them fails as any other output does.
        Err(e) if !e.use_stderr() => {
            use std::io::Write as _;
            let text = e.render().to_string();
            let mut out = std::io::stdout().lock();
            let written = out.write_all(text.as_bytes()).and_then(|()| out.flush());
            if let Err(e) = written {
                fail_stdout(e);
            }
            return;
        }
        // A usage error: its first line and the valid values, without the
        // usage block and tips.
        Err(e) => {
            let text = e.to_string();
            let mut line = text.lines().next().unwrap_or_default().to_string();
            if let Some(values) = text
                .lines()
                .map(str::trim)
                .find(|l| l.starts_with("[possible values:"))
            {
                line = format!("{line} {values}");
            }
            note!("error: {}", one_line(line.trim_start_matches("error: ")));
            std::process::exit(2);
        }
    };
    let result = cli::run(cli).and_then(|()| {
        use std::io::Write as _;
        std::io::stdout().flush().map_err(Error::Stdout)
    });
    match result {
        Ok(()) => {}
        Err(Error::Stdout(e)) => fail_stdout(e),
        Err(e) => {
            note!("error: {}", one_line(&e.to_string()));
            std::process::exit(e.exit_code());
        }
    }
}
