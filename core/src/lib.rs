//! gearscope-core: the numerical core of gearscope — gear geometry, mesh
//! stiffness, the dimensionless gear equation, its solver, analysis, sweeps and
//! presets as typed data (the model is stated in `docs/model.md`).
//!
//! The library is pure: it never prints and never touches a terminal, and it
//! forbids `unsafe` code (its `[lints]`). Errors are typed (`thiserror`) with
//! the offending field, value and allowed range. Every number it formats goes
//! through [`numfmt`].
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
pub mod budget;
pub mod diagnose;
pub mod dimensionless;
pub mod equation;
pub mod gear;
pub mod numfmt;
pub mod orbit;
pub mod physical;
pub mod preset;
pub mod range;
pub mod regime_map;
pub mod simulate;
pub mod solver;
pub mod stiffness;

// The items most callers need, at the crate root. The modules stay public for
// the rest (the application uses them by path).
pub use analysis::{ImpactClass, Regime, RegimeKind};
pub use bifurcation::{Direction, Sweep, SweepError, SweepPoint, SweepSpec, sweep};
pub use dimensionless::DimensionlessParams;
pub use orbit::{Continuation, ContinuationSettings, PeriodicOrbit, continuation, find_orbit};
pub use physical::{Model, ModelError, StiffnessCache};
pub use preset::{Preset, PresetError};
pub use regime_map::{MapControl, MapError, MapSpec, compute_rows};
pub use simulate::{Control, Simulation, SimulationError, SimulationSettings, simulate};
pub use stiffness::quadrature::{Guard, QuadratureError, WorkBudget};
pub use stiffness::{MeshSettings, MeshStiffness, mesh_stiffness, mesh_stiffness_within};
