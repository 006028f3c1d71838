//! Tests of the mesh stiffness over a cycle: the source pair and steel spur and
//! helical pairs against closed forms, convergence, the models and the errors.

use super::super::geometry;
use super::super::{
    GeometryError, HertzModel, LoadWidth, MeshSettings, MeshStiffness, ToothModel, WormModel,
    mesh_stiffness, normal_force_from_gear_torque,
};
use crate::gear::{GearPair, PairKind};
use crate::gear::{Material, Member, ToothForm};
use approx::assert_relative_eq;
use std::f64::consts::PI;

fn steel() -> Material {
    Material {
        youngs_modulus_mpa: 2.09e5,
        poisson_ratio: 0.269,
        density_g_cm3: 7.85,
    }
}
fn peek() -> Material {
    Material {
        youngs_modulus_mpa: 3.8e3,
        poisson_ratio: 0.4,
        density_g_cm3: 1.30,
    }
}

/// The source pair (Table 1). Bores: worm 0.5 mm, gear 1.5 mm (test choice).
fn source_pair() -> GearPair {
    GearPair {
        kind: PairKind::WormHelical,
        driver: Member {
            module_mm: 0.3,
            pressure_angle_deg: 20.0,
            teeth: 3,
            face_width_mm: 4.3,
            helix_angle_deg: 75.0,
            profile_shift: 0.0,
            bore_radius_mm: 0.5,
            material: steel(),
        },
        driven: Member {
            module_mm: 0.3,
            pressure_angle_deg: 20.0,
            teeth: 30,
            face_width_mm: 2.5,
            helix_angle_deg: 15.0,
            profile_shift: 0.0,
            bore_radius_mm: 1.5,
            material: peek(),
        },
        tooth_form: ToothForm::default(),
    }
}

fn spur_pair() -> GearPair {
    let m = Member {
        module_mm: 2.0,
        pressure_angle_deg: 20.0,
        teeth: 20,
        face_width_mm: 20.0,
        helix_angle_deg: 0.0,
        profile_shift: 0.0,
        bore_radius_mm: 10.0,
        material: Material {
            youngs_modulus_mpa: 2.06e5,
            poisson_ratio: 0.3,
            density_g_cm3: 7.85,
        },
    };
    GearPair {
        kind: PairKind::Spur,
        driver: m.clone(),
        driven: m,
        tooth_form: ToothForm::default(),
    }
}

fn helical_pair() -> GearPair {
    let mut p = spur_pair();
    p.kind = PairKind::Helical;
    p.driver.helix_angle_deg = 15.0;
    p.driven.helix_angle_deg = -15.0;
    p.driver.teeth = 19;
    p.driven.teeth = 41;
    p.driven.bore_radius_mm = 20.0;
    p
}

fn all_finite(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Null => false,
        serde_json::Value::Array(a) => a.iter().all(all_finite),
        serde_json::Value::Object(o) => o
            .iter()
            .all(|(k, v)| k == "h_f_raw" || k == "contact_ratio_crossed_exact" || all_finite(v)),
        _ => true,
    }
}

/// A coarse discretisation for the parallel pairs, whose every slice at every
/// position is its own tooth integral (the default 40 slices × 720 positions
/// cost seconds per call): what these tests assert holds at any resolution or
/// scales with it (mean pairs within 2/M), and the convergence test below
/// checks the discretisation itself.
fn coarse() -> MeshSettings {
    MeshSettings {
        slices: 8,
        positions: 120,
        ..Default::default()
    }
}

#[test]
fn source_pair_geometry_matches_model_md() {
    let r = mesh_stiffness(&source_pair(), &MeshSettings::default()).unwrap();
    let g = &r.geometry.driven;
    assert_relative_eq!(g.transverse_module_mm, 0.31058, max_relative = 2e-5);
    assert_relative_eq!(g.transverse_pressure_angle_deg, 20.647, max_relative = 2e-5);
    assert_relative_eq!(g.pitch_radius_mm, 4.6587, max_relative = 2e-5);
    assert_relative_eq!(g.base_radius_mm, 4.3595, max_relative = 2e-5);
    assert_relative_eq!(g.tip_radius_mm, 4.9587, max_relative = 2e-5);
    assert_relative_eq!(g.root_radius_mm, 4.2837, max_relative = 2e-5);
    assert!(g.root_below_base);
    assert_relative_eq!(g.base_helix_angle_deg, 14.076, max_relative = 2e-5);
    assert_relative_eq!(g.virtual_teeth, 33.01, max_relative = 1e-4);
    assert_relative_eq!(r.geometry.driver.virtual_teeth, 65.8, max_relative = 1e-3);
    assert_relative_eq!(r.geometry.shaft_angle_deg, 90.0);
    // Worm as a rack in the gear's normal section: ε ≈ 1.83 (source: 1.85).
    assert_relative_eq!(r.contact_ratio, 1.8276, max_relative = 1e-4);
    let exact = r.geometry.contact_ratio_crossed_exact.unwrap();
    assert!(exact > 1.78 && exact < 1.81, "{exact}");
    assert_eq!(r.overlap_ratio, 0.0);
}

#[test]
fn source_pair_stiffness() {
    let r = mesh_stiffness(&source_pair(), &MeshSettings::default()).unwrap();
    assert!(r.contact_ratio > 1.82 && r.contact_ratio < 1.86);
    // k_m of order 1e6 N/m (ISO ≈ 1.3e6 N/m at 2.5 mm is an order-of-magnitude check).
    assert!(r.km > 3e5 && r.km < 3e6, "km = {}", r.km);
    assert!(
        r.curve
            .iter()
            .all(|p| !p.pairs.is_empty() && p.pairs.len() <= 2)
    );
    assert!(r.mean_pairs > 1.0 && r.mean_pairs <= 2.0);
    assert_relative_eq!(
        r.mean_pairs,
        r.contact_ratio,
        max_relative = 2.0 / r.settings.positions as f64
    );
    assert!(r.single_tooth > 0.0 && r.single_tooth < r.double_tooth);
    assert!(r.k1 > 0.0 && r.k1 < 1.0);
    assert_eq!(r.harmonics.len(), 8);
    // The steel worm's compliance is 1/49.4 of the PEEK gear's (docs/model.md §3.3).
    let ratio = r.breakdown.member(0) / r.breakdown.member(1);
    assert!(ratio > 1.0 / 100.0 && ratio < 1.0 / 25.0, "{ratio}");
    let total = r.breakdown.shares.hertz + r.breakdown.member(0) + r.breakdown.member(1);
    assert_relative_eq!(total, 1.0, max_relative = 1e-12);
    assert!(!r.iso6336.applicable);
    assert!(r.iso6336.single_stiffness_n_per_m > 1e5 && r.iso6336.single_stiffness_n_per_m < 1e7);
    assert!(all_finite(&serde_json::to_value(&r).unwrap()));
    // The default source load from T = 0.059 N·m on the gear.
    assert_relative_eq!(
        normal_force_from_gear_torque(&source_pair(), 0.059),
        13.95,
        max_relative = 1e-3
    );
}

/// The discretisation. k(t) jumps where a pair (or a slice) enters or leaves
/// contact, so k_m from M samples is a rectangle rule of a periodic function
/// with jumps: first order, its error within (k_max − k_min)/M. And k_m does
/// not depend on the slices in the limit (each slice's cycle mean is the same
/// path integral), so N changes k_m only through that sampling error too.
/// The crossed pair (one contact per pair, cheap) at the default 720/40 and
/// doubled; the helical pair at coarse pairs, M 90 → 180 → 360 and N 8 → 16.
#[test]
fn convergence_in_positions_and_slices() {
    let with = |slices, positions| MeshSettings {
        slices,
        positions,
        ..Default::default()
    };
    let run = |p: &GearPair, s: MeshSettings| mesh_stiffness(p, &s).unwrap();
    let change = |a: &MeshStiffness, b: &MeshStiffness| {
        let bound = (a.k_max - a.k_min) / (a.km * a.settings.positions as f64);
        ((b.km / a.km - 1.0).abs(), bound, (b.k1 - a.k1).abs())
    };
    let cases = [
        (source_pair(), (40, 720), vec![(40, 1440), (80, 720)]),
        (helical_pair(), (8, 90), vec![(8, 180)]),
        (helical_pair(), (8, 180), vec![(8, 360), (16, 180)]),
    ];
    for (p, (n, m), finer) in cases {
        let base = run(&p, with(n, m));
        for (n2, m2) in finer {
            let (d, bound, dk1) = change(&base, &run(&p, with(n2, m2)));
            println!(
                "{:?} {n}/{m} → {n2}/{m2}: Δkm {d:.2e} (first-order bound {bound:.2e}), Δk1 {dk1:.2e}",
                p.kind
            );
            assert!(d < bound, "{n}/{m} → {n2}/{m2}: {d} vs {bound}");
            assert!(dk1 < 0.01, "{dk1}");
            if p.kind == PairKind::WormHelical {
                // The default discretisation of the preset pair: within 2e-3.
                assert!(d < 2e-3, "{d}");
            }
        }
    }
}

#[test]
fn spur_pair_contact_ratio_and_iso_range() {
    let p = spur_pair();
    let r = mesh_stiffness(&p, &coarse()).unwrap();
    let g = &r.geometry;
    let (m, a) = (2.0_f64, 20f64.to_radians());
    let (ra, rb) = (22.0_f64, 20.0 * a.cos());
    let closed = (2.0 * (ra * ra - rb * rb).sqrt() - 40.0 * a.sin()) / (PI * m * a.cos());
    assert!((r.contact_ratio - closed).abs() < 1e-9);
    assert_relative_eq!(g.centre_distance_mm, 40.0, max_relative = 1e-12);
    assert_relative_eq!(
        r.mean_pairs,
        r.contact_ratio,
        max_relative = 2.0 / r.settings.positions as f64
    );
    // k_m per unit width in N/(mm·µm): 1 N/(mm·µm) = 1e9 N/m².
    let per_width = r.km / (20e-3 * 1e9);
    println!(
        "spur km per width {per_width:.3} N/(mm·µm), single {:.3}",
        r.single_tooth / 20e6
    );
    // ISO 6336's c_γα of this pair is 16.3 N/(mm·µm); the block tooth gives
    // 16.2, the FE-checked real tooth (the default) 21.1 (docs/model.md §13).
    assert!((14.0..=23.0).contains(&per_width), "{per_width}");
    assert!(r.iso6336.applicable);
    assert_relative_eq!(
        r.iso6336.c_prime_th,
        1.0 / (0.04723 + 0.15551 / 20.0 + 0.25791 / 20.0),
        max_relative = 1e-12
    );
    // Symmetric pair: both members carry the same mean compliance share.
    assert_relative_eq!(
        r.breakdown.member(0),
        r.breakdown.member(1),
        max_relative = 1e-2
    );
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
}

#[test]
fn working_centre_distance_from_profile_shift() {
    let mut p = spur_pair();
    p.driver.profile_shift = 0.3;
    p.driven.profile_shift = 0.2;
    let r = mesh_stiffness(&p, &coarse()).unwrap();
    let at = 20f64.to_radians();
    let aw = r.geometry.working_pressure_angle_deg.to_radians();
    assert_relative_eq!(
        geometry::inv(aw),
        geometry::inv(at) + 2.0 * at.tan() * 0.5 / 40.0,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        r.geometry.centre_distance_mm,
        40.0 * at.cos() / aw.cos(),
        max_relative = 1e-12
    );
    assert!(r.geometry.centre_distance_mm > 40.0);
}

#[test]
fn helical_pair_overlap_and_mean_pairs() {
    let r = mesh_stiffness(&helical_pair(), &coarse()).unwrap();
    assert_relative_eq!(
        r.overlap_ratio,
        20.0 * 15f64.to_radians().sin() / (PI * 2.0),
        max_relative = 1e-12
    );
    // Slice centres span (1 − 1/N) of the face, hence ε_α + ε_β(1 − 1/N).
    let n = r.settings.slices as f64;
    assert_relative_eq!(
        r.mean_pairs,
        r.contact_ratio + r.overlap_ratio * (1.0 - 1.0 / n),
        max_relative = 4.0 / r.settings.positions as f64
    );
    // Helical slicing smooths the curve: a much smaller k1 than the spur pair.
    let spur = mesh_stiffness(&spur_pair(), &coarse()).unwrap();
    assert!(r.k1 < 0.5 * spur.k1, "{} vs {}", r.k1, spur.k1);
}

#[test]
fn hertz_models_and_scaling() {
    let p = spur_pair();
    let ys = mesh_stiffness(&p, &coarse()).unwrap();
    let src = mesh_stiffness(
        &p,
        &MeshSettings {
            hertz: HertzModel::Source,
            ..coarse()
        },
    )
    .unwrap();
    assert_relative_eq!(
        src.curve[3].pairs[0].components.hertz,
        ys.curve[3].pairs[0].components.hertz / 4.0,
        max_relative = 1e-12
    );
    assert!(src.km < ys.km);
    let pt = mesh_stiffness(
        &p,
        &MeshSettings {
            hertz: HertzModel::Point,
            ..coarse()
        },
    )
    .unwrap();
    assert_relative_eq!(pt.km, ys.km, max_relative = 1e-12);
    assert_eq!(pt.warnings.len(), 1);
    // Width scales k linearly; E of both members scales k linearly.
    let mut wide = p.clone();
    wide.driver.face_width_mm = 40.0;
    wide.driven.face_width_mm = 40.0;
    let rw = mesh_stiffness(&wide, &coarse()).unwrap();
    assert_relative_eq!(rw.km, 2.0 * ys.km, max_relative = 1e-10);
    let mut stiff = p.clone();
    stiff.driver.material.youngs_modulus_mpa *= 3.0;
    stiff.driven.material.youngs_modulus_mpa *= 3.0;
    let rs = mesh_stiffness(&stiff, &coarse()).unwrap();
    assert_relative_eq!(rs.km, 3.0 * ys.km, max_relative = 1e-10);
    // Point Hertz on the crossed pair is load dependent (stiffer at higher load).
    let s = source_pair();
    let lo = mesh_stiffness(
        &s,
        &MeshSettings {
            hertz: HertzModel::Point,
            ..coarse()
        },
    )
    .unwrap();
    let hi = mesh_stiffness(
        &s,
        &MeshSettings {
            hertz: HertzModel::Point,
            load_n: 100.0,
            ..coarse()
        },
    )
    .unwrap();
    assert!(hi.curve[0].pairs[0].components.hertz > lo.curve[0].pairs[0].components.hertz);
    assert_eq!(
        serde_json::to_string(&HertzModel::YangSun).unwrap(),
        "\"yang-sun\""
    );
    assert_eq!(
        serde_json::to_string(&HertzModel::Source).unwrap(),
        "\"source\""
    );
    assert_eq!(
        serde_json::to_string(&HertzModel::Point).unwrap(),
        "\"point\""
    );
    assert_eq!(
        serde_json::to_string(&WormModel::VirtualSpur).unwrap(),
        "\"virtual-spur\""
    );
}

#[test]
fn worm_and_width_models() {
    let s = source_pair();
    let rack = mesh_stiffness(&s, &MeshSettings::default()).unwrap();
    let vs = mesh_stiffness(
        &s,
        &MeshSettings {
            worm_model: WormModel::VirtualSpur,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        (vs.km / rack.km - 1.0).abs() < 0.05,
        "{} {}",
        vs.km,
        rack.km
    );
    let el = mesh_stiffness(
        &s,
        &MeshSettings {
            load_width: LoadWidth::Ellipse,
            ..Default::default()
        },
    )
    .unwrap();
    let ff = mesh_stiffness(
        &s,
        &MeshSettings {
            load_width: LoadWidth::FullFace,
            ..Default::default()
        },
    )
    .unwrap();
    let dispersed = mesh_stiffness(
        &s,
        &MeshSettings {
            load_width: LoadWidth::Dispersed,
            ..Default::default()
        },
    )
    .unwrap();
    // The default (effective) and dispersed widths lie between the bare
    // ellipse and the whole face.
    assert!(el.km < rack.km && rack.km < ff.km);
    assert!(el.km < dispersed.km && dispersed.km < ff.km);
    println!(
        "worm virtual-spur km {:.4e}; width ellipse {:.4e} effective {:.4e} dispersed {:.4e} full {:.4e}",
        vs.km, el.km, rack.km, dispersed.km, ff.km
    );
}

fn err_field(p: &GearPair, s: &MeshSettings) -> GeometryError {
    mesh_stiffness(p, s).unwrap_err()
}

fn field_of(e: &GeometryError) -> &str {
    match e {
        GeometryError::NonFinite { field, .. }
        | GeometryError::OutOfRange { field, .. }
        | GeometryError::Undercut { field, .. }
        | GeometryError::BoreTooLarge { field, .. }
        | GeometryError::ContactRatio { field, .. }
        | GeometryError::ShaftAngle { field, .. }
        | GeometryError::Mismatch { field, .. }
        | GeometryError::Interference { field, .. }
        | GeometryError::NotCrossed { field, .. } => field,
    }
}

#[test]
fn bad_geometries_give_the_right_error() {
    let d = coarse();
    let mut p = spur_pair();
    p.driver.teeth = -5;
    let e = err_field(&p, &d);
    assert!(
        matches!(e, GeometryError::OutOfRange { .. }) && field_of(&e) == "driver.teeth",
        "{e}"
    );
    let mut p = spur_pair();
    p.driven.teeth = 0;
    assert_eq!(field_of(&err_field(&p, &d)), "driven.teeth");
    let mut p = spur_pair();
    p.driver.teeth = 12;
    let e = err_field(&p, &d);
    assert!(
        matches!(e, GeometryError::Undercut { teeth: 12, .. }) && field_of(&e) == "driver.teeth",
        "{e}"
    );
    p.driver.profile_shift = 0.5; // enough shift removes the undercut
    assert!(mesh_stiffness(&p, &d).is_ok());
    let mut p = spur_pair();
    p.tooth_form.addendum_coefficient = 0.4;
    assert!(matches!(
        err_field(&p, &d),
        GeometryError::ContactRatio { .. }
    ));
    let mut p = spur_pair();
    p.kind = PairKind::Helical;
    p.driver.helix_angle_deg = 90.0;
    p.driven.helix_angle_deg = 90.0;
    let e = err_field(&p, &d);
    assert!(
        matches!(e, GeometryError::OutOfRange { .. }) && field_of(&e) == "driver.helix_angle_deg"
    );
    let mut p = spur_pair();
    p.driven.face_width_mm = 0.0;
    assert_eq!(field_of(&err_field(&p, &d)), "driven.face_width_mm");
    let mut p = spur_pair();
    p.driver.module_mm = -2.0;
    assert_eq!(field_of(&err_field(&p, &d)), "driver.module_mm");
    let mut p = spur_pair();
    p.driven.bore_radius_mm = 17.5;
    let e = err_field(&p, &d);
    assert!(
        matches!(e, GeometryError::BoreTooLarge { .. }) && field_of(&e) == "driven.bore_radius_mm"
    );
    let mut p = spur_pair();
    p.driver.profile_shift = f64::NAN;
    let e = err_field(&p, &d);
    assert!(matches!(e, GeometryError::NonFinite { .. }) && field_of(&e) == "driver.profile_shift");
    let mut p = source_pair();
    p.driven.helix_angle_deg = 20.0;
    let e = err_field(&p, &d);
    assert!(
        matches!(e, GeometryError::ShaftAngle { .. }) && field_of(&e) == "driven.helix_angle_deg",
        "{e}"
    );
    let mut p = spur_pair();
    p.driven.module_mm = 2.5;
    assert!(matches!(err_field(&p, &d), GeometryError::Mismatch { .. }));
    let mut p = spur_pair();
    p.driven.helix_angle_deg = 10.0;
    assert_eq!(field_of(&err_field(&p, &d)), "driven.helix_angle_deg");
    let p = spur_pair();
    let e = err_field(
        &p,
        &MeshSettings {
            slices: 0,
            ..coarse()
        },
    );
    assert_eq!(field_of(&e), "settings.slices");
    let e = err_field(
        &p,
        &MeshSettings {
            load_n: f64::INFINITY,
            ..coarse()
        },
    );
    assert_eq!(field_of(&e), "settings.load_n");
    // Messages name field, value and range.
    let msg = GeometryError::OutOfRange {
        field: "driver.teeth".into(),
        value: -5.0,
        allowed: ">= 1".into(),
    }
    .to_string();
    assert!(msg.contains("driver.teeth") && msg.contains("-5") && msg.contains(">= 1"));
}

#[test]
fn fillet_range_warnings() {
    let mut p = spur_pair();
    p.driver.bore_radius_mm = 0.0; // solid shaft: h_f = ∞ → clamped to 7 with a warning
    let r = mesh_stiffness(&p, &coarse()).unwrap();
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("driver") && w.contains("h_f")),
        "{:?}",
        r.warnings
    );
    assert_eq!(r.geometry.driver.section.h_f, 7.0);
    assert!(all_finite(&serde_json::to_value(&r).unwrap()));
}

#[test]
fn fourier_fit_reconstructs_the_curve_mean_and_phase() {
    let r = mesh_stiffness(&spur_pair(), &coarse()).unwrap();
    // Reconstruct with 8 harmonics; the L2 residual is much smaller than the raw variation.
    let mut res = 0.0;
    let mut var = 0.0;
    for p in &r.curve {
        let mut k = r.km;
        for h in &r.harmonics {
            k += r.km * h.amplitude * (2.0 * PI * h.order as f64 * p.position + h.phase).cos();
        }
        res += (p.k - k).powi(2);
        var += (p.k - r.km).powi(2);
    }
    assert!(res < 0.1 * var, "{res} {var}");
    // A square wave of duty (ε−1): single/double means bound k_m.
    assert!(r.single_tooth < r.km && r.km < r.double_tooth);
}

#[test]
fn fillet_tooth_model_runs_on_every_pair_kind() {
    let fillet = MeshSettings {
        tooth_model: ToothModel::Fillet,
        ..coarse()
    };
    for p in [spur_pair(), helical_pair(), source_pair()] {
        let block_settings = MeshSettings {
            tooth_model: ToothModel::Block,
            ..coarse()
        };
        let block = mesh_stiffness(&p, &block_settings).unwrap();
        let real = mesh_stiffness(&p, &fillet).unwrap();
        println!(
            "{:?}: km block {:.4e} fillet {:.4e}",
            p.kind, block.km, real.km
        );
        assert!(all_finite(&serde_json::to_value(&real).unwrap()));
        // Same Hertz term, same contact pattern; the tooth differs by tens of per cent at most.
        assert_relative_eq!(real.mean_pairs, block.mean_pairs, max_relative = 1e-12);
        assert!((real.km / block.km - 1.0).abs() < 0.5);
        let total =
            real.breakdown.shares.hertz + real.breakdown.member(0) + real.breakdown.member(1);
        assert_relative_eq!(total, 1.0, max_relative = 1e-12);
    }
    // The components struct reproduces the reported pair stiffness.
    let r = mesh_stiffness(&spur_pair(), &fillet).unwrap();
    let pc = &r.curve[0].pairs[0];
    assert_relative_eq!(pc.components.series(), pc.k, max_relative = 1e-9);
}
