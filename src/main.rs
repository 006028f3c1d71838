//! The `gearscope` binary: the command-line interface and the terminal explorer.
//!
//! Exit codes: 0 on success (a closed output pipe included), 2 on bad input
//! (one line on stderr), 1 when a computation fails.

mod cli;
#[cfg(feature = "serve")]
mod serve;
mod tui;

use std::io::Write as _;
use std::process::ExitCode;

use clap::Parser as _;

fn main() -> ExitCode {
    let args = match cli::Cli::try_parse() {
        Ok(args) => args,
        Err(e) if !e.use_stderr() => {
            // --help, --version: print as clap formats them, exit 0 — or 1
            // when stdout cannot take them (a full disk, /dev/full).
            let mut out = std::io::stdout().lock();
            let text = e.render().to_string();
            return match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(err) if err.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(err) => {
                    let _ = writeln!(std::io::stderr(), "gearscope: stdout: {err}");
                    ExitCode::from(1)
                }
            };
        }
        Err(e) => {
            let line = gearscope::numfmt::clean(&cli::one_line(&e));
            let _ = writeln!(std::io::stderr(), "gearscope: {line}");
            return ExitCode::from(2);
        }
    };
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if e.is_broken_pipe() {
                return ExitCode::SUCCESS;
            }
            // Whatever a message quotes, no control character reaches the
            // terminal raw (the one place every error passes).
            let line = gearscope::numfmt::clean(&e.to_string());
            let _ = writeln!(std::io::stderr(), "gearscope: {line}");
            ExitCode::from(e.exit_code())
        }
    }
}
