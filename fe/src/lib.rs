//! gearscope-fe: the finite-element checks of gearscope's stiffness model
//! (docs/model.md §11), on top of the core (`gearscope-core`):
//!
//! - the 2-D check of one member ([`planar`]: the whole gear on a P2 triangle
//!   mesh, [`gear_mesh`], clamped at the bore or at the root circle), its
//!   validation grids ([`validation`]) and the least-squares fit of the real
//!   tooth's foundation to them ([`foundation_fit`], the table
//!   `gearscope_core::stiffness::components::FILLET_FIT`);
//! - the 3-D check of the crossed pair's gear ([`solid`]: 15-node wedges swept
//!   along the helix; [`solid_gear`]: the gear under the PEM's Hertz ellipse)
//!   and the fit of the effective loaded width to its cached results
//!   ([`width_fit`], the table `gearscope_core::stiffness::load_width::FITTED`).
//!
//! The core's stiffness code only cites this crate; a build of the dynamics
//! alone (`cargo build -p gearscope-core`) does not compile the sparse
//! solver, the mesher or the nonlinear least squares. Like the core, this
//! crate never prints and has no unsafe code. Units: mm, N, MPa; compliances
//! in µm·mm/N (2-D, per mm of face) or µm/N (3-D, the whole gear).

pub mod foundation_fit;
pub mod gear_mesh;
pub mod planar;
pub mod solid;
pub mod solid_gear;
pub mod validation;
pub mod width_fit;

pub(crate) use planar::on_flank;
pub use planar::{
    Clamp, FeError, FeResult, MAX_TEETH, Plane, compliance, compliance_clamped, load_half_width,
    max_spacing,
};
