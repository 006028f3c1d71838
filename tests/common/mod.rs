//! Helpers shared by the integration tests (`mod common;` in tests/suite.rs
//! and in each test binary of its own): the `gearscope` binary and its
//! outputs, the one-line refusal every bad input gets, files of the
//! repository, and the dependencies a test needs from the
//! machine (tmux, a Slurm cluster) — such a test is `#[ignore]`d with its
//! reason and, once asked to run (`-- --include-ignored`, as `.ci/run` does),
//! fails when the dependency is missing instead of passing silently.

// Each test binary (tests/suite.rs, tui_e2e, slurm, fuzz) uses a part of this module.
#![allow(dead_code)]

pub mod tmux;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A path inside the repository (relative to its root).
pub fn repo(relative: impl AsRef<Path>) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// A text file, or a panic naming it.
pub fn read(path: impl AsRef<Path>) -> String {
    let path = path.as_ref();
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The `gearscope` binary of this build as a command, without the Slurm
/// array variables (a test run inside a Slurm job must not shard its maps).
pub fn command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gearscope"));
    c.env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_MIN")
        .env_remove("SLURM_ARRAY_TASK_COUNT");
    c
}

/// Runs `gearscope ARGS` to the end.
pub fn gearscope<S: AsRef<OsStr>>(args: &[S]) -> Output {
    command().args(args).output().expect("run gearscope")
}

/// The output's stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The output's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts exit code 0 (showing stderr otherwise); returns stdout.
pub fn ok(o: &Output) -> String {
    assert_eq!(o.status.code(), Some(0), "stderr: {}", stderr(o));
    stdout(o)
}

/// Runs `gearscope ARGS`, asserts success and parses its stdout as JSON.
pub fn json<S: AsRef<OsStr>>(args: &[S]) -> serde_json::Value {
    let out = ok(&gearscope(args));
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("stdout is not JSON ({e}): {out}"))
}

/// Asserts the refusal of bad input: exit code 2 and one line on stderr
/// without control characters that contains every needle; returns the line.
pub fn refused(o: &Output, needles: &[&str]) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one-line message: {err}");
    assert!(
        !err.trim_end().chars().any(char::is_control),
        "no control characters: {err:?}"
    );
    for n in needles {
        assert!(err.contains(n), "stderr {err:?} should contain {n:?}");
    }
    err
}

/// Panics unless `program ARGS` runs and succeeds here: for the `#[ignore]`d
/// tests that need a program of the machine, once they are asked to run.
pub fn require_program(program: &str, args: &[&str], install: &str) {
    let runs = Command::new(program)
        .args(args)
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        runs,
        "this test needs `{program}`, which does not run here: {install}"
    );
}
