//! The mesh stiffness over one mesh cycle: the curve at M positions
//! ([`super::contact`]), its summaries ([`super::summary`]), the ISO 6336
//! cross-check and the warnings; and the gear's sample for the effective
//! width's fit.
//!
//! Units: stiffness in N/m; `position` in fractions of a cycle; s (the
//! position along the path of contact) in mm from the start of contact.

use super::contact::Ctx;
use super::geometry::{self, Derived};
use super::iso6336::{self, Iso6336, Iso6336Input};
use super::quadrature::WorkBudget;
use super::results::{CurvePoint, MeshStiffness};
use super::summary::{breakdown_of, harmonics_of, zone_mean};
use super::terms::Span;
use super::warnings::{model_warnings, push_unique};
use super::{GeometryError, MeshSettings, load_width};
use crate::gear::{GearPair, PairKind};

/// The gear (member 2) of a crossed pair at path position `s` with `pairs`
/// tooth pairs sharing the load, as the effective-width fit needs it
/// (`gearscope_fe::width_fit`): the law's inputs and the gear's compliances per
/// unit width, µm/N·mm, of its tooth terms (bending + shear + axial) and of
/// its foundation. The gear's compliance under widths (w_T, w_F) is
/// `tooth / w_T + foundation / w_F`.
pub fn gear_width_sample(
    pair: &GearPair,
    settings: &MeshSettings,
    s: f64,
    pairs: usize,
) -> Result<load_width::WidthSample, GeometryError> {
    check_settings(settings)?;
    if pair.kind != PairKind::WormHelical {
        return Err(GeometryError::NotCrossed {
            field: "pair.kind".into(),
            kind: pair.kind.as_str().into(),
        });
    }
    let work = WorkBudget::unguarded();
    let mut warnings = Vec::new();
    let d = geometry::derive(pair, settings.worm_model, &mut warnings)?;
    let g = d.geometry.path_of_contact_mm;
    if !(0.0..=g).contains(&s) {
        return Err(GeometryError::OutOfRange {
            field: "s_mm".into(),
            value: s,
            allowed: format!("the path of contact, [0, {}] mm", crate::numfmt::msg_num(g)),
        });
    }
    let ctx = Ctx::new(&d, pair, settings, &work);
    let (_, m2) = ctx.members(s);
    let (_, half) = ctx.contact_ellipse(s, settings.load_n / pairs.max(1) as f64);
    Ok(load_width::WidthSample {
        inputs: ctx.width_inputs(1, s, m2.height_above_root, 2.0 * half[1]),
        tooth_um_mm: m2.per_mm(ctx.e[1], Span::Tooth),
        foundation_um_mm: m2.per_mm(ctx.e[1], Span::Body),
    })
}

fn check_settings(s: &MeshSettings) -> Result<(), GeometryError> {
    let bad = |field: &str, v: f64, allowed: &str| GeometryError::OutOfRange {
        field: field.into(),
        value: v,
        allowed: allowed.into(),
    };
    if s.slices == 0 || s.slices > 10_000 {
        return Err(bad("settings.slices", s.slices as f64, "1..=10000"));
    }
    if s.positions < 8 || s.positions > 1_000_000 {
        return Err(bad("settings.positions", s.positions as f64, "8..=1000000"));
    }
    if !s.load_n.is_finite() {
        return Err(GeometryError::NonFinite {
            field: "settings.load_n".into(),
            value: s.load_n,
        });
    }
    if s.load_n <= 0.0 {
        return Err(bad("settings.load_n", s.load_n, "> 0"));
    }
    Ok(())
}

/// The curve over one mesh cycle (M positions).
fn curve_of(ctx: &Ctx, crossed: bool, warn_point: &mut bool) -> Vec<CurvePoint> {
    let mpos = ctx.settings.positions;
    (0..mpos)
        .map(|i| {
            let t = i as f64 / mpos as f64;
            let pairs = if crossed {
                ctx.crossed_at(t)
            } else {
                ctx.parallel_at(t, warn_point)
            };
            CurvePoint {
                position: t,
                k: pairs.iter().map(|p| p.k).sum(),
                pairs,
            }
        })
        .collect()
}

/// ISO 6336-1 Method B cross-check of the pair.
fn iso_check(
    pair: &GearPair,
    d: &Derived,
    settings: &MeshSettings,
    e: [f64; 2],
    crossed: bool,
) -> Iso6336 {
    let g = &d.geometry;
    let beta2 = pair.driven.helix_angle_deg.to_radians().abs();
    let an = pair.driven.pressure_angle_deg.to_radians();
    let width = if crossed {
        pair.driven.face_width_mm
    } else {
        g.contact_width_mm
    };
    iso6336::method_b(&Iso6336Input {
        zn: [g.driver.virtual_teeth, g.driven.virtual_teeth],
        x: [pair.driver.profile_shift, pair.driven.profile_shift],
        beta: beta2,
        h_fp: pair.tooth_form.dedendum_coefficient,
        alpha_pn_deg: pair.driven.pressure_angle_deg,
        load_per_width: settings.load_n * an.cos() * beta2.cos() / width,
        eps_alpha: g.contact_ratio,
        e,
        face_width_mm: width,
        c_r: 1.0,
        applicable: !crossed,
    })
}

pub(crate) fn compute(
    pair: &GearPair,
    settings: &MeshSettings,
    work: &WorkBudget<'_>,
) -> Result<MeshStiffness, GeometryError> {
    check_settings(settings)?;
    let mut warnings = Vec::new();
    let d = geometry::derive(pair, settings.worm_model, &mut warnings)?;
    let ctx = Ctx::new(&d, pair, settings, work);
    let crossed = pair.kind == PairKind::WormHelical;
    let mut warn_point = false;
    let curve = curve_of(&ctx, crossed, &mut warn_point);
    model_warnings(&d, settings, crossed, warn_point, &mut warnings);
    let mpos = curve.len() as f64;
    let km = curve.iter().map(|p| p.k).sum::<f64>() / mpos;
    if !(km.is_finite() && km > 0.0) {
        return Err(GeometryError::OutOfRange {
            field: "mesh_stiffness".into(),
            value: km,
            allowed: "a positive finite mean stiffness".into(),
        });
    }
    let harmonics = harmonics_of(&curve, km);
    let (single, double) = (zone_mean(&curve, 1), zone_mean(&curve, 2));
    if single.is_none() {
        push_unique(
            &mut warnings,
            "no position with exactly one pair in contact: single_tooth = 0".into(),
        );
    }
    if double.is_none() {
        push_unique(
            &mut warnings,
            "no position with exactly two pairs in contact: double_tooth = 0".into(),
        );
    }
    let breakdown = breakdown_of(&curve);
    let iso = iso_check(pair, &d, settings, ctx.e, crossed);
    if crossed {
        push_unique(
            &mut warnings,
            "ISO 6336 excludes crossed axes: the Method B values are an order-of-magnitude check only".into(),
        );
    }
    let kmin = curve.iter().map(|p| p.k).fold(f64::INFINITY, f64::min);
    let kmax = curve.iter().map(|p| p.k).fold(0.0, f64::max);
    let mean_pairs = curve.iter().map(|p| p.pairs.len() as f64).sum::<f64>() / mpos;
    let g = &d.geometry;
    Ok(MeshStiffness {
        km,
        k1: harmonics[0].amplitude,
        phi: harmonics[0].phase,
        harmonics,
        contact_ratio: g.contact_ratio,
        overlap_ratio: g.overlap_ratio,
        single_tooth: single.unwrap_or(0.0),
        double_tooth: double.unwrap_or(0.0),
        k_min: kmin,
        k_max: kmax,
        mean_pairs,
        iso6336: iso,
        settings: settings.clone(),
        geometry: d.geometry,
        breakdown,
        curve,
        warnings,
    })
}

#[cfg(test)]
mod tests;
