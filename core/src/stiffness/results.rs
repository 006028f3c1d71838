//! What [`super::mesh_stiffness`] returns: the curve over one mesh cycle, each
//! tooth pair in contact with its components ([`Components`]), the Fourier fit,
//! the zones and the compliance shares.
//!
//! Units: stiffness in N/m, lengths in mm, `position` in fractions of a cycle,
//! phases in rad. The JSON field order is the order of the fields here; the
//! components sit flat in it (`hertz`, `bending_1`, …, `foundation_2`, see
//! [`super::terms`]).

use super::MeshSettings;
use super::geometry::PairGeometry;
use super::iso6336::Iso6336;
use super::terms::{Components, Span};
use serde::ser::{Serialize, SerializeMap, Serializer};

/// One harmonic of the stiffness curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Harmonic {
    /// Order (multiple of the mesh frequency).
    pub order: usize,
    /// Amplitude relative to k_m.
    pub amplitude: f64,
    /// Phase φ_n, rad: k ≈ k_m[1 + Σ amplitude cos(2π n pos + φ_n)].
    pub phase: f64,
}

/// One tooth pair in contact at a position.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PairContact {
    /// Contact position on the path (central contacting slice), mm from the start.
    pub path_mm: f64,
    /// Contact radius on member 1 in its evaluation section, mm.
    pub radius_1: f64,
    /// Contact radius on member 2 in its evaluation section, mm.
    pub radius_2: f64,
    /// Slices in contact.
    pub slices_in_contact: usize,
    /// Loaded width on member 2 (sum over contacting slices), mm.
    pub loaded_width_mm: f64,
    /// Width over which the gear's fillet foundation carries the load, mm:
    /// the loaded width, except under [`super::LoadWidth::Effective`].
    pub foundation_width_mm: f64,
    /// The component stiffnesses (sums over the contacting slices), N/m.
    #[serde(flatten)]
    pub components: Components,
    /// Pair stiffness (slices in parallel, each a series chain), N/m.
    pub k: f64,
}

impl PairContact {
    /// The gear's (member 2) compliances without Hertz, µm/N: (the terms over
    /// the tooth's width — bending + shear + axial —, those over the body's —
    /// the foundation).
    pub fn gear_compliance_parts(&self) -> (f64, f64) {
        let gear = &self.components.members[1];
        (
            gear.compliance_um_per_n(Span::Tooth),
            gear.compliance_um_per_n(Span::Body),
        )
    }
}

/// One sample of the curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CurvePoint {
    /// Fraction of the mesh cycle in [0, 1).
    pub position: f64,
    /// Total mesh stiffness, N/m.
    pub k: f64,
    /// Pairs in contact.
    pub pairs: Vec<PairContact>,
}

/// Mean share of each component in the pair compliance, averaged over every
/// (position, pair) sample; the shares sum to 1. Serialised flat: the
/// components, then each member's total (`member_1`, `member_2`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Breakdown {
    /// The share of each component.
    pub shares: Components,
}

impl Breakdown {
    /// The total share of member `i` (0 driver, 1 driven).
    pub fn member(&self, i: usize) -> f64 {
        self.shares.members[i].total()
    }
}

impl Serialize for Breakdown {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(None)?;
        for (name, v) in self.shares.named() {
            map.serialize_entry(&name, &v)?;
        }
        for i in 0..self.shares.members.len() {
            map.serialize_entry(&format!("member_{}", i + 1), &self.member(i))?;
        }
        map.end()
    }
}

/// The result of [`super::mesh_stiffness`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshStiffness {
    /// Mean mesh stiffness k_m, N/m.
    pub km: f64,
    /// First-harmonic amplitude relative to k_m.
    pub k1: f64,
    /// First-harmonic phase φ, rad.
    pub phi: f64,
    /// Orders 1..=8.
    pub harmonics: Vec<Harmonic>,
    /// ε_α.
    pub contact_ratio: f64,
    /// ε_β.
    pub overlap_ratio: f64,
    /// Mean k over positions with exactly one pair in contact, N/m (0 if none; warned).
    pub single_tooth: f64,
    /// Mean k over positions with exactly two pairs, N/m (0 if none; warned).
    pub double_tooth: f64,
    /// Minimum of k over the cycle, N/m.
    pub k_min: f64,
    /// Maximum of k over the cycle, N/m.
    pub k_max: f64,
    /// Mean number of pairs in contact.
    pub mean_pairs: f64,
    /// ISO 6336-1 Method B.
    pub iso6336: Iso6336,
    /// Settings used.
    pub settings: MeshSettings,
    /// Geometry.
    pub geometry: PairGeometry,
    /// Mean compliance shares.
    pub breakdown: Breakdown,
    /// The curve (M points).
    pub curve: Vec<CurvePoint>,
    /// Warnings (fit ranges, fallbacks).
    pub warnings: Vec<String>,
}
