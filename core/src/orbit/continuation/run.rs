//! What one branch of a continuation produced ([`BranchRun`]), filled by the
//! driver and by the location of special points.

use super::switching::Seed;
use super::types::{Branch, SpecialPoint};

/// What one branch produced.
pub(super) struct BranchRun {
    pub(super) branch: Branch,
    pub(super) special: Vec<SpecialPoint>,
    pub(super) seeds: Vec<Seed>,
    pub(super) steps: u64,
    pub(super) cancelled: bool,
    /// The seed's point and tangent (to recognise a closed branch).
    pub(super) first: ([f64; 3], [f64; 3]),
    /// The farthest the branch has been from its seed.
    pub(super) reach: f64,
}
