//! The validation grid of issue 9 for the real-tooth PEM against the built-in
//! FE: standard steel spur gears (m 2 mm, 20°, h_a* 1, h_f* 1.25, ρ* 0.38,
//! E 206 GPa, ν 0.3, plane stress, 1 mm face) with z ∈ {17, 20, 25, 40, 60,
//! 100}, r_f/r_bore ∈ {1.5, 3, 6} and x ∈ {−0.3, 0, +0.5}; 15 contact radii on
//! the path of contact with an identical mate (from its start of contact, or
//! the form radius if that is higher, to just below the tip).

use crate::stiffness::geometry::{inv, inv_inverse};
use crate::stiffness::tooth::{Cutter, ToothProfile};

/// One gear of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridCase {
    /// Teeth.
    pub teeth: u32,
    /// Profile shift.
    pub shift: f64,
    /// r_f / r_bore.
    pub bore_ratio: f64,
}

/// Young's modulus of the grid, MPa.
pub const E_MPA: f64 = 206_000.0;
/// Poisson ratio of the grid.
pub const NU: f64 = 0.3;

/// Every case of the grid.
pub fn cases() -> Vec<GridCase> {
    let mut v = Vec::new();
    for teeth in [17, 20, 25, 40, 60, 100] {
        for shift in [-0.3, 0.0, 0.5] {
            for bore_ratio in [1.5, 3.0, 6.0] {
                v.push(GridCase {
                    teeth,
                    shift,
                    bore_ratio,
                });
            }
        }
    }
    v
}

/// The tooth of a case.
pub fn tooth(c: &GridCase) -> Result<ToothProfile, crate::stiffness::GeometryError> {
    ToothProfile::gear(
        c.teeth as f64,
        &Cutter {
            module_mm: 2.0,
            alpha: 20f64.to_radians(),
            addendum: 1.0,
            dedendum: 1.25,
            tip_radius: 0.38,
            shift: c.shift,
        },
        "driven",
    )
}

/// `n` contact radii on the path with an identical mate.
pub fn path_radii(p: &ToothProfile, n: usize) -> Vec<f64> {
    let a = p.pressure_angle_rad;
    let z = p.teeth;
    let aw = inv_inverse(inv(a) + 2.0 * p.profile_shift * a.tan() / z);
    let centre = 2.0 * p.pitch_radius_mm * a.cos() / aw.cos();
    let rb = p.base_radius_mm;
    let rho_tip = (p.tip_radius_mm.powi(2) - rb * rb).sqrt();
    let rho0 = (centre * aw.sin() - rho_tip).max(0.0);
    let r0 = (rb * rb + rho0 * rho0).sqrt().max(p.form_radius_mm);
    let r1 = p.tip_radius_mm - 0.01 * (p.tip_radius_mm - r0);
    (0..n)
        .map(|i| r0 + (r1 - r0) * i as f64 / (n - 1).max(1) as f64)
        .collect()
}
