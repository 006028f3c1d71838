//! Periodic orbits exactly: single and multiple shooting on the stroboscopic
//! map, Floquet multipliers, pseudo-arclength continuation in one parameter
//! and the curves of its special points in two (docs/model.md §10).

pub mod continuation;
pub mod curves;
pub mod family;
pub mod floquet;
pub(crate) mod linalg;
pub(crate) mod locate;
pub mod multishoot;
pub mod periodic_orbit;
pub mod segments;
pub mod settle;
pub mod shooting;
pub mod shooting_options;
pub(crate) mod step_failure;
pub mod turning;

pub use continuation::{
    Branch, BranchPoint, Cascade, CascadeStep, Continuation, ContinuationError,
    ContinuationSettings, SpecialKind, SpecialPoint, cascade, continuation,
};
pub use family::{FamilyError, PresetFamily};
pub use floquet::{Floquet, floquet};
pub use shooting::{
    MAX_PERIOD, MapResult, PeriodicOrbit, ShootingError, ShootingOptions, find_orbit,
    stroboscopic_map,
};
