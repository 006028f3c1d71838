//! The entry points: the time-varying mesh stiffness of a pair
//! ([`mesh_stiffness`], [`mesh_stiffness_within`] under a work budget) and
//! the normal force per mesh from the gear shaft's torque (N·m → N).

use super::error::GeometryError;
use super::quadrature;
use super::results::MeshStiffness;
use super::settings::MeshSettings;
use crate::gear::GearPair;

/// Normal force per mesh from a torque on the driven (gear) shaft:
/// F_n = T/(r₂ cos α_n cos β₂) (T in N·m, r₂ in mm → N).
pub fn normal_force_from_gear_torque(pair: &GearPair, torque_nm: f64) -> f64 {
    let m = &pair.driven;
    let b = m.helix_angle_deg.to_radians();
    let r = m.teeth as f64 * m.module_mm / b.cos() / 2.0;
    torque_nm * 1e3 / (r * m.pressure_angle_deg.to_radians().cos() * b.cos())
}

/// Compute the time-varying mesh stiffness of `pair` (unguarded: each
/// integral has its own work bound, see [`quadrature`]).
pub fn mesh_stiffness(
    pair: &GearPair,
    settings: &MeshSettings,
) -> Result<MeshStiffness, GeometryError> {
    super::cycle::compute(pair, settings, &quadrature::WorkBudget::unguarded())
}

/// [`mesh_stiffness`], every integral charged to `work` (see
/// [`quadrature::guarded`]).
pub fn mesh_stiffness_within(
    pair: &GearPair,
    settings: &MeshSettings,
    work: &quadrature::WorkBudget<'_>,
) -> Result<MeshStiffness, GeometryError> {
    super::cycle::compute(pair, settings, work)
}
