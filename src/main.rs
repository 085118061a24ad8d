//! The `nmopso` binary: parse arguments, call the library, map errors to exit codes.

use clap::Parser;

fn main() {
    let cli = nmopso::cli::Cli::parse();
    if let Err(e) = nmopso::cli::run(cli) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
