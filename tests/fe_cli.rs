//! `gearscope fe`: FE and PEM side by side; bad input is a one-line error
//! naming the member and the value.

mod common;
use common::{gearscope, read, refused, repo, stderr, stdout};

/// `gearscope ARGS`: (success, stdout, stderr).
fn run(args: &[&str]) -> (bool, String, String) {
    let o = gearscope(args);
    (o.status.success(), stdout(&o), stderr(&o))
}

/// `gearscope fe --preset spur-steel-20-20 ARGS` is refused naming every needle.
fn fe_refused(args: &[&str], needles: &[&str]) -> String {
    let mut all = vec!["fe", "--preset", "spur-steel-20-20"];
    all.extend(args);
    refused(&gearscope(&all), needles)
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
    fe_refused(
        &["--set", "driven.bore_radius_mm=17.6"],
        &["driven.bore_radius_mm", "17.6"],
    );
    // --h is in modules, and so is its error (no mixed units).
    let err = fe_refused(
        &["--h", "0.5"],
        &[
            "--h 0.5 modules does not resolve the driven fillet",
            "[0.01, 0.2533] modules",
        ],
    );
    assert!(!err.contains("mm"), "{err}");
    let err = fe_refused(&["--h", "0.7"], &["[0.01, 0.5] modules"]);
    assert!(!err.contains("mm"), "{err}");
    fe_refused(
        &["--member", "driver", "--set", "driver.profile_shift=1.2"],
        &["driver.profile_shift"],
    );
}

#[test]
fn fe_refuses_teeth_it_cannot_mesh_or_cut() {
    // Too many teeth to mesh the whole gear: key, value and allowed range
    // (on the last line: the PEM beside it warns first that such a gear is
    // outside its foundation fit).
    let o = gearscope(&[
        "fe",
        "--preset",
        "spur-steel-20-20",
        "--set",
        "driven.teeth=2000",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let last = err.trim_end().lines().last().unwrap_or("");
    assert!(
        last.contains("driven.teeth = 2000") && last.contains("[1, 300]"),
        "{err}"
    );
    // So undercut that no fillet meets the involute.
    fe_refused(
        &["--set", "driven.teeth=6"],
        &["driven.teeth = 6", "undercut"],
    );
    // Tip rounding so large that neighbouring fillets overlap.
    fe_refused(
        &[
            "--set",
            "tooth_form.tip_radius_coefficient=0.45",
            "--set",
            "tooth_form.dedendum_coefficient=2",
        ],
        &[
            "tooth_form.tip_radius_coefficient = 0.45",
            "neighbouring fillets do not overlap",
        ],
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
    let grid = repo("tests/data/fe-grid.csv");
    let (ok, out, err) = run(&["fe", "--fit-foundation", "--input", grid.to_str().unwrap()]);
    assert!(ok, "{err}");
    let src = read(repo("core/src/stiffness/components.rs"));
    let table: String = out
        .lines()
        .filter(|l| !l.starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(src.contains(&table), "{table}");
    assert!(out.contains("// worst |PEM/FE - 1|: 4.86 %"), "{out}");
    refused(
        &gearscope(&["fe", "--fit-foundation", "--input", "/nonexistent.csv"]),
        &["--input /nonexistent.csv"],
    );
}
