//! Plain data describing a gear pair: members, materials and the kind of pair.
//!
//! Units follow the preset file: lengths in millimetres, angles in degrees,
//! Young's modulus in MPa (N/mm²), density in g/cm³. These types carry no
//! behaviour beyond validation-free accessors; geometry and stiffness live in
//! [`crate::stiffness`], and the preset layer validates ranges.

use serde::{Deserialize, Serialize};

/// Which kind of gear pair a preset describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PairKind {
    /// Crossed axes (Σ = β1 + β2 = 90°): a cylindrical worm driving a helical gear.
    WormHelical,
    /// Parallel axes, straight teeth (both helix angles 0).
    Spur,
    /// Parallel axes, helical teeth of equal helix angle and opposite hand.
    Helical,
}

impl PairKind {
    /// The preset spelling (`worm-helical`, `spur`, `helical`).
    pub fn as_str(self) -> &'static str {
        match self {
            PairKind::WormHelical => "worm-helical",
            PairKind::Spur => "spur",
            PairKind::Helical => "helical",
        }
    }
}

/// Isotropic linear-elastic material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Young's modulus E, MPa (= N/mm²).
    pub youngs_modulus_mpa: f64,
    /// Poisson's ratio ν, dimensionless.
    pub poisson_ratio: f64,
    /// Density ρ, g/cm³.
    pub density_g_cm3: f64,
}

/// One member of the pair as the user specifies it (normal-section data).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MemberSpec {
    /// Normal module m_n, mm.
    pub module_mm: f64,
    /// Normal pressure angle α_n, degrees.
    pub pressure_angle_deg: f64,
    /// Number of teeth (starts, for a worm). Signed so that a negative value
    /// reaches validation and gets a clear error instead of a type error.
    pub teeth: i64,
    /// Face width b, mm.
    pub face_width_mm: f64,
    /// Helix angle β at the reference cylinder, degrees (0 for spur).
    pub helix_angle_deg: f64,
    /// Profile shift coefficient x, dimensionless.
    pub profile_shift: f64,
    /// Bore (shaft) radius r_int, mm — used by the fillet-foundation model.
    pub bore_radius_mm: f64,
    /// Name of an entry of the preset's `[materials]` table.
    pub material: String,
}

/// A member with its material resolved: what the stiffness engine consumes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Member {
    /// Normal module m_n, mm.
    pub module_mm: f64,
    /// Normal pressure angle α_n, degrees.
    pub pressure_angle_deg: f64,
    /// Number of teeth (starts).
    pub teeth: i64,
    /// Face width, mm.
    pub face_width_mm: f64,
    /// Reference helix angle, degrees.
    pub helix_angle_deg: f64,
    /// Profile shift coefficient.
    pub profile_shift: f64,
    /// Bore radius, mm.
    pub bore_radius_mm: f64,
    /// Material data.
    pub material: Material,
}

/// Basic-rack / tooth-form coefficients shared by both members (multiples of m_n).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToothForm {
    /// Addendum coefficient h_a* (standard 1.0).
    pub addendum_coefficient: f64,
    /// Dedendum coefficient h_f* = h_a* + c* (standard 1.25).
    pub dedendum_coefficient: f64,
    /// Rack tip radius coefficient ρ_fP* (standard 0.38).
    pub tip_radius_coefficient: f64,
}

impl Default for ToothForm {
    fn default() -> Self {
        ToothForm {
            addendum_coefficient: 1.0,
            dedendum_coefficient: 1.25,
            tip_radius_coefficient: 0.38,
        }
    }
}

/// The pair handed to the stiffness engine: driver (index 1, the worm in the
/// source) and driven member (index 2, the helical gear).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearPair {
    /// Kind of pair.
    pub kind: PairKind,
    /// Driving member (1).
    pub driver: Member,
    /// Driven member (2).
    pub driven: Member,
    /// Tooth form of both members.
    pub tooth_form: ToothForm,
}
