//! The warnings of a stiffness computation about the models it used: point
//! Hertz on a line contact, the effective width outside the faces and bores
//! it was fitted over, a width model a parallel pair ignores, the worm's
//! virtual tip. Each message names the key, its value and the range.

use super::geometry::Derived;
use super::{LoadWidth, MeshSettings, WormModel, load_width, setting_word};

pub(super) fn push_unique(w: &mut Vec<String>, s: String) {
    if !w.contains(&s) {
        w.push(s);
    }
}

/// Warnings about the models used (point Hertz on a line contact, the
/// worm's virtual tip).
pub(super) fn model_warnings(
    d: &Derived,
    settings: &MeshSettings,
    crossed: bool,
    warn_point: bool,
    warnings: &mut Vec<String>,
) {
    if warn_point {
        push_unique(
            warnings,
            "hertz = \"point\" needs a point contact; this parallel pair has line contact, so yang-sun (π L E*/2) was used"
                .into(),
        );
    }
    if crossed && settings.load_width == LoadWidth::Effective {
        effective_width_warnings(d, warnings);
    }
    if !crossed && settings.load_width != LoadWidth::default() {
        let word = setting_word(settings.load_width);
        push_unique(
            warnings,
            format!(
                "mesh.load_width = \"{word}\" has no effect on a parallel pair: its line contact is sliced along the face (docs/model.md §3.6)"
            ),
        );
    }
    if crossed && settings.worm_model == WormModel::VirtualSpur {
        let s1 = &d.geometry.driver.section;
        let rho_tip = (s1.tip_radius_mm.powi(2) - s1.base_radius_mm.powi(2)).sqrt();
        if d.rho1_pitch + (d.geometry.path_of_contact_mm - d.s_pitch) > rho_tip {
            push_unique(
                warnings,
                "worm virtual spur gear: the rack-based path of contact reaches beyond its virtual tip; contact radius clamped at the tip"
                    .into(),
            );
        }
    }
}

/// The gear's face and bore against the box [`LoadWidth::Effective`] was
/// fitted in (docs/model.md §11).
fn effective_width_warnings(d: &Derived, warnings: &mut Vec<String>) {
    let g = &d.geometry.driven;
    let m = g.normal_module_mm;
    let mut warn = |key: &str, mm: f64, range: String, note: &str| {
        push_unique(
            warnings,
            format!(
                "mesh.load_width = \"effective\": {key} = {} is {} normal modules, outside the {range} its law was fitted over (docs/model.md §11){note}",
                crate::numfmt::msg_num(mm),
                crate::numfmt::sig(mm / m, 3),
            ),
        );
    };
    let (lo, hi) = load_width::FITTED_FACE_MODULES;
    let face = g.face_width_mm / m;
    if face < lo || face > hi {
        let note = if face < lo {
            "; the foundation width is scaled with the face below it"
        } else {
            ""
        };
        warn(
            "driven.face_width_mm",
            g.face_width_mm,
            format!("{lo}–{hi}"),
            note,
        );
    }
    let max_bore = load_width::FITTED_BORE_MODULES;
    if g.bore_radius_mm / m > max_bore {
        warn(
            "driven.bore_radius_mm",
            g.bore_radius_mm,
            format!("0–{max_bore}"),
            "",
        );
    }
}
