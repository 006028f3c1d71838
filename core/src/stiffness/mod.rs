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
mod contact;
pub mod cycle;
pub mod geometry;
pub mod iso6336;
pub mod load_width;
mod member;
pub mod quadrature;
pub mod results;
mod summary;
pub mod terms;
pub mod tooth;
mod warnings;

pub use cycle::gear_width_sample;
pub use geometry::{MemberGeometry, PairGeometry, SectionGeometry, SectionKind};
pub use iso6336::Iso6336;
pub use results::{Breakdown, CurvePoint, Harmonic, MeshStiffness, PairContact};
pub use terms::{Components, Span, Term, Terms};
pub use tooth::{ToothKind, ToothProfile};

use crate::gear::GearPair;
use serde::{Deserialize, Serialize};

/// Hertz contact model (named in every report through `settings.hertz`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HertzModel {
    /// k_h = π L E*/2 (Yang & Sun 1985 for one material). Default.
    #[default]
    YangSun,
    /// The source's literal π L E*/8.
    Source,
    /// Hertz elliptical point contact (crossed flanks), tangent stiffness 3F/(2δ)
    /// at the pair load `load_n / pairs in contact`. Falls back to `yang-sun`
    /// (with a warning) for parallel pairs, whose contact is a line.
    Point,
}

/// How the worm tooth is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WormModel {
    /// The worm thread as a straight-sided rack tooth in the normal section,
    /// consistent with the contact-ratio model (worm as rack). Default.
    #[default]
    Rack,
    /// The worm as its virtual spur gear in the normal section
    /// (z_n = z/(cos²β_b cos β) ≈ 65.8); contact radius clamped at its tip.
    VirtualSpur,
}

/// How the contact ellipse limits the loaded tooth width of the crossed pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadWidth {
    /// Projection of the contact ellipse on the tooth's generator, widened by
    /// 45° load dispersion down to the root on both sides (+2·height of the
    /// contact above the root), capped at the tooth length b/cos β (the
    /// default before the 3-D check: up to 2× the FE near the root).
    Dispersed,
    /// The bare projection of the contact ellipse on the generator (the source's Δ_b).
    Ellipse,
    /// The whole tooth length b/cos β (upper bound, line-contact-like).
    FullFace,
    /// Two widths fitted to the built-in 3-D FE ([`load_width`]): the
    /// tooth's terms over a plate-like spread of the ellipse, the foundation
    /// over the rim's spread along the face (docs/model.md §11). Default.
    #[default]
    Effective,
}

/// Which tooth the potential energy method integrates over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ToothModel {
    /// The classical base-circle cantilever with a rectangular block down to
    /// the root circle; Sainsot's θ_f from the involute or the block (the
    /// default before the FE checks: 12–30 % too compliant against them).
    Block,
    /// The real tooth: involute then the trochoidal fillet down to the
    /// fillet–root junction, Sainsot's θ_f, S_f, u_f at that junction
    /// (docs/model.md §11), with the foundation and root
    /// correction fitted to the built-in FE (`gearscope_fe::foundation_fit`). Default.
    #[default]
    Fillet,
}

/// A setting's word as presets and reports spell it (`effective`,
/// `full-face`, `fillet`): its serde name, the one source of the words.
pub fn setting_word<T: Serialize>(v: T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}

/// Settings of the mesh computation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MeshSettings {
    /// Slices along the face width (parallel helical pairs; docs/model.md §3.6).
    pub slices: usize,
    /// Positions per mesh cycle.
    pub positions: usize,
    /// Hertz model.
    pub hertz: HertzModel,
    /// Normal force per mesh, N (Point Hertz, contact ellipse, ISO low-load factor).
    /// Default: the source's T = 0.059 N·m on the gear shaft,
    /// F_n = T/(r cos α_n cos β) = 13.95 N.
    pub load_n: f64,
    /// Worm model.
    pub worm_model: WormModel,
    /// Loaded width model of the crossed pair.
    pub load_width: LoadWidth,
    /// Tooth model of the potential energy method.
    pub tooth_model: ToothModel,
}

impl Default for MeshSettings {
    fn default() -> Self {
        MeshSettings {
            slices: 40,
            positions: 720,
            hertz: HertzModel::YangSun,
            load_n: 13.95,
            worm_model: WormModel::Rack,
            load_width: LoadWidth::Effective,
            tooth_model: ToothModel::Fillet,
        }
    }
}

/// Invalid geometry or settings. `field` names the offending input
/// (`driver.teeth`, `driven.helix_angle_deg`, `settings.slices`, …).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// A non-finite number.
    #[error("{field} = {value} is not a finite number")]
    NonFinite {
        /// Field.
        field: String,
        /// Value.
        value: f64,
    },
    /// A value outside its allowed range.
    #[error("{field} = {value} is out of range (allowed: {allowed})")]
    OutOfRange {
        /// Field.
        field: String,
        /// Value.
        value: f64,
        /// Allowed range.
        allowed: String,
    },
    /// Too few teeth for the profile shift: the generating rack undercuts the root.
    #[error(
        "{field} = {teeth} is undercut at profile shift {profile_shift}: at least {min_teeth:.3} teeth are needed (or a larger shift)"
    )]
    Undercut {
        /// Field.
        field: String,
        /// Teeth given.
        teeth: i64,
        /// Profile shift.
        profile_shift: f64,
        /// Minimum teeth without undercut.
        min_teeth: f64,
    },
    /// Bore not inside the root circle.
    #[error("{field} = {bore_mm} mm must be smaller than the root radius {root_radius_mm:.4} mm")]
    BoreTooLarge {
        /// Field.
        field: String,
        /// Bore radius.
        bore_mm: f64,
        /// Root radius.
        root_radius_mm: f64,
    },
    /// Contact ratio below one.
    #[error("{field} = {value:.4} is out of range (allowed: {allowed})")]
    ContactRatio {
        /// Field.
        field: String,
        /// Value.
        value: f64,
        /// Allowed range.
        allowed: String,
    },
    /// Crossed pair whose helix angles don't sum to 90°.
    #[error(
        "{field}: worm-helical pairs need |β1| + |β2| = 90° (got {driver_deg}° + {driven_deg}° = {sum_deg}°); other shaft angles are not supported"
    )]
    ShaftAngle {
        /// Field.
        field: String,
        /// Driver helix angle.
        driver_deg: f64,
        /// Driven helix angle.
        driven_deg: f64,
        /// Sum.
        sum_deg: f64,
    },
    /// Mating members disagree.
    #[error("{field} = {value} must equal the mating member's {expected}")]
    Mismatch {
        /// Field.
        field: String,
        /// Value.
        value: f64,
        /// Expected.
        expected: f64,
    },
    /// A crossed-pair computation asked of another kind of pair.
    #[error(
        "{field} = {kind}: only a crossed pair has a loaded width to fit (allowed: worm-helical)"
    )]
    NotCrossed {
        /// Field.
        field: String,
        /// The pair kind given.
        kind: String,
    },
    /// The path of contact reaches below a base or root circle.
    #[error("{field}: interference, roll length {value:.4} mm ({allowed})")]
    Interference {
        /// Field.
        field: String,
        /// Roll length at the start/end of contact, mm.
        value: f64,
        /// Condition.
        allowed: String,
    },
}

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
    cycle::compute(pair, settings, &quadrature::WorkBudget::unguarded())
}

/// [`mesh_stiffness`], every integral charged to `work` (see
/// [`quadrature::guarded`]).
pub fn mesh_stiffness_within(
    pair: &GearPair,
    settings: &MeshSettings,
    work: &quadrature::WorkBudget<'_>,
) -> Result<MeshStiffness, GeometryError> {
    cycle::compute(pair, settings, work)
}
