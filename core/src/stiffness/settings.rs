//! The settings of the mesh computation: the Hertz, worm, loaded-width and
//! tooth models and the discretisation ([`MeshSettings`]); a setting's word as
//! presets and reports spell it ([`setting_word`]). Units: forces in N.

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
    /// Two widths fitted to the built-in 3-D FE ([`load_width`](super::load_width)): the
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
