//! gearscope: time-varying mesh stiffness and nonlinear dynamics of a worm +
//! helical gear pair (see `MODEL.md` in the shared folder and README.md).
//!
//! The library is pure: it never prints and never touches a terminal. Errors
//! are typed (`thiserror`) with the offending field, value and allowed range.
//!
//! The path from a preset to a labelled response:
//!
//! ```
//! use gearscope::analysis::RegimeKind;
//! use gearscope::physical::Model;
//! use gearscope::preset::Preset;
//! use gearscope::simulate::{Control, SimulationSettings, simulate};
//!
//! // The linear limit of MODEL.md §4: no impact, a period-1 response whose
//! // Lyapunov exponents are both −ζc.
//! let preset = Preset::builtin("linear-textbook")?;
//! let model = Model::from_preset(&preset)?;
//! let sim = simulate(&model.params, &SimulationSettings::from_preset(&preset), &Control::default())?;
//! assert_eq!(sim.regime.kind, RegimeKind::Periodic);
//! assert_eq!(sim.regime.period, Some(1));
//! let [l1, l2] = sim.lyapunov_exponents.unwrap();
//! let zeta_c = model.params.zeta * model.params.c;
//! assert!((l1 + zeta_c).abs() < 0.01 * zeta_c && (l2 + zeta_c).abs() < 0.01 * zeta_c);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod analysis;
pub mod bifurcation;
pub mod fe;
pub mod gear;
pub mod model;
pub mod ode;
pub mod physical;
pub mod plot;
pub mod preset;
pub mod reproduce;
pub mod simulate;
pub mod solver;
pub mod stiffness;
