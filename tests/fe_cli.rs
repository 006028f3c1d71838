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
    let (ok, _, err) = run(&["fe", "--preset", "spur-steel-20-20", "--h", "0.5"]);
    assert!(
        !ok && err.contains("driven") && err.contains("does not resolve the fillet"),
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
