//! The real-tooth potential energy method against the independent converged
//! 2-D FE of `tests/data/fe-spur-m2-z40.json` (copied from the project's
//! shared reference data; the file says how it was made).

use gearscope::stiffness::components::member_compliance;
use gearscope::stiffness::quadrature::WorkBudget;
use gearscope::stiffness::tooth::{Cutter, ToothProfile};

fn reference() -> serde_json::Value {
    let s = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/fe-spur-m2-z40.json"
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
        let tooth = (mc.tooth.bending + mc.tooth.shear + mc.tooth.axial) * to_um;
        println!(
            "r {r:.3}: pem {pem:.5} fe {fe:.5} ({:+.2} %), tooth {tooth:.5} vs {:.5}, foundation {:.5} vs {:.5}",
            100.0 * (pem / fe - 1.0),
            row["fe_tooth_cl"].as_f64().unwrap(),
            mc.foundation * to_um,
            row["fe_body_cl"].as_f64().unwrap()
        );
        worst = worst.max((pem / fe - 1.0).abs());
    }
    // Measured: +6.2 % at the lowest contact, −2.0 % at the tip (the beam over
    // the fillet is too compliant near the root, Sainsot slightly too stiff high up).
    assert!(worst < 0.065, "worst PEM/FE deviation {worst}");
}

#[test]
fn built_in_fe_reproduces_reference_fe() {
    use gearscope::fe::{Plane, compliance};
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

/// The grid table of `gearscope fe --grid` (tests/data/fe-grid.csv).
fn grid_table() -> Vec<(u32, f64, f64, f64, f64)> {
    let s = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/fe-grid.csv"
    ))
    .unwrap();
    s.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (v[0] as u32, v[1], v[2], v[3], v[4])
        })
        .collect()
}

#[test]
fn grid_table_is_the_built_in_fe() {
    use gearscope::fe::{Plane, compliance, grid};
    let table = grid_table();
    assert_eq!(table.len(), grid::cases().len() * 15);
    // Re-solve two cases and compare with the cached table.
    for c in [grid::cases()[0], grid::cases()[40]] {
        let p = grid::tooth(&c).unwrap();
        let radii = grid::path_radii(&p, 15);
        let bore = p.root_radius_mm / c.bore_ratio;
        let fe = compliance(
            "driven",
            &p,
            bore,
            grid::E_MPA,
            grid::NU,
            Plane::Stress,
            &radii,
            0.1,
        )
        .unwrap();
        let rows: Vec<_> = table
            .iter()
            .filter(|t| t.0 == c.teeth && t.1 == c.shift && t.2 == c.bore_ratio)
            .collect();
        for ((r, f), row) in radii.iter().zip(&fe.compliance).zip(rows) {
            assert!((r - row.3).abs() < 1e-8 && (f / row.4 - 1.0).abs() < 1e-6);
        }
    }
}

#[test]
fn real_tooth_pem_against_the_grid_fe() {
    use gearscope::fe::grid;
    let table = grid_table();
    // Issue 9 asks for 5 % everywhere; the real-tooth PEM is not there yet
    // (docs/model-stiffness-fe.md): measured worst 33.8 % over the whole grid
    // (thin rims r_f/r_bore = 1.5 too compliant near the root, 6 too stiff),
    // 10.1 % at r_f/r_bore = 3. These bounds guard the current state.
    let mut worst: f64 = 0.0;
    let mut worst_mid: f64 = 0.0;
    for c in grid::cases() {
        let p = grid::tooth(&c).unwrap();
        let rows: Vec<_> = table
            .iter()
            .filter(|t| t.0 == c.teeth && t.1 == c.shift && t.2 == c.bore_ratio)
            .collect();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for row in &rows {
            let mc = member_compliance(
                &WorkBudget::unguarded(),
                &p,
                row.3,
                grid::NU,
                c.bore_ratio,
                p.fillet_root_half_angle_rad,
            );
            let d = mc.total() * 1e3 / grid::E_MPA / row.4 - 1.0;
            lo = lo.min(d);
            hi = hi.max(d);
        }
        println!(
            "z {:3} x {:+.1} rf/rb {:.1}: PEM/FE − 1 from {:+.1} % to {:+.1} %",
            c.teeth,
            c.shift,
            c.bore_ratio,
            100.0 * lo,
            100.0 * hi
        );
        worst = worst.max(lo.abs()).max(hi.abs());
        if c.bore_ratio == 3.0 {
            worst_mid = worst_mid.max(lo.abs()).max(hi.abs());
        }
    }
    println!("worst |PEM/FE − 1| over the grid: {:.1} %", 100.0 * worst);
    assert!(worst < 0.35, "worst {worst}");
    assert!(worst_mid < 0.11, "worst at r_f/r_bore = 3: {worst_mid}");
}
