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
    analysis, basins, bifurcation, budget, diagnose, dimensionless, equation, gear, numfmt, orbit,
    physical, preset, range, regime_map, simulate, solver, stiffness,
};
/// The finite-element checks (crate `gearscope-fe`, folder `fe/`).
pub use gearscope_fe as fe;

pub mod atomic_write;
pub mod plot;
pub mod reproduce;
