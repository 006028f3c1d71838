//! `gearscope fe`: FE and PEM side by side; bad input is a one-line error
//! naming the member and the value.

use std::process::Command;

fn run(args: &[&str]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into(),
        String::from_utf8_lossy(&o.stderr).into(),
    )
}

#[test]
fn fe_prints_fe_and_pem_per_radius_and_refined() {
    let (ok, out, err) = run(&["fe", "--preset", "spur-steel-20-20", "--radii", "4"]);
    assert!(ok, "{err}");
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip(2)
        .filter_map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .filter_map(|w| w.trim_end_matches('%').parse().ok())
                .collect();
            (v.len() == 5).then_some(v)
        })
        .collect();
    assert_eq!(rows.len(), 4, "{out}");
    for v in &rows {
        // FE at h and h/2 agree to 1 %; compliance grows toward the tip.
        assert!((v[1] / v[2] - 1.0).abs() < 0.01, "{v:?}");
        assert!(v[3] > 0.0);
    }
    assert!(rows.windows(2).all(|w| w[1][2] > w[0][2]));
}

#[test]
fn fe_bad_input_names_member_and_value() {
    let (ok, _, err) = run(&[
        "fe",
        "--preset",
        "spur-steel-20-20",
        "--set",
        "driven.bore_radius_mm=17.6",
    ]);
    assert!(
        !ok && err.contains("driven.bore_radius_mm") && err.contains("17.6"),
        "{err}"
    );
    // --h is in modules, and so is its error (no mixed units).
    let (ok, _, err) = run(&["fe", "--preset", "spur-steel-20-20", "--h", "0.5"]);
    assert!(
        !ok && err.contains("--h 0.5 modules does not resolve the driven fillet")
            && err.contains("[0.01, 0.2533] modules")
            && !err.contains("mm"),
        "{err}"
    );
    let (ok, _, err) = run(&["fe", "--preset", "spur-steel-20-20", "--h", "0.7"]);
    assert!(
        !ok && err.contains("[0.01, 0.5] modules") && !err.contains("mm"),
        "{err}"
    );
    let (ok, _, err) = run(&[
        "fe",
        "--preset",
        "spur-steel-20-20",
        "--member",
        "driver",
        "--set",
        "driver.profile_shift=1.2",
    ]);
    assert!(!ok && err.contains("driver.profile_shift"), "{err}");
}

#[test]
fn fe_refuses_teeth_it_cannot_mesh_or_cut() {
    // Too many teeth to mesh the whole gear: key, value and allowed range.
    let (ok, _, err) = run(&[
        "fe",
        "--preset",
        "spur-steel-20-20",
        "--set",
        "driven.teeth=2000",
    ]);
    assert!(
        !ok && err.contains("driven.teeth = 2000") && err.contains("[1, 300]"),
        "{err}"
    );
    // So undercut that no fillet meets the involute.
    let (ok, _, err) = run(&[
        "fe",
        "--preset",
        "spur-steel-20-20",
        "--set",
        "driven.teeth=6",
    ]);
    assert!(
        !ok && err.contains("driven.teeth = 6") && err.contains("undercut"),
        "{err}"
    );
    // Tip rounding so large that neighbouring fillets overlap.
    let (ok, _, err) = run(&[
        "fe",
        "--preset",
        "spur-steel-20-20",
        "--set",
        "tooth_form.tip_radius_coefficient=0.45",
        "--set",
        "tooth_form.dedendum_coefficient=2",
    ]);
    assert!(
        !ok && err.contains("tooth_form.tip_radius_coefficient = 0.45")
            && err.contains("neighbouring fillets do not overlap"),
        "{err}"
    );
}

#[test]
fn fe_warns_on_a_thin_rim() {
    // r_f = 17.5 mm, bore 15 mm: r_f/r_bore = 1.167 < 1.5.
    let (ok, _, err) = run(&[
        "fe",
        "--preset",
        "spur-steel-20-20",
        "--radii",
        "2",
        "--set",
        "driven.bore_radius_mm=15",
    ]);
    assert!(
        ok && err.contains("warning: driven: thin rim, r_f/r_bore = 1.167"),
        "{err}"
    );
    let (ok, _, err) = run(&["fe", "--preset", "spur-steel-20-20", "--radii", "2"]);
    assert!(ok && !err.contains("warning"), "{err}");
}

#[test]
fn fit_foundation_reproduces_the_source_table() {
    // The coefficient table in components.rs is this command's output.
    let grid = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fe-grid.csv");
    let (ok, out, err) = run(&["fe", "--fit-foundation", "--input", grid]);
    assert!(ok, "{err}");
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/core/src/stiffness/components.rs"
    ))
    .unwrap();
    let table: String = out
        .lines()
        .filter(|l| !l.starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(src.contains(&table), "{table}");
    assert!(out.contains("// worst |PEM/FE - 1|: 4.86 %"), "{out}");
    let (ok, _, err) = run(&["fe", "--fit-foundation", "--input", "/nonexistent.csv"]);
    assert!(!ok && err.contains("--input /nonexistent.csv"), "{err}");
}
