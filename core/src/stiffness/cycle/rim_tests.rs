//! Tests of the crossed pair's gear body over its rim thickness: the sweep
//! from the thinnest covered rim to a solid body, the refusal below it, and
//! the 3-D FE band with its out-of-grid warning.

use super::super::trust::MIN_RIM_MODULES;
use super::super::{BodyModel, GeometryError, MeshSettings, mesh_stiffness};
use super::tests::{coarse, source_pair};
use crate::gear::GearPair;

/// The source pair with a 60-tooth gear on a bore of `bore` mm (0: a solid
/// shaft).
fn bore_pair(bore: f64) -> GearPair {
    let mut p = source_pair();
    p.driven.teeth = 60;
    p.driven.bore_radius_mm = bore;
    p
}

/// The 60-tooth gear's root radius and normal module, mm.
fn root_and_module() -> (f64, f64) {
    let r = mesh_stiffness(&bore_pair(0.0), &coarse()).unwrap();
    let g = &r.geometry.driven;
    (g.root_radius_mm, g.normal_module_mm)
}

/// [`bore_pair`] with a rim of `rim_modules` normal modules (0: solid).
fn rim_pair(rim_modules: f64) -> GearPair {
    let (rf, mn) = root_and_module();
    bore_pair(if rim_modules > 0.0 {
        rf - rim_modules * mn
    } else {
        0.0
    })
}

fn km_of(p: &GearPair, body: BodyModel) -> f64 {
    let s = MeshSettings {
        body_model: body,
        ..coarse()
    };
    mesh_stiffness(p, &s).unwrap().km
}

fn km(rim_modules: f64, body: BodyModel) -> f64 {
    km_of(&rim_pair(rim_modules), body)
}

/// The rim sweep s_R = 1.5 … 20 m_n at 60 teeth (log-spaced) under the
/// torsion body: k_m falls monotonically as the rim thickens (a thin rim on
/// a rigid bore is the stiffest body), smoothly (no step: each change is
/// within 2.5× its neighbour's), stays above the solid body's value, and
/// tends to it as the bore closes (within 1e-4 at a bore of r_f/10⁴; beyond
/// a rim of 25 m_n, where the foundation fit's r_f/r_bore = 6 is reached,
/// only the width law's fitted bore term still moves k_m, by 0.4 %).
#[test]
fn rim_sweep_is_monotone_smooth_and_tends_to_the_solid_body() {
    let body = BodyModel::Torsion;
    let n = 16;
    let rims: Vec<f64> = (0..=n)
        .map(|i| MIN_RIM_MODULES * (20.0f64 / MIN_RIM_MODULES).powf(i as f64 / n as f64))
        .collect();
    let k: Vec<f64> = rims.iter().map(|&s| km(s, body)).collect();
    let steps: Vec<f64> = k.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(steps.iter().all(|&d| d < 0.0), "{k:?}");
    for w in steps.windows(2) {
        let ratio = w[1] / w[0];
        assert!(ratio > 0.4 && ratio < 2.5, "{steps:?}");
    }
    let solid = km(0.0, body);
    assert!(solid < k[n], "{solid} {k:?}");
    let (rf, _) = root_and_module();
    let near = km_of(&bore_pair(rf / 1e4), body);
    assert!((near / solid - 1.0).abs() < 1e-4, "{near} {solid}");
}

/// A rim thinner than 1.5 m_n is refused with the bore, the rim and the
/// largest bore allowed; 1.5 m_n itself passes under either body model.
#[test]
fn a_rim_below_the_covered_range_is_refused() {
    for body in [BodyModel::Fitted, BodyModel::Torsion] {
        assert!(km(MIN_RIM_MODULES, body) > 0.0);
    }
    let p = rim_pair(1.2);
    let e = mesh_stiffness(&p, &coarse()).unwrap_err();
    let GeometryError::RimTooThin {
        field,
        rim_modules,
        max_bore_mm,
        ..
    } = &e
    else {
        panic!("{e}");
    };
    assert_eq!(field, "driven.bore_radius_mm");
    assert!((rim_modules - 1.2).abs() < 1e-9, "{e}");
    assert!(*max_bore_mm < p.driven.bore_radius_mm, "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("1.5 m_n") && msg.contains("driven.bore_radius_mm"),
        "{msg}"
    );
}

/// The source pair gets a band from its nearest hold-out gears, inside the
/// grid (no warning); a 200-tooth gear is outside and the warning names the
/// teeth and the grid's range.
#[test]
fn the_band_is_reported_and_outside_the_grid_warns() {
    let r = mesh_stiffness(&source_pair(), &coarse()).unwrap();
    let t = r.trust.as_ref().expect("a band for the crossed pair");
    let [lo, hi] = t.gear_compliance_error;
    assert!(lo <= hi && lo > -0.5 && hi < 0.5, "{t:?}");
    assert_eq!(t.neighbours.len(), 3);
    assert!(t.outside_grid.is_empty(), "{t:?}");
    let mut p = source_pair();
    p.driven.teeth = 200;
    let r = mesh_stiffness(&p, &coarse()).unwrap();
    let w = r.warnings.iter().find(|w| w.contains("3-D FE grid"));
    assert!(
        w.is_some_and(|w| w.contains("teeth = 200, grid 25–100")),
        "{:?}",
        r.warnings
    );
}
