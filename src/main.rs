//! The `gearscope` binary: the command-line interface and the terminal explorer.
//!
//! Exit codes: 0 on success (a closed output pipe included), 2 on bad input
//! (one line on stderr), 1 when a computation fails.

mod cli;
mod tui;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if e.is_broken_pipe() {
                return ExitCode::SUCCESS;
            }
            eprintln!("gearscope: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
