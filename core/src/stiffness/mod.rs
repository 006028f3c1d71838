//! Time-varying mesh stiffness by the improved potential-energy method, with an
//! ISO 6336-1 Method B cross-check.
//!
//! Units and conventions (see docs/model.md §3):
//! - Inputs follow [`crate::gear`]: mm, degrees, MPa. Stiffnesses are in **N/m**
//!   (SI), ISO values in N/(mm·µm), radii in mm, angles in rad unless a field
//!   name says `_deg`.
//! - Member 1 = driver (the worm of the source), member 2 = driven gear.
//! - One mesh cycle = one base pitch of the contact along the path; `position`
//!   is the fraction of that cycle, 0 when a tooth pair enters contact at the
//!   start of the active path (driven tip). k(t) ≈ k_m[1 + k1 cos(2π·position + φ)].
//! - Parallel pairs are evaluated in the transverse section and k is along the
//!   transverse line of action (the usual PEM convention). The crossed
//!   worm–gear pair is evaluated in the normal section (virtual spur gear of the
//!   gear; worm as rack or virtual spur gear, [`WormModel`]) and k is along the
//!   common normal (the line of action of the point contact).
//! - Per pair in contact, slices act in parallel and each slice is its own
//!   series chain (Hertz + both teeth); the per-pair component values reported
//!   in [`PairContact`] are the sums over the contacting slices of each
//!   component (equivalent per-pair component stiffness), indexed by
//!   [`Term`] and member ([`terms`]).
//!
//! The library never prints: warnings are collected in [`MeshStiffness::warnings`].

pub mod components;
mod compute;
mod contact;
pub mod cycle;
mod error;
pub mod geometry;
mod involute;
pub mod iso6336;
pub mod load_width;
mod member;
pub mod quadrature;
pub mod results;
mod settings;
mod summary;
pub mod terms;
pub mod tooth;
mod warnings;

pub use compute::{mesh_stiffness, mesh_stiffness_within, normal_force_from_gear_torque};
pub use cycle::gear_width_sample;
pub use error::GeometryError;
pub use geometry::{MemberGeometry, PairGeometry, SectionGeometry, SectionKind};
pub use iso6336::Iso6336;
pub use results::{Breakdown, CurvePoint, Harmonic, MeshStiffness, PairContact};
pub use settings::{HertzModel, LoadWidth, MeshSettings, ToothModel, WormModel, setting_word};
pub use terms::{Components, Span, Term, Terms};
pub use tooth::{ToothKind, ToothProfile};
