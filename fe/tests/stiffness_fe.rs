//! The real-tooth potential energy method against the independent converged
//! 2-D FE of `tests/data/fe-spur-m2-z40.json` (copied from the project's
//! shared reference data; the file says how it was made), the built-in 2-D FE
//! against it, the cached grid tables against the built-in FE, and the
//! core's `FILLET_FIT` against its fit to them (the workspace's `tests/data/`).

// Integration tests print what they measured (the crate denies prints outside tests).
#![allow(clippy::print_stdout)]

use gearscope_core::stiffness::components::member_compliance;
use gearscope_core::stiffness::quadrature::WorkBudget;
use gearscope_core::stiffness::tooth::{Cutter, ToothProfile};
use gearscope_core::stiffness::{Span, Term};

fn reference() -> serde_json::Value {
    let s = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/fe-spur-m2-z40.json"
    ))
    .unwrap();
    serde_json::from_str(&s).unwrap()
}

fn gear(v: &serde_json::Value) -> (ToothProfile, f64) {
    let g = &v["gear"];
    let f = |k: &str| g[k].as_f64().unwrap();
    let p = ToothProfile::gear(
        f("teeth"),
        &Cutter {
            module_mm: f("module_mm"),
            alpha: f("pressure_angle_deg").to_radians(),
            addendum: f("addendum_coefficient"),
            dedendum: f("dedendum_coefficient"),
            tip_radius: f("rack_tip_radius_coefficient"),
            shift: f("profile_shift"),
        },
        "driven",
    )
    .unwrap();
    (p, f("bore_radius_mm"))
}

#[test]
fn reference_tooth_geometry() {
    let v = reference();
    let (p, _) = gear(&v);
    let g = &v["gear"];
    for (ours, key) in [
        (p.form_radius_mm, "form_radius_mm"),
        (
            p.fillet_root_half_angle_rad,
            "fillet_root_junction_half_angle_rad",
        ),
        (p.base_radius_mm, "base_radius_mm"),
        (p.root_radius_mm, "root_radius_mm"),
        (
            p.involute_half_angle_at_root_rad,
            "involute_half_angle_at_root_rad",
        ),
    ] {
        let want = g[key].as_f64().unwrap();
        assert!((ours / want - 1.0).abs() < 1e-9, "{key}: {ours} vs {want}");
    }
}

#[test]
fn real_tooth_pem_against_reference_fe() {
    let v = reference();
    let (p, bore) = gear(&v);
    let e = v["material"]["youngs_modulus_mpa"].as_f64().unwrap();
    let nu = v["material"]["poisson_ratio"].as_f64().unwrap();
    // Dimensionless E·L/k → µm·mm/N: /E [N/mm²] × 1e3.
    let to_um = 1e3 / e;
    let hf = p.root_radius_mm / bore;
    let mut worst: f64 = 0.0;
    for row in v["rows"].as_array().unwrap() {
        let r = row["r"].as_f64().unwrap();
        let (_, _, a1) = p.contact(r);
        assert!((a1 - row["alpha1"].as_f64().unwrap()).abs() < 1e-8);
        let mc = member_compliance(
            &WorkBudget::unguarded(),
            &p,
            r,
            nu,
            hf,
            p.fillet_root_half_angle_rad,
        );
        let fe = row["fe_cl"].as_f64().unwrap();
        let pem = mc.total() * to_um;
        let tooth = mc.total_over(Span::Tooth) * to_um;
        println!(
            "r {r:.3}: pem {pem:.5} fe {fe:.5} ({:+.2} %), tooth {tooth:.5} vs {:.5}, foundation {:.5} vs {:.5}",
            100.0 * (pem / fe - 1.0),
            row["fe_tooth_cl"].as_f64().unwrap(),
            mc[Term::Foundation] * to_um,
            row["fe_body_cl"].as_f64().unwrap()
        );
        worst = worst.max((pem / fe - 1.0).abs());
    }
    // Measured: −4.5 % at the lowest contact, −2.1 % at the tip (this gear has
    // r_f/r_bore = 2, between the fit grid's 1.5 and 3; it is not in the fit).
    assert!(worst < 0.05, "worst PEM/FE deviation {worst}");
}

#[test]
fn built_in_fe_reproduces_reference_fe() {
    use gearscope_fe::{Plane, compliance};
    let v = reference();
    let (p, bore) = gear(&v);
    let e = v["material"]["youngs_modulus_mpa"].as_f64().unwrap();
    let nu = v["material"]["poisson_ratio"].as_f64().unwrap();
    let rows = v["rows"].as_array().unwrap();
    let radii: Vec<f64> = rows.iter().map(|r| r["r"].as_f64().unwrap()).collect();
    let h = 0.1;
    let t0 = std::time::Instant::now();
    let fe = compliance("driven", &p, bore, e, nu, Plane::Stress, &radii, h).unwrap();
    println!(
        "{} dofs, {} triangles, {:?}",
        fe.dofs,
        fe.triangles,
        t0.elapsed()
    );
    let mut worst: f64 = 0.0;
    for (row, c) in rows.iter().zip(&fe.compliance) {
        let want = row["fe_cl"].as_f64().unwrap();
        println!(
            "r {:.3}: fe {c:.5} ref {want:.5} ({:+.2} %)",
            row["r"].as_f64().unwrap(),
            100.0 * (c / want - 1.0)
        );
        worst = worst.max((c / want - 1.0).abs());
    }
    assert!(worst < 0.01, "worst {worst}");
}

/// A cached grid table: tests/data/fe-grid.csv (`gearscope fe --grid
/// --output tests/data/fe-grid.csv`) or tests/data/fe-holdout.csv (`gearscope
/// fe --grid --holdout --output tests/data/fe-holdout.csv`).
fn table(name: &str) -> Vec<gearscope_fe::validation::GridRow> {
    let path = format!("{}/../tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    gearscope_fe::validation::parse_table(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Re-solve `cases` with the built-in FE and compare with the cached table.
fn table_is_the_built_in_fe(name: &str, cases: &[gearscope_fe::validation::GridCase]) {
    use gearscope_fe::validation as grid;
    let rows = table(name);
    for c in cases {
        let (radii, fe, tooth) = grid::solve(c).unwrap();
        let mine: Vec<_> = rows.iter().filter(|r| r.case == *c).collect();
        assert_eq!(mine.len(), grid::RADII);
        for (i, row) in mine.iter().enumerate() {
            assert!((radii[i] - row.r_mm).abs() < 1e-8);
            assert!((fe[i] / row.fe - 1.0).abs() < 1e-6, "{c:?} {i}");
            assert!((tooth[i] / row.fe_tooth - 1.0).abs() < 1e-6, "{c:?} {i}");
        }
    }
}

#[test]
fn grid_table_is_the_built_in_fe() {
    use gearscope_fe::validation as grid;
    assert_eq!(
        table("fe-grid.csv").len(),
        grid::cases().len() * grid::RADII
    );
    table_is_the_built_in_fe("fe-grid.csv", &[grid::cases()[0], grid::cases()[40]]);
}

#[test]
fn holdout_table_is_the_built_in_fe() {
    use gearscope_fe::validation as grid;
    let h = grid::holdout_cases();
    assert_eq!(table("fe-holdout.csv").len(), h.len() * grid::RADII);
    // No hold-out gear is in the fit grid.
    assert!(h.iter().all(|c| !grid::cases().contains(c)));
    table_is_the_built_in_fe("fe-holdout.csv", &[h[0], h[7]]);
}

#[test]
fn fitted_table_is_the_fit_of_the_cached_grid() {
    use gearscope_core::stiffness::components::FILLET_FIT;
    let f = gearscope_fe::foundation_fit::fit(&table("fe-grid.csv")).unwrap();
    for (a, b) in f
        .body
        .iter()
        .flatten()
        .zip(FILLET_FIT.body.iter().flatten())
    {
        assert!((a - b).abs() <= 1e-8 * a.abs().max(1e-3), "{a} vs {b}");
    }
    for (a, b) in f.tooth.iter().zip(&FILLET_FIT.tooth) {
        assert!((a - b).abs() <= 1e-8 * a.abs(), "{a} vs {b}");
    }
}

/// Worst |PEM/FE − 1| of the real-tooth PEM (as the stiffness computes it)
/// over a cached table, printing each gear's range.
fn pem_against(name: &str) -> f64 {
    use gearscope_fe::validation as grid;
    let mut worst: f64 = 0.0;
    let rows = table(name);
    for chunk in rows.chunks(grid::RADII) {
        let c = chunk[0].case;
        let p = grid::tooth(&c).unwrap();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for row in chunk {
            assert_eq!(row.case, c);
            let mc = member_compliance(
                &WorkBudget::unguarded(),
                &p,
                row.r_mm,
                grid::NU,
                c.bore_ratio,
                p.fillet_root_half_angle_rad,
            );
            let d = mc.total() * 1e3 / grid::E_MPA / row.fe - 1.0;
            lo = lo.min(d);
            hi = hi.max(d);
        }
        println!(
            "z {:3} x {:+.2} rf/rb {:.1}: PEM/FE − 1 from {:+.2} % to {:+.2} %",
            c.teeth,
            c.shift,
            c.bore_ratio,
            100.0 * lo,
            100.0 * hi
        );
        worst = worst.max(lo.abs()).max(hi.abs());
    }
    println!("{name}: worst |PEM/FE − 1| = {:.2} %", 100.0 * worst);
    worst
}

#[test]
fn real_tooth_pem_against_the_grid_fe() {
    // Issue 9: within 5 % at every contact radius of the grid (measured 4.86 %).
    let worst = pem_against("fe-grid.csv");
    assert!(worst < 0.05, "worst {worst}");
}

#[test]
fn real_tooth_pem_against_the_holdout_fe() {
    // Gears not used in the fit.
    let worst = pem_against("fe-holdout.csv");
    assert!(worst < 0.05, "worst {worst}");
}
