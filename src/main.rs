//! The `gearscope` binary: the command-line interface and the terminal explorer.
//!
//! Exit codes: 0 on success (a closed output pipe included), 2 on bad input
//! (one line on stderr), 1 when a computation fails.

mod cli;
mod tui;

use std::process::ExitCode;

use clap::Parser as _;

fn main() -> ExitCode {
    let args = match cli::Cli::try_parse() {
        Ok(args) => args,
        Err(e) if !e.use_stderr() => {
            // --help, --version: print as clap formats them, exit 0.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("gearscope: {}", cli::one_line(&e));
            return ExitCode::from(2);
        }
    };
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
