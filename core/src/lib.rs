//! gearscope-core: the numerical core of gearscope — gear geometry, mesh
//! stiffness, the dimensionless gear equation, its solver, analysis, sweeps and
//! presets as typed data (the model is stated in `docs/model.md`).
//!
//! The library is pure: it never prints and never touches a terminal, and it
//! forbids `unsafe` code (its `[lints]`). Errors are typed (`thiserror`) with
//! the offending field, value and allowed range. Every number it formats goes
//! through [`numfmt`].
//!
//! # API
//!
//! The crate root re-exports the curated API: what a caller needs to go from
//! a preset to a simulation, a sweep, a regime map, a continuation, the mesh
//! stiffness or a finite-element check ([`Preset`], [`Model`], [`simulate()`],
//! [`sweep()`], [`compute_rows`], [`continuation()`], [`mesh_stiffness`],
//! [`fe_compliance`], their settings, controls and errors), plus the public
//! items of the private modules ([`GearOde`] and [`GearTangentOde`] of
//! `equation`, the right-hand sides the solver integrates, and [`Range`], the
//! allowed range of a key). The modules that the application uses by path
//! (the CLI, the explorer and the figures reach into them for their details)
//! are public: [`analysis`], [`bifurcation`], [`diagnose`], [`dimensionless`],
//! [`fe`], [`gear`], [`model`], [`numfmt`], [`orbit`], [`preset`],
//! [`regime_map`], [`simulate`], [`solver`], [`step_budget`], [`stiffness`].
//! The others (`equation`, `range`) are private: their layout is the core's
//! own business.
//!
//! The path from a preset to a labelled response:
//!
//! ```
//! use gearscope_core::{Control, Model, Preset, RegimeKind, SimulationSettings, simulate};
//!
//! // The linear limit of docs/model.md §13: no impact, a period-1 response whose
//! // Lyapunov exponents are both −ζc.
//! let preset = Preset::builtin("linear-textbook")?;
//! let model = Model::from_preset(&preset)?;
//! let sim = simulate(&model.params, &SimulationSettings::from_preset(&preset), &Control::default())?;
//! assert_eq!(sim.regime.kind, RegimeKind::Periodic);
//! assert_eq!(sim.regime.evidence.period, Some(1));
//! let [l1, l2] = sim.lyapunov_exponents.unwrap();
//! let zeta_c = model.params.zeta * model.params.c;
//! assert!((l1 + zeta_c).abs() < 0.01 * zeta_c && (l2 + zeta_c).abs() < 0.01 * zeta_c);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod analysis;
pub mod basins;
pub mod bifurcation;
pub mod catalog;
pub mod check;
pub mod diagnose;
pub mod dimensionless;
mod equation;
pub mod gear;
pub mod lesson;
pub mod model;
pub mod numfmt;
pub mod orbit;
pub mod preset;
mod range;
pub mod regime_map;
pub mod simulate;
pub mod solver;
pub mod step_budget;
pub mod stiffness;
mod sweep_axis;

// The curated API (see the crate docs): the items most callers need, and the
// public items of the private modules.
pub use analysis::{ImpactClass, Regime, RegimeKind};
pub use bifurcation::{Direction, Sweep, SweepControl, SweepError, SweepPoint, SweepSpec, sweep};
pub use dimensionless::DimensionlessParams;
pub use equation::{GearOde, GearTangentOde};
pub use model::{Model, ModelError, StiffnessCache};
pub use orbit::{Continuation, ContinuationSettings, PeriodicOrbit, continuation, find_orbit};
pub use preset::{Preset, PresetError};
pub use range::Range;
pub use regime_map::{MapControl, MapError, MapSpec, compute_rows};
pub use simulate::{Control, Simulation, SimulationError, SimulationSettings, simulate};
pub use stiffness::quadrature::{Guard, QuadratureError, WorkBudget};
pub use stiffness::{MeshSettings, MeshStiffness, mesh_stiffness, mesh_stiffness_within};
