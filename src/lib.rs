//! gearscope: time-varying mesh stiffness and nonlinear dynamics of a worm +
//! helical gear pair (see `MODEL.md` in the shared folder and README.md).
//!
//! The library is pure: it never prints and never touches a terminal. Errors
//! are typed (`thiserror`) with the offending field, value and allowed range.

pub mod analysis;
pub mod bifurcation;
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
