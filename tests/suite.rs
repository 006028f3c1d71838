//! The integration tests that need neither tmux, a Slurm cluster nor the fuzz
//! harness's time, linked into one test binary: each `tests/*.rs` file would
//! otherwise be its own binary, linked against the whole application (a clean
//! `cargo test --release --no-run` linked 15 of them). The files stay where
//! they were and are modules here; `tui_e2e`, `slurm` and `fuzz` stay binaries
//! of their own (run and documented separately). `Cargo.toml` has
//! `autotests = false`, so a new `tests/*.rs` must be added here or as a
//! `[[test]]`: the test below fails until it is.
//!
//! Run one file's tests with its module name:
//! `cargo test --release --test suite cli::`.

#[path = "citations.rs"]
mod citations;
#[path = "cli.rs"]
mod cli;
#[path = "fe3d.rs"]
mod fe3d;
#[path = "fe_cli.rs"]
mod fe_cli;
#[path = "global_cli.rs"]
mod global_cli;
#[path = "map.rs"]
mod map;
#[path = "map_curves.rs"]
mod map_curves;
#[path = "orbits.rs"]
mod orbits;
#[path = "reliability_19.rs"]
mod reliability_19;
#[path = "reliability_cli.rs"]
mod reliability_cli;
#[path = "reproduce.rs"]
mod reproduce;
#[path = "schema.rs"]
mod schema;
#[path = "tui_modules.rs"]
mod tui_modules;

mod common;

/// With `autotests = false` a test file that is neither a module here nor a
/// `[[test]]` target of Cargo.toml would never run.
#[test]
fn every_test_file_is_built() {
    let suite = common::read(common::repo("tests/suite.rs"));
    let manifest = common::read(common::repo("Cargo.toml"));
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(common::repo("tests")).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if !name.ends_with(".rs") || name == "suite.rs" {
            continue;
        }
        let module = format!("#[path = \"{name}\"]");
        let target = format!("path = \"tests/{name}\"");
        if !suite.contains(&module) && !manifest.contains(&target) {
            missing.push(name);
        }
    }
    assert!(
        missing.is_empty(),
        "test files that no target builds (add them to tests/suite.rs or as a [[test]]): {missing:?}"
    );
}
