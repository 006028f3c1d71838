//! gearscope, the application: the command line, the terminal explorer, SVG
//! figures and the reproduction report, on top of the pure numerical core
//! `gearscope-core` (crate `gearscope_core`, folder `core/`) and its
//! finite-element checks `gearscope-fe` (folder `fe/`).
//!
//! The core's modules are re-exported here under their own names, so the
//! application and its tests write `gearscope::simulate::simulate` whether an
//! item lives in the core or in the application. Only `plot` (the SVG writer)
//! and `reproduce` (the source's parameter studies and their report) are the
//! application's own library modules; the CLI and the explorer live in the
//! binary.

pub use gearscope_core::{
    analysis, basins, bifurcation, catalog, check, diagnose, dimensionless, gear, lesson, model,
    numfmt, orbit, preset, regime_map, simulate, solver, step_budget, stiffness,
};
/// The finite-element checks (crate `gearscope-fe`, folder `fe/`).
pub use gearscope_fe as fe;
// The application's old paths of two renamed core modules, until it imports
// from the core's curated API.
pub use gearscope_core::{model as physical, step_budget as budget};

pub mod atomic_write;
pub mod config;
pub mod input_file;
pub mod plot;
pub mod png;
pub mod reproduce;
