//! Gear and pair geometry from normal-section data, with validation.
//!
//! Units: lengths in mm, angles in radians internally; serialized fields carry
//! their unit in the name (`_mm`, `_deg`, `_rad`). Member 1 is the driver (the
//! worm in the source), member 2 the driven gear.
//!
//! Per member: m_t = m_n/cos β, tan α_t = tan α_n/cos β, r = z m_t/2,
//! r_b = r cos α_t, r_a = r + (h_a* + x) m_n, r_f = r − (h_f* − x) m_n (no tip
//! shortening), sin β_b = sin β cos α_n, z_n = z/(cos²β_b cos β).
//!
//! Evaluation section (where the tooth is a spur tooth for the potential-energy
//! method): parallel pairs use the **transverse** section (z, α_t, r_b). The
//! crossed worm–gear pair uses the **normal** section of each member (both
//! flanks share the normal line of action there): the gear is its virtual spur
//! gear (z_n, m_n, α_n); the worm is a rack ([`WormModel::Rack`], default) or its
//! virtual spur gear ([`WormModel::VirtualSpur`]).
//!
//! Contact kinematics: parallel pairs — working transverse pressure angle from
//! inv α_wt = inv α_t + 2 tan α_n (x1+x2)/(z1+z2) (Newton), a_w = a cos α_t/cos α_wt,
//! path g = √(r_a1²−r_b1²) + √(r_a2²−r_b2²) − a_w sin α_wt, ε_α = g/p_bt.
//! Crossed pair (Σ = β1 + β2 = 90°, docs/model.md §2): the worm acts as a rack in the
//! gear's normal section: g = [√(r_va2²−r_vb2²) − r_vb2 tan α_n] + (h_a*+x1) m_n / sin α_n,
//! ε = g/p_bn with p_bn = π m_n cos α_n. The exact crossed-helical value (line of
//! action = intersection of the two base planes) is reported alongside.
//! Profile shifts of a crossed pair enter tip/root radii and tooth thickness
//! only; its centre distance is r1 + r2 + (x1+x2) m_n.

use super::GeometryError;
use super::WormModel;
pub use super::involute::{inv, inv_inverse};
use super::tooth::{Cutter, ToothProfile};
use crate::gear::{GearPair, Member, PairKind};
use serde::Serialize;
use std::f64::consts::PI;

/// Which section a member is evaluated in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SectionKind {
    /// Transverse section (parallel pairs).
    Transverse,
    /// Virtual spur gear in the normal section.
    NormalVirtual,
    /// Rack in the normal section (worm).
    Rack,
}

/// The spur-tooth section in which a member's tooth compliance is evaluated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SectionGeometry {
    /// Kind of section.
    pub kind: SectionKind,
    /// Tooth count of the section (virtual count in the normal section).
    pub teeth: f64,
    /// Module of the section, mm.
    pub module_mm: f64,
    /// Pressure angle of the section, degrees.
    pub pressure_angle_deg: f64,
    /// Pitch radius, mm.
    pub pitch_radius_mm: f64,
    /// Base radius, mm.
    pub base_radius_mm: f64,
    /// Tip radius, mm.
    pub tip_radius_mm: f64,
    /// Root radius, mm.
    pub root_radius_mm: f64,
    /// Bore radius used by the fillet model, mm (0 = solid).
    pub bore_radius_mm: f64,
    /// Half tooth angle on the base circle α2, rad.
    pub alpha2_rad: f64,
    /// Half tooth angle at the root circle θ_f (Sainsot), rad.
    pub theta_f_rad: f64,
    /// h_f = r_f/r_int before clamping (None for a solid shaft).
    pub h_f_raw: Option<f64>,
    /// h_f used (clamped to the Sainsot box).
    pub h_f: f64,
    /// θ_f used (clamped to the Sainsot box), rad.
    pub theta_f_used_rad: f64,
    /// Rack only: half tooth thickness on the pitch line, mm.
    pub rack_half_thickness_mm: f64,
    /// Rack only: root line below the pitch line (negative), mm.
    pub rack_root_mm: f64,
    /// θ_f at the real fillet–root junction (a rack: of the virtual spur
    /// gear), rad — used unclamped by the `fillet` tooth model.
    pub theta_f_fillet_rad: f64,
    /// The real tooth (involute + trochoidal fillet, or the rack's straight
    /// flank + root rounding) with its form radius and fillet–root junction.
    pub tooth: ToothProfile,
}

/// Derived geometry of one member.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MemberGeometry {
    /// Teeth (starts).
    pub teeth: i64,
    /// Normal module, mm.
    pub normal_module_mm: f64,
    /// Transverse module m_t, mm.
    pub transverse_module_mm: f64,
    /// Normal pressure angle, degrees.
    pub normal_pressure_angle_deg: f64,
    /// Transverse pressure angle α_t, degrees.
    pub transverse_pressure_angle_deg: f64,
    /// Reference helix angle, degrees.
    pub helix_angle_deg: f64,
    /// Base helix angle β_b, degrees.
    pub base_helix_angle_deg: f64,
    /// Pitch (reference) radius, mm.
    pub pitch_radius_mm: f64,
    /// Base radius, mm.
    pub base_radius_mm: f64,
    /// Tip radius, mm.
    pub tip_radius_mm: f64,
    /// Root radius, mm.
    pub root_radius_mm: f64,
    /// Bore radius, mm.
    pub bore_radius_mm: f64,
    /// Virtual number of teeth z_n = z/(cos²β_b cos β).
    pub virtual_teeth: f64,
    /// Transverse half tooth angle on the base circle α2, rad.
    pub half_tooth_angle_base_rad: f64,
    /// Whether the root circle lies below the base circle.
    pub root_below_base: bool,
    /// Minimum teeth without undercut at this profile shift.
    pub min_teeth_no_undercut: f64,
    /// Face width, mm.
    pub face_width_mm: f64,
    /// Evaluation section.
    pub section: SectionGeometry,
}

/// Derived geometry of the pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairGeometry {
    /// Kind of pair (`worm-helical`, `spur`, `helical`).
    pub kind: PairKind,
    /// Driver (1).
    pub driver: MemberGeometry,
    /// Driven (2).
    pub driven: MemberGeometry,
    /// Shaft angle Σ, degrees (0 for parallel axes).
    pub shaft_angle_deg: f64,
    /// Centre distance (working, for parallel pairs), mm.
    pub centre_distance_mm: f64,
    /// Working pressure angle of the line of action's section, degrees
    /// (transverse α_wt for parallel pairs, α_n for the crossed pair).
    pub working_pressure_angle_deg: f64,
    /// Length of the active path of contact, mm (in the evaluation section).
    pub path_of_contact_mm: f64,
    /// Base pitch along that path (one mesh cycle), mm.
    pub base_pitch_mm: f64,
    /// Pitch point position on the path measured from the start of contact, mm.
    pub pitch_point_mm: f64,
    /// Face width in contact (parallel: min of both), mm.
    pub contact_width_mm: f64,
    /// Transverse (profile) contact ratio ε_α.
    pub contact_ratio: f64,
    /// Overlap ratio ε_β = b sin β/(π m_n) (0 for the crossed pair: point contact).
    pub overlap_ratio: f64,
    /// Total ε_γ = ε_α + ε_β.
    pub total_contact_ratio: f64,
    /// Crossed pair only: exact crossed-helical ε (base-plane intersection).
    pub contact_ratio_crossed_exact: Option<f64>,
}

fn finite(field: &str, v: f64) -> Result<f64, GeometryError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(GeometryError::NonFinite {
            field: field.into(),
            value: v,
        })
    }
}

fn range(field: &str, v: f64, ok: bool, allowed: &str) -> Result<(), GeometryError> {
    if ok {
        Ok(())
    } else {
        Err(GeometryError::OutOfRange {
            field: field.into(),
            value: v,
            allowed: allowed.into(),
        })
    }
}

fn validate_member(name: &str, m: &Member) -> Result<(), GeometryError> {
    let f = |s: &str| format!("{name}.{s}");
    finite(&f("module_mm"), m.module_mm)?;
    finite(&f("pressure_angle_deg"), m.pressure_angle_deg)?;
    finite(&f("face_width_mm"), m.face_width_mm)?;
    finite(&f("helix_angle_deg"), m.helix_angle_deg)?;
    finite(&f("profile_shift"), m.profile_shift)?;
    finite(&f("bore_radius_mm"), m.bore_radius_mm)?;
    finite(
        &f("material.youngs_modulus_mpa"),
        m.material.youngs_modulus_mpa,
    )?;
    finite(&f("material.poisson_ratio"), m.material.poisson_ratio)?;
    range(&f("teeth"), m.teeth as f64, m.teeth >= 1, ">= 1")?;
    range(&f("module_mm"), m.module_mm, m.module_mm > 0.0, "> 0")?;
    range(
        &f("face_width_mm"),
        m.face_width_mm,
        m.face_width_mm > 0.0,
        "> 0",
    )?;
    range(
        &f("pressure_angle_deg"),
        m.pressure_angle_deg,
        m.pressure_angle_deg > 0.0 && m.pressure_angle_deg < 45.0,
        "(0, 45)",
    )?;
    range(
        &f("helix_angle_deg"),
        m.helix_angle_deg,
        m.helix_angle_deg.abs() < 90.0,
        "(-90, 90)",
    )?;
    range(
        &f("profile_shift"),
        m.profile_shift,
        m.profile_shift.abs() <= 2.0,
        "[-2, 2]",
    )?;
    range(
        &f("bore_radius_mm"),
        m.bore_radius_mm,
        m.bore_radius_mm >= 0.0,
        ">= 0",
    )?;
    range(
        &f("material.youngs_modulus_mpa"),
        m.material.youngs_modulus_mpa,
        m.material.youngs_modulus_mpa > 0.0,
        "> 0",
    )?;
    range(
        &f("material.poisson_ratio"),
        m.material.poisson_ratio,
        m.material.poisson_ratio > -1.0 && m.material.poisson_ratio < 0.5,
        "(-1, 0.5)",
    )?;
    Ok(())
}

/// Clamp a value into [lo, hi], pushing a warning when it is outside.
fn clamp_warn(v: f64, lo: f64, hi: f64, what: &str, warnings: &mut Vec<String>) -> f64 {
    if v < lo || v > hi {
        warnings.push(format!(
            "{what} = {v:.4} is outside the Sainsot fit range [{lo}, {hi}]; the fillet-foundation \
             coefficients are evaluated at the nearest valid value {:.4}",
            v.clamp(lo, hi)
        ));
    }
    v.clamp(lo, hi)
}

/// Build the involute evaluation section of a (possibly virtual) spur gear.
#[allow(clippy::too_many_arguments)]
fn involute_section(
    kind: SectionKind,
    z: f64,
    module: f64,
    alpha: f64,
    alpha_n: f64,
    x_mn: f64,
    x: f64,
    ha: f64,
    hf: f64,
    h_f_ratio: Option<f64>,
    (name, who, rho): (&str, &str, f64),
    warnings: &mut Vec<String>,
) -> Result<SectionGeometry, GeometryError> {
    // `module` is the section module (m_t or m_n); heights use m_n (`x_mn`).
    // The transverse tooth is cut by the transverse rack: coefficients scale by
    // m_n/m_t (its tip rounding, an ellipse, is taken as the circle ρ m_n).
    let k = x_mn / module;
    let tooth = ToothProfile::gear(
        z,
        &Cutter {
            module_mm: module,
            alpha,
            addendum: ha * k,
            dedendum: hf * k,
            tip_radius: rho * k,
            shift: x * k,
        },
        name,
    )?;
    let r = z * module / 2.0;
    let rb = r * alpha.cos();
    let ra = r + (ha + x) * x_mn;
    let rf = r - (hf - x) * x_mn;
    // Half tooth angle in this section; the shift term uses tan α_n·m_n/r.
    // s = m (π/2 + 2x tan α_n) on the pitch circle (α_n also in the transverse section).
    let a2 = (PI / 2.0 + 2.0 * x * alpha_n.tan()) / z + inv(alpha);
    let theta_f = if rf <= rb {
        (rb * a2.sin() / rf).clamp(-1.0, 1.0).asin()
    } else {
        a2 - inv((rb / rf).acos())
    };
    let bore = match h_f_ratio {
        Some(h) => rf / h,
        None => 0.0,
    };
    let h_raw = h_f_ratio;
    let h_used = clamp_warn(
        h_raw.unwrap_or(f64::INFINITY),
        1.4,
        7.0,
        &format!("{who}: h_f = r_f/r_int"),
        warnings,
    );
    let th_used = clamp_warn(theta_f, 0.01, 0.12, &format!("{who}: θ_f (rad)"), warnings);
    Ok(SectionGeometry {
        kind,
        teeth: z,
        module_mm: module,
        pressure_angle_deg: alpha.to_degrees(),
        pitch_radius_mm: r,
        base_radius_mm: rb,
        tip_radius_mm: ra,
        root_radius_mm: rf,
        bore_radius_mm: bore,
        alpha2_rad: a2,
        theta_f_rad: theta_f,
        h_f_raw: h_raw,
        h_f: h_used,
        theta_f_used_rad: th_used,
        rack_half_thickness_mm: 0.0,
        rack_root_mm: 0.0,
        theta_f_fillet_rad: tooth.fillet_root_half_angle_rad,
        tooth,
    })
}

/// Everything the mesh model needs (and the 3-D FE check's contact
/// kinematics, `gearscope_fe::solid_gear`), plus the serialisable geometry.
#[derive(Debug, Clone)]
pub struct Derived {
    /// The pair's geometry as reported.
    pub geometry: PairGeometry,
    /// Start of contact → pitch point distance on the path, mm.
    pub s_pitch: f64,
    /// Roll length ρ of the driven section's contact at s = 0 (its tip), mm.
    pub rho2_start: f64,
    /// Roll length of the driver's contact at the pitch point, mm (involute sections).
    pub rho1_pitch: f64,
    /// Base helix angle of each member, rad.
    pub beta_b: [f64; 2],
    /// Helix-induced shift of the contact along the path per mm of face width (tan β_b, parallel pairs).
    pub shift_per_mm: f64,
}

#[allow(clippy::too_many_arguments)]
fn member_geometry(
    name: &str,
    m: &Member,
    ha: f64,
    hf: f64,
    rho_tip: f64,
    section: SectionGeometry,
) -> Result<MemberGeometry, GeometryError> {
    let an = m.pressure_angle_deg.to_radians();
    let b = m.helix_angle_deg.to_radians().abs();
    let mt = m.module_mm / b.cos();
    let at = (an.tan() / b.cos()).atan();
    let z = m.teeth as f64;
    let r = z * mt / 2.0;
    let rb = r * at.cos();
    let x = m.profile_shift;
    let ra = r + (ha + x) * m.module_mm;
    let rf = r - (hf - x) * m.module_mm;
    let bb = (b.sin() * an.cos()).asin();
    let zn = z / (bb.cos().powi(2) * b.cos());
    let h_lim = hf - rho_tip * (1.0 - an.sin()) - x;
    let zmin = (2.0 * h_lim * b.cos() / at.sin().powi(2)).max(0.0);
    if z < zmin - 1e-9 {
        return Err(GeometryError::Undercut {
            field: format!("{name}.teeth"),
            teeth: m.teeth,
            profile_shift: x,
            min_teeth: zmin,
        });
    }
    if rf <= 0.0 {
        return Err(GeometryError::OutOfRange {
            field: format!("{name}.teeth"),
            value: z,
            allowed: "enough teeth for a positive root radius".into(),
        });
    }
    if m.bore_radius_mm >= rf {
        return Err(GeometryError::BoreTooLarge {
            field: format!("{name}.bore_radius_mm"),
            bore_mm: m.bore_radius_mm,
            root_radius_mm: rf,
        });
    }
    Ok(MemberGeometry {
        teeth: m.teeth,
        normal_module_mm: m.module_mm,
        transverse_module_mm: mt,
        normal_pressure_angle_deg: m.pressure_angle_deg,
        transverse_pressure_angle_deg: at.to_degrees(),
        helix_angle_deg: m.helix_angle_deg,
        base_helix_angle_deg: bb.to_degrees(),
        pitch_radius_mm: r,
        base_radius_mm: rb,
        tip_radius_mm: ra,
        root_radius_mm: rf,
        bore_radius_mm: m.bore_radius_mm,
        virtual_teeth: zn,
        half_tooth_angle_base_rad: PI / (2.0 * z) + 2.0 * x * an.tan() / z + inv(at),
        root_below_base: rf < rb,
        min_teeth_no_undercut: zmin,
        face_width_mm: m.face_width_mm,
        section,
    })
}

fn h_ratio(m: &Member, rf: f64) -> Option<f64> {
    if m.bore_radius_mm > 0.0 {
        Some(rf / m.bore_radius_mm)
    } else {
        None
    }
}

/// The tooth form shared by both members: addendum, dedendum and tip-radius
/// coefficients, normal module (mm) and normal pressure angle (rad).
#[derive(Debug, Clone, Copy)]
struct PairForm {
    ha: f64,
    hf: f64,
    rho: f64,
    mn: f64,
    an: f64,
}

/// `Err(Mismatch)` unless `b` equals `a` (to 1e-9 relative).
fn same(field: &str, a: f64, b: f64) -> Result<(), GeometryError> {
    if (a - b).abs() <= 1e-9 * a.abs().max(1.0) {
        Ok(())
    } else {
        Err(GeometryError::Mismatch {
            field: field.into(),
            value: b,
            expected: a,
        })
    }
}

/// `Err(ContactRatio)` unless the contact ratio is at least one.
fn contact_ratio_at_least_one(eps: f64) -> Result<(), GeometryError> {
    if eps.is_nan() || eps < 1.0 {
        return Err(GeometryError::ContactRatio {
            field: "contact_ratio".into(),
            value: eps,
            allowed: ">= 1".into(),
        });
    }
    Ok(())
}

/// Validate the pair and derive its geometry and contact kinematics
/// (warnings about clamped fit ranges go to `warnings`).
pub fn derive(
    pair: &GearPair,
    worm: WormModel,
    warnings: &mut Vec<String>,
) -> Result<Derived, GeometryError> {
    validate_member("driver", &pair.driver)?;
    validate_member("driven", &pair.driven)?;
    let form = validate_tooth_form(pair)?;
    validate_pair_kind(pair)?;
    match pair.kind {
        PairKind::Spur | PairKind::Helical => derive_parallel(pair, &form, warnings),
        PairKind::WormHelical => derive_crossed(pair, worm, &form, warnings),
    }
}

/// The tooth-form coefficients (finite, in range) and the shared module and
/// pressure angle.
fn validate_tooth_form(pair: &GearPair) -> Result<PairForm, GeometryError> {
    let tf = pair.tooth_form;
    finite("tooth_form.addendum_coefficient", tf.addendum_coefficient)?;
    finite("tooth_form.dedendum_coefficient", tf.dedendum_coefficient)?;
    finite(
        "tooth_form.tip_radius_coefficient",
        tf.tip_radius_coefficient,
    )?;
    range(
        "tooth_form.addendum_coefficient",
        tf.addendum_coefficient,
        tf.addendum_coefficient > 0.0,
        "> 0",
    )?;
    range(
        "tooth_form.dedendum_coefficient",
        tf.dedendum_coefficient,
        tf.dedendum_coefficient > tf.addendum_coefficient,
        "> addendum_coefficient",
    )?;
    range(
        "tooth_form.tip_radius_coefficient",
        tf.tip_radius_coefficient,
        tf.tip_radius_coefficient >= 0.0 && tf.tip_radius_coefficient < 0.5,
        "[0, 0.5)",
    )?;
    let (d1, d2) = (&pair.driver, &pair.driven);
    same("driven.module_mm", d1.module_mm, d2.module_mm)?;
    same(
        "driven.pressure_angle_deg",
        d1.pressure_angle_deg,
        d2.pressure_angle_deg,
    )?;
    Ok(PairForm {
        ha: tf.addendum_coefficient,
        hf: tf.dedendum_coefficient,
        rho: tf.tip_radius_coefficient,
        mn: d1.module_mm,
        an: d1.pressure_angle_deg.to_radians(),
    })
}

/// The helix angles the pair kind requires: 0 (spur), equal and non-zero
/// (helical), summing to 90° (crossed).
fn validate_pair_kind(pair: &GearPair) -> Result<(), GeometryError> {
    let (d1, d2) = (&pair.driver, &pair.driven);
    match pair.kind {
        PairKind::Spur => {
            range(
                "driver.helix_angle_deg",
                d1.helix_angle_deg,
                d1.helix_angle_deg == 0.0,
                "0 for a spur pair",
            )?;
            range(
                "driven.helix_angle_deg",
                d2.helix_angle_deg,
                d2.helix_angle_deg == 0.0,
                "0 for a spur pair",
            )?;
        }
        PairKind::Helical => {
            range(
                "driver.helix_angle_deg",
                d1.helix_angle_deg,
                d1.helix_angle_deg != 0.0,
                "non-zero for a helical pair",
            )?;
            same(
                "driven.helix_angle_deg",
                d1.helix_angle_deg.abs(),
                d2.helix_angle_deg.abs(),
            )?;
        }
        PairKind::WormHelical => {
            let sum = d1.helix_angle_deg.abs() + d2.helix_angle_deg.abs();
            if (sum - 90.0).abs() > 1e-6 {
                return Err(GeometryError::ShaftAngle {
                    field: "driven.helix_angle_deg".into(),
                    driver_deg: d1.helix_angle_deg,
                    driven_deg: d2.helix_angle_deg,
                    sum_deg: sum,
                });
            }
        }
    }
    Ok(())
}

/// Both members of a parallel pair in the transverse section.
fn parallel_members(
    pair: &GearPair,
    form: &PairForm,
    warnings: &mut Vec<String>,
) -> Result<(MemberGeometry, MemberGeometry), GeometryError> {
    let PairForm { hf, mn, an, .. } = *form;
    let (d1, d2) = (&pair.driver, &pair.driven);
    let beta = d1.helix_angle_deg.to_radians().abs();
    let mt = mn / beta.cos();
    let at = (an.tan() / beta.cos()).atan();
    let mk = |m: &Member, who: &str, warnings: &mut Vec<String>| {
        let z = m.teeth as f64;
        let rf = z * mt / 2.0 - (hf - m.profile_shift) * mn;
        involute_section(
            SectionKind::Transverse,
            z,
            mt,
            at,
            an,
            mn,
            m.profile_shift,
            form.ha,
            hf,
            h_ratio(m, rf),
            (who, who, form.rho),
            warnings,
        )
    };
    let s1 = mk(d1, "driver", warnings)?;
    let s2 = mk(d2, "driven", warnings)?;
    both_members(pair, form, s1, s2)
}

/// The geometry of both members from their evaluation sections.
fn both_members(
    pair: &GearPair,
    form: &PairForm,
    s1: SectionGeometry,
    s2: SectionGeometry,
) -> Result<(MemberGeometry, MemberGeometry), GeometryError> {
    let PairForm { ha, hf, rho, .. } = *form;
    let g1 = member_geometry("driver", &pair.driver, ha, hf, rho, s1)?;
    let g2 = member_geometry("driven", &pair.driven, ha, hf, rho, s2)?;
    Ok((g1, g2))
}

/// Start of contact (driver root): ρ1 = loa − ρ2_tip must stay above the
/// driver's base circle and root circle (no interference), and likewise for
/// the driven member.
fn parallel_interference(
    loa: f64,
    (rho1_tip, rho2_tip): (f64, f64),
    g1: &MemberGeometry,
    g2: &MemberGeometry,
) -> Result<(), GeometryError> {
    let (rb1, rb2) = (g1.base_radius_mm, g2.base_radius_mm);
    for (name, rho_start, rb, rf) in [
        ("driver.teeth", loa - rho2_tip, rb1, g1.root_radius_mm),
        ("driven.teeth", loa - rho1_tip, rb2, g2.root_radius_mm),
    ] {
        let r_start = (rb * rb + rho_start.max(0.0).powi(2)).sqrt();
        if rho_start < 0.0 || r_start < rf {
            return Err(GeometryError::Interference {
                field: name.into(),
                value: rho_start,
                allowed: "contact must start above the base and root circles".into(),
            });
        }
    }
    Ok(())
}

fn derive_parallel(
    pair: &GearPair,
    form: &PairForm,
    warnings: &mut Vec<String>,
) -> Result<Derived, GeometryError> {
    let PairForm { mn, an, .. } = *form;
    let (d1, d2) = (&pair.driver, &pair.driven);
    let beta = d1.helix_angle_deg.to_radians().abs();
    let mt = mn / beta.cos();
    let at = (an.tan() / beta.cos()).atan();
    let (g1, g2) = parallel_members(pair, form, warnings)?;
    let (z1, z2) = (d1.teeth as f64, d2.teeth as f64);
    let invw = inv(at) + 2.0 * an.tan() * (d1.profile_shift + d2.profile_shift) / (z1 + z2);
    if invw <= 0.0 {
        return Err(GeometryError::OutOfRange {
            field: "driven.profile_shift".into(),
            value: d2.profile_shift,
            allowed: "x1 + x2 large enough for a positive working pressure angle".into(),
        });
    }
    let aw_t = inv_inverse(invw);
    let a = g1.pitch_radius_mm + g2.pitch_radius_mm;
    let aw = a * at.cos() / aw_t.cos();
    let (rb1, rb2) = (g1.base_radius_mm, g2.base_radius_mm);
    let rho1_tip = (g1.tip_radius_mm.powi(2) - rb1 * rb1).sqrt();
    let rho2_tip = (g2.tip_radius_mm.powi(2) - rb2 * rb2).sqrt();
    let loa = aw * aw_t.sin();
    let g = rho1_tip + rho2_tip - loa;
    parallel_interference(loa, (rho1_tip, rho2_tip), &g1, &g2)?;
    let pbt = PI * mt * at.cos();
    let eps_a = g / pbt;
    contact_ratio_at_least_one(eps_a)?;
    let width = d1.face_width_mm.min(d2.face_width_mm);
    let eps_b = width * beta.sin() / (PI * mn);
    let bb = (beta.sin() * an.cos()).asin();
    let rho2_pitch = rb2 * aw_t.tan();
    Ok(Derived {
        s_pitch: rho2_tip - rho2_pitch,
        rho2_start: rho2_tip,
        rho1_pitch: rb1 * aw_t.tan(),
        beta_b: [bb, bb],
        shift_per_mm: bb.tan(),
        geometry: PairGeometry {
            kind: pair.kind,
            driver: g1,
            driven: g2,
            shaft_angle_deg: 0.0,
            centre_distance_mm: aw,
            working_pressure_angle_deg: aw_t.to_degrees(),
            path_of_contact_mm: g,
            base_pitch_mm: pbt,
            pitch_point_mm: rho2_tip - rho2_pitch,
            contact_width_mm: width,
            contact_ratio: eps_a,
            overlap_ratio: eps_b,
            total_contact_ratio: eps_a + eps_b,
            contact_ratio_crossed_exact: None,
        },
    })
}

/// Both members of a crossed pair in the normal section: the gear as its
/// virtual spur gear, the worm as a rack or its virtual spur gear.
fn crossed_members(
    pair: &GearPair,
    worm: WormModel,
    form: &PairForm,
    warnings: &mut Vec<String>,
) -> Result<(MemberGeometry, MemberGeometry), GeometryError> {
    let PairForm {
        ha,
        hf,
        rho,
        mn,
        an,
    } = *form;
    let (d1, d2) = (&pair.driver, &pair.driven);
    let vz = |m: &Member| {
        let b = m.helix_angle_deg.to_radians().abs();
        let bb = (b.sin() * an.cos()).asin();
        m.teeth as f64 / (bb.cos().powi(2) * b.cos())
    };
    let real_rf = |m: &Member| {
        let b = m.helix_angle_deg.to_radians().abs();
        m.teeth as f64 * mn / b.cos() / 2.0 - (hf - m.profile_shift) * mn
    };
    let (zn1, zn2) = (vz(d1), vz(d2));
    let s2 = involute_section(
        SectionKind::NormalVirtual,
        zn2,
        mn,
        an,
        an,
        mn,
        d2.profile_shift,
        ha,
        hf,
        h_ratio(d2, real_rf(d2)),
        ("driven", "driven (normal-section virtual gear)", rho),
        warnings,
    )?;
    let mut s1 = involute_section(
        SectionKind::NormalVirtual,
        zn1,
        mn,
        an,
        an,
        mn,
        d1.profile_shift,
        ha,
        hf,
        h_ratio(d1, real_rf(d1)),
        ("driver", "driver (worm, normal-section virtual gear)", rho),
        warnings,
    )?;
    if worm == WormModel::Rack {
        s1.kind = SectionKind::Rack;
        s1.rack_half_thickness_mm = PI * mn / 4.0 + d1.profile_shift * mn * an.tan();
        s1.rack_root_mm = -(hf - d1.profile_shift) * mn;
        s1.tooth = ToothProfile::rack(&Cutter {
            module_mm: mn,
            alpha: an,
            addendum: ha,
            dedendum: hf,
            tip_radius: rho,
            shift: d1.profile_shift,
        });
    }
    both_members(pair, form, s1, s2)
}

/// Exact crossed-helical contact ratio: each member's share measured along
/// the common normal.
fn crossed_exact_ratio(g1: &MemberGeometry, g2: &MemberGeometry, pbn: f64) -> f64 {
    let exact = |mg: &MemberGeometry| {
        let at = mg.transverse_pressure_angle_deg.to_radians();
        let bb = mg.base_helix_angle_deg.to_radians();
        ((mg.tip_radius_mm.powi(2) - mg.base_radius_mm.powi(2)).sqrt()
            - mg.pitch_radius_mm * at.sin())
            / bb.cos()
    };
    (exact(g1) + exact(g2)) / pbn
}

fn derive_crossed(
    pair: &GearPair,
    worm: WormModel,
    form: &PairForm,
    warnings: &mut Vec<String>,
) -> Result<Derived, GeometryError> {
    let PairForm { ha, mn, an, .. } = *form;
    let (d1, d2) = (&pair.driver, &pair.driven);
    let (g1, g2) = crossed_members(pair, worm, form, warnings)?;
    let sec2 = &g2.section;
    let rho2_tip = (sec2.tip_radius_mm.powi(2) - sec2.base_radius_mm.powi(2)).sqrt();
    let rho2_pitch = sec2.base_radius_mm * an.tan();
    let g_gear = rho2_tip - rho2_pitch;
    let g_worm = (ha + d1.profile_shift) * mn / an.sin();
    let g = g_gear + g_worm;
    if rho2_pitch - g_worm < 0.0
        || (sec2.base_radius_mm.powi(2) + (rho2_pitch - g_worm).max(0.0).powi(2)).sqrt()
            < sec2.root_radius_mm
    {
        return Err(GeometryError::Interference {
            field: "driven.teeth".into(),
            value: rho2_pitch - g_worm,
            allowed: "contact must end above the gear's base and root circles".into(),
        });
    }
    let pbn = PI * mn * an.cos();
    let eps = g / pbn;
    contact_ratio_at_least_one(eps)?;
    let eps_exact = crossed_exact_ratio(&g1, &g2, pbn);
    let bb = [
        g1.base_helix_angle_deg.to_radians(),
        g2.base_helix_angle_deg.to_radians(),
    ];
    let rho1_pitch = g1.section.base_radius_mm * an.tan();
    let centre =
        g1.pitch_radius_mm + g2.pitch_radius_mm + (d1.profile_shift + d2.profile_shift) * mn;
    Ok(Derived {
        s_pitch: g_gear,
        rho2_start: rho2_tip,
        rho1_pitch,
        beta_b: bb,
        shift_per_mm: 0.0,
        geometry: PairGeometry {
            kind: pair.kind,
            driver: g1,
            driven: g2,
            shaft_angle_deg: d1.helix_angle_deg.abs() + d2.helix_angle_deg.abs(),
            centre_distance_mm: centre,
            working_pressure_angle_deg: an.to_degrees(),
            path_of_contact_mm: g,
            base_pitch_mm: pbn,
            pitch_point_mm: g_gear,
            contact_width_mm: d2.face_width_mm,
            contact_ratio: eps,
            overlap_ratio: 0.0,
            total_contact_ratio: eps,
            contact_ratio_crossed_exact: Some(eps_exact),
        },
    })
}
